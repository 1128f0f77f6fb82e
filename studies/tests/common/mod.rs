//! Helpers shared by the tests that drive the `indent` binary.
// Each test crate uses only some of these.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

/// Runs the `indent` binary with `args`; returns its exit code, stdout and stderr.
pub fn indent(args: &[&str]) -> (i32, String, String) {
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

/// An empty temporary folder `indent-<suite>-<tag>-<pid>`.
pub fn tempdir(suite: &str, tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("indent-{suite}-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
