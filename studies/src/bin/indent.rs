//! `indent`: command-line entry point of the study harness.

use anyhow::Context;
use clap::error::ErrorKind;
use clap::{Args, Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "indent",
    version,
    about = "Ice-indentation studies with a discrete-element solver"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study: a built-in one by name, or your own study file.
    ///
    /// Cases run in parallel and are cached by content hash: a rerun computes only the cases
    /// that are missing or changed (or all of them with --force), so an interrupted study
    /// resumes where it stopped. Case data goes to OUT/cases/<id>/ (case.toml, history.csv,
    /// summary.json, frames). The report (summary.md, results.parquet, results.csv, SVG
    /// figures) goes to reports/<name>/ for a built-in study run as defined, and to
    /// OUT/report/ for a study file or a built-in changed with --set.
    ///
    /// Exit code: 0 all cases ran, 1 some cases diverged or could not run (unless the study
    /// expects it, as `stability` does), 2 bad input (including a case whose mesh is estimated
    /// over --max-elements, or a study over --max-cases). A degenerate case (an element at the
    /// minimum split size, as the paper's runs end) is a result, not a failure.
    ///
    /// Examples:
    ///   indent study size-effect
    ///   indent study smoke --jobs 1 --quiet
    ///   indent study size-effect --set mesh.density=4 --set run.end_time=0.05
    ///   indent study my-study.toml --out out/my-study --frames
    ///   indent study calibration --plan
    ///   indent study calibration --slurm --partition compute --time 1:00:00 --array-limit 50
    ///   indent study calibration --collect
    #[command(verbatim_doc_comment)]
    Study(StudyArgs),
    /// List the built-in studies (with what each covers) and the scene presets.
    ///
    /// Example: indent list
    List(ListArgs),
    /// Cases of a planned study, one at a time (what a Slurm array task runs).
    Case(CaseArgs),
    /// Run one indentation case and write history.csv, summary.json, case.toml and frames.
    ///
    /// Examples:
    ///   indent run --preset paper-b1.0 --end-time 0.05
    ///   indent run --preset calibrated-b0.2 --set mesh.density=3 --threads 2
    ///   indent run my-scene.toml --out out/my-scene --frames 0.1,0.2,0.3
    #[command(verbatim_doc_comment)]
    Run(RunArgs),
}

/// The arguments of `indent study`.
#[derive(Args)]
struct StudyArgs {
    /// Built-in study name (see `indent list`) or a study file (*.toml).
    study: String,
    /// Folder for the case data (default: out/<study name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Folder for the report (default: reports/<name> for a built-in run as defined, else
    /// OUT/report).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Cases run at once (default: the number of cores, or of cases to compute if fewer).
    #[arg(long, short, value_parser = at_least_one, allow_negative_numbers = true)]
    jobs: Option<usize>,
    /// Threads of each case (default: the cores left over, cores / jobs; results are the same
    /// on any number).
    #[arg(long, short, value_parser = at_least_one, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Recompute cached cases too.
    #[arg(long)]
    force: bool,
    /// Take frames (SVG, VTU) in every case: at the times given (s, comma separated), else at
    /// the scene's run.frames, or at half and the full end time.
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 0..,
        value_name = "TIMES",
        value_parser = frame_time,
        allow_negative_numbers = true
    )]
    frames: Option<Vec<f64>>,
    /// Change the base scene of every case, e.g. --set mesh.density=4 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// No progress output; only the report's path.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    limits: LimitArgs,
    /// Plan only: expand the study, check every case, print each case's estimated elements and
    /// cost and the total, and write OUT/manifest.toml (the resolved cases with their hashes).
    /// Nothing runs.
    #[arg(long, conflicts_with_all = ["slurm", "collect"])]
    plan: bool,
    /// Run the cases as a Slurm job array: write OUT/manifest.toml and OUT/slurm/NAME.sbatch (one
    /// task per case, or per --chunk cases), and submit it with sbatch if sbatch is here (else
    /// print the command). Collect the results afterwards with --collect.
    #[arg(long, conflicts_with = "collect")]
    slurm: bool,
    #[command(flatten)]
    sbatch: SbatchArgs,
    /// Render the report from the cache only (after a Slurm array): fails, naming them, if
    /// some cases have not been computed yet.
    #[arg(long)]
    collect: bool,
}

