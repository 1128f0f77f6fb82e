//! Peak pressure against contact area on log–log axes, with the paper's three points and the
//! field curves (ISO 19906 local, Sanderson/Masterson), and the size-effect table of the model's
//! peak per width against the paper's.

use super::plot::{SIZE, TITLE, err, legend, log_log_mesh, log_range, rgb};
use super::{Context, Section, group_rows, mean};
use crate::markdown::{Fmt, markdown_table};
use crate::reference::{self, PAPER, iso19906, masterson};
use crate::results::{f64s, opt_f64s, statuses, strings};
use crate::status::CaseStatus;
use anyhow::Result;
use plotters::prelude::*;
use polars::prelude::{Column, DataFrame, IdxSize};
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

/// The size-effect table: the model's peak per width (the cases with a peak, grouped by width,
/// widest first) with the paper's values, and the field curves at the same areas.
///
/// Columns: `width_m`, `area_m2` (of the width's first case), `p_model_mpa` and `t_model_s`
/// (means over the width's cases), `p_min_mpa`, `p_max_mpa`, `cases`, `p_paper_mpa` (null for a
/// width the paper has not), `ratio` and `error_pct` (model against paper), `p_iso_mpa`,
/// `p_masterson_mpa`.
pub fn size_table(df: &DataFrame) -> Result<DataFrame> {
    let width = f64s(df, "width_m")?;
    let area = opt_f64s(df, "area_m2")?;
    let p = opt_f64s(df, "p_peak_mpa")?;
    let t = opt_f64s(df, "t_peak_s")?;
    let mut groups = group_rows(
        (0..df.height())
            .filter(|&i| p[i].is_some())
            .map(|i| (width[i], i)),
    );
    groups.sort_by(|a, b| b.0.total_cmp(&a.0));
    let paper = |w: f64| PAPER.iter().find(|(pw, _)| *pw == w).map(|&(_, pp)| pp);
    let each = |f: &dyn Fn(f64, &[usize]) -> Option<f64>| -> Vec<Option<f64>> {
        groups.iter().map(|(w, rows)| f(*w, rows)).collect()
    };
    let p_model = each(&|_, rows| mean(rows.iter().map(|&i| p[i])));
    let p_paper = each(&|w, _| paper(w));
    let ratio: Vec<Option<f64>> = p_model
        .iter()
        .zip(&p_paper)
        .map(|(m, pp)| Some((*m)? / (*pp)?))
        .collect();
    let error_pct: Vec<Option<f64>> = p_model
        .iter()
        .zip(&p_paper)
        .map(|(m, pp)| Some(((*m)? / (*pp)? - 1.0) * 100.0))
        .collect();
    let first_area = each(&|_, rows| area[rows[0]]);
    let column = |name: &str, v: Vec<Option<f64>>| Column::new(name.into(), v);
    let t = DataFrame::new_infer_height(vec![
        Column::new(
            "width_m".into(),
            groups.iter().map(|g| g.0).collect::<Vec<_>>(),
        ),
        column("area_m2", first_area.clone()),
        column("p_model_mpa", p_model),
        column(
            "t_model_s",
            each(&|_, rows| mean(rows.iter().map(|&i| t[i]))),
        ),
        column(
            "p_min_mpa",
            each(&|_, rows| rows.iter().filter_map(|&i| p[i]).reduce(f64::min)),
        ),
        column(
            "p_max_mpa",
            each(&|_, rows| rows.iter().filter_map(|&i| p[i]).reduce(f64::max)),
        ),
        Column::new(
            "cases".into(),
            groups
                .iter()
                .map(|g| g.1.len() as IdxSize)
                .collect::<Vec<_>>(),
        ),
        column("p_paper_mpa", p_paper),
        column("ratio", ratio),
        column("error_pct", error_pct),
        column(
            "p_iso_mpa",
            first_area.iter().map(|a| a.map(iso19906)).collect(),
        ),
        column(
            "p_masterson_mpa",
            first_area.iter().map(|a| a.map(masterson)).collect(),
        ),
    ])?;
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
