//! Narrow phase: vertex-to-edge contact between convex polygons, and vertices against the rigid
//! indenter; the force law of [`super::law`] applied to both bodies' generalised forces.
//!
//! A vertex `p` of element A is in contact with element B when it lies inside B's current polygon.
//! The contact face is the edge of B with the smallest penetration `d = −max_k (p − b_k)·n_k`
//! (`n_k` outward). The normal `n` is that edge's outward normal: the force on A is along `+n`.
//! Each vertex carries the tributary length `L = ½ Σ max(0, −n_e·n) |e|` over its two adjacent
//! edges `e` (outward normals `n_e`): the projection onto the contact face of the half-edges that
//! face it. A flat face pressed onto a flat face therefore carries its exact length. Every pair is
//! tested both ways (A's vertices in B and B's in A), each with half weight, so that face-to-face
//! contact is neither counted twice nor biased to one side.

use super::broad::BroadPhase;
use super::law::{ContactParams, PairState, point_force};
use crate::bond::{BondState, Bonds};
use crate::element::Elements;
use crate::geometry::Aabb;
use crate::math::{Real, Vec2, outer, perp};
use std::collections::HashMap;

/// The rigid, flat indenter of the half model: the box `[0, b] × [bottom, bottom + height]`, moving
/// down at a prescribed speed. Its left side is the symmetry line and takes no contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Indenter {
    /// Half-width b = B/2, m.
    pub half_width: Real,
    /// Height of the rigid box above its face, m.
    pub height: Real,
    /// Current y of the face, m.
    pub bottom: Real,
    /// Downward speed, m/s.
    pub velocity: Real,
    /// Normal penalty, Pa (traction ≈ K d / h with h the element size).
    pub stiffness: Real,
    /// Friction coefficient against the ice (0: smooth, as in the paper).
    pub friction: Real,
}

impl Indenter {
    /// Current box.
    pub fn aabb(&self) -> Aabb {
        Aabb {
            min: Vec2::new(0.0, self.bottom),
            max: Vec2::new(self.half_width, self.bottom + self.height),
        }
    }

    /// Current outline, counter-clockwise.
    pub fn outline(&self) -> Vec<Vec2> {
        let (b, y0, y1) = (self.half_width, self.bottom, self.bottom + self.height);
        vec![
            Vec2::new(0.0, y0),
            Vec2::new(b, y0),
            Vec2::new(b, y1),
            Vec2::new(0.0, y1),
        ]
    }
}

/// One applied contact force, kept for the energy ledger.
#[derive(Clone, Copy, Debug)]
struct Applied {
    element: u32,
    arm: Vec2,
    force: Vec2,
}

/// Contact state: broad phase, tangential history, pair states and this step's results.
#[derive(Clone, Debug)]
pub struct Contacts {
    /// Parameters.
    pub params: ContactParams,
    /// Broad phase.
    pub broad: BroadPhase,
    /// The rigid indenter, if the scene has one.
    pub indenter: Option<Indenter>,
    /// Force on the indenter from the layer at the last step, N/m (`y > 0`: the layer pushes the
    /// indenter up, as in compression).
    pub indenter_force: Vec2,
    /// Largest x of a contact point on the indenter face at the last step, m.
    pub contact_length: Real,
    /// Contact points at the last step (element–element, element–indenter).
    pub active_points: (usize, usize),
    /// Energy stored in the contact springs at the last step, J/m.
    pub stored_energy: Real,
    /// Bonded neighbours of each element: (other element, bond index).
    neighbours: Vec<Vec<(u32, u32)>>,
    shear: HashMap<(u32, u32, u32), Real>,
    pairs: HashMap<(u32, u32), PairState>,
    applied: Vec<Applied>,
}

impl Contacts {
    /// Contact for `elements` joined by `bonds`. `h_min` is the smallest element size (sets the skin).
    pub fn new(
        params: ContactParams,
        elements: &Elements,
        bonds: &Bonds,
        indenter: Option<Indenter>,
    ) -> Self {
        let h_min = elements
            .size
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        let mut c = Self {
            params,
            broad: BroadPhase::new(params.skin * h_min),
            indenter,
            indenter_force: Vec2::zeros(),
            contact_length: 0.0,
            active_points: (0, 0),
            stored_energy: 0.0,
            neighbours: Vec::new(),
            shear: HashMap::new(),
            pairs: HashMap::new(),
            applied: Vec::new(),
        };
        c.rebuild_neighbours(elements, bonds);
        c
    }

    /// Recomputes the bonded-neighbour lists (after bonds were added or elements split).
    pub fn rebuild_neighbours(&mut self, elements: &Elements, bonds: &Bonds) {
        self.neighbours = vec![Vec::new(); elements.len()];
        for k in 0..bonds.len() {
            let (a, b) = (bonds.a[k], bonds.b[k]);
            self.neighbours[a as usize].push((b, k as u32));
            self.neighbours[b as usize].push((a, k as u32));
        }
        self.broad.invalidate();
    }

