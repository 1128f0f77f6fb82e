//! The findings of a study (`findings = "..."` in its file) with their numbers rendered from the
//! results, so that a change of the physics cannot leave a stale number in the prose.
//!
//! A placeholder is `{EXPR}` or `{EXPR:FORMAT}`; `{{` and `}}` are literal braces.
//!
//! * `EXPR` is arithmetic (`+ - * /`, parentheses, numbers) over
//!   - `COLUMN[SELECTOR]`: one row's value of a column of the results table
//!     ([`crate::results::table`]; an axis may be named by its short name, `density` for
//!     `mesh.density`), e.g. `p_peak_mpa[density=8]`. The selector is `KEY=VALUE` pairs
//!     separated by commas, where `KEY` is an axis (short name or dotted path) or a column and
//!     `VALUE` may list alternatives with `|` (`density=4|8`); values compare as numbers when both
//!     are numbers (`8` matches `8.0`), else as text. Without a selector the table must have one
//!     row. It is an error unless exactly one row matches.
//!   - `min(...)`, `max(...)`, `mean(...)`, `sum(...)`, `count(...)` of `COLUMN[SELECTOR]` over
//!     every matching row (nulls left out), e.g. `max(bonds_broken[density=4|8|16])`,
//!     `count(id[status=diverged])`; `min(EXPR, EXPR, ...)` and `max(...)` of several
//!     expressions; `abs(EXPR)`, `exp(EXPR)`, `ln(EXPR)`.
//!   - named values that the report's figure sections export, e.g. `convergence.order`,
//!     `pressure_area.exponent`, `calibration.best`, `calibration.b[width=0.6]` (see each module of
//!     [`crate::figures`]).
//! * `FORMAT` is `.N` (N decimals), `+.N` (always signed), `.Ne` (scientific) or nothing (an
//!   integer if the value is one, else the shortest form). Negative numbers are written with a
//!   minus sign (−), as the prose does, and with `-` inside a code span.
//!
//! An unknown column, value or name, a selector that matches no row or several, or bad syntax is
//! a [`FindingsError`] naming the study and the placeholder.

use crate::figures::{self, Context, Section};
use crate::results::{f64s, strings};
pub use crate::study::FindingsError;
use crate::study::{StudyDef, StudyError};
use polars::prelude::DataFrame;

/// The named values of every figure section of `study` over the results table `df` (sections are
/// rendered without histories or frames, which no named value needs).
pub fn values(study: &StudyDef, df: &DataFrame) -> anyhow::Result<Vec<(String, f64)>> {
    let histories = DataFrame::empty();
    let cx = Context {
        study,
        df,
        histories: &histories,
        results: &[],
    };
    let mut values = Vec::new();
    for fig in &study.report.figures {
        let Section { values: v, .. } = figures::section(fig, &cx)?;
        values.extend(v);
    }
    Ok(values)
}

/// The study's findings with every placeholder rendered from `df` and the figures' `values`.
pub fn render(
    study: &StudyDef,
    df: &DataFrame,
    values: &[(String, f64)],
) -> Result<String, FindingsError> {
    substitute(study, df, values, false)
}

/// Checks the findings' placeholders before any case runs: their syntax, formats, functions,
/// columns and selector keys, and that a named value belongs to a figure of the study. Whether a
/// selector matches exactly one case, and the value itself, are known only from the results.
pub fn check(study: &StudyDef) -> Result<(), FindingsError> {
    let schema = crate::results::table(study, &[]).map_err(|e| FindingsError {
        study: study.name.clone(),
        placeholder: String::new(),
        message: format!("{e:#}"),
    })?;
    substitute(study, &schema, &[], true).map(drop)
}

/// `study` (as [`StudyDef::parse`] or [`StudyDef::load`] read it) once its findings pass
/// [`check`]; a bad placeholder is [`StudyError::Findings`], naming the file, the study and the
/// placeholder. Every command that reads a study file calls this before anything runs.
pub fn checked(study: StudyDef) -> Result<StudyDef, StudyError> {
    match check(&study) {
        Ok(()) => Ok(study),
        Err(source) => Err(StudyError::Findings {
            file: study.origin.clone(),
            source,
        }),
    }
}

