//! Verification of the elastic discrete-element core against analytic values and conservation laws.
//!
//! Each test is one physical claim; its doc comment states the claim, the reference value and the
//! tolerance. Numbers the closing note quotes are printed with `--nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::element::{FIX_X, FIX_Y};
use solver::math::{Mat2, Real, Vec2, mat2, rotation, vec2};
use solver::mesh;
use solver::{BondParams, Damping, Halt, IntegratorParams, Status, StrainMeasure, Support, System};

mod common;
use common::{ICE, on_x, on_y, relative, relax, worst_energy_drift};

fn system(mesh: &solver::Mesh, bond: BondParams, integ: IntegratorParams) -> System {
    System::new(mesh, ICE, bond, integ)
}

/// Consistency: an affine field `x = a + B X` imposed on the irregular bonded mesh (squares,
/// triangles, 5- and 6-gons with hanging vertices) gives zero gaps at every bond Gauss point
/// (|g| < 1e-12 · element size) and, in every element, corotated stress equal to `C : ε` with
/// `ε = sym(U) − I` of B, to 1e-9 relative. A rigid rotation of 90° gives zero stress (|σ| < 1e-9 E).
#[test]
fn affine_field_gives_zero_gaps_and_exact_stress() {
    let mesh = mesh::irregular_hanging(vec2(0.3, -0.2), 0.5, 7, 5);
    let biot = IntegratorParams {
        strain: StrainMeasure::Biot,
        ..IntegratorParams::default()
    };
    let mut sys = system(&mesh, BondParams::default(), biot);
    let strain = mat2(2e-4, -7e-5, -7e-5, -1.3e-4);
    let rot = rotation(0.4);
    let b = rot * (Mat2::identity() + strain);
    let (a, adot) = (vec2(0.7, -1.1), Vec2::zeros());
    for i in 0..sys.elements().len() {
        sys.elements_mut()
            .set_affine(i, &a, &b, &adot, &Mat2::zeros());
    }
    sys.compute_forces();
    for k in 0..sys.bonds().len() {
        for q in 0..2 {
            let (g, _) = sys.bonds().gap(k, q, sys.elements());
            let h = sys.elements().size[sys.bonds().a[k] as usize];
            assert!(g.norm() < 1e-12 * h, "bond {k}: gap {g:?}");
        }
    }
    let expected = ICE.stress(&strain);
    for i in 0..sys.elements().len() {
        let err = (sys.elements().stress[i] - expected).norm() / expected.norm();
        assert!(err < 1e-9, "element {i}: stress error {err:e}");
    }

    let quarter = rotation(std::f64::consts::FRAC_PI_2);
    for i in 0..sys.elements().len() {
        sys.elements_mut()
            .set_affine(i, &a, &quarter, &adot, &Mat2::zeros());
    }
    sys.compute_forces();
    for i in 0..sys.elements().len() {
        let s = sys.elements().stress[i].norm();
        assert!(
            s < 1e-9 * ICE.young,
            "element {i}: stress {s:e} Pa under rigid rotation"
        );
    }
}

