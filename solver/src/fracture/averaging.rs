//! Failure checked on stress averaged over a fixed length (`failure.averaging_length`).
//!
//! The local checks read one point: a bond its penalty traction at a Gauss point, an element its
//! own stress. Next to the punch corner the stress is singular (`σ ∝ r^-½`), so what a point check
//! sees grows as the mesh is refined (∝ h^-½) and the onset of failure falls with it. Averaging
//! over a material length ℓ bounds what a check can see (`∝ ℓ^-½` once `h < ℓ`), the usual
//! nonlocal regularisation of a strength criterion:
//!
//! * the **neighbourhood** `N(i)` of element `i`: the material within ℓ of it that intact bonds
//!   join to it (a crack or a free face bounds it, so no average reaches across a broken bond; a
//!   fragment smaller than ℓ averages over itself), as patches (below);
//! * the **averaged stress** `σ̄ᵢ = Σ w_P σ_P / Σ w_P` over the patches P of `N(i)`, in the global
//!   frame (`σⱼ = Rⱼ σ̂ⱼ Rⱼᵀ` from each element's corotated stress, `σ_P` their area mean), with
//!   `w_P = A_P (1 − r²/ℓ²)²`, r the distance of the reference centroids;
//! * an element splits when `σ̄ᵢ` meets the centroid criteria, along their planes;
//! * a bond breaks when the traction `t = σ̄ n` of the mean `½(σ̄_a + σ̄_b)` of its elements on its
//!   current normal `n = R_a n₀` meets the mesh-line criterion;
//! * with `strength.measure = "neighbourhood"` the size the strength curve sees is
//!   `L = sqrt(Σ A_P)` over `N(i)`: a fixed volume in a resolved continuum (about `sqrt(π) ℓ`
//!   inside, `sqrt(π/2) ℓ` at a free face), the element itself where elements are larger than ℓ,
//!   and the whole piece for a fragment smaller than ℓ. Then neither the stress a check sees nor
//!   the strength it is compared with depends on the element size once `h < ℓ`.
//!
//! **Patches.** Averaging element by element costs the number of elements within ℓ per element
//! (over a thousand for the 0.01 m triangles under the 0.2 m punch at ℓ = 0.1 m: 13× the step).
//! So the average is taken over patches: the elements whose reference centroids fall in one
//! square bin of side ℓ/2 and that intact bonds join (a crack through a bin makes two patches).
//! A patch carries its area, its area-weighted reference centroid and, each check, its area-mean
//! stress; `N(i)` is the set of patches reachable from element i's own through patches joined by
//! intact bonds whose centroids lie within ℓ of element i's, and r is measured to the patch
//! centroid. About a dozen patches per element, whatever the mesh; where elements are larger than
//! a bin, each is its own patch and the average is over elements as above.
//!
//! Patches and neighbourhoods are rebuilt whenever the topology changes (a bond breaks or an
//! element splits).

use crate::bond::{BondState, Bonds};
use crate::element::{Elements, RUN, rot};
use crate::fracture::SplitRequest;
use crate::fracture::criteria::{SplitLimits, split_check};
use crate::fracture::topology::find;
use crate::material::principal_values;
use crate::math::{Mat2, Real, Vec2};
use crate::parallel::min_len;
use rayon::prelude::*;

/// Neighbourhoods of a fixed length and the stresses averaged over them.
#[derive(Clone, Debug, Default)]
pub struct Averaging {
    /// The averaging length ℓ, m.
    pub length: Real,
    /// The patch of each element.
    patch_of: Vec<u32>,
    /// Area of each patch, m².
    patch_area: Vec<Real>,
    /// Area-weighted reference centroid of each patch, m.
    patch_centroid: Vec<Vec2>,
    /// `patch_start[p]..patch_start[p + 1]` indexes patch p's elements (ascending) in
    /// `patch_elements`.
    patch_start: Vec<u32>,
    /// The elements of each patch.
    patch_elements: Vec<u32>,
    /// `start[i]..start[i + 1]` indexes element i's patches in `members` and `weights`.
    start: Vec<u32>,
    /// Patch indices (each element's own patch first).
    members: Vec<u32>,
    /// Normalised weights (sum 1 over each neighbourhood).
    weights: Vec<Real>,
    /// `sqrt(Σ A_P)` over each neighbourhood, m.
    size: Vec<Real>,
    /// Area-mean stress of each patch at the last check, global frame, Pa.
    patch_stress: Vec<Mat2>,
    /// Averaged stresses of the last average, global frame, Pa.
    averaged: Vec<Mat2>,
    /// `A R σ' Rᵀ` of each element at the last average, N (per unit thickness).
    weighted: Vec<Mat2>,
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