/// [`render`], or with `dry` only [`check`] (every reference evaluates to 1).
fn substitute(
    study: &StudyDef,
    df: &DataFrame,
    values: &[(String, f64)],
    dry: bool,
) -> Result<String, FindingsError> {
    let text = &study.findings;
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    let error = |placeholder: &str, message: String| FindingsError {
        study: study.name.clone(),
        placeholder: placeholder.to_string(),
        message,
    };
    while let Some(i) = rest.find(['{', '}']) {
        out.push_str(&rest[..i]);
        let tail = &rest[i..];
        if tail.starts_with("{{") || tail.starts_with("}}") {
            out.push_str(&tail[..1]);
            rest = &tail[2..];
            continue;
        }
        if tail.starts_with('}') {
            return Err(error(
                "}",
                "a `}` without its `{` (write `}}` for a brace)".into(),
            ));
        }
        let Some(end) = tail.find('}') else {
            return Err(error(tail, "no closing `}`".into()));
        };
        let inner = &tail[1..end];
        let (expr, format) = split_format(inner);
        let eval = Eval {
            study,
            df,
            values,
            dry,
        };
        let mut v = eval
            .expression(expr)
            .map(|v| if dry { 1.0 } else { v })
            .map_err(|m| error(inner, m))
            .and_then(|v| format_value(v, format).map_err(|m| error(inner, m)))?;
        // Inside a code span (`p ∝ A^-0.39`) the minus is ASCII, as code is written.
        if out.matches('`').count() % 2 == 1 {
            v = v.replace('−', "-");
        }
        out.push_str(&v);
        rest = &tail[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The placeholders of a findings text (without braces), in order; `{{`/`}}` are skipped.
pub fn placeholders(text: &str) -> Vec<&str> {
    let mut found = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(['{', '}']) {
        let tail = &rest[i..];
        if tail.starts_with("{{") || tail.starts_with("}}") {
            rest = &tail[2..];
        } else if let (true, Some(end)) = (tail.starts_with('{'), tail.find('}')) {
            found.push(&tail[1..end]);
            rest = &tail[end + 1..];
        } else {
            rest = &tail[1..];
        }
    }
    found
}

/// `EXPR:FORMAT` split at the last `:` outside brackets.
fn split_format(inner: &str) -> (&str, &str) {
    let mut depth = 0i32;
    let mut at = None;
    for (i, c) in inner.char_indices() {
        match c {
            '[' | '(' => depth += 1,
            ']' | ')' => depth -= 1,
            ':' if depth == 0 => at = Some(i),
            _ => {}
        }
    }
    match at {
        Some(i) => (inner[..i].trim(), inner[i + 1..].trim()),
        None => (inner.trim(), ""),
    }
}

fn format_value(v: f64, format: &str) -> Result<String, String> {
    if !v.is_finite() {
        return Err(format!("the value is {v}"));
    }
    let (sign, spec) = match format.strip_prefix('+') {
        Some(s) => (true, s),
        None => (false, format),
    };
    let text = if spec.is_empty() {
        if v.fract() == 0.0 && v.abs() < 1e15 {
            format!("{v:.0}")
        } else {
            format!("{v}")
        }
    } else {
        let digits = spec
            .strip_prefix('.')
            .ok_or_else(|| format!("format `{format}`: expected `.N`, `+.N` or `.Ne`"))?;
        let (digits, sci) = match digits.strip_suffix('e') {
            Some(d) => (d, true),
            None => (digits, false),
        };
        let d: usize = digits
            .parse()
            .map_err(|_| format!("format `{format}`: expected `.N`, `+.N` or `.Ne`"))?;
        if sci {
            format!("{v:.d$e}")
        } else {
            format!("{v:.d$}")
        }
    };
    // A value that rounds to zero is written without a sign.
    let zero = text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    let text = match text.strip_prefix('-') {
        Some(t) if zero => t.to_string(),
        Some(t) => format!("−{t}"),
        None if sign && !zero => format!("+{text}"),
        None => text,
    };
    Ok(text)
}

/// Evaluates placeholder expressions over the results table and the named values.
struct Eval<'a> {
    study: &'a StudyDef,
    df: &'a DataFrame,
    values: &'a [(String, f64)],
    /// Check only: `df` has the columns and no rows, and `values` is empty.
    dry: bool,
}

/// A cursor over an expression's text.
struct Cursor<'s> {
    s: &'s str,
    at: usize,
}

impl<'s> Cursor<'s> {
    fn skip_space(&mut self) {
        while self.s[self.at..].starts_with(' ') {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_space();
        self.s[self.at..].chars().next()
    }

    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(c) {
            self.at += c.len_utf8();
            true
        } else {
            false
        }
    }

    fn expect(&mut self, c: char) -> Result<(), String> {
        if self.eat(c) {
            Ok(())
        } else {
            Err(format!(
                "expected `{c}` at `{}`",
                &self.s[self.at.min(self.s.len())..]
            ))
        }
    }

    /// `[A-Za-z0-9_.]+`, then an optional `[...]` selector.
    fn reference(&mut self) -> (&'s str, Option<&'s str>) {
        self.skip_space();
        let start = self.at;
        while let Some(c) = self.s[self.at..].chars().next() {
            if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
                self.at += 1;
            } else {
                break;
            }
        }
        let name = &self.s[start..self.at];
        if self.s[self.at..].starts_with('[')
            && let Some(len) = self.s[self.at..].find(']')
        {
            let sel = &self.s[self.at + 1..self.at + len];
            self.at += len + 1;
            return (name, Some(sel));
        }
        (name, None)
    }
}

