//! Bonds: the intact mesh lines.
//!
//! Two elements that share an edge in the initial mesh are joined along it by a penalty bond. At a
//! material point `X` of the edge the two elements place the same point at `x_a(X)` and `x_b(X)`;
//! the gap `g = x_b − x_a` splits into an opening `δn = g·n` along the current outward normal `n` of
//! element `a` and a slip `δs = g·s` along the edge. Tractions (paper notation, tension positive):
//!
//! `t_n = (p_b / h) δn`, `t_s = (p_b,s / h) δs`,
//!
//! with `h = (X_c,b − X_c,a)·n₀` the normal distance between the two reference centroids. This `h`
//! makes a uniform stress state exactly representable on tensor-product meshes (the gaps are then
//! compatible around every vertex), so the assembly behaves as the elements in series with bond
//! layers of compliance `1/p_b`: apparent modulus `1/(1/M + 1/p_b)`.
//!
//! The gap is linear along the edge, so two Gauss points integrate the bond energy
//! `½ ∫ (k_n δn² + k_s δs²) ds` (and therefore the forces) exactly over the reference length.

use crate::element::Elements;
use crate::math::{Real, Vec2, outer, perp};
use crate::mesh::SharedEdge;
use serde::{Deserialize, Serialize};

/// Gauss points on [0, 1] for two-point quadrature.
pub const GAUSS_2: [Real; 2] = [0.211_324_865_405_187_1, 0.788_675_134_594_812_9];

/// Parameters of the bond law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BondParams {
    /// Normal bond penalty as a multiple of the element Young's modulus, p_b / E (default: 50).
    ///
    /// The apparent modulus of a bonded assembly is about `1/(1/M + 1/p_b)`: at 50 E the
    /// plane-strain modulus M of the paper's ice is reproduced within 4%, the wave speed within 2%.
    /// The cost is a time step about `sqrt(M/(M + p_b))` of the element-only one (0.18 here).
    pub penalty_factor: Real,
    /// Shear penalty relative to the normal one, p_b,s / p_b (default: 1).
    pub shear_ratio: Real,
}

impl Default for BondParams {
    fn default() -> Self {
        Self {
            penalty_factor: 50.0,
            shear_ratio: 1.0,
        }
    }
}

/// State of a bond.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BondState {
    /// The mesh line is intact.
    Intact,
    /// Broken; its faces interact by contact.
    Broken,
}

/// All bonds, as a struct of arrays.
#[derive(Clone, Debug, Default)]
pub struct Bonds {
    /// First element (its CCW order runs along the edge from p0 to p1).
    pub a: Vec<u32>,
    /// Second element.
    pub b: Vec<u32>,
    /// Lever arm `X_m − X_c,a` of the edge midpoint in element a, m.
    pub arm_a: Vec<Vec2>,
    /// Lever arm `X_m − X_c,b` of the edge midpoint in element b, m.
    pub arm_b: Vec<Vec2>,
    /// Reference edge vector `p1 − p0`, m.
    pub edge: Vec<Vec2>,
    /// Reference end points `[p0, p1]` (exact mesh vertices, a's CCW order), m.
    pub ends: Vec<[Vec2; 2]>,
    /// Normal distance between the reference centroids, h, m.
    pub h: Vec<Real>,
    /// Normal stiffness per Gauss point, `(p_b / h) · L / 2`, N/m².
    pub kn: Vec<Real>,
    /// Shear stiffness per Gauss point, `(p_b,s / h) · L / 2`, N/m².
    pub ks: Vec<Real>,
    /// Index of the bonded edge in the polygons of a and b (edge k runs from vertex k to k + 1).
    pub edge_index: Vec<[u16; 2]>,
    /// State.
    pub state: Vec<BondState>,
    /// Tensile strength of each bond (normal traction at which it breaks), Pa (∞: no failure).
    pub tension_limit: Vec<Real>,
    /// Cohesion of each bond (shear traction at zero normal stress at which it breaks), Pa.
    pub cohesion_limit: Vec<Real>,
    /// Friction coefficient μ = tan φ of the failure criterion `|t_s| > c + μ σ_n`.
    pub friction: Real,
    /// Whether tension lowers the shear strength (`c + μ σ_n` with σ_n signed, the paper's eq. 1)
    /// rather than leaving it at `c` (`c + μ max(σ_n, 0)`).
    pub friction_in_tension: bool,
    /// Normal penalty p_b, Pa.
    pub penalty: Real,
    /// Shear penalty over normal penalty.
    pub shear_ratio: Real,
}

/// Tractions of a bond at one Gauss point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondTraction {
    /// Normal traction, Pa (tension positive).
    pub normal: Real,
    /// Shear traction, Pa.
    pub shear: Real,
}