    /// Rebuilds the patches and every neighbourhood from the current elements and intact bonds.
    pub fn rebuild(&mut self, el: &Elements, bonds: &Bonds) {
        let n = el.len();
        let bin = 0.5 * self.length;
        let cell = |x: Vec2| ((x.x / bin).floor() as i64, (x.y / bin).floor() as i64);
        // Patches: elements of one bin joined by intact bonds.
        let mut parent: Vec<u32> = (0..n as u32).collect();
        for k in 0..bonds.len() {
            let (a, b) = (bonds.a[k], bonds.b[k]);
            if bonds.state[k] == BondState::Intact
                && cell(el.ref_centroid[a as usize]) == cell(el.ref_centroid[b as usize])
            {
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                if ra != rb {
                    parent[ra.max(rb) as usize] = ra.min(rb);
                }
            }
        }
        let mut id = vec![u32::MAX; n];
        self.patch_of.clear();
        self.patch_area.clear();
        self.patch_centroid.clear();
        for i in 0..n {
            let r = find(&mut parent, i as u32) as usize;
            if id[r] == u32::MAX {
                id[r] = self.patch_area.len() as u32;
                self.patch_area.push(0.0);
                self.patch_centroid.push(Vec2::zeros());
            }
            let p = id[r] as usize;
            self.patch_of.push(p as u32);
            self.patch_area[p] += el.area[i];
            self.patch_centroid[p] += el.ref_centroid[i] * el.area[i];
        }
        for (c, a) in self.patch_centroid.iter_mut().zip(&self.patch_area) {
            *c /= *a;
        }
        // The elements of each patch, ascending (a counting sort of `patch_of`).
        let np = self.patch_area.len();
        self.patch_start.clear();
        self.patch_start.resize(np + 1, 0);
        for &p in &self.patch_of {
            self.patch_start[p as usize + 1] += 1;
        }
        for p in 0..np {
            self.patch_start[p + 1] += self.patch_start[p];
        }
        let mut fill: Vec<u32> = self.patch_start[..np].to_vec();
        self.patch_elements.clear();
        self.patch_elements.resize(n, 0);
        for (i, &p) in self.patch_of.iter().enumerate() {
            self.patch_elements[fill[p as usize] as usize] = i as u32;
            fill[p as usize] += 1;
        }
        // Patch adjacency through intact bonds (CSR, sorted, no repeats).
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for k in 0..bonds.len() {
            if bonds.state[k] == BondState::Intact {
                let (p, q) = (
                    self.patch_of[bonds.a[k] as usize],
                    self.patch_of[bonds.b[k] as usize],
                );
                if p != q {
                    pairs.push((p, q));
                    pairs.push((q, p));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut adj_start = vec![0u32; np + 1];
        for &(p, _) in &pairs {
            adj_start[p as usize + 1] += 1;
        }
        for p in 0..np {
            adj_start[p + 1] += adj_start[p];
        }
        let adj: Vec<u32> = pairs.iter().map(|&(_, q)| q).collect();
        // Each element's neighbourhood: breadth-first over patches within ℓ of its centroid.
        let l2 = self.length * self.length;
        self.start.clear();
        self.members.clear();
        self.weights.clear();
        self.size.clear();
        self.start.push(0);
        let mut seen = vec![u32::MAX; np];
        for i in 0..n {
            let xi = el.ref_centroid[i];
            let first = self.members.len();
            let own = self.patch_of[i];
            seen[own as usize] = i as u32;
            self.members.push(own);
            let mut head = first;
            while head < self.members.len() {
                let p = self.members[head] as usize;
                head += 1;
                for &q in &adj[adj_start[p] as usize..adj_start[p + 1] as usize] {
                    let qu = q as usize;
                    if seen[qu] != i as u32 && (self.patch_centroid[qu] - xi).norm_squared() <= l2 {
                        seen[qu] = i as u32;
                        self.members.push(q);
                    }
                }
            }
            let (mut total, mut area) = (0.0, 0.0);
            for &p in &self.members[first..] {
                let p = p as usize;
                let r2 = (self.patch_centroid[p] - xi).norm_squared();
                let w = self.patch_area[p] * (1.0 - (r2 / l2).min(1.0)).powi(2);
                self.weights.push(w);
                total += w;
                area += self.patch_area[p];
            }
            if total > 0.0 {
                for w in &mut self.weights[first..] {
                    *w /= total;
                }
            } else {
                // Not reached: the own patch's centroid lies in the element's bin, within
                // 0.71 ℓ of its centroid. Kept so that a weight is never NaN.
                self.weights[first] = 1.0;
            }
            self.size.push(area.sqrt());
            self.start.push(self.members.len() as u32);
        }
        self.patch_stress.resize(np, Mat2::zeros());
        self.averaged.resize(n, Mat2::zeros());
    }

    /// `sqrt(Σ A_P)` over each element's neighbourhood, m (the `neighbourhood` size measure).
    pub fn sizes(&self) -> &[Real] {
        &self.size
    }

    /// The patches of element `i`'s neighbourhood (its own first).
    pub fn members(&self, i: usize) -> &[u32] {
        &self.members[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The patch of each element.
    pub fn patches(&self) -> &[u32] {
        &self.patch_of
    }

    /// The averaged stress of every element from the elements' current corotated stresses and
    /// rotations, global frame, Pa. Patches, then elements, in parallel: each patch sums its
    /// elements in ascending order and each element its patches in its neighbourhood's order,
    /// so the result does not depend on the thread count.
    pub fn average(&mut self, el: &Elements) -> &[Mat2] {
        self.weighted.resize(el.len(), Mat2::zeros());
        self.weighted
            .par_chunks_mut(RUN)
            .enumerate()
            .with_min_len(min_len())
            .for_each(|(chunk, weighted)| {
                for (k, w) in weighted.iter_mut().enumerate() {
                    let i = chunk * RUN + k;
                    *w = el.global_stress(i) * el.area[i];
                }
            });
        let (start, members, weighted) = (&self.patch_start, &self.patch_elements, &self.weighted);
        self.patch_stress
            .par_chunks_mut(RUN)
            .zip(self.patch_area.par_chunks(RUN))
            .enumerate()
            .with_min_len(min_len())
            .for_each(|(chunk, (stress, area))| {
                for (k, (s, a)) in stress.iter_mut().zip(area).enumerate() {
                    let p = chunk * RUN + k;
                    let mut sum = Mat2::zeros();
                    for &i in &members[start[p] as usize..start[p + 1] as usize] {
                        sum += weighted[i as usize];
                    }
                    *s = sum / *a;
                }
            });
        let (start, members, weights) = (&self.start, &self.members, &self.weights);
        let patch_stress = &self.patch_stress;
        self.averaged[..el.len()]
            .par_chunks_mut(RUN)
            .enumerate()
            .with_min_len(min_len())
            .for_each(|(chunk, averaged)| {
                for (k, out) in averaged.iter_mut().enumerate() {
                    let i = chunk * RUN + k;
                    let (s, e) = (start[i] as usize, start[i + 1] as usize);
                    let mut sum = Mat2::zeros();
                    for (p, w) in members[s..e].iter().zip(&weights[s..e]) {
                        sum += patch_stress[*p as usize] * *w;
                    }
                    *out = sum;
                }
            });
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
        let sig = &self.averaged[..el.len()];
        // Both checks in parallel runs of fixed size, each run's finds in index order, the runs
        // concatenated in order: the lists are the serial ones on any thread count.
        if bonds_on {
            let found: Vec<Vec<u32>> = (0..bonds.len().div_ceil(RUN))
                .into_par_iter()
                .with_min_len(min_len())
                .map(|chunk| {
                    let mut out = Vec::new();
                    for k in chunk * RUN..((chunk + 1) * RUN).min(bonds.len()) {
                        if bonds.state[k] != BondState::Intact {
                            continue;
                        }
                        let (a, b) = (bonds.a[k] as usize, bonds.b[k] as usize);
                        let s = (sig[a] + sig[b]) * 0.5;
                        let t0 = bonds.edge[k] / bonds.edge[k].norm();
                        // The unit tangent; the outward normal of a is (t.y, −t.x).
                        let t = rot(el.rotation[a]) * t0;
                        let n = Vec2::new(t.y, -t.x);
                        let traction = s * n;
                        if bonds.exceeds(k, traction.dot(&n), traction.dot(&t)) {
                            out.push(k as u32);
                        }
                    }
                    out
                })
                .collect();
            breaks.extend(found.into_iter().flatten());
        }
        if let Some(limits) = split_limits {
            let found: Vec<Vec<SplitRequest>> = sig
                .par_chunks(RUN)
                .enumerate()
                .with_min_len(min_len())
                .map(|(chunk, sig)| {
                    let mut out = Vec::new();
                    for (k, s) in sig.iter().enumerate() {
                        let i = chunk * RUN + k;
                        if let Some((mode, d1, d2)) =
                            split_check(s, principal_values(s), el.size_factor[i], limits)
                        {
                            out.push(SplitRequest {
                                element: i as u32,
                                mode,
                                directions: (d1, d2),
                            });
                        }
                    }
                    out
                })
                .collect();
            splits.extend(found.into_iter().flatten());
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

    /// Claim: in an intact convex block each neighbourhood holds its own patch first, only
    /// patches whose centroids lie within ℓ of the element's (exactly, brute force over all
    /// patches), and every element within ℓ − √2 ℓ/2 (a bin's diagonal less) lies in one of
    /// them; its size is `sqrt` of their total area (to 1e-12); every patch lies in one bin. A
    /// uniform stress field, rotated into each element's corotated frame with its own rotation,
    /// averages back to the field (the weights sum to 1) to 1e-12 relative.
    #[test]
    fn neighbourhoods_are_the_disc_and_a_uniform_field_averages_to_itself() {
        let (mut el, bonds) = block();
        let l = 0.23;
        let avg = Averaging::new(l, &el, &bonds);
        let np = avg.patches().iter().max().unwrap() + 1;
        let mut patch_centroid = vec![Vec2::zeros(); np as usize];
        let mut patch_area = vec![0.0; np as usize];
        for i in 0..el.len() {
            let p = avg.patches()[i] as usize;
            patch_centroid[p] += el.ref_centroid[i] * el.area[i];
            patch_area[p] += el.area[i];
        }
        for p in 0..np as usize {
            patch_centroid[p] /= patch_area[p];
        }
        let bin = |x: Vec2| ((x.x / (0.5 * l)).floor(), (x.y / (0.5 * l)).floor());
        for i in 0..el.len() {
            for j in 0..el.len() {
                if avg.patches()[i] == avg.patches()[j] {
                    assert_eq!(bin(el.ref_centroid[i]), bin(el.ref_centroid[j]));
                }
            }
        }
        let reach = l - 0.5 * l * 2f64.sqrt();
        for i in 0..el.len() {
            let xi = el.ref_centroid[i];
            let got = avg.members(i);
            assert_eq!(got[0], avg.patches()[i]);
            let mut want: Vec<u32> = (0..np)
                .filter(|&p| {
                    p == got[0] || (patch_centroid[p as usize] - xi).norm_squared() <= l * l
                })
                .collect();
            let mut sorted = got.to_vec();
            sorted.sort_unstable();
            want.sort_unstable();
            assert_eq!(sorted, want, "element {i}");
            for j in 0..el.len() {
                if (el.ref_centroid[j] - xi).norm() <= reach {
                    assert!(got.contains(&avg.patches()[j]), "element {j} near {i}");
                }
            }
            let area: Real = want.iter().map(|&p| patch_area[p as usize]).sum();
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
    /// broken, no element left of the line has an element right of it in its neighbourhood, and
    /// the other way round; the elements near the crack average over less area than intact.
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
            for j in 0..el.len() {
                if avg.members(i).contains(&avg.patches()[j]) {
                    assert_eq!(side(j), side(i), "{j} in the neighbourhood of {i}");
                }
            }
            if avg.sizes()[i] < intact.sizes()[i] {
                fewer += 1;
            }
        }
        assert!(fewer > 0);
    }
}
