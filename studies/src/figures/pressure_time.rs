//! Pressure–time curves, one line per case (the paper's Fig. 9).

use super::plot::{LABEL, SIZE, TITLE, err, legend, light_grid, series_colour, tick, zero_range};
use super::{Context, Section, labels};
use crate::results::{f64s, strings};
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::DataFrame;

/// Draws the average contact pressure against time for each case of `histories` (the long table
/// of [`crate::results::histories`]: `id`, `time`, `pressure` or `pressure_mean` in Pa), in the
/// order of `cases`
/// (`(id, legend label)`).
pub fn render(histories: &DataFrame, cases: &[(String, String)], title: &str) -> Result<String> {
    // The pressure averaged over each output interval where the solver records it (the peak is
    // taken on it), else the sampled pressure.
    let (column, desc) = if histories.column("pressure_mean").is_ok() {
        (
            "pressure_mean",
            "contact pressure, mean over each output interval (MPa)",
        )
    } else {
        ("pressure", "average contact pressure p (MPa)")
    };
    let ids = strings(histories, "id")?;
    let time = f64s(histories, "time")?;
    let pressure = f64s(histories, column)?;
    let mut curves = Vec::new();
    for (id, label) in cases {
        let pts: Vec<(f64, f64)> = (0..histories.height())
            .filter(|&k| ids[k] == *id)
            .map(|k| (time[k], pressure[k] / 1e6))
            .filter(|(t, p)| t.is_finite() && p.is_finite())
            .collect();
        curves.push((label.clone(), pts));
    }
    let (x0, x1) = zero_range(curves.iter().flat_map(|c| c.1.iter().map(|p| p.0)));
    let (y0, y1) = zero_range(curves.iter().flat_map(|c| c.1.iter().map(|p| p.1)));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, TITLE)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .light_line_style(light_grid())
            .x_desc("time since first contact t (s)")
            .y_desc(desc)
            .label_style(LABEL)
            .axis_desc_style(LABEL)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(err)?;
        for (i, (label, pts)) in curves.iter().enumerate() {
            let colour = series_colour(i);
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                });
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The section: what the curves show, and the figure (none without histories).
pub(super) fn section(cx: &Context) -> Result<Section> {
    let (study, df, histories) = (cx.study, cx.df, cx.histories);
    let md = "## Pressure against time\n\nAverage contact pressure `p = F / (B/2)` of each case \
              (the paper's Fig. 9), as the mean over each output interval where the solver \
              records it (the peak is taken on that mean).\n\n"
        .to_string();
    if histories.height() == 0 {
        return Ok(Section::new(md + "No histories.\n\n", None));
    }
    let svg = render(
        histories,
        &labels(study, df)?,
        &format!("{}: pressure against time", study.name),
    )?;
    Ok(Section::new(md, Some(("pressure_time.svg".into(), svg))))
}
