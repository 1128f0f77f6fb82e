//! The conforming mesh: nodes shared by the triangles around them, with lumped masses.
//!
//! In the conforming continuum ([`crate::scene::Continuum::Conforming`]) intact material is one
//! finite-element mesh of constant-strain triangles: no penalty joins intact elements, so the
//! stable step is set by the triangles' own waves. An affine triangle's six generalised
//! coordinates are a linear map of its three nodal positions. With the reference shape-function
//! gradients `∇N_a` (constant over the triangle):
//!
//! * `c = Σ_a x_a / 3` and `F = Σ_a x_a ⊗ ∇N_a`, and the same for `ċ`, `Ḟ` from the nodal
//!   velocities ([`Nodes::gather`]);
//! * by virtual work (`δW = f_c·δc + G:δF`), the generalised forces of an element (`f_c` on `c`,
//!   `G` on `F`) are the nodal forces `f_a = f_c / 3 + G ∇N_a` ([`Nodes::scatter`]).
//!
//! Both maps are exact, so every force the element stage, contact, loads and gravity compute on
//! `(c, F)` acts on the nodes without approximation, and the power `f_c·ċ + G:Ḟ` of an element
//! equals `Σ_a f_a·v_a`. Each node carries a third of the mass of every triangle around it (lumped
//! mass: the linear momentum of a triangle is the same as with its consistent mass, its rotational
//! inertia is not). Supports are nodal constraints ([`Fixity`]).
//!
//! Cracks are inserted by duplicating nodes ([`Nodes::separate`]): the triangles around a node
//! fall into groups joined through intact mesh lines (edges whose bond is intact); the group with
//! the lowest element keeps the node, each other group gets a copy with the same position and
//! velocity. A node where a single crack ends (a crack tip) keeps one group and is not duplicated,
//! so a crack opens only where it runs from one free face or crack to another. Copies share the
//! node's momentum in proportion to their masses, so a duplication conserves mass, momentum and
//! kinetic energy exactly.

use crate::bond::{BondState, Bonds};
use crate::element::{Elements, FIX_X, FIX_Y, FREE, Fixity, RUN};
use crate::integrator::{Damping, KickPowers, local_damp};
use crate::math::{Mat2, Real, Vec2, outer};
use crate::mesh::Mesh;
use crate::parallel::min_len;
use rayon::prelude::*;
use std::collections::HashMap;

/// A mesh element that is not a triangle: the conforming continuum needs triangles.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("element {element} has {vertices} vertices: the conforming continuum needs triangles")]
pub struct NotTriangles {
    /// The element.
    pub element: usize,
    /// Its vertex count.
    pub vertices: usize,
}

/// The nodes of a conforming triangle mesh, as a struct of arrays, and the element–node map.
#[derive(Clone, Debug, Default)]
pub struct Nodes {
    /// Reference position X of each node, m.
    pub reference: Vec<Vec2>,
    /// Current position x, m.
    pub x: Vec<Vec2>,
    /// Velocity v, m/s (at the half step in the leapfrog scheme).
    pub v: Vec<Vec2>,
    /// Lumped inertial mass: a third of each incident triangle's (scaled) mass, kg/m.
    pub mass: Vec<Real>,
    /// Constraint of each node (`FIX_X`: u_x held; `FIX_Y`: u_y held).
    pub fixity: Vec<Fixity>,
    /// Force of the current step, N/m.
    pub force: Vec<Vec2>,
    /// The three nodes of each element, in the order of its reference polygon's vertices.
    pub of_element: Vec<[u32; 3]>,
    /// Reference shape-function gradients `∇N_a` of each element, 1/m (same order).
    pub grad: Vec<[Vec2; 3]>,
    /// Elements around each node, ascending.
    pub incident: Vec<Vec<u32>>,
    /// The bond joining each bonded pair of elements, keyed `(lower, higher)` element index.
    pair_bond: HashMap<(u32, u32), u32>,
    /// Each node's terms of the last leapfrog's kinetic energy and damping powers.
    terms: Vec<KickPowers>,
    /// `slot_start[n]..slot_start[n + 1]` indexes node n's corners in `slots`: `3 e + a` for
    /// node a of element e, elements ascending ([`Nodes::incident`] flattened for the scatter).
    slot_start: Vec<u32>,
    /// See `slot_start`.
    slots: Vec<u32>,
    /// The incidence changed since `slots` was built.
    slots_stale: bool,
}

