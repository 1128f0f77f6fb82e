//! Plotting helpers shared by the figures: sizes and fonts, the legend, the log–log mesh, ranges,
//! tick labels, colours. plotters without default features estimates text widths, so every label
//! area has an explicit size.

use plotters::prelude::*;

/// Figure size in px.
pub const SIZE: (u32, u32) = (900, 560);
/// Font of titles.
pub const TITLE: (&str, u32) = ("sans-serif", 20);
/// Font of axis descriptions and labels.
pub const LABEL: (&str, u32) = ("sans-serif", 15);

/// Draws the series legend of `chart` at `position`, in the style every figure shares.
pub fn legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> anyhow::Result<()>
where
    DB: DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(LABEL)
        .draw()
        .map_err(err)
}

/// Draws the grid, axis descriptions and 1-2-5 tick labels of a log–log chart, in the style every
/// figure shares.
pub fn log_log_mesh<'a, DB>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>,
    x_desc: &str,
    y_desc: &str,
) -> anyhow::Result<()>
where
    DB: DrawingBackend + 'a,
{
    chart
        .configure_mesh()
        .light_line_style(light_grid())
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(LABEL)
        .axis_desc_style(LABEL)
        .x_labels(LOG_LABELS)
        .y_labels(LOG_LABELS)
        .x_label_formatter(&|v| log_tick(*v))
        .y_label_formatter(&|v| log_tick(*v))
        .draw()
        .map_err(err)
}

/// An sRGB `0xRRGGBB` as a plotters colour.
pub fn rgb(c: u32) -> RGBColor {
    RGBColor((c >> 16) as u8, (c >> 8) as u8, c as u8)
}

/// The `i`-th series colour (the fragment palette, cycled).
pub fn series_colour(i: usize) -> RGBColor {
    rgb(crate::frames::PALETTE[i % crate::frames::PALETTE.len()])
}

/// `[lo, hi]` of the finite values, or `None`.
pub fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A log-axis range around positive values: from the power of ten at or below the smallest
/// (plotters labels a log axis from its first power of ten, so a range starting at 1.9 would
/// have no labels below 10) to the largest times `pad`.
pub fn log_range(values: impl IntoIterator<Item = f64>, pad: f64) -> (f64, f64) {
    match finite_range(values.into_iter().filter(|v| *v > 0.0)) {
        Some((lo, hi)) => {
            // Just below the power of ten: plotters finds its first key point with
            // ceil(ln(start)/ln(10)), and ln(0.1)/ln(10) rounds to -0.9999999999999998.
            let lo = 10f64.powf(lo.log10().floor()) * (1.0 - 1e-9);
            (lo, (hi * pad).max(lo * 2.0))
        }
        None => (0.1, 10.0),
    }
}

/// Style of the light grid lines: none. A log axis draws up to a hundred per decade, and the
/// labelled lines already make a grid.
pub fn light_grid() -> ShapeStyle {
    TRANSPARENT.stroke_width(0)
}

/// A linear range from 0 (or the minimum if negative) to the maximum plus 5%.
pub fn zero_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    match finite_range(values) {
        Some((lo, hi)) => {
            let lo = lo.min(0.0);
            let hi = if hi > lo { hi } else { lo + 1.0 };
            (lo, hi + 0.05 * (hi - lo))
        }
        None => (0.0, 1.0),
    }
}

/// Compact tick labels: `0.2`, `1`, `1e-3`.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

/// Labels of a log axis: only mantissas 1, 2, 3 and 5 (the grid keeps every line), so labels at
/// the crowded end of a decade do not overlap.
pub fn log_tick(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let m = v / 10f64.powf(v.log10().floor());
    // Scientific labels (`2e5`) are wide: powers of ten only there.
    let keep: &[f64] = if (1e-3..1e5).contains(&v) {
        &[1.0, 2.0, 3.0, 5.0, 10.0]
    } else {
        &[1.0, 10.0]
    };
    if keep.iter().any(|k| (m - k).abs() < 1e-6 * k) {
        tick(v)
    } else {
        String::new()
    }
}

/// Label count hint for a log axis: enough for plotters to put a line at every 1..9 × 10^k.
pub const LOG_LABELS: usize = 30;

/// Turns a plotters error into an anyhow error.
pub fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing: {e}")
}
