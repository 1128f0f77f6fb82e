//! The stable time step: a safety factor times the critical step `2/ω_max` of undamped
//! leapfrog, with `ω_max` from power iteration on the assembled system, reduced for local damping
//! and for elements that splits make smaller than any the estimate saw.

use super::System;
use super::forces::Pass;
use crate::contact::ContactMethod;
use crate::element::mask_fixed;
use crate::integrator::damping_step_factor;
use crate::math::{Mat2, Real, Vec2, ddot};

/// The fraction of its reference measure (`A / longest edge`) below which a deformed element is a
/// sliver that stops a run with distortion tracking as degenerate (the step would have to fall
/// by the same factor).
pub const SLIVER: Real = 0.01;

impl System {
    /// Forgets the time step, so it is estimated again (after stiffness changes).
    pub fn invalidate_time_step(&mut self) {
        self.dt = None;
        self.omega_max = None;
    }

    /// The time step in use, s: the fixed one if given, else `safety · 2/ω_max`, reduced by
    /// [`damping_step_factor`] for local damping.
    pub fn time_step(&mut self) -> Real {
        if let Some(dt) = self.dt {
            return dt;
        }
        self.step_size_measure = (0..self.elements.len())
            .map(|i| self.elements.step_measure(i))
            .fold(Real::INFINITY, Real::min);
        let dt = match self.integrator.time_step {
            Some(dt) => dt,
            None => {
                self.integrator.safety_factor
                    * self.critical_time_step()
                    * damping_step_factor(&self.integrator.damping)
            }
        };
        self.dt = Some(dt);
        dt
    }

    /// The critical step of undamped leapfrog, `2/ω_max`, s.
    ///
    /// * Bonded, `ω_max` is the larger of the assembly's ([`System::estimate_max_frequency`])
    ///   and the contact bound ([`System::contact_frequency`]): a contact replaces the bond of
    ///   the face it touches.
    /// * Conforming, contact springs add to the elements' stiffness on the free faces. `ω_max`
    ///   is the highest frequency of the elements with a spring on every free face, the diagonal
    ///   springs of [`System::contact_frequency`]'s bound (`k_a = Σ κ L / 2` at node a), found
    ///   by the same power iteration ([`System::estimate_max_frequency`] with those springs):
    ///   the springs' largest `k_a / m_a` sits at the surface nodes and the elements' at the
    ///   interior ones, so the pair is far below the sum `ω_e² + ω_c²` that bounds it. Faces
    ///   that fracture frees later add their springs through [`System::contact_step_check`].
    pub fn critical_time_step(&mut self) -> Real {
        let w = match self.omega_max {
            Some(w) => w,
            None => {
                let w = if self.nodes.is_some() {
                    let springs = self.contact_springs();
                    let w = self.frequency_with_springs(&springs);
                    self.springs_at_estimate = springs;
                    w
                } else {
                    self.estimate_max_frequency()
                };
                self.omega_max = Some(w);
                w
            }
        };
        let w = if self.nodes.is_some() {
            w
        } else {
            w.max(self.contact_frequency())
        };
        if w > 0.0 { 2.0 / w } else { Real::INFINITY }
    }

