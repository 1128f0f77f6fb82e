//! The guards against runaway input: a mesh that would be too large and a study with too many
//! cases are refused up front (before any meshing or expansion) with exit code 2 and one line
//! naming the key, the estimate and the flag that raises the limit.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::indent;

use std::path::PathBuf;

fn tempdir(tag: &str) -> PathBuf {
    common::tempdir("guards", tag)
}

/// `mesh.density = 1e7` (which would mesh for minutes and exhaust memory) is refused by the
/// element estimate: in a study through `--set`, in `indent run` of a scene file, and with
/// `indent run --density`; nothing is written.
#[test]
fn runaway_density_is_refused_before_meshing() {
    let dir = tempdir("density");
    let out = dir.join("out");
    let (code, _, err) = indent(&[
        "study",
        "smoke",
        "--set",
        "mesh.density=1e7",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    for want in ["`mesh.density` = 1e7", "estimated", "--max-elements"] {
        assert!(err.contains(want), "missing {want:?}: {err}");
    }
    assert!(!out.join("cases").exists(), "a case folder was created");

    let scene = dir.join("huge.toml");
    std::fs::write(&scene, "[mesh]\ndensity = 1e7\n").unwrap();
    let run_out = dir.join("run");
    let (code, _, err) = indent(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        run_out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    for want in ["huge.toml", "`mesh.density` = 1e7", "--max-elements"] {
        assert!(err.contains(want), "missing {want:?}: {err}");
    }
    assert!(!run_out.exists());

    let (code, _, err) = indent(&["run", "--density", "1e7", "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--max-elements"), "{err}");
}

/// The limit is a flag: a small limit refuses the smoke study's meshes, naming the limit.
#[test]
fn element_limit_is_a_flag() {
    let dir = tempdir("limit");
    let (code, _, err) = indent(&[
        "study",
        "smoke",
        "--max-elements",
        "100",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("limit of 100"), "{err}");
}

/// Six axes of ten values (a million cases) are refused before expansion, naming the axes, the
/// count and `--max-cases`.
#[test]
fn million_case_study_is_refused_before_expansion() {
    let dir = tempdir("cases");
    let values = |a: f64, step: f64| {
        (0..10)
            .map(|i| format!("{}", a + step * i as f64))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let text = format!(
        "[scene]\nmesh.density = 3\n[axes]\nindenter.width = [{}]\nbond.penalty_factor = [{}]\nnumerics.safety_factor = [{}]\nmesh.grading = [{}]\nlayer.thickness = [{}]\nlayer.half_width = [{}]\n",
        values(0.1, 0.1),
        values(10.0, 5.0),
        values(0.1, 0.05),
        values(0.1, 0.05),
        values(15.0, 1.0),
        values(15.0, 1.0),
    );
    let study = dir.join("six-axes.toml");
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let (code, _, err) = indent(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    for want in [
        "six-axes.toml",
        "1000000 cases",
        "indenter.width (10)",
        "--max-cases",
    ] {
        assert!(err.contains(want), "missing {want:?}: {err}");
    }
    assert!(!out.exists());
}

/// An end time that would run for ever (`--end-time 1e300`, or `run.end_time = 1e300` in a study)
/// is refused by the element-step estimate (elements × end time / estimated step, against
/// `--max-element-steps`, 1e12 by default): exit 2, one line naming `run.end_time`, the estimate
/// and the flag, and nothing is written. The paper's own end time (0.5 s, 1.0e9 element-steps
/// estimated for B = 1 m) passes, and raising the limit lets the long case through the guard
/// (checked with `--plan`, which runs nothing).
#[test]
fn runaway_end_time_is_refused_before_running() {
    let dir = tempdir("end-time");
    let run_out = dir.join("run");
    let (code, _, err) = indent(&[
        "run",
        "--preset",
        "calibrated-b1.0",
        "--end-time",
        "1e300",
        "--out",
        run_out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    for want in [
        "`run.end_time` = 1e300",
        "element-steps",
        "--max-element-steps",
    ] {
        assert!(err.contains(want), "missing {want:?}: {err}");
    }
    assert!(!run_out.exists());

    let out = dir.join("study");
    let (code, _, err) = indent(&[
        "study",
        "size-effect",
        "--set",
        "run.end_time=1000",
        "--out",
        out.to_str().unwrap(),
        "--plan",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--max-element-steps"), "{err}");
    let (code, _, err) = indent(&[
        "study",
        "size-effect",
        "--set",
        "run.end_time=1000",
        "--max-element-steps",
        "1e13",
        "--out",
        out.to_str().unwrap(),
        "--plan",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = indent(&["study", "size-effect", "--max-element-steps", "0", "--plan"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--max-element-steps"), "{err}");
}