    fn bonded(&self, bonds: &Bonds, i: u32, j: u32) -> bool {
        self.neighbours[i as usize]
            .iter()
            .any(|&(o, k)| o == j && bonds.state[k as usize] == BondState::Intact)
    }

    /// Pairs that must not interact: bonded, or corner neighbours inside intact ice (they share a
    /// reference vertex and an intact-bonded common neighbour).
    fn excluded(&self, el: &Elements, bonds: &Bonds, i: u32, j: u32) -> bool {
        if self.bonded(bonds, i, j) {
            return true;
        }
        let (pi, pj) = (el.ref_polygon(i as usize), el.ref_polygon(j as usize));
        let share_vertex = pi.iter().any(|a| pj.iter().any(|b| a == b));
        share_vertex
            && self.neighbours[i as usize].iter().any(|&(k, bik)| {
                bonds.state[bik as usize] == BondState::Intact && self.bonded(bonds, k, j)
            })
    }

    /// Detects contacts at the current placement and adds their forces to the elements. Returns the
    /// stored contact energy, J/m. `dt` is the step (for tangential slip increments).
    pub fn accumulate_forces(&mut self, el: &mut Elements, bonds: &Bonds, dt: Real) -> Real {
        let indenter_bottom = self.indenter.map(|i| i.bottom);
        if self.broad.needs_rebuild(el, indenter_bottom) {
            let ind = self.indenter.map(|i| i.aabb());
            let mut broad = std::mem::take(&mut self.broad);
            broad.rebuild(el, |i, j| self.excluded(el, bonds, i, j), ind);
            self.broad = broad;
        }
        self.applied.clear();
        let mut new_shear = HashMap::with_capacity(self.shear.len());
        let mut energy = 0.0;
        let mut touching: Vec<(u32, u32)> = Vec::new();
        let mut points_ee = 0;
        for idx in 0..self.broad.pairs.len() {
            let (i, j) = self.broad.pairs[idx];
            let state = *self.pairs.get(&(i, j)).unwrap_or(&PairState::InTouch);
            let (c, mu) = self.params.strength(state);
            let mut any = false;
            for (a, b) in [(i, j), (j, i)] {
                let (n, e) = self.element_pair(el, a, b, c, mu, dt, &mut new_shear);
                any |= n > 0;
                points_ee += n;
                energy += e;
            }
            if any {
                touching.push((i, j));
            }
        }
        // Pair history: new pairs start in touch; a pair with no contact point has separated.
        for p in &touching {
            self.pairs.entry(*p).or_insert(PairState::InTouch);
        }
        touching.sort_unstable();
        for (p, s) in self.pairs.iter_mut() {
            if touching.binary_search(p).is_err() {
                *s = PairState::Separated;
            }
        }
        let (points_ind, e_ind) = self.indenter_contacts(el);
        energy += e_ind;
        self.shear = new_shear;
        self.active_points = (points_ee, points_ind);
        self.stored_energy = energy;
        energy
    }

    /// Vertices of `a` inside `b`. Returns (contact points, stored energy).
    #[allow(clippy::too_many_arguments)]
    fn element_pair(
        &mut self,
        el: &mut Elements,
        a: u32,
        b: u32,
        cohesion: Real,
        mu: Real,
        dt: Real,
        new_shear: &mut HashMap<(u32, u32, u32), Real>,
    ) -> (usize, Real) {
        let (ai, bi) = (a as usize, b as usize);
        let pa = el.current_polygon(ai);
        let pb = el.current_polygon(bi);
        let nb = pb.len();
        let normals: Vec<Vec2> = (0..nb)
            .map(|k| {
                let e = pb[(k + 1) % nb] - pb[k];
                -perp(&e) / e.norm()
            })
            .collect();
        let h = 0.5 * (el.size[ai] + el.size[bi]);
        let (kn_face, ks_face) = (
            self.params.normal_stiffness / h,
            self.params.shear_stiffness / h,
        );
        let mut count = 0;
        let mut energy = 0.0;
        for (v, p) in pa.iter().enumerate() {
            let mut best = (Real::NEG_INFINITY, 0usize);
            for k in 0..nb {
                let s = (p - pb[k]).dot(&normals[k]);
                if s > best.0 {
                    best = (s, k);
                }
            }
            let depth = -best.0;
            if depth <= 0.0 {
                continue;
            }
            let n = normals[best.1];
            let trib = tributary(&pa, v, &n);
            if trib <= 0.0 {
                continue;
            }
            let w = 0.5 * trib;
            let t = perp(&n);
            // Material points: A's vertex, and the point of B under it.
            let arm_a = el.ref_polygon(ai)[v] - el.ref_centroid[ai];
            let arm_b = el.f[bi]
                .try_inverse()
                .unwrap_or_else(crate::math::Mat2::identity)
                * (p - el.c[bi]);
            let rel = el.velocity_at_arm(ai, &arm_a) - el.velocity_at_arm(bi, &arm_b);
            let key = (a, b, v as u32);
            let old = self.shear.get(&key).copied().unwrap_or(0.0);
            let (kn, ks) = (kn_face * w, ks_face * w);
            let (fn_, fs) = point_force(kn, ks, depth, old, rel.dot(&t) * dt, cohesion * w, mu);
            new_shear.insert(key, fs);
            energy += 0.5 * fn_ * depth + if ks > 0.0 { 0.5 * fs * fs / ks } else { 0.0 };
            let f = n * fn_ + t * fs;
            self.apply(el, a, arm_a, f);
            self.apply(el, b, arm_b, -f);
            count += 1;
        }
        (count, energy)
    }