/// Static patch test: a bonded block of rectangles of five different widths and four heights,
/// on rollers at x = 0 and y = 0, loaded by σ_xx = 1 MPa on the right and σ_yy = −0.5 MPa on top,
/// relaxed with local damping to rest. Every element's stress equals the applied state within 1e-6
/// relative (of |σ|), and every bond's opening equals σ_nn h / p_b within 1e-6 relative.
#[test]
fn patch_test_uniform_stress_and_bond_openings() {
    let xs = [0.0, 0.3, 1.0, 1.2, 2.0, 3.0];
    let ys = [0.0, 0.5, 0.6, 1.4, 2.0];
    let mesh = mesh::graded_rectangles(&xs, &ys);
    // Biot strain, whose corotated stress is the applied one exactly (the logarithmic strain's
    // stress measure differs from it at O(ε) = 1e-4 here).
    let integ = IntegratorParams {
        damping: Damping::Local { alpha: 0.8 },
        strain: StrainMeasure::Biot,
        ..IntegratorParams::default()
    };
    let mut sys = system(&mesh, BondParams::default(), integ);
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
    sys.load(on_x(3.0), vec2(sx, 0.0));
    sys.load(on_y(2.0), vec2(0.0, sy));
    let steps = relax(&mut sys, 1e-20, 200_000);
    sys.compute_forces();
    let applied = mat2(sx, 0.0, 0.0, sy);
    let mut worst: Real = 0.0;
    for i in 0..sys.elements().len() {
        worst = worst.max((sys.elements().global_stress(i) - applied).norm() / applied.norm());
    }
    eprintln!("patch test: {steps} steps, worst stress error {worst:.2e}");
    assert!(worst < 1e-6, "stress error {worst:e}");
    let pb = sys.bond_penalty();
    for k in 0..sys.bonds().len() {
        let n = -solver::math::perp(&sys.bonds().edge[k]).normalize();
        let snn = n.dot(&(applied * n));
        for q in 0..2 {
            let (dn, _) = sys.bonds().opening(k, q, sys.elements());
            let expected = snn * sys.bonds().h[k] / pb;
            assert!(
                relative(dn, expected) < 1e-6,
                "bond {k}: opening {dn:e}, expected {expected:e}"
            );
        }
    }
}

/// On the irregular mesh with hanging vertices a uniform stress is not exactly representable with
/// penalty bonds (the bond gaps are incompatible around a hanging vertex), so the patch test holds
/// only as p_b → ∞. Claim: the worst stress error is asymptotically first order in 1/p_b — the
/// observed order log2(e(p)/e(2p)) over p_b = 50…800 E rises monotonically and exceeds 0.9 for the
/// last doubling — and at the default penalty the error is below M/p_b (3.2%).
#[test]
fn patch_test_with_hanging_vertices_converges_with_penalty() {
    let mesh = mesh::irregular_hanging(Vec2::zeros(), 0.5, 6, 4);
    let mut errors = Vec::new();
    for factor in [50.0, 100.0, 200.0, 400.0, 800.0] {
        let integ = IntegratorParams {
            damping: Damping::Local { alpha: 0.8 },
            ..IntegratorParams::default()
        };
        let bond = BondParams {
            penalty_factor: factor,
            ..BondParams::default()
        };
        let mut sys = system(&mesh, bond, integ);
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
        sys.load(on_x(3.0), vec2(1.0e6, 0.0));
        relax(&mut sys, 1e-22, 2_000_000);
        sys.compute_forces();
        let applied = mat2(1.0e6, 0.0, 0.0, 0.0);
        let worst = (0..sys.elements().len())
            .map(|i| (sys.elements().global_stress(i) - applied).norm() / applied.norm())
            .fold(0.0, Real::max);
        eprintln!("hanging-vertex patch test, p_b = {factor} E: worst stress error {worst:.3e}");
        errors.push(worst);
    }
    let m_over_pb = ICE.p_wave_modulus() / (50.0 * ICE.young);
    assert!(
        errors[0] < m_over_pb,
        "error {:e} at the default penalty",
        errors[0]
    );
    let orders: Vec<Real> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("observed orders in 1/p_b: {orders:.3?}");
    assert!(orders.windows(2).all(|w| w[1] > w[0]), "orders {orders:?}");
    assert!(orders[orders.len() - 1] > 0.9, "orders {orders:?}");
}

