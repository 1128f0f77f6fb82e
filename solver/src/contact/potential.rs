//! Potential contact (Munjiza, *The Combined Finite-Discrete Element Method*, 2004, §2.3): the
//! normal contact force is the exact gradient of an energy over the overlap of two polygons, so it
//! cannot create energy when a contact moves from one face to the next, or when a corner crosses
//! a vertex.
//!
//! # The energy
//!
//! Each convex element A carries the pyramid potential `φ_A(y) = 1 − max_j N_j·(y − c_A)/H_j`
//! (`c_A` its centroid, `N_j` the outward normal of edge j and `H_j = N_j·(v_j − c_A)`, so that
//! `N_j/H_j` is the unit normal over the centroid–edge distance `h_j`): 1 at the centroid, 0 on
//! the boundary, linear on each fan triangle `(c_A, v_j, v_{j+1})`, with gradient `−N_j/H_j`
//! there. An affine map carries the centroid to the centroid and fan triangles to fan triangles,
//! so the potential of a deformed element is its reference potential convected. A pair stores
//!
//! `U = p ∫_{A∩B} (φ_A + φ_B) dA`,
//!
//! continuous in both elements' placements, with a continuous gradient. The rigid indenter R has no
//! potential of its own: `U = p ∫_{A∩R} φ_A dA`.
//!
//! # The forces
//!
//! A variation `δy_B` of B's placement moves the part of the overlap's boundary that lies on ∂B,
//! where `φ_B = 0` but `φ_A ≠ 0`, and convects `φ_B`. By the divergence theorem,
//!
//! `δU = p ∫_{A∩B} [(∇φ_A − ∇φ_B)·δy_B + φ_A div δy_B] dA`,
//!
//! and symmetrically for A. For an affine element `δy = δc + δF F⁻¹ (y − c)`, so
//! `div δy = F⁻ᵀ : δF`, and the generalised forces of B are
//!
//! * `f_B = p ∫ (∇φ_B − ∇φ_A) dA`, with `f_A = −f_B`;
//! * `G_B = p [∫ (∇φ_B − ∇φ_A) ⊗ (y − c_B) dA − (∫ φ_A dA) I] F_B⁻ᵀ`.
//!
//! Every integrand is linear in the potentials and their gradients, so the terms of each element
//! are integrated over the pieces of the overlap in its own fan triangles, on which its gradient
//! is constant and its potential linear: every integral is exact from the piece's area and
//! centroid. (Cutting the overlap by both fans at once gives the same sums with up to four
//! times the clipping.) (Munjiza's force keeps the first term only; the second, the work of the
//! overlap's volume change against the other element's potential, is what makes the force the
//! gradient of U for deforming elements.)
//!
//! For a flat face pressed a depth `d` over a length L into another, `U = ½ p L d² (1/h_A + 1/h_B)`:
//! the traction is `p d (1/h_A + 1/h_B)`, so for squares of side h (`h_A = h_B = h/2`) `p = K_n/4`
//! gives the half-edge law's traction `K_n d / h`.

use crate::math::{Mat2, Real, Vec2, outer, perp};

/// A convex polygon under construction by clipping, in a reusable buffer.
#[derive(Clone, Debug, Default)]
pub struct Clipper {
    a: Vec<Vec2>,
    overlap: Vec<Vec2>,
    sector: Vec<Vec2>,
}

/// Where convex `p` lies against the half-plane `y·n ≤ d`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Inside,
    Outside,
    Across,
}

/// Which side of `y·n ≤ d` the vertices of `p` are on (a vertex on the line counts as inside).
#[inline]
fn side(p: &[Vec2], n: Vec2, d: Real) -> Side {
    let (mut inside, mut outside) = (false, false);
    for v in p {
        if v.dot(&n) - d <= 0.0 {
            inside = true;
        } else {
            outside = true;
        }
    }
    match (inside, outside) {
        (true, false) => Side::Inside,
        (false, _) => Side::Outside,
        (true, true) => Side::Across,
    }
}

