//! The `indent` binary and scene files as a user meets them: bad input gets one clear line naming
//! the file, the key and what was expected, and exit code 2; a good case writes its files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::indent;

use std::path::Path;
use std::process::Command;

fn scene_file(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Each kind of bad scene is rejected with exit code 2 and a message that names the file and the
/// key: an unknown key, a wrong type, a negative size, NaN, and a missing file.
#[test]
fn bad_scene_files_name_file_and_key() {
    let dir = tempdir("bad");
    let cases = [
        (
            "unknown.toml",
            "[indenter]\nwidht = 1.0\n",
            "unknown field `widht`",
        ),
        (
            "type.toml",
            "[mesh]\ndensity = \"ten\"\n",
            "invalid type: string \"ten\", expected f64",
        ),
        (
            "negative.toml",
            "[layer]\nthickness = -60.0\n",
            "`layer.thickness` = -60",
        ),
        (
            "nan.toml",
            "[indenter]\nvelocity = nan\n",
            "`indenter.velocity` = NaN",
        ),
        (
            "section.toml",
            "[indentor]\nwidth = 1.0\n",
            "unknown field `indentor`",
        ),
    ];
    for (name, text, expect) in cases {
        let path = scene_file(&dir, name, text);
        let (code, _, err) = indent(&["run", &path, "--quiet"]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name) && err.contains(expect), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: one line expected: {err}");
    }
    let (code, _, err) = indent(&["run", "/nonexistent/scene.toml", "--quiet"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("/nonexistent/scene.toml") && err.contains("cannot read"),
        "{err}"
    );
    let (code, _, err) = indent(&["run", "--preset", "paper-b9", "--quiet"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("paper-b9") && err.contains("paper-b1.0"),
        "{err}"
    );
}

/// A small case (15 m layer, density 4, 2 ms) runs to the end and writes case.toml, history.csv,
/// summary.json and the requested frame as two SVGs (fragments, stress) and a VTU; the resolved case.toml reads back as the
/// same scene.
#[test]
fn run_writes_case_files() {
    let dir = tempdir("run");
    let path = scene_file(
        &dir,
        "small.toml",
        "[layer]\nthickness = 15.0\nhalf_width = 15.0\n[mesh]\ndensity = 4\n[run]\nend_time = 0.002\noutput_interval = 0.0005\nframes = [0.001]\n",
    );
    let out = dir.join("out");
    let (code, stdout, err) = indent(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("Finished"), "{stdout}");
    for f in ["case.toml", "history.csv", "summary.json"] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let frames: Vec<_> = std::fs::read_dir(out.join("frames")).unwrap().collect();
    assert_eq!(frames.len(), 3, "fragment SVG, stress SVG and VTU");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(history.lines().count() >= 5, "{history}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "finished");
    let original = studies::case::load_scene(Path::new(&path)).unwrap();
    let resolved = studies::case::load_scene(&out.join("case.toml")).unwrap();
    assert_eq!(original, resolved);
}

/// `indent list` shows every built-in study with its description, and the presets.
#[test]
fn list_shows_builtin_studies_and_presets() {
    let (code, out, _) = indent(&["list"]);
    assert_eq!(code, 0);
    for b in studies::builtin::BUILTIN {
        assert!(
            out.contains(&format!("  {}\n", b.name)),
            "{}: {out}",
            b.name
        );
    }
    assert!(
        out.contains("paper-b0.2") && out.contains("three indenter widths"),
        "{out}"
    );
}

/// Every subcommand has `--help` with examples.
#[test]
fn every_subcommand_has_help_with_examples() {
    for sub in ["study", "run", "list"] {
        let (code, out, _) = indent(&[sub, "--help"]);
        assert_eq!(code, 0, "{sub}");
        assert!(out.contains("Example"), "{sub}: {out}");
    }
    let (_, out, _) = indent(&["study", "--help"]);
    for flag in [
        "--out", "--jobs", "--force", "--quiet", "--frames", "--set", "--report",
    ] {
        assert!(out.contains(flag), "{flag}: {out}");
    }
}

/// Bad study input is one line naming the file or name and the key, with exit code 2.
#[test]
fn bad_studies_exit_2_naming_file_and_key() {
    let dir = tempdir("badstudy");
    let path = scene_file(&dir, "typo.toml", "[axes]\nindenter.widht = [1.0, 0.6]\n");
    let (code, _, err) = indent(&["study", &path, "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("unknown key `indenter.widht`") && err.contains("typo.toml"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    let (code, _, err) = indent(&["study", "size-efect", "--quiet"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("size-efect") && err.contains("size-effect"),
        "{err}"
    );
    let (code, _, err) = indent(&["study", "smoke", "--set", "mesh.density=-3", "--quiet"]);
    assert_eq!(code, 2);
    assert!(err.contains("`mesh.density` = -3"), "{err}");
    let (code, _, err) = indent(&["study", "/nonexistent/s.toml", "--quiet"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
}

const USER_STUDY: &str = "[scene]\nlayer = { thickness = 15.0, half_width = 15.0 }\nmesh.density = 3\nrun = { end_time = 0.003, output_interval = 0.0005, collapse_fraction = 0.0 }\n[axes]\nindenter.width = [1.0, 0.6]\n";

/// A user's study file runs to OUT/cases and OUT/report; a rerun takes every case from the
/// cache.
#[test]
fn user_study_writes_cases_and_report_and_reruns_from_cache() {
    let dir = tempdir("user");
    let path = scene_file(&dir, "mine.toml", USER_STUDY);
    let out = dir.join("out");
    let args = [
        "study",
        &path,
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ];
    let (code, stdout, err) = indent(&args);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("(2 computed, 0 cached)"), "{stdout}");
    for f in [
        "summary.md",
        "results.parquet",
        "results.csv",
        "pressure_time.svg",
    ] {
        assert!(out.join("report").join(f).is_file(), "{f}");
    }
    for id in ["width-1.0", "width-0.6"] {
        for f in ["case.toml", "history.csv", "summary.json"] {
            assert!(out.join("cases").join(id).join(f).is_file(), "{id}/{f}");
        }
    }
    assert!(
        err.contains("[2/2]"),
        "plain progress lines off a terminal: {err}"
    );
    let (code, stdout, _) = indent(&args);
    assert_eq!(code, 0);
    assert!(stdout.contains("(0 computed, 2 cached)"), "{stdout}");
}

/// A study with a case far above the critical time step (3 times) exits 1 (some cases failed),
/// but still writes its report. (The default conforming continuum runs stably to 1.1 times its
/// conservative step and diverges from 1.5 times, `stability`; 3 times leaves no doubt.)
#[test]
fn diverged_case_gives_exit_code_1() {
    let dir = tempdir("diverged");
    let text = USER_STUDY
        .replace("end_time = 0.003", "end_time = 0.01")
        .replace(
            "indenter.width = [1.0, 0.6]",
            "numerics.safety_factor = [0.8, 3.0]",
        );
    let path = scene_file(&dir, "unstable.toml", &text);
    let out = dir.join("out");
    let (code, stdout, err) = indent(&["study", &path, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 1, "{stdout}{err}");
    assert!(err.contains("1 of 2 cases diverged"), "{err}");
    assert!(out.join("report/summary.md").is_file());
}

/// A study killed part way loses no finished case: the rerun computes only what was not done.
#[test]
fn killed_study_resumes() {
    let dir = tempdir("killed");
    let text = USER_STUDY
        .replace("end_time = 0.003", "end_time = 0.04")
        .replace("[1.0, 0.6]", "[1.0, 0.9, 0.8]");
    let path = scene_file(&dir, "long.toml", &text);
    let out = dir.join("out");
    let args = [
        "study",
        &path,
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "1",
        "--quiet",
    ];
    let mut child = Command::new(env!("CARGO_BIN_EXE_indent"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let done = |out: &Path| {
        ["width-1.0", "width-0.9", "width-0.8"]
            .iter()
            .filter(|id| out.join("cases").join(id).join("summary.json").is_file())
            .count()
    };
    let start = std::time::Instant::now();
    while done(&out) == 0 && start.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = done(&out);
    assert!(finished >= 1, "no case finished before the kill");
    let (code, stdout, err) = indent(&args[..args.len() - 1]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains(&format!("({} computed, {finished} cached)", 3 - finished)),
        "{finished} finished before the kill: {stdout}"
    );
}

fn tempdir(tag: &str) -> std::path::PathBuf {
    common::tempdir("cli", tag)
}

/// `indent run --set KEY=VALUE` changes the scene as `indent study --set` does: the value reaches
/// the resolved case.toml, and an unknown key or a value of the wrong type is exit 2 with one
/// line naming the key; `--threads 0` is refused likewise.
#[test]
fn run_set_changes_the_scene_and_refuses_bad_keys() {
    let dir = tempdir("run-set");
    let out = dir.join("out");
    let (code, _, err) = indent(&[
        "run",
        "--preset",
        "paper-b1.0",
        "--set",
        "mesh.density=3",
        "--set",
        "layer.thickness=15.0",
        "--end-time",
        "0.001",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    let resolved = studies::case::load_scene(&out.join("case.toml")).unwrap();
    assert_eq!(
        (resolved.mesh.density, resolved.layer.thickness),
        (3.0, 15.0)
    );
    for (arg, expect) in [
        ("mesh.densty=4", "unknown key `mesh.densty`"),
        ("mesh.density=abc", "`mesh.density`"),
    ] {
        let (code, _, err) = indent(&["run", "--set", arg, "--end-time", "0.001", "--quiet"]);
        assert_eq!(code, 2, "{arg}: {err}");
        assert!(err.contains(expect), "{arg}: {err}");
        assert_eq!(err.lines().count(), 1, "{arg}: {err}");
    }
    let (code, _, err) = indent(&["run", "--threads", "0", "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--threads"), "{err}");
}

/// `--frames` means the same on `study` and `run`: with times, frames at those times in every
/// case; alone, at half and the full end time (these scenes have no `run.frames`); a negative
/// time is exit 2 with one line naming `--frames`. (The stems compared leave out the last digit:
/// a frame is named by the time of the step that takes it, 1e-5 s after the time asked here.)
#[test]
fn frames_mean_the_same_on_study_and_run() {
    let dir = tempdir("frames");
    let stems = |frames: &Path| -> Vec<String> {
        let mut s: Vec<String> = std::fs::read_dir(frames)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "svg"))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .filter(|s| s != "frame_final" && !s.ends_with("_stress"))
            .map(|s| s[..s.len() - 1].to_string())
            .collect();
        s.sort();
        s
    };
    let path = scene_file(&dir, "mine.toml", USER_STUDY);
    let out = dir.join("study");
    let o = out.to_str().unwrap();
    let (code, _, err) = indent(&[
        "study",
        &path,
        "--out",
        o,
        "--frames",
        "0.001,0.002",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let study_frames = stems(&out.join("cases/width-1.0/frames"));
    // Frames are named by the time of the step that takes them, within a step of the time asked.
    assert_eq!(study_frames, ["frame_00.0010", "frame_00.0020"]);
    let (code, _, err) = indent(&["study", &path, "--out", o, "--frames=-1", "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--frames") && err.trim().lines().count() == 1,
        "{err}"
    );

    let scene = scene_file(
        &dir,
        "one.toml",
        "layer = { thickness = 15.0, half_width = 15.0 }\nmesh.density = 3\nrun = { end_time = 0.002 }\n",
    );
    let run_out = dir.join("run");
    let r = run_out.to_str().unwrap();
    let (code, _, err) = indent(&["run", &scene, "--out", r, "--frames", "0.001", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(stems(&run_out.join("frames")), ["frame_00.0010"]);
    let run_out = dir.join("run-default");
    let r = run_out.to_str().unwrap();
    let (code, _, err) = indent(&["run", &scene, "--out", r, "--frames", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        stems(&run_out.join("frames")),
        ["frame_00.0010", "frame_00.0020"]
    );
}

/// Every numeric option out of its range is exit 2 with one line naming the option and the
/// limit, before anything runs: counts of 0 or below, an index past `usize`, an index whose chunk
/// overflows, guard limits of 0, negative or non-finite times and densities.
#[test]
fn out_of_range_numbers_are_one_line_exit_2() {
    let dir = tempdir("ranges");
    let study = scene_file(&dir, "mine.toml", USER_STUDY);
    let out = dir.join("out");
    let (code, _, err) = indent(&["study", &study, "--out", out.to_str().unwrap(), "--plan"]);
    assert_eq!(code, 0, "{err}");
    let manifest = out.join("manifest.toml");
    let m = manifest.to_str().unwrap();
    let case = |extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = ["case", "run", "--manifest", m]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let study_with = |extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = ["study", study.as_str(), "--out", out.to_str().unwrap()]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let run = |extra: &[&'static str]| -> Vec<String> {
        let mut v = vec!["run".to_string()];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    // (arguments, the option the message names, the limit it states)
    let cases: Vec<(Vec<String>, &str, &str)> = vec![
        (
            case(&["--index", "18446744073709551615", "--chunk", "2"]),
            "--chunk 2",
            "past any manifest (the manifest has 2 cases)",
        ),
        (
            case(&["--index", "18446744073709551616"]),
            "--index",
            "from 0 to 18446744073709551615",
        ),
        (case(&["--index", "-1"]), "--index", "from 0 to"),
        (
            case(&["--index", "0", "--chunk", "0"]),
            "--chunk",
            "at least 1",
        ),
        (
            case(&["--index", "0", "--jobs", "0"]),
            "--jobs",
            "at least 1",
        ),
        (
            case(&["--index", "0", "--threads", "0"]),
            "--threads",
            "at least 1",
        ),
        (
            case(&["--index", "0", "--max-elements", "0"]),
            "--max-elements",
            "at least 1",
        ),
        (study_with(&["--jobs", "0"]), "--jobs", "at least 1"),
        (study_with(&["--jobs", "-1"]), "--jobs", "from 1 to"),
        (
            study_with(&["--jobs", "99999999999999999999999"]),
            "--jobs",
            "from 1 to 18446744073709551615",
        ),
        (study_with(&["--threads", "0"]), "--threads", "at least 1"),
        (
            study_with(&["--max-elements", "0"]),
            "--max-elements",
            "at least 1",
        ),
        (
            study_with(&["--max-cases", "0"]),
            "--max-cases",
            "at least 1",
        ),
        (
            study_with(&["--frames", "0.001,nan"]),
            "--frames",
            "finite and not negative",
        ),
        (
            study_with(&["--frames", "-1"]),
            "--frames",
            "finite and not negative",
        ),
        (
            study_with(&["--slurm", "--chunk", "0"]),
            "--chunk",
            "at least 1",
        ),
        (
            study_with(&["--slurm", "--cpus-per-task", "0"]),
            "--cpus-per-task",
            "at least 1",
        ),
        (
            study_with(&["--slurm", "--array-limit", "0"]),
            "--array-limit",
            "at least 1",
        ),
        (
            run(&["--end-time", "-1"]),
            "--end-time",
            "finite and above 0",
        ),
        (
            run(&["--end-time", "nan"]),
            "--end-time",
            "finite and above 0",
        ),
        (
            run(&["--end-time", "0"]),
            "--end-time",
            "finite and above 0",
        ),
        (run(&["--density", "0"]), "--density", "at least 1"),
        (run(&["--density", "NaN"]), "--density", "at least 1"),
        (run(&["--density", "-3"]), "--density", "at least 1"),
        (
            run(&["--max-elements", "0"]),
            "--max-elements",
            "at least 1",
        ),
        (run(&["--threads", "0"]), "--threads", "at least 1"),
        (
            run(&["--frames", "inf"]),
            "--frames",
            "finite and not negative",
        ),
        (
            run(&["--frames=-0.5"]),
            "--frames",
            "finite and not negative",
        ),
    ];
    for (args, option, limit) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = indent(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(option) && err.contains(limit),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    assert!(!out.join("cases").exists(), "a refused command ran a case");
}
