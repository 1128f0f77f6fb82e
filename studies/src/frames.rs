//! Frame writers: element maps of a [`Frame`] as standalone SVG (quick looks, figures) and as VTK
//! XML `UnstructuredGrid` (`.vtu`, ASCII) for ParaView. Plain string generation.

use solver::math::{Real, Vec2};
use solver::observer::Frame;
use std::cmp::Reverse;
use std::fmt::{self, Display, Write};

/// An sRGB colour as `0xRRGGBB`.
pub type Rgb = u32;

/// How elements are filled in [`svg`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Colouring {
    /// [`PALETTE`] cycled by fragment id; the largest fragment (the intact body) [`GREY`].
    #[default]
    Fragment,
    /// In-plane von Mises stress ([`von_mises`]), [`VIRIDIS`] over the frame's range, MPa.
    StressVonMises,
    /// Mean in-plane stress `(σxx + σyy) / 2`, [`DIVERGING`] symmetric about 0 (blue compression,
    /// red tension), MPa.
    MeanStress,
    /// Centroid displacement magnitude, [`VIRIDIS`] over the frame's range, mm.
    Displacement,
    /// Softened elements [`SOFTENED`], the others [`GREY`].
    Softened,
}

/// Options for [`svg`].
#[derive(Clone, Debug, PartialEq)]
pub struct SvgOptions {
    /// What the fill colour shows.
    pub colouring: Colouring,
    /// Zoom window `[x0, y0, x1, y1]`, m; `None` is the bounding box of all polygons (elements and
    /// indenter, and their mirror images if `mirror`).
    pub viewport: Option<[f64; 4]>,
    /// Image width, px; the height follows from the viewport's aspect ratio.
    pub width_px: u32,
    /// Title drawn above the map.
    pub title: Option<String>,
    /// Also draw the mirror image about the symmetry line x = 0.
    pub mirror: bool,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            colouring: Colouring::Fragment,
            viewport: None,
            width_px: 800,
            title: None,
            mirror: false,
        }
    }
}

/// Light grey of the intact body and of elements that have not softened.
pub const GREY: Rgb = 0xd9d9d9;
/// Colour of softened elements.
pub const SOFTENED: Rgb = 0xe15759;
/// Colour of non-finite scalar values.
const NAN_COLOUR: Rgb = 0xff00ff;
/// Fragment palette (Tableau-like, without grey), cycled by fragment id.
pub const PALETTE: [Rgb; 10] = [
    0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2, 0x59a14f, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f,
    0x17becf,
];
/// Viridis-like sequential map: equally spaced control points, interpolated linearly.
pub const VIRIDIS: [Rgb; 9] = [
    0x440154, 0x472c7a, 0x3b528b, 0x2c728e, 0x21918c, 0x28ae80, 0x5ec962, 0xaddc30, 0xfde725,
];
/// Diverging blue–white–red map (reversed RdBu-like) for signed fields.
pub const DIVERGING: [Rgb; 5] = [0x2166ac, 0x67a9cf, 0xf7f7f7, 0xef8a62, 0xb2182b];

