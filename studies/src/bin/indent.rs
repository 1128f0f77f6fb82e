//! `indent`: command-line entry point of the study harness.

use anyhow::Context;
use clap::{Parser, Subcommand};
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
    /// List the built-in studies.
    List,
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
            println!("smoke        a bonded block vibrating on a fixed base (seconds)");
            println!(
                "size-effect  the paper's three indenter widths (runs the smoke scene until the harness lands)"
            );
            Ok(ExitCode::SUCCESS)
        }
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
