//! Contact detection: pure functions of the current geometry, with no state.
//!
//! Every free edge of element A is split at its midpoint into two halves. A half presses on a free
//! face of B that it faces (outward normals opposed) and overlaps when projected onto the face line.
//! The overlap is an interval of the half (its length projected onto the face is the tributary
//! length `L`); its two ends are contact points with `L/2` each (trapezoidal rule), the
//! penetration measured at each. Of the faces of B that qualify, the one with the largest overlap
//! is used (then the least penetrated at the overlap centre). So a flat face pressed onto a flat
//! face is integrated exactly (a linear gap); a half sliding off the end of a face loses its share
//! continuously; and a corner at zero depth on a grazing face, which its halves barely overlap, is
//! not mistaken for the contact. See [`Candidate`] for the sign conventions.

use crate::element::Elements;
use crate::math::{Real, Vec2, perp};

/// A contact point: a half-edge of element `a` pressing on a face of body `b`.
///
/// Sign conventions: `normal` is the outward unit normal of b's face (it points from b towards
/// a), `depth > 0` is the penetration of the point behind that face, `−(q − p_face)·normal`, and
/// the normal force on a is `+normal · k · depth` (on b the opposite). A candidate is only made
/// for `0 < depth ≤ reach`.
#[derive(Clone, Copy, Debug)]
pub struct Candidate {
    /// The pressing element.
    pub a: u32,
    /// Which point of a: `4 × edge + 2 × half + end` (half 0/1 at the edge's start/end, end 0/1
    /// the two trapezoidal points of the overlap); keys the tangential history.
    pub half: u32,
    /// The body pressed on: an element, or [`INDENTER`].
    pub b: u32,
    /// Penetration behind b's face, m (> 0).
    pub depth: Real,
    /// Outward unit normal of b's face.
    pub normal: Vec2,
    /// Tributary length of the point: half the overlap projected onto the face, m.
    pub len: Real,
    /// Contact point, current placement.
    pub point: Vec2,
    /// Lever arm of the contact point in a's reference placement.
    pub arm_a: Vec2,
}

/// The rigid indenter as a body id in candidates.
pub const INDENTER: u32 = u32::MAX;

/// Current geometry of every element for one contact evaluation: vertices, faces (unit tangent,
/// outward unit normal, length) and bounding box. Built once per step, so a polygon that takes
/// part in several pairs is placed once, not once per pair and direction.
#[derive(Clone, Debug, Default)]
pub struct Shapes {
    start: Vec<u32>,
    points: Vec<Vec2>,
    faces: Vec<(Vec2, Vec2, Real)>,
    boxes: Vec<(Vec2, Vec2)>,
}

impl Shapes {
    /// Places every element of `el` that has a free edge (`free[i] != 0`). An element without
    /// one cannot touch anything (every half-edge test skips it), so it gets no vertices and an
    /// empty box, which every box test rejects: in an intact layer only the surface is placed.
    pub fn build(&mut self, el: &Elements, free: &[u64]) {
        self.start.clear();
        self.points.clear();
        self.faces.clear();
        self.boxes.clear();
        let empty = (
            Vec2::repeat(Real::INFINITY),
            Vec2::repeat(Real::NEG_INFINITY),
        );
        for (i, &mask) in free.iter().enumerate().take(el.len()) {
            self.start.push(self.points.len() as u32);
            if mask == 0 {
                self.boxes.push(empty);
                continue;
            }
            let first = self.points.len();
            self.points
                .extend(el.ref_polygon(i).iter().map(|x| el.place(i, x)));
            let p = &self.points[first..];
            self.faces.extend(faces_of(p));
            self.boxes.push(bounds(p));
        }
        self.start.push(self.points.len() as u32);
    }

    /// Bounding box of element `i` (lower-left, upper-right).
    pub fn bounds(&self, i: usize) -> (Vec2, Vec2) {
        self.boxes[i]
    }

