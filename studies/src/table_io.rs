//! Tables to and from files without polars' IO features (which bring its streaming engine and a
//! cloud/network stack): CSV as polars writes and reads it, and Parquet through the `parquet`
//! crate's column writer.
//!
//! The CSV is byte for byte what polars' `CsvWriter` writes: a header, `,` separators, floats in
//! the shortest round-trip form of `zmij` (the formatter polars uses), integers and `true`/`false`
//! as they are, nulls empty, and a text field quoted only when it holds a comma, a quote or a line
//! break. Reading infers each column's type as polars does: `true`/`false` (any case) is
//! boolean, `-?digits` is i64, a decimal or exponent number (or `inf`, `NaN`) is f64 (integers in
//! a float column too), anything else text; empty fields are nulls, and a column of nulls only is
//! text. Unlike polars it infers from every row, not the first 100.

use anyhow::{Context, Result, bail};
use parquet::basic::{IntType, LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int32Type, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use polars::prelude::{AnyValue, Column, DataFrame, DataType};
use std::fmt::Write as _;
use std::sync::Arc;

/// A float as polars' CSV writer prints it.
pub fn format_float(f: f64) -> String {
    zmij::Buffer::new().format(f).to_string()
}

fn push_text(out: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

fn push_value(out: &mut String, v: &AnyValue) {
    match v {
        AnyValue::Null => {}
        AnyValue::Float64(f) => out.push_str(&format_float(*f)),
        AnyValue::Float32(f) => out.push_str(&format_float(f64::from(*f))),
        AnyValue::Boolean(b) => out.push_str(if *b { "true" } else { "false" }),
        AnyValue::String(s) => push_text(out, s),
        AnyValue::StringOwned(s) => push_text(out, s),
        other => {
            let _ = write!(out, "{other}");
        }
    }
}

/// The table as CSV text with a header (what polars' `CsvWriter` writes).
pub fn csv(df: &DataFrame) -> Result<String> {
    let mut out = String::new();
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect();
    for (k, n) in names.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_text(&mut out, n);
    }
    out.push('\n');
    let cols = df.columns();
    for i in 0..df.height() {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            let v = c
                .get(i)
                .with_context(|| format!("row {i} of column `{}`", c.name()))?;
            push_value(&mut out, &v);
        }
        out.push('\n');
    }
    Ok(out)
}

/// Splits CSV text into records of fields (RFC 4180 quoting); `None` for an unquoted empty field.
fn records(text: &str) -> Result<Vec<Vec<Option<String>>>> {
    let mut rows = Vec::new();
    let mut row = Vec::new();
    let mut field = String::new();
    let (mut quoted, mut in_quotes, mut after_quote) = (false, false, false);
    let mut chars = text.chars().peekable();
    let end_field = |field: &mut String, quoted: &mut bool, row: &mut Vec<Option<String>>| {
        let f = std::mem::take(field);
        row.push(if f.is_empty() && !*quoted {
            None
        } else {
            Some(f)
        });
        *quoted = false;
    };
    while let Some(c) = chars.next() {
        if in_quotes {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    field.push('"');
                } else {
                    in_quotes = false;
                    after_quote = true;
                }
            } else {
                field.push(c);
            }
            continue;
        }
        match c {
            '"' if field.is_empty() && !after_quote => {
                in_quotes = true;
                quoted = true;
            }
            ',' => {
                end_field(&mut field, &mut quoted, &mut row);
                after_quote = false;
            }
            '\r' => {}
            '\n' => {
                end_field(&mut field, &mut quoted, &mut row);
                after_quote = false;
                rows.push(std::mem::take(&mut row));
            }
            _ => field.push(c),
        }
    }
    if in_quotes {
        bail!("a quoted field is not closed");
    }
    if !field.is_empty() || quoted || !row.is_empty() {
        end_field(&mut field, &mut quoted, &mut row);
        rows.push(row);
    }
    Ok(rows)
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Bool,
    Int,
    Float,
    Text,
}