/// The highest y of any vertex of a frame (the layer's top surface), m.
pub fn top(frame: &Frame) -> Real {
    frame
        .polygons
        .iter()
        .flatten()
        .map(|p| p.y)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Von Mises stress from the in-plane components `[σxx, σyy, σxy]`:
/// `sqrt(σxx² − σxx·σyy + σyy² + 3σxy²)`. The out-of-plane σzz (plane strain) is not included.
pub fn von_mises(s: &[Real; 3]) -> Real {
    (s[0] * s[0] - s[0] * s[1] + s[1] * s[1] + 3.0 * s[2] * s[2]).sqrt()
}

/// Samples a colour map at `t` ∈ [0, 1] (clamped) by linear interpolation between control points.
pub fn sample(map: &[Rgb], t: f64) -> Rgb {
    if map.len() < 2 || !t.is_finite() {
        return map.first().copied().unwrap_or(NAN_COLOUR);
    }
    let seg = t.clamp(0.0, 1.0) * (map.len() - 1) as f64;
    let i = (seg.floor() as usize).min(map.len() - 2);
    let f = seg - i as f64;
    let channel = |c: Rgb, k: u32| f64::from((c >> k) & 0xff);
    let mix = |k| (channel(map[i], k) + f * (channel(map[i + 1], k) - channel(map[i], k))).round();
    ((mix(16) as u32) << 16) | ((mix(8) as u32) << 8) | mix(0) as u32
}

/// The colour bar of a scalar colouring, in display units.
struct Legend {
    label: &'static str,
    lo: f64,
    hi: f64,
    map: &'static [Rgb],
}

/// Element `i`'s entry of a per-element field, or `default` if the field is short.
fn at<T: Copy>(field: &[T], i: usize, default: T) -> T {
    field.get(i).copied().unwrap_or(default)
}

fn stress_of(frame: &Frame, i: usize) -> [Real; 3] {
    at(&frame.stress, i, [Real::NAN; 3])
}

fn disp_of(frame: &Frame, i: usize) -> Vec2 {
    at(&frame.displacement, i, Vec2::repeat(Real::NAN))
}

/// Per-element fill colours of `frame` under `colouring`.
pub fn element_colours(frame: &Frame, colouring: Colouring) -> Vec<Rgb> {
    colours(frame, colouring).0
}

fn colours(frame: &Frame, colouring: Colouring) -> (Vec<Rgb>, Option<Legend>) {
    let n = frame.len();
    let (label, values, map, symmetric): (_, Vec<f64>, &'static [Rgb], _) = match colouring {
        Colouring::Fragment => {
            let ids: Vec<u32> = (0..n).map(|i| at(&frame.fragment, i, 0)).collect();
            let largest = largest_fragment(&ids);
            let pick = |&id: &u32| {
                let c = PALETTE[id as usize % PALETTE.len()];
                if Some(id) == largest { GREY } else { c }
            };
            return (ids.iter().map(pick).collect(), None);
        }
        Colouring::Softened => {
            let soft = |i| at(&frame.softened, i, false);
            let c = (0..n).map(|i| if soft(i) { SOFTENED } else { GREY });
            return (c.collect(), None);
        }
        Colouring::StressVonMises => {
            let v = (0..n).map(|i| von_mises(&stress_of(frame, i)) * 1e-6);
            ("von Mises stress (MPa)", v.collect(), &VIRIDIS, false)
        }
        Colouring::MeanStress => {
            let mean = |[a, b, _]: [Real; 3]| 0.5 * (a + b) * 1e-6;
            let v = (0..n).map(|i| mean(stress_of(frame, i)));
            ("mean in-plane stress (MPa)", v.collect(), &DIVERGING, true)
        }
        Colouring::Displacement => {
            let v = (0..n).map(|i| disp_of(frame, i).norm() * 1e3);
            ("|displacement| (mm)", v.collect(), &VIRIDIS, false)
        }
    };
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let mut lo = finite.clone().fold(f64::INFINITY, f64::min);
    let mut hi = finite.fold(f64::NEG_INFINITY, f64::max);
    if lo > hi {
        (lo, hi) = (0.0, 0.0);
    }
    if symmetric {
        hi = lo.abs().max(hi.abs());
        lo = -hi;
    }
    let span = hi - lo;
    let fill = |&v: &f64| match (v.is_finite(), span > 0.0) {
        (false, _) => NAN_COLOUR,
        (true, true) => sample(map, (v - lo) / span),
        (true, false) => sample(map, if symmetric { 0.5 } else { 0.0 }),
    };
    let legend = Some(Legend { label, lo, hi, map });
    (values.iter().map(fill).collect(), legend)
}

/// The fragment id with the most elements (ties: the lowest id).
fn largest_fragment(ids: &[u32]) -> Option<u32> {
    let mut counts = std::collections::BTreeMap::<u32, usize>::new();
    for &id in ids {
        *counts.entry(id).or_default() += 1;
    }
    let most = counts.into_iter().max_by_key(|&(id, c)| (c, Reverse(id)));
    most.map(|(id, _)| id)
}

/// A pixel coordinate with at most 2 decimals, trailing zeros trimmed.
fn px(v: f64) -> String {
    num(v, 2)
}

/// `v` with at most `decimals` decimals, trailing zeros trimmed.
fn num(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.truncate(s.trim_end_matches('0').trim_end_matches('.').len());
    }
    if s == "-0" { "0".into() } else { s }
}