impl Bonds {
    /// Bonds on the shared edges of a mesh whose elements are `elements`, with penalty
    /// `penalty_factor · young` Pa.
    pub fn from_edges(
        edges: &[SharedEdge],
        elements: &Elements,
        params: &BondParams,
        young: Real,
    ) -> Self {
        let mut bonds = Self {
            penalty: params.penalty_factor * young,
            shear_ratio: params.shear_ratio,
            ..Self::default()
        };
        for e in edges {
            bonds.push(e, elements);
        }
        bonds
    }

    /// Adds an intact bond on edge `e` (no failure until limits are set).
    pub fn push(&mut self, e: &SharedEdge, elements: &Elements) {
        self.a.push(0);
        self.b.push(0);
        self.arm_a.push(Vec2::zeros());
        self.arm_b.push(Vec2::zeros());
        self.edge.push(Vec2::zeros());
        self.ends.push([Vec2::zeros(); 2]);
        self.h.push(0.0);
        self.kn.push(0.0);
        self.ks.push(0.0);
        self.edge_index.push([0, 0]);
        self.state.push(BondState::Intact);
        self.tension_limit.push(Real::INFINITY);
        self.cohesion_limit.push(Real::INFINITY);
        self.reset(self.len() - 1, e, elements);
    }

    /// Recomputes bond `k` for edge `e` (its elements' current reference geometry); keeps its state
    /// and limits. Used when a split moves a bond to a child or cuts it in two.
    pub fn reset(&mut self, k: usize, e: &SharedEdge, elements: &Elements) {
        let (a, b) = (e.a as usize, e.b as usize);
        let (xa, xb) = (elements.ref_centroid[a], elements.ref_centroid[b]);
        let edge = e.p1 - e.p0;
        let len = edge.norm();
        let n0 = -perp(&edge) / len;
        let h = (xb - xa).dot(&n0);
        let mid = e.p0 + edge * 0.5;
        self.edge_index[k] = [
            edge_index_of(elements.ref_polygon(a), e.p0, e.p1),
            edge_index_of(elements.ref_polygon(b), e.p1, e.p0),
        ];
        self.a[k] = e.a;
        self.b[k] = e.b;
        self.arm_a[k] = mid - xa;
        self.arm_b[k] = mid - xb;
        self.edge[k] = edge;
        self.ends[k] = [e.p0, e.p1];
        self.h[k] = h;
        self.kn[k] = self.penalty / h * 0.5 * len;
        self.ks[k] = self.penalty * self.shear_ratio / h * 0.5 * len;
    }

    /// Stored energy of the intact bonds at the current placement, J/m (no forces are touched).
    pub fn energy(&self, el: &Elements) -> Real {
        let mut energy = 0.0;
        for k in 0..self.len() {
            if self.state[k] != BondState::Intact {
                continue;
            }
            let (a, b) = (self.a[k] as usize, self.b[k] as usize);
            let e = self.edge[k];
            let gm = (el.c[b] + el.f[b] * self.arm_b[k]) - (el.c[a] + el.f[a] * self.arm_a[k]);
            let d = (el.f[b] - el.f[a]) * e;
            let t = el.f[a] * e;
            let s = t / t.norm();
            let split = |x: &Vec2| (x.x * s.y - x.y * s.x, x.dot(&s));
            let ((gn, gs), (dn, ds)) = (split(&gm), split(&d));
            energy +=
                self.kn[k] * (gn * gn + dn * dn / 12.0) + self.ks[k] * (gs * gs + ds * ds / 12.0);
        }
        energy
    }

    /// The edge of bond `k` as a shared edge (reference end points, a's CCW order).
    pub fn shared_edge(&self, k: usize) -> SharedEdge {
        let [p0, p1] = self.ends[k];
        SharedEdge {
            a: self.a[k],
            b: self.b[k],
            p0,
            p1,
        }
    }

    /// Whether normal traction `tn` (tension positive) and shear traction `ts`, Pa, break bond
    /// `k`: `tn > T` or `|ts| > c + μ max(−tn, 0)` (`c + μ (−tn)` for eq. 1 alone).
    #[inline(always)]
    pub fn exceeds(&self, k: usize, tn: Real, ts: Real) -> bool {
        let compression = if self.friction_in_tension {
            -tn
        } else {
            (-tn).max(0.0)
        };
        tn > self.tension_limit[k]
            || ts.abs() > self.cohesion_limit[k] + self.friction * compression
    }

