//! Running a study's cases: a rayon pool over cases, a cache keyed by the case hash, progress on a
//! terminal or as plain lines, and failure isolation.
//!
//! Each case lives in its [`CaseDir`], `<out>/cases/<id>/`, which owns the files and the cache
//! check ([`CaseDir::cached`]): a rerun computes only the cases that are missing or whose scene or
//! solver changed, and a study killed part way loses no finished case.
//!
//! A case that diverges or degenerates is a result with its status. A case that cannot run at all
//! (an I/O error, a panic in the solver) is a result with status `error` and the message; it does
//! not stop the other cases.

use crate::case::CaseOptions;
use crate::case_dir::{CaseDir, CaseMeta, Summary};
use crate::report_spec::Figure;
use crate::status::CaseStatus;
use crate::study::{CaseSpec, StudyDef};
use anyhow::{Context, Result};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// How progress is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// indicatif bars: the study, and one per running case with its ETA.
    Bar,
    /// One plain line on stderr when a case starts and when it ends (CI logs, pipes).
    Lines,
    /// Nothing.
    Quiet,
}

/// Options of [`run_study`].
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Cases run at once, at least 1.
    pub jobs: usize,
    /// Threads of each case (each case runs in a rayon pool of its own); 0: the cores left
    /// over, `cores / min(jobs, cases to compute)` (see [`split_cores`]).
    pub threads: usize,
    /// Recompute cached cases too.
    pub force: bool,
    /// Take frames (at `frame_times`, else at the scene's `run.frames`, or at half and the full
    /// end time if it has none).
    pub frames: bool,
    /// Frame times for every case, s (`--frames 0.1,0.2`; empty: the scene's). Frames are not
    /// results: they never change a case's hash.
    pub frame_times: Vec<f64>,
    /// Progress display.
    pub progress: Progress,
    /// Take a frame where each case stopped (`frames/frame_final.*`; default: true when the
    /// study's report has a `frames` figure, see [`RunOptions::for_study`]).
    pub final_frame: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            jobs: 1,
            threads: 1,
            force: false,
            frames: false,
            frame_times: Vec::new(),
            progress: Progress::Quiet,
            final_frame: false,
        }
    }
}

impl RunOptions {
    /// Options for `study`: a final frame when its report draws frames or `frames` is asked.
    pub fn for_study(study: &StudyDef, jobs: usize, frames: bool) -> Self {
        Self {
            jobs,
            threads: 1,
            frames,
            final_frame: frames
                || study
                    .report
                    .figures
                    .iter()
                    .any(|f| matches!(f, Figure::Frames { .. })),
            ..Self::default()
        }
    }
}

/// What became of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// The case.
    pub spec: CaseSpec,
    /// Its folder.
    pub dir: CaseDir,
    /// How it ended.
    pub status: CaseStatus,
    /// Its summary (`None` if it could not run).
    pub summary: Option<Summary>,
    /// Why it could not run.
    pub error: Option<String>,
    /// Taken from the cache, not computed now.
    pub cached: bool,
}

impl CaseResult {
    /// A case that ran (now, or `cached`).
    pub fn ran(spec: &CaseSpec, dir: CaseDir, summary: Summary, cached: bool) -> Self {
        Self {
            spec: spec.clone(),
            dir,
            status: summary.status.into(),
            summary: Some(summary),
            error: None,
            cached,
        }
    }

    /// A case that could not run, and why.
    pub fn could_not_run(spec: &CaseSpec, dir: CaseDir, error: String) -> Self {
        Self {
            spec: spec.clone(),
            dir,
            status: CaseStatus::Error,
            summary: None,
            error: Some(error),
            cached: false,
        }
    }

    /// The case diverged or could not run (see [`CaseStatus::failed`]). A degenerate case is not
    /// a failure: an element at the minimum split size is how the paper's runs end (an inverted
    /// element is reported the same way, so read the reason).
    pub fn failed(&self) -> bool {
        self.status.failed()
    }
}

/// The outcome of [`run_study`].
#[derive(Clone, Debug)]
pub struct StudyRun {
    /// One result per case, in expansion order.
    pub results: Vec<CaseResult>,
    /// Cases computed now.
    pub computed: usize,
    /// Cases taken from the cache.
    pub cached: usize,
    /// Wall time of the whole run, s.
    pub wall_seconds: f64,
    /// Cases that ran at once, and the threads of each.
    pub split: (usize, usize),
}

impl StudyRun {
    /// Cases that failed (see [`CaseResult::failed`]).
    pub fn failed(&self) -> usize {
        self.results.iter().filter(|r| r.failed()).count()
    }
}

/// What `--frames` does to a scene (`study` and `run` alike): frames at `times`, else at the
/// scene's own `run.frames`, else at half and the full end time.
pub fn take_frames(scene: &mut solver::Scene, times: &[f64]) {
    if !times.is_empty() {
        scene.run.frames = times.to_vec();
    } else if scene.run.frames.is_empty() {
        scene.run.frames = vec![0.5 * scene.run.end_time, scene.run.end_time];
    }
}

