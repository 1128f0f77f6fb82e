//! The one force assembly of a system. Every force evaluation — a time step, the energy check of
//! a halting run, a caller's `compute_forces`, and the power iteration of the stable-step
//! estimate — goes through [`System::assemble`], so they cannot drift apart.
//!
//! Stages, in this order (the order of the floating-point sums into each element's accumulators):
//! 1. bonds (with the mesh-line failure check during a step) and supports;
//! 2. dead loads and gravity;
//! 3. contact, with the indenter;
//! 4. elements: polar decomposition, strain, the material law (advanced only during a step), the
//!    stored energy, the centroid-failure check, and the internal force `−A R σ'`; during a step
//!    each element is then kicked and drifted at once ([`crate::integrator::Leapfrog::element`]):
//!    its forces are complete, and one pass over the element arrays instead of two keeps the
//!    memory traffic of large systems down.
//!
//! A conforming continuum ([`crate::nodes`]) skips the bond forces (its intact bonds carry none),
//! checks its mesh lines on the consistent traction after stage 4, and integrates its nodes last:
//! the element forces are scattered onto the nodes, the nodes kicked and drifted, and the elements
//! placed from them again.

use super::{MIN_DET_F, System};
use crate::element::{ElementRun, Elements, MAX_CELL, RUN, cut, rot};
use crate::fracture::{SplitLimits, SplitRequest, split_check};
use crate::integrator::{Damping, KickPowers, Leapfrog, StrainMeasure};
use crate::material::{ConstitutiveLaw, ElementLaw, PlasticState, principal_values};
use crate::math::{LogStretch, Mat2, Real, Vec2, ddot};
use crate::parallel::min_len;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Wall time spent per stage of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Bond and support forces.
    pub bonds: Duration,
    /// Contact detection and forces.
    pub contact: Duration,
    /// Element stresses, damping and integration.
    pub elements: Duration,
}

/// What one force evaluation includes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Pass {
    /// A time step of `dt`: the material advances, bonds and elements are checked for failure
    /// (if the system has a failure model), contact springs slide, the stored energies are
    /// summed only when `energy` is true, and every element is integrated to `x_{n+1}`.
    Step {
        /// The step, s.
        dt: Real,
        /// Sum the stored energies.
        energy: bool,
    },
    /// The forces and stored energies of the current state; nothing advances (tangential
    /// springs keep their history: zero slip increment).
    Evaluate,
    /// The linearised stiffness: elements, bonds and supports only, no loads, gravity or
    /// contact, no energies, reactions left as they were.
    Stiffness,
}

/// What a force evaluation found, besides the forces it left in the accumulators.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Assembled {
    /// Stored energy of the elements, J/m.
    pub elements: Real,
    /// Stored energy of the bonds and supports, J/m.
    pub bonds: Real,
    /// Stored energy of the contact springs, J/m.
    pub contact: Real,
    /// Plastic dissipation so far (with the energies of a step), J/m.
    pub plastic: Real,
    /// Power of the dead loads and gravity at `v_{n−½}`, W/m.
    pub external_power: Real,
    /// Power of the contact forces on the elements at `v_{n−½}`, W/m.
    pub contact_power: Real,
    /// Power of the indenter on the contact springs, W/m.
    pub indenter_power: Real,
    /// The first element whose det F fell below [`MIN_DET_F`], with its det F.
    pub degenerate: Option<(u32, Real)>,
    /// Kinetic energy and damping powers of the integration (a step only).
    pub kick: KickPowers,
}