    /// An upper bound of the highest frequency the contact springs alone can give any element,
    /// rad/s (0 without contact): every face of element i carries contact springs of traction
    /// stiffness κ (Pa/m) against an equal element, so by Cauchy–Schwarz
    /// `ω_i² ≤ 2 κ P_i (1/m_i + r_i²/j_i)`, with P the perimeter, r the largest vertex arm and j
    /// the smaller eigenvalue of the element's second moment of mass. κ is the contact law's
    /// normal stiffness, `K_n/h` (half-edge) or `(K_n/4)·2/h_min` (potential, `h_min` the
    /// smallest centroid–edge distance), or its tangential one `K_s/h` if larger (the two act
    /// on orthogonal components); against the rigid indenter, `K/h` or `(K/2)/h_min` without
    /// the 2.
    ///
    /// The step takes the larger of this and the bonded assembly's frequency, not their sum: a
    /// contact replaces the bond of a face it touches, and while the contact is much softer than
    /// the bonds (the paper's K_n = 1e10 Pa against the default bond penalty of 1.75e11 Pa) the
    /// bound stays below the bonded one and the step is the bonded one.
    pub fn contact_frequency(&self) -> Real {
        let Some(contacts) = self.contacts.as_ref() else {
            return 0.0;
        };
        if let Some(nodes) = self.nodes.as_ref() {
            return largest_per_mass(&self.contact_springs(), &[], &nodes.mass).sqrt();
        }
        let params = &contacts.params;
        let indenter = self.indenter.as_ref().map_or(0.0, |i| i.stiffness);
        let el = &self.elements;
        let mut w2: Real = 0.0;
        for i in 0..el.len() {
            let (poly, xc) = (el.ref_polygon(i), el.ref_centroid[i]);
            let n = poly.len();
            let (mut perimeter, mut arm, mut h_min) = (0.0, 0.0 as Real, Real::INFINITY);
            for k in 0..n {
                let (a, b) = (poly[k], poly[(k + 1) % n]);
                let e = b - a;
                let len = e.norm();
                perimeter += len;
                arm = arm.max((a - xc).norm());
                h_min = h_min.min(((a - xc).x * e.y - (a - xc).y * e.x).abs() / len);
            }
            let j = &el.inertia[i];
            let j_min = 0.5 * (j.m11 + j.m22)
                - (0.25 * (j.m11 - j.m22).powi(2) + 0.25 * (j.m12 + j.m21).powi(2)).sqrt();
            if el.mass[i] <= 0.0 || j_min <= 0.0 {
                continue;
            }
            let kappa = face_stiffness(params, indenter, el.size[i], h_min);
            w2 = w2.max(kappa * perimeter * (1.0 / el.mass[i] + arm * arm / j_min));
        }
        w2.sqrt()
    }

    /// The diagonal contact springs of a conforming continuum, N/m per node (empty without
    /// contact or nodes), whose largest `k_a / m_a` is its contact bound, rad²/s²: contact acts
    /// on free faces only (an element edge no intact bond covers). A face of length L whose displacement is linear
    /// between its nodes' stores at most `½ κ ∫|u|² ds ≤ ½ κ (L/2)(|u_a|² + |u_b|²)`, with κ the
    /// traction stiffness of [`System::contact_frequency`] (`max(K_n, K_ind/2)/h` for the
    /// potential, h the distance from the element's centroid to that face; `K_s`-based if
    /// larger). So the contact stiffness is bounded by a diagonal one, `k_a = Σ κ L / 2` over the
    /// free faces at node a, and `ω² ≤ max_a k_a / m_a` with the lumped nodal mass. Faces on a
    /// support (both nodes held: the base, a symmetry line) are left out: nothing lies beyond
    /// them.
    #[allow(clippy::needless_range_loop)] // parallel arrays indexed together
    pub(crate) fn contact_springs(&self) -> Vec<Real> {
        let (Some(nodes), Some(contacts)) = (self.nodes.as_ref(), self.contacts.as_ref()) else {
            return Vec::new();
        };
        let params = &contacts.params;
        let indenter = self.indenter.as_ref().map_or(0.0, |i| i.stiffness);
        let el = &self.elements;
        let bonds = &self.bonds;
        let mut covered = vec![[false; 3]; el.len()];
        for k in 0..bonds.len() {
            if bonds.state[k] == crate::bond::BondState::Intact {
                let [ia, ib] = bonds.edge_index[k];
                covered[bonds.a[k] as usize][usize::from(ia).min(2)] = true;
                covered[bonds.b[k] as usize][usize::from(ib).min(2)] = true;
            }
        }
        let mut k_node = vec![0.0; nodes.len()];
        for i in 0..el.len() {
            let (poly, xc) = (el.ref_polygon(i), el.ref_centroid[i]);
            let ids = nodes.of_element[i];
            for k in 0..3 {
                // A face on a support (both nodes held) lies on the base or a symmetry line:
                // nothing can touch it.
                let held = |n: u32| nodes.fixity[n as usize] != crate::element::FREE;
                if covered[i][k] || (held(ids[k]) && held(ids[(k + 1) % 3])) {
                    continue;
                }
                let (a, b) = (poly[k], poly[(k + 1) % 3]);
                let e = b - a;
                let len = e.norm();
                let h = ((a - xc).x * e.y - (a - xc).y * e.x).abs() / len;
                let kappa = face_stiffness(params, indenter, el.size[i], h);
                k_node[ids[k] as usize] += 0.5 * kappa * len;
                k_node[ids[(k + 1) % 3] as usize] += 0.5 * kappa * len;
            }
        }
        k_node
    }

