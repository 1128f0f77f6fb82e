//! Verification of contact: energy in an elastic impact, at a corner crossing a vertex, in a
//! shaken pile and through breaks and splits; no force at a gap; Coulomb friction on a slope and
//! cohesion under a load. Each test's doc comment states the claim, the reference value and the tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::contact::{ContactMethod, ContactParams};
use solver::element::{FIX_X, FIX_Y};
use solver::math::{Real, Vec2, vec2};
use solver::mesh::{self, Mesh};
use solver::{BondParams, Damping, Elastic, IntegratorParams, System};

/// Two meshes side by side as one mesh (no shared vertices, so no bonds between them).
fn join(a: Mesh, b: Mesh) -> Mesh {
    let mut m = a;
    let off = m.vertices.len() as u32;
    m.vertices.extend(b.vertices);
    m.polygons.extend(
        b.polygons
            .into_iter()
            .map(|p| p.into_iter().map(|k| k + off).collect()),
    );
    m
}

/// Both normal formulations.
const METHODS: [ContactMethod; 2] = [ContactMethod::HalfEdge, ContactMethod::Potential];

/// The undamped, frictionless impact of two bonded 3 × 3 blocks of ice (1 m), 1 mm apart, at
/// ±1 m/s, with normal penalty `kn`: returns (mechanical energy after separation over the
/// kinetic energy before, contact energy left over it, the step over the step without contact).
fn impact(method: ContactMethod, kn: Real) -> (Real, Real, Real) {
    let a = mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 3, 3);
    let b = mesh::structured_quads(vec2(1.001, 0.0), 1.0, 1.0, 3, 3);
    let m = join(a, b);
    let mut sys = System::new(
        &m,
        Elastic::default(),
        BondParams::default(),
        IntegratorParams::default(),
    );
    let frictionless = ContactParams {
        friction_deg: 0.0,
        cohesion: 0.0,
        normal_stiffness: kn,
        method,
        ..ContactParams::default()
    };
    let bonded = sys.time_step();
    sys.enable_contact(frictionless, None);
    for i in 0..sys.elements().len() {
        let v = if sys.elements().ref_centroid[i].x < 1.0 {
            1.0
        } else {
            -1.0
        };
        sys.elements_mut().v[i] = vec2(v, 0.0);
    }
    let ke0: Real = (0..sys.elements().len())
        .map(|i| sys.elements().kinetic_energy(i))
        .sum();
    let mut touched = false;
    let mut steps_apart = 0;
    while steps_apart < 2000 {
        sys.step().unwrap();
        let (ee, _) = sys.contacts().unwrap().active_points();
        touched |= ee > 0;
        if touched && ee == 0 {
            steps_apart += 1;
        }
        assert!(sys.steps() < 2_000_000, "blocks never separated");
    }
    assert!(touched);
    // The blocks move apart.
    let vl = sys.elements().v[0].x;
    assert!(vl < 0.0, "{method:?}: left block still moving right: {vl}");
    let e = sys.energies();
    (
        e.mechanical() / ke0,
        e.contact / ke0,
        sys.time_step() / bonded,
    )
}

/// Undamped, frictionless elastic impact ([`impact`]; frictionless, because Poisson expansion
/// of the faces against friction dissipates energy physically) at the paper's K_n = 1e10 Pa.
/// After the blocks have separated, the mechanical energy (kinetic + elastic) is within 1% of
/// the initial kinetic energy for the half-edge law and within 0.5% for the potential (the
/// issue's drift bound), and the contact holds nothing (the potential: only the corner overlaps
/// of diagonal neighbours inside a block, which are not bonded to each other, under 1e-9).
/// Measured: 0.99829 (half-edge) and 0.99841 (potential): the loss is the leapfrog's over the
/// impact, not the contact law's.
#[test]
fn elastic_impact_returns_kinetic_energy() {
    for method in METHODS {
        let (ratio, left, _) = impact(method, 1e10);
        eprintln!("impact {method:?}: energy after/before = {ratio:.5}, contact left {left:.1e}");
        let tolerance = match method {
            ContactMethod::HalfEdge => 0.01,
            ContactMethod::Potential => 0.005,
        };
        assert!(
            (ratio - 1.0).abs() <= tolerance,
            "{method:?}: energy ratio {ratio}"
        );
        assert!(left.abs() < 1e-9, "{method:?}: contact holds {left}");
    }
}