impl Eval<'_> {
    fn expression(&self, text: &str) -> Result<f64, String> {
        let mut c = Cursor { s: text, at: 0 };
        let v = self.sum(&mut c)?;
        c.skip_space();
        if c.at < text.len() {
            return Err(format!("unexpected `{}`", &text[c.at..]));
        }
        Ok(v)
    }

    fn sum(&self, c: &mut Cursor) -> Result<f64, String> {
        let mut v = self.product(c)?;
        loop {
            if c.eat('+') {
                v += self.product(c)?;
            } else if c.eat('-') {
                v -= self.product(c)?;
            } else {
                return Ok(v);
            }
        }
    }

    fn product(&self, c: &mut Cursor) -> Result<f64, String> {
        let mut v = self.factor(c)?;
        loop {
            if c.eat('*') {
                v *= self.factor(c)?;
            } else if c.eat('/') {
                v /= self.factor(c)?;
            } else {
                return Ok(v);
            }
        }
    }

    fn factor(&self, c: &mut Cursor) -> Result<f64, String> {
        if c.eat('-') {
            return Ok(-self.factor(c)?);
        }
        if c.eat('(') {
            let v = self.sum(c)?;
            c.expect(')')?;
            return Ok(v);
        }
        match c.peek() {
            Some(d) if d.is_ascii_digit() => {
                let start = c.at;
                let bytes = c.s.as_bytes();
                while c.at < bytes.len()
                    && (bytes[c.at].is_ascii_digit()
                        || bytes[c.at] == b'.'
                        || bytes[c.at] == b'e'
                        || (bytes[c.at] == b'-' && c.at > start && bytes[c.at - 1] == b'e'))
                {
                    c.at += 1;
                }
                let t = &c.s[start..c.at];
                t.parse().map_err(|_| format!("bad number `{t}`"))
            }
            Some(_) => {
                let (name, selector) = c.reference();
                if name.is_empty() {
                    return Err(format!("unexpected `{}`", &c.s[c.at..]));
                }
                if selector.is_none() && c.eat('(') {
                    let v = self.call(name, c)?;
                    c.expect(')')?;
                    return Ok(v);
                }
                self.value(name, selector)
            }
            None => Err("expected a value".into()),
        }
    }

    /// `abs(x)`, `exp(x)`, `ln(x)`; `min`/`max` of several expressions; an aggregate of a column
    /// over rows (one bare `COLUMN[SELECTOR]` argument).
    fn call(&self, name: &str, c: &mut Cursor) -> Result<f64, String> {
        let start = c.at;
        let (column, selector) = c.reference();
        if !column.is_empty() && c.peek() == Some(')') && !matches!(name, "abs" | "exp" | "ln") {
            return self.aggregate(name, column, selector);
        }
        c.at = start;
        let mut args = vec![self.sum(c)?];
        while c.eat(',') {
            args.push(self.sum(c)?);
        }
        match (name, args.as_slice()) {
            ("abs", [x]) => Ok(x.abs()),
            ("exp", [x]) => Ok(x.exp()),
            ("ln", [x]) => Ok(x.ln()),
            ("min", [_, ..]) => Ok(args.iter().copied().fold(f64::INFINITY, f64::min)),
            ("max", [_, ..]) => Ok(args.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
            _ => Err(format!(
                "unknown function `{name}` with {} arguments: expected abs, exp, ln (one), min, \
                 max (several expressions, or one column), or mean, sum, count (one column)",
                args.len()
            )),
        }
    }

    /// A named value, or one row's value of a column.
    fn value(&self, name: &str, selector: Option<&str>) -> Result<f64, String> {
        let full = match selector {
            Some(s) => format!("{name}[{}]", s.replace(' ', "")),
            None => name.to_string(),
        };
        if let Some((_, v)) = self.values.iter().find(|(n, _)| *n == full) {
            return Ok(*v);
        }
        if self.column(name).is_none() && name.contains('.') {
            let prefix = name.split('.').next().unwrap_or(name);
            let exported = self
                .study
                .report
                .figures
                .iter()
                .any(|f| f.kind().replace('-', "_") == prefix);
            if self.dry && exported {
                return Ok(1.0);
            }
            let known: Vec<&str> = self
                .values
                .iter()
                .filter(|(n, _)| n.starts_with(prefix))
                .map(|(n, _)| n.as_str())
                .collect();
            return Err(format!(
                "no value `{full}`{}",
                if known.is_empty() {
                    format!(" (the study has no `{prefix}` figure, or it exports no such value)")
                } else {
                    format!("; this study's `{prefix}` values are {}", known.join(", "))
                }
            ));
        }
        let rows = self.rows(name, selector)?;
        match rows.as_slice() {
            _ if self.dry => Ok(1.0),
            [v] => Ok(*v),
            [] => Err(format!("`{full}` matches no case with a value")),
            _ => Err(format!(
                "`{full}` matches {} cases; select one (or use min, max, mean)",
                rows.len()
            )),
        }
    }

    fn aggregate(&self, func: &str, column: &str, selector: Option<&str>) -> Result<f64, String> {
        if func == "count" {
            // Rows with a value, of any type (`count(id[status=diverged])`).
            let col = self
                .column(column)
                .ok_or_else(|| format!("no column or axis `{column}` in the results"))?;
            let text = strings(self.df, &col).map_err(|e| format!("{e:#}"))?;
            let keep = self.selection(selector)?;
            return Ok(text
                .iter()
                .zip(keep)
                .filter(|(t, k)| *k && !t.is_empty())
                .count() as f64);
        }
        let rows = self.rows(column, selector)?;
        let finite = rows.iter().copied().filter(|v| v.is_finite());
        let n = rows.len() as f64;
        let v = match func {
            "sum" => finite.sum(),
            "mean" => finite.sum::<f64>() / n,
            "min" => finite.fold(f64::INFINITY, f64::min),
            "max" => finite.fold(f64::NEG_INFINITY, f64::max),
            _ => {
                return Err(format!(
                    "unknown function `{func}`: expected abs, min, max, mean, sum or count"
                ));
            }
        };
        if rows.is_empty() && !self.dry {
            return Err(format!("`{func}({column}[…])` matches no case"));
        }
        Ok(v)
    }

    /// The column for a name: a column of the table, or an axis by its short name.
    fn column(&self, name: &str) -> Option<String> {
        if self.df.column(name).is_ok() {
            return Some(name.to_string());
        }
        self.study
            .short_names()
            .into_iter()
            .find(|(_, s)| s == name)
            .map(|(k, _)| k)
    }

    /// The values of `name` in the rows `selector` picks (nulls left out).
    fn rows(&self, name: &str, selector: Option<&str>) -> Result<Vec<f64>, String> {
        let column = self
            .column(name)
            .ok_or_else(|| format!("no column or axis `{name}` in the results"))?;
        let values = f64s(self.df, &column).map_err(|e| format!("{e:#}"))?;
        let keep = self.selection(selector)?;
        Ok(values
            .into_iter()
            .zip(keep)
            .filter(|(v, k)| *k && !v.is_nan())
            .map(|(v, _)| v)
            .collect())
    }

    /// The rows `selector` picks.
    fn selection(&self, selector: Option<&str>) -> Result<Vec<bool>, String> {
        let mut keep = vec![true; self.df.height()];
        for pair in selector
            .unwrap_or("")
            .split(',')
            .filter(|p| !p.trim().is_empty())
        {
            let (key, wanted) = pair
                .split_once('=')
                .ok_or_else(|| format!("selector `{pair}`: expected KEY=VALUE"))?;
            let key = key.trim();
            let col = self
                .column(key)
                .ok_or_else(|| format!("selector `{pair}`: no column or axis `{key}`"))?;
            let have = strings(self.df, &col).map_err(|e| format!("{e:#}"))?;
            let wanted: Vec<&str> = wanted.split('|').map(str::trim).collect();
            for (k, h) in have.iter().enumerate() {
                keep[k] &= wanted.iter().any(|w| same(h, w));
            }
        }
        Ok(keep)
    }
}

/// Cell text `have` is the selector's `wanted`: equal numbers, or equal text.
fn same(have: &str, wanted: &str) -> bool {
    match (have.parse::<f64>(), wanted.parse::<f64>()) {
        (Ok(a), Ok(b)) => a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
        _ => have == wanted,
    }
}

#[cfg(test)]
mod tests {
    use super::format_value;

    #[test]
    fn formats_with_the_prose_minus_sign() {
        assert_eq!(format_value(-2.24, ".1").as_deref(), Ok("−2.2"));
        assert_eq!(format_value(1.44, "+.1").as_deref(), Ok("+1.4"));
        assert_eq!(format_value(-0.01, "+.1").as_deref(), Ok("0.0"));
        assert_eq!(format_value(3.5e6, ".1e").as_deref(), Ok("3.5e6"));
        assert_eq!(format_value(35.0, "").as_deref(), Ok("35"));
        assert!(format_value(1.0, "x").is_err());
        assert!(format_value(f64::NAN, ".1").is_err());
    }
}
