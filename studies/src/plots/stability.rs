//! Stability map: the status of every case over two axes.

use super::{LABEL, SIZE, TITLE, err, rgb};
use anyhow::Result;
use plotters::prelude::*;

/// Fill colour of a status.
pub fn status_colour(status: &str) -> RGBColor {
    match status {
        "finished" => rgb(0x59a14f),
        "collapsed" => rgb(0x76b7b2),
        "degenerate" => rgb(0xedc948),
        "diverged" => rgb(0xe15759),
        _ => rgb(0x9c755f),
    }
}

/// `xs`, `ys`: the axis values as labels; `status[j][i]` the status at `(xs[i], ys[j])` (empty
/// where no case). `x_desc`, `y_desc` name the axes.
pub fn render(
    xs: &[String],
    ys: &[String],
    status: &[Vec<String>],
    x_desc: &str,
    y_desc: &str,
    title: &str,
) -> Result<String> {
    let (nx, ny) = (xs.len().max(1), ys.len().max(1));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (plot, legend) = root.split_horizontally(SIZE.0 - 170);
        let xs_l = xs.to_vec();
        let ys_l = ys.to_vec();
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, TITLE)
            .margin(15)
            .x_label_area_size(50)
            // Wide enough for the longest row label (about 7 px a character) and the axis title.
            .y_label_area_size(
                (40 + 7 * ys.iter().map(|y| y.chars().count()).max().unwrap_or(4)) as u32,
            )
            .build_cartesian_2d(-0.5..(nx as f64 - 0.5), -0.5..(ny as f64 - 0.5))
            .map_err(err)?;
        chart
            .configure_mesh()
            .light_line_style(super::light_grid())
            .disable_mesh()
            .x_labels(nx)
            .y_labels(ny)
            .x_desc(x_desc)
            .y_desc(y_desc)
            .label_style(LABEL)
            .axis_desc_style(LABEL)
            .x_label_formatter(&move |v| label_at(&xs_l, *v))
            .y_label_formatter(&move |v| label_at(&ys_l, *v))
            .draw()
            .map_err(err)?;
        for (j, row) in status.iter().enumerate() {
            for (i, s) in row.iter().enumerate() {
                if s.is_empty() {
                    continue;
                }
                let (x, y) = (i as f64, j as f64);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.48, y - 0.48), (x + 0.48, y + 0.48)],
                        status_colour(s).filled(),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        s.clone(),
                        (x - 0.3, y + 0.08),
                        ("sans-serif", 14).into_font(),
                    )))
                    .map_err(err)?;
            }
        }
        for (k, s) in ["finished", "collapsed", "degenerate", "diverged", "error"]
            .iter()
            .enumerate()
        {
            let y = 80 + 30 * k as i32;
            legend
                .draw(&Rectangle::new(
                    [(10, y), (30, y + 20)],
                    status_colour(s).filled(),
                ))
                .map_err(err)?;
            legend
                .draw(&Text::new(s.to_string(), (38, y + 3), LABEL.into_font()))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

fn label_at(labels: &[String], v: f64) -> String {
    let i = v.round();
    if (v - i).abs() < 1e-6 && i >= 0.0 {
        labels.get(i as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}
