//! Where explicit integration fails, on the `stability` study's scene: the paper's B = 1 m
//! indentation of a 15 m layer at mesh density 4 (516 elements), 20 ms, with fracture on and the
//! collapse rule off, so a blow-up shows as divergence.
//!
//! The time step is `safety · 2/ω_max` with ω_max from power iteration over elements and bonds
//! (and `1/√(1+α)` more for local damping). The boundary is at a safety factor of 1 (the estimate
//! is a lower bound of ω_max, so 1.0 itself may fail). These tests assert the boundary on each
//! side, for every damping and for a low, the default and a very high bond penalty: 0.9 (just
//! inside) runs to the end time, 1.5 (clearly outside) is reported `diverged` — a typed result, not
//! a panic, and not mistaken for the paper's degenerate stop although the blow-up over-stresses
//! elements at once. A third test marks the boundary along the contact penalty, which the step
//! estimate does not include.

use solver::{Damping, Scene, Simulation, Status, observer::Silent};

fn scene(safety: f64, penalty: f64, damping: Damping) -> Scene {
    let mut s = Scene::paper(1.0);
    s.layer.thickness = 15.0;
    s.layer.half_width = 15.0;
    s.mesh.density = 4.0;
    s.run.end_time = 0.02;
    s.run.output_interval = 5e-4;
    s.run.collapse_fraction = 0.0;
    s.numerics.safety_factor = safety;
    s.numerics.damping = damping;
    s.bond.penalty_factor = penalty;
    s
}

fn status(safety: f64, penalty: f64, damping: Damping) -> Status {
    let mut sim = match Simulation::new(&scene(safety, penalty, damping)) {
        Ok(s) => s,
        Err(e) => panic!("scene: {e}"),
    };
    sim.run(&mut Silent).status
}

const DAMPINGS: [Damping; 3] = [
    Damping::None,
    Damping::MassProportional { alpha: 200.0 },
    Damping::Local { alpha: 0.8 },
];

/// Safety factor 0.9 is stable: the run reaches the end time (`finished`) or the paper's
/// degenerate stop, never `diverged`, for damping none, mass-proportional 200 /s and local 0.8 at
/// bond penalty 50 E (default), and undamped at 5 E and 1000 E.
#[test]
fn just_inside_the_critical_step_is_stable() {
    let mut cases: Vec<(f64, Damping)> = DAMPINGS.iter().map(|d| (50.0, *d)).collect();
    cases.push((5.0, Damping::None));
    cases.push((1000.0, Damping::None));
    for (penalty, damping) in cases {
        let s = status(0.9, penalty, damping);
        eprintln!("safety 0.9, penalty {penalty} E, {damping:?}: {s:?}");
        assert!(
            matches!(s, Status::Finished | Status::Degenerate),
            "safety 0.9, penalty {penalty}, {damping:?}: {s:?}"
        );
    }
}

/// Safety factor 1.5 is unstable and reported `diverged` (not `degenerate`), for the same damping
/// and penalty cases, and so is 2.0 undamped at 50 E (where the blow-up used to trip the
/// minimum-size stop first and was reported degenerate).
#[test]
fn clearly_outside_the_critical_step_is_reported_diverged() {
    let mut cases: Vec<(f64, f64, Damping)> = DAMPINGS.iter().map(|d| (1.5, 50.0, *d)).collect();
    cases.push((1.5, 5.0, Damping::None));
    cases.push((1.5, 1000.0, Damping::None));
    cases.push((2.0, 50.0, Damping::None));
    for (safety, penalty, damping) in cases {
        let s = status(safety, penalty, damping);
        eprintln!("safety {safety}, penalty {penalty} E, {damping:?}: {s:?}");
        assert_eq!(
            s,
            Status::Diverged,
            "safety {safety}, penalty {penalty}, {damping:?}"
        );
    }
}

/// The contact penalty is not in the step estimate (ω_max comes from elements and bonds only), so
/// the boundary also runs along the contact stiffness: at safety 0.9, K_n = K_s = 1e11 Pa (below
/// the bond penalty 50 E = 1.75e11 Pa; the paper's value is 1e10) runs to the end, and 1e13 Pa is
/// reported `diverged`. The `stability-contact` study maps the values between.
#[test]
fn contact_penalty_far_above_the_bond_penalty_diverges() {
    for (k, stable) in [(1e11, true), (1e13, false)] {
        let mut s = scene(0.9, 50.0, Damping::None);
        s.contact.normal_stiffness = k;
        s.contact.shear_stiffness = k;
        let status = match Simulation::new(&s) {
            Ok(mut sim) => sim.run(&mut Silent).status,
            Err(e) => panic!("scene: {e}"),
        };
        eprintln!("contact penalty {k:e} Pa at safety 0.9: {status:?}");
        if stable {
            assert!(
                matches!(status, Status::Finished | Status::Degenerate),
                "K = {k}: {status:?}"
            );
        } else {
            assert_eq!(status, Status::Diverged, "K = {k}");
        }
    }
}
