//! The paper's result from the project's calibrated model: the `calibrated-b*` presets, one file
//! for all widths (`studies/presets/calibrated.toml`), so the test runs exactly the scenes the
//! `calibration` and `size-effect` studies run.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::Simulation;
use solver::observer::Silent;
use studies::presets::preset;

/// The paper's result (its Fig. 9): peak mean contact pressures of 42.5, 72.0 and 110 MPa for
/// B = 1.0, 0.6 and 0.2 m, each within 10%, from one model for all widths (the `calibrated-b*`
/// presets), and the end of the B = 1 m run (the paper's stop at the minimum split size) at the
/// paper's 0.3 s within 30%.
#[test]
#[ignore = "GAP"]
fn the_papers_three_peaks_within_ten_percent() {
    for (width, paper) in [(1.0, 42.5e6), (0.6, 72.0e6), (0.2, 110.0e6)] {
        let scene = preset(&format!("calibrated-b{width:.1}")).expect("a calibrated preset");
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
    }
}