impl System {
    /// Evaluates all forces of `pass` at the current placement into the elements' accumulators;
    /// during a step, also collects the bonds that break and the elements that split into the
    /// scratch lists.
    pub(crate) fn assemble(&mut self, pass: Pass) -> Assembled {
        let t0 = Instant::now();
        let mut out = Assembled::default();
        let el = &mut self.elements;
        el.force.fill(Vec2::zeros());
        el.gforce.fill(Mat2::zeros());
        let (dt, energy, failure) = match pass {
            Pass::Step { dt, energy } => (Some(dt), energy, self.failure.as_ref()),
            Pass::Evaluate => (None, true, None),
            Pass::Stiffness => (None, false, None),
        };
        // Point checks in the bond and element stages, unless failure is checked on averaged
        // stress (after the element stage, below).
        let point = failure.filter(|f| f.averaging.is_none());
        let check_bonds = point.is_some_and(|f| f.params.bonds);
        let split_limits = point.filter(|f| f.params.splits).map(|f| &f.split_limits);

        let mut t_bonds = t0;

        // 1. Bonds and supports (a conforming continuum's intact bonds carry no force: their
        //    elements share the nodes of the edge; its supports are nodal constraints).
        self.scratch.breaks.clear();
        let conforming = self.nodes.is_some();
        if !conforming {
            out.bonds = self
                .bonds
                .accumulate(el, energy, check_bonds, &mut self.scratch.breaks);
        }
        if pass == Pass::Stiffness {
            self.boundary.ground_forces(el);
        } else {
            out.bonds += self.boundary.accumulate_ground_forces(el);

            // 2. Dead loads and gravity.
            self.boundary.accumulate_loads(el, self.load_scale);
            let gravity = apply_gravity(el, &self.gravity, self.integrator.mass_scaling);
            if dt.is_some() {
                out.external_power = self.boundary.load_power(el, self.load_scale) + gravity;
            }

            t_bonds = Instant::now();

            // 3. Contact.
            if let Some(c) = self.contacts.as_mut() {
                out.contact =
                    c.accumulate_forces(el, &self.bonds, self.indenter.as_ref(), dt.unwrap_or(0.0));
                if dt.is_some() {
                    out.contact_power = c.power_on_elements(el);
                    if let Some(ind) = self.indenter.as_ref() {
                        out.indenter_power = c.indenter.force.y * ind.velocity;
                    }
                }
            }
        }
        let t1 = Instant::now();
        if dt.is_some() {
            self.timings.bonds += t_bonds - t0;
            self.timings.contact += t1 - t_bonds;
        }

        // 4. Elements.
        self.scratch.splits.clear();
        let stage = ElementStage {
            dt,
            energy,
            split_limits,
            // A conforming continuum integrates its nodes, after the element stage.
            integrate: dt.filter(|_| !conforming).map(|dt| Leapfrog {
                dt,
                damping: self.integrator.damping,
                kinetic: energy,
            }),
        };
        el.run_bounds(RUN, &mut self.scratch.bounds);
        let (bounds, tally) = (&self.scratch.bounds, &mut self.scratch.tally);
        let splits = &mut self.scratch.splits;
        let sums = match (&self.law, self.integrator.strain) {
            (ElementLaw::Elastic(law), StrainMeasure::Log) => {
                stage.run::<_, true>(el, law, bounds, tally, splits)
            }
            (ElementLaw::Elastic(law), StrainMeasure::Biot) => {
                stage.run::<_, false>(el, law, bounds, tally, splits)
            }
            (ElementLaw::ElasticPlastic(law), StrainMeasure::Log) => {
                stage.run::<_, true>(el, law, bounds, tally, splits)
            }
            (ElementLaw::ElasticPlastic(law), StrainMeasure::Biot) => {
                stage.run::<_, false>(el, law, bounds, tally, splits)
            }
        };
        // 4b. The mesh-line point check of a conforming continuum, on the consistent traction
        //     of the stresses at x_n.
        if conforming && check_bonds {
            self.bonds
                .check_stress(&self.elements, &mut self.scratch.breaks);
        }
        // 5. Failure on averaged stress: the stresses and rotations the element stage stored are
        //    those of x_n (the stage integrates each element after its stress).
        if dt.is_some()
            && let Some(f) = self.failure.as_mut()
            && let Some(avg) = f.averaging.as_mut()
        {
            let limits = f.params.splits.then_some(&f.split_limits);
            avg.check(
                &self.elements,
                &self.bonds,
                f.params.bonds,
                limits,
                &mut self.scratch.breaks,
                &mut self.scratch.splits,
            );
        }
        out.elements = sums.energy;
        out.plastic = sums.dissipation;
        out.degenerate = sums.degenerate;
        out.kick = sums.kick;
        // 6. The nodes of a conforming continuum: the elements' forces onto the nodes, the
        //    reactions of the held components, and during a step the nodes' leapfrog and the
        //    elements placed from them at x_{n+1}, v_{n+½}.
        if let Some(nodes) = self.nodes.as_mut()
            && pass != Pass::Stiffness
        {
            nodes.scatter(&self.elements);
            self.boundary.reactions = nodes.reactions();
            if let Some(dt) = dt {
                out.kick = nodes.leapfrog(dt, self.integrator.damping, energy);
                nodes.gather(&mut self.elements);
            }
        }
        if dt.is_some() {
            self.timings.elements += t1.elapsed();
        }
        out
    }