/// The stable step sees the contact penalty ([`System::contact_frequency`]): at the paper's
/// K_n = 1e10 Pa, far below the bond penalty (1.75e11 Pa), the step is the bonded assembly's,
/// exactly as without contact; at K_n = 1e13 Pa it is shorter, and the impact of
/// [`impact`] then conserves energy within 0.5% with either law (before the bound, a penalty of
/// 1e12 Pa or more diverged even at safety 0.5 in `stability-contact`). Measured at 1e13 Pa:
/// the step falls to 0.065 of the bonded one, energy ratios 0.99864 (half-edge) and 0.99889
/// (potential).
#[test]
fn stable_step_includes_the_contact_penalty() {
    for method in METHODS {
        let (_, _, paper) = impact(method, 1e10);
        assert_eq!(paper, 1.0, "{method:?}: the paper's K_n changed the step");
        let (ratio, _, stiff) = impact(method, 1e13);
        eprintln!(
            "stiff impact {method:?}: step {stiff:.3} of the bonded one, energy after/before = {ratio:.5}"
        );
        assert!(stiff < 0.5);
        assert!(
            (ratio - 1.0).abs() <= 0.005,
            "{method:?}: energy ratio {ratio}"
        );
    }
}

/// Faces and corners dragged across a vertex: a 0.35 m ice block slides at 0.14 m/s,
/// frictionless and undamped, under 20 g, across the top faces of two fixed unit blocks that meet
/// at x = 1. The shared corner of the base blocks crosses the block's bottom face, the contact
/// moves from one base block to the other, and the block's own corner crosses the vertex. Claim:
/// the balance `KE + PE + contact − W` stays within 0.5% of the initial kinetic energy at every
/// step over more than 1e5 steps, for the potential. The half-edge law is measured alongside
/// without a bound (it is the defect the potential removes). The blocks are single elements, so
/// the contact bounds the step (about 2.4e5 steps). Measured: potential 5e-6, crossed; half-edge
/// 1.49, and the block turned back at the vertex.
#[test]
fn corner_crosses_a_vertex_without_creating_energy() {
    for method in METHODS {
        let base = join(
            mesh::structured_quads(vec2(0.0, -1.0), 1.0, 1.0, 1, 1),
            mesh::structured_quads(vec2(1.0, -1.0), 1.0, 1.0, 1, 1),
        );
        let block = mesh::structured_quads(vec2(0.5, 0.0), 0.35, 0.35, 1, 1);
        let mut sys = System::new(
            &join(base, block),
            Elastic::default(),
            BondParams::default(),
            IntegratorParams::default(),
        );
        sys.elements_mut().fixity[0] = FIX_X | FIX_Y;
        sys.elements_mut().fixity[1] = FIX_X | FIX_Y;
        sys.enable_contact(
            ContactParams {
                friction_deg: 0.0,
                cohesion: 0.0,
                separation_friction_deg: 0.0,
                separation_cohesion: 0.0,
                method,
                ..ContactParams::default()
            },
            None,
        );
        sys.gravity = vec2(0.0, -20.0 * 9.81);
        sys.elements_mut().v[2] = vec2(0.14, 0.0);
        let ke0 = sys.elements().kinetic_energy(2);
        let mut worst: Real = 0.0;
        let mut balance0 = None;
        let mut outcome = "crossed";
        while sys.elements().c[2].x < 1.45 {
            if let Err(h) = sys.step() {
                outcome = if matches!(h, solver::Halt::EnergyGrowth { .. }) {
                    "energy growth"
                } else {
                    "halted"
                };
                break;
            }
            let e = sys.energies();
            let b = e.mechanical() + e.contact - e.external_work;
            let b0 = *balance0.get_or_insert(b);
            worst = worst.max((b - b0).abs() / ke0);
            if sys.elements().c[2].x < 0.5 || sys.steps() > 300_000 {
                outcome = "turned back";
                break;
            }
        }
        eprintln!(
            "drag across a vertex, {method:?}: {outcome} at x = {:.3} after {} steps, worst balance drift {worst:.3e} of the kinetic energy",
            sys.elements().c[2].x,
            sys.steps()
        );
        if method == ContactMethod::Potential {
            assert_eq!(outcome, "crossed");
            assert!(sys.steps() > 100_000, "{} steps", sys.steps());
            assert!(worst < 0.005, "{method:?}: drift {worst}");
        }
    }
}