/// Reference shape-function gradients of the triangle `p` (counter-clockwise): `∇N_1`, `∇N_2` are
/// the rows of `[X_1 − X_0, X_2 − X_0]⁻¹` and `∇N_0 = −∇N_1 − ∇N_2`.
pub fn shape_gradients(p: &[Vec2]) -> [Vec2; 3] {
    let d = Mat2::new(
        p[1].x - p[0].x,
        p[2].x - p[0].x,
        p[1].y - p[0].y,
        p[2].y - p[0].y,
    );
    let inv = d.try_inverse().unwrap_or_else(Mat2::zeros);
    let g1 = Vec2::new(inv.m11, inv.m12);
    let g2 = Vec2::new(inv.m21, inv.m22);
    [-g1 - g2, g1, g2]
}

impl Nodes {
    /// The nodes of `mesh` (its vertices that some polygon uses, numbered in the order of first
    /// use) for `elements`, which must be `mesh`'s polygons in order (as
    /// [`Elements::from_mesh`] makes them), every one a triangle; `bonds` the bonds on the
    /// mesh's shared edges.
    pub fn from_mesh(
        mesh: &Mesh,
        elements: &Elements,
        bonds: &Bonds,
    ) -> Result<Self, NotTriangles> {
        let mut number: Vec<u32> = vec![u32::MAX; mesh.vertices.len()];
        let mut nodes = Self::default();
        for (e, poly) in mesh.polygons.iter().enumerate() {
            if poly.len() != 3 {
                return Err(NotTriangles {
                    element: e,
                    vertices: poly.len(),
                });
            }
            let mut ids = [0u32; 3];
            for (k, &v) in poly.iter().enumerate() {
                if number[v as usize] == u32::MAX {
                    number[v as usize] = nodes.reference.len() as u32;
                    let x = mesh.vertices[v as usize];
                    nodes.push_node(x, x, Vec2::zeros(), FREE);
                }
                ids[k] = number[v as usize];
            }
            nodes.of_element.push(ids);
            nodes.grad.push(shape_gradients(elements.ref_polygon(e)));
        }
        nodes.rebuild_incidence(elements);
        nodes.rebuild_pairs(bonds);
        Ok(nodes)
    }

