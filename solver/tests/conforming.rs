//! Verification of the conforming continuum (`mesh.continuum = "conforming"`): constant-strain
//! triangles sharing their nodes, lumped masses, nodal supports, against analytic values and
//! conservation laws.
//!
//! Each test is one physical claim; its doc comment states the claim, the reference value and the
//! tolerance. Numbers the closing note quotes are printed with `--nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::needless_range_loop)]

use solver::element::FIX_Y;
use solver::math::{Mat2, Real, Vec2, mat2, vec2};
use solver::mesh;
use solver::{
    BondParams, Damping, Halt, IntegratorParams, Scene, Simulation, Status, StrainMeasure, Support,
    System,
};

mod common;
use common::{ICE, on_x, on_y, relative, relax, worst_energy_drift};

fn conforming(mesh: &solver::Mesh, integ: IntegratorParams) -> System {
    System::conforming(mesh, ICE, BondParams::default(), integ).unwrap()
}

/// Imposes `x = X + u(X)` on every node and places the elements.
fn displace(sys: &mut System, u: impl Fn(Vec2) -> Vec2) {
    let nodes = sys.nodes_mut().unwrap();
    for n in 0..nodes.len() {
        nodes.x[n] = nodes.reference[n] + u(nodes.reference[n]);
    }
    sys.sync_elements();
}

/// Static patch test on the conforming mesh: a block of rectangles of five widths and four
/// heights fanned into crossed triangles, and the irregular block with hanging vertices (squares,
/// triangles, 5- and 6-gons, two sizes) fanned likewise, on rollers at x = 0 and y = 0, loaded by
/// σ_xx = 1 MPa on the right and σ_yy = −0.5 MPa on top, relaxed with local damping to rest.
/// Every element's stress equals the applied state within 1e-6 relative (of |σ|): with shared
/// nodes a uniform stress is exactly representable, hanging vertices included (the bonded mesh
/// passes on the irregular block only as p_b → ∞).
#[test]
fn patch_test_uniform_stress_on_shared_nodes() {
    let graded =
        mesh::graded_rectangles(&[0.0, 0.3, 1.0, 1.2, 2.0, 3.0], &[0.0, 0.5, 0.6, 1.4, 2.0]);
    let irregular = mesh::irregular_hanging(Vec2::zeros(), 0.5, 6, 4);
    for (name, mesh, (w, h)) in [
        ("graded", graded.fanned(), (3.0, 2.0)),
        ("hanging", irregular.fanned_jittered(0.2), (3.0, 2.0)),
    ] {
        // Biot strain: its corotated stress is the applied one exactly; the logarithmic
        // strain's stress measure differs from it at O(ε) = 1e-4 here.
        let integ = IntegratorParams {
            damping: Damping::Local { alpha: 0.8 },
            strain: StrainMeasure::Biot,
            ..IntegratorParams::default()
        };
        let mut sys = conforming(&mesh, integ);
        let (sx, sy) = (1.0e6, -0.5e6);
        sys.support(
            on_x(0.0),
            Support::Roller {
                normal: vec2(1.0, 0.0),
            },
        );
        sys.support(
            on_y(0.0),
            Support::Roller {
                normal: vec2(0.0, 1.0),
            },
        );
        sys.load(on_x(w), vec2(sx, 0.0));
        sys.load(on_y(h), vec2(0.0, sy));
        let steps = relax(&mut sys, 1e-20, 400_000);
        sys.compute_forces();
        let applied = mat2(sx, 0.0, 0.0, sy);
        let mut worst: Real = 0.0;
        for i in 0..sys.elements().len() {
            worst = worst.max((sys.elements().global_stress(i) - applied).norm() / applied.norm());
        }
        eprintln!("patch test ({name}): {steps} steps, worst stress error {worst:.2e}");
        assert!(worst < 1e-6, "{name}: stress error {worst:e}");
    }
}

