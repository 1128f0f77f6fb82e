//! Mesh convergence: the quantity against the fine element size h, and its difference from the
//! extrapolated value on log–log axes with the observed order.

use super::{
    LABEL, LOG_LABELS, SIZE, TITLE, err, legend, log_range, log_tick, rgb, tick, zero_range,
};
use crate::results::f64s;
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::*;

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
                .light_line_style(super::light_grid())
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
            super::log_log_mesh(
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