/// No force at a positive gap: two elements 1 µm apart (gap > 0) exert no contact force on each
/// other (exactly zero), while at 1 µm overlap they repel, with either normal formulation.
#[test]
fn no_force_at_positive_gap() {
    for (method, (gap, expect_force)) in METHODS
        .into_iter()
        .flat_map(|m| [(m, (1e-6, false)), (m, (-1e-6, true))])
    {
        let a = mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 1, 1);
        let b = mesh::structured_quads(vec2(1.0 + gap, 0.0), 1.0, 1.0, 1, 1);
        let mut sys = System::new(
            &join(a, b),
            Elastic::default(),
            BondParams::default(),
            IntegratorParams::default(),
        );
        sys.enable_contact(
            ContactParams {
                method,
                ..ContactParams::default()
            },
            None,
        );
        sys.compute_forces();
        let f = sys.elements().force[0];
        if expect_force {
            assert!(f.x < 0.0, "overlap must repel: {f:?}");
        } else {
            assert_eq!(f, Vec2::zeros(), "force at a positive gap");
        }
    }
}

/// Block on a slope: a 1 m ice block rests on a fixed ice base (friction φ = 30°, no cohesion);
/// gravity tilts slowly (quasi-statically) from 0° to 40°. Claim: the block starts to slide (its
/// speed passes 1 mm/s) when tan θ = tan φ within 2%, and it moves less than 1 mm (elastic
/// deflection is about 10 µm) while tan θ < 0.98 tan φ.
///
/// Both normal formulations; measured: half-edge 0.5857, potential 0.5874 against 0.5774 (the
/// onset lags the quasi-static ramp a little).
///
/// Regression: with one contact point at the centre of each half-edge the block's support polygon
/// was [L/4, 3L/4], and it tipped over at tan θ = 0.5, which looked like early sliding.
#[test]
fn block_on_slope_slides_at_friction_angle() {
    for method in METHODS {
        block_on_slope(method);
    }
}

/// A 1 m ice block (element 1) on a fixed 10 m base (element 0), contact friction `phi_deg` and
/// cohesion `cohesion` Pa in either pair state, mass-proportional damping 50 /s, settled for
/// 20,000 steps under vertical gravity g.
fn settled_block(method: ContactMethod, phi_deg: Real, cohesion: Real) -> System {
    let base = mesh::structured_quads(vec2(-5.0, -1.0), 10.0, 1.0, 1, 1);
    let block = mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 1, 1);
    let mut sys = System::new(
        &join(base, block),
        Elastic::default(),
        BondParams::default(),
        IntegratorParams {
            damping: Damping::MassProportional { alpha: 50.0 },
            ..IntegratorParams::default()
        },
    );
    sys.elements_mut().fixity[0] = FIX_X | FIX_Y;
    sys.enable_contact(
        ContactParams {
            friction_deg: phi_deg,
            cohesion,
            separation_friction_deg: phi_deg,
            separation_cohesion: cohesion,
            method,
            ..ContactParams::default()
        },
        None,
    );
    sys.gravity = vec2(0.0, -G);
    sys.run(20_000).unwrap();
    sys
}

