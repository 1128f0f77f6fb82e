//! The report of a study: `summary.md`, `results.parquet`, `results.csv` and one SVG per figure.
//!
//! This module is the report's skeleton: the header (base scene, axes, status counts, compute),
//! the results table every report shows, one section per figure (rendered by its module in
//! [`crate::figures`]) and the findings, whose numbers are rendered from the results
//! ([`crate::findings`]). Tables are rendered at fixed precision ([`crate::markdown`]), so that a
//! snapshot of `summary.md` changes exactly when a result changes at that precision.

use crate::case_dir::write_atomic;
use crate::figures::{self, Context as FigureContext};
use crate::markdown::{Fmt, markdown_table};
use crate::results::{self, f64s, strings};
use crate::runner::StudyRun;
use crate::status::CaseStatus;
use crate::study::StudyDef;
use anyhow::{Context, Result};
use polars::prelude::DataFrame;
use solver::Status;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Where the report goes and how to reproduce it.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// The report folder.
    pub dir: PathBuf,
    /// The command that reproduces it (shown in `summary.md`).
    pub command: String,
}

/// What [`write`] did.
#[derive(Clone, Debug)]
pub struct Written {
    /// The path of `summary.md`.
    pub summary: PathBuf,
    /// The folder already held this report and nothing was written: no result moved (the new
    /// results equal the old ones in every column but the timing ones,
    /// [`results::same_results`]) and the report rendered with the old timings is, file for
    /// file, the one there.
    pub unchanged: bool,
}