/// A value with 4 significant digits, for labels.
fn sig(v: f64) -> String {
    let mag = v.abs().log10().floor();
    match mag {
        _ if v == 0.0 || !v.is_finite() => format!("{v}"),
        -3.0..6.0 => format!("{v:.*}", (3.0 - mag).max(0.0) as usize),
        _ => format!("{v:.3e}"),
    }
}

/// Escapes text for XML content and attribute values.
fn xml_escape(s: &str) -> String {
    let esc = |c| match c {
        '&' => "&amp;".into(),
        '<' => "&lt;".into(),
        '>' => "&gt;".into(),
        '"' => "&quot;".into(),
        '\'' => "&apos;".into(),
        c => String::from(c),
    };
    s.chars().map(esc).collect()
}

/// Axis-aligned bounds `[x0, y0, x1, y1]` of points (and of their mirror images if `mirror`).
fn bounds<'a>(pts: impl Iterator<Item = &'a Vec2>, mirror: bool) -> Option<[f64; 4]> {
    pts.fold(None, |b, p| {
        let [x0, y0, x1, y1] = b.unwrap_or([p.x, p.y, p.x, p.y]);
        let xl = if mirror { -p.x.abs() } else { p.x };
        let xr = if mirror { p.x.abs() } else { p.x };
        Some([x0.min(xl), y0.min(p.y), x1.max(xr), y1.max(p.y)])
    })
}

/// Twice the signed area of a polygon.
fn area2(poly: &[Vec2]) -> f64 {
    let cross = |(a, b): (&Vec2, &Vec2)| a.x * b.y - b.x * a.y;
    let next = poly.iter().cycle().skip(1);
    poly.iter().zip(next).map(cross).sum()
}

/// A non-empty interval: `(a, b)` if `b > a`, else 1 m around `a`.
fn widen(a: f64, b: f64) -> (f64, f64) {
    if b > a { (a, b) } else { (a - 0.5, a + 0.5) }
}

/// A standalone SVG element map of `frame`, y up: one `<polygon>` per element overlapping the
/// viewport (and per mirror image if `opts.mirror`), the indenter as a dark `<path>`, a caption
/// with time (s) and penetration (mm), and a colour bar with min/max for scalar colourings. The
/// stroke width follows the mean element size on screen so that fine elements stay visible.
pub fn svg(frame: &Frame, opts: &SvgOptions) -> String {
    let mut out = String::new();
    let _ = write_svg(&mut out, frame, opts); // Writing into a String cannot fail.
    out
}

