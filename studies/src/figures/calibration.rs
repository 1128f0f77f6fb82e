//! Calibration against the paper's three peak pressures over one parameter `x` (an axis of the
//! study, e.g. the rate of the exponential size–strength curve).
//!
//! For each indenter width w the model's peak is fitted as `ln p_w(x) = a_w + b_w x` by least
//! squares over the x values (exact for a peak proportional to an exponential strength factor,
//! `s = exp(rate (L0 − h))`, which makes `b_w = L0 − h_w`). The calibrated value minimises the
//! squared log errors of the three widths together,
//!
//! `x* = Σ b_w (ln P_w − a_w) / Σ b_w²`,
//!
//! with `P_w` the paper's peaks; `b_w` is the sensitivity `d ln p_w / dx`. The report gives the
//! grid (each cell's error), the fit per width with its residual, x*, and the errors the fit
//! predicts at x*. The calibrated preset is then checked by the `size-effect` study, which runs
//! it unchanged at all three widths.

use super::{Context, Section, group_rows, mean, short_name, sorted_values, trend};
use crate::reference::PAPER;
use crate::results::{f64s, opt_f64s, strings};
use anyhow::{Result, bail};
use std::fmt::Write as _;

/// A log-linear fit `ln p = a + b x` of one width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WidthFit {
    /// Indenter width, m.
    pub width: f64,
    /// The paper's peak, MPa.
    pub paper: f64,
    /// Intercept a.
    pub a: f64,
    /// Slope b = d ln p / dx.
    pub b: f64,
    /// Root-mean-square residual of ln p about the fit.
    pub residual: f64,
    /// Points in the fit.
    pub points: usize,
}

impl WidthFit {
    /// The fitted peak at x, MPa.
    pub fn at(&self, x: f64) -> f64 {
        (self.a + self.b * x).exp()
    }
}

