//! Penalty contact between elements, and between elements and the rigid indenter.
//!
//! * [`broad`]: sort-and-sweep over bounding boxes grown by a Verlet skin. The candidate list is
//!   rebuilt only when some element (or the indenter) has moved more than half the skin since the
//!   last build, or when bonds have broken. Bonded pairs are excluded while their bond holds.
//! * Only elements with a free face (an edge not covered by an intact bond) take part, so
//!   elements inside intact ice, whose corners overlap by bond-sized amounts, never see contact.
//!   The half-edge law uses only the free faces themselves; the potential uses whole polygons.
//! * [`potential`] (the default, [`ContactMethod::Potential`]): the normal force of a pair is the
//!   exact gradient of an energy over the overlap of the two polygons, so it cannot create energy;
//!   two tangential springs at the ends of the contact carry friction and cohesion.
//! * [`birth`]: with the potential, a pair born overlapping by a break or a split starts at zero
//!   energy, and a split hands its parent's contact energy to the children.
//! * [`detect`] ([`ContactMethod::HalfEdge`], kept to compare with): half-edge-to-face detection
//!   between convex polygons, pure functions with their sign conventions.
//! * [`law`]: the force law — normal penalty, incremental tangential spring, Coulomb limit with
//!   cohesion — and its parameters.
//! * [`history`]: tangential springs and pair states from step to step.
//! * [`Contacts`] (here): the manager that runs them each step and applies the forces to both
//!   bodies' generalised forces.
//!
//! With half-edges, every pair is tested both ways with half weight, so face-to-face contact is
//! neither counted twice nor one-sided. The force on B acts at the material point of B under the
//! contact point.
//! (Vertex-to-edge contact with vertex tributaries was tried first: at corners and element
//! junctions its forces jump, and an undamped impact then gained 50% energy.)

pub mod birth;
pub mod broad;
pub mod detect;
pub mod history;
pub mod law;
pub mod potential;

pub use law::{ContactMethod, ContactParams, PairState};

use crate::bond::{BondState, Bonds};
use crate::element::Elements;
use crate::indenter::Indenter;
use crate::math::{Mat2, Real, Vec2, ddot, outer, perp};
use birth::{Births, shifted};
use broad::BroadPhase;
use detect::{Body, Candidate, INDENTER, Shapes, bounds, faces_of, half_edge_contacts};
use history::ContactHistory;
use law::point_force;
use potential::{Clipper, Pyramid};
use rayon::prelude::*;

/// (cohesion Pa, friction coefficient) of each pair state ([`ContactParams::strength`]).
#[derive(Clone, Copy, Debug)]
struct Strengths {
    in_touch: (Real, Real),
    separated: (Real, Real),
}

impl Strengths {
    #[inline]
    fn of(&self, state: PairState) -> (Real, Real) {
        match state {
            PairState::InTouch => self.in_touch,
            PairState::Separated => self.separated,
        }
    }
}

/// One applied contact force, kept for the energy ledger.
#[derive(Clone, Copy, Debug)]
struct Applied {
    element: u32,
    arm: Vec2,
    force: Vec2,
}

/// What the contact evaluation of one step found on the indenter.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IndenterContact {
    /// Force on the indenter from the layer, N/m (`y > 0`: the layer pushes the indenter up, as in
    /// compression).
    pub force: Vec2,
    /// Largest x of a contact point on the indenter face, m.
    pub contact_length: Real,
    /// Points on the indenter face: (x of the contact point m, normal force N/m, tributary length
    /// m). Pressure at a point is force / length.
    pub points: Vec<(Real, Real, Real)>,
}

/// One applied generalised contact force (force on the centroid, and conjugate to F), kept for
/// the energy ledger.
#[derive(Clone, Copy, Debug)]
struct AppliedGeneral {
    element: u32,
    force: Vec2,
    gforce: Mat2,
}

/// Reusable buffers of one evaluation (no allocation per step once warm).
#[derive(Clone, Debug, Default)]
struct Scratch {
    found: Vec<Candidate>,
    touching: Vec<(u32, u32)>,
    applied: Vec<Applied>,
    general: Vec<AppliedGeneral>,
    clipper: Clipper,
    /// Overlap integrals of the candidate pairs, in their order.
    integrals: Vec<Option<potential::PairIntegrals>>,
}

