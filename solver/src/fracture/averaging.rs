//! Failure checked on stress averaged over a fixed length (`failure.averaging_length`).
//!
//! The local checks read one point: a bond its penalty traction at a Gauss point, an element its
//! own stress. Next to the punch corner the stress is singular (`σ ∝ r^-½`), so what a point check
//! sees grows as the mesh is refined (∝ h^-½) and the onset of failure falls with it. Averaging
//! over a material length ℓ bounds what a check can see (`∝ ℓ^-½` once `h < ℓ`), the usual
//! nonlocal regularisation of a strength criterion:
//!
//! * the **neighbourhood** `N(i)` of element `i`: the elements reachable from it through intact
//!   bonds whose reference centroids lie within ℓ of its own (a crack or a free face bounds it, so
//!   no average reaches across a broken bond; a fragment smaller than ℓ averages over itself);
//! * the **averaged stress** `σ̄ᵢ = Σ wⱼ σⱼ / Σ wⱼ` over `N(i)`, in the global frame (`σⱼ = Rⱼ σ̂ⱼ
//!   Rⱼᵀ` from the corotated stress), with `wⱼ = Aⱼ (1 − r²/ℓ²)²`, r the distance of the
//!   reference centroids;
//! * an element splits when `σ̄ᵢ` meets the centroid criteria, along their planes;
//! * a bond breaks when the traction `t = σ̄ n` of the mean `½(σ̄_a + σ̄_b)` of its elements on its
//!   current normal `n = R_a n₀` meets the mesh-line criterion;
//! * with `strength.measure = "neighbourhood"` the size the strength curve sees is
//!   `L = sqrt(Σ Aⱼ)` over `N(i)`: a fixed volume in a resolved continuum (about `sqrt(π) ℓ`
//!   inside, `sqrt(π/2) ℓ` at a free face), the element itself where elements are larger than ℓ,
//!   and the whole piece for a fragment smaller than ℓ. Then neither the stress a check sees nor
//!   the strength it is compared with depends on the element size once `h < ℓ`.
//!
//! Neighbourhoods are rebuilt whenever the topology changes (a bond breaks or an element splits).

use crate::bond::{BondState, Bonds};
use crate::element::{Elements, rot};
use crate::fracture::SplitRequest;
use crate::fracture::criteria::{SplitLimits, split_check};
use crate::material::principal_values;
use crate::math::{Mat2, Real, Vec2};

/// Neighbourhoods of a fixed length and the stresses averaged over them.
#[derive(Clone, Debug, Default)]
pub struct Averaging {
    /// The averaging length ℓ, m.
    pub length: Real,
    /// `start[i]..start[i + 1]` indexes element i's neighbours in `members` and `weights`.
    start: Vec<u32>,
    /// Neighbour indices (each element's own first).
    members: Vec<u32>,
    /// Normalised weights (sum 1 over each neighbourhood).
    weights: Vec<Real>,
    /// `sqrt(Σ Aⱼ)` over each neighbourhood, m.
    size: Vec<Real>,
    /// Averaged stresses of the last check, global frame, Pa.
    averaged: Vec<Mat2>,
}

impl Averaging {
    /// Neighbourhoods of length `length` on the current topology.
    pub fn new(length: Real, elements: &Elements, bonds: &Bonds) -> Self {
        let mut a = Self {
            length,
            ..Self::default()
        };
        a.rebuild(elements, bonds);
        a
    }

