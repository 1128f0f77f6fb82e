//! A quantity against one axis, one line per value of another (e.g. the peak pressure against the
//! layer thickness for each modelled half-width).

use super::{
    LABEL, LOG_LABELS, SIZE, TITLE, err, legend, log_range, log_tick, series_colour, tick,
    zero_range,
};
use anyhow::Result;
use plotters::prelude::*;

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
                    .light_line_style(super::light_grid())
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
