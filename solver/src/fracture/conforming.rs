//! A split through the centroid in the conforming continuum, keeping the mesh conforming.
//!
//! The parent triangle `(v_k, v_{k+1}, v_{k+2})` is cut by the line through its centroid; the
//! line leaves one vertex `v_k` alone and crosses the edges at `p` (on `v_k v_{k+1}`) and `q` (on
//! `v_{k+2} v_k`), at fractions `t_p`, `t_q` from `v_k` with `1/t_p + 1/t_q = 3`, so both lie in
//! [½, 1]. A cut point within [`SNAP`] of the far vertex is moved onto it (the cut then runs
//! through that vertex and makes two triangles), so no sliver is left on a neighbour. Otherwise
//! the children are the triangle `(v_k, p, q)` and the quadrilateral `(p, v_{k+1}, v_{k+2}, q)`,
//! fanned along its better diagonal into two triangles joined by an intact bond. If the guards
//! refuse the centroid cuts of both lines (a piece, or a bisected neighbour's half, would be a
//! sliver), the cut with one end snapped onto a far vertex is tried instead, whatever its
//! distance: the element still splits, along a line that misses the centroid, rather than stop
//! the run on a mesh artefact (on the calibrated scene the guards refused the first split of
//! every constant-strength case of `size-strength`).
//!
//! Each cut point strictly inside an edge is a new node, placed by the parent's affine motion.
//! Across an intact edge the neighbour triangle is bisected at the cut point (newest-vertex
//! bisection: the new edge runs from the cut point to the neighbour's opposite vertex, and an
//! intact bond joins the halves), so every element stays a triangle and every node is shared;
//! across a broken edge or a free face nothing else changes. The cut line itself is a crack: no
//! bond joins the children across it. Where it reaches a free face or another crack the node
//! there separates ([`crate::nodes::Nodes::separate`]); where it ends inside intact material the
//! node stays shared (a crack tip), as a constant-strain mesh requires.
//!
//! Each new element inherits the affine motion, stress and plastic state of the element it came
//! from. Each triangle's lumped nodal masses carry the momentum of its affine velocity field
//! exactly, so the pieces of a split conserve mass and linear momentum; the lumped kinetic energy
//! changes slightly (the step books the change as fracture energy).

use super::SplitGuards;
use super::topology::Topology;
use crate::bond::BondState;
use crate::element::FREE;
use crate::geometry;
use crate::math::{Mat2, Real, Vec2, cross};
use crate::mesh::SharedEdge;

/// A cut point this close to the far end of its edge (as a fraction of the edge) is moved onto
/// the vertex there.
pub const SNAP: Real = 0.1;

/// Where a cut crosses the parent's edges.
#[derive(Clone, Debug)]
struct Cut {
    /// The children, counter-clockwise (before the quadrilateral is fanned).
    pieces: [Vec<Vec2>; 2],
    /// New points strictly inside parent edges: (edge index k of the parent, point).
    points: Vec<(usize, Vec2)>,
}