/// Gravity, m/s².
const G: Real = 9.81;

fn block_on_slope(method: ContactMethod) {
    let phi: Real = 30.0;
    let mut sys = settled_block(method, phi, 0.0);
    let x0 = sys.elements().c[1].x;
    let dt = sys.time_step();
    let ramp_time = 4.0;
    let steps = (ramp_time / dt) as u64;
    let theta_max: Real = 40.0_f64.to_radians();
    let mu = phi.to_radians().tan();
    let mut onset = None;
    for s in 0..steps {
        let theta = theta_max * s as Real / steps as Real;
        sys.gravity = vec2(G * theta.sin(), -G * theta.cos());
        sys.step().unwrap();
        let moved = sys.elements().c[1].x - x0;
        if theta.tan() < 0.98 * mu {
            assert!(
                moved.abs() < 1e-3,
                "moved {moved} m at tan θ = {:.4} < 0.98 μ",
                theta.tan()
            );
        }
        if onset.is_none() && sys.elements().v[1].x > 1e-3 {
            onset = Some(theta);
        }
    }
    let onset = onset.expect("block never slid");
    eprintln!(
        "slope {method:?}: slides at tan θ = {:.4}, tan φ = {mu:.4}",
        onset.tan()
    );
    assert!(
        (onset.tan() / mu - 1.0).abs() < 0.02,
        "onset tan θ = {}",
        onset.tan()
    );
}

/// Failure that never triggers by itself (the tests break and split by hand).
fn manual_failure(sys: &mut System) {
    use solver::fracture::{FailureParams, PeakStrengths};
    use solver::strength::{SizeEffect, SizeStrength};
    let params = FailureParams {
        bonds: false,
        splits: false,
        ..FailureParams::default()
    };
    let peak = PeakStrengths {
        cohesion: 1e12,
        friction_rad: 0.5,
        tension: 1e12,
    };
    let size = SizeEffect {
        curve: SizeStrength::Constant,
        ..SizeEffect::default()
    };
    sys.enable_failure(params, peak, size);
}

/// Frictionless potential contact with normal penalty `kn`, energies booked every step.
fn frictionless(kn: Real) -> ContactParams {
    ContactParams {
        friction_deg: 0.0,
        cohesion: 0.0,
        separation_friction_deg: 0.0,
        separation_cohesion: 0.0,
        normal_stiffness: kn,
        method: ContactMethod::Potential,
        ..ContactParams::default()
    }
}

/// Undamped, energies booked every step.
fn every_step() -> IntegratorParams {
    IntegratorParams {
        energy_interval: 1,
        ..IntegratorParams::default()
    }
}

/// The balance `KE + PE + contact + fracture − W` (no damping, no friction).
fn balance(sys: &System) -> Real {
    let e = sys.energies();
    e.mechanical() + e.contact + e.fracture - e.external_work
}