/// Least-squares `ln y = a + b x` through points with positive y; `None` with fewer than two
/// distinct x.
pub fn log_linear(points: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && *y > 0.0 && y.is_finite())
        .map(|(x, y)| (*x, y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let b = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    let a = my - b * mx;
    let res = (pts.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum::<f64>() / n).sqrt();
    Some((a, b, res))
}

/// The x minimising `Σ (a_w + b_w x − ln P_w)²`; `None` if no width is sensitive to x.
pub fn best_x(fits: &[WidthFit]) -> Option<f64> {
    let sbb: f64 = fits.iter().map(|f| f.b * f.b).sum();
    (sbb > 0.0).then(|| fits.iter().map(|f| f.b * (f.paper.ln() - f.a)).sum::<f64>() / sbb)
}

/// The calibration section and its figure (each width's peak against x with the paper's value).
///
/// Exports `calibration.best` (x*), and per width `w` (as written in the table, e.g. `1`, `0.6`)
/// `calibration.b[width=w]` (the sensitivity), `calibration.fit[width=w]` (the fitted peak at x*,
/// MPa) and `calibration.fit_error_pct[width=w]`; per value `v` of x
/// `calibration.rms[x=v]` (the RMS log error of the widths together).
pub(super) fn section(cx: &Context, x: &str) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    let mut values: Vec<(String, f64)> = Vec::new();
    // One cell per (x, width of the paper), in the order of x, widest first: the mean peak,
    // with the error against the paper.
    let order = sorted_values(df, x)?;
    let (x_text, x_value) = (strings(df, x)?, f64s(df, x)?);
    let (width, status) = (f64s(df, "width_m")?, strings(df, "status")?);
    let (peak, time) = (opt_f64s(df, "p_peak_mpa")?, opt_f64s(df, "t_peak_s")?);
    let paper = |w: f64| PAPER.iter().find(|(pw, _)| *pw == w).map(|&(_, p)| p);
    let mut cells = group_rows(
        (0..df.height())
            .filter(|&i| peak[i].is_some() && paper(width[i]).is_some())
            .map(|i| ((x_text[i].as_str(), width[i]), i)),
    );
    let rank = |xv: &str| order.iter().position(|v| v == xv);
    cells.sort_by(|((xa, wa), _), ((xb, wb), _)| rank(xa).cmp(&rank(xb)).then(wb.total_cmp(wa)));
    if cells.is_empty() {
        bail!("calibration: no case has a width of the paper (1.0, 0.6, 0.2 m) and a peak");
    }
    let mean_of =
        |v: &[Option<f64>], rows: &[usize]| mean(rows.iter().map(|&i| v[i])).unwrap_or(f64::NAN);
    let cx: Vec<f64> = cells.iter().map(|(_, rows)| x_value[rows[0]]).collect();
    let cw: Vec<f64> = cells.iter().map(|((_, w), _)| *w).collect();
    let cp: Vec<f64> = cells.iter().map(|(_, rows)| mean_of(&peak, rows)).collect();
    let ct: Vec<f64> = cells.iter().map(|(_, rows)| mean_of(&time, rows)).collect();
    let ce: Vec<f64> = cw
        .iter()
        .zip(&cp)
        .map(|(w, p)| paper(*w).map_or(f64::NAN, |pp| (p / pp - 1.0) * 100.0))
        .collect();
    let cs: Vec<&str> = cells
        .iter()
        .map(|(_, rows)| status[rows[0]].as_str())
        .collect();
    let mut xs: Vec<f64> = cx.clone();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let widths: Vec<(f64, f64)> = PAPER
        .iter()
        .copied()
        .filter(|(w, _)| cw.contains(w))
        .collect();
    let mut md = format!(
        "## Calibration of `{x}`\n\nPeak pressure (MPa) of each width against `{x}`, with its \
         error against the paper in brackets, and the root-mean-square log error of the widths \
         together (`sqrt(mean ln²(p/p_paper))`).\n\n| {x} | {} | RMS log error |\n|---:|{}---:|\n",
        widths
            .iter()
            .map(|(w, p)| format!("B = {w} m (paper {p})"))
            .collect::<Vec<_>>()
            .join(" | "),
        "---:|".repeat(widths.len())
    );
    for xv in &xs {
        let mut row = Vec::new();
        let mut sq = Vec::new();
        for (w, _) in &widths {
            match (0..cells.len()).find(|&k| cx[k] == *xv && cw[k] == *w) {
                Some(k) => {
                    row.push(format!(
                        "{:.2} ({:+.0}%) at {:.3} s, {}",
                        cp[k], ce[k], ct[k], cs[k]
                    ));
                    sq.push((1.0 + ce[k] / 100.0).ln().powi(2));
                }
                None => row.push("–".into()),
            }
        }
        let rms = if sq.len() == widths.len() {
            let rms = (sq.iter().sum::<f64>() / sq.len() as f64).sqrt();
            values.push((format!("calibration.rms[x={xv}]"), rms));
            format!("{rms:.3}")
        } else {
            "–".into()
        };
        let _ = writeln!(md, "| {xv} | {} | {rms} |", row.join(" | "));
    }
    let fits: Vec<WidthFit> = widths
        .iter()
        .filter_map(|&(w, paper)| {
            let pts: Vec<(f64, f64)> = (0..cells.len())
                .filter(|&k| cw[k] == w)
                .map(|k| (cx[k], cp[k]))
                .collect();
            log_linear(&pts).map(|(a, b, residual)| WidthFit {
                width: w,
                paper,
                a,
                b,
                residual,
                points: pts.len(),
            })
        })
        .collect();
    md.push_str(
        "\nLog-linear fit per width, `ln p = a + b x`, with `b = d ln p / dx` its sensitivity \
         and the RMS residual of ln p about the line (how well one exponential describes the \
         trend):\n\n| B (m) | points | a | b = d ln p/dx | residual |\n|---:|---:|---:|---:|---:|\n",
    );
    for f in &fits {
        values.push((format!("calibration.b[width={}]", f.width), f.b));
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} | {:.3} |",
            f.width, f.points, f.a, f.b, f.residual
        );
    }
    match best_x(&fits) {
        Some(xb) if fits.len() == widths.len() => {
            values.push(("calibration.best".to_string(), xb));
            let inside =
                xs.first().is_some_and(|lo| xb >= *lo) && xs.last().is_some_and(|hi| xb <= *hi);
            let _ = writeln!(
                md,
                "\nBest fit of the widths together: **`{x}` = {xb:.3}**{}. The fit predicts:\n",
                if inside {
                    ""
                } else {
                    " (outside the grid: an extrapolation)"
                }
            );
            md.push_str(
                "| B (m) | paper (MPa) | fit at x* (MPa) | error |\n|---:|---:|---:|---:|\n",
            );
            for f in &fits {
                let p = f.at(xb);
                values.push((format!("calibration.fit[width={}]", f.width), p));
                values.push((
                    format!("calibration.fit_error_pct[width={}]", f.width),
                    (p / f.paper - 1.0) * 100.0,
                ));
                let _ = writeln!(
                    md,
                    "| {} | {:.1} | {:.2} | {:+.1}% |",
                    f.width,
                    f.paper,
                    p,
                    (p / f.paper - 1.0) * 100.0
                );
            }
            let spread = fits.iter().map(|f| f.b).fold(f64::NEG_INFINITY, f64::max)
                - fits.iter().map(|f| f.b).fold(f64::INFINITY, f64::min);
            let _ = writeln!(
                md,
                "\nA change of `{x}` by δ moves every peak by about `exp(b δ)`; the widths' \
                 sensitivities differ by {spread:.4} per unit of `{x}`, which is all the freedom \
                 this one parameter has to change the ratio between the widths.\n"
            );
        }
        _ => md.push_str("\nNo fit: fewer than two values of the parameter with peaks.\n\n"),
    }
    // Each width's model line and the paper's value share a colour; the paper's is thin.
    let mut lines: Vec<trend::Line> = Vec::new();
    for (c, (w, p)) in widths.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..cells.len())
            .filter(|&k| cw[k] == *w && cp[k].is_finite())
            .map(|k| (cx[k], cp[k]))
            .collect();
        lines.push(trend::Line {
            label: format!("model B = {w} m"),
            points: pts,
            colour: c,
            reference: false,
        });
        if let (Some(lo), Some(hi)) = (xs.first(), xs.last()) {
            lines.push(trend::Line {
                label: format!("paper B = {w} m: {p} MPa"),
                points: vec![(*lo, *p), (*hi, *p)],
                colour: c,
                reference: true,
            });
        }
    }
    let name = short_name(study, x);
    let svg = trend::render_lines(
        &lines,
        x,
        "peak pressure (MPa)",
        false,
        &format!("{}: peak pressure against {name}", study.name),
        plotters::prelude::SeriesLabelPosition::MiddleRight,
    )?;
    Ok(Section {
        markdown: md,
        svg: Some(("calibration.svg".into(), svg)),
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exact exponential family `p_w = C_w exp(b_w x)` is fitted with zero residual, and x*
    /// recovers the value that produced the "paper" points (to 1e-12).
    #[test]
    fn recovers_the_generating_parameter() {
        let truth = 7.5;
        let fam: Vec<(f64, f64, f64)> = vec![(1.0, 0.27, 2.0), (0.6, 0.29, 2.5), (0.2, 0.31, 3.0)];
        let fits: Vec<WidthFit> = fam
            .iter()
            .map(|&(w, b, c)| {
                let pts: Vec<(f64, f64)> = [4.0, 6.0, 8.0, 10.0]
                    .iter()
                    .map(|&x| (x, c * (b * x).exp()))
                    .collect();
                let (a, bb, residual) = log_linear(&pts).unwrap();
                assert!((bb - b).abs() < 1e-12 && residual < 1e-12);
                WidthFit {
                    width: w,
                    paper: c * (b * truth).exp(),
                    a,
                    b: bb,
                    residual,
                    points: 4,
                }
            })
            .collect();
        assert!((best_x(&fits).unwrap() - truth).abs() < 1e-12);
    }
}