    /// Number of bonds (intact and broken).
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// True if there are no bonds.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    /// Gap `x_b − x_a` of bond `k` at Gauss point `q`, m, and the current unit normal (outward of a).
    #[inline(always)]
    pub fn gap(&self, k: usize, q: usize, el: &Elements) -> (Vec2, Vec2) {
        let (a, b) = (self.a[k] as usize, self.b[k] as usize);
        let along = self.edge[k] * (GAUSS_2[q] - 0.5);
        let xa = el.c[a] + el.f[a] * (self.arm_a[k] + along);
        let xb = el.c[b] + el.f[b] * (self.arm_b[k] + along);
        let t = el.f[a] * self.edge[k];
        (xb - xa, -perp(&t) / t.norm())
    }

    /// Opening δn and slip δs of bond `k` at Gauss point `q`, m.
    pub fn opening(&self, k: usize, q: usize, el: &Elements) -> (Real, Real) {
        let (g, n) = self.gap(k, q, el);
        (g.dot(&n), g.dot(&-perp(&n)))
    }

    /// Tractions of bond `k` at Gauss point `q`, Pa.
    pub fn traction(&self, k: usize, q: usize, el: &Elements) -> BondTraction {
        let (dn, ds) = self.opening(k, q, el);
        let half_len = 0.5 * self.edge[k].norm();
        BondTraction {
            normal: self.kn[k] / half_len * dn,
            shear: self.ks[k] / half_len * ds,
        }
    }

    /// Adds the forces of all intact bonds to the elements' force accumulators and returns the
    /// stored bond energy, J/m (computed only when `ENERGY` is true, else 0).
    ///
    /// The two-point Gauss sum is evaluated in closed form about the edge midpoint: with the gap
    /// `g(ξ) = g_m + ξ d` along the edge (`d = (F_b − F_a) e`, ξ = ±1/(2√3) at the Gauss points) and
    /// `K = k_n n nᵀ + k_s s sᵀ` per point, the force on a is `2 K g_m`, its generalised force
    /// `2 K g_m r_mᵀ + (1/6) K d eᵀ`, and the energy `g_mᵀ K g_m + (1/12) dᵀ K d` — the same numbers
    /// as the two-point sum, with half the arithmetic.
    pub fn accumulate_forces<const ENERGY: bool>(&self, el: &mut Elements) -> Real {
        self.accumulate(el, ENERGY, false, &mut Vec::new())
    }

    /// As [`Bonds::accumulate_forces`] (with the stored energy only when `energy` is true), and
    /// when `failure` is true also checks the failure criterion (paper eq. 1 plus tension) at both
    /// Gauss points of every intact bond: it breaks when `t_n > T` or `|t_s| > c + μ max(−t_n, 0)`
    /// (`c + μ σ_n`, σ_n signed, for eq. 1 alone). Breaking bonds are pushed to `breaks` (by index
    /// order); their state is left for the caller to change after the step.
    pub fn accumulate(
        &self,
        el: &mut Elements,
        energy: bool,
        failure: bool,
        breaks: &mut Vec<u32>,
    ) -> Real {
        match (energy, self.shear_ratio == 1.0, failure) {
            (true, true, true) => self.accumulate_with::<true, true, true>(el, breaks),
            (true, true, false) => self.accumulate_with::<true, true, false>(el, breaks),
            (true, false, true) => self.accumulate_with::<true, false, true>(el, breaks),
            (true, false, false) => self.accumulate_with::<true, false, false>(el, breaks),
            (false, true, true) => self.accumulate_with::<false, true, true>(el, breaks),
            (false, true, false) => self.accumulate_with::<false, true, false>(el, breaks),
            (false, false, true) => self.accumulate_with::<false, false, true>(el, breaks),
            (false, false, false) => self.accumulate_with::<false, false, false>(el, breaks),
        }
    }