/// The job of `indent study NAME --slurm`.
#[derive(Args)]
struct SbatchArgs {
    /// Slurm partition (default: the cluster's default).
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// Time limit of one task, e.g. 2:00:00 (default: the partition's).
    #[arg(long, requires = "slurm")]
    time: Option<String>,
    /// CPUs per task: cases of a chunk that run at once.
    #[arg(long, requires = "slurm", default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    cpus_per_task: usize,
    /// At most this many array tasks at once.
    #[arg(long, requires = "slurm", value_parser = at_least_one, allow_negative_numbers = true)]
    array_limit: Option<usize>,
    /// Cases per array task.
    #[arg(long, requires = "slurm", default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    chunk: usize,
    /// Wait for the array to finish (sbatch --wait), then collect and write the report.
    #[arg(long, requires = "slurm")]
    wait: bool,
}

/// The arguments of `indent case`.
#[derive(Args)]
struct CaseArgs {
    #[command(subcommand)]
    command: CaseCommand,
}

#[derive(Subcommand)]
enum CaseCommand {
    /// Run cases of a manifest (written by `indent study NAME --plan` or `--slurm`) into the
    /// manifest's folder: OUT/cases/<id>/, the same layout and cache as `indent study`.
    ///
    /// Writes are atomic, so tasks on many nodes can share the folder; a case already computed
    /// is a cache hit. Prints one line per case, `cached` or `ran`. Exit code: 0 every case
    /// has a result (a diverged case is a result), 1 some case could not run, 2 bad input.
    ///
    /// Examples:
    ///   indent case run --manifest out/smoke/manifest.toml --index 2
    ///   indent case run --manifest out/smoke/manifest.toml --chunk 4   # in a Slurm array task
    #[command(verbatim_doc_comment)]
    Run(CaseRunArgs),
}

/// The arguments of `indent case run`.
#[derive(Args)]
struct CaseRunArgs {
    /// The manifest (OUT/manifest.toml).
    #[arg(long)]
    manifest: PathBuf,
    /// Task index (default: $SLURM_ARRAY_TASK_ID): runs cases INDEX×CHUNK to INDEX×CHUNK+CHUNK−1.
    #[arg(long, value_parser = index, allow_negative_numbers = true)]
    index: Option<usize>,
    /// Cases per task.
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    chunk: usize,
    /// Cases of the chunk run at once.
    #[arg(long, short, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    jobs: usize,
    /// Threads of each case.
    #[arg(long, short, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    threads: usize,
    /// Recompute cached cases too.
    #[arg(long)]
    force: bool,
    /// No progress lines (the per-case result lines are still printed).
    #[arg(long)]
    quiet: bool,
    /// Refuse a case whose mesh is estimated to have more elements than this.
    #[arg(
        long,
        value_name = "N",
        default_value_t = studies::guard::DEFAULT_MAX_ELEMENTS,
        value_parser = limit,
        allow_negative_numbers = true
    )]
    max_elements: u64,
}

/// The guards against runaway input (checked before anything is meshed).
#[derive(Args, Clone, Copy)]
struct LimitArgs {
    /// Refuse a case whose mesh is estimated to have more elements than this.
    #[arg(
        long,
        value_name = "N",
        default_value_t = studies::guard::DEFAULT_MAX_ELEMENTS,
        value_parser = limit,
        allow_negative_numbers = true
    )]
    max_elements: u64,
    /// Refuse a study with more cases than this.
    #[arg(
        long,
        value_name = "N",
        default_value_t = studies::guard::DEFAULT_MAX_CASES,
        value_parser = limit,
        allow_negative_numbers = true
    )]
    max_cases: u64,
    /// Refuse a case whose element-steps to its end time are estimated above this (elements ×
    /// end time / estimated step).
    #[arg(
        long,
        value_name = "N",
        default_value_t = studies::guard::DEFAULT_MAX_ELEMENT_STEPS,
        value_parser = step_limit,
        allow_negative_numbers = true
    )]
    max_element_steps: f64,
}

impl LimitArgs {
    fn limits(self) -> studies::guard::Limits {
        studies::guard::Limits {
            max_elements: self.max_elements,
            max_cases: self.max_cases,
            max_element_steps: self.max_element_steps,
        }
    }
}

/// The arguments of `indent list` (none).
#[derive(Args)]
struct ListArgs {}

