//! Stability map: the status of every case over two axes (the worst status where other axes vary
//! too).

use super::plot::{LABEL, SIZE, TITLE, err, light_grid, rgb};
use super::{Context, Section, short_name, sorted_values};
use crate::results::{statuses, strings};
use crate::status::CaseStatus;
use anyhow::Result;
use plotters::prelude::*;
use solver::Status;
use std::fmt::Write as _;

/// Fill colour of a status.
pub fn status_colour(status: CaseStatus) -> RGBColor {
    match status {
        CaseStatus::Ran(Status::Finished) => rgb(0x59a14f),
        CaseStatus::Ran(Status::Collapsed) => rgb(0x76b7b2),
        CaseStatus::Ran(Status::Degenerate) => rgb(0xedc948),
        CaseStatus::Ran(Status::Diverged) => rgb(0xe15759),
        CaseStatus::Error => rgb(0x9c755f),
    }
}

/// `xs`, `ys`: the axis values as labels; `status[j][i]` the status at `(xs[i], ys[j])` (`None`
/// where no case). `x_desc`, `y_desc` name the axes.
pub fn render(
    xs: &[String],
    ys: &[String],
    status: &[Vec<Option<CaseStatus>>],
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
            .light_line_style(light_grid())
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
                let Some(s) = *s else { continue };
                let (x, y) = (i as f64, j as f64);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.48, y - 0.48), (x + 0.48, y + 0.48)],
                        status_colour(s).filled(),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        s.to_string(),
                        (x - 0.3, y + 0.08),
                        ("sans-serif", 14).into_font(),
                    )))
                    .map_err(err)?;
            }
        }
        for (k, &s) in CaseStatus::ALL.iter().enumerate() {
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

/// The section: the status map as a table (rows `y`, columns `x`) and the figure.
pub(super) fn section(cx: &Context, x: &str, y: &str) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    let xs = sorted_values(df, x)?;
    let ys = sorted_values(df, y)?;
    // One status per (x, y) cell; with more axes, the worst status of the cell's cases.
    let status = statuses(df)?;
    let (col_x, col_y) = (strings(df, x)?, strings(df, y)?);
    let mut grid: Vec<Vec<Option<CaseStatus>>> = vec![vec![None; xs.len()]; ys.len()];
    for (k, s) in status.iter().enumerate() {
        if let (Some(i), Some(j)) = (
            xs.iter().position(|v| *v == col_x[k]),
            ys.iter().position(|v| *v == col_y[k]),
        ) {
            let cell = &mut grid[j][i];
            if cell.is_none_or(|c| s.severity() > c.severity()) {
                *cell = Some(*s);
            }
        }
    }
    let short = |k: &str| short_name(study, k);
    let mut md = format!(
        "## Stability map: `{}` × `{}`\n\nStatus of each case over `{x}` (columns) and `{y}` \
         (rows); where other axes vary too, the worst status of the cell's cases.\n\n| \
         {} \\ {} | {} |\n|---|{}\n",
        short(x),
        short(y),
        short(y),
        short(x),
        xs.join(" | "),
        "---|".repeat(xs.len())
    );
    for (j, yv) in ys.iter().enumerate().rev() {
        let row: Vec<&str> = grid[j]
            .iter()
            .map(|s| s.map_or("", CaseStatus::as_str))
            .collect();
        let _ = writeln!(md, "| {yv} | {} |", row.join(" | "));
    }
    md.push('\n');
    let svg = render(
        &xs,
        &ys,
        &grid,
        x,
        y,
        &format!("{}: status over {} and {}", study.name, short(x), short(y)),
    )?;
    let file = format!(
        "stability_{}_{}.svg",
        crate::study::sanitise(&short(x)),
        crate::study::sanitise(&short(y))
    );
    Ok(Section::new(md, Some((file, svg))))
}