/// Front arrival in a long bar in one-dimensional strain (every element keeps u_y = 0), under a
/// step traction at x = 0. The half-amplitude point of the particle-velocity front moves at the
/// long-wave speed of the bonded chain, sqrt(M_app/ρ) with 1/M_app = 1/M + 1/p_b, within 1%; at
/// the default penalty that is within 3% of sqrt(M/ρ) = 2475 m/s. Also prints how the error and
/// the stable step move with the penalty, and asserts both fall monotonically as it rises.
#[test]
fn p_wave_speed_in_bonded_bar() {
    let c_p = ICE.p_wave_speed();
    let mut rows = Vec::new();
    for factor in [10.0, 20.0, 50.0, 100.0, 200.0] {
        let (c, dt) = bar_wave_speed(factor);
        let m_app = 1.0 / (1.0 / ICE.p_wave_modulus() + 1.0 / (factor * ICE.young));
        let c_app = (m_app / ICE.density).sqrt();
        eprintln!(
            "p_b = {factor:>5} E: c = {c:7.1} m/s, error vs sqrt(M/rho) {:+.2}%, vs series {:+.2}%, dt = {dt:.3e} s",
            100.0 * (c / c_p - 1.0),
            100.0 * (c / c_app - 1.0)
        );
        assert!(
            relative(c, c_app) < 0.01,
            "p_b = {factor} E: c = {c}, series value {c_app}"
        );
        rows.push((factor, c, dt));
    }
    let default = rows
        .iter()
        .find(|r| r.0 == BondParams::default().penalty_factor)
        .unwrap();
    assert!(
        relative(default.1, c_p) < 0.03,
        "default penalty: c = {}",
        default.1
    );
    for w in rows.windows(2) {
        assert!(
            (w[1].1 - c_p).abs() < (w[0].1 - c_p).abs(),
            "error must fall with penalty"
        );
        assert!(w[1].2 < w[0].2, "time step must fall with penalty");
    }
}

/// Measures the front speed in a 400-element bar; returns (speed, time step).
fn bar_wave_speed(penalty_factor: Real) -> (Real, Real) {
    let (n, h) = (400usize, 0.05);
    let mesh = mesh::structured_quads(Vec2::zeros(), n as Real * h, h, n, 1);
    let bond = BondParams {
        penalty_factor,
        ..BondParams::default()
    };
    let mut sys = system(&mesh, bond, IntegratorParams::default());
    sys.elements_mut().fixity.fill(FIX_Y);
    let sigma = 1.0e5;
    sys.load(on_x(0.0), vec2(sigma, 0.0));
    let dt = sys.time_step();
    // Receivers at 1/4 and 3/4 of the bar; front velocity amplitude v = σ/(ρ c).
    let receivers = [n / 4, 3 * n / 4];
    let m_app = 1.0 / (1.0 / ICE.p_wave_modulus() + 1.0 / (penalty_factor * ICE.young));
    let half = 0.5 * sigma / (ICE.density * (m_app / ICE.density).sqrt());
    let mut arrival = [None; 2];
    let mut prev = [0.0; 2];
    while arrival[1].is_none() {
        sys.step().unwrap();
        for (r, &e) in receivers.iter().enumerate() {
            let v = sys.elements().v[e].x;
            if arrival[r].is_none() && v >= half {
                // Velocities live at half steps: v is at t − dt/2.
                let frac = (half - prev[r]) / (v - prev[r]);
                arrival[r] = Some(sys.time() - dt * (1.5 - frac));
            }
            prev[r] = v;
        }
    }
    let dx =
        sys.elements().ref_centroid[receivers[1]].x - sys.elements().ref_centroid[receivers[0]].x;
    (dx / (arrival[1].unwrap() - arrival[0].unwrap()), dt)
}

