//! Limit loads: each case's pressure over its classical limit pressure against penetration, the
//! plateau against the fine element size for each series (the cases that differ only in mesh
//! density), with the observed order where three meshes converge monotonically, and each mesh's
//! error against its wall time (its speed–accuracy position).
//!
//! The classical value is Prandtl's `c N_c` of the case's plastic cohesion and friction angle,
//! `N_c = (N_q − 1) cot φ`, `N_q = e^{π tan φ} tan²(45° + φ/2)`, and `(2 + π) c` at `φ = 0`: the
//! bearing capacity of a weightless half-space under a strip punch (smooth or rough, they agree
//! for the weightless case).

use super::plot::{
    LABEL, SIZE, TITLE, err, legend, light_grid, log_log_mesh, log_range, series_colour, tick,
    zero_range,
};
use super::{Context, Section};
use crate::markdown::{Fmt, markdown_table};
use crate::reference;
use crate::results::{f64s, strings};
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::Column;
use std::fmt::Write as _;

/// The smallest observed order from which the plateau is extrapolated.
const MIN_ORDER: f64 = 0.5;

/// One series: its label (the non-density axes) and its rows, coarse to fine.
struct Group {
    label: String,
    /// Selector of the series for named values (`friction_deg=0,cells=mixed`).
    selector: String,
    rows: Vec<usize>,
}

/// The cases grouped by every varying axis except `mesh.density`.
fn series(cx: &Context, h: &[f64]) -> Result<Vec<Group>> {
    let short = cx.study.short_names();
    let others: Vec<(String, Vec<String>)> = short
        .iter()
        .filter(|(k, _)| k != "mesh.density")
        .map(|(k, n)| Ok((n.clone(), strings(cx.df, k)?)))
        .collect::<Result<_>>()?;
    let mut out: Vec<Group> = Vec::new();
    for i in 0..cx.df.height() {
        let label = others
            .iter()
            .map(|(n, v)| format!("{n} = {}", v[i]))
            .collect::<Vec<_>>()
            .join(", ");
        let selector = others
            .iter()
            .map(|(n, v)| format!("{n}={}", v[i]))
            .collect::<Vec<_>>()
            .join(",");
        match out.iter_mut().find(|s| s.label == label) {
            Some(s) => s.rows.push(i),
            None => out.push(Group {
                label,
                selector,
                rows: vec![i],
            }),
        }
    }
    for s in &mut out {
        s.rows.sort_by(|&a, &b| h[b].total_cmp(&h[a]));
    }
    Ok(out)
}