/// The scene as run: with frames taken as [`take_frames`] says when frames are asked for.
fn scene_to_run(spec: &CaseSpec, options: &RunOptions) -> solver::Scene {
    let mut scene = spec.scene.clone();
    if options.frames {
        take_frames(&mut scene, &options.frame_times);
    }
    scene
}

/// The cost estimate that orders the queue (long cases first): element-steps to the end time.
fn cost(spec: &CaseSpec) -> f64 {
    crate::plan::estimate(&spec.scene).element_steps
}

/// Whether each case is in the cache (as [`run_study`] would find it with these options).
pub fn cached(cases: &[CaseSpec], out: &Path, options: &RunOptions) -> Vec<bool> {
    cases
        .iter()
        .map(|spec| {
            let frames = scene_to_run(spec, options).run.frames;
            CaseDir::of(out, spec)
                .cached(spec, &frames, options.final_frame)
                .is_some()
        })
        .collect()
}

/// Runs the cases of `study` into `out/cases/<id>/`, reusing cached ones unless `force`.
/// `cases` is usually `study.expand()?`, or a subset of it.
pub fn run_study(
    study: &StudyDef,
    cases: &[CaseSpec],
    out: &Path,
    options: &RunOptions,
) -> Result<StudyRun> {
    run_cases(&study.name, cases, out, options)
}

/// [`run_study`] for a study known by its name only (`indent case run` from a manifest).
pub fn run_cases(
    study: &str,
    cases: &[CaseSpec],
    out: &Path,
    options: &RunOptions,
) -> Result<StudyRun> {
    let start = Instant::now();
    std::fs::create_dir_all(out.join("cases"))
        .with_context(|| format!("creating {}", out.join("cases").display()))?;
    let n = cases.len();
    let slots: Vec<Mutex<Option<CaseResult>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let mut todo = Vec::new();
    for (k, spec) in cases.iter().enumerate() {
        let dir = CaseDir::of(out, spec);
        let frames = scene_to_run(spec, options).run.frames;
        match (!options.force)
            .then(|| dir.cached(spec, &frames, options.final_frame))
            .flatten()
        {
            Some(summary) => put(&slots[k], CaseResult::ran(spec, dir, summary, true)),
            None => todo.push(k),
        }
    }
    let cached = n - todo.len();
    // Longest first: with a shared queue this keeps the last case from running alone.
    let costs: Vec<f64> = cases.iter().map(cost).collect();
    todo.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    let jobs = options.jobs.max(1).min(todo.len().max(1));
    let threads = match options.threads {
        0 => split_cores(cores(), jobs).1,
        t => t,
    };
    let options = &RunOptions {
        threads,
        ..options.clone()
    };
    let display = Display::new(study, options.progress, todo.len(), cached, (jobs, threads));
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                loop {
                    let q = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&k) = todo.get(q) else { break };
                    let spec = &cases[k];
                    let result = run_one(study, spec, out, options, &display);
                    let finished = done.fetch_add(1, Ordering::SeqCst) + 1;
                    display.finished(&result, finished);
                    put(&slots[k], result);
                }
            });
        }
    });
    display.close();
    let results: Vec<CaseResult> = slots
        .into_iter()
        .map(|m| m.into_inner().ok().flatten())
        .collect::<Option<_>>()
        .context("a worker thread lost a case result")?;
    Ok(StudyRun {
        results,
        computed: todo.len(),
        cached,
        wall_seconds: start.elapsed().as_secs_f64(),
        split: (jobs, threads),
    })
}

/// How `cores` are shared between `cases` to compute: as many cases at once as there are cores
/// (or cases), and the cores left over shared out as threads of each case, so that jobs ×
/// threads never exceeds the cores (a case's threads wait for its work busily:
/// `solver::Simulation::run`). `(jobs, threads)`, each at least 1.
///
/// Cases in parallel scale perfectly and threads in a case do not (measured on this machine:
/// 1.5–1.7× on two threads for the paper's scenes), so cases come first; a lone case gets every
/// core.
pub fn split_cores(cores: usize, cases: usize) -> (usize, usize) {
    let cores = cores.max(1);
    let jobs = cores.min(cases.max(1));
    (jobs, (cores / jobs).max(1))
}

/// The cores of this machine (at least 1).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

fn put(slot: &Mutex<Option<CaseResult>>, r: CaseResult) {
    match slot.lock() {
        Ok(mut g) => *g = Some(r),
        Err(poisoned) => *poisoned.into_inner() = Some(r),
    }
}

