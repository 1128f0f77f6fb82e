//! Peak pressure against contact area on log–log axes, with the paper's three points and the
//! field curves (ISO 19906 local, Sanderson/Masterson).

use super::{SIZE, TITLE, err, legend, log_range, rgb};
use crate::reference::{PAPER, iso19906, masterson};
use crate::results::f64s;
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::*;

/// Draws the model's points (`area_m2`, `p_model_mpa` of `table`) with the references.
/// `model_label` says what the model's "peak" is.
pub fn render(table: &DataFrame, model_label: &str, title: &str) -> Result<String> {
    let area = f64s(table, "area_m2")?;
    let p = f64s(table, "p_model_mpa")?;
    let model: Vec<(f64, f64)> = area
        .into_iter()
        .zip(p)
        .filter(|(a, p)| *a > 0.0 && *p > 0.0 && p.is_finite())
        .collect();
    let (x0, x1) = log_range(
        model
            .iter()
            .map(|m| m.0)
            .chain(PAPER.iter().map(|p| p.0))
            .chain([0.1, 2.0]),
        1.2,
    );
    let (y0, y1) = log_range(
        model
            .iter()
            .map(|m| m.1)
            .chain(PAPER.iter().map(|p| p.1))
            .chain([masterson(x1), iso19906(x0)]),
        1.4,
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, TITLE)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(err)?;
        super::log_log_mesh(
            &mut chart,
            "contact area A = B × 1 m (m²)",
            "peak average pressure p (MPa)",
        )?;
        let curve = |f: fn(f64) -> f64| {
            (0..=60).map(move |i| {
                let a = x0 * (x1 / x0).powf(f64::from(i) / 60.0);
                (a, f(a))
            })
        };
        let iso = rgb(0x59a14f);
        chart
            .draw_series(LineSeries::new(curve(iso19906), iso.stroke_width(2)))
            .map_err(err)?
            .label("ISO 19906 local: p = 7.40 A^-0.7")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], iso.stroke_width(2)));
        let mas = rgb(0xb07aa1);
        chart
            .draw_series(LineSeries::new(curve(masterson), mas.stroke_width(2)))
            .map_err(err)?
            .label("Sanderson/Masterson: p ≈ 8.1 A^-0.5")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], mas.stroke_width(2)));
        chart
            .draw_series(
                PAPER
                    .iter()
                    .map(|&(a, p)| Circle::new((a, p), 6, BLACK.filled())),
            )
            .map_err(err)?
            .label("paper (DECICE): 42.5, 72.0, 110 MPa")
            .legend(|(x, y)| Circle::new((x + 12, y), 5, BLACK.filled()));
        let blue = rgb(0x4e79a7);
        chart
            .draw_series(
                model
                    .iter()
                    .map(|&(a, p)| TriangleMarker::new((a, p), 8, blue.filled())),
            )
            .map_err(err)?
            .label(model_label)
            .legend(move |(x, y)| TriangleMarker::new((x + 12, y), 7, blue.filled()));
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