    /// Appends a node; returns its index.
    pub(crate) fn push_node(&mut self, reference: Vec2, x: Vec2, v: Vec2, fixity: Fixity) -> u32 {
        self.reference.push(reference);
        self.x.push(x);
        self.v.push(v);
        self.mass.push(0.0);
        self.fixity.push(fixity);
        self.force.push(Vec2::zeros());
        self.incident.push(Vec::new());
        (self.reference.len() - 1) as u32
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// True if there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }

    /// Recomputes the incident elements and the lumped masses of every node from the
    /// element–node map and the elements' masses.
    pub(crate) fn rebuild_incidence(&mut self, elements: &Elements) {
        for list in &mut self.incident {
            list.clear();
        }
        self.mass.fill(0.0);
        for (e, ids) in self.of_element.iter().enumerate() {
            for &n in ids {
                self.incident[n as usize].push(e as u32);
                self.mass[n as usize] += elements.mass[e] / 3.0;
            }
        }
        self.slots_stale = true;
    }

    /// Flattens [`Nodes::incident`] into the scatter's corner lists.
    fn rebuild_slots(&mut self) {
        self.slot_start.clear();
        self.slots.clear();
        self.slot_start.push(0);
        for (n, around) in self.incident.iter().enumerate() {
            for &e in around {
                if let Some(a) = self.of_element[e as usize]
                    .iter()
                    .position(|&m| m as usize == n)
                {
                    self.slots.push(3 * e + a as u32);
                }
            }
            self.slot_start.push(self.slots.len() as u32);
        }
        self.slots_stale = false;
    }

    /// Recomputes the pair → bond map (after bonds were added or moved).
    pub(crate) fn rebuild_pairs(&mut self, bonds: &Bonds) {
        self.pair_bond.clear();
        for k in 0..bonds.len() {
            let (a, b) = (bonds.a[k], bonds.b[k]);
            self.pair_bond.insert((a.min(b), a.max(b)), k as u32);
        }
    }

    /// Places every element from its nodes: `c = Σ x_a / 3`, `F = Σ x_a ⊗ ∇N_a`, and the rates
    /// from the velocities (elements in parallel runs: each writes only its own).
    pub fn gather(&self, el: &mut Elements) {
        let n = self.of_element.len();
        let (x, v) = (&self.x, &self.v);
        el.c[..n]
            .par_chunks_mut(RUN)
            .zip(el.f[..n].par_chunks_mut(RUN))
            .zip(el.v[..n].par_chunks_mut(RUN))
            .zip(el.fdot[..n].par_chunks_mut(RUN))
            .zip(
                self.of_element
                    .par_chunks(RUN)
                    .zip(self.grad.par_chunks(RUN)),
            )
            .with_min_len(min_len())
            .for_each(|((((c, f), ve), fdot), (ids, grad))| {
                for k in 0..ids.len() {
                    let [a, b, d] = ids[k].map(|n| n as usize);
                    let g = &grad[k];
                    let (xa, xb, xc) = (x[a], x[b], x[d]);
                    let (va, vb, vc) = (v[a], v[b], v[d]);
                    c[k] = (xa + xb + xc) / 3.0;
                    f[k] = outer(&xa, &g[0]) + outer(&xb, &g[1]) + outer(&xc, &g[2]);
                    ve[k] = (va + vb + vc) / 3.0;
                    fdot[k] = outer(&va, &g[0]) + outer(&vb, &g[1]) + outer(&vc, &g[2]);
                }
            });
    }

    /// Maps the elements' generalised forces onto the nodes, `f_a = f_c / 3 + G ∇N_a`. Each node
    /// sums its elements' terms in ascending element order ([`Nodes::incident`]), so the sums are
    /// the same on any thread count (and the nodes are independent: they run in parallel).
    pub fn scatter(&mut self, el: &Elements) {
        if self.slots_stale || self.slot_start.len() != self.len() + 1 {
            self.rebuild_slots();
        }
        let (grad, start, slots) = (&self.grad, &self.slot_start, &self.slots);
        self.force
            .par_chunks_mut(RUN)
            .enumerate()
            .with_min_len(min_len())
            .for_each(|(chunk, force)| {
                for (k, f) in force.iter_mut().enumerate() {
                    let n = chunk * RUN + k;
                    let mut sum = Vec2::zeros();
                    for &s in &slots[start[n] as usize..start[n + 1] as usize] {
                        let (e, a) = ((s / 3) as usize, (s % 3) as usize);
                        sum += el.force[e] / 3.0 + el.gforce[e] * grad[e][a];
                    }
                    *f = sum;
                }
            });
    }

    /// One leapfrog step of every node under [`Nodes::force`]: kick
    /// `v_{n+½} = v_{n−½} + Δt f/m` (with the damping law), zero the held components, drift
    /// `x_{n+1} = x_n + Δt v_{n+½}`. Returns the product-form kinetic energy `½ m v_{n−½}·v_{n+½}`
    /// (when `kinetic`) and the damping powers, as [`crate::integrator::Leapfrog`] does for
    /// elements. Local damping acts on each nodal force component (as FLAC's does). The nodes
    /// run in parallel; their terms are summed afterwards in node order, so the sums are the same
    /// on any thread count.
    pub fn leapfrog(&mut self, dt: Real, damping: Damping, kinetic: bool) -> KickPowers {
        let nodes = self.len();
        self.terms.resize(nodes, KickPowers::default());
        let (mass, fixity, force) = (&self.mass, &self.fixity, &self.force);
        self.v
            .par_chunks_mut(RUN)
            .zip(self.x.par_chunks_mut(RUN))
            .zip(self.terms.par_chunks_mut(RUN))
            .enumerate()
            .with_min_len(min_len())
            .for_each(|(chunk, ((v, x), terms))| {
                for k in 0..v.len() {
                    let n = chunk * RUN + k;
                    let mut out = KickPowers::default();
                    let m = mass[n];
                    if m > 0.0 {
                        let (f, v0) = (force[n], v[k]);
                        let inv = dt / m;
                        let mut v1 = match damping {
                            Damping::None => v0 + f * inv,
                            Damping::MassProportional { alpha } => {
                                let (a, b) =
                                    (1.0 - 0.5 * alpha * dt, 1.0 / (1.0 + 0.5 * alpha * dt));
                                (v0 * a + f * inv) * b
                            }
                            Damping::Local { alpha } => {
                                let fd = Vec2::new(
                                    local_damp(f.x, v0.x, alpha),
                                    local_damp(f.y, v0.y, alpha),
                                );
                                v0 + fd * inv
                            }
                        };
                        mask(fixity[n], &mut v1);
                        if !matches!(damping, Damping::None) {
                            let d = (v1 - v0) * (m / dt) - f;
                            out.damp_before = v0.dot(&d);
                            out.damp_after = v1.dot(&d);
                        }
                        if kinetic {
                            out.kinetic = 0.5 * m * v0.dot(&v1);
                        }
                        v[k] = v1;
                        x[k] += v1 * dt;
                    }
                    terms[k] = out;
                }
            });
        let mut out = KickPowers::default();
        if !matches!(damping, Damping::None) {
            out.damp_before = self.terms.iter().fold(0.0, |s, t| s + t.damp_before);
            out.damp_after = self.terms.iter().fold(0.0, |s, t| s + t.damp_after);
        }
        if kinetic {
            out.kinetic = self.terms.iter().fold(0.0, |s, t| s + t.kinetic);
        }
        out
    }

    /// Kinetic energy `½ Σ m |v|²`, J/m.
    pub fn kinetic_energy(&self) -> Real {
        (0..self.len())
            .map(|n| 0.5 * self.mass[n] * self.v[n].norm_squared())
            .sum()
    }

    /// Linear momentum, kg·m/s per m.
    pub fn momentum(&self) -> Vec2 {
        (0..self.len()).map(|n| self.v[n] * self.mass[n]).sum()
    }

    /// Angular momentum about the origin, kg·m²/s per m.
    pub fn angular_momentum(&self) -> Real {
        (0..self.len())
            .map(|n| self.mass[n] * crate::math::cross(&self.x[n], &self.v[n]))
            .sum()
    }

    /// The reactions of the constraints at the last [`Nodes::scatter`]: the held components of
    /// the nodal forces, the force of the layer on its supports, `[nodes held in x and y, nodes
    /// held in one direction]`, N/m.
    pub fn reactions(&self) -> [Vec2; 2] {
        let mut r = [Vec2::zeros(); 2];
        for n in 0..self.len() {
            let fix = self.fixity[n];
            if fix == FREE {
                continue;
            }
            let mut f = self.force[n];
            if fix & FIX_X == 0 {
                f.x = 0.0;
            }
            if fix & FIX_Y == 0 {
                f.y = 0.0;
            }
            r[usize::from(fix != (FIX_X | FIX_Y))] += f;
        }
        r
    }

    /// The node of element `e` at reference point `p` (exact match), if any.
    pub fn node_at(&self, e: usize, p: &Vec2) -> Option<u32> {
        self.of_element[e]
            .iter()
            .copied()
            .find(|&n| self.reference[n as usize] == *p)
    }

    /// The nodes elements `a` and `b` share.
    pub fn shared(&self, a: usize, b: usize) -> impl Iterator<Item = u32> + '_ {
        let nb = self.of_element[b];
        self.of_element[a]
            .into_iter()
            .filter(move |n| nb.contains(n))
    }