    /// The force loop. With `ISOTROPIC` (k_n = k_s for every bond, the default) `K = k I` and the
    /// current normal is not needed at all.
    fn accumulate_with<const ENERGY: bool, const ISOTROPIC: bool, const FAILURE: bool>(
        &self,
        el: &mut Elements,
        breaks: &mut Vec<u32>,
    ) -> Real {
        let mut energy = 0.0;
        for k in 0..self.len() {
            if self.state[k] != BondState::Intact {
                continue;
            }
            let (a, b) = (self.a[k] as usize, self.b[k] as usize);
            let (fa, fb) = (el.f[a], el.f[b]);
            let e = self.edge[k];
            let (kn, ks) = (self.kn[k], self.ks[k]);
            let (ra, rb) = (self.arm_a[k], self.arm_b[k]);
            let gm = (el.c[b] + fb * rb) - (el.c[a] + fa * ra);
            let d = (fb - fa) * e;
            let (kg, kd) = if ISOTROPIC {
                if ENERGY {
                    energy += kn * (gm.norm_squared() + d.norm_squared() / 12.0);
                }
                (gm * kn, d * kn)
            } else {
                let t = fa * e;
                let s = t / t.norm(); // unit tangent; the outward normal of a is n = (s.y, −s.x)
                // K x for the per-point stiffness K = kn n nᵀ + ks s sᵀ.
                let kx = |x: &Vec2| -> (Vec2, Real) {
                    let xs = x.dot(&s);
                    let xn = x.x * s.y - x.y * s.x;
                    let kx = Vec2::new(
                        kn * xn * s.y + ks * xs * s.x,
                        -kn * xn * s.x + ks * xs * s.y,
                    );
                    (kx, kn * xn * xn + ks * xs * xs)
                };
                let (kg, eg) = kx(&gm);
                let (kd, ed) = kx(&d);
                if ENERGY {
                    energy += eg + ed / 12.0;
                }
                (kg, kd)
            };
            if FAILURE {
                // Tractions at the two Gauss points g = g_m ± d/(2√3): t = (p/h) g.
                let t = fa * e;
                let s = t / t.norm();
                let inv_half = 1.0 / (0.5 * e.norm());
                let (kfn, kfs) = (kn * inv_half, ks * inv_half);
                let half_spread = d * (0.5 / 3f64.sqrt());
                for g in [gm + half_spread, gm - half_spread] {
                    let tn = kfn * (g.x * s.y - g.y * s.x);
                    if self.exceeds(k, tn, kfs * g.dot(&s)) {
                        breaks.push(k as u32);
                        break;
                    }
                }
            }
            let f = kg * 2.0; // force on a, towards b; on b the opposite
            let spread = outer(&kd, &e) * (1.0 / 6.0);
            el.force[a] += f;
            el.force[b] -= f;
            el.gforce[a] += outer(&f, &ra) + spread;
            el.gforce[b] -= outer(&f, &rb) + spread;
        }
        energy
    }
}

impl Bonds {
    /// The mesh-line check of a conforming mesh, where intact elements share nodes and an intact
    /// bond carries no penalty: the traction on the line is the consistent one, `t = σ̄ n` with
    /// `σ̄ = ½(σ_a + σ_b)` the mean of the two elements' global stresses and `n` the current
    /// outward normal of element a (the traction of interior-penalty and DG/cohesive methods,
    /// Radovitzky et al. 2011). The bond breaks when `t_n > T` or `|t_s| > c + μ max(−t_n, 0)`
    /// (as [`Bonds::exceeds`]); breaking bonds are pushed to `breaks` in index order.
    pub fn check_stress(&self, el: &Elements, breaks: &mut Vec<u32>) {
        for k in 0..self.len() {
            if self.state[k] != BondState::Intact {
                continue;
            }
            let (a, b) = (self.a[k] as usize, self.b[k] as usize);
            let sigma = 0.5 * (el.global_stress(a) + el.global_stress(b));
            let t = el.f[a] * self.edge[k];
            let s = t / t.norm();
            let n = Vec2::new(s.y, -s.x);
            let traction = sigma * n;
            if self.exceeds(k, traction.dot(&n), traction.dot(&s)) {
                breaks.push(k as u32);
            }
        }
    }
}

/// Index k of the edge `from → to` in a polygon (edge k runs from vertex k to k + 1).
pub fn edge_index_of(poly: &[Vec2], from: Vec2, to: Vec2) -> u16 {
    let m = poly.len();
    (0..m)
        .find(|&k| poly[k] == from && poly[(k + 1) % m] == to)
        .unwrap_or(0) as u16
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat2, mat2, vec2};

    /// `energy` equals the energy the force loop integrates (1e-12 relative), for a deformed
    /// irregular mesh with normal and shear penalties that differ.
    #[test]
    fn energy_matches_force_loop() {
        let m = crate::mesh::irregular_hanging(Vec2::zeros(), 0.5, 4, 3);
        let mut el = Elements::from_mesh(&m, 917.0, 1.0);
        let params = BondParams {
            penalty_factor: 50.0,
            shear_ratio: 0.7,
        };
        let bonds = Bonds::from_edges(&m.shared_edges(), &el, &params, 3.5e9);
        for i in 0..el.len() {
            let x = el.ref_centroid[i];
            let b = mat2(1.0 + 1e-4 * x.y, 2e-5 * x.x, -3e-5, 1.0 - 5e-5 * x.x);
            el.set_affine(
                i,
                &vec2(1e-5 * x.x * x.y, 0.0),
                &b,
                &Vec2::zeros(),
                &Mat2::zeros(),
            );
        }
        let e1 = bonds.energy(&el);
        let e2 = bonds.accumulate_forces::<true>(&mut el);
        assert!(
            (e1 - e2).abs() <= 1e-12 * e2.abs() && e2 > 0.0,
            "{e1} vs {e2}"
        );
    }
}
