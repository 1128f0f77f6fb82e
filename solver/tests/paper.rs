//! The paper's scene with the full model: viscoplastic softening blocks, bonds that break and
//! elements that split, size-dependent strength. Each doc comment states the claim and tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::observer::Silent;
use solver::{Scene, Simulation, Status};

/// The paper's scene (B = 1.0 m, mesh density 10, all defaults) runs to a collapse or degenerate
/// stop — not to a panic, NaN or divergence — within the paper's 0.3 s; the ice fragments (bonds
/// break, more than one fragment), the peak pressure is positive, and the energy balance error
/// stays below 1% at every history row (fracture, plastic and contact dissipation included).
#[test]
fn paper_scene_fragments_to_a_stop() {
    let scene = Scene::paper(1.0);
    let mut sim = Simulation::new(&scene).unwrap();
    let out = sim.run(&mut Silent);
    let last = out.history.last().unwrap();
    eprintln!(
        "paper B = 1.0 m: {:?} ({:?}) at t = {:.4} s; peak {:.3} MPa at {:.4} s; {} bonds broken, {} splits, {} fragments; {} steps in {:.1} s",
        out.status,
        out.reason,
        last.time,
        out.peak.pressure / 1e6,
        out.peak.time,
        last.bonds_broken,
        last.splits,
        last.fragments,
        out.counters.steps,
        out.counters.wall_seconds
    );
    assert!(
        matches!(out.status, Status::Collapsed | Status::Degenerate),
        "{:?}",
        out.status
    );
    assert!(last.time < scene.run.end_time);
    for r in &out.history {
        let values = [
            r.time,
            r.pressure,
            r.kinetic,
            r.elastic,
            r.external_work,
            r.friction,
            r.balance_error,
        ];
        assert!(values.iter().all(|v| v.is_finite()), "non-finite row {r:?}");
        assert!(
            r.balance_error < 0.01,
            "balance error {} at t = {}",
            r.balance_error,
            r.time
        );
    }
    assert!(last.bonds_broken > 0 && last.fragments > 1);
    assert!(out.peak.pressure > 0.0);
}