    /// Duplicates node `n` where cracks have separated the elements around it: they are grouped
    /// by intact bonds between pairs that share an edge through `n`; the group holding the lowest
    /// element keeps `n`, each other group gets a copy (same reference position, position,
    /// velocity and constraint). Masses are recomputed for `n` and the copies. Returns how many
    /// copies were made.
    #[allow(clippy::needless_range_loop)] // parallel arrays indexed together
    pub fn separate(&mut self, n: u32, el: &Elements, bonds: &Bonds) -> usize {
        let around = self.incident[n as usize].clone();
        let m = around.len();
        if m < 2 {
            return 0;
        }
        let mut parent: Vec<u32> = (0..m as u32).collect();
        let root = |p: &mut [u32], x: usize| crate::fracture::topology::find(p, x as u32) as usize;
        for i in 0..m {
            for j in i + 1..m {
                let (a, b) = (around[i], around[j]);
                // Through n, a and b share an edge when they share a second node.
                if self.shared(a as usize, b as usize).count() < 2 {
                    continue;
                }
                let Some(&k) = self.pair_bond.get(&(a.min(b), a.max(b))) else {
                    continue;
                };
                if bonds.state[k as usize] != BondState::Intact {
                    continue;
                }
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj) as u32;
                }
            }
        }
        // `around` is ascending, so local index 0 (root 0) holds the lowest element.
        let mut copy_of_root: HashMap<usize, u32> = HashMap::new();
        let mut copies = 0;
        let (xr, x, v, fix) = (
            self.reference[n as usize],
            self.x[n as usize],
            self.v[n as usize],
            self.fixity[n as usize],
        );
        for i in 0..m {
            let r = root(&mut parent, i);
            if r == root(&mut parent, 0) {
                continue;
            }
            let id = *copy_of_root.entry(r).or_insert_with(|| {
                copies += 1;
                self.push_node(xr, x, v, fix)
            });
            let e = around[i] as usize;
            for slot in self.of_element[e].iter_mut() {
                if *slot == n {
                    *slot = id;
                }
            }
        }
        if copies == 0 {
            return 0;
        }
        self.slots_stale = true;
        // Incidence and masses of n and its copies.
        let mut touched: Vec<u32> = copy_of_root.values().copied().collect();
        touched.push(n);
        touched.sort_unstable();
        for &t in &touched {
            self.incident[t as usize].clear();
            self.mass[t as usize] = 0.0;
        }
        for &e in &around {
            for &node in &self.of_element[e as usize] {
                if touched.binary_search(&node).is_ok() {
                    self.incident[node as usize].push(e);
                    self.mass[node as usize] += el.mass[e as usize] / 3.0;
                }
            }
        }
        copies
    }
}

/// Zeroes the components of `v` that `fix` holds.
#[inline(always)]
pub fn mask(fix: Fixity, v: &mut Vec2) {
    if fix & FIX_X != 0 {
        v.x = 0.0;
    }
    if fix & FIX_Y != 0 {
        v.y = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    /// The shape gradients reproduce an affine field exactly: `Σ x_a ⊗ ∇N_a = B` for
    /// `x_a = a + B X_a` (1e-14), and sum to zero.
    #[test]
    fn shape_gradients_reproduce_affine_fields() {
        let p = [
            Vec2::new(0.1, 0.2),
            Vec2::new(1.3, 0.4),
            Vec2::new(0.5, 1.7),
        ];
        let g = shape_gradients(&p);
        let b = Mat2::new(1.1, 0.3, -0.2, 0.9);
        let a = Vec2::new(0.4, -0.7);
        let f: Mat2 = (0..3).map(|k| outer(&(a + b * p[k]), &g[k])).sum();
        assert!((f - b).norm() < 1e-14, "{f} vs {b}");
        assert!((g[0] + g[1] + g[2]).norm() < 1e-14);
    }
}