/// Front arrival in a long bar of crossed triangles in one-dimensional strain (every node keeps
/// u_y = 0), under a step traction at x = 0: the half-amplitude point of the particle-velocity
/// front moves at sqrt(M/ρ) = 2475 m/s within 1% (no bond compliance). Also prints the stable
/// step in units of h/c_p.
#[test]
fn p_wave_speed_in_conforming_bar() {
    let c_p = ICE.p_wave_speed();
    let (n, h) = (400usize, 0.05);
    let mesh = mesh::structured_quads(Vec2::zeros(), n as Real * h, h, n, 1).fanned();
    let mut sys = conforming(&mesh, IntegratorParams::default());
    sys.nodes_mut().unwrap().fixity.fill(FIX_Y);
    let sigma = 1.0e5;
    sys.load(on_x(0.0), vec2(sigma, 0.0));
    let dt = sys.time_step();
    let nodes = sys.nodes().unwrap();
    // Receivers: the bottom corner nodes nearest 1/4 and 3/4 of the bar.
    let near = |x: Real| {
        (0..nodes.len())
            .filter(|&k| nodes.reference[k].y == 0.0)
            .min_by(|&a, &b| {
                (nodes.reference[a].x - x)
                    .abs()
                    .total_cmp(&(nodes.reference[b].x - x).abs())
            })
            .unwrap()
    };
    let length = n as Real * h;
    let receivers = [near(0.25 * length), near(0.75 * length)];
    let dx = nodes.reference[receivers[1]].x - nodes.reference[receivers[0]].x;
    let half = 0.5 * sigma / (ICE.density * c_p);
    let mut arrival = [None; 2];
    let mut prev = [0.0; 2];
    while arrival[1].is_none() {
        sys.step().unwrap();
        for (r, &k) in receivers.iter().enumerate() {
            let v = sys.nodes().unwrap().v[k].x;
            if arrival[r].is_none() && v >= half {
                // Velocities live at half steps: v is at t − dt/2.
                let frac = (half - prev[r]) / (v - prev[r]);
                arrival[r] = Some(sys.time() - dt * (1.5 - frac));
            }
            prev[r] = v;
        }
    }
    let c = dx / (arrival[1].unwrap() - arrival[0].unwrap());
    eprintln!(
        "conforming bar: c = {c:.1} m/s ({:+.3}% vs sqrt(M/rho)), dt = {dt:.3e} s = {:.3} h/c_p",
        100.0 * (c / c_p - 1.0),
        dt * c_p / h
    );
    assert!(relative(c, c_p) < 0.01, "c = {c}, c_p = {c_p}");
}

/// A conforming 10 × 10 block of crossed triangles on a fixed base, released from a uniform 1e-4
/// vertical stretch.
fn vibrating_block(integ: IntegratorParams) -> System {
    let mesh = mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, 10, 10).fanned_jittered(0.2);
    let mut sys = conforming(&mesh, integ);
    sys.support(on_y(0.0), Support::Fixed);
    displace(&mut sys, |x| vec2(0.0, 1e-4 * x.y));
    sys
}

/// Energy conservation: the undamped vibrating block keeps KE + PE within 0.5% of its value after
/// the first step at every one of 20,000 steps, and the ledger's balance error stays below 1e-3.
#[test]
fn undamped_conforming_vibration_conserves_energy() {
    let mut sys = vibrating_block(IntegratorParams {
        energy_interval: 1,
        ..IntegratorParams::default()
    });
    let worst = worst_energy_drift(&mut sys, 20_000);
    let (_, balance) = sys.energy_error();
    eprintln!("conforming vibration: worst drift {worst:.2e}, balance error {balance:.2e}");
    assert!(worst < 0.005, "drift {worst}");
    assert!(balance < 1e-3, "balance {balance}");
}

/// Energy balance with damping on the conforming block: for mass-proportional (α = 200 /s) and
/// local (α = 0.3) damping, the ledger's balance error stays below 1% over 20,000 steps while
/// damping removes more than half of the initial energy.
#[test]
fn damped_conforming_vibration_balances_energy() {
    for damping in [
        Damping::MassProportional { alpha: 200.0 },
        Damping::Local { alpha: 0.3 },
    ] {
        let mut sys = vibrating_block(IntegratorParams {
            damping,
            energy_interval: 1,
            ..IntegratorParams::default()
        });
        sys.run(1).unwrap();
        let e0 = sys.energies().mechanical();
        sys.run(19_999).unwrap();
        let e = sys.energies();
        let (_, balance) = sys.energy_error();
        eprintln!(
            "{damping:?}: mechanical {:.3e} of {e0:.3e}, damping {:.3e}, balance error {balance:.2e}",
            e.mechanical(),
            e.damping
        );
        assert!(balance < 0.01, "{damping:?}: balance {balance}");
        assert!(
            e.mechanical() < 0.5 * e0,
            "{damping:?}: damping removed too little"
        );
    }
}

/// Rigid motion: the free conforming irregular mesh (hanging vertices fanned), given the rigid
/// velocity field of the block (translation plus spin ω = 50 rad/s about its centre), keeps its
/// total linear and angular momentum to 1e-9 relative over 20,000 steps: the element forces
/// mapped onto the nodes are internal and derive from a rotation-invariant energy.
#[test]
fn conforming_rigid_motion_conserves_momentum() {
    let mesh = mesh::irregular_hanging(Vec2::zeros(), 0.5, 4, 4).fanned_jittered(0.2);
    let mut sys = conforming(&mesh, IntegratorParams::default());
    let (centre, v0, omega) = (vec2(2.0, 2.0), vec2(1.5, -0.5), 50.0);
    {
        let nodes = sys.nodes_mut().unwrap();
        for n in 0..nodes.len() {
            let r = nodes.reference[n] - centre;
            nodes.v[n] = v0 + vec2(-r.y, r.x) * omega;
        }
    }
    sys.sync_elements();
    let (p0, l0) = (sys.momentum(), sys.angular_momentum());
    sys.run(20_000).unwrap();
    let (p, l) = (sys.momentum(), sys.angular_momentum());
    let dp = (p - p0).norm() / p0.norm();
    let dl = (l - l0).abs() / l0.abs();
    eprintln!("conforming rigid motion: momentum drift {dp:.2e}, angular momentum drift {dl:.2e}");
    assert!(dp < 1e-9 && dl < 1e-9, "dp = {dp:e}, dl = {dl:e}");
}