/// Uniaxial confined compression: a 4 × 12 bonded block, every element with u_x = 0, fixed at the
/// base, loaded by 1 MPa on top and relaxed. Per column there are as many bonds (11 interior + 1 to
/// the base) as elements, so the apparent modulus is the series value 1/(1/M + 1/p_b) exactly;
/// claim within 1%. At the default penalty it is within 5% of M = 5.617 GPa.
#[test]
fn confined_compression_apparent_stiffness() {
    let (w, hgt, nx, ny) = (0.4, 1.2, 4, 12);
    let mesh = mesh::structured_quads(Vec2::zeros(), w, hgt, nx, ny);
    let integ = IntegratorParams {
        damping: Damping::Local { alpha: 0.8 },
        ..IntegratorParams::default()
    };
    let mut sys = system(&mesh, BondParams::default(), integ);
    sys.elements_mut().fixity.fill(FIX_X);
    sys.support(on_y(0.0), Support::Fixed);
    let sigma = 1.0e6;
    sys.load(on_y(hgt), vec2(0.0, -sigma));
    relax(&mut sys, 1e-20, 200_000);
    let top: Vec<_> = sys
        .boundary_edges()
        .iter()
        .filter(|e| on_y(hgt)(e))
        .copied()
        .collect();
    let u_top: Real = top
        .iter()
        .map(|e| {
            let mid = 0.5 * (e.p0 + e.p1);
            sys.elements().place(e.element as usize, &mid).y - mid.y
        })
        .sum::<Real>()
        / top.len() as Real;
    let apparent = sigma / (-u_top / hgt);
    let m = ICE.p_wave_modulus();
    let series = 1.0 / (1.0 / m + 1.0 / sys.bond_penalty());
    eprintln!(
        "confined compression: apparent {apparent:.4e} Pa, series {series:.4e} Pa ({:+.3}%), M = {m:.4e} Pa ({:+.2}%)",
        100.0 * (apparent / series - 1.0),
        100.0 * (apparent / m - 1.0)
    );
    assert!(relative(apparent, series) < 0.01);
    assert!(relative(apparent, m) < 0.05);
}

/// A bonded 10 × 10 block on a fixed base, released from a uniform 1e-4 vertical stretch.
fn vibrating_block(integ: IntegratorParams) -> System {
    let mesh = mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, 10, 10);
    let mut sys = system(&mesh, BondParams::default(), integ);
    sys.support(on_y(0.0), Support::Fixed);
    let stretch = mat2(1.0, 0.0, 0.0, 1.0 + 1e-4);
    for i in 0..sys.elements().len() {
        sys.elements_mut()
            .set_affine(i, &Vec2::zeros(), &stretch, &Vec2::zeros(), &Mat2::zeros());
    }
    sys
}

/// Energy conservation: the undamped vibrating block keeps KE + PE within 0.5% of its initial value
/// at every one of 20,000 steps.
#[test]
fn undamped_vibration_conserves_energy() {
    let mut sys = vibrating_block(IntegratorParams {
        energy_interval: 1,
        ..IntegratorParams::default()
    });
    let worst = worst_energy_drift(&mut sys, 20_000);
    eprintln!("undamped vibration: worst relative energy drift {worst:.2e} over 20000 steps");
    assert!(worst < 0.005);
}

/// Energy balance with damping: for mass-proportional (α = 200 /s) and local (α = 0.3) damping,
/// KE + PE + D − W stays within 1% of its initial value over 20,000 steps, while damping removes
/// most of the energy (claim: more than half).
#[test]
fn damped_vibration_balances_energy() {
    for damping in [
        Damping::MassProportional { alpha: 200.0 },
        Damping::Local { alpha: 0.3 },
    ] {
        let mut sys = vibrating_block(IntegratorParams {
            damping,
            ..IntegratorParams::default()
        });
        sys.run(20_000).unwrap();
        let (_, max_error) = sys.energy_error();
        let e = sys.energies();
        eprintln!(
            "{damping:?}: max balance error {max_error:.2e}, dissipated {:.3e} of {:.3e} J/m",
            e.damping,
            e.damping + e.mechanical()
        );
        assert!(max_error < 0.01, "{damping:?}: balance error {max_error:e}");
        assert!(
            e.damping > e.mechanical(),
            "{damping:?} dissipated too little"
        );
    }
}