/// The section: the table (classical value, plateau, its ratio, the plateau check, cost), the
/// observed order per series, and the figure. Exports `limit_load.classical_mpa[SELECTOR]` per
/// series, `limit_load.order[SELECTOR]` where an order is observed and
/// `limit_load.extrapolated_ratio[SELECTOR]` where it is at least [`MIN_ORDER`] (SELECTOR: the
/// series' non-density axes by short name, `a=v,b=w`; empty brackets are left out).
pub(super) fn section(cx: &Context) -> Result<Section> {
    let cases = cx.study.expand()?;
    let index = f64s(cx.df, "case")?;
    let classical: Vec<f64> = index
        .iter()
        .map(|&k| {
            let s = &cases[k as usize].scene;
            solver::material::prandtl_bearing_capacity(s.plastic.cohesion, s.plastic.friction_deg)
                / 1e6
        })
        .collect();
    let h = f64s(cx.df, "h_m")?;
    let peak = f64s(cx.df, "p_peak_mpa")?;
    let end = f64s(cx.df, "p_end_mpa")?;
    let mut t = cx.df.clone();
    t.with_column(Column::new("p_classical_mpa".into(), classical.clone()))?;
    t.with_column(Column::new(
        "ratio".into(),
        peak.iter()
            .zip(&classical)
            .map(|(p, c)| p / c)
            .collect::<Vec<_>>(),
    ))?;
    t.with_column(Column::new(
        "error_pct".into(),
        peak.iter()
            .zip(&classical)
            .map(|(p, c)| 100.0 * (p / c - 1.0))
            .collect::<Vec<_>>(),
    ))?;
    t.with_column(Column::new(
        "plateau".into(),
        end.iter()
            .zip(&peak)
            .map(|(e, p)| e / p)
            .collect::<Vec<_>>(),
    ))?;
    let mut md = String::from(
        "## Limit load\n\nThe plateau is the peak of the interval-mean pressure; the classical \
         value is Prandtl's `c N_c` of each case's cohesion and friction angle (`(2 + π) c` for \
         φ = 0). *end / peak* is the pressure at the end of the run over the peak: a plateau \
         holds it at 0.9 or more.\n\n",
    );
    let mut cols: Vec<(&str, &str, Fmt)> = vec![("id", "case", Fmt::Code)];
    let short = cx.study.short_names();
    for (key, name) in &short {
        cols.push((key.as_str(), name.as_str(), Fmt::Text));
    }
    cols.extend([
        ("status", "status", Fmt::Text),
        ("h_m", "h (m)", Fmt::Fixed(4)),
        ("elements", "elements", Fmt::Int),
        ("p_classical_mpa", "classical (MPa)", Fmt::Fixed(2)),
        ("p_peak_mpa", "plateau (MPa)", Fmt::Fixed(3)),
        ("ratio", "plateau / classical", Fmt::Fixed(3)),
        ("error_pct", "error (%)", Fmt::Fixed(1)),
        ("penetration_peak_m", "at (m)", Fmt::Fixed(3)),
        ("plateau", "end / peak", Fmt::Fixed(3)),
        ("element_steps", "element-steps", Fmt::Sci(2)),
        ("wall_s", "wall (s)", Fmt::Fixed(1)),
        ("element_steps_per_s", "element-steps/s", Fmt::Sci(2)),
    ]);
    md.push_str(&markdown_table(&t, &cols)?);
    md.push('\n');

    let groups = series(cx, &h)?;
    let ratio: Vec<f64> = peak.iter().zip(&classical).map(|(p, c)| p / c).collect();
    let mut values = Vec::new();
    let _ = writeln!(
        md,
        "| series | plateau / classical, coarse to fine | observed order | extrapolated |\n|---|---|---|---|"
    );
    for s in &groups {
        let name = |n: &str| {
            if s.selector.is_empty() {
                format!("limit_load.{n}")
            } else {
                format!("limit_load.{n}[{}]", s.selector)
            }
        };
        values.push((name("classical_mpa"), classical[s.rows[0]]));
        let r: Vec<f64> = s.rows.iter().map(|&i| ratio[i]).collect();
        let n = r.len();
        let fit = (n >= 3)
            .then(|| {
                let hh = [h[s.rows[n - 3]], h[s.rows[n - 2]], h[s.rows[n - 1]]];
                let ff = [r[n - 3], r[n - 2], r[n - 1]];
                if ff.iter().any(|v| !v.is_finite()) {
                    return None;
                }
                reference::observed_order(hh, ff)
                    .map(|q| (q, reference::richardson(ff[1], ff[2], hh[1] / hh[2], q)))
            })
            .flatten();
        let list = r
            .iter()
            .map(|v| format!("{v:.3}"))
            .collect::<Vec<_>>()
            .join(" → ");
        match fit {
            // Below order 0.5 the differences barely shrink: not yet asymptotic, and the
            // extrapolation would run away.
            Some((q, _)) if q < MIN_ORDER => {
                values.push((name("order"), q));
                let _ = writeln!(
                    md,
                    "| {} | {list} | {q:.2} | — (order below {MIN_ORDER}) |",
                    s.label
                );
            }
            Some((q, x)) => {
                values.push((name("order"), q));
                values.push((name("extrapolated_ratio"), x));
                let _ = writeln!(md, "| {} | {list} | {q:.2} | {x:.3} |", s.label);
            }
            None => {
                let _ = writeln!(md, "| {} | {list} | — | — |", s.label);
            }
        }
    }
    md.push('\n');

    // The figure needs the case histories; rendered from the results table alone (the committed
    // reports' check, the findings' values) the section keeps its text and the link the report
    // writes after a figure (`report::render`), and has no SVG.
    if cx.histories.height() == 0 {
        md.push_str("![limit-load](limit_load.svg)\n\n");
        return Ok(Section {
            markdown: md,
            svg: None,
            values,
        });
    }
    let ids = strings(cx.df, "id")?;
    let wall = f64s(cx.df, "wall_s")?;
    let svg = render(cx, &ids, &classical, &groups, &h, &ratio, &wall)?;
    Ok(Section {
        markdown: md,
        svg: Some(("limit_load.svg".into(), svg)),
        values,
    })
}

