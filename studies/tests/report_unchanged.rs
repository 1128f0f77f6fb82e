//! A rerun whose results did not move leaves the report alone: every file keeps its bytes and
//! its modification time, although the wall times differ (the cases are recomputed here), and
//! the run says so. A moved result rewrites the report.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{indent, tempdir};
use polars::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::SystemTime;

/// One tiny case (15 m layer, density 3, 3 ms).
fn study(end_time: f64) -> String {
    format!(
        "[scene]\nlayer = {{ thickness = 15.0, half_width = 15.0 }}\nmesh.density = 3\n\
         run = {{ end_time = {end_time}, output_interval = 0.0005, collapse_fraction = 0.0 }}\n"
    )
}

/// Every file of the folder with its bytes and modification time.
fn snapshot(dir: &Path) -> BTreeMap<String, (Vec<u8>, SystemTime)> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            let p = e.path();
            let name = e.file_name().to_string_lossy().into_owned();
            (
                name,
                (
                    std::fs::read(&p).unwrap(),
                    e.metadata().unwrap().modified().unwrap(),
                ),
            )
        })
        .collect()
}

#[test]
fn a_rerun_with_no_result_moved_leaves_the_report_untouched() {
    let dir = tempdir("report-unchanged", "rerun");
    let path = dir.join("tiny.toml");
    std::fs::write(&path, study(0.003)).unwrap();
    let (path, out, report) = (
        path.to_str().unwrap().to_string(),
        dir.join("out"),
        dir.join("report"),
    );
    let args = [
        "study",
        path.as_str(),
        "--out",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--jobs",
        "1",
    ];
    let (code, stdout, err) = indent(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!stdout.contains("report unchanged"), "{stdout}");
    let before = snapshot(&report);
    for f in [
        "summary.md",
        "results.parquet",
        "results.csv",
        "pressure_time.svg",
    ] {
        assert!(before.contains_key(f), "{f}: {before:?}");
    }
    // Coarse file-system clocks would hide a rewrite otherwise.
    std::thread::sleep(std::time::Duration::from_millis(1100));

    // Recomputed (--force): the wall times move, the results do not.
    let forced: Vec<&str> = args.iter().copied().chain(["--force"]).collect();
    let (code, stdout, err) = indent(&forced);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("(1 computed, 0 cached)"), "{stdout}");
    assert!(
        stdout.contains("report unchanged: no result moved"),
        "{stdout}"
    );
    let after = snapshot(&report);
    assert_eq!(
        before.keys().collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>()
    );
    for (name, (bytes, modified)) in &before {
        assert!(after[name].0 == *bytes, "{name} was rewritten");
        assert_eq!(after[name].1, *modified, "{name} was touched");
    }

    // A moved result (a longer run) rewrites the report.
    std::fs::write(&path, study(0.0035)).unwrap();
    let (code, stdout, err) = indent(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!stdout.contains("report unchanged"), "{stdout}");
    let moved = snapshot(&report);
    for f in ["summary.md", "results.parquet", "results.csv"] {
        assert!(moved[f].0 != before[f].0, "{f} kept its old bytes");
        assert!(moved[f].1 > before[f].1, "{f} not rewritten");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Results compare exactly, except the timing columns: NaN equals NaN, −0 is not 0, a null is
/// not a value, a different text is different; a timing column may differ freely.
#[test]
fn results_compare_exactly_except_the_timings() {
    let table = |p: [Option<f64>; 3], reason: [Option<&str>; 3], wall: [f64; 3]| {
        df!(
            "id" => ["a", "b", "c"],
            "p_peak_mpa" => p,
            "reason" => reason,
            "wall_s" => wall,
            "element_steps_per_s" => wall.map(|w| 1e6 / w),
        )
        .unwrap()
    };
    let same = studies::results::same_results;
    let base = table(
        [Some(1.5), Some(f64::NAN), Some(0.0)],
        [None, Some("diverged"), None],
        [1.0, 2.0, 3.0],
    );
    let timings = table(
        [Some(1.5), Some(f64::NAN), Some(0.0)],
        [None, Some("diverged"), None],
        [1.1, 2.2, 3.3],
    );
    assert!(same(&base, &timings));
    let kept = studies::results::with_timings_of(&timings, &base).unwrap();
    assert!(kept.equals_missing(&base));
    for moved in [
        table(
            [Some(1.5), Some(f64::NAN), Some(-0.0)],
            [None, Some("diverged"), None],
            [1.0, 2.0, 3.0],
        ),
        table(
            [Some(1.5), None, Some(0.0)],
            [None, Some("diverged"), None],
            [1.0, 2.0, 3.0],
        ),
        table(
            [Some(1.5000000000000002), Some(f64::NAN), Some(0.0)],
            [None, Some("diverged"), None],
            [1.0, 2.0, 3.0],
        ),
        table(
            [Some(1.5), Some(f64::NAN), Some(0.0)],
            [None, Some("collapsed"), None],
            [1.0, 2.0, 3.0],
        ),
        table(
            [Some(1.5), Some(f64::NAN), Some(0.0)],
            [None, Some("diverged"), Some("")],
            [1.0, 2.0, 3.0],
        ),
    ] {
        assert!(!same(&base, &moved), "{moved}");
    }
    assert!(!same(&base, &base.drop("reason").unwrap()));
}
