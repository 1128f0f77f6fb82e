//! Aggregation with polars: one results table over all cases (parameters + summary columns), and
//! the case histories as one long table, read back from each case's `history.csv`.
//!
//! Units are in the column names: `_m`, `_s`, `_mpa`. Timing columns ([`TIMING_COLUMNS`]) are the
//! only ones that differ between two runs of the same study.

use crate::runner::CaseResult;
use crate::status::CaseStatus;
use crate::study::{StudyDef, id_value};
use anyhow::{Context, Result};
use polars::prelude::{
    Column, CsvReadOptions, CsvWriter, DataFrame, DataType, ParquetReader, ParquetWriter,
    SerReader, SerWriter,
};
use std::path::Path;
use toml::Value;

/// Columns that hold wall-clock measurements (they vary from run to run).
pub const TIMING_COLUMNS: [&str; 2] = ["wall_s", "element_steps_per_s"];

/// The results table: one row per case in expansion order.
///
/// Columns: `case` (index), `id`, `hash`; one column per axis named by its dotted path (f64 for
/// numbers, bool, or the value's TOML text); the derived `width_m`, `area_m2` (B × 1 m), `h_m`
/// (fine element size b/density), `end_time_s`; then the summary: `status` (the text of
/// [`CaseStatus`]; [`statuses`] reads it back typed), `reason`, `p_peak_mpa`, `t_peak_s`,
/// `penetration_peak_m`, `peak_at_end` (the peak lies in the last output interval: the pressure
/// was still rising when the run ended), `p_end_mpa`, `steps`, `dt_s`, `elements`,
/// `elements_end`, `bonds`, `bonds_broken`, `fragments`, `fragmented_area_m2` (every element
/// outside the largest fragment), `splits`, `plastic_share` (plastic
/// dissipation over the indenter's work, at the end), `balance_error`, `element_steps`,
/// `wall_s`, `element_steps_per_s`.
pub fn table(study: &StudyDef, results: &[CaseResult]) -> Result<DataFrame> {
    let mut cols: Vec<Column> = Vec::new();
    cols.push(Column::new(
        "case".into(),
        results
            .iter()
            .map(|r| r.spec.index as u32)
            .collect::<Vec<_>>(),
    ));
    cols.push(Column::new(
        "id".into(),
        results
            .iter()
            .map(|r| r.spec.id.clone())
            .collect::<Vec<_>>(),
    ));
    cols.push(Column::new(
        "hash".into(),
        results
            .iter()
            .map(|r| r.spec.hash.clone())
            .collect::<Vec<_>>(),
    ));
    for axis in study.axes() {
        let values: Vec<&Value> = results
            .iter()
            .map(|r| {
                r.spec
                    .params
                    .iter()
                    .find(|(k, _)| *k == axis.key)
                    .map(|(_, v)| v)
            })
            .collect::<Option<_>>()
            .context("a case without a value for an axis")?;
        cols.push(axis_column(&axis.key, &values));
    }
    let f = |name: &str, v: Vec<f64>| Column::new(name.into(), v);
    let scenes: Vec<&solver::Scene> = results.iter().map(|r| &r.spec.scene).collect();
    cols.push(f(
        "width_m",
        scenes.iter().map(|s| s.indenter.width).collect(),
    ));
    cols.push(f(
        "area_m2",
        scenes.iter().map(|s| s.indenter.width).collect(),
    ));
    cols.push(f(
        "h_m",
        scenes.iter().map(|s| s.quadtree().fine_size()).collect(),
    ));
    cols.push(f(
        "end_time_s",
        scenes.iter().map(|s| s.run.end_time).collect(),
    ));
    cols.push(Column::new(
        "status".into(),
        results
            .iter()
            .map(|r| r.status.as_str())
            .collect::<Vec<_>>(),
    ));
    cols.push(Column::new(
        "reason".into(),
        results
            .iter()
            .map(|r| match &r.summary {
                Some(s) => s.reason.clone(),
                None => r.error.clone(),
            })
            .collect::<Vec<_>>(),
    ));
    let opt = |name: &str, get: &dyn Fn(&crate::case_dir::Summary) -> f64| {
        Column::new(
            name.into(),
            results
                .iter()
                .map(|r| r.summary.as_ref().map(get))
                .collect::<Vec<Option<f64>>>(),
        )
    };
    let int = |name: &str, get: &dyn Fn(&crate::case_dir::Summary) -> u64| {
        Column::new(
            name.into(),
            results
                .iter()
                .map(|r| r.summary.as_ref().map(get))
                .collect::<Vec<Option<u64>>>(),
        )
    };
    cols.push(opt("p_peak_mpa", &|s| s.peak.pressure / 1e6));
    cols.push(opt("t_peak_s", &|s| s.peak.time));
    cols.push(opt("penetration_peak_m", &|s| s.peak.penetration));
    cols.push(Column::new(
        "peak_at_end".into(),
        results
            .iter()
            .map(|r| {
                r.summary.as_ref().map(|s| {
                    let window = r.spec.scene.run.output_interval.min(0.1 * s.last.time);
                    s.last.time > 0.0 && s.peak.time >= s.last.time - window
                })
            })
            .collect::<Vec<Option<bool>>>(),
    ));
    cols.push(opt("p_end_mpa", &|s| s.last.pressure / 1e6));
    cols.push(int("steps", &|s| s.counters.steps));
    cols.push(opt("dt_s", &|s| s.counters.dt));
    cols.push(int("elements", &|s| s.counters.elements_start as u64));
    cols.push(int("elements_end", &|s| s.counters.elements_end as u64));
    cols.push(int("bonds", &|s| s.counters.bonds as u64));
    cols.push(int("bonds_broken", &|s| s.last.bonds_broken));
    cols.push(int("fragments", &|s| s.last.fragments));
    cols.push(opt("fragmented_area_m2", &|s| s.last.fragmented_area));
    cols.push(int("splits", &|s| s.last.splits));
    // What share of the indenter's work the plastic flow has dissipated by the end.
    cols.push(opt("plastic_share", &|s| {
        s.last.plastic / s.last.external_work.max(f64::MIN_POSITIVE)
    }));
    cols.push(opt("balance_error", &|s| s.last.balance_error));
    cols.push(opt("element_steps", &|s| {
        s.counters.steps as f64 * s.counters.elements_start as f64
    }));
    cols.push(opt("wall_s", &|s| s.counters.wall_seconds));
    cols.push(opt("element_steps_per_s", &|s| {
        s.counters.element_steps_per_second
    }));
    DataFrame::new_infer_height(cols).context("building the results table")
}