/// The cut of triangle `p` (counter-clockwise) along the line through its centroid with reference
/// direction `d`, with the snap. None for a degenerate line.
fn cut_triangle(p: &[Vec2], d: Vec2) -> Option<Cut> {
    let xc = (p[0] + p[1] + p[2]) / 3.0;
    let s: [Real; 3] = std::array::from_fn(|k| cross(&d, &(p[k] - xc)));
    // The lone vertex: the one on the other side of the line from both others.
    let lone = (0..3).find(|&k| s[k] * s[(k + 1) % 3] < 0.0 && s[k] * s[(k + 2) % 3] < 0.0);
    let Some(k) = lone else {
        // The line runs through vertex v and crosses the opposite edge (index a, from p[a] to
        // p[b]).
        let v = (0..3).find(|&k| s[k] == 0.0)?;
        let (a, b) = ((v + 1) % 3, (v + 2) % 3);
        if s[a] * s[b] >= 0.0 {
            return None;
        }
        let x = p[a] + (p[b] - p[a]) * (s[a] / (s[a] - s[b]));
        return Some(Cut {
            pieces: [vec![p[v], p[a], x], vec![p[v], x, p[b]]],
            points: vec![(a, x)],
        });
    };
    let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
    let (v0, v1, v2) = (p[k], p[k1], p[k2]);
    let tp = s[k] / (s[k] - s[k1]);
    let tq = s[k] / (s[k] - s[k2]);
    let (pp, qq) = (v0 + (v1 - v0) * tp, v0 + (v2 - v0) * tq);
    Some(if tp > 1.0 - SNAP {
        // p moves onto v1: the cut runs from v1 to q (on edge k2, from v2 to v0).
        Cut {
            pieces: [vec![v0, v1, qq], vec![v1, v2, qq]],
            points: vec![(k2, qq)],
        }
    } else if tq > 1.0 - SNAP {
        // q moves onto v2: the cut runs from p (on edge k) to v2.
        Cut {
            pieces: [vec![v0, pp, v2], vec![pp, v1, v2]],
            points: vec![(k, pp)],
        }
    } else {
        Cut {
            pieces: [vec![v0, pp, qq], vec![pp, v1, v2, qq]],
            points: vec![(k, pp), (k2, qq)],
        }
    })
}

/// The cuts of triangle `p` along direction `d` with one end moved onto the far vertex of its
/// edge whatever its distance: the fallbacks for a cut whose own pieces, or whose bisected
/// neighbours' halves, the guards refuse (a cut point near a vertex leaves a sliver there). Each
/// makes two triangles and bisects at most one neighbour; the cut no longer runs through the
/// centroid. Empty when the cut already runs through a vertex.
fn snapped_cuts(p: &[Vec2], d: Vec2) -> Vec<Cut> {
    let xc = (p[0] + p[1] + p[2]) / 3.0;
    let s: [Real; 3] = std::array::from_fn(|k| cross(&d, &(p[k] - xc)));
    let Some(k) = (0..3).find(|&k| s[k] * s[(k + 1) % 3] < 0.0 && s[k] * s[(k + 2) % 3] < 0.0)
    else {
        return Vec::new();
    };
    let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
    let (v0, v1, v2) = (p[k], p[k1], p[k2]);
    let tp = s[k] / (s[k] - s[k1]);
    let tq = s[k] / (s[k] - s[k2]);
    let (pp, qq) = (v0 + (v1 - v0) * tp, v0 + (v2 - v0) * tq);
    vec![
        Cut {
            pieces: [vec![v0, v1, qq], vec![v1, v2, qq]],
            points: vec![(k2, qq)],
        },
        Cut {
            pieces: [vec![v0, pp, v2], vec![pp, v1, v2]],
            points: vec![(k, pp)],
        },
    ]
}

/// The better fan of a convex quadrilateral (the diagonal whose triangles have the larger
/// smallest angle).
fn fan_quad(q: &[Vec2]) -> [Vec<Vec2>; 2] {
    let a = [vec![q[0], q[1], q[2]], vec![q[0], q[2], q[3]]];
    let b = [vec![q[0], q[1], q[3]], vec![q[1], q[2], q[3]]];
    let worst = |t: &[Vec<Vec2>; 2]| {
        geometry::min_interior_angle(&t[0]).min(geometry::min_interior_angle(&t[1]))
    };
    if worst(&b) > worst(&a) { b } else { a }
}

