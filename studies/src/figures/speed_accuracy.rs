//! Speed against accuracy: the error of each case against its cost (wall time, element-steps),
//! with the Pareto front marked.

use super::plot::{SIZE, TITLE, err, legend, log_log_mesh, log_range, rgb, series_colour};
use super::{Context, Section, abs};
use crate::markdown::{Fmt, markdown_table};
use crate::results::{f64s, opt_f64s, strings};
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::{Column, DataFrame, DataType, SortMultipleOptions};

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

/// The distinct groups, once each: ascending when every one is a number (mesh densities), else
/// in order of first appearance (continua).
fn distinct_groups(group: &[String]) -> Vec<String> {
    let mut groups: Vec<String> = Vec::new();
    for g in group {
        if !groups.contains(g) {
            groups.push(g.clone());
        }
    }
    let numbers: Option<Vec<f64>> = groups.iter().map(|g| g.parse::<f64>().ok()).collect();
    if let Some(n) = numbers {
        let mut pairs: Vec<(f64, String)> = n.into_iter().zip(groups).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        groups = pairs.into_iter().map(|(_, g)| g).collect();
    }
    groups
}

/// `table` has `error_pct`, `wall_s`, `element_steps` and a `group` text column (one colour per
/// group, e.g. the mesh density). Cases with zero error (the reference) are left out of the log
/// axes.
pub fn render(table: &DataFrame, title: &str) -> Result<String> {
    let e = f64s(table, "error_pct")?;
    let group = strings(table, "group")?;
    let groups = distinct_groups(&group);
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
            log_log_mesh(&mut chart, desc, "error of the peak pressure (%)")?;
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
                    .label(if g.parse::<f64>().is_ok() {
                        format!("density {g}")
                    } else {
                        g.clone()
                    })
                    .legend(move |(x, y)| Circle::new((x + 12, y), 5, colour.filled()));
            }
            legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The section: every case's error against the reference and its cost, with the Pareto fronts,
/// and the figure. Exports `speed_accuracy.reference` (the reference case's peak, MPa).
pub(super) fn section(cx: &Context) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    // The reference is the most expensive setting: finest mesh, least mass scaling, smallest
    // time-step factor, and among discretisations of that setting the one with the most
    // element-steps (the conforming mixed triangles against bonded squares).
    let mut by = vec!["h_m".to_string()];
    for k in ["numerics.mass_scaling", "numerics.safety_factor"] {
        if study.axis(k).is_some() {
            by.push(k.to_string());
        }
    }
    by.push("element_steps".to_string());
    let mut descending = vec![false; by.len()];
    descending[by.len() - 1] = true;
    let sorted = df.filter(&df.column("p_peak_mpa")?.is_not_null())?.sort(
        by,
        SortMultipleOptions::default()
            .with_order_descending_multi(descending)
            .with_maintain_order(true),
    )?;
    let ref_id = strings(&sorted, "id")?.first().cloned().unwrap_or_default();
    let ref_p = f64s(&sorted, "p_peak_mpa")?
        .first()
        .copied()
        .unwrap_or(f64::NAN);
    // One colour per continuum when the study compares them, else per mesh density.
    let group = if study.axis("mesh.continuum").is_some() {
        df.column("mesh.continuum")?.cast(&DataType::String)?
    } else if study.axis("mesh.density").is_some() {
        df.column("mesh.density")?.cast(&DataType::String)?
    } else {
        Column::new("group".into(), vec!["all"; df.height()])
    };
    let error_pct: Vec<Option<f64>> = opt_f64s(df, "p_peak_mpa")?
        .into_iter()
        .map(|p| p.map(|p| abs(p - ref_p) / ref_p.abs() * 100.0))
        .collect();
    let mut t = df.clone();
    t.with_column(Column::new("error_pct".into(), error_pct))?;
    t.with_column(group.with_name("group".into()))?;
    let mut t = t.sort(["element_steps"], SortMultipleOptions::default())?;
    let steps = f64s(&t, "element_steps")?;
    let err = f64s(&t, "error_pct")?;
    let wall = f64s(&t, "wall_s")?;
    let ids = strings(&t, "id")?;
    let non_ref = |i: &usize| ids[*i] != ref_id;
    let front = |cost: &[f64]| {
        let idx: Vec<usize> = (0..cost.len()).filter(non_ref).collect();
        let c: Vec<f64> = idx.iter().map(|&i| cost[i]).collect();
        let e: Vec<f64> = idx.iter().map(|&i| err[i]).collect();
        let mut on = vec![false; cost.len()];
        for k in pareto(&c, &e) {
            on[idx[k]] = true;
        }
        on
    };
    let on_steps = front(&steps);
    let on_wall = front(&wall);
    t.with_column(Column::new("pareto_steps".into(), on_steps))?;
    t.with_column(Column::new("pareto_wall".into(), on_wall))?;
    let mut md = format!(
        "## Speed against accuracy\n\nError of the peak pressure against the reference case \
         `{ref_id}` ({ref_p:.3} MPa: finest mesh, least mass scaling, smallest time-step \
         factor, the most element-steps of that setting), against the cost. Sorted by \
         element-steps; \"front\" marks the Pareto-optimal cases (no other case is both cheaper \
         and more accurate).\n\n"
    );
    let mut cols: Vec<(&str, &str, Fmt)> = vec![("id", "case", Fmt::Code)];
    let short = study.short_names();
    for (key, name) in &short {
        cols.push((key.as_str(), name.as_str(), Fmt::Text));
    }
    cols.extend([
        ("status", "status", Fmt::Text),
        ("p_peak_mpa", "peak p (MPa)", Fmt::Fixed(3)),
        ("error_pct", "error (%)", Fmt::Fixed(2)),
        ("element_steps", "element-steps", Fmt::Sci(2)),
        ("pareto_steps", "front (steps)", Fmt::Flag),
        ("wall_s", "wall (s)", Fmt::Fixed(2)),
        ("pareto_wall", "front (wall)", Fmt::Flag),
    ]);
    md.push_str(&markdown_table(&t, &cols)?);
    md.push('\n');
    let svg = render(&t, &format!("{}: error against cost", study.name))?;
    Ok(Section {
        markdown: md,
        svg: Some(("speed_accuracy.svg".into(), svg)),
        values: vec![("speed_accuracy.reference".to_string(), ref_p)],
    })
}

#[cfg(test)]
mod tests {
    /// Each group once: numbers ascending, names in order of first appearance.
    #[test]
    fn groups_are_distinct_and_ordered() {
        let g = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            super::distinct_groups(&g(&["16", "2", "16", "4", "2"])),
            g(&["2", "4", "16"])
        );
        assert_eq!(
            super::distinct_groups(&g(&["conforming", "bonded", "conforming", "bonded"])),
            g(&["conforming", "bonded"])
        );
    }

    #[test]
    fn pareto_front_keeps_the_undominated() {
        let cost = [1.0, 2.0, 3.0, 4.0, f64::NAN];
        let error = [5.0, 6.0, 1.0, 0.5, 0.1];
        assert_eq!(super::pareto(&cost, &error), vec![0, 2, 3]);
    }
}
