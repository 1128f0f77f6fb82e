//! A 2:1-balanced quadtree mesh of the half layer of the indentation problem: fine under the
//! indenter, graded to coarse far away.
//!
//! The domain is `[0, W] × [0, H]`: symmetry line at `x = 0`, rigid base at `y = 0`, free top
//! surface at `y = H`, with the indenter of half-width `b` pressing `0 ≤ x ≤ b` of the top surface.
//! Cells live on an integer lattice in units of the fine size `h_f = b / n`; every cell is a power of
//! two times `h_f`. The root grid is anchored at the top-left corner `(0, H)` (where the fine zone
//! is), so cells that cross the domain boundary are clipped at the right side and the base only.

use super::{LatticeBuilder, Mesh};
use crate::math::{Real, Vec2};
use crate::validate::{InvalidField, check};
use std::collections::HashSet;

/// Parameters of the half-layer quadtree mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadtreeSpec {
    /// Domain width `W`, m: the mesh spans `0 ≤ x ≤ W` (rounded to a multiple of the fine size, see
    /// [`QuadtreeSpec::effective_domain`]). Default 60.
    pub half_width: Real,
    /// Layer thickness `H`, m: the mesh spans `0 ≤ y ≤ H` (rounded like `half_width`). Default 60.
    pub thickness: Real,
    /// Indenter half-width `b = B/2`, m. Default 0.5.
    pub indenter_half_width: Real,
    /// Mesh density `n`: elements across the indenter half-width, so the fine element size is
    /// `h_f = b / n`. May be non-integer, must be ≥ 1. Default 10.
    pub density: Real,
    /// Size of the fine zone in units of `b`: the box `[0, fine_zone·b] × [H − fine_zone·b, H]` is
    /// meshed at `h_f`. Must be > 0 with `fine_zone·b ≤ W, H`. Default 3.
    pub fine_zone: Real,
    /// Grading rate (dimensionless): the target element size is `h(d) = h_f + grading·d`, with `d`
    /// the distance (m) to the fine zone box. Cells are refined while larger than the target at
    /// their closest point to the box, so elements are between `h/2` and `h`. Must be > 0. Default
    /// 0.25.
    pub grading: Real,
    /// Extra refinement levels at the indenter's edge `(b, H)`, where the contact pressure and the
    /// velocity field of a plastic mechanism are singular: cells there are refined down to
    /// `h_f / 2^k`, graded back to `h_f` at the same rate `grading`, so the refined zone reaches
    /// about `grading⁻¹ (1 − 2^−k) h_f` from the edge. 0 (the default) adds none. At most 4.
    pub corner_levels: u32,
}

impl Default for QuadtreeSpec {
    /// The paper's `B = 1 m` case: a 60 m × 60 m half layer, `b = 0.5 m`, density 10.
    fn default() -> Self {
        Self {
            half_width: 60.0,
            thickness: 60.0,
            indenter_half_width: 0.5,
            density: 10.0,
            fine_zone: 3.0,
            grading: 0.25,
            corner_levels: 0,
        }
    }
}

impl QuadtreeSpec {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidField> {
        check(
            "half_width",
            self.half_width,
            |v| v > 0.0,
            "a positive width in m",
        )?;
        check(
            "thickness",
            self.thickness,
            |v| v > 0.0,
            "a positive thickness in m",
        )?;
        check(
            "indenter_half_width",
            self.indenter_half_width,
            |v| v > 0.0,
            "a positive half-width in m",
        )?;
        check("density", self.density, |v| v >= 1.0, "a density >= 1")?;
        let (b, w, h) = (self.indenter_half_width, self.half_width, self.thickness);
        check(
            "fine_zone",
            self.fine_zone,
            |v| v > 0.0 && v * b <= w && v * b <= h,
            "a positive size in units of b with fine_zone*b <= half_width and thickness",
        )?;
        check(
            "grading",
            self.grading,
            |v| v > 0.0,
            "a positive grading rate",
        )?;
        check(
            "corner_levels",
            Real::from(self.corner_levels),
            |v| v <= 4.0,
            "at most 4 extra levels at the indenter's edge",
        )
    }

    /// Fine element size `h_f = b / n`, m.
    pub fn fine_size(&self) -> Real {
        self.indenter_half_width / self.density
    }

    /// Smallest element size, m: `h_f / 2^k` with `k` the corner levels.
    pub fn smallest_size(&self) -> Real {
        self.fine_size() / self.fine_units() as Real
    }