    /// Rebuilds every neighbourhood from the current elements and intact bonds.
    pub fn rebuild(&mut self, el: &Elements, bonds: &Bonds) {
        let n = el.len();
        // Adjacency through intact bonds (CSR), in bond order.
        let mut degree = vec![0u32; n + 1];
        for k in 0..bonds.len() {
            if bonds.state[k] == BondState::Intact {
                degree[bonds.a[k] as usize] += 1;
                degree[bonds.b[k] as usize] += 1;
            }
        }
        let mut adj_start = vec![0u32; n + 1];
        for i in 0..n {
            adj_start[i + 1] = adj_start[i] + degree[i];
        }
        let mut fill = adj_start.clone();
        let mut adj = vec![0u32; adj_start[n] as usize];
        for k in 0..bonds.len() {
            if bonds.state[k] == BondState::Intact {
                let (a, b) = (bonds.a[k] as usize, bonds.b[k] as usize);
                adj[fill[a] as usize] = b as u32;
                fill[a] += 1;
                adj[fill[b] as usize] = a as u32;
                fill[b] += 1;
            }
        }
        let l2 = self.length * self.length;
        self.start.clear();
        self.members.clear();
        self.weights.clear();
        self.size.clear();
        self.start.push(0);
        // Breadth-first search from each element, expanding only through members.
        let mut seen = vec![u32::MAX; n];
        let mut queue: Vec<u32> = Vec::new();
        for i in 0..n {
            let xi = el.ref_centroid[i];
            let first = self.members.len();
            queue.clear();
            queue.push(i as u32);
            seen[i] = i as u32;
            let mut head = 0;
            while head < queue.len() {
                let j = queue[head] as usize;
                head += 1;
                self.members.push(j as u32);
                for &m in &adj[adj_start[j] as usize..adj_start[j + 1] as usize] {
                    let m = m as usize;
                    if seen[m] != i as u32 && (el.ref_centroid[m] - xi).norm_squared() <= l2 {
                        seen[m] = i as u32;
                        queue.push(m as u32);
                    }
                }
            }
            let (mut total, mut area) = (0.0, 0.0);
            for &j in &self.members[first..] {
                let r2 = (el.ref_centroid[j as usize] - xi).norm_squared();
                let w = el.area[j as usize] * (1.0 - r2 / l2).powi(2);
                self.weights.push(w);
                total += w;
                area += el.area[j as usize];
            }
            for w in &mut self.weights[first..] {
                *w /= total;
            }
            self.size.push(area.sqrt());
            self.start.push(self.members.len() as u32);
        }
        self.averaged.resize(n, Mat2::zeros());
    }

    /// `sqrt(Σ Aⱼ)` over each element's neighbourhood, m (the `neighbourhood` size measure).
    pub fn sizes(&self) -> &[Real] {
        &self.size
    }

