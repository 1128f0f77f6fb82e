//! A study planned into a manifest and run one case at a time (as Slurm array tasks do): the plan
//! runs nothing, `indent case run` fills the same case folders and cache as the local runner, a
//! killed or corrupted case is recomputed alone on a rerun, and the collected report equals a
//! local run's.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::indent;

use std::path::{Path, PathBuf};
use std::process::Command;

fn tempdir(tag: &str) -> PathBuf {
    common::tempdir("manifest", tag)
}

/// Runs every index of the manifest with `indent case run`; returns, per index, whether the case
/// was `cached` (true) or `ran` (false).
fn run_all(manifest: &Path, n: usize) -> Vec<bool> {
    (0..n)
        .map(|i| {
            let (code, out, err) = indent(&[
                "case",
                "run",
                "--manifest",
                manifest.to_str().unwrap(),
                "--index",
                &i.to_string(),
                "--quiet",
            ]);
            assert_eq!(code, 0, "case {i}: {err}");
            assert_eq!(out.lines().count(), 1, "one line per case: {out}");
            if out.starts_with(&format!("case {i}: cached: ")) {
                true
            } else {
                assert!(out.starts_with(&format!("case {i}: ran: ")), "{out}");
                false
            }
        })
        .collect()
}

/// The table without the timing columns, which differ from run to run.
fn results(dir: &Path) -> polars::prelude::DataFrame {
    studies::results::without_timings(
        &studies::results::read_csv(&dir.join("report").join("results.csv")).unwrap(),
    )
}

/// `--plan` prints every case with its estimates and writes the manifest, running nothing; each
/// index then runs into `cases/<id>/`. A case whose summary was corrupted and one killed while
/// writing it (its summary gone, a partial temporary file left) are the only ones a rerun of all
/// indices recomputes; `--collect` renders the report, and its results equal a local run's.
#[test]
fn killed_case_is_recomputed_alone_and_collect_equals_a_local_run() {
    let dir = tempdir("killed");
    let out = dir.join("array");
    let (code, stdout, err) = indent(&["study", "smoke", "--out", out.to_str().unwrap(), "--plan"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("smoke: 4 cases"), "{stdout}");
    assert!(stdout.contains("total: 4 cases"), "{stdout}");
    let manifest = out.join("manifest.toml");
    assert!(manifest.is_file());
    assert!(!out.join("cases").exists(), "--plan ran something");

    assert_eq!(run_all(&manifest, 4), [false; 4]);
    assert_eq!(
        run_all(&manifest, 4),
        [true; 4],
        "a second run is a cache hit"
    );

    let m = studies::plan::Manifest::read(&manifest).unwrap();
    let case = |i: usize| out.join("cases").join(&m.cases[i].id);
    let summary = case(1).join("summary.json");
    let text = std::fs::read_to_string(&summary).unwrap();
    std::fs::write(&summary, &text[..text.len() / 2]).unwrap();
    std::fs::remove_file(case(2).join("summary.json")).unwrap();
    std::fs::write(case(2).join("summary.json.node7-4242-0.tmp"), &text[..10]).unwrap();
    assert_eq!(run_all(&manifest, 4), [true, false, false, true]);

    let (code, _, err) = indent(&[
        "study",
        "smoke",
        "--out",
        out.to_str().unwrap(),
        "--collect",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let local = dir.join("local");
    let (code, _, err) = indent(&[
        "study",
        "smoke",
        "--out",
        local.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (results(&out), results(&local));
    assert!(a.equals_missing(&b), "collected:\n{a}\nlocal:\n{b}");
}

/// `--collect` before every case is computed fails with exit 1, naming the missing cases.
#[test]
fn collect_names_missing_cases() {
    let dir = tempdir("missing");
    let out = dir.join("out");
    let (code, _, err) = indent(&["study", "smoke", "--out", out.to_str().unwrap(), "--plan"]);
    assert_eq!(code, 0, "{err}");
    let manifest = out.join("manifest.toml");
    let (code, _, err) = indent(&[
        "case",
        "run",
        "--manifest",
        manifest.to_str().unwrap(),
        "--index",
        "0",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = indent(&[
        "study",
        "smoke",
        "--out",
        out.to_str().unwrap(),
        "--collect",
        "--quiet",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("3 of 4 cases are not in"), "{err}");
    assert!(err.contains("width-1.0_continuum-conforming"), "{err}");
}

/// Bad manifests and indices are exit 2 with one line naming the file: an index past the end
/// (also one whose first case overflows), a hash that this build does not give (the solver changed since the plan), a missing file.
#[test]
fn bad_manifest_input_is_one_line() {
    let dir = tempdir("bad");
    let out = dir.join("out");
    let (code, _, err) = indent(&["study", "smoke", "--out", out.to_str().unwrap(), "--plan"]);
    assert_eq!(code, 0, "{err}");
    let manifest = out.join("manifest.toml");
    let path = manifest.to_str().unwrap();
    let (code, _, err) = indent(&["case", "run", "--manifest", path, "--index", "4"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("manifest.toml") && err.contains("4 cases"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    // An index whose first case overflows (index × chunk past usize) is past the end too.
    let huge = usize::MAX.to_string();
    let (code, _, err) = indent(&[
        "case",
        "run",
        "--manifest",
        path,
        "--index",
        &huge,
        "--chunk",
        "2",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("manifest.toml") && err.contains("4 cases") && err.contains(&huge),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");

    let m = studies::plan::Manifest::read(&manifest).unwrap();
    let text = std::fs::read_to_string(&manifest).unwrap();
    let stale = dir.join("stale.toml");
    std::fs::write(&stale, text.replace(&m.cases[0].hash, "0123456789abcdef")).unwrap();
    let (code, _, err) = indent(&[
        "case",
        "run",
        "--manifest",
        stale.to_str().unwrap(),
        "--index",
        "0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("stale.toml") && err.contains("plan again"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");

    let (code, _, err) = indent(&[
        "case",
        "run",
        "--manifest",
        "/nonexistent/m.toml",
        "--index",
        "0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/nonexistent/m.toml"), "{err}");
}

/// `--slurm` where sbatch is not available writes the manifest and an sbatch script over it (an
/// array of one task per chunk, with the resources asked for and absolute paths) and prints the
/// command to submit it and the one to collect.
#[test]
fn slurm_writes_the_script_and_prints_the_commands() {
    let dir = tempdir("slurm");
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let out = std::path::absolute(&out).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_indent"))
        .args([
            "study",
            "smoke",
            "--out",
            out_s,
            "--slurm",
            "--partition",
            "short",
            "--time",
            "0:10:00",
            "--chunk",
            "3",
            "--cpus-per-task",
            "2",
            "--array-limit",
            "8",
            "--quiet",
        ])
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    let script_path = out.join("slurm").join("smoke.sbatch");
    assert!(stdout.contains("sbatch is not available"), "{stdout}");
    assert!(
        stdout.contains(&format!("indent study smoke --out {out_s} --collect")),
        "{stdout}"
    );
    let script = std::fs::read_to_string(&script_path).unwrap();
    for line in [
        "#SBATCH --array=0-1%8",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --time=0:10:00",
        "#SBATCH --partition=short",
        &format!("#SBATCH --output={}/slurm/%A_%a.out", out.display()),
        &format!(
            "case run --manifest {}/manifest.toml --index \"$SLURM_ARRAY_TASK_ID\" --chunk 3",
            out.display()
        ),
    ] {
        assert!(script.contains(line), "missing {line:?}:\n{script}");
    }
    assert!(!out.join("cases").exists(), "--slurm ran something locally");
}
