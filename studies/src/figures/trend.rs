//! A quantity against one axis, one line per value of another (e.g. the peak pressure against the
//! layer thickness for each modelled half-width).

use super::plot::{
    LABEL, LOG_LABELS, SIZE, TITLE, err, finite_range, legend, light_grid, log_range, log_tick,
    series_colour, tick, zero_range,
};
use super::{Context, Section, group_rows, mean, short_name, sorted_values};
use crate::results::{f64s, opt_f64s, strings};
use anyhow::Result;
use plotters::prelude::*;
use std::fmt::Write as _;

/// `series`: `(label, points)`; the x axis is logarithmic if `log_x`.
pub fn render(
    series: &[(String, Vec<(f64, f64)>)],
    x_desc: &str,
    y_desc: &str,
    log_x: bool,
    title: &str,
) -> Result<String> {
    let styled: Vec<Line> = series
        .iter()
        .enumerate()
        .map(|(i, (label, pts))| Line {
            label: label.clone(),
            points: pts.clone(),
            colour: i,
            reference: false,
        })
        .collect();
    render_lines(
        &styled,
        x_desc,
        y_desc,
        log_x,
        title,
        SeriesLabelPosition::LowerRight,
    )
}

/// One line of [`render_lines`].
#[derive(Clone, Debug)]
pub struct Line {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Index into the series palette (lines that belong together share it).
    pub colour: usize,
    /// A reference value (thin, no markers) rather than data.
    pub reference: bool,
}

