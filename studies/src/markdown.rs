//! Markdown tables at fixed precision: what every report table is rendered with, so that a
//! snapshot of `summary.md` changes exactly when a result changes at that precision.

use crate::results::{f64s, strings};
use anyhow::Result;
use polars::prelude::DataFrame;
use std::fmt::Write as _;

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