    /// Evaluates all forces at the current placement without moving anything: fills the elements'
    /// force accumulators (internal, bonds, supports, loads, gravity, contact) and stresses. Returns
    /// the stored energies (elements; bonds and contact springs), J/m.
    pub fn compute_forces(&mut self) -> (Real, Real) {
        let a = self.assemble(Pass::Evaluate);
        (a.elements, a.bonds + a.contact)
    }
}

/// The element stage of one force evaluation.
struct ElementStage<'a> {
    /// The step when the material advances (none: evaluate the current state).
    dt: Option<Real>,
    /// Sum the stored energy and the plastic dissipation.
    energy: bool,
    /// The peak centroid-failure limits, when splits are checked.
    split_limits: Option<&'a SplitLimits>,
    /// Integrate each element once its forces are complete (a step).
    integrate: Option<Leapfrog>,
}

/// Sums of the element stage.
struct ElementSums {
    energy: Real,
    dissipation: Real,
    degenerate: Option<(u32, Real)>,
    kick: KickPowers,
}

/// Each element's terms of the element stage's sums. The runs fill them in parallel; the sums
/// add them up afterwards in element order, so every sum is the serial one, bit for bit, on any
/// number of threads.
#[derive(Clone, Debug, Default)]
pub(super) struct Tally {
    energy: Vec<Real>,
    dissipation: Vec<Real>,
    kick: Vec<KickPowers>,
}

/// One run's share of a [`Tally`].
struct TallyRun<'a> {
    energy: &'a mut [Real],
    dissipation: &'a mut [Real],
    kick: &'a mut [KickPowers],
}

/// What one run of the element stage found: the splits it asks for (element order) and its first
/// degenerate element.
#[derive(Default)]
struct RunFound {
    splits: Vec<SplitRequest>,
    degenerate: Option<(u32, Real)>,
}