fn run_one(
    study: &str,
    spec: &CaseSpec,
    out: &Path,
    options: &RunOptions,
    display: &Display,
) -> CaseResult {
    let dir = CaseDir::of(out, spec);
    let scene = scene_to_run(spec, options);
    let case_options = CaseOptions {
        meta: Some(CaseMeta {
            study: study.to_string(),
            id: spec.id.clone(),
            hash: spec.hash.clone(),
        }),
        frame_json: true,
        final_frame: options.final_frame,
    };
    let bar = display.started(spec);
    dir.clear_results();
    // Each case in a pool of its own, so its threads are its own (`solver::Simulation::run`).
    let run = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.max(1))
        .build()
        .context("starting the case's threads")
        .and_then(|pool| {
            pool.install(|| {
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    crate::case::run_case_with(&scene, &dir, &case_options, |f| {
                        if let Some(b) = &bar {
                            b.set_position((f * 1000.0) as u64);
                        }
                    })
                }))
                .map_err(|panic| {
                    let msg = panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "unknown panic".into());
                    anyhow::anyhow!("solver panicked: {msg}")
                })
            })
        });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    match run {
        Ok(Ok(summary)) => CaseResult::ran(spec, dir, summary, false),
        Ok(Err(e)) | Err(e) => CaseResult::could_not_run(spec, dir, format!("{e:#}")),
    }
}

/// Progress output, shared by the workers.
struct Display {
    mode: Progress,
    multi: Option<MultiProgress>,
    total: Option<ProgressBar>,
    todo: usize,
}

impl Display {
    fn new(study: &str, mode: Progress, todo: usize, cached: usize, split: (usize, usize)) -> Self {
        let (jobs, threads) = split;
        let mut note = if cached > 0 {
            format!(" ({cached} cached)")
        } else {
            String::new()
        };
        if todo > 0 {
            let s = if threads == 1 { "" } else { "s" };
            note.push_str(&format!(", {jobs} at once, {threads} thread{s} each"));
        }
        match mode {
            Progress::Bar => {
                let multi = MultiProgress::new();
                let total = multi.add(ProgressBar::new(todo as u64));
                total.set_style(
                    ProgressStyle::with_template(
                        "{prefix} [{bar:30}] {pos}/{len} cases, {elapsed} elapsed, eta {eta}",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                total.set_prefix(format!("{study}{note}"));
                total.enable_steady_tick(std::time::Duration::from_millis(250));
                Self {
                    mode,
                    multi: Some(multi),
                    total: Some(total),
                    todo,
                }
            }
            Progress::Lines => {
                eprintln!("{study}: {todo} cases to run{note}");
                Self {
                    mode,
                    multi: None,
                    total: None,
                    todo,
                }
            }
            Progress::Quiet => Self {
                mode,
                multi: None,
                total: None,
                todo,
            },
        }
    }

    fn started(&self, spec: &CaseSpec) -> Option<ProgressBar> {
        match self.mode {
            Progress::Bar => {
                let multi = self.multi.as_ref()?;
                let bar = multi.add(ProgressBar::new(1000));
                bar.set_style(
                    ProgressStyle::with_template(
                        "  {msg:28} [{bar:30}] {percent:>3}% {elapsed} elapsed, eta {eta}",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                bar.set_message(spec.id.clone());
                Some(bar)
            }
            Progress::Lines => {
                eprintln!("  start {}", spec.id);
                None
            }
            Progress::Quiet => None,
        }
    }

    fn finished(&self, r: &CaseResult, k: usize) {
        let line = format!("[{k}/{}] {}", self.todo, describe(r));
        match self.mode {
            Progress::Bar => {
                if let Some(t) = &self.total {
                    t.println(&line);
                    t.inc(1);
                }
            }
            Progress::Lines => eprintln!("{line}"),
            Progress::Quiet => {}
        }
    }

    fn close(&self) {
        if let Some(t) = &self.total {
            t.finish_and_clear();
        }
    }
}

/// One line about a finished case: id, status, peak pressure, wall time.
pub fn describe(r: &CaseResult) -> String {
    match (&r.summary, &r.error) {
        (Some(s), _) => format!(
            "{}: {}{}, peak {:.3} MPa at t = {:.4} s, {} steps, {:.1} s",
            r.spec.id,
            r.status,
            s.reason
                .as_deref()
                .map(|x| format!(" ({x})"))
                .unwrap_or_default(),
            s.peak.pressure / 1e6,
            s.peak.time,
            s.counters.steps,
            s.counters.wall_seconds
        ),
        (None, e) => format!(
            "{}: error: {}",
            r.spec.id,
            e.as_deref().unwrap_or("unknown")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::split_cores;

    /// Cases first, the cores left over as threads, never more threads in all than cores (and at
    /// least one of each).
    #[test]
    fn cores_go_to_cases_first_and_the_rest_to_threads() {
        assert_eq!(split_cores(2, 3), (2, 1));
        assert_eq!(split_cores(2, 1), (1, 2));
        assert_eq!(split_cores(8, 3), (3, 2));
        assert_eq!(split_cores(1, 5), (1, 1));
        assert_eq!(split_cores(0, 0), (1, 1));
        for cores in 1..=16 {
            for cases in 1..=20 {
                let (jobs, threads) = split_cores(cores, cases);
                assert!(jobs * threads <= cores, "{cores} cores, {cases} cases");
            }
        }
    }
}