/// Rigid motion: the irregular mesh's elements, unbonded, given the rigid velocity field of the
/// block (translation plus spin ω = 50 rad/s about its centre), keep total linear and angular
/// momentum to 1e-9 relative over 20,000 steps. Each element spins about its own centroid and the
/// only strain it develops is centrifugal: its time-averaged corotated stress equals the static
/// value `σ' = ω² J_geo ρ / A` (J_geo the geometric second moment) within 2% (the averaging window
/// covers many breathing periods; the breathing amplitude equals the static value).
#[test]
fn rigid_motion_conserves_momentum_with_centrifugal_strain_only() {
    let mesh = mesh::irregular_hanging(Vec2::zeros(), 0.5, 4, 4);
    let mut sys = system(&mesh, BondParams::default(), IntegratorParams::default());
    sys.remove_bonds();
    let omega = 50.0;
    let (vel, centre) = (vec2(3.0, -2.0), vec2(1.0, 1.0));
    let spin = mat2(0.0, -omega, omega, 0.0);
    for i in 0..sys.elements().len() {
        // x = centre + (X − centre), ẋ = vel + W (X − centre)
        let adot = vel - spin * centre;
        sys.elements_mut()
            .set_affine(i, &Vec2::zeros(), &Mat2::identity(), &adot, &spin);
    }
    let (p0, l0) = (sys.momentum(), sys.angular_momentum());
    let n = sys.elements().len();
    let mut mean = vec![Mat2::zeros(); n];
    let steps = 20_000;
    for _ in 0..steps {
        sys.step().unwrap();
        for (i, m) in mean.iter_mut().enumerate() {
            *m += sys.elements().stress[i] / steps as Real;
        }
    }
    let (p1, l1) = (sys.momentum(), sys.angular_momentum());
    assert!(
        (p1 - p0).norm() < 1e-9 * p0.norm(),
        "momentum {p0:?} -> {p1:?}"
    );
    assert!(relative(l1, l0) < 1e-9, "angular momentum {l0} -> {l1}");
    let mut worst: Real = 0.0;
    for (i, m) in mean.iter().enumerate() {
        let j_geo = sys.elements().inertia[i] / ICE.density;
        let expected = j_geo * (omega * omega * ICE.density / sys.elements().area[i]);
        worst = worst.max((m - expected).norm() / expected.norm());
    }
    eprintln!(
        "rigid motion: time {:.3e} s, worst centrifugal stress error {worst:.2e}",
        sys.time()
    );
    assert!(worst < 0.02, "centrifugal stress error {worst}");
}

/// Stability: the vibrating block at a time-step safety factor of 0.9 stays bounded over 5,000
/// steps (energy within 0.5%); at 1.5 the solver stops with a diverged status, with every reported
/// energy finite (no NaN reaches the results).
#[test]
fn time_step_beyond_critical_is_reported_diverged() {
    let mut stable = vibrating_block(IntegratorParams {
        safety_factor: 0.9,
        ..IntegratorParams::default()
    });
    stable.run(5_000).unwrap();
    assert!(stable.energy_error().1 < 0.005);

    let mut unstable = vibrating_block(IntegratorParams {
        safety_factor: 1.5,
        ..IntegratorParams::default()
    });
    let halt = unstable.run(5_000).unwrap_err();
    eprintln!("safety 1.5: {halt}");
    assert_eq!(halt.status(), Status::Diverged);
    assert!(matches!(
        halt,
        Halt::EnergyGrowth { .. } | Halt::NonFinite { .. } | Halt::EnergyBalance { .. }
    ));
    let e = unstable.energies();
    assert!(e.kinetic.is_finite() && e.elastic_bonds.is_finite() && e.elastic_elements.is_finite());
}

/// The time-step estimate is close to critical: the largest stable fixed factor lies between 0.95
/// and 1.05 of the estimate's 2/ω_max. Checked by running at factors 0.97 (stable, 5,000 steps) and
/// 1.05 (diverged) on the irregular mesh with hanging vertices.
#[test]
fn time_step_estimate_is_tight() {
    let mesh = mesh::irregular_hanging(Vec2::zeros(), 0.5, 6, 6);
    let make = |factor| {
        let mut sys = system(
            &mesh,
            BondParams::default(),
            IntegratorParams {
                safety_factor: factor,
                ..IntegratorParams::default()
            },
        );
        sys.support(on_y(0.0), Support::Fixed);
        for i in 0..sys.elements().len() {
            let b = mat2(1.0, 1e-5, 0.0, 1.0 + 1e-4);
            sys.elements_mut()
                .set_affine(i, &Vec2::zeros(), &b, &Vec2::zeros(), &Mat2::zeros());
        }
        sys
    };
    assert!(make(0.97).run(5_000).is_ok());
    assert!(make(1.05).run(5_000).is_err());
}