    /// Shrinks the step of a conforming continuum if new free faces (cracks, split faces) raised
    /// the contact bound above what the step allows (it never grows). The springs added since
    /// the estimate, `Δk_a = k_a − k_a⁰ ≥ 0` (all of a node's springs for a node made since),
    /// raise `ω²` by at most `max_a Δk_a / m_a` (`λ_max(A + B) ≤ λ_max(A) + λ_max(B)`), so the
    /// critical frequency is taken as `√(ω_max² + max_a Δk_a / m_a)`.
    pub(crate) fn contact_step_check(&mut self) {
        let (Some(dt), Some(w)) = (self.dt, self.omega_max) else {
            return;
        };
        if self.integrator.time_step.is_some() {
            return;
        }
        let Some(nodes) = self.nodes.as_ref() else {
            return;
        };
        let added = largest_per_mass(
            &self.contact_springs(),
            &self.springs_at_estimate,
            &nodes.mass,
        );
        let w = (w * w + added).sqrt();
        if w > 0.0 {
            let allowed = self.integrator.safety_factor
                * (2.0 / w)
                * damping_step_factor(&self.integrator.damping);
            if allowed < dt {
                self.dt = Some(allowed);
            }
        }
    }

    /// Called for each element a split creates or changes: if it is smaller (by `A / longest
    /// edge`) than any element was when the step was estimated, the step shrinks in proportion
    /// (the critical step of the bonded assembly scales with the element size).
    pub(crate) fn note_new_element(&mut self, i: usize) {
        let m = self.elements.step_measure(i);
        if let Some(dt) = self.dt.as_mut()
            && self.integrator.time_step.is_none()
            && m < self.step_size_measure
            && self.step_size_measure > 0.0
        {
            *dt *= m / self.step_size_measure;
            self.step_size_measure = m;
        }
    }

    /// If the smallest element measure of the deformed placement (`A det F / longest deformed
    /// edge`) is below the one the step was estimated with, the step shrinks in proportion (it
    /// never grows). [`System::step`] calls it every energy interval when
    /// [`crate::integrator::IntegratorParams::track_distortion`] is set. Nothing happens with a
    /// fixed step or before the step is first estimated.
    ///
    /// Returns the element, if any, that has collapsed to a sliver: its deformed measure below
    /// [`SLIVER`] of its reference one. Following it would shrink the step without bound, so the
    /// step does not follow it and the caller stops the run as degenerate.
    pub fn track_distortion(&mut self) -> Option<u32> {
        if self.integrator.time_step.is_some() || self.step_size_measure <= 0.0 {
            return None;
        }
        let dt = self.dt.as_mut()?;
        let el = &self.elements;
        let (mut m, mut worst) = (Real::INFINITY, 0);
        for i in 0..el.len() {
            let d = el.deformed_step_measure(i);
            if d < m {
                (m, worst) = (d, i);
            }
        }
        if m < SLIVER * el.step_measure(worst) {
            return Some(worst as u32);
        }
        if m < self.step_size_measure {
            *dt *= m / self.step_size_measure;
            self.step_size_measure = m;
        }
        None
    }

