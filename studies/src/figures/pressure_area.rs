//! Peak pressure against contact area on log–log axes, with the paper's three points and the
//! field curves (ISO 19906 local, Sanderson/Masterson), and the size-effect table of the model's
//! peak per width against the paper's.

use super::plot::{SIZE, TITLE, err, legend, log_log_mesh, log_range, rgb};
use super::{Context, Section};
use crate::markdown::{Fmt, markdown_table};
use crate::reference::{self, PAPER, iso19906, masterson, paper_table};
use crate::results::{f64s, statuses, strings};
use crate::status::CaseStatus;
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::*;
use solver::Status;
use std::fmt::Write as _;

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
        log_log_mesh(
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

/// The size-effect table: the model's peak per width (a group-by over the cases) joined with the
/// paper's values, and the field curves at the same areas.
pub fn size_table(df: &DataFrame) -> Result<DataFrame> {
    let paper = paper_table()?;
    let t = df
        .clone()
        .lazy()
        .filter(col("p_peak_mpa").is_not_null())
        .group_by([col("width_m")])
        .agg([
            col("area_m2").first().alias("area_m2"),
            col("p_peak_mpa").mean().alias("p_model_mpa"),
            col("t_peak_s").mean().alias("t_model_s"),
            col("p_peak_mpa").min().alias("p_min_mpa"),
            col("p_peak_mpa").max().alias("p_max_mpa"),
            len().alias("cases"),
        ])
        .join(
            paper.lazy(),
            [col("width_m")],
            [col("width_m")],
            JoinArgs::new(JoinType::Left),
        )
        .with_columns([
            (col("p_model_mpa") / col("p_paper_mpa")).alias("ratio"),
            ((col("p_model_mpa") / col("p_paper_mpa") - lit(1.0)) * lit(100.0)).alias("error_pct"),
            (lit(7.40) * col("area_m2").pow(lit(-0.7))).alias("p_iso_mpa"),
            (lit(8.1) * col("area_m2").pow(lit(-0.5))).alias("p_masterson_mpa"),
        ])
        .sort(
            ["width_m"],
            SortMultipleOptions::default().with_order_descending(true),
        )
        .collect()?;
    Ok(t)
}

/// The section: the size-effect table, the power-law fits and the log–log figure. Exports
/// `pressure_area.exponent` (the model's `k` in `p ∝ A^k`) and `pressure_area.paper_exponent`.
pub(super) fn section(cx: &Context) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    let t = size_table(df)?;
    let mut values = Vec::new();
    let mut md = String::from(
        "## Peak pressure against contact area\n\nThe model's peak average pressure per \
         indenter width (mean over the cases with that width), the paper's values, and the \
         field curves ISO 19906 local `p = 7.40 A^-0.7` and Sanderson/Masterson \
         `p ≈ 8.1 A^-0.5` (MPa, A in m² = B × 1 m). The paper's collapse for B = 1 m comes \
         about 0.3 s after contact.\n\n",
    );
    md.push_str(&markdown_table(
        &t,
        &[
            ("width_m", "B (m)", Fmt::Fixed(2)),
            ("area_m2", "A (m²)", Fmt::Fixed(2)),
            ("cases", "cases", Fmt::Int),
            ("p_model_mpa", "model p (MPa)", Fmt::Fixed(3)),
            ("p_paper_mpa", "paper p (MPa)", Fmt::Fixed(1)),
            ("ratio", "model / paper", Fmt::Fixed(3)),
            ("error_pct", "error (%)", Fmt::Fixed(1)),
            ("t_model_s", "model t at peak (s)", Fmt::Fixed(3)),
            ("p_iso_mpa", "ISO 19906 (MPa)", Fmt::Fixed(2)),
            ("p_masterson_mpa", "Masterson (MPa)", Fmt::Fixed(2)),
        ],
    )?);
    let pts: Vec<(f64, f64)> = f64s(&t, "area_m2")?
        .into_iter()
        .zip(f64s(&t, "p_model_mpa")?)
        .collect();
    let paper_k = reference::power_law_exponent(&PAPER).unwrap_or(f64::NAN);
    values.push(("pressure_area.paper_exponent".to_string(), paper_k));
    match reference::power_law_exponent(&pts) {
        Some(k) => {
            values.push(("pressure_area.exponent".to_string(), k));
            let _ = writeln!(
                md,
                "\nPower-law fit of the model: `p ∝ A^{k:.3}`; the paper's three points give \
                 `p ∝ A^{paper_k:.3}`.\n"
            );
        }
        None => {
            let _ = writeln!(md, "\nOne width only: no power-law fit.\n");
        }
    }
    // Every case still rising at its end: the points are the pressure at the end time, or at the
    // paper's stop when every case ended there (the failure event the model defines).
    let rising = strings(df, "peak_at_end")?.iter().all(|s| s == "true");
    let stopped = statuses(df)?
        .iter()
        .all(|s| *s == CaseStatus::Ran(Status::Degenerate));
    let label = match (rising, stopped) {
        (true, true) => "model: p at the paper's stop",
        (true, false) => "model: p at the end time (still rising)",
        (false, _) => "model: peak p",
    };
    let svg = render(
        &t,
        label,
        &format!("{}: peak pressure against contact area", study.name),
    )?;
    Ok(Section {
        markdown: md,
        svg: Some(("pressure_area.svg".into(), svg)),
        values,
    })
}