fn write_svg(out: &mut String, frame: &Frame, opts: &SvgOptions) -> fmt::Result {
    macro_rules! w { ($($t:tt)*) => { writeln!(out, $($t)*)? } }
    let all = frame.polygons.iter().flatten().chain(&frame.indenter);
    let vp = opts.viewport.or_else(|| bounds(all, opts.mirror));
    let [x0, y0, x1, y1] = vp.unwrap_or([0.0, 0.0, 1.0, 1.0]);
    let ((x0, x1), (y0, y1)) = (widen(x0, x1), widen(y0, y1));
    let (pad, width) = (10.0, f64::from(opts.width_px.max(40)));
    let scale = (width - 2.0 * pad) / (x1 - x0);
    let top = if opts.title.is_some() { 34.0 } else { pad };
    let plot_h = (y1 - y0) * scale;
    let (colours, legend) = colours(frame, opts.colouring);
    let height = top + plot_h + if legend.is_some() { 72.0 } else { 28.0 };
    let flips: &[f64] = if opts.mirror { &[1.0, -1.0] } else { &[1.0] };
    let sx = |x: f64| px(pad + (x - x0) * scale);
    let sy = |y: f64| px(top + (y1 - y) * scale);
    let path = |poly: &[Vec2], f: f64, sep: &str| {
        let xy = |p: &Vec2| format!("{},{}", sx(f * p.x), sy(p.y));
        poly.iter().map(xy).collect::<Vec<_>>().join(sep)
    };

    // Visible (element, mirror sign) pairs, and the stroke width from their mean size on screen.
    let mut visible = Vec::new();
    let mut size_sum = 0.0;
    for (i, poly) in frame.polygons.iter().enumerate() {
        let Some([a, b, c, d]) = bounds(poly.iter(), false) else {
            continue;
        };
        for &f in flips {
            let (l, r) = if f > 0.0 { (a, c) } else { (-c, -a) };
            if r >= x0 && l <= x1 && d >= y0 && b <= y1 {
                visible.push((i, f));
                size_sum += (0.5 * area2(poly).abs()).sqrt() * scale;
            }
        }
    }
    let stroke = (0.06 * size_sum / visible.len().max(1) as f64).clamp(0.02, 0.6);

    let (w, h) = (px(width), px(height));
    w!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    w!(r#"<rect width="100%" height="100%" fill="white"/>"#);
    let (vx, vy, vw, vh) = (px(pad), px(top), px(width - 2.0 * pad), px(plot_h));
    w!(r#"<clipPath id="vp"><rect x="{vx}" y="{vy}" width="{vw}" height="{vh}"/></clipPath>"#);
    if let Some(t) = &opts.title {
        let (x, t) = (px(width / 2.0), xml_escape(t));
        w!(r#"<text x="{x}" y="22" text-anchor="middle" font-size="16">{t}</text>"#);
    }
    let sw = px(stroke);
    w!(r##"<g clip-path="url(#vp)" stroke="#333" stroke-opacity="0.5" stroke-width="{sw}">"##);
    for &(i, f) in &visible {
        let pts = path(&frame.polygons[i], f, " ");
        let fill = at(&colours, i, NAN_COLOUR);
        w!(r##"<polygon points="{pts}" fill="#{fill:06x}"/>"##);
    }
    for &f in flips.iter().filter(|_| frame.indenter.len() >= 2) {
        let d = path(&frame.indenter, f, "L");
        w!(
            r##"<path d="M{d}Z" fill="#444" fill-opacity="0.6" stroke="#111" stroke-width="1.5"/>"##
        );
    }
    w!("</g>");
    let cap_y = top + plot_h + 20.0;
    let (y, t, pen) = (px(cap_y), sig(frame.time), sig(frame.penetration * 1e3));
    w!(r#"<text x="{vx}" y="{y}">t = {t} s, penetration = {pen} mm</text>"#);
    if let Some(Legend { label, lo, hi, map }) = legend {
        w!(r#"<defs><linearGradient id="cbar">"#);
        for (k, c) in map.iter().enumerate() {
            let off = num(k as f64 / (map.len() - 1) as f64, 4);
            w!(r##"<stop offset="{off}" stop-color="#{c:06x}"/>"##);
        }
        w!("</linearGradient></defs>");
        let (bx, by) = (pad + 60.0, cap_y + 10.0);
        let bw = (width - 2.0 * pad - 120.0).max(20.0);
        let (x, y, bwp) = (px(bx), px(by), px(bw));
        w!(
            r##"<rect x="{x}" y="{y}" width="{bwp}" height="12" fill="url(#cbar)" stroke="#333" stroke-width="0.5"/>"##
        );
        let (xl, xr, ly) = (px(bx - 4.0), px(bx + bw + 4.0), px(by + 10.0));
        let (lo, hi) = (sig(lo), sig(hi));
        w!(r#"<text x="{xl}" y="{ly}" text-anchor="end">{lo}</text>"#);
        w!(r#"<text x="{xr}" y="{ly}">{hi}</text>"#);
        let (mx, my) = (px(bx + bw / 2.0), px(by + 28.0));
        w!(r#"<text x="{mx}" y="{my}" text-anchor="middle">{label}</text>"#);
    }
    write!(out, "</svg>")
}

/// Writes one ASCII `<DataArray>`, one row per item.
fn array<T: Display>(
    out: &mut String,
    (ty, name, comps): (&str, &str, usize),
    rows: impl Iterator<Item = T>,
) -> fmt::Result {
    let head = format!(r#"type="{ty}" Name="{name}" NumberOfComponents="{comps}" format="ascii""#);
    writeln!(out, "<DataArray {head}>")?;
    for r in rows {
        writeln!(out, "{r}")?;
    }
    writeln!(out, "</DataArray>")
}

/// A VTK XML `UnstructuredGrid` (ASCII `.vtu`) of `frame`: each element a VTK_POLYGON (type 7) with
/// its own vertices (z = 0, round-trip `f64`), CellData `fragment`, `softened`, `stress` (3
/// components, Pa), `von_mises` (Pa) and `displacement` (3 components, m), and FieldData
/// `TimeValue` (s; ParaView reads it as the time) and `penetration` (m).
pub fn vtu(frame: &Frame) -> String {
    let mut out = String::new();
    let _ = write_vtu(&mut out, frame); // Writing into a String cannot fail.
    out
}

fn write_vtu(out: &mut String, frame: &Frame) -> fmt::Result {
    macro_rules! w { ($($t:tt)*) => { writeln!(out, $($t)*)? } }
    let (n, polys) = (frame.len(), &frame.polygons);
    let n_points: usize = polys.iter().map(Vec::len).sum();
    w!(r#"<?xml version="1.0"?>"#);
    w!(
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    );
    w!("<UnstructuredGrid>\n<FieldData>");
    let field = r#"<DataArray type="Float64" NumberOfTuples="1" format="ascii" Name="#;
    w!(r#"{field}"TimeValue">{}</DataArray>"#, frame.time);
    w!(r#"{field}"penetration">{}</DataArray>"#, frame.penetration);
    w!("</FieldData>\n<Piece NumberOfPoints=\"{n_points}\" NumberOfCells=\"{n}\">\n<Points>");
    let points = polys.iter().flatten().map(|p| format!("{} {} 0", p.x, p.y));
    array(out, ("Float64", "Points", 3), points)?;
    w!("</Points>\n<Cells>");
    array(out, ("Int64", "connectivity", 1), 0..n_points)?;
    let mut end = 0;
    let offsets = polys.iter().map(|p| {
        end += p.len();
        end
    });
    array(out, ("Int64", "offsets", 1), offsets)?;
    array(out, ("UInt8", "types", 1), (0..n).map(|_| 7))?;
    w!("</Cells>\n<CellData Scalars=\"von_mises\">");
    let frag = |i| i32::try_from(at(&frame.fragment, i, 0)).unwrap_or(-1);
    array(out, ("Int32", "fragment", 1), (0..n).map(frag))?;
    let soft = |i| u8::from(at(&frame.softened, i, false));
    array(out, ("UInt8", "softened", 1), (0..n).map(soft))?;
    let stress = |i| stress_of(frame, i).map(|v| v.to_string()).join(" ");
    array(out, ("Float64", "stress", 3), (0..n).map(stress))?;
    let vm = |i| von_mises(&stress_of(frame, i));
    array(out, ("Float64", "von_mises", 1), (0..n).map(vm))?;
    let disp = |i| format!("{} {} 0", disp_of(frame, i).x, disp_of(frame, i).y);
    array(out, ("Float64", "displacement", 3), (0..n).map(disp))?;
    w!("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use Colouring::{Displacement, Fragment, MeanStress, Softened, StressVonMises};
    use solver::math::vec2;

    const UNIT: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];

    /// Three unit squares on y = 0 (fragment 0), a square high up (fragment 1) and a triangle
    /// (fragment 2) with awkward coordinates for round-trip checks; a square indenter.
    fn frame() -> Frame {
        let sq = |x: f64, y: f64| -> Vec<Vec2> {
            UNIT.iter().map(|&(a, b)| vec2(x + a, y + b)).collect()
        };
        let tri = vec![
            vec2(0.1 + 0.2, 1.0 / 3.0),
            vec2(1e-17, 2f64.sqrt()),
            vec2(-0.0, 0.7),
        ];
        Frame {
            time: 0.125,
            penetration: 0.0123,
            polygons: vec![sq(0.0, 0.0), sq(1.0, 0.0), sq(2.0, 0.0), sq(0.0, 10.0), tri],
            fragment: vec![0, 0, 0, 1, 2],
            softened: vec![false, true, false, false, true],
            stress: vec![
                [1e6, 0.0, 0.0],
                [0.0, -2e6, 0.0],
                [3e5, 3e5, 1e5],
                [0.0; 3],
                [-4e6, 1e6, 0.0],
            ],
            displacement: (0..5).map(|i| vec2(1e-3 * f64::from(i), 0.0)).collect(),
            indenter: sq(0.0, 1.0),
        }
    }

    fn opts(viewport: Option<[f64; 4]>, mirror: bool, colouring: Colouring) -> SvgOptions {
        let title = Some("A <b> & \"c\"".into());
        SvgOptions {
            viewport,
            mirror,
            colouring,
            title,
            ..SvgOptions::default()
        }
    }

    fn parse<T: std::str::FromStr<Err: fmt::Debug>>(words: &[&str]) -> Vec<T> {
        words.iter().map(|s| s.parse().unwrap()).collect()
    }

    /// Without a viewport every element is drawn once as a `<polygon>`, the indenter once as a
    /// `<path>`; the title is escaped; caption and `<svg …>…</svg>` envelope are present.
    #[test]
    fn svg_draws_every_element() {
        let s = svg(&frame(), &opts(None, false, Fragment));
        assert!(s.starts_with("<svg") && s.ends_with("</svg>"));
        assert_eq!(s.matches("<polygon").count(), 5);
        assert_eq!(s.matches("<path").count(), 1);
        assert!(s.contains(">t = 0.1250 s, penetration = 12.30 mm<"));
        assert!(s.contains(">A &lt;b&gt; &amp; &quot;c&quot;<") && !s.contains("<b>"));
        assert!(!s.contains("linearGradient"), "no colour bar for fragments");
    }

    /// A viewport culls elements entirely outside it (the square at y = 10); mirroring doubles
    /// the polygons drawn; scalar colourings add a labelled colour bar with min and max.
    #[test]
    fn svg_culls_mirrors_and_labels() {
        let vp = Some([-3.0, -0.5, 3.0, 2.0]);
        let count = |o| svg(&frame(), &o).matches("<polygon").count();
        assert_eq!(count(opts(vp, false, Fragment)), 4);
        assert_eq!(count(opts(vp, true, Fragment)), 8);
        assert_eq!(count(opts(None, true, Fragment)), 10);
        let has = |c, text| svg(&frame(), &opts(vp, true, c)).contains(text);
        assert!(has(StressVonMises, ">von Mises stress (MPa)<"));
        assert!(has(MeanStress, ">mean in-plane stress (MPa)<"));
        assert!(has(Displacement, ">|displacement| (mm)<") && has(Displacement, ">4.000<"));
        // Von Mises range 0 … sqrt(21) MPa (the triangle); mean stress ±1.5 MPa.
        assert!(has(StressVonMises, ">0<") && has(StressVonMises, ">4.583<"));
        assert!(has(MeanStress, ">-1.500<") && has(MeanStress, ">1.500<"));
    }

    /// The VTU has consistent counts, offsets ending at the vertex count, all types 7, in-range
    /// connectivity, and points that parse back to the input coordinates bit for bit.
    #[test]
    fn vtu_is_consistent_and_round_trips() {
        let f = frame();
        let v = vtu(&f);
        let n_pts: usize = f.polygons.iter().map(Vec::len).sum();
        assert!(v.contains(&format!(r#"NumberOfPoints="{n_pts}" NumberOfCells="5""#)));
        let body = |name: &str| -> Vec<&str> {
            let start = v.find(&format!(r#"Name="{name}""#)).unwrap();
            let rest = &v[start + v[start..].find('>').unwrap() + 1..];
            let end = rest.find("</DataArray>").unwrap();
            rest[..end].split_whitespace().collect()
        };
        assert_eq!(parse::<usize>(&body("offsets")).last(), Some(&n_pts));
        assert_eq!(parse::<u8>(&body("types")), [7; 5]);
        let conn = parse::<usize>(&body("connectivity"));
        assert!(conn.len() == n_pts && conn.iter().all(|&k| k < n_pts));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let pts = f.polygons.iter().flatten();
        let want: Vec<f64> = pts.flat_map(|p| [p.x, p.y, 0.0]).collect();
        assert_eq!(bits(&parse(&body("Points"))), bits(&want));
        assert_eq!((body("stress").len(), body("displacement").len()), (15, 15));
        assert_eq!(body("von_mises")[0], "1000000");
        assert_eq!(body("fragment"), ["0", "0", "0", "1", "2"]);
        assert_eq!(body("softened"), ["0", "1", "0", "0", "1"]);
        assert_eq!(body("TimeValue"), ["0.125"]);
    }

    /// Fragment colours are deterministic, cycle the palette by id, and the largest fragment is grey.
    #[test]
    fn fragment_colours() {
        let c = element_colours(&frame(), Fragment);
        assert_eq!(c, element_colours(&frame(), Fragment));
        assert_eq!(c, [GREY, GREY, GREY, PALETTE[1], PALETTE[2]]);
        let mut f = frame();
        f.fragment = vec![0, 1, 1, 1, 12];
        let c = element_colours(&f, Fragment);
        assert_eq!(c, [PALETTE[0], GREY, GREY, GREY, PALETTE[2]]);
    }

    /// Scalar colourings map the frame's minimum and maximum to the ends of their colour maps (and
    /// zero mean stress to the diverging map's centre); softened elements are red.
    #[test]
    fn scalar_colours_span_the_map() {
        let f = frame();
        let vm = element_colours(&f, StressVonMises);
        assert_eq!((vm[3], vm[4]), (VIRIDIS[0], VIRIDIS[8]));
        let d = element_colours(&f, Displacement);
        assert_eq!((d[0], d[4]), (VIRIDIS[0], VIRIDIS[8]));
        // Mean stresses 0.5, -1, 0.3, 0, -1.5 MPa: symmetric range ±1.5 MPa.
        let m = element_colours(&f, MeanStress);
        assert_eq!((m[4], m[3]), (DIVERGING[0], DIVERGING[2]));
        assert_eq!(sample(&VIRIDIS, 0.5), VIRIDIS[4]);
        // Halfway between the first two control points.
        assert_eq!(sample(&DIVERGING, 0.125), 0x4488be);
        let s = element_colours(&f, Softened);
        assert_eq!(s, [GREY, SOFTENED, GREY, GREY, SOFTENED]);
    }
}