    /// The fine size in lattice units, `2^k`.
    fn fine_units(&self) -> i64 {
        1 << self.corner_levels.min(4)
    }

    /// The meshed domain `(W_eff, H_eff)`, m: `W` and `H` rounded to the nearest multiple of the
    /// lattice unit `h_f / 2^k` (at least one), so that fine cells are exactly `h_f` square.
    pub fn effective_domain(&self) -> (Real, Real) {
        let (w, h) = self.lattice_domain();
        let u = self.smallest_size();
        (w as Real * u, h as Real * u)
    }

    /// `W` and `H` in lattice units (multiples of `h_f / 2^k`), at least 1.
    fn lattice_domain(&self) -> (i64, i64) {
        let u = self.smallest_size();
        let units = |len: Real| ((len / u).round() as i64).max(1);
        (units(self.half_width), units(self.thickness))
    }

    /// The leaves [`quadtree_layer`] makes before its 2:1 balancing, counted without building
    /// anything, by the same rule; a cell inside the fine zone counts as its area in fine cells
    /// at once. Stops with `Err(bound)` as soon as the count passes `bound` (also for a lattice
    /// too large to count, beyond 1e15 cells a side). Balancing only adds leaves, so this never
    /// overestimates the mesh.
    pub fn count_leaves_unbalanced(&self, bound: u64) -> Result<u64, u64> {
        let u = self.smallest_size();
        let units = |len: Real| (len / u).round().max(1.0);
        let (wf, hf) = (units(self.half_width), units(self.thickness));
        if !(wf * hf).is_finite() || wf > 1e15 || hf > 1e15 {
            return Err(bound);
        }
        let (w, h) = (wf as i64, hf as i64);
        let root = 1_i64 << (w.min(h) / 4).max(1).ilog2();
        let mut counter = Counter {
            rule: Rule::of(self, (w, h)),
            count: 0,
            bound,
        };
        for v in (0..h).step_by(root as usize) {
            for x in (0..w).step_by(root as usize) {
                counter.refine((x, v, root))?;
            }
        }
        Ok(counter.count)
    }
}

/// [`QuadtreeSpec::count_leaves_unbalanced`]'s walk.
struct Counter {
    rule: Rule,
    count: u64,
    bound: u64,
}

impl Counter {
    fn add(&mut self, n: u64) -> Result<(), u64> {
        self.count = self.count.saturating_add(n);
        if self.count > self.bound {
            Err(self.bound)
        } else {
            Ok(())
        }
    }

    fn refine(&mut self, c: Cell) -> Result<(), u64> {
        let (x, v, s) = c;
        let (w, h, f) = (self.rule.w, self.rule.h, self.rule.unit_fine);
        if self.rule.all_fine(c) {
            let n = ((w - x).min(s) / f) * ((h - v).min(s) / f);
            return self.add(n as u64);
        }
        if s > 1 && (self.rule.sliver(c) || self.rule.too_coarse(c)) {
            let t = s / 2;
            for (cx, cv) in [(x, v), (x + t, v), (x, v + t), (x + t, v + t)] {
                if cx < w && cv < h {
                    self.refine((cx, cv, t))?;
                }
            }
            Ok(())
        } else {
            self.add(1)
        }
    }
}

/// A square lattice cell: `[x, x + s] × [v, v + s]` with `v` the depth below the top surface, in
/// units of `h_f`. Cells of size `s` are aligned to multiples of `s`.
type Cell = (i64, i64, i64);

/// The refinement rule: lattice domain, fine zone and grading, all in lattice units
/// (`h_f / 2^k`). [`quadtree_layer`] builds with it and [`QuadtreeSpec::count_leaves_unbalanced`]
/// counts with it, so the two cannot drift apart.
struct Rule {
    w: i64,
    h: i64,
    fine: Real,
    grading: Real,
    /// The fine size `2^k`.
    unit_fine: i64,
    /// The indenter's edge `x = b`.
    corner: Real,
}

impl Rule {
    fn of(spec: &QuadtreeSpec, (w, h): (i64, i64)) -> Self {
        Self {
            w,
            h,
            fine: spec.fine_zone * spec.density * spec.fine_units() as Real,
            grading: spec.grading,
            unit_fine: spec.fine_units(),
            corner: spec.density * spec.fine_units() as Real,
        }
    }

