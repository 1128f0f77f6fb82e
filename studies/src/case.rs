//! Running one case to an output folder: `case.toml` (the resolved scene), `history.csv`,
//! `summary.json` and frames: `frames/frame_T.svg` (fragments coloured), `frame_T_stress.svg`
//! (von Mises stress) and `frame_T.vtu` (ParaView).

use crate::frames::{self, SvgOptions};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use solver::observer::{Frame, HistoryRow, Observer};
use solver::simulation::{Counters, Peak};
use solver::{Outcome, Scene, Simulation, Status};
use std::fmt::Write as _;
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

/// Which study case a summary belongs to (absent for `indent run`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseMeta {
    /// The study's name.
    pub study: String,
    /// The case id.
    pub id: String,
    /// The case's content hash (the cache key).
    pub hash: String,
}

/// What `summary.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The study case, if run by a study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<CaseMeta>,
    /// How the run ended.
    pub status: Status,
    /// Why it stopped early.
    pub reason: Option<String>,
    /// Peak average contact pressure.
    pub peak: Peak,
    /// Work and timing counters.
    pub counters: Counters,
    /// The last history row (the state at the end of the run).
    #[serde(default)]
    pub last: HistoryRow,
    /// The solver version that produced it (crate version and source fingerprint).
    pub solver_version: String,
}

impl Summary {
    /// The summary of an outcome.
    pub fn of(outcome: &Outcome) -> Self {
        Self {
            case: None,
            status: outcome.status,
            reason: outcome.reason.clone(),
            peak: outcome.peak,
            counters: outcome.counters,
            last: outcome.history.last().copied().unwrap_or_default(),
            solver_version: crate::study::SOLVER_VERSION.to_string(),
        }
    }
}

/// The history as CSV (one header line, full precision). The columns are the fields of
/// [`HistoryRow`] in declaration order, read through serde, so fields the solver adds appear
/// without a change here.
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let tables: Vec<toml::Table> = rows
        .iter()
        .filter_map(|r| toml::Table::try_from(r).ok())
        .collect();
    let Some(first) = tables.first() else {
        return String::from("time\n");
    };
    let keys: Vec<&String> = first.keys().collect();
    let mut s = keys
        .iter()
        .map(|k| k.as_str())
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for t in &tables {
        let line: Vec<String> = keys
            .iter()
            .map(|k| match t.get(k.as_str()) {
                Some(toml::Value::Float(f)) => format!("{f}"),
                Some(toml::Value::Integer(i)) => i.to_string(),
                Some(v) => v.to_string(),
                None => String::new(),
            })
            .collect();
        let _ = writeln!(s, "{}", line.join(","));
    }
    s
}

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, contents).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// Collects frames, writes them as they come, and forwards progress.
struct Recorder<'a, P: FnMut(f64)> {
    frames_dir: &'a Path,
    written: Vec<PathBuf>,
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
        std::fs::create_dir_all(self.frames_dir)
            .with_context(|| format!("creating {}", self.frames_dir.display()))?;
        // Zoom on the indentation zone: a few indenter widths around the punch.
        let b = self.half_width;
        let top = frame
            .polygons
            .iter()
            .flatten()
            .map(|p| p.y)
            .fold(f64::NEG_INFINITY, f64::max);
        let opts = SvgOptions {
            viewport: Some([-6.0 * b, top - 6.0 * b, 6.0 * b, top + 1.0 * b]),
            mirror: true,
            title: Some(format!("t = {:.4} s", frame.time)),
            ..SvgOptions::default()
        };
        let svg = self.frames_dir.join(format!("{stem}.svg"));
        write_atomic(&svg, frames::svg(frame, &opts).as_bytes())?;
        let stress_opts = SvgOptions {
            colouring: frames::Colouring::StressVonMises,
            ..opts
        };
        let stress = self.frames_dir.join(format!("{stem}_stress.svg"));
        write_atomic(&stress, frames::svg(frame, &stress_opts).as_bytes())?;
        let vtu = self.frames_dir.join(format!("{stem}.vtu"));
        write_atomic(&vtu, frames::vtu(frame).as_bytes())?;
        self.written.extend([svg, stress, vtu]);
        if self.frame_json {
            let json = self.frames_dir.join(format!("{stem}.json"));
            let text = serde_json::to_string(frame).context("frame as JSON")?;
            write_atomic(&json, text.as_bytes())?;
            self.written.push(json);
        }
        Ok(())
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
pub fn run_case(scene: &Scene, out: &Path, progress: impl FnMut(f64)) -> Result<Outcome> {
    run_case_with(scene, out, &CaseOptions::default(), progress)
}

/// [`run_case`] with options. `summary.json` is written last, so its presence marks a finished
/// case; every file is written atomically.
pub fn run_case_with(
    scene: &Scene,
    out: &Path,
    options: &CaseOptions,
    progress: impl FnMut(f64),
) -> Result<Outcome> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let resolved = toml::to_string_pretty(scene).context("serialising the scene")?;
    write_atomic(&out.join("case.toml"), resolved.as_bytes())?;
    let mut sim = Simulation::new(scene).context("building the simulation")?;
    let frames_dir = out.join("frames");
    let mut rec = Recorder {
        frames_dir: &frames_dir,
        written: Vec::new(),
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
    write_atomic(
        &out.join("history.csv"),
        history_csv(&outcome.history).as_bytes(),
    )?;
    let mut summary = Summary::of(&outcome);
    summary.case = options.meta.clone();
    let summary = serde_json::to_string_pretty(&summary).context("summary")?;
    write_atomic(&out.join("summary.json"), summary.as_bytes())?;
    Ok(outcome)
}