/// A bond that breaks in compression hands its pair to contact at zero energy. Two bonded 1 m
/// ice squares close at ±1 m/s, undamped and frictionless; once the bond holds a third of the
/// kinetic energy it is broken by hand. Claims: the contact of the pair, born overlapping by the
/// bond's compression, stores exactly 0 at its first evaluation (the plain potential stores `U`
/// of that overlap, about `K_n / p_b` times the bond's energy: reported alongside); the bond's
/// energy at the break is booked as fracture energy (to round-off); and over 1e5 steps after
/// the break the balance `KE + PE + contact + fracture − W` stays within 0.5% of the initial
/// kinetic energy, at the paper's K_n = 1e10 Pa and at 1e12 Pa (above the bond penalty
/// 1.75e11 Pa), while the squares bounce apart. (The balance is taken from the first step after
/// the break: the leapfrog's product-form kinetic energy jumps with the force at the break, by
/// `Δt²/8 · (|f_new|² − |f_old|²)/m`, which is the scheme's energy, not the contact's; with both
/// squares ringing near the step limit that is a tenth of the energy here.)
#[test]
fn a_broken_bond_hands_its_pair_to_contact_at_zero_energy() {
    for kn in [1e10, 1e12] {
        let m = mesh::structured_quads(vec2(0.0, 0.0), 2.0, 1.0, 2, 1);
        let mut sys = System::new(&m, Elastic::default(), BondParams::default(), every_step());
        manual_failure(&mut sys);
        sys.enable_contact(frictionless(kn), None);
        sys.elements_mut().v[0] = vec2(1.0, 0.0);
        sys.elements_mut().v[1] = vec2(-1.0, 0.0);
        let ke0: Real = (0..2).map(|i| sys.elements().kinetic_energy(i)).sum();
        while sys.bonds().energy(sys.elements()) < ke0 / 3.0 {
            sys.step().unwrap();
            assert!(sys.steps() < 100_000, "the bond never took a third");
        }
        let bond = sys.bonds().energy(sys.elements());
        assert_eq!(sys.apply_fracture(&[0], &[]), None);
        sys.step().unwrap();
        let birth = sys.contacts().unwrap().stored_energy();
        let fracture = sys.energies().fracture;
        let b0 = balance(&sys);
        let mut worst: Real = 0.0;
        for _ in 0..100_000 {
            sys.step().unwrap();
            worst = worst.max((balance(&sys) - b0).abs() / ke0);
        }
        let apart = sys.elements().v[1].x - sys.elements().v[0].x;
        eprintln!(
            "broken bond, K_n = {kn:.0e}: bond held {:.3} of KE, contact at birth {birth:.3e}, \
             worst drift {worst:.2e}, separating at {apart:.3} m/s",
            bond / ke0,
        );
        assert_eq!(birth, 0.0, "the contact was born with energy");
        assert!(
            (fracture - bond).abs() <= 1e-12 * ke0,
            "fracture {fracture} against the bond's {bond}"
        );
        assert!(worst < 0.005, "drift {worst}");
        assert!(apart > 0.0, "the squares did not bounce apart");
    }
}

/// A split hands its contacts to its children with their energy. A 1 m ice square closes at
/// 1 m/s on a fixed one, undamped and frictionless, not bonded to it; when the contact holds a
/// quarter of the kinetic energy the moving square is split through its centroid by hand along
/// the direction of motion, so both children press on the fixed square. Claims: the contact
/// energy at the first evaluation after the split plus the contact energy it released (booked
/// as fracture) equals, to 1e-12 relative, the contact energy of a copy of the system stepped
/// without the split (the same placement). (The children's pyramid potentials over the same
/// overlap sum to 3e-7 less than the parent's, so here that difference is released.) The balance
/// `KE + PE + contact + fracture − W` from then on stays within 0.5% of the initial kinetic
/// energy over 1e5 steps, while both children bounce back.
#[test]
fn a_split_hands_its_contacts_to_its_children() {
    use solver::fracture::{SplitMode, SplitRequest};
    let m = join(
        mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 1, 1),
        mesh::structured_quads(vec2(1.0, 0.0), 1.0, 1.0, 1, 1),
    );
    let mut sys = System::new(&m, Elastic::default(), BondParams::default(), every_step());
    manual_failure(&mut sys);
    sys.elements_mut().fixity[1] = FIX_X | FIX_Y;
    sys.enable_contact(frictionless(1e10), None);
    sys.elements_mut().v[0] = vec2(1.0, 0.0);
    let ke0 = sys.elements().kinetic_energy(0);
    while sys.contacts().unwrap().stored_energy() < ke0 / 4.0 {
        sys.step().unwrap();
        assert!(sys.steps() < 100_000, "the contact never took a quarter");
    }
    let mut unsplit = sys.clone();
    unsplit.step().unwrap();
    let reference = unsplit.contacts().unwrap().stored_energy();
    let split = SplitRequest {
        element: 0,
        mode: SplitMode::Shear,
        directions: (vec2(1.0, 0.0), vec2(1.0, 0.0)),
    };
    assert_eq!(sys.apply_fracture(&[], &[split]), None);
    assert_eq!(sys.elements().len(), 3, "the split happened");
    sys.step().unwrap();
    let after = sys.contacts().unwrap().stored_energy();
    let released = sys.energies().fracture;
    let (ee, _) = sys.contacts().unwrap().active_points();
    let b0 = balance(&sys);
    let mut worst: Real = 0.0;
    for _ in 0..100_000 {
        sys.step().unwrap();
        worst = worst.max((balance(&sys) - b0).abs() / ke0);
    }
    eprintln!(
        "split in contact: contact {reference:.9e} unsplit, {after:.9e} split ({ee} pairs), \
         released {released:.2e}, worst drift {worst:.2e}, child speeds {:.3} {:.3} m/s",
        sys.elements().v[0].x,
        sys.elements().v[2].x
    );
    assert_eq!(ee, 2, "both children press on the fixed square");
    assert!(
        ((after + released) / reference - 1.0).abs() < 1e-12,
        "contact {reference} unsplit, {after} split and {released} released"
    );
    assert!(released >= 0.0 && released < 1e-3 * reference);
    assert!(worst < 0.005, "drift {worst}");
    assert!(sys.elements().v[0].x < 0.0 && sys.elements().v[2].x < 0.0);
}

