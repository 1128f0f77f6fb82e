//! `indent`: command-line entry point of the study harness.

use anyhow::Context;
use clap::{Parser, Subcommand};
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
    /// Run a built-in study by name.
    ///
    /// Until the study harness lands, every name runs the smoke scene (a vibrating bonded block)
    /// and says so.
    ///
    /// Example: indent study smoke
    Study {
        /// Study name (smoke, size-effect, ...).
        name: String,
    },
    /// List the built-in studies and scene presets.
    List,
    /// Run one indentation case and write history.csv, summary.json, case.toml and frames.
    ///
    /// Examples:
    ///   indent run --preset paper-b1.0 --end-time 0.05
    ///   indent run my-scene.toml --out out/my-scene --frames 0.1,0.2,0.3
    #[command(verbatim_doc_comment)]
    Run {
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
    },
}

#[allow(clippy::too_many_arguments)]
fn run_case(
    scene: Option<PathBuf>,
    preset: Option<String>,
    out: Option<PathBuf>,
    end_time: Option<f64>,
    density: Option<f64>,
    frames: Option<Vec<f64>>,
    quiet: bool,
) -> anyhow::Result<ExitCode> {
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
    let outcome = studies::case::run_case(&sc, &out, |f| match &bar {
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
    let c = &outcome.counters;
    println!(
        "{name}: {:?}{} after {} steps, peak pressure {:.3} MPa at t = {:.4} s ({} elements, {:.1} s wall, {:.2e} element-steps/s)",
        outcome.status,
        outcome
            .reason
            .as_deref()
            .map(|r| format!(" ({r})"))
            .unwrap_or_default(),
        c.steps,
        outcome.peak.pressure / 1e6,
        outcome.peak.time,
        c.elements_start,
        c.wall_seconds,
        c.element_steps_per_second
    );
    println!("results in {}", out.display());
    Ok(if outcome.status == solver::Status::Diverged {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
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
        Command::List => {
            println!("studies:");
            println!("  smoke        a bonded block vibrating on a fixed base (seconds)");
            println!(
                "  size-effect  the paper's three indenter widths (runs the smoke scene until the harness lands)"
            );
            println!("scene presets (indent run --preset NAME):");
            for p in solver::Scene::PRESETS {
                println!("  {p}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Run {
            scene,
            preset,
            out,
            end_time,
            density,
            frames,
            quiet,
        } => run_case(scene, preset, out, end_time, density, frames, quiet),
        Command::Study { name } => {
            if name != "smoke" {
                println!(
                    "study `{name}`: the indentation harness is not built yet; running the smoke scene instead"
                );
            }
            let r = studies::smoke::run(20, 2000).context("smoke scene")?;
            println!(
                "smoke: {} elements, {} bonds, dt = {:.3e} s, {} steps in {:.3} s ({:.2e} element-steps/s)",
                r.elements,
                r.bonds,
                r.dt,
                r.steps,
                r.wall_seconds,
                r.elements as f64 * r.steps as f64 / r.wall_seconds
            );
            println!(
                "energy: start {:.6e} J/m, end {:.6e} J/m, max balance error {:.2e}",
                r.energy.0, r.energy.1, r.max_energy_error
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}
