//! Study expansion: counts, ids and hashes are stable; zip and cartesian behave; bad study files
//! are rejected with the file, the key and what was expected.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use studies::study::{StudyDef, StudyError};

fn parse(text: &str) -> Result<StudyDef, StudyError> {
    StudyDef::parse(text, "test.toml", "test")
}

fn err(text: &str) -> String {
    match parse(text).and_then(|s| s.expand().map(|_| s)) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Two crossed axes of 3 and 2 values give 6 cases, first axis slowest, with ids from the
/// varying axes only (a single-valued axis is an override, not part of the id).
#[test]
fn cartesian_product_counts_and_ids() {
    let s = parse(
        r#"
        preset = "paper-b1.0"
        [axes]
        indenter.width = [1.0, 0.6, 0.2]
        mesh.density = [4, 8]
        run.end_time = [0.01]
        "#,
    )
    .unwrap();
    let cases = s.expand().unwrap();
    assert_eq!(cases.len(), 6);
    let ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "width-1.0_density-4",
            "width-1.0_density-8",
            "width-0.6_density-4",
            "width-0.6_density-8",
            "width-0.2_density-4",
            "width-0.2_density-8"
        ]
    );
    assert_eq!(cases[3].scene.indenter.width, 0.6);
    assert_eq!(cases[3].scene.mesh.density, 8.0);
    assert!(cases.iter().all(|c| c.scene.run.end_time == 0.01));
    assert_eq!(cases[3].params.len(), 3);
}

/// Axes in a zip group vary together: 2 zipped × 3 crossed = 6 cases, and the zipped pair never
/// mixes.
#[test]
fn zip_groups_vary_together() {
    let s = parse(
        r#"
        [axes]
        indenter.width = [1.0, 0.6, 0.2]
        [[zip]]
        numerics.safety_factor = [0.5, 0.9]
        bond.penalty_factor = [20.0, 50.0]
        "#,
    )
    .unwrap();
    let cases = s.expand().unwrap();
    assert_eq!(cases.len(), 6);
    for c in &cases {
        let pair = (c.scene.numerics.safety_factor, c.scene.bond.penalty_factor);
        assert!(pair == (0.5, 20.0) || pair == (0.9, 50.0), "{pair:?}");
    }
    assert_eq!(
        cases[1].id,
        "width-1.0_safety_factor-0.9_penalty_factor-50.0"
    );
}

/// The same file gives the same ids and hashes every time; changing one value changes only the
/// hashes of the cases that use it; ids are filename-safe; tables (tagged enums) are axis values.
#[test]
fn ids_and_hashes_are_stable_and_filename_safe() {
    let text = r#"
        [axes]
        numerics.damping = [{ kind = "none" }, { kind = "local", alpha = 0.8 }]
        contact.friction_deg = [30.0, 10.0]
        "#;
    let a = parse(text).unwrap().expand().unwrap();
    let b = parse(text).unwrap().expand().unwrap();
    assert_eq!(a, b);
    assert_eq!(a[2].id, "damping-local-0.8_friction_deg-30.0");
    assert!(matches!(
        a[2].scene.numerics.damping,
        solver::Damping::Local { alpha } if alpha == 0.8
    ));
    for c in &a {
        assert!(
            c.id.chars()
                .all(|ch| ch.is_ascii_alphanumeric() || "._-".contains(ch)),
            "{}",
            c.id
        );
        assert_eq!(c.hash.len(), 16);
        assert_eq!(c.hash, studies::study::case_hash(&c.scene));
    }
    let mut hashes: Vec<&str> = a.iter().map(|c| c.hash.as_str()).collect();
    hashes.dedup();
    assert_eq!(hashes.len(), 4, "distinct scenes have distinct hashes");
    let changed = parse(&text.replace("10.0", "12.0"))
        .unwrap()
        .expand()
        .unwrap();
    for (x, y) in a.iter().zip(&changed) {
        let uses = x.scene.contact.friction_deg == 10.0;
        assert_eq!(x.hash != y.hash, uses, "{}", x.id);
    }
}

/// Frames observe a run, they do not change it: frame times are not part of the hash. The hash
/// does cover the solver version.
#[test]
fn hash_ignores_frames_and_covers_the_solver_version() {
    let mut s = solver::Scene::default();
    let h = studies::study::case_hash(&s);
    s.run.frames = vec![0.1, 0.2];
    assert_eq!(studies::study::case_hash(&s), h);
    assert!(studies::study::canonical(&s).contains(studies::study::SOLVER_VERSION));
    s.run.end_time = 0.2;
    assert_ne!(studies::study::case_hash(&s), h);
}

/// A study with no axes is one case, `base`; inline scene keys change the base.
#[test]
fn no_axes_is_one_base_case() {
    let s = parse("[scene]\nmesh.density = 3\nlayer = { thickness = 15.0 }\n").unwrap();
    let cases = s.expand().unwrap();
    assert_eq!(cases.len(), 1);
    assert_eq!(cases[0].id, "base");
    assert_eq!(cases[0].scene.mesh.density, 3.0);
    assert_eq!(cases[0].scene.layer.thickness, 15.0);
}