/// The time-step estimate of the conforming continuum is close to critical: on the irregular
/// fanned mesh with hanging vertices and a fixed base, a fixed step of 0.97 × the estimate's
/// 2/ω_max stays bounded for 5,000 steps (energy within 1%) and 1.05 × diverges (a divergence
/// halt, status diverged).
#[test]
fn conforming_time_step_estimate_is_tight() {
    let mesh = mesh::irregular_hanging(Vec2::zeros(), 0.5, 4, 4).fanned_jittered(0.2);
    let probe = |factor: Real| -> (System, Result<(), Halt>) {
        let mut sys = conforming(&mesh, IntegratorParams::default());
        sys.support(on_y(0.0), Support::Fixed);
        let critical = sys.critical_time_step();
        let mut sys = conforming(
            &mesh,
            IntegratorParams {
                time_step: Some(factor * critical),
                ..IntegratorParams::default()
            },
        );
        sys.support(on_y(0.0), Support::Fixed);
        displace(&mut sys, |x| vec2(1e-5 * x.y, 1e-4 * x.y));
        let r = sys.run(5_000);
        (sys, r)
    };
    let (sys, stable) = probe(0.97);
    assert!(stable.is_ok(), "0.97: {stable:?}");
    let (_, balance) = sys.energy_error();
    assert!(balance < 0.01, "0.97: balance {balance}");
    let (_, unstable) = probe(1.05);
    let halt = unstable.expect_err("1.05 × critical must diverge");
    assert_eq!(halt.status(), Status::Diverged, "{halt:?}");
}

/// The stable step of the paper's scene of width `width` (m) on the calibrated preset's cells
/// (mixed, jitter 0.2) at `density` on `continuum`, at the default safety factor with contact
/// on: `(c_p Δt / h_min, Δt, h_min, elements)`, `h_min` the smallest element altitude.
fn paper_step(
    width: Real,
    density: Real,
    continuum: solver::Continuum,
) -> (Real, Real, Real, usize) {
    let mut scene = Scene::paper(width);
    scene.mesh.cells = solver::Cells::Mixed;
    scene.mesh.jitter = 0.2;
    scene.mesh.density = density;
    scene.mesh.continuum = continuum;
    let mut sim = Simulation::new(&scene).unwrap();
    let sys = sim.system_mut();
    let dt = sys.time_step();
    let el = sys.elements();
    let h_min = (0..el.len())
        .map(|i| 2.0 * el.step_measure(i))
        .fold(Real::INFINITY, Real::min);
    (ICE.p_wave_speed() * dt / h_min, dt, h_min, el.len())
}

/// The stable step on the paper's scene (B = 1 m, mixed cells, jitter 0.2, the 60 m layer) at the
/// default safety factor 0.8: with the conforming continuum at least 0.3 h_min/c_p, `h_min` the
/// smallest triangle altitude (the target), at densities 3 and 5, and more than five
/// times the bonded continuum's on the same mesh (Munjiza's rule puts 50 E bonds' step at about
/// 0.14 h/c_p of a bonded body against about 0.5 h/c_p for a triangle alone).
#[test]
fn conforming_step_on_the_paper_scene() {
    for density in [3.0, 5.0] {
        let mut ratio = [0.0; 2];
        for (k, continuum) in [solver::Continuum::Conforming, solver::Continuum::Bonded]
            .into_iter()
            .enumerate()
        {
            let (r, dt, h_min, _) = paper_step(1.0, density, continuum);
            ratio[k] = r;
            eprintln!(
                "density {density}: {continuum:?}: dt = {dt:.3e} s, h_min = {h_min:.4} m, c_p dt / h_min = {:.3}",
                ratio[k]
            );
        }
        assert!(
            ratio[0] >= 0.3,
            "density {density}: conforming {}",
            ratio[0]
        );
        assert!(
            ratio[0] > 5.0 * ratio[1],
            "density {density}: conforming {} against bonded {}",
            ratio[0],
            ratio[1]
        );
    }
}

/// The stable step of the calibrated preset's cells (mixed, jitter 0.2) on the conforming
/// continuum, for each of the paper's widths B = 1.0, 0.6 and 0.2 m at mesh densities 5, 10 and
/// 20 (the `mesh-peak` range), at the default safety factor 0.8 with contact on: at least
/// 0.3 h_min/c_p everywhere, `h_min` the smallest triangle altitude (the target).
///
/// Measured (c_p Δt/h_min at densities 5, 10, 20): B = 1.0 m 0.572, 0.581, 0.615; B = 0.6 m
/// 0.570, 0.599, 0.606; B = 0.2 m 0.629, 0.606, 0.608 (3,500 to 20,550 elements). The bonded
/// continuum's calibrated cases ran at 0.017 h/c_p of the punch's cell.
#[test]
fn conforming_step_for_every_width_and_density() {
    let mut worst = Real::INFINITY;
    for width in [1.0, 0.6, 0.2] {
        for density in [5.0, 10.0, 20.0] {
            let (ratio, dt, h_min, elements) =
                paper_step(width, density, solver::Continuum::Conforming);
            eprintln!(
                "B = {width} m, density {density}: {elements} elements, dt = {dt:.3e} s, h_min = {h_min:.4} m, c_p dt / h_min = {ratio:.3}"
            );
            assert!(ratio >= 0.3, "B = {width}, density {density}: {ratio}");
            worst = worst.min(ratio);
        }
    }
    eprintln!("smallest c_p dt / h_min: {worst:.3}");
}