/// The arguments of `indent run`.
#[derive(Args)]
struct RunArgs {
    /// Scene file (TOML; every key optional, defaults are the paper's parameters).
    scene: Option<PathBuf>,
    /// Start from a preset instead of a file (`indent list`: paper-b*, calibrated-b*).
    #[arg(long, conflicts_with = "scene")]
    preset: Option<String>,
    /// Output folder (default: out/<scene or preset name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override the end time, s.
    #[arg(long, value_parser = end_time, allow_negative_numbers = true)]
    end_time: Option<f64>,
    /// Override the mesh density (elements across the indenter half-width).
    #[arg(long, value_parser = density, allow_negative_numbers = true)]
    density: Option<f64>,
    /// Take frames (SVG, VTU): at the times given (s, comma separated), else at the scene's
    /// run.frames, or at half and the full end time.
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 0..,
        value_name = "TIMES",
        value_parser = frame_time,
        allow_negative_numbers = true
    )]
    frames: Option<Vec<f64>>,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// Refuse a scene whose mesh is estimated to have more elements than this.
    #[arg(
        long,
        value_name = "N",
        default_value_t = studies::guard::DEFAULT_MAX_ELEMENTS,
        value_parser = limit,
        allow_negative_numbers = true
    )]
    max_elements: u64,
    /// Refuse a case whose element-steps to its end time are estimated above this (elements ×
    /// end time / estimated step).
    #[arg(
        long,
        value_name = "N",
        default_value_t = studies::guard::DEFAULT_MAX_ELEMENT_STEPS,
        value_parser = step_limit,
        allow_negative_numbers = true
    )]
    max_element_steps: f64,
    /// Threads of the case (default: one per core; results are the same on any number).
    #[arg(long, short, value_parser = at_least_one, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Change the scene, e.g. --set mesh.density=4 (repeatable; after the file or preset, before
    /// --end-time, --density and --frames).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

