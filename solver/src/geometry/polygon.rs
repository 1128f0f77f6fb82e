//! Basic properties of convex polygons: area, centroid, second moment, bounding box, point tests.

use crate::math::{Mat2, Real, Vec2, cross, outer, vec2};
use std::f64::consts::PI;

/// Relative tolerance (to the polygon's extent) for deciding that a point lies on a line.
const ON_LINE_REL_TOL: Real = 1e-10;

/// Interior angles within this many radians of π are treated as straight (collinear vertices).
const STRAIGHT_ANGLE_TOL: Real = 1e-9;

/// Length tolerance, m, below which a signed distance to a line through `p` counts as zero.
///
/// It is `1e-10` of the polygon's largest bounding-box side plus a few ulps of its largest
/// coordinate magnitude, so that polygons far from the origin are not judged below round-off.
pub(crate) fn on_line_tol(p: &[Vec2]) -> Real {
    let b = aabb(p);
    let extent = (b.max - b.min).amax();
    let magnitude = b.min.amax().max(b.max.amax());
    if extent.is_finite() {
        ON_LINE_REL_TOL * extent + 8.0 * Real::EPSILON * magnitude
    } else {
        0.0
    }
}

/// Iterator over the edges `(p[k], p[k+1])` of a closed polygon, the last one closing back to `p[0]`.
pub(crate) fn edges(p: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    p.iter()
        .zip(p.iter().cycle().skip(1))
        .map(|(a, b)| (*a, *b))
}

/// Signed area, m², of the polygon `p`: positive for counter-clockwise vertices.
///
/// Accumulated relative to the first vertex, so it stays accurate far from the origin. Zero for
/// fewer than three vertices.
pub fn signed_area(p: &[Vec2]) -> Real {
    let Some(&o) = p.first() else { return 0.0 };
    0.5 * edges(p)
        .map(|(a, b)| cross(&(a - o), &(b - o)))
        .sum::<Real>()
}

/// Area, centroid and second moment of a polygon, as returned by [`properties`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolygonProps {
    /// Signed area, m² (positive for counter-clockwise vertices).
    pub area: Real,
    /// Centroid, m. For a polygon of zero area, the mean of its vertices (the origin if empty).
    pub centroid: Vec2,
    /// Geometric second moment about the centroid, `∫ (X − Xc)(X − Xc)ᵀ dA`, m⁴: symmetric,
    /// positive definite for a counter-clockwise polygon of positive area. Zero if the area is zero.
    pub second_moment: Mat2,
}

/// Area, centroid and second moment about the centroid of the polygon `p`, in one pass.
///
/// The polygon is fanned into triangles from its first vertex, and all moments are accumulated in
/// coordinates relative to that vertex, so the result is accurate for polygons far from the origin.
/// Works for any simple polygon; collinear vertices contribute nothing.
pub fn properties(p: &[Vec2]) -> PolygonProps {
    let Some(&o) = p.first() else {
        return PolygonProps {
            area: 0.0,
            centroid: Vec2::zeros(),
            second_moment: Mat2::zeros(),
        };
    };
    let (mut twice_area, mut s6, mut j12) = (0.0, Vec2::zeros(), Mat2::zeros());
    for (a, b) in edges(p) {
        let (a, b) = (a - o, b - o);
        let c = cross(&a, &b);
        twice_area += c;
        // Triangle (0, a, b): ∫x dA = c (a + b) / 6, ∫x xᵀ dA = c (2aaᵀ + 2bbᵀ + abᵀ + baᵀ) / 24.
        s6 += (a + b) * c;
        let ab = outer(&a, &b);
        j12 += (outer(&a, &a) + outer(&b, &b) + 0.5 * (ab + ab.transpose())) * c;
    }
    let area = 0.5 * twice_area;
    if area == 0.0 {
        let mean = p.iter().fold(Vec2::zeros(), |s, v| s + (v - o)) / p.len() as Real;
        return PolygonProps {
            area,
            centroid: o + mean,
            second_moment: Mat2::zeros(),
        };
    }
    let d = s6 / (6.0 * area);
    let j = j12 / 12.0 - outer(&d, &d) * area;
    PolygonProps {
        area,
        centroid: o + d,
        // Symmetrise against round-off.
        second_moment: 0.5 * (j + j.transpose()),
    }
}

/// Centroid of the polygon `p`, m (see [`PolygonProps::centroid`]).
pub fn centroid(p: &[Vec2]) -> Vec2 {
    properties(p).centroid
}

/// Axis-aligned bounding box, m. Boxes are closed: points on the boundary are inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower-left corner, m.
    pub min: Vec2,
    /// Upper-right corner, m.
    pub max: Vec2,
}