/// A pile of fragments shaken and left to ring: sixteen loose 0.25 m ice squares fill a fixed
/// 1 m wide box (base and two walls) edge to edge, under gravity, each given a pseudo-random
/// velocity of up to 0.5 m/s in each direction; frictionless and undamped, so they rattle
/// against each other, the walls and the base at faces and corners. Claim: over 1e5 steps at
/// safety factor `safety`, the balance `KE + PE + contact − W` (W: the work of gravity) stays
/// within `bound` of the initial kinetic energy at every step.
fn shaken_pile(method: ContactMethod, safety: Real) -> Real {
    let mut m = join(
        join(
            mesh::structured_quads(vec2(-0.5, -0.5), 2.0, 0.5, 1, 1),
            mesh::structured_quads(vec2(-0.5, 0.0), 0.5, 1.5, 1, 1),
        ),
        mesh::structured_quads(vec2(1.0, 0.0), 0.5, 1.5, 1, 1),
    );
    for k in 0..16 {
        let corner = vec2(0.25 * (k % 4) as Real, 0.25 * (k / 4) as Real);
        m = join(m, mesh::structured_quads(corner, 0.25, 0.25, 1, 1));
    }
    let params = IntegratorParams {
        safety_factor: safety,
        ..every_step()
    };
    let mut sys = System::new(&m, Elastic::default(), BondParams::default(), params);
    for i in 0..3 {
        sys.elements_mut().fixity[i] = FIX_X | FIX_Y;
    }
    sys.enable_contact(
        ContactParams {
            method,
            ..frictionless(1e10)
        },
        None,
    );
    sys.gravity = vec2(0.0, -9.81);
    // A fixed pseudo-random shake (a linear congruential sequence in [−0.5, 0.5) m/s).
    let mut seed: u64 = 12345;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real - 0.5
    };
    for i in 3..sys.elements().len() {
        sys.elements_mut().v[i] = vec2(next(), next());
    }
    let ke0: Real = (0..sys.elements().len())
        .map(|i| sys.elements().kinetic_energy(i))
        .sum();
    let e = |sys: &System| {
        let e = sys.energies();
        e.mechanical() + e.contact - e.external_work
    };
    sys.step().unwrap();
    let b0 = e(&sys);
    let (mut worst, mut most_points): (Real, usize) = (0.0, 0);
    for _ in 0..100_000 {
        sys.step().unwrap();
        worst = worst.max((e(&sys) - b0).abs() / ke0);
        most_points = most_points.max(sys.contacts().unwrap().active_points().0);
    }
    eprintln!(
        "shaken pile, {method:?}, safety {safety}: {:.2} s, up to {most_points} contacts, \
         worst drift {worst:.2e} of the initial kinetic energy {ke0:.1} J/m",
        sys.time()
    );
    assert!(
        most_points >= 16,
        "the fragments hardly touched: {most_points}"
    );
    worst
}