    /// Highest natural frequency ω_max of the linearised assembly about its reference placement
    /// (elements, bonds and supports), rad/s, by power iteration on `M⁻¹K` with the Rayleigh
    /// quotient `vᵀKv / vᵀMv`. Converged to 1e-6 relative or 400 iterations. The quotient approaches
    /// ω_max² from below; the safety factor covers the rest.
    ///
    /// It probes a copy of the elements through the system's own force assembly
    /// (the stiffness pass: elements, bonds and supports); the state is restored afterwards.
    pub fn estimate_max_frequency(&mut self) -> Real {
        self.frequency_with_springs(&[])
    }

    /// [`System::estimate_max_frequency`] with the diagonal springs `springs` (N/m per node,
    /// each acting on both components) added to a conforming continuum: the power iteration on
    /// `K + diag(springs)`, rad/s (none if empty; a bonded system takes none).
    fn frequency_with_springs(&mut self, springs: &[Real]) -> Real {
        if self.elements.is_empty() {
            return 0.0;
        }
        let probe = self.elements.clone();
        let saved = std::mem::replace(&mut self.elements, probe);
        let w = if self.nodes.is_some() {
            self.power_iteration_nodes(springs)
        } else {
            self.power_iteration()
        };
        self.elements = saved;
        w
    }

    /// The power iteration of [`System::estimate_max_frequency`] on the nodes of a conforming
    /// continuum: nodal displacement vectors, the lumped mass, the stiffness pass on the elements
    /// placed from them, its forces mapped onto the nodes, plus the diagonal `springs` (N/m per
    /// node; none if empty).
    #[allow(clippy::needless_range_loop)] // parallel arrays indexed together
    fn power_iteration_nodes(&mut self, springs: &[Real]) -> Real {
        let Some(mut nodes) = self.nodes.take() else {
            return 0.0;
        };
        let n = nodes.len();
        let saved_x = nodes.x.clone();
        let saved_v = std::mem::replace(&mut nodes.v, vec![Vec2::zeros(); n]);
        let mut u: Vec<Vec2> = (0..n)
            .map(|i| Vec2::new(start_hash(i, 0), start_hash(i, 1)))
            .collect();
        let h_min = self
            .elements
            .size
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        let (mut lambda_old, mut lambda) = (0.0, 0.0);
        for _ in 0..400 {
            for i in 0..n {
                crate::nodes::mask(nodes.fixity[i], &mut u[i]);
            }
            let norm2: Real = (0..n).map(|i| nodes.mass[i] * u[i].norm_squared()).sum();
            if norm2 <= 0.0 {
                break;
            }
            let inv = 1.0 / norm2.sqrt();
            let dmax = (0..n).map(|i| u[i].norm() * inv).fold(0.0, Real::max);
            let eps = 1e-7 * h_min / dmax;
            for i in 0..n {
                u[i] *= inv;
                nodes.x[i] = nodes.reference[i] + u[i] * eps;
            }
            nodes.gather(&mut self.elements);
            self.assemble(Pass::Stiffness);
            nodes.scatter(&self.elements);
            let mut rq = 0.0;
            for i in 0..n {
                let spring = springs.get(i).copied().unwrap_or(0.0);
                let f = nodes.force[i] - u[i] * (spring * eps);
                rq -= u[i].dot(&f) / eps;
                u[i] = if nodes.mass[i] > 0.0 {
                    -f / (nodes.mass[i] * eps)
                } else {
                    Vec2::zeros()
                };
            }
            lambda = rq;
            if (lambda - lambda_old).abs() <= 1e-6 * lambda.abs() {
                break;
            }
            lambda_old = lambda;
        }
        nodes.x = saved_x;
        nodes.v = saved_v;
        self.nodes = Some(nodes);
        lambda.max(0.0).sqrt()
    }

