//! The runner: cache and resume, recomputing only what changed, determinism across thread counts,
//! and failure isolation.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use studies::runner::{RunOptions, run_study};
use studies::study::StudyDef;

/// Four small cases (15 m layer, density 3, 3 ms): about a tenth of a second each.
const SMALL: &str = r#"
[scene]
layer = { thickness = 15.0, half_width = 15.0 }
mesh.density = 3
run = { end_time = 0.003, output_interval = 0.0005 }
[axes]
indenter.width = [1.0, 0.6]
mesh.grading = [0.25, 0.5]
"#;

fn tempdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("indent-runner-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn small(text: &str) -> StudyDef {
    StudyDef::parse(text, "small.toml", "small").unwrap()
}

fn options(jobs: usize) -> RunOptions {
    RunOptions {
        jobs,
        ..RunOptions::default()
    }
}

/// A study interrupted after two of its four cases (simulated by running only those) resumes
/// without recomputing them: the rerun computes the other two, takes two from the cache, and a
/// third run computes nothing. `--force` recomputes all.
#[test]
fn interrupted_study_resumes_without_recomputing() {
    let out = tempdir("resume");
    let study = small(SMALL);
    let cases = study.expand().unwrap();
    let first = run_study(&study, &cases[..2], &out, &options(2)).unwrap();
    assert_eq!((first.computed, first.cached), (2, 0));
    let stamp = |i: usize| {
        std::fs::metadata(out.join("cases").join(&cases[i].id).join("summary.json"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before = stamp(0);
    let resumed = run_study(&study, &cases, &out, &options(2)).unwrap();
    assert_eq!((resumed.computed, resumed.cached), (2, 2));
    assert_eq!(stamp(0), before, "a finished case was rewritten");
    assert!(resumed.results[..2].iter().all(|r| r.cached));
    assert!(resumed.results[2..].iter().all(|r| !r.cached));
    let again = run_study(&study, &cases, &out, &options(2)).unwrap();
    assert_eq!((again.computed, again.cached), (0, 4));
    let forced = run_study(
        &study,
        &cases,
        &out,
        &RunOptions {
            force: true,
            ..options(2)
        },
    )
    .unwrap();
    assert_eq!((forced.computed, forced.cached), (4, 0));
}

/// Changing one axis value recomputes only the cases that use it.
#[test]
fn changed_parameter_recomputes_only_affected_cases() {
    let out = tempdir("changed");
    let study = small(SMALL);
    let cases = study.expand().unwrap();
    run_study(&study, &cases, &out, &options(2)).unwrap();
    let changed = small(&SMALL.replace("[0.25, 0.5]", "[0.25, 0.4]"));
    let cases = changed.expand().unwrap();
    let run = run_study(&changed, &cases, &out, &options(2)).unwrap();
    assert_eq!((run.computed, run.cached), (2, 2));
    for r in &run.results {
        let uses = r.spec.scene.mesh.grading == 0.4;
        assert_eq!(r.cached, !uses, "{}", r.spec.id);
    }
}

/// The results table is identical (apart from wall-clock columns) with one and two jobs.
#[test]
fn results_table_is_identical_with_one_and_two_jobs() {
    let study = small(SMALL);
    let cases = study.expand().unwrap();
    let csv = |jobs: usize| {
        let out = tempdir(&format!("jobs{jobs}"));
        let run = run_study(&study, &cases, &out, &options(jobs)).unwrap();
        let df = studies::results::table(&study, &run.results).unwrap();
        let mut df = studies::results::without_timings(&df);
        let mut buf = Vec::new();
        use polars::prelude::SerWriter;
        polars::prelude::CsvWriter::new(&mut buf)
            .finish(&mut df)
            .unwrap();
        String::from_utf8(buf).unwrap()
    };
    let (one, two) = (csv(1), csv(2));
    assert_eq!(one, two);
    assert_eq!(one.lines().count(), 5, "{one}");
}

/// Two cases on the conforming continuum that fracture (the paper's point checks on mixed cells
/// at base strength, s = 1, density 3, 30 ms: bonds break and elements split at the punch corner,
/// so nodes are duplicated and triangles cut): the results table is identical with one and two
/// jobs and with two threads per case, and something broke.
#[test]
fn conforming_fracture_is_identical_with_one_and_two_jobs() {
    let study = small(
        r#"
        preset = "paper-b1.0"
        [scene]
        mesh = { cells = "mixed", continuum = "conforming", density = 3 }
        strength.curve = { kind = "constant" }
        run = { end_time = 0.03, output_interval = 0.005 }
        [axes]
        indenter.width = [1.0, 0.6]
        "#,
    );
    let cases = study.expand().unwrap();
    let table = |jobs: usize, threads: usize| {
        let out = tempdir(&format!("conforming-jobs{jobs}-threads{threads}"));
        let options = RunOptions {
            threads,
            ..options(jobs)
        };
        let run = run_study(&study, &cases, &out, &options).unwrap();
        assert_eq!(run.split, (jobs, threads));
        let df = studies::results::table(&study, &run.results).unwrap();
        studies::results::without_timings(&df)
    };
    let (one, two, threaded) = (table(1, 1), table(2, 1), table(1, 2));
    assert!(one.equals_missing(&two), "{one}\n{two}");
    assert!(one.equals_missing(&threaded), "{one}\n{threaded}");
    let broken = studies::results::f64s(&one, "bonds_broken").unwrap();
    let splits = studies::results::f64s(&one, "splits").unwrap();
    eprintln!("bonds broken {broken:?}, splits {splits:?}");
    assert!(
        broken.iter().chain(&splits).any(|&b| b > 0.0),
        "nothing broke: {one}"
    );
}

/// Two small cases, the second with a time step 3 times the critical one (it diverges);
/// `run_extra` is appended inside the `run` table.
fn diverging(run_extra: &str) -> String {
    format!(
        r#"
        [scene]
        layer = {{ thickness = 15.0, half_width = 15.0 }}
        mesh.density = 3
        run = {{ end_time = 0.01, output_interval = 0.0005, collapse_fraction = 0.0{run_extra} }}
        [axes]
        numerics.safety_factor = [0.8, 3.0]
        "#
    )
}

/// A case that blows up (a time step 3 times the critical one; the conforming mesh's step is
/// conservative, `stability`) is a row with status `diverged`; the other cases finish, and the results and report are still written.
#[test]
fn diverged_case_is_a_row_not_an_abort() {
    let out = tempdir("diverge");
    let study = small(&diverging(""));
    let cases = study.expand().unwrap();
    let run = run_study(&study, &cases, &out, &options(2)).unwrap();
    let statuses: Vec<String> = run.results.iter().map(|r| r.status.to_string()).collect();
    assert_eq!(statuses, ["finished", "diverged"]);
    assert_eq!(run.failed(), 1);
    let df = studies::results::table(&study, &run.results).unwrap();
    assert_eq!(df.height(), 2);
    let report = studies::report::write(
        &study,
        &run,
        &studies::report::ReportOptions {
            dir: out.join("report"),
            command: "test".into(),
        },
    )
    .unwrap();
    assert!(!report.unchanged);
    let md = std::fs::read_to_string(report.summary).unwrap();
    assert!(md.contains(&statuses[1]), "{md}");
    for f in ["results.parquet", "results.csv", "pressure_time.svg"] {
        assert!(out.join("report").join(f).is_file(), "{f}");
    }
}

/// A case that ends before one of its frame times (here it diverges) cannot take that frame, and
/// a rerun would end there again: the second run takes both cases from the cache and computes
/// nothing, while the finished case still has every frame it was asked for.
#[test]
fn a_case_that_ends_before_a_frame_time_is_cached() {
    let out = tempdir("early-end");
    let study = small(&diverging(", frames = [0.002, 0.0095]"));
    let cases = study.expand().unwrap();
    let first = run_study(&study, &cases, &out, &options(2)).unwrap();
    assert_eq!(first.computed, 2);
    let early = &first.results[1];
    assert_eq!(early.status.to_string(), "diverged");
    assert!(early.summary.as_ref().unwrap().last.time < 0.0095);
    let again = run_study(&study, &cases, &out, &options(2)).unwrap();
    assert_eq!((again.computed, again.cached), (0, 2));
    let frames = std::fs::read_dir(out.join("cases").join(&cases[0].id).join("frames"))
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
        .count();
    assert_eq!(frames, 2);
}

/// results.parquet and results.csv read back as the same table.
#[test]
fn parquet_and_csv_hold_the_results_table() {
    use polars::prelude::*;
    let out = tempdir("parquet");
    let study = small(SMALL);
    let cases = study.expand().unwrap();
    let run = run_study(&study, &cases[..1], &out, &options(1)).unwrap();
    let df = studies::results::table(&study, &run.results).unwrap();
    studies::results::write(&df, &out).unwrap();
    let back = ParquetReader::new(std::fs::File::open(out.join("results.parquet")).unwrap())
        .finish()
        .unwrap();
    assert_eq!(back.height(), 1);
    assert_eq!(back.get_column_names(), df.get_column_names());
    let csv = studies::results::read_csv(&out.join("results.csv")).unwrap();
    assert_eq!(csv.width(), df.width());
    let p = studies::results::f64s(&back, "p_peak_mpa").unwrap();
    assert_eq!(p, studies::results::f64s(&df, "p_peak_mpa").unwrap());
}