/// `p` clipped to both half-planes of a wedge, into `out` (empty if it misses). What
/// [`clip_half_plane`] would give twice, skipping the clips that keep or drop everything.
#[inline]
fn clip_wedge(p: &[Vec2], wedge: &[(Vec2, Real); 2], tmp: &mut Vec<Vec2>, out: &mut Vec<Vec2>) {
    out.clear();
    let (s0, s1) = (
        side(p, wedge[0].0, wedge[0].1),
        side(p, wedge[1].0, wedge[1].1),
    );
    if s0 == Side::Outside || s1 == Side::Outside {
        return;
    }
    match (s0, s1) {
        (Side::Inside, Side::Inside) => out.extend_from_slice(p),
        (Side::Across, Side::Inside) => clip_half_plane(p, wedge[0].0, wedge[0].1, out),
        (Side::Inside, Side::Across) => clip_half_plane(p, wedge[1].0, wedge[1].1, out),
        _ => {
            clip_half_plane(p, wedge[0].0, wedge[0].1, tmp);
            clip_half_plane(tmp, wedge[1].0, wedge[1].1, out);
        }
    }
}

/// Keeps the part of convex `p` where `y·n ≤ d` (Sutherland–Hodgman), into `out`.
#[inline]
fn clip_half_plane(p: &[Vec2], n: Vec2, d: Real, out: &mut Vec<Vec2>) {
    out.clear();
    let m = p.len();
    if m == 0 {
        return;
    }
    let mut prev = p[m - 1];
    let mut dp = prev.dot(&n) - d;
    for &cur in p {
        let dc = cur.dot(&n) - d;
        if dc <= 0.0 {
            if dp > 0.0 {
                out.push(prev + (cur - prev) * (dp / (dp - dc)));
            }
            out.push(cur);
        } else if dp <= 0.0 {
            out.push(prev + (cur - prev) * (dp / (dp - dc)));
        }
        prev = cur;
        dp = dc;
    }
    if out.len() < 3 {
        out.clear();
    }
}

/// Area and centroid of a convex CCW polygon (area 0 and the first vertex if degenerate).
#[inline]
fn area_centroid(p: &[Vec2]) -> (Real, Vec2) {
    let o = p[0];
    let (mut a2, mut m) = (0.0, Vec2::zeros());
    for k in 1..p.len() - 1 {
        let (u, v) = (p[k] - o, p[k + 1] - o);
        let w = u.x * v.y - u.y * v.x;
        a2 += w;
        m += (u + v) * w;
    }
    if a2 > 0.0 {
        (0.5 * a2, o + m / (3.0 * a2))
    } else {
        (0.0, o)
    }
}

/// The pyramid potential of one element: centroid, and per edge j the outward normal `N_j` (edge
/// length times unit normal) and `H_j = N_j·(v_j − c)`.
pub struct Pyramid<'a> {
    /// Current vertices, CCW.
    pub points: &'a [Vec2],
    /// Current centroid.
    pub centroid: Vec2,
}

impl Pyramid<'_> {
    /// `(N_j, H_j)` of edge j.
    #[inline]
    fn edge(&self, j: usize) -> (Vec2, Real) {
        let p = self.points;
        let (v0, v1) = (p[j], p[(j + 1) % p.len()]);
        let e = v1 - v0;
        let n = Vec2::new(e.y, -e.x);
        (n, n.dot(&(v0 - self.centroid)))
    }

    /// The two half-planes `y·n ≤ d` of the fan wedge of edge j (between the rays to `v_j` and
    /// `v_{j+1}`).
    #[inline]
    fn wedge(&self, j: usize) -> [(Vec2, Real); 2] {
        let p = self.points;
        let c = self.centroid;
        let (r0, r1) = (p[j] - c, p[(j + 1) % p.len()] - c);
        // cross(r0, y − c) ≥ 0 and cross(r1, y − c) ≤ 0.
        let (n0, n1) = (-perp(&r0), perp(&r1));
        [(n0, n0.dot(&c)), (n1, n1.dot(&c))]
    }
}