/// A uniform affine field imposed on the nodes of the conforming irregular mesh places every
/// element with exactly that deformation gradient (1e-12) and corotated stress `C : (U − I)`
/// (1e-9 relative), and zeroes every bond gap (1e-12 of the element size): intact bonds of a
/// conforming mesh carry nothing.
#[test]
fn affine_nodes_place_elements_exactly() {
    let mesh = mesh::irregular_hanging(Vec2::zeros(), 0.5, 4, 3).fanned_jittered(0.25);
    let biot = IntegratorParams {
        strain: StrainMeasure::Biot,
        ..IntegratorParams::default()
    };
    let mut sys = conforming(&mesh, biot);
    let b = mat2(1.002, 3e-4, -1e-4, 0.999);
    displace(&mut sys, |x| vec2(0.01, -0.02) + (b - Mat2::identity()) * x);
    sys.compute_forces();
    let el = sys.elements();
    for i in 0..el.len() {
        assert!((el.f[i] - b).norm() < 1e-12, "element {i}: F = {}", el.f[i]);
    }
    let bonds = sys.bonds();
    for k in 0..bonds.len() {
        for q in 0..2 {
            let (g, _) = bonds.gap(k, q, el);
            assert!(
                g.norm() < 1e-12 * el.size[bonds.a[k] as usize],
                "bond {k}: gap {g}"
            );
        }
    }
    let (_, _, u) = solver::math::polar(&b);
    let expected = ICE.stress(&(u - Mat2::identity()));
    for i in 0..el.len() {
        assert!(
            (el.stress[i] - expected).norm() < 1e-9 * expected.norm(),
            "element {i}: {} vs {expected}",
            el.stress[i]
        );
    }
}

mod fracture {
    use super::*;
    use solver::BondState;
    use solver::fracture::{FailureParams, PeakStrengths, SplitMode, SplitRequest};
    use solver::strength::{SizeEffect, SizeStrength};

    const PEAK: PeakStrengths = PeakStrengths {
        cohesion: 1.5e6,
        friction_rad: std::f64::consts::FRAC_PI_6,
        tension: 0.5e6,
    };

    fn with_failure(mesh: &solver::Mesh) -> System {
        let mut sys = conforming(mesh, IntegratorParams::default());
        let size = SizeEffect {
            curve: SizeStrength::Constant,
            ..SizeEffect::default()
        };
        sys.enable_failure(FailureParams::default(), PEAK, size);
        sys
    }

    /// Mass (Σ nodal masses) and linear momentum of the nodes.
    fn totals(sys: &System) -> (Real, Vec2) {
        let n = sys.nodes().unwrap();
        (n.mass.iter().sum(), n.momentum())
    }

    /// The mesh is conforming wherever it is intact: every intact bond's end points are an edge
    /// of both its elements' reference polygons (traversed in opposite directions), the two
    /// elements share exactly two nodes, and the bond's gap is zero at every Gauss point (to
    /// `gap_tol` m). (Under an affine motion the gap alone would not see a hanging node: every
    /// element has the same F.)
    fn assert_conforming(sys: &System, gap_tol: impl Fn(Real) -> Real) {
        let (el, bonds) = (sys.elements(), sys.bonds());
        let nodes = sys.nodes().unwrap();
        let has_edge = |e: usize, p0: Vec2, p1: Vec2| {
            let p = el.ref_polygon(e);
            (0..p.len()).any(|k| p[k] == p0 && p[(k + 1) % p.len()] == p1)
        };
        for k in 0..bonds.len() {
            if bonds.state[k] != BondState::Intact {
                continue;
            }
            let (a, b) = (bonds.a[k] as usize, bonds.b[k] as usize);
            let [p0, p1] = bonds.ends[k];
            assert!(
                has_edge(a, p0, p1) && has_edge(b, p1, p0),
                "intact bond {k} ({a}, {b}): ends {p0} {p1} are not an edge of both"
            );
            assert_eq!(
                nodes.shared(a, b).count(),
                2,
                "intact bond {k} ({a}, {b}): its elements do not share an edge's nodes"
            );
            for q in 0..2 {
                let (g, _) = bonds.gap(k, q, el);
                let h = el.size[bonds.a[k] as usize];
                assert!(g.norm() <= gap_tol(h), "intact bond {k}: gap {g}");
            }
        }
    }