    fn apply(&mut self, el: &mut Elements, element: u32, arm: Vec2, force: Vec2) {
        let i = element as usize;
        el.force[i] += force;
        el.gforce[i] += outer(&force, &arm);
        self.applied.push(Applied {
            element,
            arm,
            force,
        });
    }

    /// Vertices of the candidate elements inside the indenter box. Returns (points, energy).
    fn indenter_contacts(&mut self, el: &mut Elements) -> (usize, Real) {
        self.indenter_force = Vec2::zeros();
        self.contact_length = 0.0;
        let Some(ind) = self.indenter else {
            return (0, 0.0);
        };
        let (b, y0, y1) = (ind.half_width, ind.bottom, ind.bottom + ind.height);
        let mut count = 0;
        let mut energy = 0.0;
        let mut total = Vec2::zeros();
        let candidates = std::mem::take(&mut self.broad.near_indenter);
        for &e in &candidates {
            let i = e as usize;
            let poly = el.current_polygon(i);
            for (v, p) in poly.iter().enumerate() {
                let (d_bottom, d_side, d_top) = (p.y - y0, b - p.x, y1 - p.y);
                if d_bottom <= 0.0 || d_side < 0.0 || d_top <= 0.0 {
                    continue;
                }
                let (depth, n) = if d_bottom <= d_side && d_bottom <= d_top {
                    (d_bottom, Vec2::new(0.0, -1.0))
                } else if d_side <= d_top {
                    (d_side, Vec2::new(1.0, 0.0))
                } else {
                    (d_top, Vec2::new(0.0, 1.0))
                };
                let mut trib = tributary(&poly, v, &n);
                if n.y < 0.0 {
                    trib = tributary_under_face(&poly, v, &n, b);
                }
                if trib <= 0.0 {
                    continue;
                }
                let kn = ind.stiffness / el.size[i] * trib;
                let fn_ = kn * depth;
                energy += 0.5 * fn_ * depth;
                let f = n * fn_;
                let arm = el.ref_polygon(i)[v] - el.ref_centroid[i];
                self.apply(el, e, arm, f);
                total -= f;
                if n.y < 0.0 {
                    self.contact_length = self.contact_length.max(p.x.min(b));
                }
                count += 1;
            }
        }
        self.broad.near_indenter = candidates;
        self.indenter_force = total;
        (count, energy)
    }

    /// Power of the contact forces of the last evaluation at the elements' current velocities, W/m.
    pub fn power_on_elements(&self, el: &Elements) -> Real {
        self.applied
            .iter()
            .map(|a| a.force.dot(&el.velocity_at_arm(a.element as usize, &a.arm)))
            .sum()
    }

    /// State of the pair `(i, j)`, `i < j`, if it has ever touched.
    pub fn pair_state(&self, i: u32, j: u32) -> Option<PairState> {
        self.pairs.get(&(i.min(j), i.max(j))).copied()
    }
}

/// Tributary length of vertex `v` of polygon `p` against a face with normal `n` (outward of the
/// other body, so the facing edges of `p` have outward normals opposite to `n`).
fn tributary(p: &[Vec2], v: usize, n: &Vec2) -> Real {
    let m = p.len();
    let (prev, next) = (p[(v + m - 1) % m], p[(v + 1) % m]);
    let mut l = 0.0;
    for e in [p[v] - prev, next - p[v]] {
        // Outward normal times length of an edge of a CCW polygon: (e.y, −e.x).
        let nl = Vec2::new(e.y, -e.x);
        l += (-nl.dot(n)).max(0.0);
    }
    0.5 * l
}

/// As [`tributary`], with the half-edges clipped to `x ≤ b` (the extent of the indenter face).
fn tributary_under_face(p: &[Vec2], v: usize, n: &Vec2, b: Real) -> Real {
    let m = p.len();
    let pv = p[v];
    let mut l = 0.0;
    for other in [p[(v + m - 1) % m], p[(v + 1) % m]] {
        let e = if other == p[(v + 1) % m] {
            other - pv
        } else {
            pv - other
        };
        let nl = Vec2::new(e.y, -e.x);
        let facing = (-nl.dot(n)).max(0.0);
        if facing == 0.0 {
            continue;
        }
        // The half-edge from the vertex to the edge midpoint, clipped at x = b.
        let mid = 0.5 * (pv + other);
        let frac = if mid.x <= b {
            1.0
        } else if pv.x >= b {
            0.0
        } else {
            (b - pv.x) / (mid.x - pv.x)
        };
        l += facing * frac;
    }
    0.5 * l
}
