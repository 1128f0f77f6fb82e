//! Scene files, and running one case into its folder ([`crate::case_dir::CaseDir`], which owns
//! the files: `case.toml`, `history.csv`, `summary.json`, frames).

use crate::case_dir::{CaseDir, CaseMeta, Summary};
use anyhow::{Context, Result};
use solver::observer::{Frame, Observer};
use solver::{Scene, Simulation, Status};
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

/// Writes frames as they come, and forwards progress.
struct Recorder<'a, P: FnMut(f64)> {
    dir: &'a CaseDir,
    error: Option<anyhow::Error>,
    progress: P,
    half_width: f64,
    frame_json: bool,
}

impl<P: FnMut(f64)> Recorder<'_, P> {
    fn write_frame(&mut self, frame: &Frame) -> Result<()> {
        self.write_frame_as(frame, &format!("frame_{:08.5}", frame.time))
    }

    fn write_frame_as(&mut self, frame: &Frame, stem: &str) -> Result<()> {
        self.dir
            .write_frame(frame, stem, self.half_width, self.frame_json)
            .map(drop)
    }
}

impl<P: FnMut(f64)> Observer for Recorder<'_, P> {
    fn on_frame(&mut self, frame: &Frame) {
        if self.error.is_none()
            && let Err(e) = self.write_frame(frame)
        {
            self.error = Some(e);
        }
    }

    fn on_progress(&mut self, fraction: f64) {
        (self.progress)(fraction);
    }
}

/// Options of [`run_case_with`].
#[derive(Clone, Debug, Default)]
pub struct CaseOptions {
    /// Recorded in `summary.json` (studies use it as the cache record).
    pub meta: Option<CaseMeta>,
    /// Also write each frame as `frames/frame_T.json` (the [`Frame`] itself, for report figures).
    pub frame_json: bool,
    /// Also take a frame of the state where the run stopped (`frames/frame_final.*`), unless it
    /// diverged: the end of a collapse or a degenerate stop is the interesting picture.
    pub final_frame: bool,
}

/// Runs `scene` and writes its results into `out`. `progress` receives the fraction done.
pub fn run_case(scene: &Scene, out: &Path, progress: impl FnMut(f64)) -> Result<Summary> {
    run_case_with(scene, &CaseDir::new(out), &CaseOptions::default(), progress)
}

/// [`run_case`] into a case folder, with options. Returns the summary it wrote (built from the
/// outcome, not read back). `summary.json` is written last, so its presence marks a finished
/// case.
pub fn run_case_with(
    scene: &Scene,
    dir: &CaseDir,
    options: &CaseOptions,
    progress: impl FnMut(f64),
) -> Result<Summary> {
    dir.write_scene(scene)?;
    let mut sim = Simulation::new(scene).context("building the simulation")?;
    let mut rec = Recorder {
        dir,
        error: None,
        progress,
        half_width: 0.5 * scene.indenter.width,
        frame_json: options.frame_json,
    };
    let outcome = sim.run(&mut rec);
    if options.final_frame && outcome.status != Status::Diverged {
        let frame = sim.frame();
        rec.write_frame_as(&frame, "frame_final")?;
    }
    if let Some(e) = rec.error {
        return Err(e);
    }
    dir.write_history(&outcome.history)?;
    let summary = Summary::of(&outcome, options.meta.clone());
    dir.write_summary(&summary)?;
    Ok(summary)
}
