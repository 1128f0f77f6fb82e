//! The report's figures, one module per figure kind. Each module owns everything about its kind:
//! the check of its study-file entry (which axes it names), its `summary.md` section (tables at
//! fixed precision), its SVG (plotters, errors returned, never unwrapped) and the named values it
//! exports to the findings (`{convergence.order:.2}`, see [`crate::findings`]).
//!
//! [`Figure`] is the study file's `[report] figures` entry; [`check`] and [`section`] are the one
//! place that dispatches on it. Plotting helpers shared by several figures live in [`plot`].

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

use crate::results::strings;
use crate::runner::CaseResult;
use crate::study::StudyDef;
use anyhow::Result;
use polars::prelude::{DataFrame, SortOptions};
use serde::{Deserialize, Serialize};

/// A figure of the report (one module each).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Figure {
    /// Pressure–time curves of every case (the paper's Fig. 9).
    PressureTime,
    /// Peak pressure against contact area, log–log, with the paper's points and field curves.
    PressureArea,
    /// Mesh convergence: the peak pressure against the fine element size h with the observed order.
    Convergence,
    /// Error against wall time and element-steps, with the Pareto front.
    SpeedAccuracy,
    /// Status of every case over two axes.
    Stability {
        /// Axis along x.
        x: String,
        /// Axis along y.
        y: String,
    },
    /// The peak pressure against one axis, one line per value of another.
    Trend {
        /// Axis along x.
        x: String,
        /// Axis giving one line per value (optional).
        series: Option<String>,
    },
    /// Element maps of each case's last frame: fragments and von Mises stress; with `case`,
    /// every frame of that one case in time order (`frames_<case>.svg`).
    Frames {
        /// The id of the case whose frames are shown in sequence (optional).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        case: Option<String>,
    },
    /// Calibration against the paper's three peaks over one parameter axis: each width's peak
    /// against the parameter, a log-linear fit per width, the parameter that minimises the
    /// squared log errors of all three together, and the sensitivity `d ln p / dx`.
    Calibration {
        /// The calibrated parameter (an axis of the study).
        x: String,
    },
    /// Limit loads: pressure over Prandtl's `c N_c` against penetration, and the plateau
    /// against the fine element size per series, with the observed order.
    LimitLoad,
}

impl Figure {
    /// The kind as written in study files.
    pub fn kind(&self) -> &'static str {
        match self {
            Figure::PressureTime => "pressure-time",
            Figure::PressureArea => "pressure-area",
            Figure::Convergence => "convergence",
            Figure::SpeedAccuracy => "speed-accuracy",
            Figure::Stability { .. } => "stability",
            Figure::Trend { .. } => "trend",
            Figure::Frames { .. } => "frames",
            Figure::Calibration { .. } => "calibration",
            Figure::LimitLoad => "limit-load",
        }
    }
}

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

/// Checks a figure entry against its study (the axes it names exist); the message says what is
/// wrong.
pub fn check(figure: &Figure, study: &StudyDef) -> Result<(), String> {
    match figure {
        Figure::Stability { x, y } => stability::check(study, x, y),
        Figure::Trend { x, series } => trend::check(study, x, series.as_deref()),
        Figure::Calibration { x } => calibration::check(study, x),
        Figure::PressureTime
        | Figure::PressureArea
        | Figure::Convergence
        | Figure::SpeedAccuracy
        | Figure::Frames { case: None }
        | Figure::LimitLoad => Ok(()),
        Figure::Frames { case: Some(id) } if id.is_empty() => {
            Err("`case` names no case (an empty id)".into())
        }
        Figure::Frames { case: Some(_) } => Ok(()),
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

/// `Err` naming `key` unless it is an axis of `study`.
fn require_axis(study: &StudyDef, key: &str) -> Result<(), String> {
    match study.axis(key) {
        Some(_) => Ok(()),
        None => Err(format!("`{key}` is not an axis of the study")),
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