/// Writes the whole report, unless the folder already holds it with the same results: then
/// every file is left as it is (bytes and modification times), so that rerunning a study whose
/// results did not move leaves a checkout clean although the wall times differ. Where a result
/// moved, or anything else the report shows (the findings' text, a figure's drawing, the
/// command), the report is written with the new results, timings and all.
pub fn write(study: &StudyDef, run: &StudyRun, options: &ReportOptions) -> Result<Written> {
    let dir = &options.dir;
    let df = results::table(study, &run.results)?;
    let histories = results::histories(&run.results)?;
    let summary = dir.join("summary.md");
    let old = dir.join("results.parquet");
    if let Some(old) = old
        .is_file()
        .then(|| results::read_parquet(&old).ok())
        .flatten()
        && results::same_results(&old, &df)
    {
        let kept = results::with_timings_of(&df, &old)?;
        let files = files(study, run, &kept, &histories, &options.command)?;
        if files
            .iter()
            .all(|(name, bytes)| std::fs::read(dir.join(name)).is_ok_and(|b| b == *bytes))
        {
            return Ok(Written {
                summary,
                unchanged: true,
            });
        }
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for (name, bytes) in files(study, run, &df, &histories, &options.command)? {
        write_atomic(&dir.join(name), &bytes)?;
    }
    Ok(Written {
        summary,
        unchanged: false,
    })
}

/// Every file of the report as `(name, bytes)`, in the order they are written: the results,
/// the figures, then `summary.md`.
fn files(
    study: &StudyDef,
    run: &StudyRun,
    df: &DataFrame,
    histories: &DataFrame,
    command: &str,
) -> Result<Vec<(String, Vec<u8>)>> {
    let (parquet, csv) = results::encode(df)?;
    let (md, svgs) = render(study, run, df, histories, command)?;
    let mut files = vec![
        ("results.parquet".to_string(), parquet),
        ("results.csv".to_string(), csv),
    ];
    files.extend(svgs.into_iter().map(|(name, svg)| (name, svg.into_bytes())));
    files.push(("summary.md".to_string(), md.into_bytes()));
    Ok(files)
}

/// Renders `summary.md` and the figures (`(file name, SVG)`), without touching the disk except to
/// read frames.
pub fn render(
    study: &StudyDef,
    run: &StudyRun,
    df: &DataFrame,
    histories: &DataFrame,
    command: &str,
) -> Result<(String, Vec<(String, String)>)> {
    let mut md = String::new();
    let mut svgs = Vec::new();
    let mut values = Vec::new();
    header(&mut md, study, df, command)?;
    let _ = writeln!(md, "{}", discretisations(study));
    finish_header(&mut md, study, df)?;
    let cx = FigureContext {
        study,
        df,
        histories,
        results: &run.results,
    };
    for fig in &study.report.figures {
        let section = figures::section(fig, &cx)?;
        md.push_str(&section.markdown);
        if let Some((name, svg)) = section.svg {
            let _ = writeln!(md, "![{}]({name})\n", fig.kind());
            svgs.push((name, svg));
        }
        values.extend(section.values);
    }
    if !study.findings.trim().is_empty() {
        if study.overrides.is_empty() {
            let findings = crate::findings::render(study, df, &values)?;
            let _ = writeln!(md, "## Findings\n\n{}\n", findings.trim());
        } else {
            // The findings describe the study as defined; a variant's numbers differ.
            let _ = writeln!(
                md,
                "## Findings\n\nThis run changed the study (`{}`), so the findings of the study as \
                 defined, in its committed report, may not apply.\n",
                study.overrides.join("`, `")
            );
        }
    }
    Ok((md, svgs))
}

fn header(md: &mut String, study: &StudyDef, df: &DataFrame, command: &str) -> Result<()> {
    let _ = writeln!(md, "# Study `{}`\n", study.name);
    let _ = writeln!(md, "{}\n", study.description);
    let mut base = match &study.preset {
        Some(p) => format!("preset `{p}`"),
        None => "the default scene (the paper's parameters)".into(),
    };
    if !study.scene_keys.is_empty() {
        base.push_str(" with ");
        base.push_str(
            &study
                .scene_keys
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    let _ = writeln!(md, "| | |\n|---|---|");
    let _ = writeln!(md, "| base scene | {base} |");
    if !study.overrides.is_empty() {
        let _ = writeln!(
            md,
            "| overrides | {} |",
            study
                .overrides
                .iter()
                .map(|o| format!("`{o}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    for dim in &study.dims {
        let label = if dim.len() > 1 { "zipped axes" } else { "axis" };
        let text = dim
            .iter()
            .map(|a| {
                format!(
                    "`{}` = {}",
                    a.key,
                    a.values
                        .iter()
                        .map(|v| v.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        let _ = writeln!(md, "| {label} | {text} |");
    }
    for pairs in &study.exclude {
        let text = pairs
            .iter()
            .map(|(k, v)| format!("`{k} = {v}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(md, "| left out | the cases with {text} |");
    }
    // Status counts, in the order of the statuses' names.
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for s in strings(df, "status")? {
        *counts.entry(s).or_default() += 1;
    }
    let _ = writeln!(
        md,
        "| cases | {}: {} |",
        df.height(),
        counts
            .iter()
            .map(|(s, n)| format!("{n} {s}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let wall: f64 = f64s(df, "wall_s")?.iter().filter(|v| v.is_finite()).sum();
    let steps: f64 = f64s(df, "element_steps")?
        .iter()
        .filter(|v| v.is_finite())
        .sum();
    let _ = writeln!(
        md,
        "| compute | {steps:.3e} element-steps, {wall:.1} s summed over cases |"
    );
    let _ = writeln!(md, "| solver | `{}` |", crate::case_dir::SOLVER_VERSION);
    let _ = write!(md, "| reproduce | `{command}` |");
    Ok(())
}

/// The header's row naming the discretisation each case's resolved scene runs on (continuum,
/// cells, strain measure), with how many cases run on each, in order of first appearance. The
/// scenes are the study's expansion (cheap, and the same whether or not its cases ran).
pub fn discretisations(study: &StudyDef) -> String {
    let Ok(cases) = study.expand() else {
        return String::new();
    };
    let mut seen: Vec<(String, usize)> = Vec::new();
    for c in &cases {
        let s = &c.scene;
        let name = match (s.mesh.continuum, s.mesh.cells) {
            (solver::Continuum::Conforming, cells) => {
                format!("{} triangles on one conforming mesh", cells_name(cells))
            }
            (solver::Continuum::Bonded, solver::Cells::Squares) => {
                "squares joined by penalty bonds".to_string()
            }
            (solver::Continuum::Bonded, cells) => {
                format!("{} triangles joined by penalty bonds", cells_name(cells))
            }
        };
        let strain = match s.numerics.strain {
            solver::StrainMeasure::Log => "logarithmic strain",
            solver::StrainMeasure::Biot => "Biot strain",
        };
        let name = format!("{name}, {strain}");
        match seen.iter_mut().find(|(n, _)| *n == name) {
            Some((_, k)) => *k += 1,
            None => seen.push((name, 1)),
        }
    }
    let text = if let [(only, _)] = seen.as_slice() {
        format!("{only} (every case)")
    } else {
        seen.iter()
            .map(|(n, k)| format!("{n} ({k} cases)"))
            .collect::<Vec<_>>()
            .join("; ")
    };
    format!("\n| discretisation | {text} |")
}

fn cells_name(cells: solver::Cells) -> &'static str {
    match cells {
        solver::Cells::Mixed => "mixed crossed",
        solver::Cells::Crossed => "crossed",
        solver::Cells::Squares => "square",
    }
}

/// The results table under the header, its notes and the cases that stopped early.
fn finish_header(md: &mut String, study: &StudyDef, df: &DataFrame) -> Result<()> {
    let _ = writeln!(md, "\n## Results\n");
    let short = study.short_names();
    let mut cols: Vec<(&str, &str, Fmt)> = vec![("id", "case", Fmt::Code)];
    for (key, name) in &short {
        cols.push((key.as_str(), name.as_str(), Fmt::Text));
    }
    cols.extend([
        ("status", "status", Fmt::Text),
        ("p_peak_mpa", "peak p (MPa)", Fmt::Fixed(3)),
        ("t_peak_s", "t at peak (s)", Fmt::Fixed(4)),
        ("peak_at_end", "still rising", Fmt::Flag),
        ("steps", "steps", Fmt::Int),
        ("elements", "elements", Fmt::Int),
        ("elements_end", "at end", Fmt::Int),
        ("dt_s", "dt (s)", Fmt::Sci(3)),
        ("bonds_broken", "bonds broken", Fmt::Int),
        ("fragments", "fragments", Fmt::Int),
        ("balance_error", "energy error", Fmt::Sci(1)),
        ("wall_s", "wall (s)", Fmt::Fixed(2)),
    ]);
    md.push_str(&markdown_table(df, &cols)?);
    md.push_str(&rising_note(df)?);
    md.push_str(&balance_note(df)?);
    let failed: Vec<String> = strings(df, "reason")?
        .into_iter()
        .zip(strings(df, "id")?)
        .filter(|(r, _)| !r.is_empty())
        .map(|(r, id)| format!("- `{id}`: {r}"))
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(md, "\nStopped early:\n\n{}", failed.join("\n"));
    }
    md.push('\n');
    Ok(())
}

/// The default report folder of a study: `reports/<name>` for a built-in study run as defined,
/// `<out>/report` otherwise.
pub fn default_dir(builtin_as_defined: bool, name: &str, out: &Path) -> PathBuf {
    if builtin_as_defined {
        PathBuf::from("reports").join(name)
    } else {
        out.join("report")
    }
}

/// The energy ledger's error above which a case's energies do not balance: 1% of the largest
/// energy (`balance_error`).
pub const BALANCE_LIMIT: f64 = 0.01;

/// The cases whose energy ledger does not close to [`BALANCE_LIMIT`], named with their error, or
/// nothing when every case closes.
fn balance_note(df: &DataFrame) -> Result<String> {
    let off: Vec<String> = f64s(df, "balance_error")?
        .into_iter()
        .zip(strings(df, "id")?)
        .filter(|(e, _)| e.is_finite() && *e >= BALANCE_LIMIT)
        .map(|(e, id)| format!("`{id}` ({:.1}%)", e * 100.0))
        .collect();
    if off.is_empty() {
        return Ok(String::new());
    }
    Ok(format!(
        "\nEnergy balance over {:.0}% of the largest energy (the ledger does not close; read these \
         cases' energies with care): {}.\n",
        BALANCE_LIMIT * 100.0,
        off.join(", ")
    ))
}

/// What "still rising" means for the cases it marks, by how each ended: at the end time the
/// "peak" is the pressure then, not a failure load; at the paper's stop (degenerate) it is the
/// pressure at the failure event the model defines; at a divergence it is no result. Empty when
/// no case is marked.
fn rising_note(df: &DataFrame) -> Result<String> {
    let rising: Vec<CaseStatus> = results::statuses(df)?
        .into_iter()
        .zip(strings(df, "peak_at_end")?)
        .filter(|(_, flag)| flag == "true")
        .map(|(status, _)| status)
        .collect();
    let count = |pick: fn(&CaseStatus) -> bool| rising.iter().filter(|s| pick(s)).count();
    let total = df.height();
    let at_end = count(|s| *s == CaseStatus::Ran(Status::Finished));
    let at_stop = count(|s| *s == CaseStatus::Ran(Status::Degenerate));
    let failed = count(|s| s.failed());
    let mut md = String::new();
    if at_end > 0 {
        let _ = writeln!(
            md,
            "\nIn {at_end} of {total} cases the pressure was still rising when the run ended (\"still \
             rising\": the peak lies in the last output interval), so their \"peak\" is the \
             pressure at the end time, not a failure load."
        );
    }
    if at_stop > 0 {
        let _ = writeln!(
            md,
            "\nIn {at_stop} of {total} cases the run stopped with the pressure still rising (\"still \
             rising\": the peak lies in the last output interval): an element met a split \
             criterion but could not split (at the minimum split size, or into slivers), the \
             paper's stop (\"elements with near-zero area \
             signalling global failure\"), so their peak is the pressure at that failure event, \
             not a maximum the pressure turned back from."
        );
    }
    if failed > 0 {
        let _ = writeln!(
            md,
            "\nIn {failed} of {total} cases the pressure was still rising when the run diverged \
             or could not go on: their \"peak\" is no result."
        );
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::df;

    /// The note names each kind of "still rising" case with its count: a finished case's peak is
    /// its end-time pressure, a degenerate one's the pressure at the paper's stop, a diverged
    /// one's no result; cases not marked are not counted, and no marked case gives no note.
    #[test]
    fn rising_note_tells_end_time_from_stop_from_divergence() {
        let df = df!(
            "status" => ["finished", "finished", "degenerate", "degenerate", "diverged", "collapsed"],
            "peak_at_end" => [true, false, true, true, true, false],
        )
        .unwrap();
        let note = rising_note(&df).unwrap();
        assert!(note.contains("In 1 of 6 cases the pressure was still rising when the run ended"));
        assert!(note.contains("In 2 of 6 cases the run stopped with the pressure still rising"));
        assert!(
            note.contains("In 1 of 6 cases the pressure was still rising when the run diverged")
        );
        let none =
            df!("status" => ["finished", "collapsed"], "peak_at_end" => [false, false]).unwrap();
        assert_eq!(rising_note(&none).unwrap(), "");
    }

    /// The balance note names exactly the cases at or over 1% with their error (a diverged
    /// case's NaN is not a number to judge), and is empty when every case closes.
    #[test]
    fn balance_note_names_the_cases_that_do_not_close() {
        let df = df!(
            "id" => ["a", "b", "c", "d"],
            "balance_error" => [0.0099, 0.01, 0.064, f64::NAN],
        )
        .unwrap();
        let note = balance_note(&df).unwrap();
        assert!(note.contains("`b` (1.0%), `c` (6.4%)."), "{note}");
        assert!(!note.contains("`a`") && !note.contains("`d`"), "{note}");
        let fine = df!("id" => ["a"], "balance_error" => [1e-6]).unwrap();
        assert_eq!(balance_note(&fine).unwrap(), "");
    }
}
