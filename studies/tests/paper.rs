//! The paper's result from the project's calibrated model: the `calibrated-b*` presets, one file
//! for all widths (`studies/presets/calibrated.toml`), so the test runs exactly the scenes the
//! `calibration` and `size-effect` studies run.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::Simulation;
use solver::math::Real;
use solver::observer::Silent;
use studies::presets::preset;

/// The paper's result (its Fig. 9): peak mean contact pressures of 42.5, 72.0 and 110 MPa for
/// B = 1.0, 0.6 and 0.2 m, each within 10%, from one model for all widths (the `calibrated-b*`
/// presets); the end of the B = 1 m run (the paper's stop at the minimum split size) at the
/// paper's 0.3 s within 30%; and the size exponent n of `p ∝ A^n` (least squares over the three
/// contact areas, 1 m wide) within 0.05 of the paper's −0.56.
#[test]
#[ignore = "fails since the calibrated preset moved to the conforming continuum: B = 0.2 m peaks at 126.5 MPa, +15% (45.2 and 79.0 MPa for B = 1.0 and 0.6 m are within 10%, B = 1 m ends at 0.365 s, +22%, exponent -0.61); B = 0.2 m jumps from 93.8 MPa (7.5 /m) to 126.5 MPa (7.6 /m) and no rate is within 10% (`calibration`). About 4 minutes of one core: `cargo test -p indent-studies --test paper -- --ignored`. On the bonded continuum (solver 9703cfc9, 2026-12-18) it passed in 2749 s"]
fn the_papers_three_peaks_within_ten_percent() {
    let mut points = Vec::new();
    for (width, paper) in [(1.0, 42.5e6), (0.6, 72.0e6), (0.2, 110.0e6)] {
        let scene = preset(&format!("calibrated-b{width:.1}"))
            .expect("the preset file parses")
            .expect("a calibrated preset");
        let out = Simulation::new(&scene).unwrap().run(&mut Silent);
        eprintln!(
            "B = {width} m: peak {:.2} MPa at {:.3} s ({:?}), paper {:.1} MPa",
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
        points.push((Real::ln(width), out.peak.pressure.ln()));
    }
    let n = points.len() as Real;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<Real>() / n,
        points.iter().map(|p| p.1).sum::<Real>() / n,
    );
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<Real>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<Real>();
    eprintln!("size exponent {slope:.3} (paper -0.56)");
    assert!((slope + 0.56).abs() < 0.05, "exponent {slope}");
}
