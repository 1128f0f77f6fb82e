//! Fingerprints the solver's source so that the case cache is invalidated by any change to the
//! physics, not only by a version bump: `SOLVER_FINGERPRINT` is FNV-1a over the solver's
//! `Cargo.toml` and every file under `solver/src`, in sorted path order.

use std::path::{Path, PathBuf};

// The crate's FNV-1a, so the fingerprint and the case hashes share one implementation.
#[allow(dead_code)]
#[path = "src/hash.rs"]
mod hash;

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn main() {
    // The lexical parent, not `..`: the workspace may reach this crate through a symlink.
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let solver = manifest.parent().unwrap_or(&manifest).join("solver");
    let mut paths = Vec::new();
    files(&solver.join("src"), &mut paths);
    paths.sort();
    paths.insert(0, solver.join("Cargo.toml"));
    let mut h = hash::OFFSET;
    let mut any = false;
    for p in &paths {
        let Ok(bytes) = std::fs::read(p) else {
            continue;
        };
        any = true;
        let rel = p
            .strip_prefix(&solver)
            .unwrap_or(p)
            .to_string_lossy()
            .into_owned();
        for piece in [rel.as_bytes(), &[0], &bytes, &[0]] {
            h = hash::fnv1a_extend(h, piece);
        }
    }
    let fingerprint = if any {
        format!("{h:016x}")
    } else {
        "unknown".to_string()
    };
    println!("cargo:rustc-env=SOLVER_FINGERPRINT={fingerprint}");
    println!("cargo:rerun-if-changed={}", solver.join("src").display());
    println!(
        "cargo:rerun-if-changed={}",
        solver.join("Cargo.toml").display()
    );
}
