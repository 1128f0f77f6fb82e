//! The findings of the built-in studies: every number that describes a result is a placeholder
//! rendered from the results, every placeholder renders from the committed results
//! (`reports/<study>/results.csv`), and a bad placeholder is an error naming the study and it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use studies::study::StudyDef;

fn committed_results(name: &str) -> polars::prelude::DataFrame {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../reports")
        .join(name)
        .join("results.csv");
    studies::results::read_csv(&path).unwrap()
}

fn render(study: &StudyDef) -> Result<String, studies::findings::FindingsError> {
    let df = committed_results(&study.name);
    let values = studies::findings::values(study, &df).unwrap();
    studies::findings::render(study, &df, &values)
}

/// Every built-in study's findings render from its committed results, with no brace left. With
/// `INDENT_PRINT_FINDINGS=1` the rendered findings are printed (to compare with the prose).
#[test]
fn builtin_findings_render_from_the_committed_results() {
    for b in studies::builtin::BUILTIN {
        let study = studies::builtin::load(b.name).unwrap().unwrap();
        let text = render(&study).unwrap_or_else(|e| panic!("{e}"));
        assert!(!text.contains(['{', '}']), "{}: {text}", b.name);
        if std::env::var_os("INDENT_PRINT_FINDINGS").is_some() {
            println!("===== {}\n{text}\n", b.name);
        }
    }
}

/// The smoke study with these findings.
fn smoke_with(findings: &str) -> Result<StudyDef, studies::study::StudyError> {
    let text = format!(
        "findings = \"{findings}\"\n{}",
        studies::builtin::find("smoke").unwrap().text
    );
    StudyDef::parse(&text, "smoke.toml", "smoke").and_then(studies::findings::checked)
}

/// Placeholders select rows by axis short names (numbers compare as numbers), aggregate, do
/// arithmetic and format; an unknown column, named value or function, a bad format or syntax is
/// an error when the study file is read (before any case runs), and a selector that matches no
/// case or several is one when the report is written; both name the study and the placeholder.
#[test]
fn placeholders_render_and_bad_ones_name_study_and_placeholder() {
    let ok = smoke_with(
        "{count(id)} cases; {p_peak_mpa[width=1,continuum=conforming]:.3} MPa; \
         {max(p_peak_mpa[width=0.6]):.2}; {(1-2)*3:+.1}; {{literal}}; `{-1:.1}`",
    )
    .unwrap();
    let text = render(&ok).unwrap();
    let df = committed_results("smoke");
    let p = studies::results::f64s(&df, "p_peak_mpa").unwrap();
    let want = format!(
        "4 cases; {:.3} MPa; {:.2}; −3.0; {{literal}}; `-1.0`",
        p[1],
        p[2].max(p[3])
    );
    assert_eq!(text, want);
    for (placeholder, at_parse, says) in [
        ("nope", true, "no column or axis `nope`"),
        ("convergence.order", true, "no value `convergence.order`"),
        ("p_peak_mpa[width=9]", false, "matches no case"),
        ("p_peak_mpa[width=1.0]", false, "matches 2 cases"),
        ("p_peak_mpa[colour=red]", true, "no column or axis `colour`"),
        ("median(p_peak_mpa)", true, "unknown function `median`"),
        ("p_peak_mpa[width=1,continuum=bonded]:x", true, "format `x`"),
        ("1 +", true, "expected a value"),
    ] {
        let e = match smoke_with(&format!("text {{{placeholder}}} text")) {
            Err(e) => {
                assert!(at_parse, "{placeholder}: rejected when read: {e}");
                assert!(e.to_string().starts_with("smoke.toml: "), "{e}");
                e.to_string()
            }
            Ok(study) => {
                assert!(!at_parse, "{placeholder}: not rejected when read");
                render(&study).unwrap_err().to_string()
            }
        };
        assert!(
            e.contains("study `smoke`") && e.contains(&format!("`{{{placeholder}}}`")),
            "{e}"
        );
        assert!(e.contains(says), "{placeholder}: {e}");
    }
}

/// Units after which a number is a measured quantity.
const UNITS: [&str; 6] = ["MPa", "%", "ms", "s", "×", "times"];

