//! Snapshot tests of the report tables: the `summary.md` of the `smoke` study and of a coarse
//! `size-effect` variant (mesh density 3, 10 ms), at fixed precision with timings, the solver
//! fingerprint and paths filtered, so that any change in results fails a test. Snapshots live in
//! the top-level `snapshots/`; review changes with `cargo insta review` (or delete the `.snap`
//! and rerun to accept).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use studies::runner::{RunOptions, run_study};
use studies::study::StudyDef;

fn summary(study: &StudyDef, tag: &str) -> String {
    let out = std::env::temp_dir().join(format!("indent-snap-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let cases = study.expand().unwrap();
    let options = RunOptions::for_study(study, 2, false);
    let run = run_study(study, &cases, &out, &options).unwrap();
    let df = studies::results::table(study, &run.results).unwrap();
    let histories = studies::results::histories(&run.results).unwrap();
    let (md, svgs) =
        studies::report::render(study, &run, &df, &histories, &format!("cargo study {tag}"))
            .unwrap();
    assert!(svgs.iter().all(|(_, svg)| svg.starts_with("<svg")));
    let _ = std::fs::remove_dir_all(&out);
    md
}

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/../snapshots"));
    s.set_prepend_module_to_snapshot(false);
    // Wall-clock columns and totals, and the solver's source fingerprint.
    s.add_filter(r"(?m)^(\| `.*)\| [0-9]+\.[0-9]{2} \|$", "$1| [wall] |");
    s.add_filter(r"[0-9.]+ s summed over cases", "[wall] s summed over cases");
    s.add_filter(r"\+src\.[0-9a-f]{16}", "+src.[fingerprint]");
    s.add_filter(r"/tmp/[^ )|]*", "[path]");
    s
}

/// The smoke study as defined.
#[test]
fn smoke_summary() {
    let study = studies::builtin::load("smoke").unwrap().unwrap();
    let md = summary(&study, "smoke");
    settings().bind(|| insta::assert_snapshot!("summary_smoke", md));
}

/// The size-effect study coarsened to mesh density 3 and 10 ms of indentation.
#[test]
fn size_effect_coarse_summary() {
    let mut study = studies::builtin::load("size-effect").unwrap().unwrap();
    for (k, v) in [
        ("mesh.density", "3"),
        ("run.end_time", "0.01"),
        ("run.frames", "[0.01]"),
    ] {
        let (k, v) = studies::study::parse_override(&format!("{k}={v}")).unwrap();
        study.set(&k, v).unwrap();
    }
    let md = summary(&study, "size-effect");
    settings().bind(|| insta::assert_snapshot!("summary_size-effect_density-3_end-0.01", md));
}
