//! Topology changes of fracture: splitting an element through its centroid (children, bonds
//! and supports handed to the child owning each edge piece, hanging vertices on the neighbours),
//! and the fragments (connected clusters of intact bonds).
//!
//! A split conserves area, mass, momentum and angular momentum exactly: each child inherits the
//! parent's affine motion (`c' = c + F (X_c' − X_c)`, `ċ' = ċ + Ḟ (X_c' − X_c)`, same `F`, `Ḟ`),
//! stress and plastic state. The parent's bonds and supports go to the child owning each edge
//! piece; an edge the cut crosses gives two bonds, and the neighbour across it gains the cut point
//! as a hanging vertex.

use crate::bond::{BondState, Bonds, edge_index_of};
use crate::boundary::{Boundary, Support, ground_bond};
use crate::element::Elements;
use crate::geometry;
use crate::math::{Mat2, Real, Vec2, perp};
use crate::mesh::{BoundaryEdge, SharedEdge};

/// What a split may not make: children below an area or with too sharp a corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitGuards {
    /// Smallest child area, m².
    pub min_area: Real,
    /// Smallest child area as a fraction of its parent's, −.
    pub min_area_fraction: Real,
    /// Smallest interior angle of a child, radians.
    pub min_angle_rad: Real,
}

/// The parts of a system a split edits: elements, bonds and supports.
pub struct Topology<'a> {
    /// Elements (a split replaces one and appends one).
    pub elements: &'a mut Elements,
    /// Bonds (re-assigned, re-integrated, and one added per cut edge).
    pub bonds: &'a mut Bonds,
    /// Supports (ground bonds re-assigned likewise).
    pub boundary: &'a mut Boundary,
    /// The nodes of a conforming continuum (none: bonded), which a split keeps conforming
    /// ([`Topology::split_conforming`]).
    pub nodes: Option<&'a mut crate::nodes::Nodes>,
    /// The strain measure of the elements, which a dissolved mixing cell needs
    /// ([`Elements::unmix`]).
    pub strain: crate::integrator::StrainMeasure,
}

