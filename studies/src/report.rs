//! The report of a study: `summary.md` (tables at fixed precision and the figures),
//! `results.parquet`, `results.csv` and one SVG per figure.
//!
//! The tables are polars queries over the results table (group-bys, joins, expressions); this
//! module only renders their rows as Markdown at fixed precision, so that a snapshot of
//! `summary.md` changes exactly when a result changes at that precision.

use crate::plots;
use crate::reference::{self, PAPER};
use crate::results::{self, f64s, strings};
use crate::runner::StudyRun;
use crate::study::{Figure, StudyDef};
use anyhow::{Context, Result};
use polars::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How a column is written in a Markdown table.
#[derive(Clone, Copy, Debug)]
pub enum Fmt {
    /// Fixed decimals.
    Fixed(usize),
    /// Scientific with this many decimals.
    Sci(usize),
    /// Integer.
    Int,
    /// Text as it is.
    Text,
    /// Code-formatted text.
    Code,
    /// A boolean as `yes` or empty.
    Flag,
}

/// A numeric column formatted by `f`, with `–` for nulls and NaN.
fn numbers(df: &DataFrame, name: &str, f: impl Fn(f64) -> String) -> Result<Vec<String>> {
    Ok(f64s(df, name)?
        .into_iter()
        .map(|v| if v.is_finite() { f(v) } else { "–".into() })
        .collect())
}

