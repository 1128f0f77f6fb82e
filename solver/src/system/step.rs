//! The step, as its stages: forces and integration ([`System::assemble`], which kicks and drifts
//! each element with [`crate::integrator::Leapfrog`] once its forces are complete), the indenter's
//! motion, the energy ledger, the health check, and fracture (bonds break, elements split) after
//! the state has advanced.

use super::System;
use super::forces::{Pass, gravity_power};
use crate::energy::StepPowers;
use crate::fracture::{SplitRequest, Topology};
use crate::math::Real;
use crate::status::Halt;

/// At the paper's degenerate stop, the fraction of the energy put in that the layer may hold
/// beyond it before the stop is called a divergence (energy created by an unstable step). Every
/// genuine stop of the built-in studies holds at most 1.000 times its input (elastic runs exactly
/// it, dissipating ones less); the blow-ups of `stability` on the conforming mesh hold 1.9–8.2
/// times it by this ratio at the stop (1.10–6.3 by their last history row, which comes before
/// the stop; measured 2026-12-21); 5% lies between with room on both sides.
const CREATED_AT_STOP: Real = 0.05;

impl System {
    /// One leapfrog step: forces at `x_n`, kick to `v_{n+½}`, drift to `x_{n+1}`; then the
    /// failures found at `x_n` are applied.
    pub fn step(&mut self) -> Result<(), Halt> {
        let dt = self.time_step();
        let full = self
            .steps
            .is_multiple_of(self.integrator.energy_interval.max(1));

        // Forces at x_n (and this step's failures), and the integration to v_{n+½}, x_{n+1}.
        let forces = self.assemble(Pass::Step { dt, energy: full });
        let kick = forces.kick;

        // The ledger: the after-kick halves of the powers at v_{n+½}.
        let el = &self.elements;
        let ext_after = self.boundary.load_power(el, self.load_scale)
            + gravity_power(el, &self.gravity, self.integrator.mass_scaling);
        let contact_after = self
            .contacts
            .as_ref()
            .map_or(0.0, |c| c.power_on_elements(el));
        if let Some(ind) = self.indenter.as_mut()
            && self.contacts.is_some()
        {
            ind.advance(dt);
        }
        if full {
            self.ledger.plastic = forces.plastic;
        }
        // Contact energy a split released (see `contact::birth`) is fracture energy.
        if let Some(c) = self.contacts.as_mut() {
            let released = c.take_released();
            self.ledger.fracture += released;
            self.ledger.contact_released += released;
        }
        self.ledger.book(
            dt,
            StepPowers {
                kinetic: kick.kinetic,
                stored: (forces.elements, forces.bonds),
                ext_before: forces.external_power,
                ext_after,
                damp_before: kick.damp_before,
                damp_after: kick.damp_after,
                contact_before: forces.contact_power,
                contact_after,
                indenter: forces.indenter_power,
                contact_stored: forces.contact,
            },
            full,
        );
        self.time += dt;
        self.steps += 1;
        if full {
            self.check_health()?;
            if self.integrator.track_distortion
                && let Some(element) = self.track_distortion()
            {
                let det = self.elements.f[element as usize].determinant();
                return Err(self.classify_degenerate(Halt::Degenerate {
                    step: self.steps,
                    element,
                    det,
                }));
            }
        }

        // Fracture.
        if let Some(element) = self.apply_failures() {
            let step = self.steps;
            return Err(self.classify_degenerate(Halt::MinimumSize { step, element }));
        }
        match forces.degenerate {
            Some((element, det)) => Err(self.classify_degenerate(Halt::Degenerate {
                step: self.steps,
                element,
                det,
            })),
            None => Ok(()),
        }
    }

    /// Applies the given failures now, as a step applies the ones it finds: breaks `breaks`, then
    /// splits `splits`. Returns an element that should split but cannot (the degenerate stop), if
    /// the failure model's stop is enabled. Without a failure model nothing happens.
    pub fn apply_fracture(&mut self, breaks: &[u32], splits: &[SplitRequest]) -> Option<u32> {
        self.scratch.breaks.clear();
        self.scratch.breaks.extend_from_slice(breaks);
        self.scratch.splits.clear();
        self.scratch.splits.extend_from_slice(splits);
        self.apply_failures()
    }

