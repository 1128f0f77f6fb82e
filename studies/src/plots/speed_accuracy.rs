//! Speed against accuracy: the error of each case against its cost (wall time, element-steps),
//! with the Pareto front marked.

use super::{SIZE, TITLE, err, legend, log_range, rgb, series_colour};
use crate::results::{f64s, strings};
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::*;

/// The Pareto front of (cost, error) points: indices of the points that no other point beats in
/// both, sorted by cost. Non-finite points are never on it.
pub fn pareto(cost: &[f64], error: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..cost.len())
        .filter(|&i| cost[i].is_finite() && error[i].is_finite())
        .collect();
    idx.sort_by(|&a, &b| {
        cost[a]
            .total_cmp(&cost[b])
            .then(error[a].total_cmp(&error[b]))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in idx {
        if error[i] < best {
            best = error[i];
            front.push(i);
        }
    }
    front
}

/// `table` has `error_pct`, `wall_s`, `element_steps` and a `group` text column (one colour per
/// group, e.g. the mesh density). Cases with zero error (the reference) are left out of the log
/// axes.
pub fn render(table: &DataFrame, title: &str) -> Result<String> {
    let e = f64s(table, "error_pct")?;
    let group = strings(table, "group")?;
    let mut groups: Vec<String> = group.clone();
    groups.dedup();
    groups.sort_by(|a, b| {
        a.parse::<f64>()
            .unwrap_or(f64::NAN)
            .total_cmp(&b.parse::<f64>().unwrap_or(f64::NAN))
    });
    groups.dedup();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, TITLE).map_err(err)?;
        let (left, right) = root.split_horizontally(SIZE.0 / 2);
        for (area, cost_col, desc) in [
            (&left, "wall_s", "wall time (s)"),
            (&right, "element_steps", "element-steps"),
        ] {
            let c = f64s(table, cost_col)?;
            let ok: Vec<usize> = (0..c.len())
                .filter(|&i| c[i] > 0.0 && e[i] > 0.0 && e[i].is_finite())
                .collect();
            let (x0, x1) = log_range(ok.iter().map(|&i| c[i]), 1.5);
            let (y0, y1) = log_range(ok.iter().map(|&i| e[i]), 1.8);
            let mut chart = ChartBuilder::on(area)
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(65)
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(err)?;
            super::log_log_mesh(&mut chart, desc, "error of the peak pressure (%)")?;
            let oc: Vec<f64> = ok.iter().map(|&i| c[i]).collect();
            let oe: Vec<f64> = ok.iter().map(|&i| e[i]).collect();
            let front: Vec<(f64, f64)> = pareto(&oc, &oe).iter().map(|&k| (oc[k], oe[k])).collect();
            let red = rgb(0xe15759);
            chart
                .draw_series(LineSeries::new(front.iter().copied(), red.stroke_width(2)))
                .map_err(err)?
                .label("Pareto front")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], red.stroke_width(2))
                });
            chart
                .draw_series(
                    front
                        .iter()
                        .map(|&p| Circle::new(p, 9, red.stroke_width(2))),
                )
                .map_err(err)?;
            for (gi, g) in groups.iter().enumerate() {
                let colour = series_colour(gi);
                let pts: Vec<(f64, f64)> = ok
                    .iter()
                    .filter(|&&i| &group[i] == g)
                    .map(|&i| (c[i], e[i]))
                    .collect();
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 5, colour.filled())))
                    .map_err(err)?
                    .label(format!("density {g}"))
                    .legend(move |(x, y)| Circle::new((x + 12, y), 5, colour.filled()));
            }
            legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    #[test]
    fn pareto_front_keeps_the_undominated() {
        let cost = [1.0, 2.0, 3.0, 4.0, f64::NAN];
        let error = [5.0, 6.0, 1.0, 0.5, 0.1];
        assert_eq!(super::pareto(&cost, &error), vec![0, 2, 3]);
    }
}