/// Energy and generalised forces of one potential contact, before the penalty p and the
/// `F⁻ᵀ` factors: the caller forms `f_B = p·force_b`, `G_A = p·moment_a·F_A⁻ᵀ`, and so on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairIntegrals {
    /// `∫ (φ_A + φ_B) dA`, m².
    pub energy: Real,
    /// `∫ (∇φ_B − ∇φ_A) dA` (the force on B over p; on A the opposite), m.
    pub force_b: Vec2,
    /// `∫ (∇φ_A − ∇φ_B) ⊗ (y − c_A) dA − (∫ φ_B dA) I`, m².
    pub moment_a: Mat2,
    /// `∫ (∇φ_B − ∇φ_A) ⊗ (y − c_B) dA − (∫ φ_A dA) I`, m².
    pub moment_b: Mat2,
    /// Overlap area, m².
    pub area: Real,
    /// Overlap centroid.
    pub centroid: Vec2,
    /// Overlap diameter (its longest vertex-to-vertex distance): the contact length, m.
    pub length: Real,
    /// The two vertices of the overlap that span its diameter: the ends of the contact.
    pub ends: [Vec2; 2],
}

impl Clipper {
    /// The overlap integrals of elements `a` and `b` (both with potentials), or of element `a`
    /// and a rigid convex polygon `b` without one (`rigid`: `φ_B = 0`; `moment_b` is then of no
    /// use). `None` if they do not overlap.
    pub fn pair(&mut self, a: &Pyramid, b: &Pyramid, rigid: bool) -> Option<PairIntegrals> {
        // An element without a free edge has no placed polygon.
        if a.points.is_empty() || b.points.is_empty() {
            return None;
        }
        // Boxes apart: no overlap (what the clipping would find, sooner).
        let (lo_a, hi_a) = extent(a.points);
        let (lo_b, hi_b) = extent(b.points);
        if hi_a.x < lo_b.x || hi_b.x < lo_a.x || hi_a.y < lo_b.y || hi_b.y < lo_a.y {
            return None;
        }
        // The overlap: A clipped by every edge line of B (an edge that keeps all of it is
        // skipped: the clip would copy it unchanged).
        self.overlap.clear();
        self.overlap.extend_from_slice(a.points);
        for k in 0..b.points.len() {
            let (v0, v1) = (b.points[k], b.points[(k + 1) % b.points.len()]);
            let e = v1 - v0;
            let n = Vec2::new(e.y, -e.x);
            let d = n.dot(&v0);
            match side(&self.overlap, n, d) {
                Side::Inside => continue,
                Side::Outside => return None,
                Side::Across => {}
            }
            clip_half_plane(&self.overlap, n, d, &mut self.a);
            std::mem::swap(&mut self.overlap, &mut self.a);
            if self.overlap.is_empty() {
                return None;
            }
        }
        let (area, centroid) = area_centroid(&self.overlap);
        if area <= 0.0 {
            return None;
        }
        let (length, ends) = diameter(&self.overlap);
        let mut out = PairIntegrals {
            area,
            centroid,
            length,
            ends,
            ..PairIntegrals::default()
        };
        // Every integrand is linear in the two potentials, so each is integrated over the pieces
        // of the overlap in its own element's fan wedges (where its gradient is constant and the
        // potential linear): φ_A and ∇φ_A over A's wedges, φ_B and ∇φ_B over B's.
        let (ca, cb) = (a.centroid, b.centroid);
        for j in 0..a.points.len() {
            clip_wedge(&self.overlap, &a.wedge(j), &mut self.a, &mut self.sector);
            if self.sector.is_empty() {
                continue;
            }
            let (s, q) = area_centroid(&self.sector);
            if s <= 0.0 {
                continue;
            }
            let (na, ha) = a.edge(j);
            let phi_a = s * (1.0 - na.dot(&(q - ca)) / ha);
            let g = -na / ha * s;
            out.energy += phi_a;
            out.force_b -= g;
            out.moment_a += outer(&g, &(q - ca));
            out.moment_b -= outer(&g, &(q - cb)) + Mat2::identity() * phi_a;
        }
        if !rigid {
            for k in 0..b.points.len() {
                clip_wedge(&self.overlap, &b.wedge(k), &mut self.a, &mut self.sector);
                if self.sector.is_empty() {
                    continue;
                }
                let (s, q) = area_centroid(&self.sector);
                if s <= 0.0 {
                    continue;
                }
                let (nb, hb) = b.edge(k);
                let phi_b = s * (1.0 - nb.dot(&(q - cb)) / hb);
                let g = -nb / hb * s;
                out.energy += phi_b;
                out.force_b += g;
                out.moment_a -= outer(&g, &(q - ca)) + Mat2::identity() * phi_b;
                out.moment_b += outer(&g, &(q - cb));
            }
        }
        Some(out)
    }
}

