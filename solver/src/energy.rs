//! Energy accounting consistent with leapfrog.
//!
//! Velocities live at half steps. The kinetic energy at step n is the product form
//! `K_n = ½ v_{n−½} · M v_{n+½}`, for which leapfrog conserves `K_n + PE(x_n)` exactly on a linear
//! system (it is the scheme's discrete energy). For any force `g` applied at step k,
//! `K_{k+1} − K_k = ½Δt v_{k+½}·g_k + ½Δt v_{k+½}·g_{k+1}`, so the work of the external loads and
//! of damping is booked in two halves at every step: `½Δt v_{k−½}·g_k` (before the kick) and
//! `½Δt v_{k+½}·g_k` (after it). Then `K + PE + D − W` is constant to round-off for linear elastic
//! systems, with or without damping, and its drift measures the nonlinearity and round-off alone.
//! `K_n` can turn negative only beyond the stability limit.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Energies per unit thickness, J/m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Energies {
    /// Kinetic energy (leapfrog product form, see the module docs).
    pub kinetic: Real,
    /// Elastic energy stored in the elements.
    pub elastic_elements: Real,
    /// Elastic energy stored in bonds (interior and to ground).
    pub elastic_bonds: Real,
    /// Work done on the system by external loads.
    pub external_work: Real,
    /// Energy removed by damping.
    pub damping: Real,
    /// Energy stored in contact penalty springs (normal and tangential).
    pub contact: Real,
    /// Energy released by fracture: the elastic energy of bonds when they break (and the change
    /// when a split re-integrates a cut bond).
    pub fracture: Real,
    /// Energy dissipated by plastic flow in the elements.
    pub plastic: Real,
    /// Energy dissipated in contact (friction), derived from the contact work:
    /// `W_indenter − W_contact→elements − contact − released` (released: contact energy a split
    /// let go, booked as fracture). Must be ≥ 0 up to the contact law's numerical
    /// error; a negative value means the contact discretisation created energy.
    pub friction: Real,
}

impl Energies {
    /// Kinetic plus stored energy of the elements and bonds.
    pub fn mechanical(&self) -> Real {
        self.kinetic + self.elastic_elements + self.elastic_bonds
    }

    /// The balance `KE + PE + contact + D + friction − W`, constant in exact arithmetic and time.
    pub fn balance(&self) -> Real {
        self.mechanical()
            + self.contact
            + self.damping
            + self.friction
            + self.fracture
            + self.plastic
            - self.external_work
    }
}

/// Running ledger kept by the integrator.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Ledger {
    /// Energies at the last completed step.
    pub now: Energies,
    /// Work and dissipation booked so far (including the after-kick half of the last step).
    pub work: Real,
    pub damping: Real,
    /// Work of contact forces on the elements, and of the indenter on the contact springs.
    pub contact_work: Real,
    pub indenter_work: Real,
    /// Contact energy released by splits (booked as fracture, so not friction).
    pub contact_released: Real,
    /// Fracture energy and plastic dissipation booked so far.
    pub fracture: Real,
    pub plastic: Real,
    /// Balance at the first step.
    pub initial: Option<Real>,
    /// Largest magnitude seen, for relative balance errors.
    pub scale: Real,
    /// Largest relative balance error seen.
    pub max_error: Real,
}

/// Half-step powers of one step, each `v·g` summed over the system (W/m).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StepPowers {
    /// Kinetic energy in product form, `½ v_{n−½}·M v_{n+½}`.
    pub kinetic: Real,
    /// Stored energies at x_n (elements, bonds).
    pub stored: (Real, Real),
    /// External loads: `v_{n−½}·f_n` and `v_{n+½}·f_n`.
    pub ext_before: Real,
    pub ext_after: Real,
    /// Damping forces: `v_{n−½}·d_n` and `v_{n+½}·d_n` (negative when dissipating).
    pub damp_before: Real,
    pub damp_after: Real,
    /// Contact forces on the elements: `v_{n−½}·f_c` and `v_{n+½}·f_c`.
    pub contact_before: Real,
    pub contact_after: Real,
    /// Power of the indenter on the contact springs (its reaction times its speed).
    pub indenter: Real,
    /// Energy stored in contact springs at x_n.
    pub contact_stored: Real,
}

impl Ledger {
    /// Books step n. Work and dissipation accumulate every step; the energies (`p.kinetic`,
    /// `p.stored`) are read and the balance checked only when `full` is true.
    pub fn book(&mut self, dt: Real, p: StepPowers, full: bool) {
        let h = 0.5 * dt;
        self.work += h * p.ext_before;
        self.damping -= h * p.damp_before;
        self.contact_work += h * p.contact_before;
        self.indenter_work += h * p.indenter;
        if full {
            self.now = Energies {
                kinetic: p.kinetic,
                elastic_elements: p.stored.0,
                elastic_bonds: p.stored.1,
                external_work: self.work + self.indenter_work,
                damping: self.damping,
                contact: p.contact_stored,
                friction: self.indenter_work
                    - self.contact_work
                    - p.contact_stored
                    - self.contact_released,
                fracture: self.fracture,
                plastic: self.plastic,
            };
        }
        self.work += h * p.ext_after;
        self.damping -= h * p.damp_after;
        self.contact_work += h * p.contact_after;
        self.indenter_work += h * p.indenter;
        if !full {
            return;
        }
        let e = self.now;
        let initial = *self.initial.get_or_insert(e.balance());
        self.scale = self
            .scale
            .max(e.mechanical().abs())
            .max(e.external_work.abs())
            .max(e.damping.abs())
            .max(initial.abs());
        if self.scale > 0.0 {
            self.max_error = self
                .max_error
                .max(((e.balance() - initial) / self.scale).abs());
        }
    }

    /// Relative balance error now: `|balance − balance₀| / largest energy seen`.
    pub fn error(&self) -> Real {
        match self.initial {
            Some(e0) if self.scale > 0.0 => ((self.now.balance() - e0) / self.scale).abs(),
            _ => 0.0,
        }
    }
}