    /// Current polygon of element `i`, CCW.
    pub fn polygon(&self, i: usize) -> &[Vec2] {
        &self.points[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Faces of element `i`: (unit tangent, outward unit normal, length).
    pub fn faces(&self, i: usize) -> &[(Vec2, Vec2, Real)] {
        &self.faces[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

/// Faces of a CCW polygon: (unit tangent, outward unit normal, length).
pub fn faces_of(p: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2, Real)> + '_ {
    let n = p.len();
    (0..n).map(move |k| {
        let e = p[(k + 1) % n] - p[k];
        let len = e.norm();
        (e / len, -perp(&e) / len, len)
    })
}

/// Bounding box (lower-left, upper-right) of a point set.
pub fn bounds(p: &[Vec2]) -> (Vec2, Vec2) {
    p.iter()
        .fold((p[0], p[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)))
}

/// The faces a half-edge may press on: a convex polygon (current placement, CCW), its faces
/// (unit tangent, outward unit normal, length), box and free-face mask.
pub struct Body<'a> {
    /// Vertices, current placement, CCW.
    pub points: &'a [Vec2],
    /// Faces: (unit tangent, outward unit normal, length); face k runs from vertex k to k + 1.
    pub faces: &'a [(Vec2, Vec2, Real)],
    /// Bounding box (lower-left, upper-right).
    pub bounds: (Vec2, Vec2),
    /// Free-face mask (bit k: face k is a surface, not covered by an intact bond).
    pub free: u64,
}

/// Half-edges of element `a` (current polygon `pa` with box `box_a`, free mask `free_a`)
/// pressing on the free faces of body `b`, penetrating at most `reach`.
#[allow(clippy::too_many_arguments)]
pub fn half_edge_contacts(
    el: &Elements,
    a: u32,
    pa: &[Vec2],
    box_a: (Vec2, Vec2),
    free_a: u64,
    b: u32,
    body: &Body,
    reach: Real,
    out: &mut Vec<Candidate>,
) {
    let ai = a as usize;
    let (xa, pr) = (el.ref_centroid[ai], el.ref_polygon(ai));
    let na = pr.len();
    let (pb, faces, free_b) = (body.points, body.faces, body.free);
    // Quick rejection: A's current box against B's, grown by the reach.
    let (lo, hi) = (
        body.bounds.0.add_scalar(-reach),
        body.bounds.1.add_scalar(reach),
    );
    if box_a.1.x < lo.x || box_a.0.x > hi.x || box_a.1.y < lo.y || box_a.0.y > hi.y {
        return;
    }
    for e in 0..na {
        if free_a & (1 << e) == 0 {
            continue;
        }
        let (r0, r1) = (pr[e], pr[(e + 1) % na]);
        let (p0, p1) = (pa[e], pa[(e + 1) % na]);
        let ne = Vec2::new(p1.y - p0.y, p0.x - p1.x); // outward normal × length
        let (pm, rm) = (0.5 * (p0 + p1), 0.5 * (r0 + r1));
        for (half, (pv, rv)) in [(p0, r0), (p1, r1)].into_iter().enumerate() {
            // (face, τ range, overlap length, depth at the overlap centre)
            let mut best: Option<(usize, Real, Real, Real, Real)> = None;
            for (k, &(u, n, len)) in faces.iter().enumerate() {
                if free_b & (1 << k) == 0 || ne.dot(&n) >= 0.0 {
                    continue;
                }
                // The half X(τ) = pv + τ (pm − pv), τ ∈ [0, 1], projected on the face: s(τ).
                let (s0, s1) = ((pv - pb[k]).dot(&u), (pm - pb[k]).dot(&u));
                let ds = s1 - s0;
                if ds.abs() <= 1e-12 * len {
                    continue;
                }
                let (ta, tb) = (-s0 / ds, (len - s0) / ds);
                let (lo, hi) = (ta.min(tb).max(0.0), ta.max(tb).min(1.0));
                if hi <= lo {
                    continue;
                }
                let overlap = ds.abs() * (hi - lo);
                let tc = 0.5 * (lo + hi);
                let depth_c = -(pv + (pm - pv) * tc - pb[k]).dot(&n);
                if depth_c > reach || overlap < best.map_or(0.0, |(_, _, _, o, _)| o) {
                    continue;
                }
                if best.is_some_and(|(_, _, _, o, d)| o == overlap && d <= depth_c) {
                    continue;
                }
                best = Some((k, lo, hi, overlap, depth_c));
            }
            // Trapezoidal rule over the overlap: one point at each end, half the length each. It is
            // exact for a linear gap, and its points span the whole overlap, so a face can carry its
            // resultant anywhere on it (with points at the half centres, a block on a slope tipped
            // over at tan θ = 0.5 instead of 1).
            let Some((k, lo, hi, overlap, _)) = best else {
                continue;
            };
            let n = faces[k].1;
            for (end, tau) in [lo, hi].into_iter().enumerate() {
                let q = pv + (pm - pv) * tau;
                let depth = -(q - pb[k]).dot(&n);
                // A contact point must lie within the reach behind the chosen face and not further
                // outside any other face of B than it is deep (a point at a face's end, over the
                // corner, is on the line of the next face). A half-edge nearly perpendicular to a
                // face projects onto it over a sliver while its end lies far behind the face line,
                // outside B: such a point is not a contact, and as the sliver widened its force
                // grew at a fixed "depth" and created energy. (That was one source of energy in
                // fragmenting runs; another remains, see `examples/diverge.rs`.)
                if depth <= 0.0
                    || depth > reach
                    || faces
                        .iter()
                        .enumerate()
                        .any(|(j, &(_, nj, _))| (q - pb[j]).dot(&nj) > depth)
                {
                    continue;
                }
                out.push(Candidate {
                    a,
                    half: 4 * e as u32 + 2 * half as u32 + end as u32,
                    b,
                    depth,
                    normal: n,
                    len: 0.5 * overlap,
                    point: q,
                    arm_a: rv + (rm - rv) * tau - xa,
                });
            }
        }
    }
}