impl Topology<'_> {
    /// Whether every triangle `cut` would make passes the guards' smallest area and angle: the
    /// children as fanned (the quadrilateral's two triangles) and the halves of each neighbour
    /// bisected across an intact edge (`on_edge`, the parent's bonds by edge index).
    fn made_triangles_pass(
        &self,
        cut: &Cut,
        on_edge: &[Option<usize>; 3],
        i: usize,
        guards: &SplitGuards,
    ) -> bool {
        let passes = |t: &[Vec2]| {
            geometry::signed_area(t) >= guards.min_area
                && geometry::min_interior_angle(t) >= guards.min_angle_rad
        };
        for piece in &cut.pieces {
            if piece.len() == 4 && !fan_quad(piece).iter().all(|t| passes(t)) {
                return false;
            }
        }
        for &(k, x) in &cut.points {
            let Some(b) = on_edge[k] else { continue };
            if self.bonds.state[b] != BondState::Intact {
                continue;
            }
            let other = if self.bonds.a[b] as usize == i {
                self.bonds.b[b] as usize
            } else {
                self.bonds.a[b] as usize
            };
            let q = self.elements.ref_polygon(other);
            let Some(e) = (0..3).find(|&e| on_segment(&x, &q[e], &q[(e + 1) % 3])) else {
                continue;
            };
            let (u0, u1, w) = (q[e], q[(e + 1) % 3], q[(e + 2) % 3]);
            if !passes(&[u0, x, w]) || !passes(&[x, u1, w]) {
                return false;
            }
        }
        true
    }

    /// Splits triangle `i` of a conforming continuum through its centroid along the better of
    /// two current-frame directions (as [`Topology::split_element`]; the guards apply to the two
    /// children before the quadrilateral is fanned, and their smallest area and angle to every
    /// triangle the split makes: the fan's two and each bisected neighbour's halves, which
    /// unguarded made slivers of 1% of the smallest element's area that cut the step 30-fold in
    /// the calibrated B = 1 m case run past the paper's stop). `i` keeps one piece, the others and the
    /// second halves of bisected neighbours are appended. Returns each appended element with the
    /// element it came from (the parent, or the bisected neighbour that keeps its first half),
    /// and whether the cut had to be snapped onto a vertex ([`snapped_cuts`]: the guards refused
    /// both centroid cuts); `None` if the guards refuse every cut.
    pub fn split_conforming(
        &mut self,
        i: usize,
        (d1, d2): (Vec2, Vec2),
        guards: &SplitGuards,
    ) -> Option<(Vec<(usize, usize)>, bool)> {
        let el = &*self.elements;
        let poly = el.ref_polygon(i).to_vec();
        if poly.len() != 3 {
            return None;
        }
        // Bonds on the parent's edges, by edge index, found by their end points: a broken bond
        // whose far side kept a longer edge (nothing changes across a crack) keeps its old ends
        // and edge index, so the index alone can name an edge the bond no longer lies on. An
        // intact bond takes precedence over a broken one on the same edge.
        let mut on_edge: [Option<usize>; 3] = [None; 3];
        for k in 0..self.bonds.len() {
            if self.bonds.a[k] as usize != i && self.bonds.b[k] as usize != i {
                continue;
            }
            let [p0, p1] = self.bonds.ends[k];
            let Some(e) = (0..3).find(|&e| {
                let (u, v) = (poly[e], poly[(e + 1) % 3]);
                (u == p0 && v == p1) || (u == p1 && v == p0)
            }) else {
                continue;
            };
            if on_edge[e].is_none() || self.bonds.state[k] == BondState::Intact {
                on_edge[e] = Some(k);
            }
        }
        let parent_area = el.area[i];
        let finv = el.f[i].try_inverse().unwrap_or_else(Mat2::identity);
        // The centroid cuts of both lines first; only if the guards refuse both, the cuts with
        // one end snapped onto a vertex. Of those that pass, the one with the larger smaller
        // piece.
        let mut best: Option<(Cut, Real)> = None;
        let mut snapped = false;
        for fallback in [false, true] {
            for d in [d1, d2] {
                let dr = finv * d;
                if dr.norm() == 0.0 {
                    continue;
                }
                let cuts = if fallback {
                    snapped_cuts(&poly, dr)
                } else {
                    cut_triangle(&poly, dr).into_iter().collect()
                };
                for cut in cuts {
                    let [p1, p2] = &cut.pieces;
                    let (a1, a2) = (geometry::signed_area(p1), geometry::signed_area(p2));
                    let ok = a1.min(a2)
                        >= guards.min_area.max(guards.min_area_fraction * parent_area)
                        && geometry::min_interior_angle(p1) >= guards.min_angle_rad
                        && geometry::min_interior_angle(p2) >= guards.min_angle_rad
                        && self.made_triangles_pass(&cut, &on_edge, i, guards);
                    if ok && best.as_ref().is_none_or(|b| a1.min(a2) > b.1) {
                        best = Some((cut, a1.min(a2)));
                    }
                }
            }
            if best.is_some() {
                snapped = fallback;
                break;
            }
        }
        let (cut, _) = best?;
        // The split goes ahead: the parent's mixing cell dissolves (a refused split leaves it).
        self.elements.unmix(i, self.strain);
        let el = &*self.elements;
        let nodes = self.nodes.as_deref_mut()?;
        let rho = el.mass[i] / el.area[i];
        let xc = el.ref_centroid[i];
        let ids = nodes.of_element[i];
        // New nodes at the cut points, placed by the parent's motion.
        let mut point_node: Vec<(Vec2, u32)> = Vec::new();
        for &(k, x) in &cut.points {
            let (na, nb) = (ids[k], ids[(k + 1) % 3]);
            let fixity = if on_edge[k].is_none() {
                nodes.fixity[na as usize] & nodes.fixity[nb as usize]
            } else {
                FREE
            };
            let n = nodes.push_node(x, el.place(i, &x), el.velocity_at(i, &x), fixity);
            point_node.push((x, n));
        }
        let node_of = |nodes: &crate::nodes::Nodes, x: &Vec2| -> u32 {
            if let Some(&(_, n)) = point_node.iter().find(|(p, _)| p == x) {
                return n;
            }
            (0..3)
                .find(|&k| poly[k] == *x)
                .map_or_else(|| nodes.of_element[i][0], |k| ids[k])
        };
        // The children as triangles.
        let mut triangles: Vec<Vec<Vec2>> = Vec::new();
        for piece in &cut.pieces {
            if piece.len() == 4 {
                triangles.extend(fan_quad(piece));
            } else {
                triangles.push(piece.clone());
            }
        }
        let mut changed = vec![i];
        let mut pairs = Vec::new();
        let mut children = vec![i];
        for t in triangles.iter().skip(1) {
            let j = self.elements.push_polygon(t, rho).index();
            self.elements.inherit(i, xc, j);
            children.push(j);
            changed.push(j);
            pairs.push((i, j));
        }
        self.elements.set_reference(i, &triangles[0], rho);
        self.elements.inherit(i, xc, i);
        for (t, &c) in triangles.iter().zip(&children) {
            let tri = [
                node_of(nodes, &t[0]),
                node_of(nodes, &t[1]),
                node_of(nodes, &t[2]),
            ];
            set_element_nodes(nodes, c, tri, t);
        }
        // Neighbours across intact cut edges are bisected at the cut point.
        let mut halves: Vec<(usize, usize)> = Vec::new();
        for (&(k, x), &(_, nx)) in cut.points.iter().zip(&point_node) {
            let Some(b) = on_edge[k] else { continue };
            if self.bonds.state[b] != BondState::Intact {
                continue;
            }
            let other = if self.bonds.a[b] as usize == i {
                self.bonds.b[b] as usize
            } else {
                self.bonds.a[b] as usize
            };
            let q = self.elements.ref_polygon(other).to_vec();
            let Some(e) = (0..3).find(|&e| on_segment(&x, &q[e], &q[(e + 1) % 3])) else {
                continue;
            };
            self.elements.unmix(other, self.strain);
            let (u0, u1, w) = (q[e], q[(e + 1) % 3], q[(e + 2) % 3]);
            let qids = nodes.of_element[other];
            let (n0, n1, nw) = (qids[e], qids[(e + 1) % 3], qids[(e + 2) % 3]);
            let rho_n = self.elements.mass[other] / self.elements.area[other];
            let xc_n = self.elements.ref_centroid[other];
            let first = vec![u0, x, w];
            let second = vec![x, u1, w];
            let j = self.elements.push_polygon(&second, rho_n).index();
            self.elements.inherit(other, xc_n, j);
            self.elements.set_reference(other, &first, rho_n);
            self.elements.inherit(other, xc_n, other);
            set_element_nodes(nodes, other, [n0, nx, nw], &first);
            set_element_nodes(nodes, j, [nx, n1, nw], &second);
            halves.push((other, j));
            changed.extend([other, j]);
            pairs.push((other, j));
        }
        nodes.rebuild_incidence(self.elements);
        // Bonds: every bond of the parent or a bisected neighbour goes to the element(s) now
        // owning its edge, pieces where a cut point lies inside it; new intact bonds join the
        // fanned quadrilateral's triangles and each neighbour's halves.
        let touched: Vec<usize> = changed.clone();
        let owns = |el: &crate::element::Elements, e: usize, p0: &Vec2, p1: &Vec2| {
            let p = el.ref_polygon(e);
            (0..p.len()).any(|k| p[k] == *p0 && p[(k + 1) % p.len()] == *p1)
        };
        let old: Vec<usize> = (0..self.bonds.len())
            .filter(|&k| {
                touched.contains(&(self.bonds.a[k] as usize))
                    || touched.contains(&(self.bonds.b[k] as usize))
            })
            .collect();
        for k in old {
            let e = self.bonds.shared_edge(k);
            let inside = point_node
                .iter()
                .map(|(p, _)| *p)
                .find(|p| on_segment(p, &e.p0, &e.p1));
            let pieces = match inside {
                Some(x) => vec![(e.p0, x), (x, e.p1)],
                None => vec![(e.p0, e.p1)],
            };
            let (state, tl, cl) = (
                self.bonds.state[k],
                self.bonds.tension_limit[k],
                self.bonds.cohesion_limit[k],
            );
            let candidates = |end: u32| -> Vec<usize> {
                let mut c = touched.clone();
                c.push(end as usize);
                c
            };
            for (n, (p0, p1)) in pieces.into_iter().enumerate() {
                let a = candidates(e.a)
                    .into_iter()
                    .find(|&x| owns(self.elements, x, &p0, &p1));
                let b = candidates(e.b)
                    .into_iter()
                    .find(|&x| owns(self.elements, x, &p1, &p0));
                let (Some(a), Some(b)) = (a, b) else { continue };
                let edge = SharedEdge {
                    a: a as u32,
                    b: b as u32,
                    p0,
                    p1,
                };
                if n == 0 {
                    self.bonds.reset(k, &edge, self.elements);
                } else {
                    self.bonds.push(&edge, self.elements);
                    let m = self.bonds.len() - 1;
                    self.bonds.state[m] = state;
                    self.bonds.tension_limit[m] = tl;
                    self.bonds.cohesion_limit[m] = cl;
                }
            }
        }
        let mut joins: Vec<(usize, usize)> = halves;
        if triangles.len() == 3 {
            // The quadrilateral's fan: its triangles are the last two children.
            joins.push((children[1], children[2]));
        }
        for (a, b) in joins {
            let (pa, pb) = (
                self.elements.ref_polygon(a).to_vec(),
                self.elements.ref_polygon(b).to_vec(),
            );
            if let Some((p0, p1)) = common_edge(&pa, &pb) {
                let edge = SharedEdge {
                    a: a as u32,
                    b: b as u32,
                    p0,
                    p1,
                };
                self.bonds.push(&edge, self.elements);
            }
        }
        nodes.rebuild_pairs(self.bonds);
        Some((pairs, snapped))
    }
}