/// `--set` changes the base scene of every case, and cannot change an axis.
#[test]
fn overrides_change_the_base() {
    let mut s = parse("[axes]\nindenter.width = [1.0, 0.6]\n").unwrap();
    let before = s.expand().unwrap();
    let (k, v) = studies::study::parse_override("mesh.density=3").unwrap();
    s.set(&k, v).unwrap();
    let after = s.expand().unwrap();
    assert!(after.iter().all(|c| c.scene.mesh.density == 3.0));
    assert_eq!(before[0].id, after[0].id);
    assert_ne!(before[0].hash, after[0].hash);
    let (k, v) = studies::study::parse_override("indenter.width=0.5").unwrap();
    let e = s.set(&k, v).unwrap_err().to_string();
    assert!(e.contains("is an axis"), "{e}");
}

/// Unknown keys name the key and the file, in the axes, in zip groups, in the inline scene and
/// among the study's own keys.
#[test]
fn unknown_keys_are_errors() {
    let e = err("[axes]\nindenter.widht = [1.0]\n");
    assert!(
        e.starts_with("unknown key `indenter.widht` in study test.toml"),
        "{e}"
    );
    assert!(e.contains("width"), "lists the expected fields: {e}");
    let e = err("[[zip]]\nindentor.width = [1.0]\n");
    assert!(
        e.contains("`indentor.width`") && e.contains("test.toml"),
        "{e}"
    );
    let e = err("[scene]\nmesh.densty = 3\n");
    assert!(e.contains("`scene.mesh.densty`"), "{e}");
    let e = err("[axes]\nindenter.width.x = [1.0]\n");
    assert!(e.contains("`indenter.width` is a float"), "{e}");
    let e = err("axis = 3\n");
    assert!(
        e.contains("test.toml") && e.contains("unknown field `axis`"),
        "{e}"
    );
    let e = err("preset = \"paper-b9\"\n");
    assert!(e.contains("paper-b9") && e.contains("paper-b1.0"), "{e}");
}

/// Type errors name the file, the key, the value and the expected type.
#[test]
fn type_errors_name_key_and_expected_type() {
    let e = err("[axes]\nmesh.density = [4, \"ten\"]\n");
    assert!(
        e.contains("test.toml") && e.contains("`mesh.density` = \"ten\"") && e.contains("f64"),
        "{e}"
    );
    let e = err("[scene]\nrun.end_time = true\n");
    assert!(e.contains("`scene.run.end_time` = true"), "{e}");
    let e = err("description = 3\n");
    assert!(e.contains("line 1") && e.contains("string"), "{e}");
    let e = err("[axes]\nrun.end_penetration = [\"deep\"]\n");
    assert!(
        e.contains("`run.end_penetration` = \"deep\"") && e.contains("expected f64"),
        "an optional field absent from the serialised scene is still typed: {e}"
    );
    let cases = parse("[axes]\nrun.end_penetration = [0.01, 0.02]\n")
        .unwrap()
        .expand()
        .unwrap();
    assert_eq!(cases[1].scene.run.end_penetration, Some(0.02));
    let e = err("[axes]\nindenter.width = 1.0\n");
    assert!(e.contains("must be an array"), "{e}");
    let e = err("[report]\nfigures = [{ kind = \"stability\", x = \"a.b\", y = \"c\" }]\n");
    assert!(e.contains("`a.b` is not an axis"), "{e}");
}

/// Empty axes, zip groups of different lengths and duplicated axes are errors.
#[test]
fn empty_axes_and_zip_mismatch_are_errors() {
    let e = err("[axes]\nindenter.width = []\n");
    assert!(e.contains("axis `indenter.width` has no values"), "{e}");
    let e = err("[[zip]]\nindenter.width = [1.0, 0.6]\nmesh.density = [4, 8, 16]\n");
    assert!(
        e.contains("zip group 1")
            && e.contains("`indenter.width`: 2")
            && e.contains("`mesh.density`: 3"),
        "{e}"
    );
    let e = err("[axes]\nmesh.density = [4]\n[[zip]]\nmesh.density = [4]\n");
    assert!(e.contains("given twice"), "{e}");
}

/// Negative and NaN values are rejected with the case and the field that is out of range; so is
/// the neighbourhood size measure without an averaging length, and a contact fraction that is not
/// positive.
#[test]
fn negative_and_nan_values_are_errors() {
    let e = err("[axes]\nindenter.width = [1.0, -0.6]\n");
    assert!(
        e.contains("case `width--0.6`") && e.contains("`indenter.width` = -0.6"),
        "{e}"
    );
    let e = err("[axes]\nnumerics.safety_factor = [nan]\n");
    assert!(e.contains("`numerics.safety_factor` = NaN"), "{e}");
    let e = err("[scene]\nlayer.thickness = -1.0\n");
    assert!(e.contains("`layer.thickness` = -1"), "{e}");
    let e = err("[scene]\nfailure.averaging_length = -0.1\n");
    assert!(e.contains("`failure.averaging_length` = -0.1"), "{e}");
    // The neighbourhood size measure needs an averaging length.
    let e = err("[scene]\nstrength.measure = \"neighbourhood\"\n");
    assert!(
        e.contains("`failure.averaging_length` = 0") && e.contains("neighbourhood"),
        "{e}"
    );
    let e = err("[axes]\nstrength.contact_fraction = [0.1, -0.2]\n");
    assert!(e.contains("`strength.contact_fraction` = -0.2"), "{e}");
}