    /// A broken mesh line opens by duplicating its nodes. On a free conforming block of crossed
    /// triangles moving rigidly, breaking every bond on the line x = 1 (cell edges from the
    /// bottom to the top face) duplicates exactly the line's nodes (one copy each), conserves
    /// total mass and momentum to 1e-12 relative, and leaves every other node shared. The two
    /// pieces, then given opposite velocities ±0.1 m/s along x, move as rigid bodies: after 2,000
    /// steps every element's strain is below 1e-12 and the crack has opened by 0.2 m/s × t
    /// (1e-9 relative).
    #[test]
    fn broken_line_duplicates_its_nodes_and_frees_rigid_pieces() {
        let mesh = mesh::structured_quads(Vec2::zeros(), 2.0, 1.0, 8, 4).fanned_jittered(0.2);
        let mut sys = with_failure(&mesh);
        {
            let nodes = sys.nodes_mut().unwrap();
            for n in 0..nodes.len() {
                nodes.v[n] = vec2(0.3, -0.2);
            }
        }
        sys.sync_elements();
        let n0 = sys.nodes().unwrap().len();
        let (m0, p0) = totals(&sys);
        let on_line = |p: Vec2| (p.x - 1.0).abs() < 1e-12;
        let line: Vec<u32> = (0..sys.bonds().len())
            .filter(|&k| {
                let [a, b] = sys.bonds().ends[k];
                on_line(a) && on_line(b)
            })
            .map(|k| k as u32)
            .collect();
        assert_eq!(line.len(), 4, "four cell edges on x = 1");
        assert_eq!(sys.apply_fracture(&line, &[]), None);
        let nodes = sys.nodes().unwrap();
        let line_nodes = (0..n0).filter(|&n| on_line(nodes.reference[n])).count();
        assert_eq!(
            nodes.len(),
            n0 + line_nodes,
            "each node on the line copied once"
        );
        let (m1, p1) = totals(&sys);
        assert!(relative(m1, m0) < 1e-12, "mass {m1} vs {m0}");
        assert!(
            (p1 - p0).norm() < 1e-12 * p0.norm(),
            "momentum {p1} vs {p0}"
        );
        assert_conforming(&sys, |h| 1e-12 * h);
        // Opposite velocities for the two pieces (by the side of each node's elements).
        let side: Vec<Real> = {
            let (nodes, el) = (sys.nodes().unwrap(), sys.elements());
            (0..nodes.len())
                .map(|n| {
                    let e = nodes.incident[n][0] as usize;
                    if el.ref_centroid[e].x < 1.0 {
                        -1.0
                    } else {
                        1.0
                    }
                })
                .collect()
        };
        {
            let nodes = sys.nodes_mut().unwrap();
            for n in 0..nodes.len() {
                nodes.v[n] = vec2(0.1 * side[n], 0.0);
            }
        }
        sys.sync_elements();
        sys.run(2_000).unwrap();
        sys.compute_forces();
        let el = sys.elements();
        let worst = (0..el.len())
            .map(|i| el.strain[i].norm())
            .fold(0.0, Real::max);
        assert!(worst < 1e-12, "strain {worst:e}");
        let nodes = sys.nodes().unwrap();
        let (lo, hi) = (0..nodes.len())
            .filter(|&n| on_line(nodes.reference[n]) && nodes.reference[n].y == 0.0)
            .fold((Real::INFINITY, -Real::INFINITY), |(lo, hi), n| {
                (lo.min(nodes.x[n].x), hi.max(nodes.x[n].x))
            });
        let expected = 0.2 * sys.time();
        eprintln!("crack opening {:.6e} m, expected {expected:.6e}", hi - lo);
        assert!(relative(hi - lo, expected) < 1e-9, "opening {}", hi - lo);
    }

    /// Applies `splits` to a block of jittered crossed triangles (8 × 4 cells, 2 m × 1 m)
    /// moving with an affine motion (translation, stretch, spin rate), and checks what every
    /// conforming split must keep: the areas sum to the block's (1e-12), mass and linear
    /// momentum are conserved (1e-12 relative), every element is a triangle whose F is the
    /// imposed one (1e-9), and every intact bond has zero gap. Returns the system and the
    /// element count before the splits.
    fn split_affine_block(splits: &[SplitRequest]) -> (System, usize) {
        let mesh = mesh::structured_quads(Vec2::zeros(), 2.0, 1.0, 8, 4).fanned_jittered(0.2);
        let mut sys = with_failure(&mesh);
        let b = mat2(1.001, 2e-4, -3e-4, 0.999);
        let bdot = mat2(0.3, -2.0, 1.5, -0.1);
        {
            let nodes = sys.nodes_mut().unwrap();
            for n in 0..nodes.len() {
                let x = nodes.reference[n];
                nodes.x[n] = vec2(0.2, -0.1) + b * x;
                nodes.v[n] = vec2(1.0, 0.5) + bdot * x;
            }
        }
        sys.sync_elements();
        let n0 = sys.elements().len();
        let area0: Real = sys.elements().area.iter().sum();
        let (m0, p0) = totals(&sys);
        assert_eq!(sys.apply_fracture(&[], splits), None);
        let el = sys.elements();
        let area: Real = el.area.iter().sum();
        assert!(relative(area, area0) < 1e-12, "area {area} vs {area0}");
        let (m1, p1) = totals(&sys);
        assert!(relative(m1, m0) < 1e-12, "mass {m1} vs {m0}");
        assert!(
            (p1 - p0).norm() < 1e-12 * p0.norm(),
            "momentum {p1} vs {p0}"
        );
        for i in 0..el.len() {
            assert_eq!(el.ref_polygon(i).len(), 3, "element {i}");
            assert!((el.f[i] - b).norm() < 1e-9, "element {i}: F = {}", el.f[i]);
        }
        assert_conforming(&sys, |h| 1e-12 * h);
        (sys, n0)
    }