    /// The members of element `i`'s neighbourhood (its own index first).
    pub fn members(&self, i: usize) -> &[u32] {
        &self.members[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The averaged stress of every element from the elements' current corotated stresses and
    /// rotations, global frame, Pa (also kept for [`Averaging::averaged`]).
    pub fn average(&mut self, el: &Elements) -> &[Mat2] {
        let global: Vec<Mat2> = (0..el.len())
            .map(|i| {
                let r = rot(el.rotation[i]);
                r * el.stress[i] * r.transpose()
            })
            .collect();
        for i in 0..el.len() {
            let (s, e) = (self.start[i] as usize, self.start[i + 1] as usize);
            let mut sum = Mat2::zeros();
            for (j, w) in self.members[s..e].iter().zip(&self.weights[s..e]) {
                sum += global[*j as usize] * *w;
            }
            self.averaged[i] = sum;
        }
        &self.averaged
    }

    /// The averaged stresses of the last [`Averaging::average`] or [`Averaging::check`], Pa.
    pub fn averaged(&self) -> &[Mat2] {
        &self.averaged
    }

    /// The failure checks on averaged stress (see the module doc): intact bonds that break go to
    /// `breaks` (index order), elements that split to `splits` (index order). `bonds_on` and
    /// `split_limits` say which checks run.
    pub fn check(
        &mut self,
        el: &Elements,
        bonds: &Bonds,
        bonds_on: bool,
        split_limits: Option<&SplitLimits>,
        breaks: &mut Vec<u32>,
        splits: &mut Vec<SplitRequest>,
    ) {
        self.average(el);
        let sig = &self.averaged;
        if bonds_on {
            for k in 0..bonds.len() {
                if bonds.state[k] != BondState::Intact {
                    continue;
                }
                let (a, b) = (bonds.a[k] as usize, bonds.b[k] as usize);
                let s = (sig[a] + sig[b]) * 0.5;
                let t0 = bonds.edge[k] / bonds.edge[k].norm();
                let t = rot(el.rotation[a]) * t0; // unit tangent; outward normal of a: (t.y, −t.x)
                let n = Vec2::new(t.y, -t.x);
                let traction = s * n;
                let tn = traction.dot(&n);
                let ts = traction.dot(&t);
                let compression = if bonds.friction_in_tension {
                    -tn
                } else {
                    (-tn).max(0.0)
                };
                if tn > bonds.tension_limit[k]
                    || ts.abs() > bonds.cohesion_limit[k] + bonds.friction * compression
                {
                    breaks.push(k as u32);
                }
            }
        }
        if let Some(limits) = split_limits {
            for (i, s) in sig.iter().enumerate() {
                if let Some((mode, d1, d2)) =
                    split_check(s, principal_values(s), el.size_factor[i], limits)
                {
                    splits.push(SplitRequest {
                        element: i as u32,
                        mode,
                        directions: (d1, d2),
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::bond::BondParams;
    use crate::math::vec2;
    use crate::mesh::structured_triangles;

    /// A 2 m × 1 m block of 20 × 10 union-jack cells (400 triangles) with its bonds.
    fn block() -> (Elements, Bonds) {
        let m = structured_triangles(Vec2::zeros(), 2.0, 1.0, 20, 10);
        let el = Elements::from_mesh(&m, 917.0, 1.0);
        let bonds = Bonds::from_edges(&m.shared_edges(), &el, &BondParams::default(), 3.5e9);
        (el, bonds)
    }

    /// Claim: in an intact convex block each neighbourhood is exactly the set of elements whose
    /// reference centroid lies within ℓ (brute force over all pairs), its own element first, and
    /// its size is `sqrt` of their total area (to 1e-12); a uniform stress field, rotated into
    /// each element's corotated frame with its own rotation, averages back to the field (the
    /// weights sum to 1) to 1e-12 relative.
    #[test]
    fn neighbourhoods_are_the_disc_and_a_uniform_field_averages_to_itself() {
        let (mut el, bonds) = block();
        let avg = Averaging::new(0.23, &el, &bonds);
        let l2 = 0.23 * 0.23;
        for i in 0..el.len() {
            let mut want: Vec<u32> = (0..el.len() as u32)
                .filter(|&j| {
                    (el.ref_centroid[j as usize] - el.ref_centroid[i]).norm_squared() <= l2
                })
                .collect();
            let got = avg.members(i);
            assert_eq!(got[0], i as u32);
            let mut got = got.to_vec();
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!(got, want, "element {i}");
            let area: Real = want.iter().map(|&j| el.area[j as usize]).sum();
            assert!((avg.sizes()[i] - area.sqrt()).abs() < 1e-12);
        }
        let field = Mat2::new(1.0e6, -0.3e6, -0.3e6, -2.5e6);
        for i in 0..el.len() {
            let a = 0.37 * i as Real;
            el.rotation[i] = vec2(a.cos(), a.sin());
            let r = rot(el.rotation[i]);
            el.stress[i] = r.transpose() * field * r;
        }
        let mut avg = avg;
        for s in avg.average(&el) {
            assert!((s - field).norm() < 1e-12 * field.norm(), "{s}");
        }
    }

    /// Claim: no neighbourhood reaches across a crack. With every bond that crosses x = 1 m
    /// broken, no element left of the line has a member right of it, and the other way round;
    /// the elements touching the crack keep fewer members than their mirror images away from it.
    #[test]
    fn a_crack_bounds_the_neighbourhoods() {
        let (el, mut bonds) = block();
        let side = |i: usize| el.ref_centroid[i].x < 1.0;
        for k in 0..bonds.len() {
            if side(bonds.a[k] as usize) != side(bonds.b[k] as usize) {
                bonds.state[k] = BondState::Broken;
            }
        }
        let avg = Averaging::new(0.23, &el, &bonds);
        let intact = Averaging::new(0.23, &el, &block().1);
        let mut fewer = 0;
        for i in 0..el.len() {
            assert!(avg.members(i).iter().all(|&j| side(j as usize) == side(i)));
            if avg.members(i).len() < intact.members(i).len() {
                fewer += 1;
            }
        }
        assert!(fewer > 0);
    }
}
