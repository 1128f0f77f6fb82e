//! A study as a Slurm job array: the sbatch script over a manifest ([`crate::plan`]), one task per
//! case or per chunk of cases, and its submission.
//!
//! Each task runs `indent case run --manifest M --index $SLURM_ARRAY_TASK_ID`, which computes its
//! cases into `<out>/cases/<id>/` with the local runner's atomic writes and hash-keyed cache. A
//! task that is killed loses only its own case; resubmitting the script (or rerunning the study
//! locally) recomputes exactly the missing cases, and `indent study NAME --collect` renders the
//! report as a local run does. The output folder must be on a file system every node sees.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The job's resources and shape (`indent study NAME --slurm ...`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SbatchOptions {
    /// `--partition` (default: the cluster's default partition).
    pub partition: Option<String>,
    /// `--time` per task, e.g. `2:00:00` (default: the partition's limit).
    pub time: Option<String>,
    /// `--cpus-per-task`: cases of a chunk that run at once in one task (default 1; one case is
    /// single-threaded).
    pub cpus_per_task: usize,
    /// At most this many tasks at once (`--array=0-N%LIMIT`; default: no limit).
    pub array_limit: Option<usize>,
    /// Cases per task (default 1).
    pub chunk: usize,
}

impl Default for SbatchOptions {
    fn default() -> Self {
        Self {
            partition: None,
            time: None,
            cpus_per_task: 1,
            array_limit: None,
            chunk: 1,
        }
    }
}

/// What the script runs, all paths absolute so that it runs from any folder on any node.
#[derive(Clone, Debug)]
pub struct Job {
    /// The study's name (the job name is `indent-<name>`).
    pub study: String,
    /// Number of cases in the manifest.
    pub cases: usize,
    /// The `indent` binary.
    pub exe: PathBuf,
    /// The manifest.
    pub manifest: PathBuf,
    /// Where the tasks' logs go (`%A_%a.out`).
    pub log_dir: PathBuf,
    /// The folder the tasks run in.
    pub workdir: PathBuf,
    /// The command that collects the results into the report.
    pub collect: String,
}

/// Number of array tasks for `cases` cases in chunks of `chunk`.
pub fn tasks(cases: usize, chunk: usize) -> usize {
    cases.div_ceil(chunk.max(1))
}

/// Quotes a word for the shell when it needs it.
fn sh(word: &str) -> String {
    if !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@%".contains(c))
    {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// The sbatch script of `job`.
pub fn script(job: &Job, o: &SbatchOptions) -> String {
    let n = tasks(job.cases, o.chunk);
    let per = if o.chunk <= 1 {
        "one task per case".to_string()
    } else {
        format!("{} cases per task", o.chunk)
    };
    let mut s = String::from("#!/bin/bash\n");
    let _ = writeln!(
        s,
        "# Study `{}` as a Slurm job array: {} cases, {per}, written by `indent study --slurm`.",
        job.study, job.cases
    );
    let _ = writeln!(
        s,
        "# Each task computes its cases into the study's cases/ folder (atomic writes, cached by"
    );
    let _ = writeln!(
        s,
        "# content hash): resubmitting this script recomputes only missing cases. Afterwards:"
    );
    let _ = writeln!(s, "#   {}", job.collect);
    let _ = writeln!(s, "#SBATCH --job-name=indent-{}", job.study);
    let limit = o.array_limit.map(|l| format!("%{l}")).unwrap_or_default();
    let _ = writeln!(s, "#SBATCH --array=0-{}{limit}", n.saturating_sub(1));
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", o.cpus_per_task.max(1));
    if let Some(t) = &o.time {
        let _ = writeln!(s, "#SBATCH --time={t}");
    }
    if let Some(p) = &o.partition {
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    let _ = writeln!(s, "#SBATCH --chdir={}", job.workdir.display());
    let _ = writeln!(
        s,
        "#SBATCH --output={}",
        job.log_dir.join("%A_%a.out").display()
    );
    s.push_str("set -euo pipefail\n");
    let _ = writeln!(
        s,
        "exec {} case run --manifest {} --index \"$SLURM_ARRAY_TASK_ID\" --chunk {} --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\"",
        sh(&job.exe.display().to_string()),
        sh(&job.manifest.display().to_string()),
        o.chunk.max(1)
    );
    s
}

/// Whether `sbatch` can be run here.
pub fn sbatch_available() -> bool {
    std::process::Command::new("sbatch")
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The folder of the job files in the output folder: `<out>/slurm/`.
pub fn dir(out: &Path) -> PathBuf {
    out.join("slurm")
}