/// Lower-left and upper-right corners of the points' bounding box.
#[inline]
fn extent(p: &[Vec2]) -> (Vec2, Vec2) {
    let (mut lo, mut hi) = (p[0], p[0]);
    for v in &p[1..] {
        lo = lo.inf(v);
        hi = hi.sup(v);
    }
    (lo, hi)
}

/// Longest vertex-to-vertex distance of a small polygon (m), and the two vertices.
fn diameter(p: &[Vec2]) -> (Real, [Vec2; 2]) {
    let mut best = (0.0, [p[0], p[0]]);
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d2 = (p[i] - p[j]).norm_squared();
            if d2 > best.0 {
                best = (d2, [p[i], p[j]]);
            }
        }
    }
    (best.0.sqrt(), best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{mat2, rotation, vec2};

    fn placed(reference: &[Vec2], xc: Vec2, c: Vec2, f: &Mat2) -> Vec<Vec2> {
        reference.iter().map(|x| c + f * (x - xc)).collect()
    }

    fn centroid_of(p: &[Vec2]) -> Vec2 {
        area_centroid(p).1
    }

    /// The integrals are the exact gradient of the energy: for two deformed, rotated triangles and
    /// a square against a pentagon, overlapping across several fan wedges, the central
    /// differences of `∫(φ_A + φ_B)` in every centroid and deformation-gradient component of both
    /// elements match `−force`, `−moment·F⁻ᵀ` to 1e-6 relative. The rigid variant (`φ_B = 0`)
    /// matches the differences in A's coordinates.
    #[test]
    fn forces_are_the_gradient_of_the_energy() {
        let tri = [vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.3, 0.8)];
        let square = [
            vec2(0.0, 0.0),
            vec2(1.0, 0.0),
            vec2(1.0, 1.0),
            vec2(0.0, 1.0),
        ];
        let penta = [
            vec2(0.0, 0.0),
            vec2(0.5, 0.0),
            vec2(1.0, 0.0),
            vec2(1.0, 1.0),
            vec2(0.0, 1.0),
        ];
        // (reference A, reference B, c_B, F_A, F_B, c_A)
        type Case<'a> = (&'a [Vec2], &'a [Vec2], Vec2, Mat2, Mat2, Vec2);
        let cases: [Case; 2] = [
            (
                &tri,
                &tri,
                vec2(0.55, 0.5),
                mat2(1.02, 0.05, -0.03, 0.97),
                rotation(2.6) * mat2(0.98, 0.02, 0.04, 1.03),
                vec2(0.3, 0.1),
            ),
            (
                &square,
                &penta,
                vec2(0.8, 0.35),
                mat2(1.0, 0.01, 0.0, 0.99),
                rotation(0.3) * mat2(1.01, 0.0, 0.02, 1.0),
                vec2(0.0, 0.0),
            ),
        ];
        for (ra, rb, cb0, fa0, fb0, ca0) in cases {
            let (xa, xb) = (centroid_of(ra), centroid_of(rb));
            for rigid in [false, true] {
                // State: (c_A, F_A, c_B, F_B) as 12 numbers.
                let pack = |ca: Vec2, fa: Mat2, cb: Vec2, fb: Mat2| {
                    [
                        ca.x, ca.y, fa.m11, fa.m12, fa.m21, fa.m22, cb.x, cb.y, fb.m11, fb.m12,
                        fb.m21, fb.m22,
                    ]
                };
                let unpack = |s: &[Real; 12]| {
                    (
                        vec2(s[0], s[1]),
                        mat2(s[2], s[3], s[4], s[5]),
                        vec2(s[6], s[7]),
                        mat2(s[8], s[9], s[10], s[11]),
                    )
                };
                let mut clip = Clipper::default();
                let mut integrals = |s: &[Real; 12]| {
                    let (ca, fa, cb, fb) = unpack(s);
                    let (pa, pb) = (placed(ra, xa, ca, &fa), placed(rb, xb, cb, &fb));
                    let a = Pyramid {
                        points: &pa,
                        centroid: ca,
                    };
                    let b = Pyramid {
                        points: &pb,
                        centroid: cb,
                    };
                    clip.pair(&a, &b, rigid)
                };
                let s0 = pack(ca0, fa0, cb0, fb0);
                let r = integrals(&s0).expect("the cases overlap");
                assert!(r.energy > 0.0);
                let ga = r.moment_a * fa0.try_inverse().unwrap().transpose();
                let gb = r.moment_b * fb0.try_inverse().unwrap().transpose();
                let analytic = pack(-r.force_b, ga, r.force_b, gb);
                let scale = r.force_b.norm().max(ga.norm());
                let h = 1e-7;
                // A rigid B has no potential to differentiate: only A's coordinates are compared.
                let dofs = if rigid { 6 } else { 12 };
                for d in 0..dofs {
                    let (mut sp, mut sm) = (s0, s0);
                    sp[d] += h;
                    sm[d] -= h;
                    let energy = |r: Option<PairIntegrals>| r.map_or(0.0, |r| r.energy);
                    let fd = -(energy(integrals(&sp)) - energy(integrals(&sm))) / (2.0 * h);
                    assert!(
                        (fd - analytic[d]).abs() <= 1e-6 * scale,
                        "rigid {rigid}, dof {d}: {fd} vs {}",
                        analytic[d]
                    );
                }
            }
        }
    }

    /// An element without a free edge is placed with no vertices (`Shapes`): a pair with it has
    /// no overlap, whichever side it is on, and with the indenter too.
    #[test]
    fn an_unplaced_element_overlaps_nothing() {
        let square = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        let placed = Pyramid {
            points: &square,
            centroid: Vec2::new(0.5, 0.5),
        };
        let unplaced = Pyramid {
            points: &[],
            centroid: Vec2::new(0.5, 0.5),
        };
        let mut c = Clipper::default();
        assert!(c.pair(&placed, &unplaced, false).is_none());
        assert!(c.pair(&unplaced, &placed, false).is_none());
        assert!(c.pair(&unplaced, &placed, true).is_none());
    }

    /// A flat face pressed a depth d into another over a length L stores
    /// `½ L d² (1/h_A + 1/h_B)` (over p) plus the corners of the strip: for two unit squares
    /// (h = ½) `φ = 2 min(x, 1 − x, s)` at depth s, so `U = 2d² − 4d³/3` and the force on B is
    /// `4d − 4d²`, to 1e-12 relative.
    #[test]
    fn flat_contact_energy() {
        let d = 0.01;
        let a: Vec<Vec2> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| vec2(x, y))
            .collect();
        let b: Vec<Vec2> = a.iter().map(|p| p + vec2(0.0, 1.0 - d)).collect();
        let mut clip = Clipper::default();
        let r = clip
            .pair(
                &Pyramid {
                    points: &a,
                    centroid: vec2(0.5, 0.5),
                },
                &Pyramid {
                    points: &b,
                    centroid: vec2(0.5, 1.5 - d),
                },
                false,
            )
            .expect("overlap");
        let want = 2.0 * d * d - 4.0 / 3.0 * d * d * d;
        assert!(
            (r.energy - want).abs() < 1e-12 * want,
            "{} vs {want}",
            r.energy
        );
        let force = 4.0 * d - 4.0 * d * d;
        assert!((r.force_b - vec2(0.0, force)).norm() < 1e-12 * force);
        assert!((r.length - (1.0 + d * d).sqrt()).abs() < 1e-12);
    }
}
