//! Mesh convergence: the quantity against the fine element size h, and its difference from the
//! extrapolated value on log–log axes with the observed order (Richardson extrapolation from the
//! three finest meshes).

use super::plot::{
    LABEL, LOG_LABELS, SIZE, TITLE, err, legend, light_grid, log_log_mesh, log_range, log_tick,
    rgb, tick, zero_range,
};
use super::{Context, Section, abs};
use crate::markdown::{Fmt, markdown_table};
use crate::reference;
use crate::results::f64s;
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::{Column, DataFrame, SortMultipleOptions};
use std::fmt::Write as _;

/// `table` has `h_m`, `p_peak_mpa` and `error_mpa` (|p − p_extrapolated|, or |p − p_finest|);
/// `order` is the observed order (drawn as a slope through the finest point).
pub fn render(table: &DataFrame, order: Option<f64>, title: &str) -> Result<String> {
    let h = f64s(table, "h_m")?;
    let p = f64s(table, "p_peak_mpa")?;
    let e = f64s(table, "error_mpa")?;
    let values: Vec<(f64, f64)> = h
        .iter()
        .copied()
        .zip(p)
        .filter(|v| v.1.is_finite())
        .collect();
    let errors: Vec<(f64, f64)> = h
        .iter()
        .copied()
        .zip(e)
        .filter(|v| v.1 > 0.0 && v.1.is_finite())
        .collect();
    let (hx0, hx1) = log_range(h.iter().copied(), 1.3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, TITLE).map_err(err)?;
        let (left, right) = root.split_horizontally(SIZE.0 / 2);
        let blue = rgb(0x4e79a7);
        {
            let (y0, y1) = zero_range(values.iter().map(|v| v.1));
            let mut chart = ChartBuilder::on(&left)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d((hx0..hx1).log_scale(), y0..y1)
                .map_err(err)?;
            chart
                .configure_mesh()
                .light_line_style(light_grid())
                .x_desc("fine element size h (m)")
                .y_desc("peak pressure (MPa)")
                .label_style(LABEL)
                .axis_desc_style(LABEL)
                .x_labels(LOG_LABELS)
                .x_label_formatter(&|v| log_tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .draw()
                .map_err(err)?;
            chart
                .draw_series(LineSeries::new(
                    values.iter().copied(),
                    blue.stroke_width(2),
                ))
                .map_err(err)?;
            chart
                .draw_series(values.iter().map(|&v| Circle::new(v, 5, blue.filled())))
                .map_err(err)?;
        }
        {
            let (y0, y1) = log_range(errors.iter().map(|v| v.1), 2.0);
            let mut chart = ChartBuilder::on(&right)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d((hx0..hx1).log_scale(), (y0..y1).log_scale())
                .map_err(err)?;
            log_log_mesh(
                &mut chart,
                "fine element size h (m)",
                "|p − p_extrapolated| (MPa)",
            )?;
            chart
                .draw_series(LineSeries::new(
                    errors.iter().copied(),
                    blue.stroke_width(2),
                ))
                .map_err(err)?
                .label("difference")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], blue.stroke_width(2))
                });
            chart
                .draw_series(errors.iter().map(|&v| Circle::new(v, 5, blue.filled())))
                .map_err(err)?;
            if let (Some(p), Some(&(hf, ef))) =
                (order, errors.iter().min_by(|a, b| a.0.total_cmp(&b.0)))
            {
                let grey = BLACK.mix(0.6);
                let slope: Vec<(f64, f64)> = [hf, hx1 / 1.3]
                    .iter()
                    .map(|&x| (x, ef * (x / hf).powf(p)))
                    .collect();
                chart
                    .draw_series(LineSeries::new(slope, grey.stroke_width(1)))
                    .map_err(err)?
                    .label(format!("observed order {p:.2}"))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey));
            }
            legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The section: the table coarse to fine with each mesh's difference from the extrapolation, the
/// observed order, and the figure. Exports `convergence.order` and `convergence.extrapolated`
/// (MPa) when an order is observed, and `convergence.reference` (MPa: the extrapolated or the
/// finest value the differences are taken from).
pub(super) fn section(cx: &Context) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    let mut t = df.filter(&df.column("p_peak_mpa")?.is_not_null())?.sort(
        ["h_m"],
        SortMultipleOptions::default().with_order_descending(true),
    )?;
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
    let error: Vec<f64> = p.iter().map(|v| abs(v - reference_value)).collect();
    let error_pct: Vec<f64> = error
        .iter()
        .map(|e| e / reference_value.abs() * 100.0)
        .collect();
    t.with_column(Column::new("error_mpa".into(), error))?;
    t.with_column(Column::new("error_pct".into(), error_pct))?;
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
    let svg = render(
        &t,
        order,
        &format!("{}: peak pressure against element size", study.name),
    )?;
    let mut values = vec![("convergence.reference".to_string(), reference_value)];
    if let Some(q) = order {
        values.push(("convergence.order".to_string(), q));
        values.push(("convergence.extrapolated".to_string(), reference_value));
    }
    Ok(Section {
        markdown: md,
        svg: Some(("convergence.svg".into(), svg)),
        values,
    })
}