/// Every built-in study parses and expands, and its ids are unique.
#[test]
fn builtin_studies_expand() {
    for b in studies::builtin::BUILTIN {
        let s = studies::builtin::load(b.name).unwrap().unwrap();
        let cases = s.expand().unwrap_or_else(|e| panic!("{}: {e}", b.name));
        assert!(!cases.is_empty(), "{}", b.name);
        let mut ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), cases.len(), "{}: duplicate ids", b.name);
        assert!(!s.description.is_empty(), "{}: no description", b.name);
    }
}

/// Claim: every built-in study runs the default continuum (mixed crossed triangles on one
/// conforming mesh, logarithmic strain) in every case, except where it compares discretisations
/// on purpose: those name `mesh.continuum` as an axis (`smoke`, `speed-accuracy`, `stability`,
/// `limit-load`), and even there at least one value is the conforming mesh. The report header's
/// discretisation row (`report::discretisations`) is built from these resolved scenes.
#[test]
fn builtin_studies_run_the_conforming_continuum_unless_they_compare() {
    let comparing: Vec<&str> = studies::builtin::BUILTIN
        .iter()
        .filter(|b| {
            let s = studies::builtin::load(b.name).unwrap().unwrap();
            s.axis("mesh.continuum").is_some()
        })
        .map(|b| b.name)
        .collect();
    assert_eq!(
        comparing,
        ["smoke", "speed-accuracy", "stability", "limit-load"],
        "the studies that compare continua"
    );
    for b in studies::builtin::BUILTIN {
        let s = studies::builtin::load(b.name).unwrap().unwrap();
        let cases = s.expand().unwrap();
        let conforming = |c: &studies::study::CaseSpec| {
            c.scene.mesh.continuum == solver::Continuum::Conforming
                && c.scene.mesh.cells == solver::Cells::Mixed
                && c.scene.numerics.strain == solver::StrainMeasure::Log
        };
        if comparing.contains(&b.name) {
            assert!(cases.iter().any(conforming), "{}", b.name);
        } else {
            for c in &cases {
                assert!(conforming(c), "{}: {} is not conforming", b.name, c.id);
            }
        }
    }
}

/// `[[exclude]]` leaves out the cases whose axis values match every key of one table (numbers
/// compare as numbers, so `8` matches `8.0`), keeps the others' ids and hashes, and numbers the
/// rest in order; a key that is not an axis, a value the axis does not have, and exclusions that
/// leave no case are errors naming the file and the table.
#[test]
fn exclude_leaves_out_matching_combinations() {
    let grid = r#"
        [axes]
        indenter.width = [1.0, 0.6, 0.2]
        mesh.density = [4, 8]
        "#;
    let all = parse(grid).unwrap().expand().unwrap();
    let s = parse(&format!(
        "{grid}\n[[exclude]]\nindenter.width = 0.2\nmesh.density = 8.0\n[[exclude]]\nindenter.width = 1\nmesh.density = 4\n"
    ))
    .unwrap();
    let cases = s.expand().unwrap();
    assert_eq!((all.len(), cases.len(), s.len()), (6, 4, 6));
    let ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "width-1.0_density-8",
            "width-0.6_density-4",
            "width-0.6_density-8",
            "width-0.2_density-4"
        ]
    );
    for (i, c) in cases.iter().enumerate() {
        assert_eq!(c.index, i);
        let same = all.iter().find(|a| a.id == c.id).unwrap();
        assert_eq!(same.hash, c.hash);
    }
    for (extra, says) in [
        (
            "[[exclude]]\nlayer.thickness = 60.0\n",
            "`layer.thickness` is not an axis",
        ),
        (
            "[[exclude]]\nmesh.density = 5\n",
            "`mesh.density = 5` is not one of",
        ),
        ("[[exclude]]\n", "names no axis"),
    ] {
        let e = err(&format!("{grid}\n{extra}"));
        assert!(e.contains("exclude table 1") && e.contains(says), "{e}");
    }
    let none = parse(&format!("{grid}\n[[exclude]]\nmesh.density = [4]\n"));
    assert!(none.is_err(), "an array is not an axis value");
    let empty = parse(&format!(
        "{grid}\n[[exclude]]\nmesh.density = 4\n[[exclude]]\nmesh.density = 8\n"
    ))
    .unwrap();
    let e = empty.expand().unwrap_err().to_string();
    assert!(e.contains("leave no case"), "{e}");
}
