//! The paper's scene with the full model: viscoplastic softening blocks, bonds that break and
//! elements that split, size-dependent strength. Each doc comment states the claim and tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::observer::Silent;
use solver::{Scene, Simulation, Status};

/// The paper's scene (B = 1.0 m, mesh density 10, all defaults: mixed crossed triangles on one
/// conforming mesh, the paper's point checks and size–strength curve) runs to the paper's 0.3 s or
/// to a collapse or degenerate stop before it — not to a panic, NaN or divergence; the ice
/// fractures (elements split), the peak pressure is positive, and the energy balance error stays
/// below 1% at every history row (fracture, plastic and contact dissipation included).
///
/// Two exact claims about the fractured layer:
/// * the splits conserve area: the elements still tile the modelled half layer, `Σ A = H W`
///   (60 m × 60 m), to 1e-9 relative;
/// * until the first plastic flow, broken mesh line or split, the fragmenting model is the elastic
///   layer: every history row before it has the elastic variant's (`model.plasticity = false,
///   failure = false`) pressure to 1e-12 relative (the viscoplastic law returns the elastic trial
///   stress and the failure checks change nothing, so both runs make the same arithmetic).
///
/// Measured (2026-12-21): first flow at 0.295 s, no mesh line broken; the run reaches 0.3 s
/// intact (12 splits, 1 fragment) at 38.3 MPa, still rising, in about 100 s of one core. On the
/// bonded squares that were the default before, the same parameters broke bonds and stopped
/// (collapsed or degenerate) before 0.3 s, as this test asserted then; the paper's layer fragments a large zone and collapses at
/// about 0.3 s (issue 32 is about that mechanism), so only "it ran cleanly and fractured" is
/// asserted, not when it fails.
#[test]
fn paper_scene_runs_cleanly_and_fractures() {
    let scene = Scene::paper(1.0);
    let mut sim = Simulation::new(&scene).unwrap();
    let out = sim.run(&mut Silent);
    let area: f64 = sim.system().elements().area.iter().sum();
    let layer = scene.layer.thickness * scene.layer.half_width;
    assert!(
        (area / layer - 1.0).abs() < 1e-9,
        "elements cover {area} m² of the {layer} m² layer"
    );
    let intact: Vec<_> = out
        .history
        .iter()
        .take_while(|r| r.bonds_broken == 0 && r.splits == 0 && r.plastic == 0.0)
        .collect();
    let first_break = intact.last().map_or(0.0, |r| r.time);
    let first_flow = out.history.iter().find(|r| r.plastic > 0.0).map(|r| r.time);
    let first_bond = out
        .history
        .iter()
        .find(|r| r.bonds_broken > 0)
        .map(|r| r.time);
    eprintln!("first plastic flow at {first_flow:?} s, first broken bond at {first_bond:?} s");
    assert!(
        intact.len() >= 5 && intact.iter().any(|r| r.pressure_mean > 0.0),
        "only {} rows before the first flow or fracture",
        intact.len()
    );
    let mut elastic = scene.clone().elastic();
    elastic.run.end_time = first_break;
    let elastic_out = Simulation::new(&elastic).unwrap().run(&mut Silent);
    for (a, b) in intact.iter().zip(&elastic_out.history) {
        assert_eq!(a.time, b.time);
        assert!(
            (a.pressure_mean - b.pressure_mean).abs() <= 1e-12 * b.pressure_mean.abs(),
            "t = {}: fragmenting model {} Pa, elastic layer {} Pa",
            a.time,
            a.pressure_mean,
            b.pressure_mean
        );
    }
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
        matches!(
            out.status,
            Status::Finished | Status::Collapsed | Status::Degenerate
        ),
        "{:?}",
        out.status
    );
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
    assert!(last.splits > 0, "no element split: {last:?}");
    assert!(out.peak.pressure > 0.0);
}

// The paper's three peaks from the project's calibrated model are checked in
// `studies/tests/paper.rs`, which runs the `calibrated-b*` presets themselves (the harness holds
// them as data: `studies/presets/calibrated.toml`).
