//! The `indent` binary and scene files as a user meets them: bad input gets one clear line naming
//! the file, the key and what was expected, and exit code 2; a good case writes its files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

fn indent(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_indent"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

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

fn tempdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("indent-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
