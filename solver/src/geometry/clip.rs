//! Splitting convex polygons by straight lines.

use super::polygon::{centroid, on_line_tol, signed_area};
use crate::math::{Real, Vec2, perp};

/// Splits the convex counter-clockwise polygon `p` by the line through `point` (m) with normal
/// `normal` (any non-zero length).
///
/// Returns `(first, second)`: `first` is the part where `(x − point)·normal <= 0`, `second` the part
/// where it is `>= 0`, both counter-clockwise, each starting at the first of its vertices in the
/// order of `p`. Vertices within a small length tolerance of the line (`1e-10` of the polygon's
/// bounding-box extent plus a few ulps of the coordinates' magnitude) count as on it: they are kept unmoved in both pieces, no
/// vertex is duplicated, and a piece with no vertex strictly on its side is empty, so there are no
/// zero-area slivers. If the line misses or only touches the polygon, the whole polygon is on one
/// side and the other is empty; the same holds for `first` when `normal` is zero or `p` has fewer
/// than three vertices.
///
/// A cut point on an edge is computed once and pushed to both pieces, and from the
/// lexicographically smaller endpoint of the edge, so it depends only on the unordered edge and the
/// line: both pieces, and a neighbour cut by the same line, get bit-identical cut vertices.
pub fn clip_by_line(p: &[Vec2], point: Vec2, normal: Vec2) -> (Vec<Vec2>, Vec<Vec2>) {
    let len = normal.norm();
    if p.len() < 3 || len == 0.0 || !len.is_finite() {
        return (p.to_vec(), Vec::new());
    }
    let n = normal / len;
    let tol = on_line_tol(p) + 8.0 * Real::EPSILON * point.amax();
    let d: Vec<Real> = p.iter().map(|v| (v - point).dot(&n)).collect();
    let side: Vec<i8> = d
        .iter()
        .map(|&d| i8::from(d > tol) - i8::from(d < -tol))
        .collect();
    if !side.contains(&1) {
        return (p.to_vec(), Vec::new());
    }
    if !side.contains(&-1) {
        return (Vec::new(), p.to_vec());
    }
    let mut first = Vec::with_capacity(p.len() + 2);
    let mut second = first.clone();
    for i in 0..p.len() {
        let j = (i + 1) % p.len();
        if side[i] <= 0 {
            first.push(p[i]);
        }
        if side[i] >= 0 {
            second.push(p[i]);
        }
        if side[i] * side[j] < 0 {
            let (a, b) = if (p[i].x, p[i].y) < (p[j].x, p[j].y) {
                (i, j)
            } else {
                (j, i)
            };
            let x = p[a] + (p[b] - p[a]) * (d[a] / (d[a] - d[b]));
            first.push(x);
            second.push(x);
        }
    }
    (first, second)
}