    /// The power iteration of [`System::estimate_max_frequency`] on `self.elements` (a probe).
    fn power_iteration(&mut self) -> Real {
        let n = self.elements.len();
        let hash = start_hash;
        let mut vc: Vec<Vec2> = (0..n).map(|i| Vec2::new(hash(i, 0), hash(i, 1))).collect();
        let mut vf: Vec<Mat2> = (0..n)
            .map(|i| {
                Mat2::new(hash(i, 2), hash(i, 3), hash(i, 4), hash(i, 5)) / self.elements.size[i]
            })
            .collect();
        let h_min = self
            .elements
            .size
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        let mut lambda_old = 0.0;
        let mut lambda = 0.0;
        for _ in 0..400 {
            let el = &mut self.elements;
            for i in 0..n {
                mask_fixed(el.fixity[i], &mut vc[i], &mut vf[i]);
            }
            let norm2: Real = (0..n)
                .map(|i| el.mass[i] * vc[i].norm_squared() + ddot(&vf[i], &(vf[i] * el.inertia[i])))
                .sum();
            if norm2 <= 0.0 {
                return 0.0;
            }
            let inv = 1.0 / norm2.sqrt();
            let dmax = (0..n)
                .map(|i| (vc[i].norm() + vf[i].norm() * el.size[i]) * inv)
                .fold(0.0, Real::max);
            let eps = 1e-7 * h_min / dmax;
            for i in 0..n {
                vc[i] *= inv;
                vf[i] *= inv;
                el.c[i] = el.ref_centroid[i] + vc[i] * eps;
                el.f[i] = Mat2::identity() + vf[i] * eps;
            }
            self.assemble(Pass::Stiffness);
            let el = &self.elements;
            let mut rq = 0.0;
            for i in 0..n {
                let (fc, g) = (el.force[i], el.gforce[i]);
                // K v = −f/ε
                rq -= (vc[i].dot(&fc) + ddot(&vf[i], &g)) / eps;
                vc[i] = -fc / (el.mass[i] * eps);
                vf[i] = -(g * el.inertia_inv[i]) / eps;
            }
            lambda = rq;
            if (lambda - lambda_old).abs() <= 1e-6 * lambda.abs() {
                break;
            }
            lambda_old = lambda;
        }
        lambda.max(0.0).sqrt()
    }
}

/// The largest `(k_a − k⁰_a)⁺ / m_a` over the nodes with mass, rad²/s²: `springs` against
/// `before` (a node `before` does not reach counts from 0).
fn largest_per_mass(springs: &[Real], before: &[Real], mass: &[Real]) -> Real {
    springs
        .iter()
        .zip(mass)
        .enumerate()
        .filter(|(_, (_, m))| **m > 0.0)
        .map(|(n, (k, m))| (k - before.get(n).copied().unwrap_or(0.0)).max(0.0) / m)
        .fold(0.0, Real::max)
}

/// Deterministic, sign-mixed start vector of the power iteration (excites the highest,
/// checkerboard-like modes): component `k` of unknown `i`, in [−½, ½).
fn start_hash(i: usize, k: usize) -> Real {
    let x = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (k as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    let x = (x ^ (x >> 31)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    ((x >> 11) as Real / (1u64 << 53) as Real) - 0.5
}

/// The traction stiffness κ (Pa/m) contact can put on a face of an element of size `size` whose
/// centroid lies `h` from the face (the smallest such distance for a whole-element bound), with
/// the rigid indenter's penalty `indenter`: `K_n/h` against an equal partner or `(K_ind/2)/h` for
/// the potential, `2 K_n/size` or `K_ind/size` for the half-edge law; the tangential springs act
/// across the normal ones, so the larger of that and `2 K_s/size` bounds the face's energy.
fn face_stiffness(
    params: &crate::contact::ContactParams,
    indenter: Real,
    size: Real,
    h: Real,
) -> Real {
    let shear = 2.0 * params.shear_stiffness / size;
    match params.method {
        ContactMethod::HalfEdge => {
            ((2.0 * params.normal_stiffness).max(indenter) / size).max(shear)
        }
        ContactMethod::Potential => (params.normal_stiffness.max(0.5 * indenter) / h).max(shear),
    }
}
