//! Running one case into its folder ([`crate::case_dir::CaseDir`], which owns the files:
//! `case.toml`, `history.csv`, `summary.json`, frames). Scene files are read by
//! [`crate::scene`] (re-exported here).

use crate::case_dir::{CaseDir, CaseMeta, Summary};
pub use crate::scene::{SceneError, load_scene, parse_scene};
use anyhow::{Context, Result};
use solver::observer::{Frame, Observer};
use solver::{Scene, Simulation, Status};
use std::path::Path;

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