    /// The target size with corner levels at the cell's closest point to the indenter's edge,
    /// `1 + grading·d`.
    fn corner_target(&self, (x, v, s): Cell) -> Real {
        let dx = (x as Real - self.corner)
            .max(self.corner - (x + s) as Real)
            .max(0.0);
        1.0 + self.grading * dx.hypot(v as Real)
    }

    /// The cell is larger than the target size at its closest point to the fine zone box
    /// (`2^k + grading·d`), or, with corner levels, to the indenter's edge (`1 + grading·d`).
    fn too_coarse(&self, c: Cell) -> bool {
        let (x, v, s) = c;
        let dx = (x as Real - self.fine).max(0.0);
        let dv = (v as Real - self.fine).max(0.0);
        if s as Real > self.unit_fine as Real + self.grading * dx.hypot(dv) {
            return true;
        }
        if self.unit_fine == 1 {
            return false;
        }
        s as Real > self.corner_target(c)
    }

    /// The cell crosses the boundary and keeps at most half its size inside in some direction: it
    /// would be a sliver (aspect ratio ≥ 2). Clipped leaves thus have aspect ratio < 2.
    fn sliver(&self, (x, v, s): Cell) -> bool {
        2 * (self.w - x).min(s) <= s || 2 * (self.h - v).min(s) <= s
    }

    /// Every cell of `c` splits down to the fine size: it lies wholly inside the fine zone and
    /// clear of the indenter edge's finer cells.
    fn all_fine(&self, c: Cell) -> bool {
        let (x, v, s) = c;
        let f = self.unit_fine;
        s > f
            && ((x + s) as Real) <= self.fine
            && ((v + s) as Real) <= self.fine
            && (f == 1 || self.corner_target(c) >= f as Real)
    }
}

/// The refinement state: the rule, the root size and the leaves.
struct Tree {
    rule: Rule,
    root: i64,
    leaves: HashSet<Cell>,
}

impl Tree {
    /// Splits `c` into its children inside the domain, splitting slivers further (and, during the
    /// initial build, cells that are too coarse); the new leaves are appended to `out`.
    fn subdivide(&mut self, c: Cell, grade: bool, out: &mut Vec<Cell>) {
        let (x, v, s) = c;
        let t = s / 2;
        for (cx, cv) in [(x, v), (x + t, v), (x, v + t), (x + t, v + t)] {
            if cx < self.rule.w && cv < self.rule.h {
                self.refine(cx, cv, t, grade, out);
            }
        }
    }

    fn refine(&mut self, x: i64, v: i64, s: i64, grade: bool, out: &mut Vec<Cell>) {
        let c = (x, v, s);
        if s > 1 && (self.rule.sliver(c) || (grade && self.rule.too_coarse(c))) {
            self.subdivide(c, grade, out);
        } else {
            self.leaves.insert(c);
            out.push(c);
        }
    }

    /// The leaf containing the unit lattice square at `(x, v)`, if it is in the domain.
    fn leaf_at(&self, x: i64, v: i64) -> Option<Cell> {
        if x < 0 || v < 0 || x >= self.rule.w || v >= self.rule.h {
            return None;
        }
        let mut s = 1;
        while s <= self.root {
            let c = (x - x % s, v - v % s, s);
            if self.leaves.contains(&c) {
                return Some(c);
            }
            s *= 2;
        }
        None
    }

    /// Refines until no leaf has an edge neighbour more than twice its size. Splitting is forced
    /// only where any balanced refinement must split, so the result does not depend on the order.
    fn balance(&mut self, mut work: Vec<Cell>) {
        while let Some(c) = work.pop() {
            if !self.leaves.contains(&c) {
                continue;
            }
            let (x, v, s) = c;
            let m = s / 2;
            for (px, pv) in [
                (x - 1, v + m),
                (x + s, v + m),
                (x + m, v - 1),
                (x + m, v + s),
            ] {
                if let Some(n) = self.leaf_at(px, pv).filter(|n| n.2 > 2 * s) {
                    self.leaves.remove(&n);
                    self.subdivide(n, false, &mut work);
                    // The new neighbour may still be too large.
                    work.push(c);
                }
            }
        }
    }
}

