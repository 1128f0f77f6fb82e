//! Where explicit integration fails on bonded squares: the paper's B = 1 m
//! indentation of a 15 m layer at mesh density 4 (516 elements), 20 ms, with fracture on and the
//! collapse rule off, so a blow-up shows as divergence.
//!
//! The time step is `safety · 2/ω_max` with ω_max from power iteration over elements and bonds,
//! or from the contact springs' bound when that is higher (and `1/√(1+α)` more for local
//! damping). The boundary is at a safety factor of 1 (the estimate
//! is a lower bound of ω_max, so 1.0 itself may fail). These tests assert the boundary on each
//! side, for every damping and for a low, the default and a very high bond penalty: 0.9 (just
//! inside) runs to the end time, 1.5 (clearly outside) is reported `diverged` — a typed result, not
//! a panic, and not mistaken for the paper's degenerate stop although the blow-up over-stresses
//! elements at once. A third test runs a contact penalty a hundred times the bond penalty, which
//! the step estimate now includes.

use solver::{Damping, Scene, Simulation, Status, observer::Silent};

/// The `stability` study's scene on the default continuum, at time-step factor `safety`.
fn base(safety: f64, damping: Damping) -> Scene {
    let mut s = Scene::paper(1.0);
    s.layer.thickness = 15.0;
    s.layer.half_width = 15.0;
    s.mesh.density = 4.0;
    s.run.end_time = 0.02;
    s.run.output_interval = 5e-4;
    s.run.collapse_fraction = 0.0;
    s.numerics.safety_factor = safety;
    s.numerics.damping = damping;
    s
}

/// That scene on bonded squares with bond penalty `penalty` E.
fn scene(safety: f64, penalty: f64, damping: Damping) -> Scene {
    let mut s = base(safety, damping).bonded_squares();
    s.bond.penalty_factor = penalty;
    s
}

fn run_status(scene: &Scene) -> Status {
    match Simulation::new(scene) {
        Ok(mut sim) => sim.run(&mut Silent).status,
        Err(e) => panic!("scene: {e}"),
    }
}

fn status(safety: f64, penalty: f64, damping: Damping) -> Status {
    run_status(&scene(safety, penalty, damping))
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

/// A contact penalty far above the bond penalty is stable: the step estimate includes the
/// contact stiffness, and a contact born of a broken bond starts at zero energy. At safety 0.9,
/// undamped, K_n = K_s = 1e11 Pa (below the bond penalty 50 E = 1.75e11 Pa; the paper's value is
/// 1e10) and 1e13 Pa both run to the end (finished, or the degenerate stop) with the energy
/// balance within 1% (measured: both finished, 43 and 31 bonds broken, balance errors 4e-5 and
/// 2e-6). Before the births, 1e13 Pa was `diverged` here: each broken bond's contact was born
/// storing `K_n / p_b` ≈ 57 times the bond's energy. The
/// `stability-contact` study maps the values between.
#[test]
fn contact_penalty_far_above_the_bond_penalty_is_stable() {
    for k in [1e11, 1e13] {
        let mut s = scene(0.9, 50.0, Damping::None);
        s.contact.normal_stiffness = k;
        s.contact.shear_stiffness = k;
        let out = match Simulation::new(&s) {
            Ok(mut sim) => sim.run(&mut Silent),
            Err(e) => panic!("scene: {e}"),
        };
        let balance = out
            .history
            .iter()
            .map(|r| r.balance_error)
            .fold(0.0, f64::max);
        eprintln!(
            "contact penalty {k:e} Pa at safety 0.9: {:?}, {} bonds broken, balance error {balance:.1e}",
            out.status,
            out.history.last().map_or(0, |r| r.bonds_broken)
        );
        assert!(
            matches!(out.status, Status::Finished | Status::Degenerate),
            "K = {k}: {:?}",
            out.status
        );
        assert!(balance < 0.01, "K = {k}: balance error {balance}");
    }
}

/// The same scene on the default conforming continuum (mixed crossed triangles, logarithmic
/// strain), whose step at the paper's contact penalty is the contact springs' conservative bound:
/// 1.1 of it runs to the end time for every damping; 1.5 (undamped and mass-proportional) and
/// 2.0 (every damping) blow up, and are reported `diverged`, not as the paper's degenerate stop
/// that the over-stressed element trips first. At the stop these runs hold 1.9 to 8.2 times the
/// energy put in (measured 2026-12-21; the bound is 1.05), and no genuine stop of the 14 built-in
/// studies changed status under the rule.
#[test]
fn conforming_blow_up_is_reported_diverged_not_degenerate() {
    let conforming = |safety: f64, damping: Damping| run_status(&base(safety, damping));
    for damping in DAMPINGS {
        assert_eq!(
            conforming(1.1, damping),
            Status::Finished,
            "1.1, {damping:?}"
        );
        assert_eq!(
            conforming(2.0, damping),
            Status::Diverged,
            "2.0, {damping:?}"
        );
    }
    for damping in &DAMPINGS[..2] {
        assert_eq!(
            conforming(1.5, *damping),
            Status::Diverged,
            "1.5, {damping:?}"
        );
    }
}