/// Inputs every study may quote: the paper's peaks (MPa) and collapse time (s), the model's
/// L0 = 0.32 m, base strengths T = 0.5 MPa and c = 1.5 MPa (and the 1.5 m fine zone), the 60 m
/// layer.
const INPUTS: [f64; 8] = [42.5, 72.0, 110.0, 0.3, 0.32, 0.5, 1.5, 60.0];

/// Numbers a study's findings quote that are neither its results nor its inputs above, with why.
fn quoted(study: &str) -> &'static [f64] {
    match study {
        // The fracture issue's 10% target on each peak, and the 5% bound on the kinetic energy
        // that quasi-static explicit runs are held to.
        "calibration" => &[
            10.0, 5.0,
            // The bonded continuum's committed calibration and size-effect before the preset
            // moved (43.7 and 75.9 MPa at 7.4 /m, B = 0.2 m jumping from 86.9 to 120.9 MPa), and
            // the conforming continuum at 7.4 /m (`size-effect --set strength.curve.rate=7.4`).
            43.7, 75.9, 7.4, 86.9, 120.9, 43.6, 76.1,
        ],
        // The fracture issue's 10% target.
        "calibration-fraction" => &[10.0],
        // The lock factors asserted in solver/tests/bearing.rs.
        "speed-accuracy" => &[2.5, 3.4],
        // The fracture issue's targets (each peak within 10%, the size exponent within 0.05) and
        // the rates of `calibration` either side of the preset's (7.25 below B = 0.2 m's jump,
        // 7.5 above it).
        "size-effect" => &[
            10.0, 0.05, 7.25, 7.5,
            // `calibration`'s two branches of B = 0.2 m (15% below and above the paper) and its
            // 7.5 /m row with its exponent, which this study does not run.
            15.0, 44.5, 77.6, 93.8, 0.42,
            // The bonded continuum's committed size-effect before the preset moved: the peaks
            // and exponent at 7.4 /m, the B = 0.2 m case's wall, the steps; the conforming
            // continuum's peaks at 7.4 /m (`--set strength.curve.rate=7.4`).
            43.7, 75.9, 120.9, 7.4, 0.60, 5137.0, 7.0e-7, 4.2e-7, 1.4e-7, 43.6, 76.1,
        ],
        // `size-effect`'s stop of the same case (45.2 MPa at 0.365 s); from the cases'
        // `history.csv` (no results column holds them): the first splits (0.366 s), the second
        // case's cascade (0.374 s, 4 ms after the preset's), its dip (42.9 MPa at 0.377 s, 1657
        // splits); from `studies/examples/separation.rs` on the preset from 0.36 s: the pairs at
        // its cascade (0.370 s: 1297 of 2166 touching pairs separated, 4723 separations; 43 of
        // its 130 separations before the first split with a 1 ms hold), the hold alone (about
        // 38 MPa, 83% of its peak; 3166 splits by 0.382 s) and fragment-size strength alone
        // (collapse at 0.371 s); the 1 ms hold; the step past the cascade (5e-7 s, 17 times
        // below) and s(κB) = 3.37; the preset's case before the snapped cut (47.6 MPa at
        // 0.386 s); the paper's first frame time; the target area (0.25 B²).
        "fragmentation" => &[
            45.2, 0.365, 0.366, 0.374, 4.0, 42.9, 0.377, 1657.0, 0.370, 1297.0, 2166.0, 4723.0,
            38.0, 83.0, 3166.0, 0.382, 0.371, 1.0, 5e-7, 17.0, 3.37, 47.6, 0.386, 0.12, 43.0,
            130.0, 0.25,
        ],
        // The 1% criterion on the peak.
        "domain" => &[1.0],
        // The 1% criterion of the domain test and the 5% criterion of the classical-limit tests
        // in solver/tests/bearing.rs; the bonded mixed density-8 pair's committed values before
        // it was left out (1.160 and 1.229 times the classical values, +0.2% and −0.7% from the
        // conforming mesh, 1380 of 2150 s of CPU).
        "limit-load" => &[1.0, 5.0, 1.160, 1.229, 0.2, 0.7, 1380.0, 2150.0],
        // The first split's time at each density, from the cases' `history.csv` (no results
        // column holds it), and the bonded continuum's point-check peaks before the preset moved.
        "mesh-peak" => &[0.295, 0.297, 0.294, 26.2, 16.6, 13.5],
        // Bonded squares' committed mesh-convergence before the conforming mesh became the
        // default (the pressures at densities 2 to 32, the observed order and the extrapolation),
        // and their elastic stiffness error at the paper's density (README, Cells).
        "mesh-convergence" => &[2.221, 3.016, 3.204, 3.131, 3.083, 0.61, 2.994, 10.0],
        // Bonded squares' committed size-strength at density 10 before the conforming mesh
        // became the default: constant strength, fragment and element measures.
        "size-strength" => &[0.65, 1.03, 2.7, 8.4, 5.3, 6.9, 14.3],
        // `stability-contact`'s penalties, which that study maps.
        // The energy held at the stop over the energy put in for the blow-ups (their reasons in
        // the report) and the classification's bound (solver/src/system/step.rs).
        "stability" => &[1e9, 1e10, 1.9, 8.2, 1.05],
        _ => &[],
    }
}