impl Topology<'_> {
    /// Splits element `i` through its centroid along the better of two current-frame directions
    /// `d1`, `d2`: `i` keeps one child and the other is appended. Its bonds and ground bonds go to
    /// the child owning each edge piece (`ground_penalty` p_b, Pa, re-integrates the supports).
    /// Returns the appended child's index, or `None` if the guards refuse both lines.
    pub fn split_element(
        &mut self,
        i: usize,
        (d1, d2): (Vec2, Vec2),
        guards: &SplitGuards,
        ground_penalty: Real,
    ) -> Option<usize> {
        let (min_area, min_frac, min_angle) = (
            guards.min_area,
            guards.min_area_fraction,
            guards.min_angle_rad,
        );
        let el = &*self.elements;
        let poly = el.ref_polygon(i).to_vec();
        let parent_area = el.area[i];
        let finv = el.f[i].try_inverse().unwrap_or_else(Mat2::identity);
        // Try both candidate lines (reference directions), keep the more even split that passes.
        let mut best: Option<(Vec<Vec2>, Vec<Vec2>, Vec2, Real)> = None;
        for d in [d1, d2] {
            let dr = finv * d;
            if dr.norm() == 0.0 {
                continue;
            }
            let Some((p1, p2)) = geometry::split_through_centroid(&poly, dr) else {
                continue;
            };
            let (a1, a2) = (geometry::signed_area(&p1), geometry::signed_area(&p2));
            let ok = a1.min(a2) >= min_area.max(min_frac * parent_area)
                && geometry::min_interior_angle(&p1) >= min_angle
                && geometry::min_interior_angle(&p2) >= min_angle;
            let balance = a1.min(a2);
            if ok && best.as_ref().is_none_or(|b| balance > b.3) {
                best = Some((p1, p2, dr, balance));
            }
        }
        let (p1, p2, dr, _) = best?;
        let xc = el.ref_centroid[i];
        // The parent's bonded edges, read before its reference geometry changes.
        let parent_bonds: Vec<(usize, SharedEdge)> = (0..self.bonds.len())
            .filter(|&k| self.bonds.a[k] as usize == i || self.bonds.b[k] as usize == i)
            .map(|k| (k, self.bonds.shared_edge(k)))
            .collect();
        let rho = el.mass[i] / el.area[i];
        let normal = perp(&dr).normalize(); // first piece: (x − xc)·normal ≤ 0 (right of dr)
        // Children: i keeps p1, j = new gets p2.
        let j = self.elements.len();
        self.elements.push_polygon(&p2, rho);
        self.elements.set_reference(i, &p1, rho);
        self.elements.inherit(i, xc, j);
        self.elements.inherit(i, xc, i);
        // The cut points, bit-identical in both children.
        let cut: Vec<Vec2> = p1.iter().filter(|p| p2.contains(p)).copied().collect();
        let side = |x: &Vec2| (x - xc).dot(&normal);
        let tol = 1e-9 * parent_area.sqrt();
        let owner = |x0: &Vec2, x1: &Vec2| -> Option<usize> {
            let (s0, s1) = (side(x0), side(x1));
            if s0 <= tol && s1 <= tol {
                Some(i)
            } else if s0 >= -tol && s1 >= -tol {
                Some(j)
            } else {
                None
            }
        };
        // Bonds on the parent's edges.
        for (k, mut e) in parent_bonds {
            let (a, b) = (e.a as usize, e.b as usize);
            let assign = |e: &mut SharedEdge, child: usize| {
                if a == i {
                    e.a = child as u32;
                } else {
                    e.b = child as u32;
                }
            };
            match owner(&e.p0, &e.p1) {
                Some(child) => {
                    assign(&mut e, child);
                    self.bonds.reset(k, &e, self.elements);
                }
                None => {
                    let Some(x) = cut_point(&cut, &e.p0, &e.p1) else {
                        continue;
                    };
                    let other = if a == i { b } else { a };
                    insert_vertex(&mut self.elements.polygons[other], &e.p0, &e.p1, x);
                    let (c0, c1) = if side(&e.p0) <= 0.0 { (i, j) } else { (j, i) };
                    let mut first = SharedEdge { p1: x, ..e };
                    let mut second = SharedEdge { p0: x, ..e };
                    assign(&mut first, c0);
                    assign(&mut second, c1);
                    let (state, tl, cl) = (
                        self.bonds.state[k],
                        self.bonds.tension_limit[k],
                        self.bonds.cohesion_limit[k],
                    );
                    self.bonds.reset(k, &first, self.elements);
                    self.bonds.push(&second, self.elements);
                    let n = self.bonds.len() - 1;
                    self.bonds.state[n] = state;
                    self.bonds.tension_limit[n] = tl;
                    self.bonds.cohesion_limit[n] = cl;
                    self.reindex_bonds_of(other);
                }
            }
        }
        // Supports on the parent's edges.
        let pb = ground_penalty;
        let mut extra = Vec::new();
        for g in self.boundary.ground.iter_mut() {
            if g.element as usize != i {
                continue;
            }
            let [p0, p1] = g.edge;
            let support: Support = g.support;
            let edge = |el: usize, p0: Vec2, p1: Vec2| BoundaryEdge {
                element: el as u32,
                p0,
                p1,
            };
            match owner(&p0, &p1) {
                Some(child) => *g = ground_bond(&edge(child, p0, p1), self.elements, support, pb),
                None => {
                    let Some(x) = cut_point(&cut, &p0, &p1) else {
                        continue;
                    };
                    let (c0, c1) = if side(&p0) <= 0.0 { (i, j) } else { (j, i) };
                    *g = ground_bond(&edge(c0, p0, x), self.elements, support, pb);
                    extra.push(ground_bond(&edge(c1, x, p1), self.elements, support, pb));
                }
            }
        }
        self.boundary.ground.extend(extra);
        self.reindex_bonds_of(i);
        self.reindex_bonds_of(j);
        Some(j)
    }

    /// Recomputes the edge indices of every bond of element `e` (after its polygon changed).
    fn reindex_bonds_of(&mut self, e: usize) {
        for k in 0..self.bonds.len() {
            let (a, b) = (self.bonds.a[k] as usize, self.bonds.b[k] as usize);
            if a != e && b != e {
                continue;
            }
            let [p0, p1] = self.bonds.ends[k];
            self.bonds.edge_index[k] = [
                edge_index_of(self.elements.ref_polygon(a), p0, p1),
                edge_index_of(self.elements.ref_polygon(b), p1, p0),
            ];
        }
    }
}