/// Distortion tracking shrinks the step in proportion to the smallest deformed element: on a
/// fanned 4 × 4 block (crossed triangles, the limit-load cells), a simple shear γ = 0.8 imposed
/// on every element cuts the step by exactly `min A det F / longest deformed edge` over
/// `min A / longest edge` (computed here from the mesh; 1e-12 relative; about 0.53 for the
/// crossed triangles). Undoing the shear leaves the step where it is (it never grows); a shear
/// that flattens the triangles below 1% of their measure reports a sliver and leaves the step;
/// and a system without `track_distortion` keeps its step through the same steps.
#[test]
fn distortion_tracking_scales_the_step() {
    let mesh = mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, 4, 4).fanned();
    let shear = mat2(1.0, 0.8, 0.0, 1.0);
    let measure = |f: &Mat2| {
        (0..mesh.len())
            .map(|i| {
                let p = mesh.polygon(i);
                let longest = (0..p.len())
                    .map(|k| (f * (p[(k + 1) % p.len()] - p[k])).norm())
                    .fold(0.0, Real::max);
                solver::geometry::signed_area(&p) * f.determinant() / longest
            })
            .fold(Real::INFINITY, Real::min)
    };
    let expected = measure(&shear) / measure(&Mat2::identity());
    let shear_all = |sys: &mut System, f: &Mat2| {
        for i in 0..sys.elements().len() {
            sys.elements_mut()
                .set_affine(i, &Vec2::zeros(), f, &Vec2::zeros(), &Mat2::zeros());
        }
    };
    let mut sys = system(&mesh, BondParams::default(), IntegratorParams::default());
    let dt0 = sys.time_step();
    shear_all(&mut sys, &shear);
    assert_eq!(sys.track_distortion(), None);
    let dt1 = sys.time_step();
    eprintln!("distortion tracking: step ratio {:.4}", dt1 / dt0);
    assert!(
        relative(dt1 / dt0, expected) < 1e-12,
        "{} vs {expected}",
        dt1 / dt0
    );
    shear_all(&mut sys, &Mat2::identity());
    assert_eq!(sys.track_distortion(), None);
    assert_eq!(sys.time_step(), dt1);
    // Sheared flat (γ = 300: every measure below 1% of its reference), an element is a sliver:
    // it is reported and the step does not follow it.
    shear_all(&mut sys, &mat2(1.0, 300.0, 0.0, 1.0));
    assert!(sys.track_distortion().is_some());
    assert_eq!(sys.time_step(), dt1);

    let step_ratio = |track: bool| {
        let mut sys = system(
            &mesh,
            BondParams::default(),
            IntegratorParams {
                track_distortion: track,
                ..IntegratorParams::default()
            },
        );
        let dt0 = sys.time_step();
        shear_all(&mut sys, &mat2(1.0, 0.05, 0.0, 1.0));
        sys.run(20).unwrap();
        sys.time_step() / dt0
    };
    assert_eq!(step_ratio(false), 1.0);
    assert!(step_ratio(true) < 1.0);
}