    /// A split request in shear of element `e` along the lines at angles `a` and `a + 1` rad.
    fn shear_split(e: usize, a: Real) -> SplitRequest {
        let d = |a: Real| vec2(a.cos(), a.sin());
        SplitRequest {
            element: e as u32,
            mode: SplitMode::Shear,
            directions: (d(a), d(a + 1.0)),
        }
    }

    /// A conforming split conserves mass and linear momentum to 1e-12 relative and keeps the mesh
    /// conforming: on a block of jittered crossed triangles moving with an affine motion
    /// (translation, stretch, spin rate), splits in shear of five interior triangles (element 6,
    /// not 5, whose centroid cuts the guards refuse: see
    /// [`refused_centroid_cuts_split_along_a_snapped_cut`]) leave every element a triangle whose
    /// F is the imposed one (1e-9), every intact bond with zero gap, the areas summing to the
    /// block's (1e-12), and more elements than before (each split adds one or two pieces plus
    /// one half per bisected neighbour).
    #[test]
    fn split_conserves_mass_momentum_and_conformity() {
        let splits: Vec<SplitRequest> = [6usize, 37, 66, 90, 121]
            .iter()
            .enumerate()
            .map(|(k, &e)| shear_split(e, 0.4 + 0.9 * k as Real))
            .collect();
        let (sys, n0) = split_affine_block(&splits);
        let el = sys.elements();
        assert!(
            el.len() >= n0 + 2 * splits.len(),
            "{} elements from {n0}",
            el.len()
        );
        let counts = sys.failure().unwrap().counts;
        assert_eq!(counts.refused, 0, "{counts:?}");
        eprintln!(
            "conforming splits: {} elements from {n0}, {} nodes, {} snapped",
            el.len(),
            sys.nodes().unwrap().len(),
            counts.snapped
        );
    }

    /// A split whose centroid cuts the guards refuse goes ahead along a cut snapped onto a
    /// vertex, and conserves as any split does. Element 5 of the affine-moving block of
    /// [`split_conserves_mass_momentum_and_conformity`]: both of its centroid lines (0.4 and
    /// 1.4 rad) would leave a bisected neighbour's half with an angle below the 10° guard. The
    /// split is made (one snapped split counted, no refusal, more elements), mass and momentum
    /// are conserved to 1e-12 relative, the areas sum to the block's (1e-12), every element keeps
    /// the imposed F (1e-9), and the mesh stays conforming (zero gap on every intact bond).
    #[test]
    fn refused_centroid_cuts_split_along_a_snapped_cut() {
        let (sys, n0) = split_affine_block(&[shear_split(5, 0.4)]);
        let counts = sys.failure().unwrap().counts;
        assert_eq!((counts.snapped, counts.refused), (1, 0), "{counts:?}");
        assert!(
            sys.elements().len() > n0,
            "{} elements from {n0}",
            sys.elements().len()
        );
    }

    /// A crack through a mixing cell keeps the stress its elements carry: on a fanned 8 × 4
    /// block of mixing cells under a non-uniform displacement (so a cell's triangles differ in
    /// volumetric strain and the mean is active), breaking one bond inside every cell dissolves
    /// the cells and leaves every element's stress as it was, to 1e-9 of the largest stress,
    /// and the elements' stored energy to 1e-9 relative, for the logarithmic and Biot strains.
    /// (Without the eigenstrain each element's volumetric strain would jump from the cell's
    /// mean to its own: with the logarithmic strain the stresses moved by up to 19% of the
    /// largest and the stored energy rose by 2.3%, 708.2 to 724.7 J/m.)
    #[test]
    fn crack_through_a_mixing_cell_keeps_the_stress() {
        for strain in [StrainMeasure::Log, StrainMeasure::Biot] {
            let cells = mesh::structured_quads(Vec2::zeros(), 2.0, 1.0, 8, 4);
            let m = cells.fanned();
            let mut sys = conforming(
                &m,
                IntegratorParams {
                    strain,
                    ..IntegratorParams::default()
                },
            );
            let size = SizeEffect {
                curve: SizeStrength::Constant,
                ..SizeEffect::default()
            };
            sys.enable_failure(FailureParams::default(), PEAK, size);
            let sizes: Vec<usize> = cells.polygons.iter().map(Vec::len).collect();
            sys.elements_mut().set_cells(&sizes);
            displace(&mut sys, |x| {
                vec2(
                    1e-4 * (3.0 * x.x).sin() * (2.0 * x.y).cos(),
                    2e-4 * x.x * x.x * x.y - 1e-4 * x.y,
                )
            });
            let (e0, _) = sys.compute_forces();
            let before = sys.elements().stress.clone();
            let el = sys.elements();
            let bonds = sys.bonds();
            let mut seen = std::collections::BTreeSet::new();
            let breaks: Vec<u32> = (0..bonds.len())
                .filter(|&k| {
                    let (a, b) = (bonds.a[k] as usize, bonds.b[k] as usize);
                    el.cell[a] == el.cell[b] && seen.insert(el.cell[a])
                })
                .map(|k| k as u32)
                .collect();
            assert_eq!(breaks.len(), 32, "one bond in each cell");
            sys.apply_fracture(&breaks, &[]);
            assert!((0..sys.elements().len()).all(|i| sys.elements().cell[i] == i as u32));
            let (e1, _) = sys.compute_forces();
            let scale = before.iter().map(|s| s.norm()).fold(0.0, Real::max);
            let worst = (0..before.len())
                .map(|i| (sys.elements().stress[i] - before[i]).norm())
                .fold(0.0, Real::max);
            eprintln!(
                "{strain:?}: stress change {:.2e} of the largest, energy {e0:.6e} -> {e1:.6e}",
                worst / scale
            );
            assert!(
                worst <= 1e-9 * scale,
                "{strain:?}: stress moved by {worst:e}"
            );
            assert!(relative(e1, e0) < 1e-9, "{strain:?}: energy {e0} -> {e1}");
        }
    }