/// The cut point on segment p0–p1 (one of the children's shared cut vertices strictly inside it).
fn cut_point(cut: &[Vec2], p0: &Vec2, p1: &Vec2) -> Option<Vec2> {
    let e = p1 - p0;
    let len2 = e.norm_squared();
    cut.iter()
        .copied()
        .filter(|x| {
            let t = (x - p0).dot(&e) / len2;
            let off = crate::math::cross(&e, &(x - p0)).abs() / len2.sqrt();
            t > 0.0 && t < 1.0 && off <= 1e-9 * len2.sqrt()
        })
        .min_by(|x, y| {
            let (dx, dy) = (
                crate::math::cross(&e, &(x - p0)).abs(),
                crate::math::cross(&e, &(y - p0)).abs(),
            );
            dx.total_cmp(&dy)
        })
}

/// Inserts `x` into polygon `poly` on its edge between `p0` and `p1` (either orientation).
fn insert_vertex(poly: &mut Vec<Vec2>, p0: &Vec2, p1: &Vec2, x: Vec2) {
    let m = poly.len();
    for k in 0..m {
        let (a, b) = (poly[k], poly[(k + 1) % m]);
        if (a == *p0 && b == *p1) || (a == *p1 && b == *p0) {
            poly.insert(k + 1, x);
            return;
        }
    }
}

/// Union–find root of `x` in the parent table `p`, with path halving.
pub(crate) fn find(p: &mut [u32], mut x: u32) -> u32 {
    while p[x as usize] != x {
        p[x as usize] = p[p[x as usize] as usize];
        x = p[x as usize];
    }
    x
}

/// Fragment id of every element (connected components of intact bonds, numbered by their lowest
/// element) and the number of fragments.
pub fn fragments(n: usize, bonds: &Bonds) -> (Vec<u32>, usize) {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for k in 0..bonds.len() {
        if bonds.state[k] == BondState::Intact {
            let (a, b) = (find(&mut parent, bonds.a[k]), find(&mut parent, bonds.b[k]));
            if a != b {
                let (lo, hi) = (a.min(b), a.max(b));
                parent[hi as usize] = lo;
            }
        }
    }
    let mut id = vec![u32::MAX; n];
    let mut count = 0;
    let out = (0..n as u32)
        .map(|i| {
            let r = find(&mut parent, i) as usize;
            if id[r] == u32::MAX {
                id[r] = count;
                count += 1;
            }
            id[r]
        })
        .collect();
    (out, count as usize)
}

/// The areas of the fragments other than the largest one (the intact body), m²: what
/// [`fragment_sizes`] returns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FragmentSizes {
    /// Their mean area (0 when there is only one fragment).
    pub mean: Real,
    /// The largest of them (0 when there is only one fragment).
    pub max: Real,
    /// Their total: the fragmented area.
    pub total: Real,
}

/// The areas of the fragments other than the largest one (the intact body): zeros when there is
/// only one.
pub fn fragment_sizes(ids: &[u32], count: usize, area: &[Real]) -> FragmentSizes {
    if count < 2 {
        return FragmentSizes::default();
    }
    let mut a = vec![0.0; count];
    for (i, &f) in ids.iter().enumerate() {
        a[f as usize] += area[i];
    }
    a.sort_by(|x, y| y.total_cmp(x));
    let rest = &a[1..];
    let total = rest.iter().sum::<Real>();
    FragmentSizes {
        mean: total / rest.len() as Real,
        max: rest[0],
        total,
    }
}
