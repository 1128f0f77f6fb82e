//! Narrow phase: half-edge-to-face contact between convex polygons, and against the rigid
//! indenter; the force law of [`super::law`] applied to both bodies' generalised forces.
//!
//! Only free faces take part: an edge covered by an intact bond is inside a body, not a surface.
//!
//! Every free edge of element A is split at its midpoint into two halves. A half presses on a free
//! face of B that it faces (outward normals opposed) and overlaps when projected onto the face line.
//! The overlap is an interval of the half (its length projected onto the face is the tributary
//! length `L`); its two ends are contact points with `L/2` each (trapezoidal rule), the
//! penetration measured at each. Of the faces of B that qualify, the one with the largest overlap
//! is used (then the least penetrated at the overlap centre). So a flat face pressed onto a flat
//! face is integrated exactly (a linear gap); a half sliding off the end of a face loses its share
//! continuously;
//! and a corner at zero depth on a grazing face, which its halves barely overlap, is not mistaken
//! for the contact. (Vertex-to-edge contact with vertex tributaries was tried first: at corners and
//! element junctions its forces jump, and an undamped impact then gained 50% energy.) Every pair is
//! tested both ways with half weight, so face-to-face contact is neither counted twice nor
//! one-sided. The force on B acts at the material point of B under `q`.

use super::broad::BroadPhase;
use super::law::{ContactParams, PairState, point_force};
use crate::bond::{BondState, Bonds};
use crate::element::Elements;
use crate::geometry::Aabb;
use crate::math::{Real, Vec2, outer, perp};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A fast, deterministic hasher for small integer keys (the Fx multiply-rotate hash). Contact
/// history is looked up for every contact point every step; SipHash cost more than the geometry.
#[derive(Clone, Copy, Debug, Default)]
pub struct FxHasher(u64);

impl Hasher for FxHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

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
    /// Normal penalty, Pa (traction ≈ K d / h with h the element size). The indenter is smooth
    /// (frictionless), as in the paper.
    pub stiffness: Real,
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

/// A half-edge of element `a` pressing on a face of body `b`.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    a: u32,
    /// Edge index in a's polygon times 2, plus 0/1 for the half at the edge's start/end.
    half: u32,
    b: u32,
    depth: Real,
    normal: Vec2,
    /// Overlap length projected onto the face, m.
    len: Real,
    /// Contact point, current placement.
    point: Vec2,
    /// Lever arm of the contact point in a's reference placement.
    arm_a: Vec2,
}

