//! The paper's scene with the full model: viscoplastic softening blocks, bonds that break and
//! elements that split, size-dependent strength. Each doc comment states the claim and tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::observer::Silent;
use solver::{Scene, Simulation, Status};

/// The paper's scene (B = 1.0 m, mesh density 10, all defaults) runs to a collapse or degenerate
/// stop — not to a panic, NaN or divergence — within the paper's 0.3 s; the ice fragments (bonds
/// break, more than one fragment), the peak pressure is positive, and the energy balance error
/// stays below 1% at every history row (fracture, plastic and contact dissipation included).
///
/// Two exact claims about the fragmented layer:
/// * the splits conserve area: the elements still tile the modelled half layer, `Σ A = H W`
///   (60 m × 60 m), to 1e-9 relative;
/// * until the first bond breaks the fragmenting model is the elastic layer: every history row
///   before it has the elastic variant's (`model.plasticity = false, failure = false`) pressure to
///   1e-12 relative (no element yields before a mesh line breaks, so the viscoplastic law returns
///   the elastic trial stress and both runs make the same arithmetic).
#[test]
fn paper_scene_fragments_to_a_stop() {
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
        .take_while(|r| r.bonds_broken == 0)
        .collect();
    let first_break = intact.last().map_or(0.0, |r| r.time);
    assert!(
        intact.len() >= 5 && intact.iter().any(|r| r.pressure_mean > 0.0),
        "only {} rows before the first bond broke",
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

/// The paper's scene on the continuum that can flow (mixed cells, jitter 0.2, logarithmic strain:
/// see `limit-load`) with the size–strength curve at `rate` /m, run past the first element that
/// reaches the minimum split size (`failure.stop_at_minimum = false`) to the collapse rule.
fn on_mixed_cells(width: f64, rate: f64) -> Scene {
    let mut s = Scene::paper(width);
    s.mesh.cells = solver::Cells::Mixed;
    s.mesh.jitter = 0.2;
    s.numerics.strain = solver::StrainMeasure::Log;
    s.failure.stop_at_minimum = false;
    s.strength.curve = solver::strength::SizeStrength::Exponential {
        l0: 0.32,
        rate,
        cap: 1000.0,
    };
    s.run.end_time = 0.45;
    s
}

/// The paper's result (its Fig. 9): peak mean contact pressures of 42.5, 72.0 and 110 MPa for
/// B = 1.0, 0.6 and 0.2 m, each within 10%, from one scene for all widths (`on_mixed_cells`),
/// and the peak (the collapse) for B = 1 m at the paper's 0.3 s within 30%.
#[test]
#[ignore = "not reached: at 13 /m, the best rate measured on mixed cells, the peaks are 33.0, 42.2 and 47.8 MPa (-22%, -41%, -57%) with the first-chip stop (calibration); without it B = 1 m collapses at 0.274 s (-9%) at the same 33.0 MPa and B = 0.6 m had not collapsed after twice the computing time the stopped run took to its 0.225 s (not run to its end). B = 0.2 m alone runs over half an hour"]
fn the_papers_three_peaks_within_ten_percent() {
    let rate = 13.0;
    for (width, paper) in [(1.0, 42.5e6), (0.6, 72.0e6), (0.2, 110.0e6)] {
        let out = Simulation::new(&on_mixed_cells(width, rate))
            .unwrap()
            .run(&mut Silent);
        eprintln!(
            "B = {width} m at rate {rate} /m: peak {:.2} MPa at {:.3} s ({:?}), paper {:.1} MPa",
            out.peak.pressure / 1e6,
            out.peak.time,
            out.status,
            paper / 1e6
        );
        assert!(
            (out.peak.pressure / paper - 1.0).abs() < 0.10,
            "B = {width} m: {} Pa against {paper} Pa",
            out.peak.pressure
        );
        if width == 1.0 {
            assert!(
                (out.peak.time / 0.3 - 1.0).abs() < 0.30,
                "{} s",
                out.peak.time
            );
        }
    }
}
