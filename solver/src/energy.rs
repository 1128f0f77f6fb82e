//! Energy accounting.
//!
//! With velocities at half steps, the work identity of leapfrog is exact:
//! `KE_{n+½} − KE_{n−½} = Δt (f_n − d_n) · v̄_n`, with `v̄_n = (v_{n−½} + v_{n+½})/2`. The ledger
//! reports at integer steps: `KE_n = (KE_{n−½} + KE_{n+½})/2`, the stored energy at `x_n`, and the
//! external work and damping dissipation accumulated with the same half-step weights. The only
//! remaining error of `KE + PE + D − W = E_0` is the `O(Δt²)` error of leapfrog itself.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Energies per unit thickness, J/m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Energies {
    /// Kinetic energy.
    pub kinetic: Real,
    /// Elastic energy stored in the elements.
    pub elastic_elements: Real,
    /// Elastic energy stored in bonds (interior and to ground).
    pub elastic_bonds: Real,
    /// Work done on the system by external loads.
    pub external_work: Real,
    /// Energy removed by damping.
    pub damping: Real,
}

impl Energies {
    /// Kinetic plus stored energy.
    pub fn mechanical(&self) -> Real {
        self.kinetic + self.elastic_elements + self.elastic_bonds
    }

    /// The balance `KE + PE + D − W`, constant in exact arithmetic and time.
    pub fn balance(&self) -> Real {
        self.mechanical() + self.damping - self.external_work
    }
}

/// Running ledger kept by the integrator.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Ledger {
    /// Energies at the last completed step.
    pub now: Energies,
    /// Kinetic energy at the last half step.
    pub ke_half: Real,
    /// Work and dissipation accumulated up to the last half step.
    pub work_half: Real,
    pub damping_half: Real,
    /// Balance at the first step.
    pub initial: Option<Real>,
    /// Largest magnitude seen, for relative balance errors.
    pub scale: Real,
    /// Largest relative balance error seen.
    pub max_error: Real,
}

impl Ledger {
    /// Books step n: stored energies at x_n, powers at v̄_n, and the new half-step kinetic energy.
    pub fn book(
        &mut self,
        dt: Real,
        ke_new_half: Real,
        stored: (Real, Real),
        p_ext: Real,
        p_damp: Real,
    ) {
        let work_new_half = self.work_half + dt * p_ext;
        let damp_new_half = self.damping_half + dt * p_damp;
        self.now = Energies {
            kinetic: 0.5 * (self.ke_half + ke_new_half),
            elastic_elements: stored.0,
            elastic_bonds: stored.1,
            external_work: 0.5 * (self.work_half + work_new_half),
            damping: 0.5 * (self.damping_half + damp_new_half),
        };
        self.ke_half = ke_new_half;
        self.work_half = work_new_half;
        self.damping_half = damp_new_half;
        let e = self.now;
        let initial = *self.initial.get_or_insert(e.balance());
        self.scale = self
            .scale
            .max(e.mechanical())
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
