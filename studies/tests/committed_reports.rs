//! The committed reports (`reports/<study>/`) are what the report code renders from their own
//! `results.csv`: every section of `summary.md` including the findings, except those drawn from
//! case files (pressure–time curves from the histories, fragmentation frames), and every SVG
//! except those; and their `results.parquet` has the schema the code writes. This keeps the
//! reports, the study files' findings and the report code in step without running a case.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use polars::prelude::{DataFrame, DataType, ParquetReader, SerReader};
use std::path::{Path, PathBuf};
use studies::case_dir::CaseDir;
use studies::runner::{CaseResult, StudyRun};

/// Sections drawn from case files, which a results table alone cannot render (by the start of
/// their heading: `Fragmentation frames of `case`` too).
const FROM_CASE_FILES: [&str; 2] = ["Pressure against time", "Fragmentation frames"];

/// `## ` sections of a summary, as (heading, text).
fn sections(md: &str) -> Vec<(String, String)> {
    md.split("\n## ")
        .map(|s| {
            let (head, rest) = s.split_once('\n').unwrap_or((s, ""));
            (head.trim_start_matches("# ").to_string(), rest.to_string())
        })
        .filter(|(h, _)| !FROM_CASE_FILES.iter().any(|f| h.starts_with(f)))
        .collect()
}

#[test]
fn committed_reports_render_the_same_from_their_results() {
    for b in studies::builtin::BUILTIN {
        let study = studies::builtin::load(b.name).unwrap().unwrap();
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../reports")
            .join(b.name);
        let df = studies::results::read_csv(&dir.join("results.csv")).unwrap();
        let run = StudyRun {
            results: Vec::new(),
            computed: 0,
            cached: 0,
            wall_seconds: 0.0,
            split: (1, 1),
        };
        let empty = polars::prelude::DataFrame::empty();
        let command = format!("cargo study {}", b.name);
        let (md, svgs) = studies::report::render(&study, &run, &df, &empty, &command).unwrap();
        let committed = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        // The solver fingerprint is the solver's, not the report code's.
        let unfingerprinted = |s: &str| {
            s.lines()
                .map(|l| {
                    if l.starts_with("| solver |") {
                        "| solver |"
                    } else {
                        l
                    }
                })
                .collect::<Vec<_>>()
                .join("\n")
        };
        let (ours, theirs) = (sections(&md), sections(&committed));
        assert_eq!(
            ours.iter().map(|s| &s.0).collect::<Vec<_>>(),
            theirs.iter().map(|s| &s.0).collect::<Vec<_>>(),
            "{}: sections",
            b.name
        );
        for ((head, a), (_, c)) in ours.iter().zip(&theirs) {
            assert_eq!(
                unfingerprinted(a),
                unfingerprinted(c),
                "{}: section `{head}`",
                b.name
            );
        }
        for (name, svg) in &svgs {
            if name == "pressure_time.svg" || name.starts_with("frames") || name == "limit_load.svg"
            {
                continue;
            }
            let committed = std::fs::read_to_string(dir.join(name)).unwrap();
            assert!(*svg == committed, "{}: {name} differs", b.name);
        }
    }
}

/// Every committed report was made by the solver committed beside it: the `| solver |` line of
/// each `reports/<study>/summary.md` names this build's solver (version and source fingerprint).
/// A report from another solver fails the test, named with the command that regenerates it.
#[test]
fn committed_reports_are_from_the_committed_solver() {
    let want = format!("`{}`", studies::case_dir::SOLVER_VERSION);
    let mut stale = Vec::new();
    for b in studies::builtin::BUILTIN {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../reports")
            .join(b.name)
            .join("summary.md");
        let md = std::fs::read_to_string(&path).unwrap();
        let line = md.lines().find(|l| l.starts_with("| solver |"));
        match line {
            Some(l) if l.contains(&want) => {}
            _ => stale.push(format!(
                "reports/{}/summary.md: {} (regenerate it: cargo study {})",
                b.name,
                line.unwrap_or("no solver line"),
                b.name
            )),
        }
    }
    assert!(
        stale.is_empty(),
        "reports made by another solver than this one ({}):\n{}",
        studies::case_dir::SOLVER_VERSION,
        stale.join("\n")
    );
}

/// No committed report keeps a figure its summary no longer shows: every SVG in
/// `reports/<study>/` is linked from that study's `summary.md` (a figure dropped from a study, such
/// as `stability`'s bond-penalty map, goes with it).
#[test]
fn committed_reports_hold_no_orphan_figures() {
    let mut orphans = Vec::new();
    for b in studies::builtin::BUILTIN {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../reports")
            .join(b.name);
        let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            if name.ends_with(".svg") && !md.contains(&format!("({name})")) {
                orphans.push(format!("reports/{}/{name}", b.name));
            }
        }
    }
    assert!(orphans.is_empty(), "figures no summary links: {orphans:?}");
}

/// A table's columns: (name, type), in order.
fn schema(df: &DataFrame) -> Vec<(String, DataType)> {
    df.columns()
        .iter()
        .map(|c| (c.name().to_string(), c.dtype().clone()))
        .collect()
}

fn read_parquet(path: &Path) -> DataFrame {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    ParquetReader::new(file).finish().unwrap()
}

/// Every committed `reports/<study>/results.parquet` reads back with the schema (column names,
/// order and types) of the table the code makes for that study today, and the code writes that
/// schema: a table read from a committed report is the table a fresh run makes. The fresh table
/// is of cases that did not run, so its types are the code's, not a result's.
#[test]
fn committed_parquet_has_the_schema_a_fresh_table_writes() {
    let out = std::env::temp_dir().join(format!("indent-schema-{}", std::process::id()));
    for b in studies::builtin::BUILTIN {
        let study = studies::builtin::load(b.name).unwrap().unwrap();
        let results: Vec<CaseResult> = study
            .expand()
            .unwrap()
            .iter()
            .map(|c| CaseResult::could_not_run(c, CaseDir::of(&out, c), "not run".into()))
            .collect();
        let fresh = studies::results::table(&study, &results).unwrap();
        let dir = out.join(b.name);
        studies::results::write(&fresh, &dir).unwrap();
        let written = read_parquet(&dir.join("results.parquet"));
        assert_eq!(schema(&written), schema(&fresh), "{}: as written", b.name);
        let committed = read_parquet(
            &PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../reports")
                .join(b.name)
                .join("results.parquet"),
        );
        assert_eq!(schema(&committed), schema(&fresh), "{}: committed", b.name);
    }
    let _ = std::fs::remove_dir_all(&out);
}