/// Meshes the half layer with a 2:1-balanced quadtree of squares (and clipped rectangles at the
/// right side and the base): exactly `h_f = b / n` in the fine zone, graded to at most about
/// `min(W, H)/4` far away.
///
/// The mesh spans `[0, W_eff] × [0, H_eff]` (see [`QuadtreeSpec::effective_domain`]); vertices are
/// lattice points times `h_f`, so the fine cells are exactly `h_f` wide and, for integer `n`,
/// exactly `n` elements lie under the indenter. Polygons are counter-clockwise, with hanging
/// vertices listed so that every shared edge piece is an edge of both polygons, ordered by their
/// lower-left corner `(y, x)`. Clipped cells keep more than half their size in each direction, so
/// every element has aspect ratio < 2.
///
/// The spec should pass [`QuadtreeSpec::validate`]; an invalid one gives a meaningless mesh.
pub fn quadtree_layer(spec: &QuadtreeSpec) -> Mesh {
    let (w, h) = spec.lattice_domain();
    let levels = (w.min(h) / 4).max(1).ilog2();
    let root = 1_i64 << levels;
    let mut tree = Tree {
        rule: Rule::of(spec, (w, h)),
        root,
        leaves: HashSet::new(),
    };
    let mut leaves = Vec::new();
    for v in (0..h).step_by(root as usize) {
        for x in (0..w).step_by(root as usize) {
            tree.refine(x, v, root, true, &mut leaves);
        }
    }
    tree.balance(leaves);

    // Lattice rectangles (x0, y0, x1, y1) with y up, sorted by lower-left corner.
    let mut rects: Vec<_> = tree
        .leaves
        .iter()
        .map(|&(x, v, s)| (h - (v + s).min(h), x, (x + s).min(w), h - v))
        .collect();
    rects.sort_unstable();
    let mut b = LatticeBuilder::default();
    for (y0, x0, x1, y1) in rects {
        b.polygon(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)]);
    }
    b.insert_hanging_vertices();
    let u = spec.smallest_size();
    b.finish(Vec2::zeros(), u, u)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{is_convex, signed_area};

    fn with_density(n: Real) -> QuadtreeSpec {
        QuadtreeSpec {
            density: n,
            ..QuadtreeSpec::default()
        }
    }

    /// Bounding box `(x0, y0, x1, y1)` of polygon `i`, m.
    fn bbox(m: &Mesh, i: usize) -> (Real, Real, Real, Real) {
        m.polygon(i).iter().fold(
            (
                Real::INFINITY,
                Real::INFINITY,
                -Real::INFINITY,
                -Real::INFINITY,
            ),
            |(a, b, c, d), p| (a.min(p.x), b.min(p.y), c.max(p.x), d.max(p.y)),
        )
    }

    /// Specs that exercise clipping: the paper case, and odd sizes with a non-integer density
    /// (remainders at the right side and the base, including sliver-prone ones).
    fn specs() -> Vec<QuadtreeSpec> {
        let odd = QuadtreeSpec {
            half_width: 7.3,
            thickness: 5.1,
            indenter_half_width: 0.37,
            density: 3.7,
            fine_zone: 2.0,
            grading: 0.4,
            corner_levels: 0,
        };
        vec![
            QuadtreeSpec::default(),
            with_density(5.0),
            odd,
            QuadtreeSpec {
                half_width: 20.1,
                thickness: 12.9,
                indenter_half_width: 1.0,
                density: 4.0,
                fine_zone: 1.5,
                grading: 0.2,
                corner_levels: 0,
            },
            QuadtreeSpec {
                corner_levels: 2,
                ..with_density(5.0)
            },
            QuadtreeSpec {
                corner_levels: 1,
                ..odd
            },
        ]
    }

    /// The mesh tiles the effective domain: areas sum to `W_eff·H_eff` (1e-12 relative), every
    /// polygon is convex and counter-clockwise (`is_convex`, 1e-12), and the boundary edges add up
    /// to the perimeter `2(W_eff + H_eff)` (1e-12 relative), so every interior edge piece is shared.
    #[test]
    fn tiles_the_effective_domain() {
        for spec in specs() {
            spec.validate().unwrap();
            let m = quadtree_layer(&spec);
            let (w, h) = spec.effective_domain();
            let total: Real = (0..m.len()).map(|i| signed_area(&m.polygon(i))).sum();
            assert!(
                (total - w * h).abs() < 1e-12 * w * h,
                "{spec:?}: area {total}"
            );
            for i in 0..m.len() {
                assert!(is_convex(&m.polygon(i), 1e-12), "polygon {i} not convex");
            }
            let boundary: Real = m
                .boundary_edges()
                .iter()
                .map(|e| (e.p1 - e.p0).norm())
                .sum();
            let perimeter = 2.0 * (w + h);
            assert!(
                (boundary - perimeter).abs() < 1e-12 * perimeter,
                "{spec:?}: boundary {boundary}"
            );
        }
    }

    /// 2:1 balance. Each element's quadtree cell size is the next power of two (in lattice units,
    /// `h_f / 2^k`)
    /// of its longest side — exact for squares and for clipped cells, which keep more than half
    /// their size in each direction. Across every shared edge the cell sizes differ by at most a
    /// factor 2 (exact integers), and two square elements differ in area by at most a factor 4
    /// (+1e-9). Every element has aspect ratio < 2.
    #[test]
    fn neighbours_are_two_to_one_balanced() {
        for spec in specs() {
            let m = quadtree_layer(&spec);
            let hf = spec.smallest_size();
            let cells: Vec<(u64, bool)> = (0..m.len())
                .map(|i| {
                    let (x0, y0, x1, y1) = bbox(&m, i);
                    let (a, b) = (((x1 - x0) / hf).round(), ((y1 - y0) / hf).round());
                    assert!(a.max(b) < 2.0 * a.min(b), "aspect {a} x {b}");
                    ((a.max(b) as u64).next_power_of_two(), a == b)
                })
                .collect();
            let shared = m.shared_edges();
            assert!(!shared.is_empty());
            for e in shared {
                let ((sa, qa), (sb, qb)) = (cells[e.a as usize], cells[e.b as usize]);
                assert!(sa.max(sb) <= 2 * sa.min(sb), "cells {sa} and {sb}");
                if qa && qb {
                    let aa = signed_area(&m.polygon(e.a as usize));
                    let ab = signed_area(&m.polygon(e.b as usize));
                    assert!(aa.max(ab) <= (4.0 + 1e-9) * aa.min(ab));
                }
            }
        }
    }

    /// Under the indenter (top surface, `0 ≤ x ≤ b`) lie exactly `n` elements, each `b/n` wide
    /// (1e-12 relative), for n = 5, 10, 20; and every element touching the fine zone box is an
    /// `h_f × h_f` square (1e-12 relative).
    #[test]
    fn indenter_sees_density_fine_elements() {
        for n in [5.0, 10.0, 20.0] {
            let spec = with_density(n);
            let m = quadtree_layer(&spec);
            let (_, h) = spec.effective_domain();
            let (b, hf) = (spec.indenter_half_width, spec.fine_size());
            let zone = spec.fine_zone * b;
            let tol = 1e-12 * hf;
            let mut under = 0;
            for i in 0..m.len() {
                let (x0, y0, x1, y1) = bbox(&m, i);
                if (y1 - h).abs() < tol && x1 <= b + tol {
                    under += 1;
                    assert!((x1 - x0 - b / n).abs() < tol, "width {}", x1 - x0);
                }
                if x0 < zone - tol && y1 > h - zone + tol {
                    assert!((x1 - x0 - hf).abs() < tol && (y1 - y0 - hf).abs() < tol);
                }
            }
            assert_eq!(under, n as usize);
        }
    }

    /// Corner levels refine the indenter's edge `(b, H)` and nothing else: for k = 1, 2, 3 at
    /// density 10, the elements that touch the edge point are squares of side `h_f / 2^k`, the
    /// smallest anywhere (1e-12 relative); every element of the fine zone farther than `4 h_f`
    /// from the edge (where the grading 0.25 has grown the size back to `h_f`) is an `h_f` square
    /// as without corner levels (1e-12 relative); and under the indenter the elements still span
    /// `[0, b]` exactly (their widths sum to b, 1e-12 relative).
    #[test]
    fn corner_levels_refine_the_indenter_edge() {
        let base = quadtree_layer(&with_density(10.0)).len();
        for k in 1..=3 {
            let spec = QuadtreeSpec {
                corner_levels: k,
                ..with_density(10.0)
            };
            spec.validate().unwrap();
            let m = quadtree_layer(&spec);
            let (_, h) = spec.effective_domain();
            let (b, hf, hs) = (
                spec.indenter_half_width,
                spec.fine_size(),
                spec.smallest_size(),
            );
            assert!((hs - hf / Real::from(1u32 << k)).abs() < 1e-12 * hf);
            let zone = spec.fine_zone * b;
            let tol = 1e-12 * hf;
            let (mut at_edge, mut under) = (0, 0.0);
            for i in 0..m.len() {
                let (x0, y0, x1, y1) = bbox(&m, i);
                let side = (x1 - x0).max(y1 - y0);
                assert!(side > hs - tol, "element {i} smaller than h_f/2^k");
                if (y1 - h).abs() < tol && (x0 - b).abs().min((x1 - b).abs()) < tol {
                    at_edge += 1;
                    assert!((x1 - x0 - hs).abs() < tol && (y1 - y0 - hs).abs() < tol);
                }
                if (y1 - h).abs() < tol && x1 <= b + tol {
                    under += x1 - x0;
                }
                let dx = (x0 - b).max(b - x1).max(0.0);
                let far = dx.hypot(h - y1) > 4.0 * hf;
                if far && x0 < zone - tol && y1 > h - zone + tol && x1 <= zone + tol {
                    assert!(
                        (x1 - x0 - hf).abs() < tol && (y1 - y0 - hf).abs() < tol,
                        "k {k}: element {i} at ({x0}, {y0}) is {} x {}",
                        x1 - x0,
                        y1 - y0
                    );
                }
            }
            assert_eq!(at_edge, 2, "k {k}: elements at the edge");
            assert!((under - b).abs() < 1e-12 * b, "k {k}: under {under}");
            eprintln!("corner levels {k}: {} elements ({base} without)", m.len());
        }
    }

    /// Element counts of the paper mesh (default spec) at n = 5, 10, 20. The fine zone holds
    /// `(3n)²` elements and dominates, so the count grows nearly as n²: count(20)/count(10) in
    /// [2.5, 4.5] (design bound). The grading reaches cells at least 16× the fine size (in side).
    #[test]
    fn paper_mesh_counts_and_grading() {
        let mut counts = Vec::new();
        for n in [5.0, 10.0, 20.0] {
            let spec = with_density(n);
            let m = quadtree_layer(&spec);
            let sides: Vec<Real> = (0..m.len())
                .map(|i| {
                    let (x0, y0, x1, y1) = bbox(&m, i);
                    (x1 - x0).max(y1 - y0)
                })
                .collect();
            let (lo, hi) = sides
                .iter()
                .fold((Real::INFINITY, 0.0 as Real), |(lo, hi), &s| {
                    (lo.min(s), hi.max(s))
                });
            eprintln!(
                "density {n}: {} elements, sides {lo:.4} to {hi:.4} m ({}x)",
                m.len(),
                (hi / lo).round()
            );
            assert!(m.len() as Real >= (3.0 * n).powi(2));
            assert!(hi >= 16.0 * lo, "largest {hi}, finest {lo}");
            counts.push(m.len() as Real);
        }
        let ratio = counts[2] / counts[1];
        assert!((2.5..=4.5).contains(&ratio), "count ratio {ratio}");
    }

    /// The mesher is deterministic: two calls give identical meshes (exact equality).
    #[test]
    fn mesh_is_deterministic() {
        for spec in specs() {
            assert_eq!(quadtree_layer(&spec), quadtree_layer(&spec));
        }
    }

    /// `validate` accepts the default and names the offending field (exact field names).
    #[test]
    fn validate_names_fields() {
        let d = QuadtreeSpec::default();
        assert!(d.validate().is_ok());
        let bad = [
            (
                QuadtreeSpec {
                    half_width: 0.0,
                    ..d
                },
                "half_width",
            ),
            (
                QuadtreeSpec {
                    thickness: -1.0,
                    ..d
                },
                "thickness",
            ),
            (
                QuadtreeSpec {
                    indenter_half_width: Real::NAN,
                    ..d
                },
                "indenter_half_width",
            ),
            (QuadtreeSpec { density: 0.5, ..d }, "density"),
            (
                QuadtreeSpec {
                    fine_zone: 0.0,
                    ..d
                },
                "fine_zone",
            ),
            (
                QuadtreeSpec {
                    thickness: 1.0,
                    ..d
                },
                "fine_zone",
            ),
            (QuadtreeSpec { grading: 0.0, ..d }, "grading"),
            (
                QuadtreeSpec {
                    corner_levels: 5,
                    ..d
                },
                "corner_levels",
            ),
        ];
        for (spec, field) in bad {
            assert_eq!(spec.validate().unwrap_err().field, field);
        }
    }
}