impl Aabb {
    /// The empty box (`min = +∞`, `max = −∞`): it intersects and contains nothing.
    pub const EMPTY: Aabb = Aabb {
        min: Vec2::new(Real::INFINITY, Real::INFINITY),
        max: Vec2::new(Real::NEG_INFINITY, Real::NEG_INFINITY),
    };

    /// Whether the two closed boxes overlap (touching counts).
    pub fn intersects(&self, other: &Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }

    /// The box grown by `margin` (m) on every side; a negative margin shrinks it.
    pub fn expanded(&self, margin: Real) -> Aabb {
        let m = vec2(margin, margin);
        Aabb {
            min: self.min - m,
            max: self.max + m,
        }
    }

    /// The smallest box containing both boxes.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb {
            min: self.min.inf(&other.min),
            max: self.max.sup(&other.max),
        }
    }

    /// Whether the point `q` lies in the closed box.
    pub fn contains(&self, q: Vec2) -> bool {
        self.min.x <= q.x && q.x <= self.max.x && self.min.y <= q.y && q.y <= self.max.y
    }
}

/// Bounding box of the vertices of `p`; [`Aabb::EMPTY`] for no vertices.
pub fn aabb(p: &[Vec2]) -> Aabb {
    p.iter().fold(Aabb::EMPTY, |b, v| Aabb {
        min: b.min.inf(v),
        max: b.max.sup(v),
    })
}

/// Whether `q` lies in the convex counter-clockwise polygon `p`, boundary included.
///
/// Points within a small length tolerance (about `1e-10` of the polygon's extent) outside an edge
/// still count as on the boundary. False for fewer than three vertices.
pub fn contains_point(p: &[Vec2], q: Vec2) -> bool {
    if p.len() < 3 {
        return false;
    }
    let tol = on_line_tol(p);
    edges(p).all(|(a, b)| {
        let e = b - a;
        // Signed distance of q to the left of the edge line, scaled by |e|.
        e == Vec2::zeros() || cross(&e, &(q - a)) >= -tol * e.norm()
    })
}

/// Whether `p` is a convex counter-clockwise polygon of positive area.
///
/// Every turn must satisfy `cross(e_k, e_{k+1}) >= -tol |e_k| |e_{k+1}|` (so `tol` is the sine of
/// the largest tolerated reflex deviation; collinear vertices pass). Zero-length edges, reversals
/// (180° turns back) and polygons that wind around more than once are rejected.
pub fn is_convex(p: &[Vec2], tol: Real) -> bool {
    if p.len() < 3 || signed_area(p) <= 0.0 {
        return false;
    }
    let mut turning = 0.0;
    for (k, (a, b)) in edges(p).enumerate() {
        let e0 = b - a;
        let e1 = p[(k + 2) % p.len()] - b;
        let (c, d) = (cross(&e0, &e1), e0.dot(&e1));
        let scale = e0.norm() * e1.norm();
        if scale == 0.0 || c < -tol * scale || (d < 0.0 && c <= 0.0) {
            return false;
        }
        turning += c.atan2(d);
    }
    // A convex polygon turns once (2π); a star polygon with only left turns turns 4π or more.
    turning < 3.0 * PI
}

