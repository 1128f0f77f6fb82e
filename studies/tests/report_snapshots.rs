//! Snapshot tests of the report tables: the `summary.md` of the `smoke` study, of a coarse
//! `size-effect` variant (mesh density 3, 10 ms), of the calibrated model fracturing to the paper's
//! stop and of a plastic collapse, at fixed precision with timings, the solver
//! fingerprint and paths filtered, so that any change in results fails a test. Snapshots live in
//! the top-level `snapshots/`; review changes with `cargo insta review` (or delete the `.snap`
//! and rerun to accept).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use studies::runner::{RunOptions, run_study};
use studies::study::StudyDef;

/// The summary of `study` run from scratch, with the results table.
fn summary_and_table(study: &StudyDef, tag: &str) -> (String, polars::prelude::DataFrame) {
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
    (md, df)
}

fn summary(study: &StudyDef, tag: &str) -> String {
    summary_and_table(study, tag).0
}

/// The summary of `study` followed by the numbers of the fracture and flow its table leaves out
/// (splits, plastic share) and those it rounds, one line per case at fixed precision.
fn summary_with_key_numbers(study: &StudyDef, tag: &str) -> String {
    let (mut md, df) = summary_and_table(study, tag);
    let col = |name: &str| studies::results::f64s(&df, name).unwrap();
    let (p, t, steps) = (col("p_peak_mpa"), col("t_peak_s"), col("steps"));
    let (broken, splits, fragments) = (col("bonds_broken"), col("splits"), col("fragments"));
    let (plastic, error) = (col("plastic_share"), col("balance_error"));
    md.push_str("\n## Key numbers\n\n");
    for k in 0..p.len() {
        md.push_str(&format!(
            "peak {:.4} MPa at {:.5} s, {} steps, {} bonds broken, {} splits, {} fragments, plastic share {:.4}, energy error {:.2e}\n",
            p[k], t[k], steps[k], broken[k], splits[k], fragments[k], plastic[k], error[k]
        ));
    }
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

/// The calibrated model at B = 0.6 m on a coarse mesh (density 2) run to the paper's stop: bonds
/// break, elements split, fragments free, the layer flows; the stop's time and pressure, the
/// counts, the plastic share and the energy error are pinned (about 15 s).
#[test]
fn fracture_to_the_paper_stop_summary() {
    let study = StudyDef::parse(
        r#"
        description = "The calibrated model (preset `calibrated-b0.6`) at mesh density 2, to the paper's stop."
        preset = "calibrated-b0.6"
        [scene]
        mesh.density = 2
        [axes]
        indenter.width = [0.6]
        "#,
        "fracture.toml",
        "fracture",
    )
    .unwrap();
    let md = summary_with_key_numbers(&study, "fracture");
    settings().bind(|| insta::assert_snapshot!("summary_fracture_calibrated-b0.6_density-2", md));
}

/// A plastic collapse: the smooth punch (B = 1 m) on rate-independent, non-softening Tresca
/// material (c = 1.5 MPa) on the conforming mixed cells at density 4, pushed 0.1 m, as in
/// `limit-load` (about 10 s): the plateau near (2 + π)c and the dissipation are pinned.
#[test]
fn plastic_collapse_summary() {
    let study = StudyDef::parse(
        r#"
        description = "The Tresca punch of `limit-load` on the conforming mixed cells at density 4."
        [scene]
        layer = { thickness = 20.0, half_width = 20.0, far_side = "roller" }
        model = { plasticity = true, failure = false }
        plastic = { mode = "rate-independent", softening = false, tension = 1e12, friction_deg = 0.0 }
        contact = { friction_deg = 0.0, cohesion = 0.0 }
        mesh = { cells = "mixed", continuum = "conforming", jitter = 0.2 }
        numerics = { strain = "log", damping = { kind = "local", alpha = 0.8 }, safety_factor = 0.4, track_distortion = true }
        indenter.velocity = 1.0
        run = { end_time = 1.0, end_penetration = 0.1, output_interval = 0.002, collapse_fraction = 0.0 }
        [axes]
        mesh.density = [4]
        "#,
        "collapse.toml",
        "collapse",
    )
    .unwrap();
    let md = summary_with_key_numbers(&study, "collapse");
    settings().bind(|| insta::assert_snapshot!("summary_plastic-collapse_tresca_density-4", md));
}
