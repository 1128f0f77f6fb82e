//! The built-in studies, embedded in the binary so that they run with no files around. Their
//! definitions are the TOML files in `studies/defs/`.

use crate::study::{StudyDef, StudyError};

/// A built-in study definition.
#[derive(Clone, Copy, Debug)]
pub struct Builtin {
    /// Its name (`indent study NAME`).
    pub name: &'static str,
    /// The study file.
    pub text: &'static str,
}

/// All built-in studies, in the order `indent list` shows them.
pub const BUILTIN: &[Builtin] = &[
    Builtin {
        name: "smoke",
        text: include_str!("../defs/smoke.toml"),
    },
    Builtin {
        name: "size-effect",
        text: include_str!("../defs/size-effect.toml"),
    },
    Builtin {
        name: "fragmentation",
        text: include_str!("../defs/fragmentation.toml"),
    },
    Builtin {
        name: "calibration",
        text: include_str!("../defs/calibration.toml"),
    },
    Builtin {
        name: "calibration-fraction",
        text: include_str!("../defs/calibration-fraction.toml"),
    },
    Builtin {
        name: "length-scale",
        text: include_str!("../defs/length-scale.toml"),
    },
    Builtin {
        name: "mesh-convergence",
        text: include_str!("../defs/mesh-convergence.toml"),
    },
    Builtin {
        name: "mesh-peak",
        text: include_str!("../defs/mesh-peak.toml"),
    },
    Builtin {
        name: "fluidity",
        text: include_str!("../defs/fluidity.toml"),
    },
    Builtin {
        name: "size-strength",
        text: include_str!("../defs/size-strength.toml"),
    },
    Builtin {
        name: "speed-accuracy",
        text: include_str!("../defs/speed-accuracy.toml"),
    },
    Builtin {
        name: "stability",
        text: include_str!("../defs/stability.toml"),
    },
    Builtin {
        name: "stability-contact",
        text: include_str!("../defs/stability-contact.toml"),
    },
    Builtin {
        name: "domain",
        text: include_str!("../defs/domain.toml"),
    },
    Builtin {
        name: "limit-load",
        text: include_str!("../defs/limit-load.toml"),
    },
];

/// The built-in study with this name, if there is one.
pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTIN.iter().find(|b| b.name == name)
}

/// Parses a built-in study. `None` if there is no such study.
pub fn load(name: &str) -> Option<Result<StudyDef, StudyError>> {
    find(name).map(|b| StudyDef::parse(b.text, &format!("built-in study `{name}`"), name))
}
