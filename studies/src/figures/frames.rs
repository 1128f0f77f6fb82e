//! Fragmentation frames: the element map of each case's last frame near the indenter, coloured by
//! fragment (top row) and by von Mises stress (bottom row), with the indenter. Polygons are
//! filled without outlines to keep the SVG small (the colours separate fragments).

use super::plot::{TITLE, err, light_grid, rgb};
use super::{Context, Section, labels};
use crate::frames::{Colouring, element_colours, von_mises};
use anyhow::Result;
use plotters::prelude::*;
use solver::observer::Frame;

/// Width of one panel, px.
const PANEL: u32 = 300;

/// `frames`: `(label, frame, indenter half-width b)`; each panel shows `0 ≤ x ≤ 5b` and the top
/// `4b` of the layer.
pub fn render(frames: &[(String, Frame, f64)], title: &str) -> Result<String> {
    let n = frames.len().max(1) as u32;
    let size = (PANEL * n, 2 * 280 + 40);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, TITLE).map_err(err)?;
        let panels = root.split_evenly((2, n as usize));
        for (row, colouring) in [Colouring::Fragment, Colouring::StressVonMises]
            .into_iter()
            .enumerate()
        {
            for (k, (label, frame, b)) in frames.iter().enumerate() {
                let area = &panels[row * n as usize + k];
                let top = crate::frames::top(frame);
                let (x0, x1, y0, y1) = (0.0, 5.0 * b, top - 4.0 * b, top + 0.6 * b);
                let vm_max = frame.stress.iter().map(von_mises).fold(0.0_f64, f64::max) / 1e6;
                let fragments = frame.fragment.iter().max().map_or(0, |m| m + 1);
                let caption = match colouring {
                    Colouring::Fragment => label.clone(),
                    _ => format!(
                        "{fragments} fragment{}; von Mises max {vm_max:.1} MPa",
                        if fragments == 1 { "" } else { "s" }
                    ),
                };
                let mut chart = ChartBuilder::on(area)
                    .caption(caption, ("sans-serif", 13))
                    .margin(8)
                    .x_label_area_size(30)
                    .y_label_area_size(45)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(err)?;
                chart
                    .configure_mesh()
                    .light_line_style(light_grid())
                    .disable_mesh()
                    .x_labels(4)
                    .y_labels(4)
                    .label_style(("sans-serif", 11))
                    .x_label_formatter(&|v| format!("{v:.2}"))
                    .y_label_formatter(&|v| format!("{v:.1}"))
                    .draw()
                    .map_err(err)?;
                let colours = element_colours(frame, colouring);
                let inside = |poly: &Vec<solver::math::Vec2>| {
                    poly.iter()
                        .any(|p| p.x <= x1 && p.x >= x0 && p.y >= y0 && p.y <= y1)
                };
                let clip = |p: &solver::math::Vec2| (p.x.clamp(x0, x1), p.y.clamp(y0, y1));
                chart
                    .draw_series(
                        frame
                            .polygons
                            .iter()
                            .zip(&colours)
                            .filter(|(poly, _)| inside(poly))
                            .map(|(poly, &c)| {
                                Polygon::new(
                                    poly.iter().map(clip).collect::<Vec<_>>(),
                                    rgb(c).filled(),
                                )
                            }),
                    )
                    .map_err(err)?;
                if !frame.indenter.is_empty() {
                    chart
                        .draw_series(std::iter::once(Polygon::new(
                            frame.indenter.iter().map(clip).collect::<Vec<_>>(),
                            rgb(0x555555).mix(0.8).filled(),
                        )))
                        .map_err(err)?;
                }
            }
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The section: each case's last frame (as [`crate::case_dir::CaseDir::last_frame`] reads it)
/// in one figure, or with `case` every frame of that case in time order; none if no case took
/// frames.
pub(super) fn section(cx: &Context, case: Option<&str>) -> Result<Section> {
    match case {
        None => last_frames(cx),
        Some(id) => sequence(cx, id),
    }
}

fn last_frames(cx: &Context) -> Result<Section> {
    let (study, df) = (cx.study, cx.df);
    let names = labels(study, df)?;
    let mut frames = Vec::new();
    for (r, (_, label)) in cx.results.iter().zip(&names) {
        let Some(frame) = r.dir.last_frame()? else {
            continue;
        };
        frames.push((
            format!("{label}, t = {:.3} s", frame.time),
            frame,
            0.5 * r.spec.scene.indenter.width,
        ));
    }
    let md = String::from(
        "## Fragmentation frames\n\nEach case where it stopped, near the indenter (0 ≤ x ≤ 5b, \
         the top 4b of the layer): fragments coloured (the intact body grey), and the von Mises \
         stress.\n\n",
    );
    if frames.is_empty() {
        return Ok(Section::new(
            md + "No frames were taken (run with `--frames`).\n\n",
            None,
        ));
    }
    let svg = render(&frames, &format!("{}: where each case stopped", study.name))?;
    Ok(Section::new(md, Some(("frames.svg".into(), svg))))
}

fn sequence(cx: &Context, id: &str) -> Result<Section> {
    let md = format!(
        "## Fragmentation frames of `{id}`\n\nEvery frame the case took, in time order, the last \
         where it stopped; near the indenter (0 ≤ x ≤ 5b, the top 4b of the layer): fragments \
         coloured (the intact body grey), and the von Mises stress.\n\n"
    );
    let none = |md: String| {
        Section::new(
            md + "No frames were taken (set `run.frames`, or run with `--frames`).\n\n",
            None,
        )
    };
    if cx.results.is_empty() {
        // Rendered from the results table alone: no case files to read.
        return Ok(none(md));
    }
    let Some(r) = cx.results.iter().find(|r| r.spec.id == id) else {
        let ids: Vec<&str> = cx.results.iter().map(|r| r.spec.id.as_str()).collect();
        anyhow::bail!(
            "figure `frames`: no case `{id}` in study {} (cases: {})",
            cx.study.name,
            ids.join(", ")
        );
    };
    let b = 0.5 * r.spec.scene.indenter.width;
    let all = r.dir.frames()?;
    let last = all.len().saturating_sub(1);
    let frames: Vec<_> = all
        .into_iter()
        .enumerate()
        .map(|(k, f)| {
            let end = if k == last { " (end)" } else { "" };
            (format!("t = {:.3} s{end}", f.time), f, b)
        })
        .collect();
    if frames.is_empty() {
        return Ok(none(md));
    }
    let svg = render(&frames, &format!("{}: {id} in time", cx.study.name))?;
    Ok(Section::new(md, Some((format!("frames_{id}.svg"), svg))))
}