/// Contact state: broad phase, history, free faces and this step's results.
#[derive(Clone, Debug)]
pub struct Contacts {
    /// Parameters.
    pub params: ContactParams,
    /// Broad phase.
    pub(crate) broad: BroadPhase,
    /// What the last evaluation found on the indenter.
    pub(crate) indenter: IndenterContact,
    /// Contact points at the last step (element–element, element–indenter).
    pub(crate) active_points: (usize, usize),
    /// Energy stored in the contact springs at the last step, J/m.
    pub(crate) stored_energy: Real,
    /// Bonded neighbours of each element: (other element, bond index).
    neighbours: Vec<Vec<(u32, u32)>>,
    /// Free-edge mask of each element (bit k: edge k is not covered by an intact bond).
    free: Vec<u64>,
    history: ContactHistory,
    /// Energy offsets of element pairs and of elements against the indenter ([`birth`]).
    births: Births<(u32, u32)>,
    births_indenter: Births<u32>,
    /// Elements a break or a split changed since the last evaluation, sorted: their new pairs
    /// are born at zero energy.
    reborn: Vec<u32>,
    /// Pairs and indenter contacts of elements about to split, with their energies, J/m.
    split_pairs: Vec<((u32, u32), Real)>,
    split_indenter: Vec<(u32, Real)>,
    shapes: Shapes,
    scratch: Scratch,
    /// Time of the last evaluation (the sum of its steps), s: the pair history's clock.
    clock: Real,
}

impl Contacts {
    /// Contact for `elements` joined by `bonds`; the smallest element size sets the skin.
    pub fn new(params: ContactParams, elements: &Elements, bonds: &Bonds) -> Self {
        let h_min = elements
            .size
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        let mut c = Self {
            params,
            broad: BroadPhase::new(params.skin * h_min),
            indenter: IndenterContact::default(),
            active_points: (0, 0),
            stored_energy: 0.0,
            neighbours: Vec::new(),
            free: Vec::new(),
            history: ContactHistory::default(),
            births: Births::default(),
            births_indenter: Births::default(),
            reborn: Vec::new(),
            split_pairs: Vec::new(),
            split_indenter: Vec::new(),
            shapes: Shapes::default(),
            scratch: Scratch::default(),
            clock: 0.0,
        };
        c.rebuild_neighbours(elements, bonds);
        c
    }

    /// What the last evaluation found on the indenter.
    pub fn indenter(&self) -> &IndenterContact {
        &self.indenter
    }

    /// Contact points at the last step: (element–element, element–indenter).
    pub fn active_points(&self) -> (usize, usize) {
        self.active_points
    }

    /// Energy stored in the contact springs at the last step, J/m.
    pub fn stored_energy(&self) -> Real {
        self.stored_energy
    }

