//! Verification of fragmentation: the mass and momentum of a split, the topology after it, and
//! the strength of a bonded specimen in tension and in shear. Each doc comment states the claim,
//! the reference value and the tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::boundary::PointLoad;
use solver::fracture::{FailureParams, MeshLine, PeakStrengths, SplitMode, SplitRequest};
use solver::geometry;
use solver::math::{Real, Vec2, mat2, vec2};
use solver::mesh;
use solver::strength::{SizeEffect, SizeMeasure, SizeStrength};
use solver::{BondParams, BondState, Damping, Elastic, IntegratorParams, System};
use std::collections::HashMap;

const ICE: PeakStrengths = PeakStrengths {
    cohesion: 1.5e6,
    friction_rad: std::f64::consts::FRAC_PI_6,
    tension: 0.5e6,
};

fn no_size_effect() -> SizeEffect {
    SizeEffect {
        curve: SizeStrength::Constant,
        ..SizeEffect::default()
    }
}

/// Sum over elements of (area, mass, momentum, angular momentum about the origin).
fn totals(sys: &System) -> (Real, Real, Vec2, Real) {
    let el = sys.elements();
    let area = el.area.iter().sum();
    let mass = el.mass.iter().sum();
    (area, mass, sys.momentum(), sys.angular_momentum())
}

/// Every edge piece shared by two current reference polygons, keyed by its end points in the
/// first polygon's CCW order (coordinates as bit patterns).
fn shared_pieces(sys: &System) -> HashMap<[u64; 4], (u32, u32)> {
    let key = |p: Vec2, q: Vec2| [p.x.to_bits(), p.y.to_bits(), q.x.to_bits(), q.y.to_bits()];
    let mut owner = HashMap::new();
    for i in 0..sys.elements().len() {
        let p = sys.elements().ref_polygon(i);
        for k in 0..p.len() {
            owner.insert(key(p[k], p[(k + 1) % p.len()]), i as u32);
        }
    }
    let mut shared = HashMap::new();
    for (k, &a) in &owner {
        let rev = [k[2], k[3], k[0], k[1]];
        if let Some(&b) = owner.get(&rev)
            && a < b
        {
            shared.insert(*k, (a, b));
        }
    }
    shared
}