/// The fanned mesh of a mesh with hanging vertices (squares, pentagons, hexagons): the triangles
/// cover the same area (to 1e-12 relative), every original shared edge piece is still shared and
/// every original boundary edge is still a boundary edge (the same counts, plus one shared edge
/// per fan spoke), and every triangle is counter-clockwise with positive area, with and without
/// the largest jitter (0.25).
#[test]
fn fanned_mesh_keeps_area_and_edges() {
    let m = mesh::irregular_hanging(Vec2::zeros(), 0.5, 4, 3);
    let area: Real = (0..m.len())
        .map(|i| solver::geometry::signed_area(&m.polygon(i)))
        .sum();
    let spokes: usize = m.polygons.iter().map(Vec::len).sum();
    for jitter in [0.0, 0.25] {
        let f = m.fanned_jittered(jitter);
        assert_eq!(f.len(), spokes);
        let fan_area: Real = (0..f.len())
            .map(|i| {
                let a = solver::geometry::signed_area(&f.polygon(i));
                assert!(a > 0.0, "triangle {i} inverted at jitter {jitter}");
                a
            })
            .sum();
        assert!(relative(fan_area, area) < 1e-12);
        assert_eq!(f.shared_edges().len(), m.shared_edges().len() + spokes);
        assert_eq!(f.boundary_edges().len(), m.boundary_edges().len());
    }
}

/// The mixed discretisation is a consistent energy: on a fanned 8 × 8 block whose cells mix
/// their volumetric strain, released undamped from a non-uniform state (each triangle stretched
/// by 1e-4 · (1 + ½ sin i) vertically and sheared, so the triangles of a cell differ and the mixing
/// is active), KE + PE stays within 0.5% of its initial value at every one of 20,000 steps, with
/// the logarithmic strain. A force that were not the energy's derivative would drift.
#[test]
fn mixed_cells_conserve_energy() {
    let cells = mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, 8, 8);
    let m = cells.fanned();
    let mut sys = system(
        &m,
        BondParams::default(),
        IntegratorParams {
            energy_interval: 1,
            strain: solver::StrainMeasure::Log,
            ..IntegratorParams::default()
        },
    );
    let sizes: Vec<usize> = cells.polygons.iter().map(Vec::len).collect();
    sys.elements_mut().set_cells(&sizes);
    sys.support(on_y(0.0), Support::Fixed);
    for i in 0..sys.elements().len() {
        let s = 1e-4 * (1.0 + 0.5 * (i as Real).sin());
        let b = mat2(1.0 - 0.3 * s, 0.5 * s, 0.2 * s, 1.0 + s);
        sys.elements_mut()
            .set_affine(i, &Vec2::zeros(), &b, &Vec2::zeros(), &Mat2::zeros());
    }
    let worst = worst_energy_drift(&mut sys, 20_000);
    eprintln!("mixed cells: worst relative energy drift {worst:.2e} over 20000 steps");
    assert!(worst < 0.005);
}

/// Consistency of the logarithmic strain with mixing: a uniform stretch `U = diag(1.02, 0.97)`
/// rotated by 0.4 rad, imposed on every triangle of a mixing fanned block, gives in every element
/// the corotated stress `C : ln U` to 1e-9 relative (the cell mean of a uniform strain is itself).
#[test]
fn mixed_cells_uniform_log_strain_gives_exact_stress() {
    let cells = mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, 4, 4);
    let m = cells.fanned();
    let mut sys = system(
        &m,
        BondParams::default(),
        IntegratorParams {
            strain: solver::StrainMeasure::Log,
            ..IntegratorParams::default()
        },
    );
    let sizes: Vec<usize> = cells.polygons.iter().map(Vec::len).collect();
    sys.elements_mut().set_cells(&sizes);
    let u = mat2(1.02, 0.0, 0.0, 0.97);
    let b = rotation(0.4) * u;
    for i in 0..sys.elements().len() {
        sys.elements_mut()
            .set_affine(i, &Vec2::zeros(), &b, &Vec2::zeros(), &Mat2::zeros());
    }
    sys.compute_forces();
    let eps = mat2(1.02_f64.ln(), 0.0, 0.0, 0.97_f64.ln());
    let want = ICE.stress(&eps);
    for i in 0..sys.elements().len() {
        let got = sys.elements().stress[i];
        assert!(
            (got - want).norm() < 1e-9 * want.norm(),
            "{i}: {got} vs {want}"
        );
    }
}