/// An axis as a column: f64 if every value is a number, bool if every value is a boolean, else
/// text (strings as they are, tables as their TOML).
fn axis_column(key: &str, values: &[&Value]) -> Column {
    if values
        .iter()
        .all(|v| matches!(v, Value::Float(_) | Value::Integer(_)))
    {
        let v: Vec<f64> = values
            .iter()
            .map(|v| match v {
                Value::Float(f) => *f,
                Value::Integer(i) => *i as f64,
                _ => f64::NAN,
            })
            .collect();
        Column::new(key.into(), v)
    } else if values.iter().all(|v| matches!(v, Value::Boolean(_))) {
        let v: Vec<bool> = values.iter().map(|v| v.as_bool() == Some(true)).collect();
        Column::new(key.into(), v)
    } else {
        let v: Vec<String> = values.iter().map(|v| id_value(v)).collect();
        Column::new(key.into(), v)
    }
}

/// The histories of all cases as one long table: every `history.csv` column (`time`,
/// `pressure`, ...), then `id`. Cases without a history are left out.
pub fn histories(results: &[CaseResult]) -> Result<DataFrame> {
    let mut all: Option<DataFrame> = None;
    for r in results {
        if let Some(mut df) = r.dir.read_history()? {
            let id = vec![r.spec.id.as_str(); df.height()];
            df.with_column(Column::new("id".into(), id))?;
            match &mut all {
                None => all = Some(df),
                Some(all) => {
                    all.vstack_mut_owned(df)
                        .context("concatenating the case histories")?;
                }
            }
        }
    }
    Ok(match all {
        Some(mut df) => {
            df.rechunk_mut();
            df
        }
        None => DataFrame::empty(),
    })
}

/// Reads a CSV file with a header.
pub fn read_csv(path: &Path) -> Result<DataFrame> {
    CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(path.into()))
        .and_then(|r| r.finish())
        .with_context(|| format!("reading {}", path.display()))
}

/// Writes the table as `results.parquet` and `results.csv` in `dir` (atomically).
pub fn write(df: &DataFrame, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let (parquet, csv) = encode(df)?;
    crate::case_dir::write_atomic(&dir.join("results.parquet"), &parquet)?;
    crate::case_dir::write_atomic(&dir.join("results.csv"), &csv)?;
    Ok(())
}