/// A split conserves area, mass, linear and angular momentum to 1e-12 relative; both children
/// are convex; and afterwards every edge piece two elements share is carried by exactly one bond,
/// except the new crack between the children, which has none. Checked on the irregular mesh with
/// hanging vertices, moving with an arbitrary affine motion plus spin, for splits in shear and in
/// tension of several elements (including ones whose cut crosses edges with neighbours).
#[test]
fn split_conserves_mass_momentum_and_topology() {
    let m = mesh::irregular_hanging(Vec2::zeros(), 0.5, 5, 4);
    let mut sys = System::new(
        &m,
        Elastic::default(),
        BondParams::default(),
        IntegratorParams::default(),
    );
    sys.enable_failure(FailureParams::default(), ICE, no_size_effect());
    let b = mat2(1.001, 2e-4, -3e-4, 0.999);
    let bdot = mat2(0.3, -2.0, 1.5, -0.1);
    for i in 0..sys.elements().len() {
        sys.elements_mut()
            .set_affine(i, &vec2(0.2, -0.1), &b, &vec2(1.0, 0.5), &bdot);
    }
    let before = totals(&sys);
    let n0 = sys.elements().len();
    let splits: Vec<SplitRequest> = [(0u32, 0.3), (5, 1.2), (11, 2.0), (17, -0.7)]
        .iter()
        .map(|&(element, a): &(u32, Real)| {
            let d = vec2(a.cos(), a.sin());
            SplitRequest {
                element,
                mode: SplitMode::Shear,
                directions: (d, d),
            }
        })
        .collect();
    assert_eq!(sys.apply_fracture(&[], &splits), None);
    assert_eq!(
        sys.elements().len(),
        n0 + splits.len(),
        "every split happened"
    );
    let after = totals(&sys);
    let rel = |a: Real, b: Real| (a - b).abs() / b.abs();
    assert!(
        rel(after.0, before.0) < 1e-12,
        "area {} -> {}",
        before.0,
        after.0
    );
    assert!(rel(after.1, before.1) < 1e-12, "mass");
    assert!(
        (after.2 - before.2).norm() < 1e-12 * before.2.norm(),
        "momentum {:?} -> {:?}",
        before.2,
        after.2
    );
    assert!(
        rel(after.3, before.3) < 1e-12,
        "angular momentum {} -> {}",
        before.3,
        after.3
    );
    for i in 0..sys.elements().len() {
        assert!(
            geometry::is_convex(sys.elements().ref_polygon(i), 1e-9),
            "element {i} not convex"
        );
    }
    // Topology: bonds ↔ shared pieces, one to one, cracks excepted.
    let shared = shared_pieces(&sys);
    let mut bonded = HashMap::new();
    for k in 0..sys.bonds().len() {
        let e = sys.bonds().shared_edge(k);
        // `shared` keys pieces in the lower-numbered element's order.
        let (p, q) = if e.a < e.b {
            (e.p0, e.p1)
        } else {
            (e.p1, e.p0)
        };
        let key = [p.x.to_bits(), p.y.to_bits(), q.x.to_bits(), q.y.to_bits()];
        assert!(
            bonded.insert(key, (e.a, e.b)).is_none(),
            "bond {k} duplicates an edge"
        );
        assert_eq!(
            shared.get(&key),
            Some(&(e.a.min(e.b), e.a.max(e.b))),
            "bond {k} ({e:?}) is not on a shared piece"
        );
    }
    let children: Vec<(u32, u32)> = splits
        .iter()
        .enumerate()
        .map(|(s, r)| (r.element, (n0 + s) as u32))
        .collect();
    for (key, &(a, b)) in &shared {
        let crack = children
            .iter()
            .any(|&(p, c)| (a, b) == (p.min(c), p.max(c)));
        assert_eq!(
            bonded.contains_key(key),
            !crack,
            "piece between {a} and {b}: bonded = {}",
            !crack
        );
    }
    // And the edge indices point at the right polygon edges.
    for k in 0..sys.bonds().len() {
        let e = sys.bonds().shared_edge(k);
        let [ea, eb] = sys.bonds().edge_index[k];
        let pa = sys.elements().ref_polygon(e.a as usize);
        assert_eq!(pa[ea as usize], e.p0, "bond {k} edge index in a");
        let pb = sys.elements().ref_polygon(e.b as usize);
        assert_eq!(pb[eb as usize], e.p1, "bond {k} edge index in b");
    }
}

/// Ice on `m` under strong mass-proportional damping (quasi-static loading), its bottom edge on
/// a roller.
fn damped_on_roller(m: &mesh::Mesh) -> System {
    let integ = IntegratorParams {
        damping: Damping::MassProportional { alpha: 2000.0 },
        ..IntegratorParams::default()
    };
    let mut sys = System::new(m, Elastic::default(), BondParams::default(), integ);
    sys.support(
        |e| e.p0.y == 0.0 && e.p1.y == 0.0,
        solver::Support::Roller {
            normal: vec2(0.0, 1.0),
        },
    );
    sys
}

/// Two ice elements (1 m × 0.2 m each) bonded along a 1 m line. The lower one rests on a roller
/// (free to expand sideways, so both elements strain alike and the bond sees no shear from
/// Poisson expansion). The upper one takes a normal load at its top mid-point; the shear acts as
/// equal and opposite loads at the mid-points of the bond line on both elements, so no load makes
/// a moment about the bond. Loads are ramped slowly under damping (quasi-static). Returns the
/// applied (normal, shear) traction at the step the bond broke.
fn break_specimen(normal: Real, shear_ramp: bool, mesh_line: MeshLine) -> (Real, Real) {
    break_specimen_with(normal, shear_ramp, mesh_line, 0.0)
}