/// Smallest interior angle of the polygon `p`, radians, ignoring straight (collinear) vertices.
///
/// Angles within `1e-9` of π count as straight; if every vertex is straight, returns π. Returns 0
/// for fewer than three vertices. For a counter-clockwise polygon a reflex vertex has an angle > π.
pub fn min_interior_angle(p: &[Vec2]) -> Real {
    if p.len() < 3 {
        return 0.0;
    }
    edges(p)
        .enumerate()
        .map(|(k, (a, b))| {
            let (e0, e1) = (b - a, p[(k + 2) % p.len()] - b);
            PI - cross(&e0, &e1).atan2(e0.dot(&e1))
        })
        .filter(|angle| (angle - PI).abs() > STRAIGHT_ANGLE_TOL)
        .fold(PI, Real::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::mat2;

    fn pts(xy: &[(Real, Real)]) -> Vec<Vec2> {
        xy.iter().map(|&(x, y)| vec2(x, y)).collect()
    }

    fn unit_square() -> Vec<Vec2> {
        pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
    }

    fn bx(x0: Real, y0: Real, x1: Real, y1: Real) -> Aabb {
        Aabb {
            min: vec2(x0, y0),
            max: vec2(x1, y1),
        }
    }

    fn rel_err(a: &Mat2, b: &Mat2) -> Real {
        (a - b).norm() / b.norm()
    }

    /// Unit square: area 1, centroid (0.5, 0.5), second moment diag(1/12, 1/12), all exact to 1e-15.
    #[test]
    fn unit_square_properties() {
        let pr = properties(&unit_square());
        assert!((pr.area - 1.0).abs() < 1e-15);
        assert!((pr.centroid - vec2(0.5, 0.5)).norm() < 1e-15);
        assert!(rel_err(&pr.second_moment, &mat2(1.0 / 12.0, 0.0, 0.0, 1.0 / 12.0)) < 1e-15);
        assert_eq!(signed_area(&unit_square()), 1.0);
        let mut cw = unit_square();
        cw.reverse();
        assert_eq!(signed_area(&cw), -1.0);
    }

    /// Right triangle with legs a = 3 (x), b = 2 (y): area ab/2, centroid (a/3, b/3), second moment
    /// [[a³b/36, −a²b²/72], [−a²b²/72, ab³/36]], to 1e-14 relative.
    #[test]
    fn right_triangle_properties() {
        let (a, b) = (3.0, 2.0);
        let pr = properties(&[vec2(0.0, 0.0), vec2(a, 0.0), vec2(0.0, b)]);
        assert!((pr.area - a * b / 2.0).abs() < 1e-14);
        assert!((pr.centroid - vec2(a / 3.0, b / 3.0)).norm() < 1e-14);
        let ixy = -a * a * b * b / 72.0;
        let expected = mat2(a.powi(3) * b / 36.0, ixy, ixy, a * b.powi(3) / 36.0);
        assert!(rel_err(&pr.second_moment, &expected) < 1e-14);
    }

    /// A 2 × 1 rectangle offset by 1e4 m: area 2, centroid offset + (1, 0.5), second moment
    /// diag(w³h/12, wh³/12) = diag(2/3, 1/6), all to 1e-12 relative.
    #[test]
    fn far_rectangle_properties() {
        let o = vec2(1e4, -1e4);
        let p: Vec<_> = pts(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)])
            .iter()
            .map(|v| o + v)
            .collect();
        let pr = properties(&p);
        assert!((pr.area - 2.0).abs() < 2e-12);
        assert!((pr.centroid - (o + vec2(1.0, 0.5))).norm() / o.norm() < 1e-12);
        let expected = mat2(2.0 / 3.0, 0.0, 0.0, 1.0 / 6.0);
        assert!(rel_err(&pr.second_moment, &expected) < 1e-12);
    }

    /// A hanging (collinear) vertex changes neither the properties (to 1e-15), convexity nor the
    /// minimum angle (π/2) of the unit square.
    #[test]
    fn hanging_vertex_is_neutral() {
        let mut p = unit_square();
        p.insert(1, vec2(0.5, 0.0));
        let (a, b) = (properties(&p), properties(&unit_square()));
        assert!((a.area - b.area).abs() < 1e-15);
        assert!((a.centroid - b.centroid).norm() < 1e-15);
        assert!((a.second_moment - b.second_moment).norm() < 1e-15);
        assert!(is_convex(&p, 1e-12));
        assert!((min_interior_angle(&p) - PI / 2.0).abs() < 1e-15);
    }

    /// Convexity, orientation and point tests on simple cases.
    #[test]
    fn convexity_and_containment() {
        let sq = unit_square();
        assert!(is_convex(&sq, 0.0));
        let mut cw = sq.clone();
        cw.reverse();
        assert!(!is_convex(&cw, 0.0));
        let dart = pts(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.2), (1.0, 2.0)]);
        assert!(!is_convex(&dart, 1e-9));
        let star: Vec<_> = (0..5)
            .map(|k| {
                let t = 4.0 * PI * k as Real / 5.0;
                vec2(t.cos(), t.sin())
            })
            .collect();
        assert!(signed_area(&star) > 0.0 && !is_convex(&star, 1e-9));
        assert!(contains_point(&sq, vec2(0.5, 0.5)));
        assert!(contains_point(&sq, vec2(1.0, 0.3)) && contains_point(&sq, vec2(0.0, 0.0)));
        assert!(!contains_point(&sq, vec2(1.0 + 1e-6, 0.3)));
        let tri = pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        assert!((min_interior_angle(&tri) - PI / 4.0).abs() < 1e-15);
    }

    /// Bounding-box construction and queries.
    #[test]
    fn aabb_queries() {
        let (b, c) = (aabb(&unit_square()), bx(1.0, 0.5, 3.0, 2.0));
        assert_eq!(b, bx(0.0, 0.0, 1.0, 1.0));
        assert!(b.intersects(&c) && !b.intersects(&c.expanded(-0.1)));
        assert_eq!(b.union(&c), bx(0.0, 0.0, 3.0, 2.0));
        assert!(b.contains(vec2(1.0, 1.0)) && !b.contains(vec2(1.1, 0.0)));
        assert!(!aabb(&[]).intersects(&b) && b.union(&Aabb::EMPTY) == b);
    }
}