    /// Broad-phase rebuilds so far, and their wall time.
    pub fn broad_rebuilds(&self) -> (u64, std::time::Duration) {
        (self.broad.rebuilds, self.broad.rebuild_time)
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
            // An element that had no free edge had no candidate pairs but this one: the next
            // evaluation rebuilds them, so that its new pairs are born while it is reborn.
            if self.free[a as usize] == 0 || self.free[b as usize] == 0 {
                self.broad.invalidate();
            }
            self.free[a as usize] |= 1u64 << ea;
            self.free[b as usize] |= 1u64 << eb;
            let pair = (a.min(b), a.max(b));
            if let Err(at) = self.broad.pairs.binary_search(&pair) {
                self.broad.pairs.insert(at, pair);
            }
        }
    }

    /// Elements `changed` were just changed by a break or a split: the pairs of theirs that
    /// the next evaluation finds and that did not touch at the last one start at zero energy
    /// ([`birth`]).
    pub fn reborn(&mut self, changed: impl IntoIterator<Item = u32>) {
        if self.params.method != ContactMethod::Potential {
            return;
        }
        self.reborn.extend(changed);
        self.reborn.sort_unstable();
        self.reborn.dedup();
    }

    #[inline]
    fn is_reborn(&self, i: u32) -> bool {
        !self.reborn.is_empty() && self.reborn.binary_search(&i).is_ok()
    }

    /// The (cohesion, friction coefficient) of both pair states, computed once per evaluation.
    fn strengths(&self) -> Strengths {
        Strengths {
            in_touch: self.params.strength(PairState::InTouch),
            separated: self.params.strength(PairState::Separated),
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
        self.free.clear();
        self.free.extend((0..el.len()).map(|i| {
            let m = el.ref_polygon(i).len();
            if m >= 64 { u64::MAX } else { (1u64 << m) - 1 }
        }));
        for k in 0..bonds.len() {
            if bonds.state[k] == BondState::Intact {
                let [ea, eb] = bonds.edge_index[k];
                self.free[bonds.a[k] as usize] &= !(1u64 << ea);
                self.free[bonds.b[k] as usize] &= !(1u64 << eb);
            }
        }
    }

    /// Detects contacts at the current placement and adds their forces to the elements. Returns the
    /// stored contact energy, J/m. `dt` is the step (for tangential slip increments; 0 keeps the
    /// springs as they are).
    pub fn accumulate_forces(
        &mut self,
        el: &mut Elements,
        bonds: &Bonds,
        indenter: Option<&Indenter>,
        dt: Real,
    ) -> Real {
        self.clock += dt;
        if self.broad.needs_rebuild(el, indenter.map(|i| i.bottom)) {
            self.update_free_edges(el, bonds);
            let ind = indenter.map(|i| i.aabb());
            let mut broad = std::mem::take(&mut self.broad);
            broad.rebuild(el, |i, j| self.excluded(bonds, i, j), ind);
            self.broad = broad;
        }
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.applied.clear();
        scratch.general.clear();
        if !self.broad.pairs.is_empty() || !self.broad.near_indenter.is_empty() {
            self.shapes.build(el, &self.free);
        }
        if self.params.method == ContactMethod::Potential {
            let energy = self.potential_forces(el, indenter, dt, &mut scratch);
            self.scratch = scratch;
            self.stored_energy = energy;
            return energy;
        }
        // Detect: every half-edge of either element of a candidate pair against the other.
        scratch.found.clear();
        for &(i, j) in &self.broad.pairs {
            self.detect(el, i, j, &mut scratch.found);
            self.detect(el, j, i, &mut scratch.found);
        }
        let mut energy = 0.0;
        scratch.touching.clear();
        let strengths = self.strengths();
        for c in &scratch.found {
            let pair = (c.a.min(c.b), c.a.max(c.b));
            let (cohesion, mu) = strengths.of(self.history.pair(&pair));
            energy += self.apply_contact(el, c, cohesion, mu, dt, &mut scratch.applied);
            scratch.touching.push(pair);
        }
        let points_ee = scratch.found.len();
        // Pair history: new pairs start in touch; a pair with no contact point has separated.
        scratch.touching.sort_unstable();
        scratch.touching.dedup();
        self.history
            .end_step(&scratch.touching, self.clock, self.params.separation_time);
        let (points_ind, e_ind) = match indenter {
            Some(ind) => self.indenter_contacts(el, ind, &mut scratch),
            None => {
                self.indenter.force = Vec2::zeros();
                self.indenter.contact_length = 0.0;
                (0, 0.0)
            }
        };
        energy += e_ind;
        self.scratch = scratch;
        self.active_points = (points_ee, points_ind);
        self.stored_energy = energy;
        energy
    }

    /// The potential contact forces ([`potential`]) of every candidate pair and of the indenter;
    /// returns the stored energy, J/m.
    fn potential_forces(
        &mut self,
        el: &mut Elements,
        indenter: Option<&Indenter>,
        dt: Real,
        scratch: &mut Scratch,
    ) -> Real {
        let p = 0.25 * self.params.normal_stiffness;
        let strengths = self.strengths();
        let mut energy = 0.0;
        scratch.touching.clear();
        self.births.begin();
        // The overlap integrals of every candidate pair: pure functions of the placement, so
        // they are computed in parallel when there are many, and used in order below (the
        // results do not depend on the thread count).
        let (shapes, centroid) = (&self.shapes, &el.c);
        let integrate = |clipper: &mut Clipper, &(i, j): &(u32, u32)| {
            let (ai, bi) = (i as usize, j as usize);
            let a = Pyramid {
                points: shapes.polygon(ai),
                centroid: centroid[ai],
            };
            let b = Pyramid {
                points: shapes.polygon(bi),
                centroid: centroid[bi],
            };
            clipper.pair(&a, &b, false)
        };
        let pairs = &self.broad.pairs;
        if pairs.len() >= PARALLEL_PAIRS && crate::parallel::min_len() == 1 {
            pairs
                .par_iter()
                .with_min_len(PARALLEL_PAIRS / 4)
                .map(|p| CLIPPER.with(|c| integrate(&mut c.borrow_mut(), p)))
                .collect_into_vec(&mut scratch.integrals);
        } else {
            scratch.integrals.clear();
            let clipper = &mut scratch.clipper;
            scratch
                .integrals
                .extend(pairs.iter().map(|p| integrate(clipper, p)));
        }
        for (&(i, j), r) in self.broad.pairs.iter().zip(&scratch.integrals) {
            let (ai, bi) = (i as usize, j as usize);
            let Some(r) = r else {
                continue;
            };
            let pair = (i, j);
            scratch.touching.push(pair);
            // The energy above the pair's birth offset, and its force factor.
            let reborn = self.is_reborn(i) || self.is_reborn(j);
            let (stored, factor) = self.births.energy(pair, p * r.energy, reborn);
            if factor == 0.0 {
                continue;
            }
            let pf = p * factor;
            let inv_a = inverse(&el.f[ai]);
            let inv_b = inverse(&el.f[bi]);
            let mut f_a = -r.force_b * pf;
            let mut g_a = r.moment_a * inv_a.transpose() * pf;
            let mut g_b = r.moment_b * inv_b.transpose() * pf;
            energy += stored;
            // Tangential springs at the two ends of the contact (the overlap's diameter), each
            // with half its length, across the normal force's direction: two points, so that the
            // friction also resists a relative rotation of the faces, as the half-edge law's
            // trapezoidal points do.
            let fn_ = f_a.norm();
            let (prior_shear, prior_state) = self.births.prior();
            let state = prior_state.unwrap_or_else(|| self.history.pair(&pair));
            let (cohesion, mu) = strengths.of(state);
            let mut shear = [0.0; 2];
            let h = 0.5 * (el.size[ai] + el.size[bi]);
            let ks = self.params.shear_stiffness / h * (0.5 * r.length);
            if fn_ > 0.0 && ks > 0.0 {
                let t = perp(&(f_a / fn_));
                let limit = 0.5 * (cohesion * r.length + mu * fn_);
                // The ends ordered along the tangent, so each spring keeps its end.
                let mut ends = r.ends;
                if ends[0].dot(&t) > ends[1].dot(&t) {
                    ends.swap(0, 1);
                }
                for (k, q) in ends.into_iter().enumerate() {
                    let arm_a = inv_a * (q - el.c[ai]);
                    let arm_b = inv_b * (q - el.c[bi]);
                    let rel = el.velocity_at_arm(ai, &arm_a) - el.velocity_at_arm(bi, &arm_b);
                    let trial = prior_shear[k] - ks * rel.dot(&t) * dt;
                    let fs = trial.clamp(-limit, limit);
                    shear[k] = fs;
                    let ft = t * fs;
                    f_a += ft;
                    g_a += outer(&ft, &arm_a);
                    g_b -= outer(&ft, &arm_b);
                    energy += 0.5 * fs * fs / ks;
                }
            }
            self.births.record(shear, state);
            apply_general(el, &mut scratch.general, i, f_a, g_a);
            apply_general(el, &mut scratch.general, j, -f_a, g_b);
        }
        self.births.end();
        let points_ee = scratch.touching.len();
        scratch.touching.sort_unstable();
        scratch.touching.dedup();
        self.history
            .end_step(&scratch.touching, self.clock, self.params.separation_time);
        self.indenter.force = Vec2::zeros();
        self.indenter.contact_length = 0.0;
        self.indenter.points.clear();
        let mut points_ind = 0;
        if let Some(ind) = indenter {
            let outline = ind.corners();
            let rigid = Pyramid {
                points: &outline,
                centroid: Vec2::zeros(),
            };
            let p_ind = 0.5 * ind.stiffness;
            let mut total = Vec2::zeros();
            self.births_indenter.begin();
            for &e in &self.broad.near_indenter {
                let i = e as usize;
                let a = Pyramid {
                    points: self.shapes.polygon(i),
                    centroid: el.c[i],
                };
                let Some(r) = scratch.clipper.pair(&a, &rigid, true) else {
                    continue;
                };
                points_ind += 1;
                let reborn = self.is_reborn(e);
                let (stored, factor) = self.births_indenter.energy(e, p_ind * r.energy, reborn);
                if factor == 0.0 {
                    continue;
                }
                energy += stored;
                let pf = p_ind * factor;
                let f_a = -r.force_b * pf;
                let g_a = r.moment_a * inverse(&el.f[i]).transpose() * pf;
                apply_general(el, &mut scratch.general, e, f_a, g_a);
                total -= f_a;
                if f_a.y < 0.0 {
                    let reach = (r.centroid.x + 0.5 * r.length).min(ind.half_width);
                    self.indenter.contact_length = self.indenter.contact_length.max(reach);
                    self.indenter.points.push((r.centroid.x, -f_a.y, r.length));
                }
            }
            self.births_indenter.end();
            self.indenter.force = total;
        }
        self.reborn.clear();
        self.active_points = (points_ee, points_ind);
        energy
    }

    /// Forgets what [`Contacts::before_splits`] measured, when no split went ahead.
    pub fn cancel_splits(&mut self) {
        self.split_pairs.clear();
        self.split_indenter.clear();
    }

    /// Elements `parents` are about to split: the energy of every pair of theirs that touched at
    /// the last evaluation is measured at the current placement, for [`Contacts::after_splits`]
    /// to hand to the children ([`birth`]). (The tangential springs of the child that keeps the
    /// parent's index keep their forces; the other child's start at zero.)
    pub fn before_splits(&mut self, el: &Elements, indenter: Option<&Indenter>, parents: &[u32]) {
        self.split_pairs.clear();
        self.split_indenter.clear();
        if self.params.method != ContactMethod::Potential || parents.is_empty() {
            return;
        }
        let is_parent = |e: u32| parents.contains(&e);
        let held: Vec<((u32, u32), Real)> = self
            .births
            .last()
            .iter()
            .filter(|r| is_parent(r.key.0) || is_parent(r.key.1))
            .map(|r| (r.key, r.u0))
            .collect();
        for ((i, j), u0) in held {
            let u = self.pair_potential(el, i, j);
            self.split_pairs.push(((i, j), shifted(u, u0)));
        }
        if let Some(ind) = indenter {
            let held: Vec<(u32, Real)> = self
                .births_indenter
                .last()
                .iter()
                .filter(|r| is_parent(r.key))
                .map(|r| (r.key, r.u0))
                .collect();
            for (e, u0) in held {
                let u = self.indenter_potential(el, ind, e);
                self.split_indenter.push((e, shifted(u, u0)));
            }
        }
    }

    /// The splits [`Contacts::before_splits`] saw have happened (`changed`: pairs of a parent's
    /// index followed by a new child's; neighbour lists already rebuilt): each parent pair's energy
    /// goes to the pairs of the children with the partner (or the partner's children), in
    /// proportion to their potentials ([`birth::Births::hand_over`]).
    pub fn after_splits(
        &mut self,
        el: &Elements,
        bonds: &Bonds,
        indenter: Option<&Indenter>,
        changed: &[usize],
    ) {
        // A parent's children: every element paired with it (a conforming split makes two or
        // three pieces).
        let children = |e: u32| {
            changed
                .chunks_exact(2)
                .filter(move |c| c[0] == e as usize)
                .map(|c| c[1] as u32)
        };
        let family = |e: u32| std::iter::once(e).chain(children(e));
        for ((a, b), e) in std::mem::take(&mut self.split_pairs) {
            let mut born = Vec::new();
            for x in family(a) {
                for y in family(b) {
                    let key = (x.min(y), x.max(y));
                    if self.bonded(bonds, key.0, key.1) {
                        continue;
                    }
                    let u = self.pair_potential(el, key.0, key.1);
                    if u > 0.0 {
                        born.push((key, u));
                    }
                }
            }
            self.births.hand_over((a, b), &born, e);
        }
        if let Some(ind) = indenter {
            for (a, e) in std::mem::take(&mut self.split_indenter) {
                let born: Vec<(u32, Real)> = family(a)
                    .map(|x| (x, self.indenter_potential(el, ind, x)))
                    .filter(|&(_, u)| u > 0.0)
                    .collect();
                self.births_indenter.hand_over(a, &born, e);
            }
        }
    }

    /// Normal potential of the pair `(i, j)` at the current placement, J/m.
    fn pair_potential(&mut self, el: &Elements, i: u32, j: u32) -> Real {
        let (pa, pb) = (placed(el, i as usize), placed(el, j as usize));
        let a = Pyramid {
            points: &pa,
            centroid: el.c[i as usize],
        };
        let b = Pyramid {
            points: &pb,
            centroid: el.c[j as usize],
        };
        let p = 0.25 * self.params.normal_stiffness;
        self.scratch
            .clipper
            .pair(&a, &b, false)
            .map_or(0.0, |r| p * r.energy)
    }

    /// Normal potential of element `e` against the indenter at the current placement, J/m.
    fn indenter_potential(&mut self, el: &Elements, ind: &Indenter, e: u32) -> Real {
        let outline = ind.corners();
        let rigid = Pyramid {
            points: &outline,
            centroid: Vec2::zeros(),
        };
        let pa = placed(el, e as usize);
        let a = Pyramid {
            points: &pa,
            centroid: el.c[e as usize],
        };
        let p = 0.5 * ind.stiffness;
        self.scratch
            .clipper
            .pair(&a, &rigid, true)
            .map_or(0.0, |r| p * r.energy)
    }

    /// Contact energy released since the last call (pairs whose split left them less overlap
    /// than their energy), J/m: fracture energy.
    pub fn take_released(&mut self) -> Real {
        self.births.take_released() + self.births_indenter.take_released()
    }

    /// Half-edges of `a` pressing on faces of `b`.
    fn detect(&self, el: &Elements, a: u32, b: u32, out: &mut Vec<Candidate>) {
        let (ai, bi) = (a as usize, b as usize);
        let sh = &self.shapes;
        let reach = 0.5 * el.size[ai].min(el.size[bi]);
        let face = Body {
            points: sh.polygon(bi),
            faces: sh.faces(bi),
            bounds: sh.bounds(bi),
            free: self.free[bi],
        };
        let (pa, box_a) = (sh.polygon(ai), sh.bounds(ai));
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
        applied: &mut Vec<Applied>,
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
        let old = self.history.shear(&key);
        let (fn_, fs) = point_force(kn, ks, c.depth, old, rel.dot(&t) * dt, cohesion * w, mu);
        self.history.record_shear(key, fs);
        let f = n * fn_ + t * fs;
        apply(el, applied, c.a, arm_a, f);
        apply(el, applied, c.b, arm_b, -f);
        0.5 * fn_ * c.depth + if ks > 0.0 { 0.5 * fs * fs / ks } else { 0.0 }
    }

    /// Vertices of the candidate elements inside the indenter box. Returns (points, energy).
    fn indenter_contacts(
        &mut self,
        el: &mut Elements,
        ind: &Indenter,
        scratch: &mut Scratch,
    ) -> (usize, Real) {
        self.indenter.force = Vec2::zeros();
        self.indenter.contact_length = 0.0;
        let outline = ind.corners();
        let mut indenter_faces = [(Vec2::zeros(), Vec2::zeros(), 0.0); 4];
        for (f, face) in indenter_faces.iter_mut().zip(faces_of(&outline)) {
            *f = face;
        }
        // Faces: bottom, side, top; the left side is the symmetry line.
        let indenter = Body {
            points: &outline,
            faces: &indenter_faces,
            bounds: bounds(&outline),
            free: 0b0111,
        };
        scratch.found.clear();
        for &e in &self.broad.near_indenter {
            let i = e as usize;
            let reach = 0.5 * el.size[i];
            let (pa, box_a) = (self.shapes.polygon(i), self.shapes.bounds(i));
            half_edge_contacts(
                el,
                e,
                pa,
                box_a,
                self.free[i],
                INDENTER,
                &indenter,
                reach,
                &mut scratch.found,
            );
        }
        let mut energy = 0.0;
        let mut total = Vec2::zeros();
        self.indenter.points.clear();
        for c in &scratch.found {
            let i = c.a as usize;
            let kn = ind.stiffness / el.size[i] * c.len;
            let fn_ = kn * c.depth;
            energy += 0.5 * fn_ * c.depth;
            let f = c.normal * fn_;
            apply(el, &mut scratch.applied, c.a, c.arm_a, f);
            total -= f;
            if c.normal.y < 0.0 {
                self.indenter.contact_length = self
                    .indenter
                    .contact_length
                    .max(c.point.x.min(ind.half_width));
                self.indenter.points.push((c.point.x, fn_, c.len));
            }
        }
        self.indenter.force = total;
        (scratch.found.len(), energy)
    }

    /// Power of the contact forces of the last evaluation at the elements' current velocities, W/m.
    pub fn power_on_elements(&self, el: &Elements) -> Real {
        let points: Real = self
            .scratch
            .applied
            .iter()
            .map(|a| a.force.dot(&el.velocity_at_arm(a.element as usize, &a.arm)))
            .sum();
        let general: Real = self
            .scratch
            .general
            .iter()
            .map(|a| {
                let i = a.element as usize;
                a.force.dot(&el.v[i]) + ddot(&a.gforce, &el.fdot[i])
            })
            .sum();
        points + general
    }

    /// How the pairs in contact stand: touching in touch or separated, holding, and the
    /// separations and re-touches so far.
    pub fn pair_counts(&self) -> history::PairCounts {
        self.history.counts(self.clock)
    }

    /// State of the pair `(i, j)` if it has ever touched.
    pub fn pair_state(&self, i: u32, j: u32) -> Option<PairState> {
        self.history.pair_state(&(i.min(j), i.max(j)))
    }
}