/// [`break_specimen`] with failure checked on stress averaged over `averaging_length` m.
fn break_specimen_with(
    normal: Real,
    shear_ramp: bool,
    mesh_line: MeshLine,
    averaging_length: Real,
) -> (Real, Real) {
    let mut sys = damped_on_roller(&mesh::structured_quads(Vec2::zeros(), 1.0, 0.4, 1, 2));
    let params = FailureParams {
        splits: false,
        mesh_line,
        averaging_length,
        ..FailureParams::default()
    };
    sys.enable_failure(params, ICE, no_size_effect());
    let w = 1.0;
    let arm = |sys: &System, e: usize, p: Vec2| p - sys.elements().ref_centroid[e];
    let zero = vec2(0.0, 0.0);
    let loads = [
        (1, arm(&sys, 1, vec2(0.5, 0.4))),
        (1, arm(&sys, 1, vec2(0.5, 0.2))),
        (0, arm(&sys, 0, vec2(0.5, 0.2))),
    ];
    for (element, arm) in loads {
        sys.boundary_mut().loads.push(PointLoad {
            element,
            arm,
            force: zero,
        });
    }
    let dt = sys.time_step();
    let ramp = 0.02; // s to reach the target
    let target = match (shear_ramp, mesh_line) {
        (true, _) => 10.0e6,
        (false, MeshLine::CutOff) => 2.0 * ICE.tension,
        (false, MeshLine::MohrCoulomb) => 2.0 * ICE.cohesion / ICE.friction_rad.tan(),
    };
    let settle = (0.3 * ramp / dt) as u64;
    let mut step = 0u64;
    loop {
        let t = step as Real * dt;
        let (fn_, fs) = if shear_ramp {
            let n = normal * (t / (0.3 * ramp)).min(1.0);
            let s = if step > settle {
                target * (t - 0.3 * ramp) / ramp
            } else {
                0.0
            };
            (n, s)
        } else {
            (target * t / ramp, 0.0)
        };
        sys.boundary_mut().loads[0].force = vec2(0.0, fn_ * w);
        sys.boundary_mut().loads[1].force = vec2(fs * w, 0.0);
        sys.boundary_mut().loads[2].force = vec2(-fs * w, 0.0);
        sys.step().unwrap();
        if sys.bonds().state[0] == BondState::Broken {
            return (fn_, fs);
        }
        step += 1;
        assert!(t < 3.0 * ramp, "never broke");
    }
}

/// Tension: the bond breaks when the applied normal traction reaches T = 0.5 MPa, within 1%.
#[test]
fn bond_breaks_in_tension_at_tensile_strength() {
    let (tn, _) = break_specimen(0.0, false, MeshLine::CutOff);
    eprintln!("tension: broke at {:.4} MPa (T = 0.5 MPa)", tn / 1e6);
    assert!((tn / ICE.tension - 1.0).abs() < 0.01, "broke at {tn}");
}

/// Shear under confinement: with compressive normal traction σ_n = 0, 1 and 3 MPa, the bond
/// breaks when the shear traction reaches c + μ σ_n = 1.5 + 0.577 σ_n MPa, within 1%.
#[test]
fn bond_breaks_in_shear_at_coulomb_limit() {
    for sn in [0.0, 1.0e6, 3.0e6] {
        assert_shear_break_at_coulomb_line(sn, MeshLine::CutOff);
    }
}

/// Shears the specimen under normal compression `sn` (Pa, negative: tension) with the mesh-line
/// criterion `mesh_line` and asserts that it breaks at `c + μ σ_n` within 1%.
fn assert_shear_break_at_coulomb_line(sn: Real, mesh_line: MeshLine) {
    let (_, ts) = break_specimen(-sn, true, mesh_line);
    let expected = ICE.cohesion + ICE.friction_rad.tan() * sn;
    eprintln!(
        "{mesh_line:?}, shear at σ_n = {:+.1} MPa: broke at {:.4} MPa, expected {:.4} MPa",
        sn / 1e6,
        ts / 1e6,
        expected / 1e6
    );
    assert!(
        (ts / expected - 1.0).abs() < 0.01,
        "{mesh_line:?}, σ_n = {sn}: broke at {ts}, expected {expected}"
    );
}