fn run_case(a: RunArgs) -> anyhow::Result<ExitCode> {
    let RunArgs {
        scene,
        preset,
        out,
        end_time,
        density,
        frames,
        quiet,
        max_elements,
        max_element_steps,
        threads,
        set,
    } = a;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or_else(studies::runner::cores))
        .build()
        .context("starting the case's threads")?;
    let (mut sc, name) = match (&scene, &preset) {
        (Some(path), _) => match studies::case::load_scene(path) {
            Ok(s) => (
                s,
                path.file_stem()
                    .map_or("case".into(), |s| s.to_string_lossy().into_owned()),
            ),
            Err(e) => return Ok(bad_input(&e.to_string())),
        },
        (None, Some(p)) => match studies::presets::preset(p) {
            Ok(Some(s)) => (s, p.clone()),
            Err(e) => return Ok(bad_input(&format!("preset `{p}`: {e}"))),
            Ok(None) => {
                return Ok(bad_input(&format!(
                    "unknown preset `{p}`: expected one of {}",
                    studies::presets::PRESETS.join(", ")
                )));
            }
        },
        (None, None) => (solver::Scene::default(), "paper-b1.0".to_string()),
    };
    for arg in &set {
        let applied = studies::study::parse_override(arg).and_then(|(k, v)| {
            studies::study::override_scene(&sc, &k, v, &format!("--set {arg}"))
                .map_err(|e| e.to_string())
        });
        match applied {
            Ok(s) => sc = s,
            Err(e) => return Ok(bad_input(&e)),
        }
    }
    if let Some(t) = end_time {
        sc.run.end_time = t;
    }
    if let Some(d) = density {
        sc.mesh.density = d;
    }
    if let Some(times) = frames {
        studies::runner::take_frames(&mut sc, &times);
    }
    if let Err(e) = sc.validate() {
        return Ok(bad_input(&format!("{name}: {e}")));
    }
    let limits = studies::guard::Limits {
        max_elements,
        max_element_steps,
        ..Default::default()
    };
    let origin = scene
        .as_ref()
        .map_or(name.clone(), |p| p.display().to_string());
    if let Err(e) = studies::guard::check_scene(&sc, &origin, &limits) {
        return Ok(bad_input(&e.to_string()));
    }
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&name));
    let bar = if quiet || !std::io::stderr().is_terminal() {
        None
    } else {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_message(name.clone());
        Some(bar)
    };
    let mut last_line = 0.0;
    let summary = pool.install(|| {
        studies::case::run_case(&sc, &out, |f| match &bar {
            Some(b) => b.set_position((f * 1000.0) as u64),
            None if !quiet && f - last_line >= 0.1 => {
                eprintln!("{name}: {:.0}%", 100.0 * f);
                last_line = f;
            }
            None => {}
        })
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let c = &summary.counters;
    println!(
        "{name}: {:?}{} after {} steps, peak pressure {:.3} MPa at t = {:.4} s ({} elements, {:.1} s wall, {:.2e} element-steps/s)",
        summary.status,
        summary
            .reason
            .as_deref()
            .map(|r| format!(" ({r})"))
            .unwrap_or_default(),
        c.steps,
        summary.peak.pressure / 1e6,
        summary.peak.time,
        c.elements_start,
        c.wall_seconds,
        c.element_steps_per_second
    );
    println!("results in {}", out.display());
    Ok(if summary.status == solver::Status::Diverged {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn run_study(a: StudyArgs) -> anyhow::Result<ExitCode> {
    let is_file = a.study.ends_with(".toml") || std::path::Path::new(&a.study).is_file();
    let loaded = if is_file {
        studies::study::StudyDef::load(std::path::Path::new(&a.study))
    } else {
        match studies::builtin::load(&a.study) {
            Some(s) => s,
            None => {
                return Ok(bad_input(&format!(
                    "unknown study `{}`: expected a study file (*.toml) or one of {}",
                    a.study,
                    studies::builtin::BUILTIN
                        .iter()
                        .map(|b| b.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
    };
    let mut def = match loaded.and_then(studies::findings::checked) {
        Ok(d) => d,
        Err(e) => return Ok(bad_input(&e.to_string())),
    };
    for arg in &a.set {
        let (key, value) = match studies::study::parse_override(arg) {
            Ok(kv) => kv,
            Err(e) => return Ok(bad_input(&format!("--set {e}"))),
        };
        if let Err(e) = def.set(&key, value) {
            return Ok(bad_input(&format!("--set {arg}: {e}")));
        }
    }
    let limits = a.limits.limits();
    if let Err(e) = studies::guard::check_study(&def, &limits) {
        return Ok(bad_input(&e.to_string()));
    }
    let cases = match def.expand() {
        Ok(c) => c,
        Err(e) => return Ok(bad_input(&e.to_string())),
    };
    if let Err(e) = studies::guard::check_cases(&def, &cases, &limits) {
        return Ok(bad_input(&e.to_string()));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&def.name));
    let as_defined = !is_file && a.set.is_empty() && a.out.is_none();
    let report_dir = a
        .report
        .clone()
        .unwrap_or_else(|| studies::report::default_dir(as_defined, &def.name, &out));
    let cores = studies::runner::cores();
    let jobs = a
        .jobs
        .unwrap_or_else(|| a.threads.map_or(cores, |t| (cores / t).max(1)));
    let progress = if a.quiet {
        studies::runner::Progress::Quiet
    } else if std::io::stderr().is_terminal() {
        studies::runner::Progress::Bar
    } else {
        studies::runner::Progress::Lines
    };
    let options = studies::runner::RunOptions {
        force: a.force,
        progress,
        threads: a.threads.unwrap_or(0),
        frame_times: a.frames.clone().unwrap_or_default(),
        ..studies::runner::RunOptions::for_study(&def, jobs, a.frames.is_some())
    };
    let mut command = format!("cargo study {}", a.study);
    for s in &a.set {
        command.push_str(&format!(" --set {s}"));
    }
    match &a.frames {
        Some(t) if !t.is_empty() => {
            let t: Vec<String> = t.iter().map(f64::to_string).collect();
            command.push_str(&format!(" --frames {}", t.join(",")));
        }
        Some(_) => command.push_str(" --frames"),
        None => {}
    }
    if a.plan || a.slurm {
        let manifest = studies::plan::Manifest::new(
            &def,
            &cases,
            options.frames,
            &options.frame_times,
            options.final_frame,
        );
        let path = manifest.write(&out)?;
        if !a.quiet || a.plan {
            print_plan(&manifest, &path);
        }
        if a.plan {
            return Ok(ExitCode::SUCCESS);
        }
        let mut collect = command.replacen("cargo study", "indent study", 1);
        if let Some(o) = &a.out {
            collect.push_str(&format!(" --out {}", o.display()));
        }
        collect.push_str(" --collect");
        match submit(&def.name, &manifest, &path, &out, &a.sbatch, &collect)? {
            Submitted::Waited => {}
            Submitted::Later => return Ok(ExitCode::SUCCESS),
            Submitted::Failed(code) => {
                eprintln!(
                    "the array ended with exit code {code}; its logs are in {}",
                    studies::slurm::dir(&out).display()
                );
            }
        }
    }
    if a.collect || a.slurm {
        let cached = studies::runner::cached(&cases, &out, &options);
        let missing: Vec<&str> = cases
            .iter()
            .zip(&cached)
            .filter(|(_, c)| !**c)
            .map(|(c, _)| c.id.as_str())
            .collect();
        if !missing.is_empty() {
            let shown = missing
                .iter()
                .take(5)
                .copied()
                .collect::<Vec<_>>()
                .join(", ");
            let more = if missing.len() > 5 { ", ..." } else { "" };
            eprintln!(
                "error: {}: {} of {} cases are not in {} yet ({shown}{more}): wait for the array, resubmit it, or run the study without --collect",
                def.name,
                missing.len(),
                cases.len(),
                out.join("cases").display()
            );
            return Ok(ExitCode::from(1));
        }
    }
    let run = studies::runner::run_study(&def, &cases, &out, &options)
        .with_context(|| format!("running study `{}`", def.name))?;
    let written = studies::report::write(
        &def,
        &run,
        &studies::report::ReportOptions {
            dir: report_dir,
            command,
        },
    )
    .context("writing the report")?;
    let failed = run.failed();
    if !a.quiet {
        println!(
            "{}: {} cases ({} computed, {} cached) in {:.1} s, {} at once × {} thread(s) each",
            def.name,
            run.results.len(),
            run.computed,
            run.cached,
            run.wall_seconds,
            run.split.0,
            run.split.1
        );
        for r in &run.results {
            println!("  {}", studies::runner::describe(r));
        }
        println!("case data: {}", out.join("cases").display());
    }
    if written.unchanged && !a.quiet {
        println!("report unchanged: no result moved");
    }
    println!("report: {}", written.summary.display());
    if failed > 0 {
        let note = if def.failures_expected {
            " (expected by this study)"
        } else {
            ""
        };
        eprintln!(
            "{failed} of {} cases diverged or could not run{note}",
            run.results.len()
        );
        if !def.failures_expected {
            return Ok(ExitCode::from(1));
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Prints a plan: one line per case with its estimates, the total, and the manifest's path.
fn print_plan(m: &studies::plan::Manifest, path: &std::path::Path) {
    let width = m.cases.iter().map(|c| c.id.len()).max().unwrap_or(2).max(2);
    println!(
        "{}: {} cases (estimates from the scenes; nothing is meshed)",
        m.study,
        m.cases.len()
    );
    println!(
        "  {:>5}  {:width$}  {:>9}  {:>9}  {:>13}  {:>9}",
        "index", "id", "elements", "steps", "element-steps", "core time"
    );
    for c in &m.cases {
        let e = &c.estimate;
        println!(
            "  {:>5}  {:width$}  {:>9}  {:>9.0}  {:>13.3e}  {:>9}",
            c.index,
            c.id,
            e.elements,
            e.steps,
            e.element_steps,
            studies::plan::human_seconds(e.seconds)
        );
    }
    let t = m.total();
    let longest = m
        .cases
        .iter()
        .map(|c| c.estimate.seconds)
        .fold(0.0, f64::max);
    let cores = studies::runner::cores();
    println!(
        "total: {} cases, {} elements, {:.3e} element-steps, about {} of one core at {:.1e} element-steps/s ({:.1e} on the conforming continuum); on {cores} cores about {} (the longest case, or the total shared out). Upper bounds: runs may stop before the end time",
        m.cases.len(),
        t.elements,
        t.element_steps,
        studies::plan::human_seconds(t.seconds),
        studies::plan::ASSUMED_RATE,
        studies::plan::ASSUMED_RATE_CONFORMING,
        studies::plan::human_seconds(longest.max(t.seconds / cores as f64)),
    );
    println!("manifest: {}", path.display());
}

/// What became of a submission.
enum Submitted {
    /// The array ran to the end with exit code 0 (`--wait`).
    Waited,
    /// Submitted (or the command printed): collect later.
    Later,
    /// The array ended with this exit code (`--wait`).
    Failed(i32),
}

/// Writes the sbatch script next to the manifest and submits it if sbatch is here.
fn submit(
    name: &str,
    manifest: &studies::plan::Manifest,
    manifest_path: &std::path::Path,
    out: &std::path::Path,
    a: &SbatchArgs,
    collect: &str,
) -> anyhow::Result<Submitted> {
    let dir = studies::slurm::dir(out);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let abs = |p: &std::path::Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let job = studies::slurm::Job {
        study: name.to_string(),
        cases: manifest.cases.len(),
        exe: std::env::current_exe().context("locating the indent binary")?,
        manifest: abs(manifest_path),
        log_dir: abs(&dir),
        workdir: abs(std::path::Path::new(".")),
        collect: collect.to_string(),
    };
    let options = studies::slurm::SbatchOptions {
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_task: a.cpus_per_task,
        array_limit: a.array_limit,
        chunk: a.chunk,
    };
    let script = dir.join(format!("{name}.sbatch"));
    studies::case_dir::write_atomic(&script, studies::slurm::script(&job, &options).as_bytes())?;
    println!("sbatch script: {}", script.display());
    let wait = if a.wait { "--wait " } else { "" };
    if !studies::slurm::sbatch_available() {
        println!("sbatch is not available here; on the cluster's login node run:");
        println!("  sbatch {wait}{}", script.display());
        println!(
            "and when the array has finished:
  {collect}"
        );
        return Ok(Submitted::Later);
    }
    let mut cmd = std::process::Command::new("sbatch");
    if a.wait {
        cmd.arg("--wait");
    }
    let status = cmd
        .arg("--parsable")
        .arg(&script)
        .status()
        .context("running sbatch")?;
    if !a.wait {
        if !status.success() {
            anyhow::bail!("sbatch {} failed with {status}", script.display());
        }
        println!(
            "submitted (job id above); when the array has finished:
  {collect}"
        );
        return Ok(Submitted::Later);
    }
    Ok(match status.code() {
        Some(0) => Submitted::Waited,
        Some(c) => Submitted::Failed(c),
        None => Submitted::Failed(-1),
    })
}

/// `indent case run`: cases of a manifest, one line each (`cached` or `ran`).
fn case_run(a: CaseRunArgs) -> anyhow::Result<ExitCode> {
    let manifest = match studies::plan::Manifest::read(&a.manifest) {
        Ok(m) => m,
        Err(e) => return Ok(bad_input(&e.to_string())),
    };
    let index = match a.index {
        Some(i) => i,
        None => match std::env::var("SLURM_ARRAY_TASK_ID")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            Some(i) => i,
            None => {
                return Ok(bad_input(
                    "case run: give --index (or run it in a Slurm array task)",
                ));
            }
        },
    };
    let chunk = a.chunk;
    let Some(first) = index.checked_mul(chunk) else {
        return Ok(bad_input(&format!(
            "{}: task {index} with --chunk {chunk} is past any manifest (the manifest has {} cases)",
            a.manifest.display(),
            manifest.cases.len()
        )));
    };
    let last = first.saturating_add(chunk).min(manifest.cases.len());
    if first >= manifest.cases.len() {
        return Ok(bad_input(&format!(
            "{}: task {index} with --chunk {chunk} starts at case {first}, but the manifest has {} cases",
            a.manifest.display(),
            manifest.cases.len()
        )));
    }
    let limits = studies::guard::Limits {
        max_elements: a.max_elements,
        ..Default::default()
    };
    let mut cases = Vec::new();
    for i in first..last {
        let spec = match manifest.case(i, &a.manifest) {
            Ok(c) => c,
            Err(e) => return Ok(bad_input(&e.to_string())),
        };
        let origin = format!("{}: case {i} `{}`", a.manifest.display(), spec.id);
        if let Err(e) = studies::guard::check_scene(&spec.scene, &origin, &limits) {
            return Ok(bad_input(&e.to_string()));
        }
        cases.push(spec);
    }
    let out = a
        .manifest
        .parent()
        .map_or_else(|| PathBuf::from("."), std::path::Path::to_path_buf);
    let options = studies::runner::RunOptions {
        jobs: a.jobs,
        threads: a.threads,
        force: a.force,
        frames: manifest.frames,
        frame_times: manifest.frame_times.clone(),
        final_frame: manifest.final_frame,
        progress: if a.quiet {
            studies::runner::Progress::Quiet
        } else {
            studies::runner::Progress::Lines
        },
    };
    let run = studies::runner::run_cases(&manifest.study, &cases, &out, &options)
        .with_context(|| format!("running cases of {}", a.manifest.display()))?;
    for r in &run.results {
        let how = if r.cached { "cached" } else { "ran" };
        println!(
            "case {}: {how}: {}",
            r.spec.index,
            studies::runner::describe(r)
        );
    }
    let errors = run
        .results
        .iter()
        .filter(|r| r.status == studies::status::CaseStatus::Error)
        .count();
    Ok(if errors > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Greedy word wrap.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// A count of at least 1 (`--jobs`, `--threads`, `--chunk`, `--cpus-per-task`,
/// `--array-limit`).
fn at_least_one(text: &str) -> Result<usize, String> {
    whole_from_one(text, usize::MAX)
}

/// A whole number from 1 to `max`, the largest of its type.
fn whole_from_one<T>(text: &str, max: T) -> Result<T, String>
where
    T: std::str::FromStr + PartialEq + From<u8> + std::fmt::Display,
{
    match text.trim().parse::<T>() {
        Ok(n) if n == T::from(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("expected a whole number from 1 to {max}")),
    }
}

/// An array task index (`--index`), from 0.
fn index(text: &str) -> Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| format!("expected a whole number from 0 to {}", usize::MAX))
}

/// A limit of the guards (`--max-elements`, `--max-cases`): at least 1, since 0 refuses
/// everything.
fn limit(text: &str) -> Result<u64, String> {
    whole_from_one(text, u64::MAX)
}

/// `--max-element-steps`: a number of element-steps, finite and above 0.
fn step_limit(text: &str) -> Result<f64, String> {
    finite(text)
        .filter(|n| *n > 0.0)
        .ok_or_else(|| "expected a number of element-steps, finite and above 0".into())
}

/// A number, finite.
fn finite(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// `--end-time`: a time in s, finite and above 0.
fn end_time(text: &str) -> Result<f64, String> {
    finite(text)
        .filter(|t| *t > 0.0)
        .ok_or_else(|| "expected a time in s, finite and above 0".into())
}

/// `--density`: elements across the indenter's half-width, finite and at least 1.
fn density(text: &str) -> Result<f64, String> {
    finite(text)
        .filter(|d| *d >= 1.0)
        .ok_or_else(|| "expected a density, finite and at least 1".into())
}

/// A time of `--frames`: in s, finite and not negative.
fn frame_time(text: &str) -> Result<f64, String> {
    finite(text)
        .filter(|t| *t >= 0.0)
        .ok_or_else(|| "expected frame times in s, finite and not negative".into())
}

fn bad_input(message: &str) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run() -> anyhow::Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // A value out of range is one line naming the option and the limit (clap's first
        // line: `error: invalid value '0' for '--jobs <JOBS>': must be at least 1`), exit 2.
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::ValueValidation | ErrorKind::InvalidValue
            ) =>
        {
            let text = e.to_string();
            eprintln!("{}", text.lines().next().unwrap_or("error: invalid value"));
            return Ok(ExitCode::from(2));
        }
        Err(e) => e.exit(),
    };
    match cli.command {
        Command::List(ListArgs {}) => {
            println!("built-in studies (indent study NAME, or cargo study NAME):");
            for b in studies::builtin::BUILTIN {
                let description = studies::builtin::load(b.name)
                    .and_then(Result::ok)
                    .map(|s| s.description)
                    .unwrap_or_default();
                println!("  {}", b.name);
                for line in wrap(&description, 88) {
                    println!("      {line}");
                }
            }
            println!("scene presets (indent run --preset NAME, or preset = \"NAME\" in a study):");
            for p in studies::presets::PRESETS {
                println!("  {p}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Run(args) => run_case(args),
        Command::Study(args) => run_study(args),
        Command::Case(CaseArgs {
            command: CaseCommand::Run(args),
        }) => case_run(args),
    }
}
