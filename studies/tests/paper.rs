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
#[ignore = "not reached: the calibrated presets (rate 8 /m) give 36.1, 43.7 and 47.5 MPa (-15%, -39%, -57%; calibration, size-effect), B = 1 m ending at 0.294 s (-2%); the averaged corner check scales the onset at most as B^-1/2, and from 10 /m on a coarse far-field element at base strength stops B = 1 m first (see the calibration findings). About 17 minutes of one core"]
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