/// Renders `columns` (`(column, header, format)`) of `df` as a Markdown table. Nulls and NaN
/// are `–`.
pub fn markdown_table(df: &DataFrame, columns: &[(&str, &str, Fmt)]) -> Result<String> {
    let mut cells: Vec<Vec<String>> = Vec::new();
    for &(name, _, fmt) in columns {
        let col = match fmt {
            Fmt::Fixed(d) => numbers(df, name, |v| format!("{v:.d$}"))?,
            Fmt::Sci(d) => numbers(df, name, |v| format!("{v:.d$e}"))?,
            Fmt::Int => numbers(df, name, |v| format!("{v:.0}"))?,
            Fmt::Text => strings(df, name)?
                .into_iter()
                .map(|s| {
                    if s.is_empty() {
                        "–".into()
                    } else {
                        s.replace('|', "\\|")
                    }
                })
                .collect(),
            Fmt::Code => strings(df, name)?
                .into_iter()
                .map(|s| format!("`{s}`"))
                .collect(),
            Fmt::Flag => strings(df, name)?
                .into_iter()
                .map(|s| {
                    if s == "true" {
                        "yes".into()
                    } else {
                        String::new()
                    }
                })
                .collect(),
        };
        cells.push(col);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| {} |",
        columns.iter().map(|c| c.1).collect::<Vec<_>>().join(" | ")
    );
    let _ = writeln!(
        s,
        "|{}|",
        columns
            .iter()
            .map(|c| match c.2 {
                Fmt::Text | Fmt::Code | Fmt::Flag => "---",
                _ => "---:",
            })
            .collect::<Vec<_>>()
            .join("|")
    );
    for row in 0..df.height() {
        let _ = writeln!(
            s,
            "| {} |",
            cells
                .iter()
                .map(|c| c[row].as_str())
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    Ok(s)
}

/// Where the report goes and how to reproduce it.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// The report folder.
    pub dir: PathBuf,
    /// The command that reproduces it (shown in `summary.md`).
    pub command: String,
}

/// Writes the whole report; returns the path of `summary.md`.
pub fn write(study: &StudyDef, run: &StudyRun, options: &ReportOptions) -> Result<PathBuf> {
    let dir = &options.dir;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let df = results::table(study, &run.results)?;
    results::write(&df, dir)?;
    let histories = results::histories(&run.results)?;
    let (md, svgs) = render(study, run, &df, &histories, &options.command)?;
    for (name, svg) in &svgs {
        crate::case::write_atomic(&dir.join(name), svg.as_bytes())?;
    }
    let path = dir.join("summary.md");
    crate::case::write_atomic(&path, md.as_bytes())?;
    Ok(path)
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
    header(&mut md, study, df, command)?;
    for fig in &study.report.figures {
        let (section, figure) = match fig {
            Figure::PressureTime => pressure_time(study, df, histories)?,
            Figure::PressureArea => pressure_area(study, df)?,
            Figure::Convergence => convergence(study, df)?,
            Figure::SpeedAccuracy => speed_accuracy(study, df)?,
            Figure::Stability { x, y } => stability(study, df, x, y)?,
            Figure::Trend { x, series } => trend(study, df, x, series.as_deref())?,
            Figure::Frames => fragments(study, run, df)?,
            Figure::Calibration { x } => crate::calibration::section(study, df, x)?,
        };
        md.push_str(&section);
        if let Some((name, svg)) = figure {
            let _ = writeln!(md, "![{}]({name})\n", fig.kind());
            svgs.push((name, svg));
        }
    }
    if !study.findings.trim().is_empty() {
        if study.overrides.is_empty() {
            let _ = writeln!(md, "## Findings\n\n{}\n", study.findings.trim());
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
    // Status counts: a polars group-by.
    let counts = df
        .clone()
        .lazy()
        .group_by([col("status")])
        .agg([len().alias("n")])
        .sort(["status"], SortMultipleOptions::default())
        .collect()?;
    let statuses = strings(&counts, "status")?;
    let ns = f64s(&counts, "n")?;
    let _ = writeln!(
        md,
        "| cases | {}: {} |",
        df.height(),
        statuses
            .iter()
            .zip(&ns)
            .map(|(s, n)| format!("{n:.0} {s}"))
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
    let _ = writeln!(md, "| solver | `{}` |", crate::study::SOLVER_VERSION);
    let _ = writeln!(md, "| reproduce | `{command}` |");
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
    let rising = strings(df, "peak_at_end")?
        .iter()
        .filter(|s| *s == "true")
        .count();
    if rising > 0 {
        let _ = writeln!(
            md,
            "\nIn {rising} of {} cases the pressure was still rising when the run ended (\"still \
             rising\": the peak lies in the last output interval), so their \"peak\" is the \
             pressure at the end time, not a failure load.",
            df.height()
        );
    }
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

/// A legend label for a case: its varying axes by short name, or the id.
fn labels(study: &StudyDef, df: &DataFrame) -> Result<Vec<(String, String)>> {
    let ids = strings(df, "id")?;
    let short = study.short_names();
    let mut cols = Vec::new();
    for (key, name) in &short {
        cols.push((name.clone(), strings(df, key)?));
    }
    Ok(ids
        .iter()
        .enumerate()
        .map(|(i, id)| {
            let label = if cols.is_empty() {
                id.clone()
            } else {
                cols.iter()
                    .map(|(n, v)| format!("{n} = {}", v[i]))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            (id.clone(), label)
        })
        .collect())
}

/// `|e|` (polars' `abs` is behind a feature this build does not need otherwise).
fn abs(e: Expr) -> Expr {
    when(e.clone().lt(lit(0.0)))
        .then(lit(0.0) - e.clone())
        .otherwise(e)
}

type Section = (String, Option<(String, String)>);

fn pressure_time(study: &StudyDef, df: &DataFrame, histories: &DataFrame) -> Result<Section> {
    let md = "## Pressure against time\n\nAverage contact pressure `p = F / (B/2)` of each case \
              (the paper's Fig. 9), as the mean over each output interval where the solver \
              records it (the peak is taken on that mean).\n\n"
        .to_string();
    if histories.height() == 0 {
        return Ok((md + "No histories.\n\n", None));
    }
    let svg = plots::pressure_time::render(
        histories,
        &labels(study, df)?,
        &format!("{}: pressure against time", study.name),
    )?;
    Ok((md, Some(("pressure_time.svg".into(), svg))))
}

/// The paper's peaks as a table: `width_m`, `p_paper_mpa`.
pub fn paper_table() -> Result<DataFrame> {
    Ok(df!(
        "width_m" => PAPER.iter().map(|p| p.0).collect::<Vec<_>>(),
        "p_paper_mpa" => PAPER.iter().map(|p| p.1).collect::<Vec<_>>(),
    )?)
}

/// The size-effect table: the model's peak per width (a group-by over the cases) joined with the
/// paper's values, and the field curves at the same areas.
pub fn size_table(df: &DataFrame) -> Result<DataFrame> {
    let paper = paper_table()?;
    let t = df
        .clone()
        .lazy()
        .filter(col("p_peak_mpa").is_not_null())
        .group_by([col("width_m")])
        .agg([
            col("area_m2").first().alias("area_m2"),
            col("p_peak_mpa").mean().alias("p_model_mpa"),
            col("t_peak_s").mean().alias("t_model_s"),
            col("p_peak_mpa").min().alias("p_min_mpa"),
            col("p_peak_mpa").max().alias("p_max_mpa"),
            len().alias("cases"),
        ])
        .join(
            paper.lazy(),
            [col("width_m")],
            [col("width_m")],
            JoinArgs::new(JoinType::Left),
        )
        .with_columns([
            (col("p_model_mpa") / col("p_paper_mpa")).alias("ratio"),
            ((col("p_model_mpa") / col("p_paper_mpa") - lit(1.0)) * lit(100.0)).alias("error_pct"),
            (lit(7.40) * col("area_m2").pow(lit(-0.7))).alias("p_iso_mpa"),
            (lit(8.1) * col("area_m2").pow(lit(-0.5))).alias("p_masterson_mpa"),
        ])
        .sort(
            ["width_m"],
            SortMultipleOptions::default().with_order_descending(true),
        )
        .collect()?;
    Ok(t)
}

fn pressure_area(study: &StudyDef, df: &DataFrame) -> Result<Section> {
    let t = size_table(df)?;
    let mut md = String::from(
        "## Peak pressure against contact area\n\nThe model's peak average pressure per \
         indenter width (mean over the cases with that width), the paper's values, and the \
         field curves ISO 19906 local `p = 7.40 A^-0.7` and Sanderson/Masterson \
         `p ≈ 8.1 A^-0.5` (MPa, A in m² = B × 1 m). The paper's collapse for B = 1 m comes \
         about 0.3 s after contact.\n\n",
    );
    md.push_str(&markdown_table(
        &t,
        &[
            ("width_m", "B (m)", Fmt::Fixed(2)),
            ("area_m2", "A (m²)", Fmt::Fixed(2)),
            ("cases", "cases", Fmt::Int),
            ("p_model_mpa", "model p (MPa)", Fmt::Fixed(3)),
            ("p_paper_mpa", "paper p (MPa)", Fmt::Fixed(1)),
            ("ratio", "model / paper", Fmt::Fixed(3)),
            ("error_pct", "error (%)", Fmt::Fixed(1)),
            ("t_model_s", "model t at peak (s)", Fmt::Fixed(3)),
            ("p_iso_mpa", "ISO 19906 (MPa)", Fmt::Fixed(2)),
            ("p_masterson_mpa", "Masterson (MPa)", Fmt::Fixed(2)),
        ],
    )?);
    let pts: Vec<(f64, f64)> = f64s(&t, "area_m2")?
        .into_iter()
        .zip(f64s(&t, "p_model_mpa")?)
        .collect();
    let paper_k = reference::power_law_exponent(&PAPER).unwrap_or(f64::NAN);
    match reference::power_law_exponent(&pts) {
        Some(k) => {
            let _ = writeln!(
                md,
                "\nPower-law fit of the model: `p ∝ A^{k:.3}`; the paper's three points give \
                 `p ∝ A^{paper_k:.3}`.\n"
            );
        }
        None => {
            let _ = writeln!(md, "\nOne width only: no power-law fit.\n");
        }
    }
    let rising = strings(df, "peak_at_end")?.iter().all(|s| s == "true");
    let label = if rising {
        "model: p at the end time (still rising)"
    } else {
        "model: peak p"
    };
    let svg = plots::pressure_area::render(
        &t,
        label,
        &format!("{}: peak pressure against contact area", study.name),
    )?;
    Ok((md, Some(("pressure_area.svg".into(), svg))))
}

fn convergence(study: &StudyDef, df: &DataFrame) -> Result<Section> {
    let t = df
        .clone()
        .lazy()
        .filter(col("p_peak_mpa").is_not_null())
        .sort(
            ["h_m"],
            SortMultipleOptions::default().with_order_descending(true),
        )
        .collect()?;
    let h = f64s(&t, "h_m")?;
    let p = f64s(&t, "p_peak_mpa")?;
    let n = h.len();
    let mut md = String::from(
        "## Mesh convergence\n\nThe peak pressure against the fine element size `h = b / \
         density`, coarse to fine. The observed order comes from the three finest meshes; the \
         difference is taken from their Richardson extrapolation (or from the finest mesh when \
         no order can be observed).\n\n",
    );
    let (order, reference_value) = if n >= 3 {
        let hh = [h[n - 3], h[n - 2], h[n - 1]];
        let ff = [p[n - 3], p[n - 2], p[n - 1]];
        match reference::observed_order(hh, ff) {
            Some(q) => (
                Some(q),
                reference::richardson(ff[1], ff[2], hh[1] / hh[2], q),
            ),
            None => (None, ff[2]),
        }
    } else {
        (None, p.last().copied().unwrap_or(f64::NAN))
    };
    let t = t
        .lazy()
        .with_columns([
            abs(col("p_peak_mpa") - lit(reference_value)).alias("error_mpa"),
            (abs(col("p_peak_mpa") - lit(reference_value)) / lit(reference_value.abs())
                * lit(100.0))
            .alias("error_pct"),
        ])
        .collect()?;
    let mut cols: Vec<(&str, &str, Fmt)> = vec![("id", "case", Fmt::Code)];
    let short = study.short_names();
    for (key, name) in &short {
        cols.push((key.as_str(), name.as_str(), Fmt::Text));
    }
    cols.extend([
        ("h_m", "h (m)", Fmt::Fixed(4)),
        ("elements", "elements", Fmt::Int),
        ("p_peak_mpa", "peak p (MPa)", Fmt::Fixed(3)),
        ("error_mpa", "difference (MPa)", Fmt::Fixed(3)),
        ("error_pct", "difference (%)", Fmt::Fixed(2)),
    ]);
    md.push_str(&markdown_table(&t, &cols)?);
    match order {
        Some(q) => {
            let _ = writeln!(
                md,
                "\nObserved order from the three finest meshes: **{q:.2}**; extrapolated peak \
                 pressure {reference_value:.3} MPa.\n"
            );
        }
        None => {
            let _ = writeln!(
                md,
                "\nNo observed order: fewer than three meshes, or the differences of the three \
                 finest change sign (no monotone convergence).\n"
            );
        }
    }
    let svg = plots::convergence::render(
        &t,
        order,
        &format!("{}: peak pressure against element size", study.name),
    )?;
    Ok((md, Some(("convergence.svg".into(), svg))))
}

fn speed_accuracy(study: &StudyDef, df: &DataFrame) -> Result<Section> {
    // The reference is the most expensive setting: finest mesh, least mass scaling, smallest
    // time-step factor.
    let mut by = vec!["h_m".to_string()];
    for k in ["numerics.mass_scaling", "numerics.safety_factor"] {
        if study.axis(k).is_some() {
            by.push(k.to_string());
        }
    }
    let sorted = df
        .clone()
        .lazy()
        .filter(col("p_peak_mpa").is_not_null())
        .sort(by, SortMultipleOptions::default())
        .collect()?;
    let ref_id = strings(&sorted, "id")?.first().cloned().unwrap_or_default();
    let ref_p = f64s(&sorted, "p_peak_mpa")?
        .first()
        .copied()
        .unwrap_or(f64::NAN);
    let group_key = if study.axis("mesh.density").is_some() {
        col("mesh.density").cast(DataType::String)
    } else {
        lit("all")
    };
    let t = df
        .clone()
        .lazy()
        .with_columns([
            (abs(col("p_peak_mpa") - lit(ref_p)) / lit(ref_p.abs()) * lit(100.0))
                .alias("error_pct"),
            group_key.alias("group"),
        ])
        .sort(["element_steps"], SortMultipleOptions::default())
        .collect()?;
    let steps = f64s(&t, "element_steps")?;
    let err = f64s(&t, "error_pct")?;
    let wall = f64s(&t, "wall_s")?;
    let ids = strings(&t, "id")?;
    let non_ref = |i: &usize| ids[*i] != ref_id;
    let front = |cost: &[f64]| {
        let idx: Vec<usize> = (0..cost.len()).filter(non_ref).collect();
        let c: Vec<f64> = idx.iter().map(|&i| cost[i]).collect();
        let e: Vec<f64> = idx.iter().map(|&i| err[i]).collect();
        let mut on = vec![false; cost.len()];
        for k in plots::speed_accuracy::pareto(&c, &e) {
            on[idx[k]] = true;
        }
        on
    };
    let on_steps = front(&steps);
    let on_wall = front(&wall);
    let t = t
        .lazy()
        .with_columns([
            Series::new("pareto_steps".into(), on_steps).lit(),
            Series::new("pareto_wall".into(), on_wall).lit(),
        ])
        .collect()?;
    let mut md = format!(
        "## Speed against accuracy\n\nError of the peak pressure against the reference case \
         `{ref_id}` ({ref_p:.3} MPa: finest mesh, least mass scaling, smallest time-step \
         factor), against the cost. Sorted by element-steps; \"front\" marks the Pareto-optimal \
         cases (no other case is both cheaper and more accurate).\n\n"
    );
    let mut cols: Vec<(&str, &str, Fmt)> = vec![("id", "case", Fmt::Code)];
    let short = study.short_names();
    for (key, name) in &short {
        cols.push((key.as_str(), name.as_str(), Fmt::Text));
    }
    cols.extend([
        ("status", "status", Fmt::Text),
        ("p_peak_mpa", "peak p (MPa)", Fmt::Fixed(3)),
        ("error_pct", "error (%)", Fmt::Fixed(2)),
        ("element_steps", "element-steps", Fmt::Sci(2)),
        ("pareto_steps", "front (steps)", Fmt::Flag),
        ("wall_s", "wall (s)", Fmt::Fixed(2)),
        ("pareto_wall", "front (wall)", Fmt::Flag),
    ]);
    md.push_str(&markdown_table(&t, &cols)?);
    md.push('\n');
    let svg = plots::speed_accuracy::render(&t, &format!("{}: error against cost", study.name))?;
    Ok((md, Some(("speed_accuracy.svg".into(), svg))))
}

fn sorted_values(df: &DataFrame, key: &str) -> Result<Vec<String>> {
    let u = df
        .clone()
        .lazy()
        .group_by([col(key)])
        .agg([len().alias("n")])
        .sort([key], SortMultipleOptions::default())
        .collect()?;
    strings(&u, key)
}

fn stability(study: &StudyDef, df: &DataFrame, x: &str, y: &str) -> Result<Section> {
    let xs = sorted_values(df, x)?;
    let ys = sorted_values(df, y)?;
    // One status per (x, y) cell: a group-by; with more axes, the worst status of the cell.
    let cells = df
        .clone()
        .lazy()
        .with_column(
            when(col("status").eq(lit("diverged")))
                .then(lit(3))
                .when(col("status").eq(lit("error")))
                .then(lit(4))
                .when(col("status").eq(lit("degenerate")))
                .then(lit(2))
                .when(col("status").eq(lit("collapsed")))
                .then(lit(1))
                .otherwise(lit(0))
                .alias("severity"),
        )
        .sort(
            ["severity"],
            SortMultipleOptions::default().with_order_descending(true),
        )
        .group_by([col(x), col(y)])
        .agg([
            col("status").first().alias("status"),
            col("steps").first().alias("steps"),
            len().alias("n"),
        ])
        .collect()?;
    let cx = strings(&cells, x)?;
    let cy = strings(&cells, y)?;
    let cs = strings(&cells, "status")?;
    let mut grid = vec![vec![String::new(); xs.len()]; ys.len()];
    for k in 0..cells.height() {
        if let (Some(i), Some(j)) = (
            xs.iter().position(|v| *v == cx[k]),
            ys.iter().position(|v| *v == cy[k]),
        ) {
            grid[j][i] = cs[k].clone();
        }
    }
    let short = |k: &str| {
        study
            .short_names()
            .into_iter()
            .find(|(key, _)| key == k)
            .map_or(k.to_string(), |(_, s)| s)
    };
    let mut md = format!(
        "## Stability map: `{}` × `{}`\n\nStatus of each case over `{x}` (columns) and `{y}` \
         (rows); where other axes vary too, the worst status of the cell's cases.\n\n| \
         {} \\ {} | {} |\n|---|{}\n",
        short(x),
        short(y),
        short(y),
        short(x),
        xs.join(" | "),
        "---|".repeat(xs.len())
    );
    for (j, yv) in ys.iter().enumerate().rev() {
        let _ = writeln!(md, "| {yv} | {} |", grid[j].join(" | "));
    }
    md.push('\n');
    let svg = plots::stability::render(
        &xs,
        &ys,
        &grid,
        x,
        y,
        &format!("{}: status over {} and {}", study.name, short(x), short(y)),
    )?;
    let file = format!(
        "stability_{}_{}.svg",
        crate::study::sanitise(&short(x)),
        crate::study::sanitise(&short(y))
    );
    Ok((md, Some((file, svg))))
}

fn trend(study: &StudyDef, df: &DataFrame, x: &str, series: Option<&str>) -> Result<Section> {
    // The series label: the series axis, or all axes of its zip group (joined by " / ") when it
    // varies together with others, so that zipped variants are not averaged together.
    let labels: Vec<String> = match series {
        None => vec!["all".to_string(); df.height()],
        Some(s) => {
            let group: Vec<String> = study
                .dims
                .iter()
                .find(|d| d.iter().any(|a| a.key == s))
                .map_or(vec![s.to_string()], |d| {
                    d.iter().map(|a| a.key.clone()).collect()
                });
            let columns: Vec<Vec<String>> = group
                .iter()
                .map(|k| strings(df, k))
                .collect::<Result<_>>()?;
            (0..df.height())
                .map(|r| {
                    columns
                        .iter()
                        .map(|c| c[r].clone())
                        .collect::<Vec<_>>()
                        .join(" / ")
                })
                .collect()
        }
    };
    // Mean peak per (x, series) cell, then each series' change from its value at the largest x
    // (a join of the cells with the last cell of each series).
    let cells = df
        .clone()
        .lazy()
        .with_column(Series::new("series".into(), labels).lit().alias("series"))
        .filter(col("p_peak_mpa").is_not_null())
        .group_by([col(x), col("series")])
        .agg([col("p_peak_mpa").mean().alias("p")])
        .sort([x], SortMultipleOptions::default());
    let at_largest = cells
        .clone()
        .group_by([col("series")])
        .agg([col("p").last().alias("p_ref")]);
    let t = cells
        .join(
            at_largest,
            [col("series")],
            [col("series")],
            JoinArgs::new(JoinType::Left),
        )
        .with_column(((col("p") - col("p_ref")) / col("p_ref") * lit(100.0)).alias("change_pct"))
        .sort([x], SortMultipleOptions::default())
        .collect()?;
    let xs = sorted_values(df, x)?;
    let mut ss = sorted_values(&t, "series")?;
    ss.sort_by(|a, b| {
        a.parse::<f64>()
            .unwrap_or(f64::NAN)
            .total_cmp(&b.parse::<f64>().unwrap_or(f64::NAN))
    });
    let tx = strings(&t, x)?;
    let txf = f64s(&t, x)?;
    let ts = strings(&t, "series")?;
    let tp = f64s(&t, "p")?;
    let tc = f64s(&t, "change_pct")?;
    let name = |k: &str| {
        study
            .short_names()
            .into_iter()
            .find(|(key, _)| key == k)
            .map_or(k.to_string(), |(_, s)| s)
    };
    let mut md = format!(
        "## Peak pressure against `{x}`\n\nPeak pressure (MPa) by `{x}` (rows){}, and in \
         brackets its change from the largest `{x}`{}.\n\n",
        series.map_or(String::new(), |s| format!(" and `{s}` (columns)")),
        if series.is_some() {
            " in the same column"
        } else {
            ""
        }
    );
    let sname = series.map_or("all".to_string(), name);
    let header = |s: &String| match series {
        Some(_) => format!("{sname} = {s}"),
        None => "peak p (MPa)".to_string(),
    };
    let _ = writeln!(
        md,
        "| {} | {} |\n|---:|{}",
        name(x),
        ss.iter().map(header).collect::<Vec<_>>().join(" | "),
        "---:|".repeat(ss.len())
    );
    for xv in &xs {
        let cells: Vec<String> = ss
            .iter()
            .map(|s| {
                (0..t.height())
                    .find(|&k| tx[k] == *xv && ts[k] == *s)
                    .map_or("–".into(), |k| {
                        if tp[k].is_finite() {
                            format!("{:.3} ({:+.2}%)", tp[k], tc[k])
                        } else {
                            "–".into()
                        }
                    })
            })
            .collect();
        let _ = writeln!(md, "| {xv} | {} |", cells.join(" | "));
    }
    md.push('\n');
    let lines: Vec<(String, Vec<(f64, f64)>)> = ss
        .iter()
        .map(|s| {
            let pts = (0..t.height())
                .filter(|&k| ts[k] == *s && tp[k].is_finite())
                .map(|k| (txf[k], tp[k]))
                .collect();
            (header(s), pts)
        })
        .collect();
    // A log axis only over a decade or more: plotters labels a log axis at 1-9 × 10^k from its
    // first power of ten, so 0.6..1.0 would get a single label.
    let log_x = txf.iter().all(|v| *v > 0.0)
        && plots::finite_range(txf.iter().copied()).is_some_and(|(lo, hi)| hi >= 10.0 * lo);
    let svg = plots::trend::render(
        &lines,
        x,
        "peak pressure (MPa)",
        log_x,
        &format!("{}: peak pressure against {}", study.name, name(x)),
    )?;
    let file = format!("trend_{}.svg", crate::study::sanitise(&name(x)));
    Ok((md, Some((file, svg))))
}

fn fragments(study: &StudyDef, run: &StudyRun, df: &DataFrame) -> Result<Section> {
    let names = labels(study, df)?;
    let mut frames = Vec::new();
    for (r, (_, label)) in run.results.iter().zip(&names) {
        let Some(last) = crate::runner::frame_files(&r.dir, "json").pop() else {
            continue;
        };
        let text = std::fs::read_to_string(&last)
            .with_context(|| format!("reading {}", last.display()))?;
        let frame: solver::observer::Frame =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", last.display()))?;
        frames.push((
            format!("{label}, t = {:.3} s", frame.time),
            frame,
            0.5 * r.spec.scene.indenter.width,
        ));
    }
    let md = String::from(
        "## Fragmentation frames\n\nEach case where it stopped, near the indenter (0 ≤ x ≤ 5b, \
         the top 4b of the layer): fragments coloured (the intact body grey), and the von Mises \
         stress.\n\n",
    );
    if frames.is_empty() {
        return Ok((md + "No frames were taken (run with `--frames`).\n\n", None));
    }
    let svg =
        plots::fragments::render(&frames, &format!("{}: where each case stopped", study.name))?;
    Ok((md, Some(("frames.svg".into(), svg))))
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
