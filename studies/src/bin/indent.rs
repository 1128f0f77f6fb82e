//! `indent`: command-line entry point of the study harness.

use anyhow::Context;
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
    /// expects it, as `stability` does), 2 bad input. A degenerate case (an element at the
    /// minimum split size, as the paper's runs end) is a result, not a failure.
    ///
    /// Examples:
    ///   indent study size-effect
    ///   indent study smoke --jobs 1 --quiet
    ///   indent study size-effect --set mesh.density=4 --set run.end_time=0.05
    ///   indent study my-study.toml --out out/my-study --frames
    #[command(verbatim_doc_comment)]
    Study(StudyArgs),
    /// List the built-in studies (with what each covers) and the scene presets.
    ///
    /// Example: indent list
    List(ListArgs),
    /// Run one indentation case and write history.csv, summary.json, case.toml and frames.
    ///
    /// Examples:
    ///   indent run --preset paper-b1.0 --end-time 0.05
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
    /// Cases run at once (default: the number of cores).
    #[arg(long, short)]
    jobs: Option<usize>,
    /// Recompute cached cases too.
    #[arg(long)]
    force: bool,
    /// Take frames (SVG, VTU) in every case: at the scene's run.frames, or at half and the
    /// full end time.
    #[arg(long)]
    frames: bool,
    /// Change the base scene of every case, e.g. --set mesh.density=4 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// No progress output; only the report's path.
    #[arg(long)]
    quiet: bool,
}

/// The arguments of `indent list` (none).
#[derive(Args)]
struct ListArgs {}

/// The arguments of `indent run`.
#[derive(Args)]
struct RunArgs {
    /// Scene file (TOML; every key optional, defaults are the paper's parameters).
    scene: Option<PathBuf>,
    /// Start from a preset instead of a file (paper-b1.0, paper-b0.6, paper-b0.2).
    #[arg(long, conflicts_with = "scene")]
    preset: Option<String>,
    /// Output folder (default: out/<scene or preset name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override the end time, s.
    #[arg(long)]
    end_time: Option<f64>,
    /// Override the mesh density (elements across the indenter half-width).
    #[arg(long)]
    density: Option<f64>,
    /// Frame times, s (comma separated).
    #[arg(long, value_delimiter = ',')]
    frames: Option<Vec<f64>>,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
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
    } = a;
    let (mut sc, name) = match (&scene, &preset) {
        (Some(path), _) => match studies::case::load_scene(path) {
            Ok(s) => (
                s,
                path.file_stem()
                    .map_or("case".into(), |s| s.to_string_lossy().into_owned()),
            ),
            Err(e) => return Ok(bad_input(&e.to_string())),
        },
        (None, Some(p)) => match solver::Scene::preset(p) {
            Some(s) => (s, p.clone()),
            None => {
                return Ok(bad_input(&format!(
                    "unknown preset `{p}`: expected one of {}",
                    solver::Scene::PRESETS.join(", ")
                )));
            }
        },
        (None, None) => (solver::Scene::default(), "paper-b1.0".to_string()),
    };
    if let Some(t) = end_time {
        sc.run.end_time = t;
    }
    if let Some(d) = density {
        sc.mesh.density = d;
    }
    if let Some(f) = frames {
        sc.run.frames = f;
    }
    if let Err(e) = sc.validate() {
        return Ok(bad_input(&format!("{name}: {e}")));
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
    let summary = studies::case::run_case(&sc, &out, |f| match &bar {
        Some(b) => b.set_position((f * 1000.0) as u64),
        None if !quiet && f - last_line >= 0.1 => {
            eprintln!("{name}: {:.0}%", 100.0 * f);
            last_line = f;
        }
        None => {}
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
    let mut def = match loaded {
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
    let cases = match def.expand() {
        Ok(c) => c,
        Err(e) => return Ok(bad_input(&e.to_string())),
    };
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&def.name));
    let as_defined = !is_file && a.set.is_empty() && a.out.is_none();
    let report_dir = a
        .report
        .clone()
        .unwrap_or_else(|| studies::report::default_dir(as_defined, &def.name, &out));
    let jobs = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    if jobs == 0 {
        return Ok(bad_input("--jobs must be at least 1"));
    }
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
        ..studies::runner::RunOptions::for_study(&def, jobs, a.frames)
    };
    let run = studies::runner::run_study(&def, &cases, &out, &options)
        .with_context(|| format!("running study `{}`", def.name))?;
    let mut command = format!("cargo study {}", a.study);
    for s in &a.set {
        command.push_str(&format!(" --set {s}"));
    }
    if a.frames {
        command.push_str(" --frames");
    }
    let summary = studies::report::write(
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
            "{}: {} cases ({} computed, {} cached) in {:.1} s with {} jobs",
            def.name,
            run.results.len(),
            run.computed,
            run.cached,
            run.wall_seconds,
            jobs
        );
        for r in &run.results {
            println!("  {}", studies::runner::describe(r));
        }
        println!("case data: {}", out.join("cases").display());
    }
    println!("report: {}", summary.display());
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
    match Cli::parse().command {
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
            for p in solver::Scene::PRESETS {
                println!("  {p}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Run(args) => run_case(args),
        Command::Study(args) => run_study(args),
    }
}