/// Left: `p / p_classical` against penetration for every case (one colour per series, darker
/// for finer meshes). Middle: the plateau ratio against the fine element size, one line per
/// series (log–log). Right: speed against accuracy, the error `|plateau / classical − 1|`
/// against the wall time, log–log, one line per series.
#[allow(clippy::too_many_arguments)]
fn render(
    cx: &Context,
    ids: &[String],
    classical: &[f64],
    groups: &[Group],
    h: &[f64],
    ratio: &[f64],
    wall: &[f64],
) -> Result<String> {
    // (series, position in it coarse to fine, points)
    type Curve = (usize, usize, Vec<(f64, f64)>);
    let history_ids = strings(cx.histories, "id")?;
    let penetration = f64s(cx.histories, "penetration")?;
    let pressure = f64s(cx.histories, "pressure_mean")?;
    let mut curves: Vec<Curve> = Vec::new();
    for (g, s) in groups.iter().enumerate() {
        for (k, &i) in s.rows.iter().enumerate() {
            let pts = (0..cx.histories.height())
                .filter(|&r| history_ids[r] == ids[i])
                .map(|r| (penetration[r], pressure[r] / 1e6 / classical[i]))
                .filter(|(x, p)| x.is_finite() && p.is_finite())
                .collect();
            curves.push((g, k, pts));
        }
    }
    let (x0, x1) = zero_range(curves.iter().flat_map(|c| c.2.iter().map(|p| p.0)));
    let (_, y1) = zero_range(curves.iter().flat_map(|c| c.2.iter().map(|p| p.1)));
    let y1 = y1.max(1.2);
    let (hx0, hx1) = log_range(h.iter().copied(), 1.3);
    let finite: Vec<f64> = ratio.iter().copied().filter(|v| v.is_finite()).collect();
    let r0 = finite.iter().copied().fold(1.0_f64, f64::min) * 0.95;
    let r1 = finite.iter().copied().fold(1.0_f64, f64::max) * 1.05;
    let cost: Vec<(usize, f64, f64)> = groups
        .iter()
        .enumerate()
        .flat_map(|(g, s)| {
            s.rows
                .iter()
                .map(move |&i| (g, wall[i], (ratio[i] - 1.0).abs()))
        })
        .filter(|(_, w, e)| *w > 0.0 && *e > 0.0 && w.is_finite() && e.is_finite())
        .collect();
    let (wx0, wx1) = log_range(cost.iter().map(|c| c.1), 1.5);
    let (ey0, ey1) = log_range(cost.iter().map(|c| c.2), 1.5);
    let size = (SIZE.0 * 3 / 2, SIZE.1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root
            .titled(&format!("{}: limit load", cx.study.name), TITLE)
            .map_err(err)?;
        let (left, rest) = root.split_horizontally(size.0 / 3);
        let (right, third) = rest.split_horizontally(size.0 / 3);
        {
            let mut chart = ChartBuilder::on(&left)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, 0.0..y1)
                .map_err(err)?;
            chart
                .configure_mesh()
                .light_line_style(light_grid())
                .x_desc("penetration (m)")
                .y_desc("pressure / classical limit")
                .label_style(LABEL)
                .axis_desc_style(LABEL)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .draw()
                .map_err(err)?;
            chart
                .draw_series(LineSeries::new(
                    [(x0, 1.0), (x1, 1.0)],
                    BLACK.mix(0.5).stroke_width(1),
                ))
                .map_err(err)?;
            for (g, k, pts) in &curves {
                let n = groups[*g].rows.len().max(1);
                let colour = series_colour(*g).mix(0.35 + 0.65 * (*k + 1) as f64 / n as f64);
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))
                    .map_err(err)?;
            }
        }
        {
            let mut chart = ChartBuilder::on(&right)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(60)
                .build_cartesian_2d((hx0..hx1).log_scale(), (r0..r1).log_scale())
                .map_err(err)?;
            log_log_mesh(&mut chart, "fine element size h (m)", "plateau / classical")?;
            chart
                .draw_series(LineSeries::new(
                    [(hx0, 1.0), (hx1, 1.0)],
                    BLACK.mix(0.5).stroke_width(1),
                ))
                .map_err(err)?;
            for (g, s) in groups.iter().enumerate() {
                let colour = series_colour(g);
                let pts: Vec<(f64, f64)> = s
                    .rows
                    .iter()
                    .map(|&i| (h[i], ratio[i]))
                    .filter(|p| p.1.is_finite())
                    .collect();
                line_with_points(&mut chart, &pts, colour, Some(&s.label))?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        {
            let mut chart = ChartBuilder::on(&third)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(60)
                .build_cartesian_2d((wx0..wx1).log_scale(), (ey0..ey1).log_scale())
                .map_err(err)?;
            log_log_mesh(&mut chart, "wall time (s)", "|plateau / classical − 1|")?;
            for g in 0..groups.len() {
                let colour = series_colour(g);
                let pts: Vec<(f64, f64)> = cost
                    .iter()
                    .filter(|c| c.0 == g)
                    .map(|c| (c.1, c.2))
                    .collect();
                line_with_points(&mut chart, &pts, colour, None)?;
            }
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A series on a log–log panel: its line (with a legend entry if `label` is given) and a dot per
/// point.
fn line_with_points(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>,
    pts: &[(f64, f64)],
    colour: RGBColor,
    label: Option<&str>,
) -> Result<()> {
    let line = chart
        .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))
        .map_err(err)?;
    if let Some(label) = label {
        line.label(label).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
        });
    }
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
        .map_err(err)?;
    Ok(())
}