    /// Repeated splits next to cracks keep the mesh conforming: on a jittered block of crossed
    /// triangles moving with an affine motion, eight rounds each break every n-th intact bond and
    /// split every element whose centroid lies within 0.3 m of a point (the children and
    /// bisected halves of the rounds before included, the guards refusing what they must): the
    /// cascade of a crack that has not reached a free face. For three zones (centre x = 0.7, 1.0,
    /// 1.1 m; n = 3, 3, 2), after every round every intact bond joins two elements along a common
    /// edge with two shared nodes and no gap (`assert_conforming`), the areas sum to the block's
    /// (1e-12) and the nodes' mass and momentum are the block's (1e-12). (Before the fix each of
    /// the three zones left an intact bond without a shared edge: a broken bond whose far side
    /// kept its longer edge still claimed its old edge index on the near side and hid the intact
    /// bond there, so that neighbour was not bisected and kept a hanging node. The calibrated
    /// B = 1 m case, run past the paper's stop, made 5 such bonds in its first 7 steps of
    /// splitting.)
    #[test]
    fn repeated_splits_beside_cracks_keep_the_mesh_conforming() {
        for (cx, every) in [(0.7, 3), (1.0, 3), (1.1, 2)] {
            let (elements, broken) = split_rounds(vec2(cx, 0.55), every);
            eprintln!(
                "repeated splits at x = {cx}: {elements} elements from 128, {broken} broken bonds"
            );
            assert!(
                broken > 20 && elements > 3 * 128,
                "the rounds made cracks and splits: {broken} broken bonds, {elements} elements"
            );
        }
    }

    /// Eight rounds of breaks and splits around `centre` (see the test above), checking the mesh
    /// after each: (elements, broken bonds) at the end.
    fn split_rounds(centre: Vec2, every: usize) -> (usize, usize) {
        let mesh = mesh::structured_quads(Vec2::zeros(), 2.0, 1.0, 8, 4).fanned_jittered(0.2);
        let mut sys = with_failure(&mesh);
        assert_eq!(sys.elements().len(), 128);
        let b = mat2(1.001, 2e-4, -3e-4, 0.999);
        let bdot = mat2(0.3, -2.0, 1.5, -0.1);
        {
            let nodes = sys.nodes_mut().unwrap();
            for n in 0..nodes.len() {
                let x = nodes.reference[n];
                nodes.x[n] = vec2(0.2, -0.1) + b * x;
                nodes.v[n] = vec2(1.0, 0.5) + bdot * x;
            }
        }
        sys.sync_elements();
        let area0: Real = sys.elements().area.iter().sum();
        let (m0, p0) = totals(&sys);
        for round in 0..8 {
            let el = sys.elements();
            let splits: Vec<SplitRequest> = (0..el.len())
                .filter(|&i| (el.ref_centroid[i] - centre).norm() < 0.3)
                .map(|i| {
                    let a = 0.3 + 0.7 * round as Real + 0.11 * i as Real;
                    let d = |a: Real| vec2(a.cos(), a.sin());
                    SplitRequest {
                        element: i as u32,
                        mode: SplitMode::Shear,
                        directions: (d(a), d(a + 1.2)),
                    }
                })
                .collect();
            // Cracks along mesh lines, whose far sides keep their edges when a split beside
            // them cuts the near side's.
            let bonds = sys.bonds();
            let breaks: Vec<u32> = (0..bonds.len())
                .filter(|&k| {
                    let [p0, p1] = bonds.ends[k];
                    bonds.state[k] == BondState::Intact && ((p0 + p1) * 0.5 - centre).norm() < 0.3
                })
                .step_by(every)
                .map(|k| k as u32)
                .collect();
            sys.apply_fracture(&breaks, &splits);
            // Gaps to 1e-12 m, a 1e-12 fraction of the block: each round places new nodes by
            // the inherited affine map of coordinates of order 1 m, and after eight rounds the
            // smallest pieces are millimetres across, so a bound relative to their size would
            // be below the coordinates' round-off (measured up to 1.5e-14 m).
            assert_conforming(&sys, |_| 1e-12);
            let area: Real = sys.elements().area.iter().sum();
            assert!(relative(area, area0) < 1e-12, "round {round}: area {area}");
            let (m1, p1) = totals(&sys);
            assert!(relative(m1, m0) < 1e-12, "round {round}: mass {m1} vs {m0}");
            assert!(
                (p1 - p0).norm() < 1e-12 * p0.norm(),
                "round {round}: momentum {p1} vs {p0}"
            );
        }
        let broken = (0..sys.bonds().len())
            .filter(|&k| sys.bonds().state[k] != BondState::Intact)
            .count();
        (sys.elements().len(), broken)
    }
}

