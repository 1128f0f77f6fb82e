//! The report's figures, one module per figure kind. Each module owns how its kind is drawn: its
//! `summary.md` section (tables at fixed precision), its SVG (plotters, errors returned, never
//! unwrapped) and the named values it exports to the findings (`{convergence.order:.2}`, see
//! [`crate::findings`]).
//!
//! [`Figure`] is the study file's `[report] figures` entry; it lives with the study file's syntax
//! ([`crate::report_spec`], which also checks the axes an entry names, so that reading a study
//! needs nothing of this layer). [`section`] is the one place that dispatches on it. Plotting
//! helpers shared by several figures live in [`plot`].

pub mod calibration;
pub mod convergence;
pub mod frames;
pub mod limit_load;
pub mod plot;
pub mod pressure_area;
pub mod pressure_time;
pub mod speed_accuracy;
pub mod stability;
pub mod trend;

pub use crate::report_spec::Figure;
use crate::results::strings;
use crate::runner::CaseResult;
use crate::study::StudyDef;
use anyhow::Result;
use polars::prelude::{DataFrame, SortOptions};

/// What a figure section is rendered from.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    /// The study.
    pub study: &'a StudyDef,
    /// The results table ([`crate::results::table`]).
    pub df: &'a DataFrame,
    /// The case histories ([`crate::results::histories`]); may be empty.
    pub histories: &'a DataFrame,
    /// The case results (for frames); may be empty.
    pub results: &'a [CaseResult],
}

/// A rendered figure section.
#[derive(Clone, Debug, Default)]
pub struct Section {
    /// Its Markdown (heading, text, tables).
    pub markdown: String,
    /// Its figure: `(file name, SVG)`.
    pub svg: Option<(String, String)>,
    /// Named values the findings can use, e.g. `("convergence.order", 0.48)`.
    pub values: Vec<(String, f64)>,
}

impl Section {
    fn new(markdown: String, svg: Option<(String, String)>) -> Self {
        Self {
            markdown,
            svg,
            values: Vec::new(),
        }
    }
}

/// Renders a figure's section.
pub fn section(figure: &Figure, cx: &Context) -> Result<Section> {
    match figure {
        Figure::PressureTime => pressure_time::section(cx),
        Figure::PressureArea => pressure_area::section(cx),
        Figure::Convergence => convergence::section(cx),
        Figure::SpeedAccuracy => speed_accuracy::section(cx),
        Figure::Stability { x, y } => stability::section(cx, x, y),
        Figure::Trend { x, series } => trend::section(cx, x, series.as_deref()),
        Figure::Frames { case } => frames::section(cx, case.as_deref()),
        Figure::Calibration { x } => calibration::section(cx, x),
        Figure::LimitLoad => limit_load::section(cx),
    }
}

/// The short name of an axis (`indenter.width` → `width`), or the key itself.
fn short_name(study: &StudyDef, key: &str) -> String {
    study
        .short_names()
        .into_iter()
        .find(|(k, _)| k == key)
        .map_or(key.to_string(), |(_, s)| s)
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

/// `|e|` as the reports have always taken it: `0 − e` below zero, else `e` (a difference of −0
/// stays −0, NaN stays NaN).
fn abs(e: f64) -> f64 {
    if e < 0.0 { 0.0 - e } else { e }
}

/// The distinct values of a column as text, sorted by the column's own order (numbers as
/// numbers, text as text; a null first, as the empty text).
fn sorted_values(df: &DataFrame, key: &str) -> Result<Vec<String>> {
    let distinct = df.column(key)?.unique()?.sort(SortOptions::default())?;
    strings(&distinct.into_frame(), key)
}

/// The rows grouped by equal key: each group's rows in order, the groups in the order of their
/// first row.
fn group_rows<K: PartialEq>(rows: impl IntoIterator<Item = (K, usize)>) -> Vec<(K, Vec<usize>)> {
    let mut groups: Vec<(K, Vec<usize>)> = Vec::new();
    for (key, row) in rows {
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, group)) => group.push(row),
            None => groups.push((key, vec![row])),
        }
    }
    groups
}

/// The mean of the values that are not null (`None` if none is), summed in order.
fn mean(values: impl IntoIterator<Item = Option<f64>>) -> Option<f64> {
    let values: Vec<f64> = values.into_iter().flatten().collect();
    (!values.is_empty()).then(|| values.iter().fold(0.0, |sum, v| sum + v) / values.len() as f64)
}