/// Numbers in `text` (`12`, `0.32`, `1e-2`, `1.75e11`), each with the text that follows it.
fn numbers(text: &str) -> Vec<(f64, String, &str)> {
    let b = text.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0
                || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.' || b[i - 1] == b'_'));
        if !starts {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        if i + 1 < b.len() && b[i] == b'e' {
            let mut j = i + 1;
            if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
                j += 1;
            }
            if j < b.len() && b[j].is_ascii_digit() {
                i = j;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
        }
        let token = &text[start..i];
        found.push((token.parse().unwrap(), token.to_string(), &text[i..]));
    }
    found
}

/// What a number is followed by marks it as a measured quantity: a decimal, or a unit.
fn is_quantity(token: &str, after: &str) -> bool {
    let after = after.trim_start_matches(' ');
    token.contains(['.', 'e'])
        || UNITS.iter().any(|u| {
            after.starts_with(u)
                && !after[u.len()..]
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_alphanumeric())
        })
}

/// The findings of every built-in study contain no literal result: once the placeholders are
/// removed, every decimal number and every number with a unit (MPa, %, s, ms, ×, times) is an
/// axis value, a number of the study's description or inline scene, one of the inputs above or
/// one quoted number listed for the study.
#[test]
fn builtin_findings_have_no_literal_result_numbers() {
    let mut bad = Vec::new();
    for b in studies::builtin::BUILTIN {
        let study = studies::builtin::load(b.name).unwrap().unwrap();
        let mut text = study.findings.clone();
        for p in studies::findings::placeholders(&study.findings) {
            text = text.replacen(&format!("{{{p}}}"), " ", 1);
        }
        let mut allowed: Vec<f64> = INPUTS.to_vec();
        allowed.extend(quoted(b.name));
        for axis in study.axes() {
            for v in &axis.values {
                allowed.extend(numbers(&v.to_string()).iter().map(|n| n.0));
            }
        }
        allowed.extend(numbers(&study.description).iter().map(|n| n.0));
        for k in &study.scene_keys {
            allowed.extend(numbers(k).iter().map(|n| n.0));
        }
        for (value, token, after) in numbers(&text) {
            let known = allowed
                .iter()
                .any(|a| (a - value).abs() <= 1e-9 * a.abs().max(1.0));
            if is_quantity(&token, after) && !known {
                let context: String = after.chars().take(20).collect();
                bad.push(format!("{}: `{token}{context}`", b.name));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "literal numbers in findings (make them placeholders):\n{}",
        bad.join("\n")
    );
}

/// The check catches a literal result and passes a placeholder.
#[test]
fn the_literal_number_check_catches_a_typed_result() {
    let n = numbers("peak 8.36 MPa at 0.105 s, 36 of 40, −45% and 1e-2 /s");
    let flagged: Vec<&str> = n
        .iter()
        .filter(|(_, t, a)| is_quantity(t, a))
        .map(|(_, t, _)| t.as_str())
        .collect();
    assert_eq!(flagged, ["8.36", "0.105", "45", "1e-2"]);
}
