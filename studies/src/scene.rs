//! Scene files: one case's scene as TOML (every key optional, the defaults the paper's), read and
//! validated. Presets ([`crate::presets`]) and single runs (`indent run`) read scenes through it.

use solver::Scene;
use std::path::{Path, PathBuf};

/// A scene file could not be used. The message names the file, the key and what was expected.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: PathBuf,
        /// toml's message (with line, column and key).
        message: String,
    },
    /// A value outside its range.
    #[error("{file}: {source}")]
    Invalid {
        /// The file (or preset name).
        file: PathBuf,
        /// The field.
        source: solver::InvalidField,
    },
}

/// Reads and validates a scene file.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
        file: path.to_path_buf(),
        source,
    })?;
    parse_scene(&text, path)
}

/// Parses and validates scene TOML; `origin` names it in errors.
pub fn parse_scene(text: &str, origin: &Path) -> Result<Scene, SceneError> {
    let scene: Scene = toml::from_str(text).map_err(|e| {
        let at = e.span().map_or(String::new(), |span| {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {col}: ")
        });
        SceneError::Parse {
            file: origin.to_path_buf(),
            message: format!("{at}{}", e.message()),
        }
    })?;
    scene.validate().map_err(|source| SceneError::Invalid {
        file: origin.to_path_buf(),
        source,
    })?;
    Ok(scene)
}