/// The paper's scene on the conforming continuum (B = 1 m, the 60 m layer, mixed cells, jitter
/// 0.2, logarithmic strain, density 5), elastic, undamped, for 0.05 s (5 mm of penetration). Claims:
/// the run finishes with every history value finite and a positive force; the energy balance
/// error is below 0.5% at every row (the bonded scene's test allows 2%); the contact never
/// creates more than 1% of the work. Prints the mean pressure at 10 ms, where the bonded mixed
/// cells give 1.676 MPa (README), for the note.
#[test]
fn paper_scene_conforming_elastic_run_closes_energy_balance() {
    let mut scene = Scene::paper(1.0).elastic();
    scene.mesh.cells = solver::Cells::Mixed;
    scene.mesh.jitter = 0.2;
    scene.mesh.density = 5.0;
    scene.numerics.strain = solver::StrainMeasure::Log;
    scene.mesh.continuum = solver::Continuum::Conforming;
    scene.run.end_time = 0.05;
    let mut sim = Simulation::new(&scene).unwrap();
    let out = sim.run(&mut solver::observer::Silent);
    assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
    let last = *out.history.last().unwrap();
    assert!(last.force > 0.0 && last.external_work > 0.0, "{last:?}");
    let at_10ms = out
        .history
        .iter()
        .min_by(|a, b| (a.time - 0.01).abs().total_cmp(&(b.time - 0.01).abs()))
        .unwrap();
    let worst = out
        .history
        .iter()
        .map(|r| r.balance_error)
        .fold(0.0, Real::max);
    eprintln!(
        "conforming paper scene: {} elements, {} steps of {:.3e} s, p(10 ms) = {:.4} MPa, p(50 ms) = {:.4} MPa, worst balance error {worst:.2e}",
        out.counters.elements_start,
        out.counters.steps,
        out.counters.dt,
        at_10ms.pressure / 1e6,
        last.pressure / 1e6
    );
    for r in &out.history {
        assert!(r.time.is_finite() && r.pressure.is_finite() && r.balance_error.is_finite());
        assert!(
            r.balance_error < 0.005,
            "balance {} at t = {}",
            r.balance_error,
            r.time
        );
        assert!(
            r.friction >= -0.01 * r.external_work.abs(),
            "contact created energy at t = {}",
            r.time
        );
    }
}

/// A conforming continuum needs triangles: square cells on the default (conforming) continuum are
/// refused, naming `mesh.cells` and saying that squares need the bonded continuum; squares on the
/// bonded continuum are accepted.
#[test]
fn conforming_squares_are_refused() {
    let mut scene = Scene::paper(1.0);
    scene.mesh.cells = solver::Cells::Squares;
    let err = scene.validate().unwrap_err();
    assert_eq!(err.field, "mesh.cells", "{err}");
    assert!(err.to_string().contains("bonded"), "{err}");
    scene.mesh.continuum = solver::Continuum::Bonded;
    scene.validate().unwrap();
}

/// Claim: a scene with no `[mesh]` or `[numerics]` keys, and every `paper-b*` preset, is the
/// continuum that flows: mixed crossed triangles with fan vertices jittered by 0.2 on one conforming
/// mesh, logarithmic strain (the calibrated preset's continuum); `bonded_squares` gives back the
/// locking option. Exact equality of the enum fields.
#[test]
fn the_default_scene_is_the_conforming_mixed_continuum() {
    let mut scenes = vec![Scene::default()];
    scenes.extend(Scene::PRESETS.iter().map(|p| Scene::preset(p).unwrap()));
    for s in &scenes {
        assert_eq!(s.mesh.continuum, solver::Continuum::Conforming);
        assert_eq!(s.mesh.cells, solver::Cells::Mixed);
        assert_eq!(s.mesh.jitter, 0.2);
        assert_eq!(s.numerics.strain, StrainMeasure::Log);
        s.validate().unwrap();
    }
    let old = Scene::default().bonded_squares();
    assert_eq!(old.mesh.continuum, solver::Continuum::Bonded);
    assert_eq!(old.mesh.cells, solver::Cells::Squares);
    assert_eq!(old.numerics.strain, StrainMeasure::Biot);
    old.validate().unwrap();
}