/// [`shaken_pile`] with the potential at safety factor 0.2: bound 0.5%.
///
/// The step matters, and not through stability: each contact that opens or closes is a jump of
/// the penalty's stiffness from 0 to k (the potential, like any penalty, is only C¹ at first
/// touch), and leapfrog's energy error over one such bounce is about ±(ωΔt)²/4 of its energy
/// with the sign set by the phase of the step at touch (a 1-D bounce over 1000 phases: ±0.24%
/// at ωΔt = 0.1, ±2.2% at 0.3, mean +2e-6 and +1.7e-4). A pile rattles through thousands of
/// bounces, so the error walks. Measured for this pile: potential 1.8e-1 at the default safety
/// 0.8, 1.2e-2 at 0.4, 4.5e-3 at 0.25, 1.4e-3 at 0.2 (over 0.38 s); the half-edge law 1.16 at 0.8. A contact law with a
/// smooth onset (stiffness rising from zero) would remove the walk; none is built yet.
#[test]
fn a_shaken_pile_of_fragments_rings_without_drift() {
    let worst = shaken_pile(ContactMethod::Potential, 0.2);
    assert!(worst < 0.005, "drift {worst}");
}

/// Cohesion holds the stated load. A 1 m ice block rests on a fixed base under gravity (weight
/// `W = ρ g` per metre), with contact friction φ = 20° and cohesion c = 2 kPa while in touch; a
/// horizontal load at the middle of its bottom face (so it has no moment about the contact and
/// the pressure stays uniform: at the centroid, the back of the block lifts off from a third of
/// W, the contact shortens and cohesion with it) is ramped from zero to 1.3 times
/// the Coulomb limit `c L + W tan φ` (L = 1 m, the contact length) over 4 s, with mass-
/// proportional damping 50 /s as in the slope test. Claim: the block moves less than 1 mm while
/// the load is under 0.98 of the limit, and starts to slide (speed past 1 mm/s) at the limit
/// within 2%, for both normal formulations. Measured: 1.0145 of the limit for both (the onset
/// lags the ramp, as on the slope).
#[test]
fn cohesion_holds_the_stated_load() {
    use solver::boundary::PointLoad;
    for method in METHODS {
        let (phi, cohesion): (Real, Real) = (20.0, 2000.0);
        let mut sys = settled_block(method, phi, cohesion);
        let weight = sys.elements().mass[1] * G;
        let limit = cohesion * 1.0 + weight * phi.to_radians().tan();
        sys.boundary_mut().loads.push(PointLoad {
            element: 1,
            arm: vec2(0.0, -0.5),
            force: Vec2::zeros(),
        });
        let x0 = sys.elements().c[1].x;
        let steps = (4.0 / sys.time_step()) as u64;
        let mut onset = None;
        for s in 0..steps {
            let load = 1.3 * limit * s as Real / steps as Real;
            let n = sys.boundary().loads.len() - 1;
            sys.boundary_mut().loads[n].force = vec2(load, 0.0);
            sys.step().unwrap();
            let moved = sys.elements().c[1].x - x0;
            if load < 0.98 * limit {
                assert!(
                    moved.abs() < 1e-3,
                    "{method:?}: moved {moved} m at {:.3} of the limit",
                    load / limit
                );
            }
            if onset.is_none() && sys.elements().v[1].x > 1e-3 {
                onset = Some(load);
            }
        }
        let onset = onset.expect("block never slid");
        eprintln!(
            "cohesion {method:?}: slides at {onset:.1} N/m, limit c L + W tan φ = {limit:.1} N/m \
             (ratio {:.4})",
            onset / limit
        );
        assert!(
            (onset / limit - 1.0).abs() < 0.02,
            "{method:?}: slides at {:.4} of the limit",
            onset / limit
        );
    }
}