/// The bytes of `results.parquet` and `results.csv` for the table, as [`write`] writes them.
pub fn encode(df: &DataFrame) -> Result<(Vec<u8>, Vec<u8>)> {
    let mut df = df.clone();
    let mut parquet = Vec::new();
    ParquetWriter::new(&mut parquet)
        .finish(&mut df)
        .context("encoding results.parquet")?;
    let mut csv = Vec::new();
    CsvWriter::new(&mut csv)
        .include_header(true)
        .finish(&mut df)
        .context("encoding results.csv")?;
    Ok((parquet, csv))
}

/// Reads a `results.parquet` (exact: every value as it was written).
pub fn read_parquet(path: &Path) -> Result<DataFrame> {
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    ParquetReader::new(file)
        .finish()
        .with_context(|| format!("reading {}", path.display()))
}

/// The two tables hold the same results: the same columns in the same order with the same types,
/// and in every column but the [`TIMING_COLUMNS`] the same values exactly (floats bit for bit,
/// the same text, nulls in the same rows).
pub fn same_results(old: &DataFrame, new: &DataFrame) -> bool {
    old.height() == new.height()
        && old.width() == new.width()
        && old.columns().iter().zip(new.columns()).all(|(a, b)| {
            a.name() == b.name()
                && a.dtype() == b.dtype()
                && (TIMING_COLUMNS.contains(&a.name().as_str()) || same_values(a, b))
        })
}

/// Equal values, floats compared by their bits (so NaN equals NaN and −0 differs from 0).
fn same_values(a: &Column, b: &Column) -> bool {
    if a.dtype() == &DataType::Float64 {
        return match (a.f64(), b.f64()) {
            (Ok(x), Ok(y)) => x
                .iter()
                .map(|v| v.map(f64::to_bits))
                .eq(y.iter().map(|v| v.map(f64::to_bits))),
            _ => false,
        };
    }
    match (a.cast(&DataType::String), b.cast(&DataType::String)) {
        (Ok(x), Ok(y)) => match (x.str(), y.str()) {
            (Ok(x), Ok(y)) => x.iter().eq(y.iter()),
            _ => false,
        },
        _ => false,
    }
}

/// `new` with the [`TIMING_COLUMNS`] of `old` (tables of the same shape, see [`same_results`]).
pub fn with_timings_of(new: &DataFrame, old: &DataFrame) -> Result<DataFrame> {
    let mut df = new.clone();
    for name in TIMING_COLUMNS {
        df.with_column(old.column(name)?.clone())
            .with_context(|| format!("taking the old `{name}`"))?;
    }
    Ok(df)
}

/// The table without its timing columns (what must not change between runs).
pub fn without_timings(df: &DataFrame) -> DataFrame {
    df.drop_many(TIMING_COLUMNS)
}

/// Column `name` as f64 values (nulls as NaN).
pub fn f64s(df: &DataFrame, name: &str) -> Result<Vec<f64>> {
    Ok(opt_f64s(df, name)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

/// Column `name` as f64 values, `None` for nulls (the cases without a value, which [`f64s`]
/// reads as NaN).
pub fn opt_f64s(df: &DataFrame, name: &str) -> Result<Vec<Option<f64>>> {
    let c = df
        .column(name)
        .with_context(|| format!("no column `{name}`"))?
        .cast(&DataType::Float64)
        .with_context(|| format!("column `{name}` is not numeric"))?;
    Ok(c.f64()?.iter().collect())
}

/// Column `name` as strings (any type, formatted; nulls empty).
pub fn strings(df: &DataFrame, name: &str) -> Result<Vec<String>> {
    let c = df
        .column(name)
        .with_context(|| format!("no column `{name}`"))?
        .cast(&DataType::String)
        .with_context(|| format!("column `{name}` as text"))?;
    Ok(c.str()?
        .iter()
        .map(|v| v.unwrap_or("").to_string())
        .collect())
}

/// The `status` column as typed statuses (the one place its text is parsed).
pub fn statuses(df: &DataFrame) -> Result<Vec<CaseStatus>> {
    strings(df, "status")?
        .iter()
        .map(|s| CaseStatus::parse(s).with_context(|| format!("unknown status `{s}`")))
        .collect()
}