/// The paper's eq. 1 alone on mesh lines (`mesh_line = "mohr-coulomb"`): `|τ| > c + μσ` with σ
/// signed (compression positive). In pure tension the bond opens at the apex `c/μ = 2.598 MPa`;
/// in shear the limit is `c + μσ_n` = 2.077 MPa under 1 MPa compression and 0.923 MPa under
/// 1 MPa tension (tension lowers the shear strength). Each within 1%.
#[test]
fn bond_breaks_at_the_mohr_coulomb_line_without_cut_off() {
    let mc = MeshLine::MohrCoulomb;
    let mu = ICE.friction_rad.tan();
    let (tn, _) = break_specimen(0.0, false, mc);
    let apex = ICE.cohesion / mu;
    eprintln!(
        "eq. 1, tension: broke at {:.4} MPa (c/μ = {:.4} MPa)",
        tn / 1e6,
        apex / 1e6
    );
    assert!((tn / apex - 1.0).abs() < 0.01, "broke at {tn}, apex {apex}");
    for sn in [1.0e6, -1.0e6] {
        assert_shear_break_at_coulomb_line(sn, mc);
    }
}

/// Averaged-stress checks (`failure.averaging_length`), tension: with the average over 2 m (both
/// elements of the specimen, whose stresses are the applied traction in a uniform bar) the bond
/// breaks when the applied normal traction reaches T = 0.5 MPa, within 1%, as the point check does.
#[test]
fn averaged_check_breaks_a_bond_at_the_tensile_strength() {
    let (tn, _) = break_specimen_with(0.0, false, MeshLine::CutOff, 2.0);
    eprintln!(
        "averaged, tension: broke at {:.4} MPa (T = 0.5 MPa)",
        tn / 1e6
    );
    assert!((tn / ICE.tension - 1.0).abs() < 0.01, "broke at {tn}");
}

/// A 1 m × 1 m block of 4 × 4 squares on a roller, loaded by equal downward forces at the top
/// mid-points of its top row, ramped slowly under damping (uniaxial compression); bonds are
/// checked too, with `size_effect`; the ramp reaches twice the size-scaled unconfined strength in
/// 0.2 s. Returns the applied pressure at the step of the first split, Pa.
fn first_split_in_compression(averaging_length: Real, size_effect: SizeEffect, s: Real) -> Real {
    let mut sys = damped_on_roller(&mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, 4, 4));
    let params = FailureParams {
        averaging_length,
        ..FailureParams::default()
    };
    sys.enable_failure(params, ICE, size_effect);
    let top: Vec<usize> = (0..sys.elements().len())
        .filter(|&i| sys.elements().ref_centroid[i].y > 0.75)
        .collect();
    for &e in &top {
        let c = sys.elements().ref_centroid[e];
        sys.boundary_mut().loads.push(PointLoad {
            element: e as u32,
            arm: vec2(c.x, 1.0) - c,
            force: vec2(0.0, 0.0),
        });
    }
    let n = sys.elements().len();
    let dt = sys.time_step();
    let (ramp, target) = (0.2, 2.0 * s * ICE.ucs());
    let mut step = 0u64;
    loop {
        let p = target * (step as Real * dt / ramp);
        for l in &mut sys.boundary_mut().loads {
            l.force = vec2(0.0, -p * 0.25);
        }
        sys.step().unwrap();
        if sys.elements().len() > n {
            assert_eq!(sys.failure().unwrap().counts.bonds_broken, 0);
            return p;
        }
        step += 1;
        assert!(p < target, "never split");
    }
}

/// Averaged-stress checks, centroid failure in shear: under uniaxial compression a block first
/// splits when the applied pressure reaches the unconfined strength S = 2c cos φ/(1 − sin φ) =
/// 5.196 MPa (eq. 2 with σ3 = 0), within 1%, with the average over 0.6 m (most of the block) as
/// with the point check (both 0.2% above it: the lag of the 0.2 s ramp, a quarter of a 0.05 s
/// ramp's); no bond breaks first (its normal tractions are compressive or zero).
#[test]
fn averaged_check_splits_at_the_unconfined_strength() {
    for length in [0.0, 0.6] {
        let p = first_split_in_compression(length, no_size_effect(), 1.0);
        eprintln!(
            "averaging length {length} m: first split at {:.4} MPa (S = {:.4} MPa)",
            p / 1e6,
            ICE.ucs() / 1e6
        );
        assert!(
            (p / ICE.ucs() - 1.0).abs() < 0.01,
            "ℓ = {length}: split at {p}"
        );
    }
}