    /// Applies the failures the last force evaluation found (the scratch lists): breaks bonds,
    /// splits elements, updates size factors and limits, hands the new faces to contact, books
    /// the energy that left the bonds as fracture energy, and shrinks the step for smaller
    /// elements. Returns an element that should split but cannot (the degenerate stop), if the
    /// stop is enabled.
    fn apply_failures(&mut self) -> Option<u32> {
        let failure = self.failure.as_mut()?;
        let (breaks, splits) = (&self.scratch.breaks, &self.scratch.splits);
        if breaks.is_empty() && splits.is_empty() {
            return None;
        }
        let before = stored_in_bonds(
            self.nodes.is_some(),
            &self.bonds,
            &self.elements,
            &self.boundary,
        );
        let pb = self.bond_params.penalty_factor * self.law.elastic().young;
        if let Some(c) = self.contacts.as_mut()
            && !splits.is_empty()
        {
            let mut parents: Vec<u32> = splits.iter().map(|s| s.element).collect();
            if self.nodes.is_some() {
                // A conforming split also bisects the neighbours across its intact edges.
                let bonds = &self.bonds;
                for k in 0..bonds.len() {
                    let (a, b) = (bonds.a[k], bonds.b[k]);
                    if bonds.state[k] == crate::bond::BondState::Intact {
                        if splits.iter().any(|s| s.element == a) {
                            parents.push(b);
                        } else if splits.iter().any(|s| s.element == b) {
                            parents.push(a);
                        }
                    }
                }
                parents.sort_unstable();
                parents.dedup();
            }
            c.before_splits(&self.elements, self.indenter.as_ref(), &parents);
        }
        self.scratch.changed.clear();
        let kinetic_before = self.nodes.as_ref().map(|n| n.kinetic_energy());
        let topo = Topology {
            elements: &mut self.elements,
            bonds: &mut self.bonds,
            boundary: &mut self.boundary,
            nodes: self.nodes.as_mut(),
            strain: self.integrator.strain,
        };
        let stuck = failure.apply(topo, breaks, splits, pb, &mut self.scratch.changed);
        if breaks.is_empty() && self.scratch.changed.is_empty() {
            // Every split was refused: nothing changed, so nothing is re-assigned or rebuilt
            // (past the paper's stop, elements at the minimum size ask to split every step, and
            // each rebuild of the broad phase, the limits and the neighbourhoods cost more than
            // the step).
            if let Some(c) = self.contacts.as_mut() {
                c.cancel_splits();
            }
            return stuck;
        }
        if let Some(nodes) = self.nodes.as_mut() {
            // Cracks open where they separate the elements around a node: the nodes of every
            // broken line and of every element a split made or changed.
            let mut candidates: Vec<u32> = Vec::new();
            for &k in breaks {
                let (a, b) = (self.bonds.a[k as usize], self.bonds.b[k as usize]);
                candidates.extend(nodes.shared(a as usize, b as usize));
            }
            for &e in &self.scratch.changed {
                candidates.extend(nodes.of_element[e]);
            }
            candidates.sort_unstable();
            candidates.dedup();
            for n in candidates {
                nodes.separate(n, &self.elements, &self.bonds);
            }
            nodes.gather(&mut self.elements);
            // Lumped masses moved with a split: the kinetic energy that changed with them is
            // booked as fracture energy (a duplication itself keeps it).
            if let Some(before) = kinetic_before {
                self.ledger.fracture += before - nodes.kinetic_energy();
            }
        }
        failure.assign_limits(&mut self.elements, &mut self.bonds);
        if let Some(c) = self.contacts.as_mut() {
            if splits.is_empty() {
                c.bonds_broken(breaks, &self.bonds);
            } else {
                c.rebuild_neighbours(&self.elements, &self.bonds);
                c.after_splits(
                    &self.elements,
                    &self.bonds,
                    self.indenter.as_ref(),
                    &self.scratch.changed,
                );
            }
            let bonds = &self.bonds;
            let ends = breaks
                .iter()
                .flat_map(|&k| [bonds.a[k as usize], bonds.b[k as usize]]);
            c.reborn(ends.chain(self.scratch.changed.iter().map(|&e| e as u32)));
        }
        // Energy that left the bonds (broken bonds, re-integrated pieces) is fracture energy.
        let after = stored_in_bonds(
            self.nodes.is_some(),
            &self.bonds,
            &self.elements,
            &self.boundary,
        );
        self.ledger.fracture += before - after;
        for k in 0..self.scratch.changed.len() {
            self.note_new_element(self.scratch.changed[k]);
        }
        if self.nodes.is_some() {
            // New free faces carry contact springs the step has to allow for.
            self.contact_step_check();
        }
        stuck
    }

    /// An inverted element, or one that must split but is at the minimum size, is the paper's
    /// degenerate stop (`stop`), unless the whole solution is blowing up: the energies are
    /// evaluated now, and a mechanical energy (kinetic + stored, contact included) more than
    /// [`CREATED_AT_STOP`] above the energy put in reports divergence. (An unstable step inverts
    /// or over-stresses elements within a few steps, before the periodic energy check; a passive
    /// layer cannot hold more than it was given, so the excess is energy the step created.)
    fn classify_degenerate(&mut self, stop: Halt) -> Halt {
        let step = self.steps;
        let kinetic = self.kinetic_energy();
        let (pe_el, pe_b) = self.compute_forces();
        let mechanical = kinetic + pe_el + pe_b;
        let input = self.ledger.initial.unwrap_or(0.0).abs()
            + (self.ledger.work + self.ledger.indenter_work).abs();
        if !mechanical.is_finite() {
            Halt::NonFinite { step }
        } else if input > 0.0 && mechanical > (1.0 + CREATED_AT_STOP) * input {
            Halt::EnergyGrowth {
                step,
                ratio: mechanical / input,
            }
        } else {
            stop
        }
    }

    fn check_health(&self) -> Result<(), Halt> {
        let e = self.ledger.now;
        let step = self.steps;
        if !(e.kinetic.is_finite() && e.mechanical().is_finite()) {
            return Err(Halt::NonFinite { step });
        }
        let input = self.ledger.initial.unwrap_or(0.0).abs() + e.external_work.abs();
        if input > 0.0 {
            let ratio = (e.kinetic.abs() + e.elastic_elements + e.elastic_bonds) / input;
            if ratio > self.integrator.divergence_growth {
                return Err(Halt::EnergyGrowth { step, ratio });
            }
        }
        let error = self.ledger.error();
        if error > self.integrator.balance_limit {
            return Err(Halt::EnergyBalance { step, error });
        }
        Ok(())
    }
}

/// The energy stored in the bonds and ground springs, J/m. A conforming continuum's intact bonds
/// carry no force (their elements share the edge's nodes), so they store nothing: their penalty
/// energy is not evaluated, and no bond can put a penalty's energy into the ledger there.
fn stored_in_bonds(
    conforming: bool,
    bonds: &crate::bond::Bonds,
    elements: &crate::element::Elements,
    boundary: &crate::boundary::Boundary,
) -> Real {
    let stored = if conforming {
        0.0
    } else {
        bonds.energy(elements)
    };
    stored + boundary.ground_energy(elements)
}