/// Sets element `e`'s nodes and shape gradients for reference triangle `t` (its vertex order).
fn set_element_nodes(nodes: &mut crate::nodes::Nodes, e: usize, ids: [u32; 3], t: &[Vec2]) {
    if nodes.of_element.len() <= e {
        nodes.of_element.resize(e + 1, [0; 3]);
        nodes.grad.resize(e + 1, [Vec2::zeros(); 3]);
    }
    nodes.of_element[e] = ids;
    nodes.grad[e] = crate::nodes::shape_gradients(t);
}

/// True if `x` lies strictly inside segment `a`–`b` (to round-off).
fn on_segment(x: &Vec2, a: &Vec2, b: &Vec2) -> bool {
    let e = b - a;
    let len2 = e.norm_squared();
    let t = (x - a).dot(&e) / len2;
    t > 1e-12 && t < 1.0 - 1e-12 && cross(&e, &(x - a)).abs() <= 1e-9 * len2
}

/// The edge `p0 → p1` of `a` (counter-clockwise) that `b` traverses as `p1 → p0`.
fn common_edge(a: &[Vec2], b: &[Vec2]) -> Option<(Vec2, Vec2)> {
    let (m, n) = (a.len(), b.len());
    for k in 0..m {
        let (p0, p1) = (a[k], a[(k + 1) % m]);
        if (0..n).any(|j| b[j] == p1 && b[(j + 1) % n] == p0) {
            return Some((p0, p1));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::vec2;

    /// A centroid cut of a triangle covers it exactly (the pieces' areas sum to the parent's,
    /// 1e-12), its cut points lie on the parent's edges, and near a vertex it snaps onto it
    /// (two triangles, one new point).
    #[test]
    fn triangle_cuts_cover_the_parent_and_snap() {
        let p = [vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.3, 0.8)];
        let area = geometry::signed_area(&p);
        for deg in (0..180).step_by(7) {
            let a = (deg as Real).to_radians();
            let Some(cut) = cut_triangle(&p, vec2(a.cos(), a.sin())) else {
                continue;
            };
            let sum: Real = cut.pieces.iter().map(|q| geometry::signed_area(q)).sum();
            assert!((sum - area).abs() < 1e-12, "{deg}°: {sum} vs {area}");
            for q in &cut.pieces {
                assert!(geometry::signed_area(q) > 0.0, "{deg}°: {q:?}");
            }
            for (k, x) in &cut.points {
                assert!(
                    on_segment(x, &p[*k], &p[(k + 1) % 3]),
                    "{deg}°: {x} off edge {k}"
                );
            }
            let triangles = cut.pieces.iter().all(|q| q.len() == 3);
            assert_eq!(triangles, cut.points.len() == 1, "{deg}°");
        }
        // Through a vertex's neighbourhood: the median from vertex 0 has direction to the
        // opposite edge's midpoint; a line slightly off it snaps.
        let mid = (p[1] + p[2]) * 0.5;
        let d = mid - p[0] + vec2(0.0, 0.01);
        let cut = cut_triangle(&p, d).unwrap();
        assert_eq!(cut.points.len(), 1);
        assert!(cut.pieces.iter().all(|q| q.len() == 3));
    }

    /// The snapped fallbacks of a cut cover the parent exactly too (1e-12), as two positive
    /// triangles with one new point on the parent's edges, and each runs through a vertex: for
    /// every line that leaves a vertex alone there are two, one per far vertex.
    #[test]
    fn snapped_cuts_cover_the_parent_through_a_vertex() {
        let p = [vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.3, 0.8)];
        let area = geometry::signed_area(&p);
        let mut seen = 0;
        for deg in (0..180).step_by(7) {
            let a = (deg as Real).to_radians();
            for cut in snapped_cuts(&p, vec2(a.cos(), a.sin())) {
                seen += 1;
                let sum: Real = cut.pieces.iter().map(|q| geometry::signed_area(q)).sum();
                assert!((sum - area).abs() < 1e-12, "{deg}°: {sum} vs {area}");
                assert!(
                    cut.pieces
                        .iter()
                        .all(|q| q.len() == 3 && geometry::signed_area(q) > 0.0)
                );
                assert_eq!(cut.points.len(), 1, "{deg}°");
                let (k, x) = cut.points[0];
                assert!(
                    on_segment(&x, &p[k], &p[(k + 1) % 3]),
                    "{deg}°: {x} off edge {k}"
                );
                // The cut's other end is a vertex of the parent, shared by both pieces.
                let shared: Vec<&Vec2> = p
                    .iter()
                    .filter(|v| cut.pieces.iter().all(|q| q.contains(v)))
                    .collect();
                assert_eq!(shared.len(), 1, "{deg}°: {cut:?}");
            }
        }
        assert!(seen >= 40, "{seen} fallbacks");
    }
}