/// Candidate pairs from which the overlap integrals are computed in parallel.
const PARALLEL_PAIRS: usize = 1024;

thread_local! {
    /// Clipping buffers of each rayon thread (no allocation once warm).
    static CLIPPER: std::cell::RefCell<Clipper> = std::cell::RefCell::default();
}

/// The current polygon of element `i`.
fn placed(el: &Elements, i: usize) -> Vec<Vec2> {
    el.ref_polygon(i).iter().map(|x| el.place(i, x)).collect()
}

/// `F⁻¹` (identity for a singular F; the step reports such an element as degenerate).
fn inverse(f: &Mat2) -> Mat2 {
    f.try_inverse().unwrap_or_else(Mat2::identity)
}

/// Adds a generalised force to element `element` and keeps it for the ledger.
fn apply_general(
    el: &mut Elements,
    general: &mut Vec<AppliedGeneral>,
    element: u32,
    force: Vec2,
    gforce: Mat2,
) {
    let i = element as usize;
    el.force[i] += force;
    el.gforce[i] += gforce;
    general.push(AppliedGeneral {
        element,
        force,
        gforce,
    });
}

/// Adds `force` at lever arm `arm` to element `element` and keeps it for the ledger.
fn apply(el: &mut Elements, applied: &mut Vec<Applied>, element: u32, arm: Vec2, force: Vec2) {
    let i = element as usize;
    el.force[i] += force;
    el.gforce[i] += outer(&force, &arm);
    applied.push(Applied {
        element,
        arm,
        force,
    });
}