/// Like [`render`], with each line's colour and style and the legend's place given.
pub fn render_lines(
    lines: &[Line],
    x_desc: &str,
    y_desc: &str,
    log_x: bool,
    title: &str,
    legend_at: SeriesLabelPosition,
) -> Result<String> {
    // From a 1-2-5 value below the smallest x, not a power of ten: 7.5..60 should not start at 1.
    let (x0, x1) = log_range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)), 1.2);
    let xmin = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0))
        .filter(|v| *v > 0.0)
        .fold(f64::INFINITY, f64::min);
    let x0 = [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * x0)
        .find(|v| *v <= xmin)
        .unwrap_or(x0);
    let (y0, y1) = zero_range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let builder = |root| {
            let mut b = ChartBuilder::on(root);
            b.caption(title, TITLE)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(70);
            b
        };
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .light_line_style(light_grid())
                    .x_desc(x_desc)
                    .y_desc(y_desc)
                    .label_style(LABEL)
                    .axis_desc_style(LABEL)
                    .x_labels(if log_x { LOG_LABELS } else { 10 })
                    .x_label_formatter(&|v| if log_x { log_tick(*v) } else { tick(*v) })
                    .y_label_formatter(&|v| tick(*v))
                    .draw()
                    .map_err(err)?;
                for line in lines {
                    let (pts, reference) = (&line.points, line.reference);
                    let colour = series_colour(line.colour);
                    let width = if reference { 1 } else { 2 };
                    chart
                        .draw_series(LineSeries::new(
                            pts.iter().copied(),
                            colour.stroke_width(width),
                        ))
                        .map_err(err)?
                        .label(line.label.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(width))
                        });
                    if !reference {
                        chart
                            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                            .map_err(err)?;
                    }
                }
                legend(&mut chart, legend_at.clone())?;
            }};
        }
        if log_x {
            draw!(
                builder(&root)
                    .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(err)?
            );
        } else {
            let (x0, x1) = zero_range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)));
            draw!(
                builder(&root)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(err)?
            );
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The section: the mean peak per (x, series) cell with its change from the largest x, and the
/// figure.
pub(super) fn section(cx: &Context, x: &str, series: Option<&str>) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    // The series label: the series axis, or all axes of its zip group but x (joined by " / ")
    // when it varies together with others, so that zipped variants are not averaged together.
    let group: Vec<String> = match series {
        None => Vec::new(),
        Some(s) => study
            .dims
            .iter()
            .find(|d| d.iter().any(|a| a.key == s))
            .map_or(vec![s.to_string()], |d| {
                d.iter()
                    .map(|a| a.key.clone())
                    .filter(|k| k != x || k == s)
                    .collect()
            }),
    };
    let labels: Vec<String> = match series {
        None => vec!["all".to_string(); df.height()],
        Some(_) => {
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
    // Mean peak per (x, series) cell in the order of x, then each series' change from its value
    // at the largest x (its last cell).
    let xs = sorted_values(df, x)?;
    let x_text = strings(df, x)?;
    let x_value = f64s(df, x)?;
    let peak = opt_f64s(df, "p_peak_mpa")?;
    let mut cells = group_rows(
        (0..df.height())
            .filter(|&i| peak[i].is_some())
            .map(|i| ((x_text[i].as_str(), labels[i].as_str()), i)),
    );
    cells.sort_by_key(|((xv, _), _)| xs.iter().position(|v| v == xv));
    let tx: Vec<&str> = cells.iter().map(|((xv, _), _)| *xv).collect();
    let txf: Vec<f64> = cells.iter().map(|(_, rows)| x_value[rows[0]]).collect();
    let ts: Vec<&str> = cells.iter().map(|((_, s), _)| *s).collect();
    let tp: Vec<f64> = cells
        .iter()
        .map(|(_, rows)| mean(rows.iter().map(|&i| peak[i])).unwrap_or(f64::NAN))
        .collect();
    let tc: Vec<f64> = (0..cells.len())
        .map(|k| {
            let p_ref = (0..cells.len())
                .rev()
                .find(|&j| ts[j] == ts[k])
                .map_or(f64::NAN, |j| tp[j]);
            (tp[k] - p_ref) / p_ref * 100.0
        })
        .collect();
    let mut ss: Vec<String> = ts.iter().map(|s| s.to_string()).collect();
    ss.sort();
    ss.dedup();
    ss.sort_by(|a, b| {
        a.parse::<f64>()
            .unwrap_or(f64::NAN)
            .total_cmp(&b.parse::<f64>().unwrap_or(f64::NAN))
    });
    let name = |k: &str| short_name(study, k);
    let mut md = format!(
        "## Peak pressure against `{x}`\n\nPeak pressure (MPa) by `{x}` (rows){}, and in \
         brackets its change from the largest `{x}`{}.\n\n",
        series.map_or(String::new(), |s| {
            let zipped: Vec<String> = group
                .iter()
                .filter(|k| k.as_str() != s)
                .map(|k| format!("`{k}`"))
                .collect();
            if zipped.is_empty() {
                format!(" and `{s}` (columns)")
            } else {
                format!(
                    " and `{s}` with {}, zipped with it (columns)",
                    zipped.join(", ")
                )
            }
        }),
        if series.is_some() {
            " in the same column"
        } else {
            ""
        }
    );
    // A zipped series is named by every axis its label shows, in the label's order.
    let sname = match series {
        None => "all".to_string(),
        Some(_) => group
            .iter()
            .map(|k| name(k))
            .collect::<Vec<_>>()
            .join(" / "),
    };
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
        let row: Vec<String> = ss
            .iter()
            .map(|s| {
                (0..cells.len())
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
        let _ = writeln!(md, "| {xv} | {} |", row.join(" | "));
    }
    md.push('\n');
    let lines: Vec<(String, Vec<(f64, f64)>)> = ss
        .iter()
        .map(|s| {
            let pts = (0..cells.len())
                .filter(|&k| ts[k] == *s && tp[k].is_finite())
                .map(|k| (txf[k], tp[k]))
                .collect();
            (header(s), pts)
        })
        .collect();
    // A log axis only over a decade or more: plotters labels a log axis at 1-9 × 10^k from its
    // first power of ten, so 0.6..1.0 would get a single label.
    let log_x = txf.iter().all(|v| *v > 0.0)
        && finite_range(txf.iter().copied()).is_some_and(|(lo, hi)| hi >= 10.0 * lo);
    let svg = render(
        &lines,
        x,
        "peak pressure (MPa)",
        log_x,
        &format!("{}: peak pressure against {}", study.name, name(x)),
    )?;
    let file = format!("trend_{}.svg", crate::study::sanitise(&name(x)));
    Ok(Section::new(md, Some((file, svg))))
}
