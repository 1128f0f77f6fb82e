//! Explicit time integration: leapfrog (central difference), time-step control and damping.
//!
//! Velocities live at half steps: `v_{n+½} = v_{n−½} + Δt a_n`, `x_{n+1} = x_n + Δt v_{n+½}`.
//! The step is `Δt = safety · 2/ω_max`, with `ω_max` the highest natural frequency of the bonded
//! assembly, found by power iteration on `M⁻¹K` (see [`crate::system::System::estimate_max_frequency`]).
//! Leapfrog is stable for `Δt < 2/ω_max`, so a safety factor above 1 is expected to diverge; the solver
//! then reports [`crate::status::Halt::Diverged`] instead of producing NaN.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Damping of the explicit scheme.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Damping {
    /// No damping (default): dynamics are physical, energy is conserved.
    #[default]
    None,
    /// Rayleigh mass-proportional damping `f_d = −α M v`, integrated semi-implicitly
    /// (`v_{n+½} (1 + αΔt/2) = v_{n−½} (1 − αΔt/2) + Δt M⁻¹ f`).
    MassProportional {
        /// α, 1/s.
        alpha: Real,
    },
    /// Cundall's local non-viscous damping: each generalised force component is reduced by
    /// `α |f| sign(v)`, with `v` the velocity of the last half step.
    Local {
        /// α, dimensionless in [0, 1) (0.8 is the usual choice for static relaxation).
        alpha: Real,
    },
}

/// Parameters of the time integration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorParams {
    /// Fraction of the critical time step 2/ω_max, − (default: 0.8).
    pub safety_factor: Real,
    /// Factor on all inertia (mass scaling), − (default: 1, physical mass). The stable step grows
    /// as its square root; dynamics slow down by the same factor.
    pub mass_scaling: Real,
    /// Damping (default: none).
    pub damping: Damping,
    /// Fixed time step in s instead of the estimate (default: none).
    pub time_step: Option<Real>,
    /// Divergence test: the run is reported diverged when the mechanical energy exceeds this
    /// multiple of the energy put in (initial energy plus external work), − (default: 10).
    pub divergence_growth: Real,
    /// Steps between energy evaluations and health checks (default: 10). The ledger stays exact:
    /// work and dissipation accumulate every step; stored and kinetic energy are state functions.
    pub energy_interval: u64,
}

impl Default for IntegratorParams {
    fn default() -> Self {
        Self {
            safety_factor: 0.8,
            mass_scaling: 1.0,
            damping: Damping::None,
            time_step: None,
            divergence_growth: 10.0,
            energy_interval: 10,
        }
    }
}

impl IntegratorParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), crate::scene::InvalidField> {
        use crate::scene::check;
        check(
            "safety_factor",
            self.safety_factor,
            |v| v > 0.0,
            "a positive fraction of the critical step",
        )?;
        check(
            "mass_scaling",
            self.mass_scaling,
            |v| v >= 1.0,
            "a factor >= 1",
        )?;
        check(
            "divergence_growth",
            self.divergence_growth,
            |v| v > 1.0,
            "a factor > 1",
        )?;
        if self.energy_interval == 0 {
            return Err(crate::scene::InvalidField {
                field: "energy_interval".into(),
                value: 0.0,
                expected: "a step count >= 1",
            });
        }
        if let Some(dt) = self.time_step {
            check("time_step", dt, |v| v > 0.0, "a positive time step in s")?;
        }
        match self.damping {
            Damping::None => Ok(()),
            Damping::MassProportional { alpha } => {
                check("damping.alpha", alpha, |v| v >= 0.0, "a rate >= 0 in 1/s")
            }
            Damping::Local { alpha } => check(
                "damping.alpha",
                alpha,
                |v| (0.0..1.0).contains(&v),
                "a fraction in [0, 1)",
            ),
        }
    }
}

/// The local-damping reduction of one force component.
#[inline(always)]
pub(crate) fn local_damp(f: Real, v: Real, alpha: Real) -> Real {
    if v > 0.0 {
        f - alpha * f.abs()
    } else if v < 0.0 {
        f + alpha * f.abs()
    } else {
        f
    }
}