fn kind(s: &str) -> Kind {
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    if s.eq_ignore_ascii_case("true") || s.eq_ignore_ascii_case("false") {
        return Kind::Bool;
    }
    let unsigned = s.strip_prefix('-').unwrap_or(s);
    if digits(unsigned) {
        return Kind::Int;
    }
    let t = s.strip_prefix(['-', '+']).unwrap_or(s);
    if t == "inf" || t == "NaN" {
        return Kind::Float;
    }
    let (mantissa, exponent) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], Some(&t[i + 1..])),
        None => (t, None),
    };
    let exponent_ok = exponent.is_none_or(|e| digits(e.strip_prefix(['-', '+']).unwrap_or(e)));
    let mantissa_ok = match mantissa.split_once('.') {
        // `\d*\.\d+`, or `\d+\.` without an exponent.
        Some((a, b)) => {
            (a.is_empty() || digits(a))
                && (digits(b) || (b.is_empty() && digits(a) && exponent.is_none()))
        }
        // `\d+[eE]...`
        None => digits(mantissa) && exponent.is_some(),
    };
    if mantissa_ok && exponent_ok {
        Kind::Float
    } else {
        Kind::Text
    }
}

/// Parses CSV text with a header into a table, inferring column types (see the module docs).
pub fn read_csv_text(text: &str) -> Result<DataFrame> {
    let mut rows = records(text)?.into_iter();
    let Some(header) = rows.next() else {
        return Ok(DataFrame::empty());
    };
    let names: Vec<String> = header.into_iter().map(Option::unwrap_or_default).collect();
    let rows: Vec<Vec<Option<String>>> = rows.collect();
    let mut cols = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let cells: Vec<Option<&str>> = rows
            .iter()
            .map(|r| r.get(k).and_then(|c| c.as_deref()))
            .collect();
        let kinds: Vec<Kind> = cells.iter().flatten().map(|s| kind(s)).collect();
        let column_kind = match (kinds.iter().min(), kinds.iter().max()) {
            (None, _) | (_, None) => Kind::Text,
            (Some(&lo), Some(&hi)) if lo == hi => lo,
            (Some(&Kind::Int), Some(&Kind::Float)) => Kind::Float,
            _ => Kind::Text,
        };
        let col = match column_kind {
            Kind::Bool => Column::new(
                name.into(),
                cells
                    .iter()
                    .map(|c| c.map(|s| s.eq_ignore_ascii_case("true")))
                    .collect::<Vec<_>>(),
            ),
            Kind::Int => Column::new(
                name.into(),
                cells
                    .iter()
                    .map(|c| c.and_then(|s| s.parse::<i64>().ok()))
                    .collect::<Vec<_>>(),
            ),
            Kind::Float => Column::new(
                name.into(),
                cells
                    .iter()
                    .map(|c| c.and_then(|s| s.parse::<f64>().ok()))
                    .collect::<Vec<_>>(),
            ),
            Kind::Text => Column::new(
                name.into(),
                cells
                    .iter()
                    .map(|c| c.map(str::to_string))
                    .collect::<Vec<_>>(),
            ),
        };
        cols.push(col);
    }
    DataFrame::new_infer_height(cols).context("building the table")
}