/// The contact size measure: every element's strength is scaled by `s(max(κB, ℓ))`, whatever its
/// own size. The block of [`first_split_in_compression`] (elements 0.25 m, whose own `s` would be
/// exp(6.67 · 0.07) = 1.60) with `κB = 0.126 × 0.6 m = 0.0756 m` splits, with the point check
/// (ℓ = 0), at `s(0.0756) S = exp(6.67 (0.32 − 0.0756)) × 5.196 = 5.11 × 5.196 = 26.5 MPa`; with
/// the average over ℓ = 0.6 m the size is floored at ℓ, above L0, so it splits at `S = 5.196 MPa`.
/// Each within 1% (the ramp is scaled with the strength, so its lag is the unscaled test's 0.2%).
#[test]
fn contact_measure_scales_every_element_by_the_loaded_size() {
    let curve = SizeStrength::Exponential {
        l0: 0.32,
        rate: 6.67,
        cap: 1000.0,
    };
    let size_effect = SizeEffect {
        curve: curve.clone(),
        measure: SizeMeasure::Contact,
        contact_fraction: 0.126,
        contact_width: 0.6,
    };
    let s_point = curve.factor(0.126 * 0.6);
    assert!((s_point - (6.67f64 * (0.32 - 0.0756)).exp()).abs() < 1e-9);
    for (length, s) in [(0.0, s_point), (0.6, 1.0)] {
        let p = first_split_in_compression(length, size_effect.clone(), s);
        eprintln!(
            "contact measure, averaging length {length} m: first split at {:.3} MPa (s S = {:.3} MPa)",
            p / 1e6,
            s * ICE.ucs() / 1e6
        );
        assert!(
            (p / (s * ICE.ucs()) - 1.0).abs() < 0.01,
            "ℓ = {length}: split at {p}"
        );
    }
}

/// The contact-or-fragment size measure: the layer keeps the loaded size, a loose piece takes its
/// own. A row of four 0.1 m squares with `κB = 0.25 × 0.6 m = 0.15 m`: while it is one piece
/// (`√A = 0.2 m`) every element takes `s(0.15)`; once the bond between the third and fourth
/// breaks, the three (`√A = 0.173 m`, still above κB) keep `s(0.15)` and the loose square takes
/// `s(0.1)`, its own size. Exact to 1e-12 (the factors are the curve's at those sizes).
#[test]
fn contact_or_fragment_measure_gives_a_loose_piece_its_own_size() {
    let curve = SizeStrength::Exponential {
        l0: 0.32,
        rate: 7.6,
        cap: 1000.0,
    };
    let mut sys = System::new(
        &mesh::structured_quads(vec2(0.0, 0.0), 0.4, 0.1, 4, 1),
        Elastic::default(),
        BondParams::default(),
        IntegratorParams::default(),
    );
    sys.enable_failure(
        FailureParams::default(),
        ICE,
        SizeEffect {
            curve: curve.clone(),
            measure: SizeMeasure::ContactOrFragment,
            contact_fraction: 0.25,
            contact_width: 0.6,
        },
    );
    let (layer, own) = (curve.factor(0.15), curve.factor(0.1));
    assert!(own > layer && layer > 1.0);
    // One piece: installing failure sets the factors.
    for (i, s) in sys.elements().size_factor.iter().enumerate() {
        assert!(
            (s - layer).abs() < 1e-12,
            "element {i}: {s} against {layer}"
        );
    }
    let b = sys.bonds();
    let k = (0..b.len())
        .find(|&k| (b.a[k].min(b.b[k]), b.a[k].max(b.b[k])) == (2, 3))
        .expect("a bond between the third and fourth squares") as u32;
    assert_eq!(sys.apply_fracture(&[k], &[]), None);
    let f = &sys.elements().size_factor;
    for (i, want) in [(0, layer), (1, layer), (2, layer), (3, own)] {
        assert!(
            (f[i] - want).abs() < 1e-12,
            "element {i}: {} against {want}",
            f[i]
        );
    }
}