impl ElementStage<'_> {
    /// For every element: the polar decomposition `F = R U`, the strain `ε` (`ln U` if `LOG`, else
    /// `U − I`), the trial stress `C : (ε − εp)` and, during a step, the law's update; the stored energy
    /// `½ A σ : (ε − εp)`; the split check on the trial stress (so an element that yields and
    /// softens in this step can still split); the internal force `G −= A R T`, with `T` the stress
    /// conjugate to `U` (σ itself for `U − I`, [`crate::math::LogStretch::biot`] of it for `ln U`,
    /// where σ is the corotated Kirchhoff stress); during a step, the
    /// kick and drift of the element. A run of consecutive elements with the same
    /// [`Elements::cell`] is one mixing cell ([`ElementStage::mixed`]).
    ///
    /// The elements are taken in the runs `bounds` ([`Elements::run_bounds`]), on as many rayon
    /// threads as there are; an element's work reads and writes only its own cell, and the sums,
    /// the splits and the first degenerate element are gathered in element order, so the result
    /// does not depend on the thread count.
    fn run<L: ConstitutiveLaw + Sync, const LOG: bool>(
        &self,
        el: &mut Elements,
        law: &L,
        bounds: &[usize],
        tally: &mut Tally,
        splits: &mut Vec<SplitRequest>,
    ) -> ElementSums {
        let n = el.len();
        tally.energy.resize(n, 0.0);
        tally.dissipation.resize(n, 0.0);
        tally.kick.resize(n, KickPowers::default());
        let mixing = el.has_cells();
        let runs = el.runs(bounds);
        let shares: Vec<TallyRun<'_>> = {
            let mut e = cut(&mut tally.energy, bounds).into_iter();
            let mut d = cut(&mut tally.dissipation, bounds).into_iter();
            let mut k = cut(&mut tally.kick, bounds).into_iter();
            std::iter::from_fn(|| {
                Some(TallyRun {
                    energy: e.next()?,
                    dissipation: d.next()?,
                    kick: k.next()?,
                })
            })
            .collect()
        };
        let found: Vec<RunFound> = runs
            .into_par_iter()
            .zip(shares)
            .with_min_len(min_len())
            .map(|(mut run, mut share)| self.pass::<L, LOG>(&mut run, &mut share, law, mixing))
            .collect();
        let mut sums = ElementSums {
            energy: 0.0,
            dissipation: 0.0,
            degenerate: None,
            kick: KickPowers::default(),
        };
        for f in found {
            sums.degenerate = sums.degenerate.or(f.degenerate);
            splits.extend(f.splits);
        }
        if self.energy {
            sums.energy = tally.energy.iter().fold(0.0, |s, e| s + e);
            if self.dt.is_some() {
                sums.dissipation = tally.dissipation.iter().fold(0.0, |s, e| s + e);
            }
        }
        if let Some(leapfrog) = &self.integrate {
            if leapfrog.kinetic {
                sums.kick.kinetic = tally.kick.iter().fold(0.0, |s, k| s + k.kinetic);
            }
            if !matches!(leapfrog.damping, Damping::None) {
                sums.kick.damp_before = tally.kick.iter().fold(0.0, |s, k| s + k.damp_before);
                sums.kick.damp_after = tally.kick.iter().fold(0.0, |s, k| s + k.damp_after);
            }
        }
        sums
    }

    /// The element stage on one run of whole cells (local indices).
    #[inline(always)]
    fn pass<L: ConstitutiveLaw, const LOG: bool>(
        &self,
        el: &mut ElementRun<'_>,
        tally: &mut TallyRun<'_>,
        law: &L,
        mixing: bool,
    ) -> RunFound {
        let mut found = RunFound::default();
        let n = el.area.len();
        if !mixing {
            for i in 0..n {
                self.single::<L, LOG>(el, tally, law, i, &mut found);
            }
            return found;
        }
        let mut start = 0;
        while start < n {
            let mut end = start + 1;
            while end < n && el.cell[end] == el.cell[start] {
                end += 1;
            }
            if end - start == 1 {
                self.single::<L, LOG>(el, tally, law, start, &mut found);
            } else {
                self.mixed::<L, LOG>(el, tally, law, start..end, &mut found);
            }
            start = end;
        }
        found
    }

    /// An element alone: its strain, its law and its force.
    #[inline(always)]
    fn single<L: ConstitutiveLaw, const LOG: bool>(
        &self,
        el: &mut ElementRun<'_>,
        tally: &mut TallyRun<'_>,
        law: &L,
        i: usize,
        found: &mut RunFound,
    ) {
        let (eps, stretch) = self.kinematics::<LOG>(el, i, found);
        let sigma = self.material(el, law, i, eps, found);
        self.book(el, tally, i, &sigma, &eps);
        self.finish(el, tally, i, &sigma, stretch.as_ref());
    }

    /// A mixing cell (elements `range`, at most [`MAX_CELL`]): each element keeps its deviatoric
    /// strain, its volumetric strain is the cell's reference-area mean `θ̄ = Σ Aₖ tr εₖ / Σ Aₖ`
    /// (`ε'ₖ = εₖ + ½(θ̄ − tr εₖ) I`), and the stress that makes its force is its own
    /// deviatoric stress plus the cell's mean pressure (`σ*ₖ = σₖ + (p̄ − ½ tr σₖ) I`, `p̄` the
    /// area mean of `½ tr σ`). That is the derivative of the energy `Σ Aₖ w(ε'ₖ − εpₖ)`, so the
    /// ledger stays exact; an elastic cell has `σ* = σ`.
    ///
    /// When an element of the cell flowed in this step, the cell also shares its plastic
    /// volumetric strain: every element's `tr εp` becomes the area mean, its deviatoric plastic
    /// strain stays its own. Its pressure is then the cell's `p̄`, so `σ*` is its stress and the
    /// next step's return starts from the pressure the cell carries. This is FLAC's mixed
    /// discretisation, which stores the averaged isotropic stress after each update (Marti &
    /// Cundall 1982). Without it the volumetric plastic strain of a dilatant flow (φ > 0,
    /// associated) differs between the elements of a cell while their total volumetric strain
    /// is shared, so the elastic volumetric strain of the elements that dilate most turns
    /// compressive and hardens them: the φ = 30° punch on a stiff layer rose to 1.40 c N_c
    /// instead of 1.10 at density 2. The elastic energy the averaging releases,
    /// `½(λ + μ)(tr εpₖ − mean)²` per unit area of each element, is booked as dissipation.
    #[inline(always)]
    fn mixed<L: ConstitutiveLaw, const LOG: bool>(
        &self,
        el: &mut ElementRun<'_>,
        tally: &mut TallyRun<'_>,
        law: &L,
        range: std::ops::Range<usize>,
        found: &mut RunFound,
    ) {
        let mut strain = [(Mat2::zeros(), None); MAX_CELL];
        let mut sigma = [Mat2::zeros(); MAX_CELL];
        let (mut area, mut trace) = (0.0, 0.0);
        for (k, i) in range.clone().enumerate() {
            strain[k] = self.kinematics::<LOG>(el, i, found);
            area += el.area[i];
            trace += el.area[i] * strain[k].0.trace();
        }
        let theta = trace / area;
        let mut pressure = 0.0;
        let mut mixed = [Mat2::zeros(); MAX_CELL];
        let mut flowed = false;
        for (k, i) in range.clone().enumerate() {
            let eps = strain[k].0;
            mixed[k] = eps + Mat2::identity() * (0.5 * (theta - eps.trace()));
            let before = el.plastic[i].plastic_strain;
            sigma[k] = self.material(el, law, i, mixed[k], found);
            flowed |= el.plastic[i].plastic_strain != before;
            pressure += el.area[i] * 0.5 * sigma[k].trace();
        }
        let pressure = pressure / area;
        if flowed {
            // The cell's plastic volumetric strain is shared, as its volumetric strain is:
            // every element takes the area mean of tr εp (its deviatoric part is its own).
            // That equalises the elements' pressures (each becomes the cell's p̄, so the force
            // below is unchanged) and releases ½(λ + μ)(tr εp − mean)² per unit area of each,
            // booked as dissipation.
            let bulk = law.elastic().lambda() + law.elastic().shear_modulus();
            let mean = range
                .clone()
                .map(|i| el.area[i] * el.plastic[i].plastic_strain.trace())
                .sum::<Real>()
                / area;
            for i in range.clone() {
                let state = &mut el.plastic[i];
                let d = mean - state.plastic_strain.trace();
                state.plastic_strain += Mat2::identity() * (0.5 * d);
                state.dissipation += 0.5 * bulk * d * d;
            }
        }
        for (k, i) in range.enumerate() {
            let s = sigma[k] + Mat2::identity() * (pressure - 0.5 * sigma[k].trace());
            if flowed {
                el.stress[i] = s;
                self.book(el, tally, i, &s, &mixed[k]);
            } else {
                self.book(el, tally, i, &sigma[k], &mixed[k]);
            }
            self.finish(el, tally, i, &s, strain[k].1.as_ref());
        }
    }

    /// The polar decomposition `F = R U` of element `i` (R stored) and its strain, with the
    /// stretch the logarithmic strain needs for the force; during a step, the inversion check.
    #[inline(always)]
    fn kinematics<const LOG: bool>(
        &self,
        el: &mut ElementRun<'_>,
        i: usize,
        found: &mut RunFound,
    ) -> (Mat2, Option<LogStretch>) {
        let f = el.f[i];
        if self.dt.is_some() {
            let det = f.determinant();
            if det < MIN_DET_F && found.degenerate.is_none() {
                found.degenerate = Some(((el.start + i) as u32, det));
            }
        }
        let (cs, sn, u) = crate::math::polar(&f);
        el.rotation[i] = Vec2::new(cs, sn);
        if LOG {
            let (eps, stretch) = crate::math::log_strain(&u);
            (eps, Some(stretch))
        } else {
            (u - Mat2::identity(), None)
        }
    }

    /// The trial stress of strain `eps`, the law's update during a step, the stored energy and
    /// dissipation, the split check; stores strain and stress and returns the stress.
    #[inline(always)]
    fn material<L: ConstitutiveLaw>(
        &self,
        el: &mut ElementRun<'_>,
        law: &L,
        i: usize,
        eps: Mat2,
        found: &mut RunFound,
    ) -> Mat2 {
        let elastic = law.elastic();
        let state: &mut PlasticState = &mut el.plastic[i];
        let trial = elastic.stress(&state.elastic_strain(&eps));
        let (sigma, split) = match self.dt {
            Some(dt) => {
                let principal = if L::NEEDS_PRINCIPAL || self.split_limits.is_some() {
                    principal_values(&trial)
                } else {
                    (0.0, 0.0)
                };
                let s = el.size_factor[i];
                let sigma = law.advance(&eps, &trial, principal, dt, s, state);
                let split = self
                    .split_limits
                    .and_then(|limits| split_check(&trial, principal, s, limits));
                (sigma, split)
            }
            None => (trial, None),
        };
        el.strain[i] = eps;
        el.stress[i] = sigma;
        if let Some((mode, d1, d2)) = split {
            let r = rot(el.rotation[i]);
            found.splits.push(SplitRequest {
                element: (el.start + i) as u32,
                mode,
                directions: (r * d1, r * d2),
            });
        }
        sigma
    }

    /// Element `i`'s terms of the stored energy `½ A σ : (ε − εp)` and of the plastic
    /// dissipation (when the pass sums energies).
    #[inline(always)]
    fn book(
        &self,
        el: &ElementRun<'_>,
        tally: &mut TallyRun<'_>,
        i: usize,
        sigma: &Mat2,
        eps: &Mat2,
    ) {
        if self.energy {
            let (area, state) = (el.area[i], &el.plastic[i]);
            tally.energy[i] = 0.5 * area * ddot(sigma, &(eps - state.plastic_strain));
            if self.dt.is_some() {
                tally.dissipation[i] = area * state.dissipation;
            }
        }
    }

    /// The internal force `G −= A R T` of element `i` from the stress `sigma` (T conjugate to U:
    /// σ itself for `U − I`, [`LogStretch::biot`] of it for `ln U`), then, during a step, its kick
    /// and drift.
    #[inline(always)]
    fn finish(
        &self,
        el: &mut ElementRun<'_>,
        tally: &mut TallyRun<'_>,
        i: usize,
        sigma: &Mat2,
        stretch: Option<&LogStretch>,
    ) {
        let conjugate = match stretch {
            Some(stretch) => stretch.biot(sigma),
            None => *sigma,
        };
        el.gforce[i] -= rot(el.rotation[i]) * conjugate * el.area[i];
        if let Some(leapfrog) = &self.integrate {
            tally.kick[i] = leapfrog.element(el, i);
        }
    }
}

/// Adds gravity `m g` to the forces (physical mass: inertia scaling does not change weight) and
/// returns its power at the current velocities, W/m.
fn apply_gravity(el: &mut Elements, g: &Vec2, mass_scaling: Real) -> Real {
    if g.x == 0.0 && g.y == 0.0 {
        return 0.0;
    }
    for i in 0..el.len() {
        el.force[i] += g * (el.mass[i] / mass_scaling);
    }
    gravity_power(el, g, mass_scaling)
}

/// Power of gravity at the current velocities, W/m.
pub(super) fn gravity_power(el: &Elements, g: &Vec2, mass_scaling: Real) -> Real {
    if g.x == 0.0 && g.y == 0.0 {
        return 0.0;
    }
    (0..el.len())
        .map(|i| (g * (el.mass[i] / mass_scaling)).dot(&el.v[i]))
        .sum()
}