/// Splits the convex counter-clockwise polygon `p` along the line through its centroid parallel to
/// `direction` (any non-zero length), using [`clip_by_line`] with normal `perp(direction)`.
///
/// The first piece lies to the right of `direction` (looking along it), the second to its left.
/// Returns `None` if either piece is empty or degenerate (fewer than three vertices or non-positive
/// area), e.g. for a zero `direction` or a degenerate `p`.
pub fn split_through_centroid(p: &[Vec2], direction: Vec2) -> Option<(Vec<Vec2>, Vec<Vec2>)> {
    let (first, second) = clip_by_line(p, centroid(p), perp(&direction));
    let ok = |q: &[Vec2]| q.len() >= 3 && signed_area(q) > 0.0;
    (ok(&first) && ok(&second)).then_some((first, second))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{is_convex, properties};
    use crate::math::{outer, rotation, vec2};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn pts(xy: &[(Real, Real)]) -> Vec<Vec2> {
        xy.iter().map(|&(x, y)| vec2(x, y)).collect()
    }

    fn unit_square() -> Vec<Vec2> {
        pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
    }

    /// A cut through two opposite corners gives two triangles made of parent vertices only; a line
    /// along an edge, or missing the polygon, or a zero normal, leaves it whole on one side.
    #[test]
    fn cuts_through_vertices_and_misses() {
        let sq = unit_square();
        let (a, b) = clip_by_line(&sq, vec2(0.0, 0.0), vec2(1.0, -1.0));
        assert_eq!(a, pts(&[(0.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
        assert_eq!(b, pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]));
        let whole = (sq.clone(), vec![]);
        assert_eq!(clip_by_line(&sq, vec2(1.0, 0.5), vec2(1.0, 0.0)), whole);
        assert_eq!(clip_by_line(&sq, vec2(5.0, 0.0), vec2(1.0, 0.0)), whole);
        assert_eq!(clip_by_line(&sq, vec2(0.5, 0.5), Vec2::zeros()), whole);
        let (a, b) = clip_by_line(&sq, vec2(0.0, 0.5), vec2(1.0, 0.0));
        assert!(a.is_empty() && b == sq);
    }

    /// A cut through a hanging vertex keeps it, unduplicated, in both halves.
    #[test]
    fn cut_through_hanging_vertex() {
        let mut p = unit_square();
        p.insert(1, vec2(0.5, 0.0));
        let (a, b) = clip_by_line(&p, vec2(0.5, 0.3), vec2(1.0, 0.0));
        assert_eq!(a, pts(&[(0.0, 0.0), (0.5, 0.0), (0.5, 1.0), (0.0, 1.0)]));
        assert_eq!(b, pts(&[(0.5, 0.0), (1.0, 0.0), (1.0, 1.0), (0.5, 1.0)]));
    }

    /// Two triangles sharing an edge (traversed in opposite directions), cut by the same line, get
    /// the bit-identical cut point on that edge.
    #[test]
    fn neighbours_share_cut_points() {
        let (p0, p1) = (vec2(0.1, 0.3), vec2(1.7, 2.9));
        let (left, right) = ([p0, p1, vec2(-0.4, 2.2)], [p1, p0, vec2(1.9, 0.2)]);
        let (point, normal) = (vec2(0.77, 1.31), vec2(0.3, 1.1));
        let (la, lb) = clip_by_line(&left, point, normal);
        let (ra, rb) = clip_by_line(&right, point, normal);
        let new = |q: &[Vec2]| {
            q.iter()
                .copied()
                .find(|v| !left.contains(v) && !right.contains(v))
        };
        assert!(new(&la).is_some());
        assert!(new(&la) == new(&lb) && new(&la) == new(&ra) && new(&ra) == new(&rb));
    }

    /// Splitting the unit square through its centroid along +x gives the lower half first.
    #[test]
    fn split_square_through_centroid() {
        let Some((a, b)) = split_through_centroid(&unit_square(), vec2(2.0, 0.0)) else {
            panic!("square must split");
        };
        assert_eq!(a, pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.5), (0.0, 0.5)]));
        assert_eq!(b, pts(&[(1.0, 0.5), (1.0, 1.0), (0.0, 1.0), (0.0, 0.5)]));
        assert!(split_through_centroid(&unit_square(), Vec2::zeros()).is_none());
    }

    /// Random convex polygon: 3–9 points on a rotated ellipse (aspect 0.2–1, size 1e-3–1e2 m, offset
    /// up to 100 sizes from the origin) in increasing angle, each edge optionally split by its midpoint
    /// (a hanging vertex). Also returns a line: a point strictly inside and a unit normal.
    fn cut_case() -> impl Strategy<Value = (Vec<Vec2>, Vec2, Vec2)> {
        let gaps = prop::collection::vec((0.2..1.0f64, any::<bool>()), 3..10);
        let shape = (0.2..1.0f64, -3.0..2.0f64, 0.0..2.0 * PI, 0.0..2.0 * PI);
        let place = (
            -100.0..100.0f64,
            -100.0..100.0f64,
            [0.05..1.0f64, 0.05..1.0, 0.05..1.0],
        );
        (gaps, shape, place, 0.0..PI).prop_map(
            |(gaps, (aspect, log_size, rot, phase), (ox, oy, w), angle)| {
                let size = 10f64.powf(log_size);
                let (r, o) = (rotation(rot), vec2(ox, oy) * size);
                let total: Real = gaps.iter().map(|g| g.0).sum();
                let mut t = phase;
                let corners: Vec<Vec2> = gaps
                    .iter()
                    .map(|&(g, _)| {
                        let v = o + r * vec2(t.cos(), aspect * t.sin()) * size;
                        t += 2.0 * PI * g / total;
                        v
                    })
                    .collect();
                let n = corners.len();
                let mut poly = Vec::new();
                for (k, &(_, hanging)) in gaps.iter().enumerate() {
                    poly.push(corners[k]);
                    if hanging {
                        poly.push((corners[k] + corners[(k + 1) % n]) * 0.5);
                    }
                }
                let q = (corners[0] * w[0] + corners[n / 3] * w[1] + corners[2 * n / 3] * w[2])
                    / (w[0] + w[1] + w[2]);
                (poly, q, vec2(angle.cos(), angle.sin()))
            },
        )
    }

    proptest! {
        /// Claim: a cut conserves area. Reference: the parent's area A. Tolerance:
        /// |A₁ + A₂ − A| ≤ 1e-12 A.
        #[test]
        fn cut_conserves_area((p, q, n) in cut_case()) {
            let (a, b) = clip_by_line(&p, q, n);
            let area = signed_area(&p);
            prop_assert!((signed_area(&a) + signed_area(&b) - area).abs() <= 1e-12 * area);
        }

        /// Claim: both pieces of a convex polygon cut through an interior point are convex and
        /// counter-clockwise. Reference: `is_convex` with tolerance 1e-9 (sine of a reflex turn).
        #[test]
        fn cut_pieces_are_convex((p, q, n) in cut_case()) {
            prop_assert!(is_convex(&p, 1e-9));
            let (a, b) = clip_by_line(&p, q, n);
            prop_assert!(is_convex(&a, 1e-9) && is_convex(&b, 1e-9));
        }

        /// Claim: moments add up. Reference: the parent's centroid c and second moment J. Tolerance:
        /// |Σ Aᵢ (cᵢ − c)| / A ≤ 1e-10 √A, and ‖Σ (Jᵢ + Aᵢ (cᵢ − c)(cᵢ − c)ᵀ) − J‖ ≤ 1e-10 ‖J‖
        /// (Frobenius norms).
        #[test]
        fn cut_moments_add_up((p, q, n) in cut_case()) {
            let (a, b) = clip_by_line(&p, q, n);
            let (whole, pa, pb) = (properties(&p), properties(&a), properties(&b));
            let (da, db) = (pa.centroid - whole.centroid, pb.centroid - whole.centroid);
            let first = (da * pa.area + db * pb.area) / whole.area;
            prop_assert!(first.norm() <= 1e-10 * whole.area.sqrt());
            let sum = pa.second_moment + outer(&da, &da) * pa.area
                + pb.second_moment + outer(&db, &db) * pb.area;
            prop_assert!((sum - whole.second_moment).norm() <= 1e-10 * whole.second_moment.norm());
        }

        /// Claim: the pieces share exactly two vertices (the ends of the cut), bit-for-bit, and every
        /// vertex not taken from the parent is one of them. Reference: exact `==` on coordinates.
        #[test]
        fn cut_vertices_coincide((p, q, n) in cut_case()) {
            let (a, b) = clip_by_line(&p, q, n);
            let shared: Vec<Vec2> = a.iter().copied().filter(|v| b.contains(v)).collect();
            prop_assert_eq!(shared.len(), 2);
            for v in a.iter().chain(&b) {
                prop_assert!(p.contains(v) || shared.contains(v));
            }
        }
    }
}
