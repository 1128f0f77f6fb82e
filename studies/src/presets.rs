//! Named base scenes: `indent run --preset NAME` and `preset = "NAME"` in a study.
//!
//! - `paper-b1.0`, `paper-b0.6`, `paper-b0.2`: the paper's parameters and failure rules
//!   ([`Scene::paper`], on the default continuum: mixed crossed triangles on one conforming mesh,
//!   density 10): point checks, s(L) at the element's size, the run ends at the first chip at the
//!   minimum split size.
//! - `calibrated-b1.0`, `calibrated-b0.6`, `calibrated-b0.2`: the same at density 5 with the
//!   failure check on averaged stress, s(L) at a fixed fraction of the indenter's width (the
//!   contact measure) and the paper's stop at the minimum split size; the curve's rate and the
//!   fraction are what `calibration` and `calibration-fraction` fit
//!   (`studies/presets/calibrated.toml`, one file for all widths).
//!
//! The presets live in the harness as data, not in the solver: the solver's source fingerprint
//! keys the case cache to the code, and a preset's values reach a case only through its resolved
//! scene, which its hash covers.

use crate::scene::SceneError;
use solver::Scene;
use std::path::Path;

/// The calibrated model's keys on top of the scene defaults, which are the paper's (TOML, dotted
/// keys).
pub const CALIBRATED: &str = include_str!("../presets/calibrated.toml");

/// Where [`CALIBRATED`] lives, for its parse errors.
const CALIBRATED_FILE: &str = "studies/presets/calibrated.toml";

/// Names of the presets: the solver's `paper-b*` ([`Scene::PRESETS`]), then `calibrated-b*`.
pub const PRESETS: [&str; 6] = [
    "paper-b1.0",
    "paper-b0.6",
    "paper-b0.2",
    "calibrated-b1.0",
    "calibrated-b0.6",
    "calibrated-b0.2",
];

/// The preset `name`, `Ok(None)` if there is no such preset, or the error of the preset file
/// that defines it (named by file, line and key, as a scene file's error is).
pub fn preset(name: &str) -> Result<Option<Scene>, SceneError> {
    calibrated_from(name, CALIBRATED)
}

/// [`preset`] with the calibrated keys read from `text` (the file [`CALIBRATED_FILE`]).
fn calibrated_from(name: &str, text: &str) -> Result<Option<Scene>, SceneError> {
    if let Some(scene) = Scene::preset(name) {
        return Ok(Some(scene));
    }
    // `calibrated-bW` exists for every width W the solver has a `paper-bW` preset of.
    let Some(paper) = name
        .strip_prefix("calibrated-")
        .and_then(|w| Scene::preset(&format!("paper-{w}")))
    else {
        return Ok(None);
    };
    let mut scene = crate::scene::parse_scene(text, Path::new(CALIBRATED_FILE))?;
    scene.indenter.width = paper.indenter.width;
    Ok(Some(scene))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every listed name resolves, with the width its name says; an unknown one does not.
    #[test]
    fn every_preset_resolves_with_its_width() {
        for name in PRESETS {
            let scene = preset(name)
                .ok()
                .flatten()
                .unwrap_or_else(|| panic!("{name}"));
            assert!(
                name.ends_with(&format!("b{:.1}", scene.indenter.width)),
                "{name}"
            );
        }
        assert!(Scene::PRESETS.iter().all(|p| PRESETS.contains(p)));
        assert!(matches!(preset("paper-b0.5"), Ok(None)));
        assert!(matches!(preset("calibrated"), Ok(None)));
        assert!(matches!(preset("calibrated-b0.5"), Ok(None)));
    }

    /// An error inside the preset file is shown as itself (file, line and key), not as an
    /// unknown preset; the paper presets, which need no file, still resolve.
    #[test]
    fn an_error_in_the_preset_file_names_the_file_and_key() {
        let broken = CALIBRATED.replace("mesh.density = 5", "mesh.densty = 5");
        assert_ne!(
            broken, CALIBRATED,
            "the calibrated file sets mesh.density = 5"
        );
        let e = calibrated_from("calibrated-b1.0", &broken)
            .unwrap_err()
            .to_string();
        assert!(e.contains(CALIBRATED_FILE) && e.contains("densty"), "{e}");
        assert!(matches!(
            calibrated_from("paper-b1.0", &broken),
            Ok(Some(_))
        ));
    }

    /// The calibrated file sets only scene keys (it parses strictly and validates) and differs from
    /// the paper's scene in the failure check it regularises: a positive averaging length and the
    /// contact size measure (s(L) at a fraction of the indenter's width, not at a mesh size), with
    /// the paper's stop at the minimum split size kept; everything it does not name is the paper's.
    #[test]
    fn calibrated_is_the_paper_with_the_regularised_check() {
        let (paper, calibrated) = (Scene::paper(1.0), preset("calibrated-b1.0").ok().flatten());
        let calibrated = calibrated.unwrap_or_else(|| panic!("calibrated-b1.0"));
        assert!(calibrated.failure.averaging_length > 0.0);
        assert!(calibrated.failure.stop_at_minimum);
        assert_eq!(
            calibrated.strength.measure,
            solver::strength::SizeMeasure::Contact
        );
        assert!(calibrated.strength.contact_fraction > 0.0);
        assert_eq!(calibrated.material, paper.material);
        assert_eq!(calibrated.plastic, paper.plastic);
        assert_eq!(calibrated.layer, paper.layer);
        assert_eq!(calibrated.indenter, paper.indenter);
    }
}