/// The table as a Parquet file (one row group, every column optional, uncompressed).
pub fn parquet(df: &DataFrame) -> Result<Vec<u8>> {
    let mut fields = Vec::new();
    for c in df.columns() {
        let name = c.name().as_str();
        let (physical, logical) = match c.dtype() {
            DataType::Float64 | DataType::Float32 => (Physical::DOUBLE, None),
            DataType::Boolean => (Physical::BOOLEAN, None),
            DataType::UInt32 => (
                Physical::INT32,
                Some(LogicalType::Integer(IntType {
                    bit_width: 32,
                    is_signed: false,
                })),
            ),
            DataType::Int32 => (Physical::INT32, None),
            DataType::UInt64 => (
                Physical::INT64,
                Some(LogicalType::Integer(IntType {
                    bit_width: 64,
                    is_signed: false,
                })),
            ),
            DataType::Int64 => (Physical::INT64, None),
            DataType::String => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
            other => bail!("column `{name}`: no Parquet type for {other}"),
        };
        let field = Type::primitive_type_builder(name, physical)
            .with_repetition(Repetition::OPTIONAL)
            .with_logical_type(logical)
            .build()
            .with_context(|| format!("Parquet type of column `{name}`"))?;
        fields.push(Arc::new(field));
    }
    let schema = Type::group_type_builder("schema")
        .with_fields(fields)
        .build()
        .context("Parquet schema")?;
    let props = Arc::new(WriterProperties::builder().build());
    let mut buf = Vec::new();
    let mut writer =
        SerializedFileWriter::new(&mut buf, Arc::new(schema), props).context("Parquet writer")?;
    let mut group = writer.next_row_group().context("Parquet row group")?;
    for c in df.columns() {
        let mut cw = group
            .next_column()?
            .with_context(|| format!("no Parquet column for `{}`", c.name()))?;
        let defs: Vec<i16> = (0..c.len())
            .map(|i| i16::from(!matches!(c.get(i), Ok(AnyValue::Null))))
            .collect();
        let s = c.as_materialized_series();
        match c.dtype() {
            DataType::Float64 | DataType::Float32 => {
                let s = s.cast(&DataType::Float64)?;
                let v: Vec<f64> = s.f64()?.iter().flatten().collect();
                cw.typed::<DoubleType>()
                    .write_batch(&v, Some(&defs), None)?;
            }
            DataType::Boolean => {
                let v: Vec<bool> = s.bool()?.iter().flatten().collect();
                cw.typed::<BoolType>().write_batch(&v, Some(&defs), None)?;
            }
            DataType::UInt32 | DataType::Int32 => {
                let v: Vec<i32> = match c.dtype() {
                    DataType::UInt32 => s.u32()?.iter().flatten().map(|x| x as i32).collect(),
                    _ => s.i32()?.iter().flatten().collect(),
                };
                cw.typed::<Int32Type>().write_batch(&v, Some(&defs), None)?;
            }
            DataType::UInt64 | DataType::Int64 => {
                let v: Vec<i64> = match c.dtype() {
                    DataType::UInt64 => s.u64()?.iter().flatten().map(|x| x as i64).collect(),
                    _ => s.i64()?.iter().flatten().collect(),
                };
                cw.typed::<Int64Type>().write_batch(&v, Some(&defs), None)?;
            }
            _ => {
                let v: Vec<ByteArray> = s
                    .str()?
                    .iter()
                    .flatten()
                    .map(|x| ByteArray::from(x.as_bytes().to_vec()))
                    .collect();
                cw.typed::<ByteArrayType>()
                    .write_batch(&v, Some(&defs), None)?;
            }
        }
        cw.close()?;
    }
    group.close()?;
    writer.close().context("finishing the Parquet file")?;
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_typed_as_polars_types_them() {
        for (s, k) in [
            ("1", Kind::Int),
            ("-12", Kind::Int),
            ("1.5", Kind::Float),
            (".5", Kind::Float),
            ("2.", Kind::Float),
            ("1e10", Kind::Float),
            ("1.432723664301496e-6", Kind::Float),
            ("inf", Kind::Float),
            ("-inf", Kind::Float),
            ("NaN", Kind::Float),
            ("True", Kind::Bool),
            ("none", Kind::Text),
            ("1.0-2", Kind::Text),
            ("e5", Kind::Text),
        ] {
            assert!(kind(s) == k, "{s}");
        }
    }

    #[test]
    fn quoted_fields_round_trip() {
        let df = read_csv_text("a,b,c\n\"x, y\",1,\n\"say \"\"hi\"\"\",2,2.5\n").unwrap();
        assert_eq!(df.height(), 2);
        assert_eq!(
            csv(&df).unwrap(),
            "a,b,c\n\"x, y\",1,\n\"say \"\"hi\"\"\",2,2.5\n"
        );
    }
}
