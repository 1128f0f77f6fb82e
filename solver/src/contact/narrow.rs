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

/// Current geometry of every element for one contact evaluation: vertices, faces (unit tangent,
/// outward unit normal, length) and bounding box. Built once per step, so a polygon that takes
/// part in several pairs is placed once, not once per pair and direction.
#[derive(Clone, Debug, Default)]
struct Shapes {
    start: Vec<u32>,
    points: Vec<Vec2>,
    faces: Vec<(Vec2, Vec2, Real)>,
    boxes: Vec<(Vec2, Vec2)>,
}

impl Shapes {
    fn build(&mut self, el: &Elements) {
        self.start.clear();
        self.points.clear();
        self.faces.clear();
        self.boxes.clear();
        for i in 0..el.len() {
            self.start.push(self.points.len() as u32);
            let first = self.points.len();
            self.points
                .extend(el.ref_polygon(i).iter().map(|x| el.place(i, x)));
            let p = &self.points[first..];
            self.faces.extend(faces_of(p));
            self.boxes.push(bounds(p));
        }
        self.start.push(self.points.len() as u32);
    }

    fn polygon(&self, i: usize) -> &[Vec2] {
        &self.points[self.start[i] as usize..self.start[i + 1] as usize]
    }

    fn faces(&self, i: usize) -> &[(Vec2, Vec2, Real)] {
        &self.faces[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

/// Faces of a CCW polygon: (unit tangent, outward unit normal, length).
fn faces_of(p: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2, Real)> + '_ {
    let n = p.len();
    (0..n).map(move |k| {
        let e = p[(k + 1) % n] - p[k];
        let len = e.norm();
        (e / len, -perp(&e) / len, len)
    })
}

/// Bounding box (lower-left, upper-right) of a point set.
fn bounds(p: &[Vec2]) -> (Vec2, Vec2) {
    p.iter()
        .fold((p[0], p[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)))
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
    shapes: Shapes,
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
            shapes: Shapes::default(),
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
        if !self.broad.pairs.is_empty() || !self.broad.near_indenter.is_empty() {
            let mut shapes = std::mem::take(&mut self.shapes);
            shapes.build(el);
            self.shapes = shapes;
        }
        // Detect: every half-edge of either element of a candidate pair against the other.
        let mut found: Vec<Candidate> = Vec::new();
        for idx in 0..self.broad.pairs.len() {
            let (i, j) = self.broad.pairs[idx];
            self.detect(el, i, j, &mut found);
            self.detect(el, j, i, &mut found);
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
    fn detect(&self, el: &Elements, a: u32, b: u32, out: &mut Vec<Candidate>) {
        let (ai, bi) = (a as usize, b as usize);
        let sh = &self.shapes;
        let reach = 0.5 * el.size[ai].min(el.size[bi]);
        let face = Body {
            points: sh.polygon(bi),
            faces: sh.faces(bi),
            bounds: sh.boxes[bi],
            free: self.free[bi],
        };
        let (pa, box_a) = (sh.polygon(ai), sh.boxes[ai]);
        half_edge_contacts(el, a, pa, box_a, self.free[ai], b, &face, reach, out);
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
        let indenter_faces: Vec<_> = faces_of(&outline).collect();
        // Faces: bottom, side, top; the left side is the symmetry line.
        let indenter = Body {
            points: &outline,
            faces: &indenter_faces,
            bounds: bounds(&outline),
            free: 0b0111,
        };
        let mut found = Vec::new();
        let candidates = std::mem::take(&mut self.broad.near_indenter);
        for &e in &candidates {
            let i = e as usize;
            let reach = 0.5 * el.size[i];
            // Faces: bottom, side, top; the left side is the symmetry line.
            let (pa, box_a) = (self.shapes.polygon(i), self.shapes.boxes[i]);
            half_edge_contacts(
                el,
                e,
                pa,
                box_a,
                self.free[i],
                INDENTER,
                &indenter,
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

/// The faces a half-edge may press on: a convex polygon (current placement, CCW), its faces
/// (unit tangent, outward unit normal, length), box and free-face mask.
struct Body<'a> {
    points: &'a [Vec2],
    faces: &'a [(Vec2, Vec2, Real)],
    bounds: (Vec2, Vec2),
    free: u64,
}

/// Half-edges of element `a` (current polygon `pa` with box `box_a`, free mask `free_a`)
/// pressing on the free faces of body `b`, penetrating at most `reach`.
#[allow(clippy::too_many_arguments)]
fn half_edge_contacts(
    el: &Elements,
    a: u32,
    pa: &[Vec2],
    box_a: (Vec2, Vec2),
    free_a: u64,
    b: u32,
    body: &Body,
    reach: Real,
    out: &mut Vec<Candidate>,
) {
    let ai = a as usize;
    let (xa, pr) = (el.ref_centroid[ai], el.ref_polygon(ai));
    let na = pr.len();
    let (pb, faces, free_b) = (body.points, body.faces, body.free);
    // Quick rejection: A's current box against B's, grown by the reach.
    let (lo, hi) = (
        body.bounds.0.add_scalar(-reach),
        body.bounds.1.add_scalar(reach),
    );
    if box_a.1.x < lo.x || box_a.0.x > hi.x || box_a.1.y < lo.y || box_a.0.y > hi.y {
        return;
    }
    for e in 0..na {
        if free_a & (1 << e) == 0 {
            continue;
        }
        let (r0, r1) = (pr[e], pr[(e + 1) % na]);
        let (p0, p1) = (pa[e], pa[(e + 1) % na]);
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
                // A contact point must lie within the reach behind the chosen face and not further
                // outside any other face of B than it is deep (a point at a face's end, over the
                // corner, is on the line of the next face). A half-edge nearly perpendicular to a
                // face projects onto it over a sliver while its end lies far behind the face line,
                // outside B: such a point is not a contact, and as the sliver widened its force
                // grew at a fixed "depth" and created energy. (That was one source of energy in
                // fragmenting runs; another remains, see `examples/diverge.rs`.)
                if depth <= 0.0
                    || depth > reach
                    || faces
                        .iter()
                        .enumerate()
                        .any(|(j, &(_, nj, _))| (q - pb[j]).dot(&nj) > depth)
                {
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