/// The rigid indenter as a body id in candidates.
const INDENTER: u32 = u32::MAX;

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
    /// Points on the indenter face at the last step: (x of the contact point m, normal force N/m,
    /// tributary length m). Pressure at a point is force / length.
    pub indenter_points: Vec<(Real, Real, Real)>,
    /// Energy stored in the contact springs at the last step, J/m.
    pub stored_energy: Real,
    /// Bonded neighbours of each element: (other element, bond index).
    neighbours: Vec<Vec<(u32, u32)>>,
    /// Free-edge mask of each element (bit k: edge k is not covered by an intact bond).
    free: Vec<u64>,
    shear: FxMap<(u32, u32, u32), Real>,
    pairs: FxMap<(u32, u32), PairState>,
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
            indenter_points: Vec::new(),
            stored_energy: 0.0,
            neighbours: Vec::new(),
            free: Vec::new(),
            shear: FxMap::default(),
            pairs: FxMap::default(),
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

    /// Bonds `broken` just broke: their faces become free and their pairs become candidates,
    /// without a full broad-phase rebuild (the pairs are neighbours, so their boxes overlap).
    pub fn bonds_broken(&mut self, broken: &[u32], bonds: &Bonds) {
        if self.free.is_empty() {
            return;
        }
        for &k in broken {
            let k = k as usize;
            let (a, b) = (bonds.a[k], bonds.b[k]);
            let [ea, eb] = bonds.edge_index[k];
            self.free[a as usize] |= 1u64 << ea;
            self.free[b as usize] |= 1u64 << eb;
            let pair = (a.min(b), a.max(b));
            if let Err(at) = self.broad.pairs.binary_search(&pair) {
                self.broad.pairs.insert(at, pair);
            }
        }
    }

    fn bonded(&self, bonds: &Bonds, i: u32, j: u32) -> bool {
        self.neighbours[i as usize]
            .iter()
            .any(|&(o, k)| o == j && bonds.state[k as usize] == BondState::Intact)
    }

    /// Pairs that must not interact: bonded ones, and pairs of which one has no free edge.
    fn excluded(&self, bonds: &Bonds, i: u32, j: u32) -> bool {
        self.free[i as usize] == 0 || self.free[j as usize] == 0 || self.bonded(bonds, i, j)
    }

    fn update_free_edges(&mut self, el: &Elements, bonds: &Bonds) {
        self.free = (0..el.len())
            .map(|i| {
                let m = el.ref_polygon(i).len();
                if m >= 64 { u64::MAX } else { (1u64 << m) - 1 }
            })
            .collect();
        for k in 0..bonds.len() {
            if bonds.state[k] == BondState::Intact {
                let [ea, eb] = bonds.edge_index[k];
                self.free[bonds.a[k] as usize] &= !(1u64 << ea);
                self.free[bonds.b[k] as usize] &= !(1u64 << eb);
            }
        }
    }

    /// Detects contacts at the current placement and adds their forces to the elements. Returns the
    /// stored contact energy, J/m. `dt` is the step (for tangential slip increments).
    pub fn accumulate_forces(&mut self, el: &mut Elements, bonds: &Bonds, dt: Real) -> Real {
        let indenter_bottom = self.indenter.map(|i| i.bottom);
        if self.broad.needs_rebuild(el, indenter_bottom) {
            self.update_free_edges(el, bonds);
            let ind = self.indenter.map(|i| i.aabb());
            let mut broad = std::mem::take(&mut self.broad);
            broad.rebuild(el, |i, j| self.excluded(bonds, i, j), ind);
            self.broad = broad;
        }
        self.applied.clear();
        // Detect: every vertex of either element of a candidate pair inside the other.
        let mut found: Vec<Candidate> = Vec::new();
        let mut scratch = Vec::with_capacity(16);
        for idx in 0..self.broad.pairs.len() {
            let (i, j) = self.broad.pairs[idx];
            self.detect(el, i, j, &mut scratch, &mut found);
            self.detect(el, j, i, &mut scratch, &mut found);
        }
        // A vertex over the junction of two faces of different elements touches both, each with the
        // part of its tributary length that lies over it, so the split is continuous.
        let mut new_shear = FxMap::with_capacity_and_hasher(found.len(), Default::default());
        let mut energy = 0.0;
        let mut touching: Vec<(u32, u32)> = Vec::with_capacity(found.len());
        for c in &found {
            let pair = (c.a.min(c.b), c.a.max(c.b));
            let state = self.pairs.get(&pair).copied().unwrap_or(PairState::InTouch);
            let (cohesion, mu) = self.params.strength(state);
            energy += self.apply_contact(el, c, cohesion, mu, dt, &mut new_shear);
            touching.push(pair);
        }
        let points_ee = found.len();
        // Pair history: new pairs start in touch; a pair with no contact point has separated.
        touching.sort_unstable();
        touching.dedup();
        for p in &touching {
            self.pairs.entry(*p).or_insert(PairState::InTouch);
        }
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

    /// Half-edges of `a` pressing on faces of `b`.
    fn detect(
        &self,
        el: &Elements,
        a: u32,
        b: u32,
        scratch: &mut Vec<Vec2>,
        out: &mut Vec<Candidate>,
    ) {
        let (ai, bi) = (a as usize, b as usize);
        let pb = current_polygon_into(el, bi, scratch);
        let reach = 0.5 * el.size[ai].min(el.size[bi]);
        half_edge_contacts(el, a, self.free[ai], b, pb, self.free[bi], reach, out);
    }

    /// Applies the force of one element–element contact; returns its stored energy.
    fn apply_contact(
        &mut self,
        el: &mut Elements,
        c: &Candidate,
        cohesion: Real,
        mu: Real,
        dt: Real,
        new_shear: &mut FxMap<(u32, u32, u32), Real>,
    ) -> Real {
        let (ai, bi) = (c.a as usize, c.b as usize);
        let h = 0.5 * (el.size[ai] + el.size[bi]);
        // Half weight: every pair is tested both ways.
        let w = 0.5 * c.len;
        let (kn, ks) = (
            self.params.normal_stiffness / h * w,
            self.params.shear_stiffness / h * w,
        );
        let (n, t) = (c.normal, perp(&c.normal));
        // Material points: A's contact point, and the point of B under it.
        let arm_a = c.arm_a;
        let arm_b = el.f[bi]
            .try_inverse()
            .unwrap_or_else(crate::math::Mat2::identity)
            * (c.point - el.c[bi]);
        let rel = el.velocity_at_arm(ai, &arm_a) - el.velocity_at_arm(bi, &arm_b);
        let key = (c.a, c.half, c.b);
        let old = self.shear.get(&key).copied().unwrap_or(0.0);
        let (fn_, fs) = point_force(kn, ks, c.depth, old, rel.dot(&t) * dt, cohesion * w, mu);
        new_shear.insert(key, fs);
        let f = n * fn_ + t * fs;
        self.apply(el, c.a, arm_a, f);
        self.apply(el, c.b, arm_b, -f);
        0.5 * fn_ * c.depth + if ks > 0.0 { 0.5 * fs * fs / ks } else { 0.0 }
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
        let outline = ind.outline();
        let mut found = Vec::new();
        let candidates = std::mem::take(&mut self.broad.near_indenter);
        for &e in &candidates {
            let i = e as usize;
            let reach = 0.5 * el.size[i];
            // Faces: bottom, side, top; the left side is the symmetry line.
            half_edge_contacts(
                el,
                e,
                self.free[i],
                INDENTER,
                &outline,
                0b0111,
                reach,
                &mut found,
            );
        }
        let mut energy = 0.0;
        let mut total = Vec2::zeros();
        self.indenter_points.clear();
        for c in &found {
            let i = c.a as usize;
            let kn = ind.stiffness / el.size[i] * c.len;
            let fn_ = kn * c.depth;
            energy += 0.5 * fn_ * c.depth;
            let f = c.normal * fn_;
            self.apply(el, c.a, c.arm_a, f);
            total -= f;
            if c.normal.y < 0.0 {
                self.contact_length = self.contact_length.max(c.point.x.min(ind.half_width));
                self.indenter_points.push((c.point.x, fn_, c.len));
            }
        }
        let count = found.len();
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

/// Half-edges of element `a` (free mask `free_a`) pressing on the faces of the convex polygon
/// `pb` (current placement, CCW; free mask `free_b`) of body `b`, penetrating at most `reach`.
#[allow(clippy::too_many_arguments)]
fn half_edge_contacts(
    el: &Elements,
    a: u32,
    free_a: u64,
    b: u32,
    pb: &[Vec2],
    free_b: u64,
    reach: Real,
    out: &mut Vec<Candidate>,
) {
    let ai = a as usize;
    let (xa, pr) = (el.ref_centroid[ai], el.ref_polygon(ai));
    let na = pr.len();
    let nb = pb.len();
    // Quick rejection: A's current box against B's, grown by the reach.
    let (mut lo, mut hi) = (pb[0], pb[0]);
    for p in pb {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let (lo, hi) = (lo.add_scalar(-reach), hi.add_scalar(reach));
    let outside = pr.iter().all(|r| {
        let p = el.place(ai, r);
        p.x < lo.x
    }) || pr.iter().all(|r| el.place(ai, r).x > hi.x)
        || pr.iter().all(|r| el.place(ai, r).y < lo.y)
        || pr.iter().all(|r| el.place(ai, r).y > hi.y);
    if outside {
        return;
    }
    let mut faces_buf = [(Vec2::zeros(), Vec2::zeros(), 0.0); 16];
    let mut faces_vec = Vec::new();
    let faces: &mut [(Vec2, Vec2, Real)] = if nb <= 16 {
        &mut faces_buf[..nb]
    } else {
        faces_vec.resize(nb, (Vec2::zeros(), Vec2::zeros(), 0.0));
        &mut faces_vec
    };
    for (k, f) in faces.iter_mut().enumerate() {
        let e = pb[(k + 1) % nb] - pb[k];
        let len = e.norm();
        *f = (e / len, -perp(&e) / len, len);
    }
    for e in 0..na {
        if free_a & (1 << e) == 0 {
            continue;
        }
        let (r0, r1) = (pr[e], pr[(e + 1) % na]);
        let (p0, p1) = (el.place(ai, &r0), el.place(ai, &r1));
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
                if depth <= 0.0 {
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

/// The current polygon of element `i`, written into the reused buffer `buf`.
fn current_polygon_into<'a>(el: &Elements, i: usize, buf: &'a mut Vec<Vec2>) -> &'a [Vec2] {
    buf.clear();
    buf.extend(el.ref_polygon(i).iter().map(|x| el.place(i, x)));
    buf
}
