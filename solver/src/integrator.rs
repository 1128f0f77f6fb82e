//! Explicit time integration: leapfrog (central difference), time-step control and damping.
//!
//! Velocities live at half steps: `v_{n+½} = v_{n−½} + Δt a_n`, `x_{n+1} = x_n + Δt v_{n+½}`.
//! The step is `Δt = safety · 2/ω_max`, with `ω_max` the highest natural frequency of the bonded
//! assembly, found by power iteration on `M⁻¹K` (see [`crate::System::estimate_max_frequency`]).
//! Leapfrog is stable for `Δt < 2/ω_max`, so a safety factor above 1 is expected to diverge; the solver
//! then reports a divergence halt ([`crate::Halt::NonFinite`], [`crate::Halt::EnergyGrowth`] or
//! [`crate::Halt::EnergyBalance`],
//! status [`crate::Status::Diverged`]) instead of producing NaN.
//!
//! This module holds the parameters and the integrator itself: [`Leapfrog`] kicks and drifts an
//! element under the forces the assembly left in its accumulators, with damping and fixity, and
//! sums the kinetic energy and damping powers the ledger books.

use crate::element::{ElementRun, mask_fixed};
use crate::math::{Mat2, Real, Vec2, ddot};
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

/// The strain of an element's stretch `U` (from the polar decomposition `F = R U`) that its
/// material law sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum StrainMeasure {
    /// Logarithmic (Hencky) strain `ln U`. Its trace is `ln det F`, so plastic flow that
    /// conserves volume does so at any strain, and the elastic energy `½ εe : C : εe` of
    /// `εe = ln U − εp` is exact hyperelasticity for elastic runs. Use it with plastic flow.
    /// The default.
    #[default]
    Log,
    /// Biot strain `U − I` (the default before the conforming continuum became the default): the
    /// small-strain measure, cheaper by two logarithms per element. Under
    /// large plastic shear it compacts: a simple shear γ has `tr(U − I) ≈ γ²/4`, which isochoric
    /// plastic flow leaves as elastic strain, so strongly sheared elements lose area (5% at an
    /// equivalent plastic strain of 0.2–0.4 under the Tresca punch) and limit loads fall.
    Biot,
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
    /// The strain measure of the element law (default: `log`).
    pub strain: StrainMeasure,
    /// Divergence test: the run is reported diverged when the energy ledger's relative balance
    /// error exceeds this, − (default: 1: the balance is off by the largest energy seen; the
    /// built-in studies end below 0.04).
    pub balance_limit: Real,
    /// Shrink the step as elements distort (default: false, the step estimated at the start
    /// stands, as in every result computed before this existed). Every energy interval the
    /// smallest element measure `A / longest edge` of the deformed placement is compared with the
    /// one the step was estimated with; when it is smaller the step shrinks in proportion, as it
    /// does for the pieces of a split. For runs with large plastic distortion: a triangle sheared
    /// flat stiffens beyond the step estimated on its reference shape.
    pub track_distortion: bool,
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
            strain: StrainMeasure::Log,
            balance_limit: 1.0,
            track_distortion: false,
        }
    }
}

impl IntegratorParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), crate::validate::InvalidField> {
        use crate::validate::check;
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
            "balance_limit",
            self.balance_limit,
            |v| v > 0.0,
            "a positive fraction",
        )?;
        check(
            "divergence_growth",
            self.divergence_growth,
            |v| v > 1.0,
            "a factor > 1",
        )?;
        if self.energy_interval == 0 {
            return Err(crate::validate::InvalidField {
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

/// Factor on the critical step that a damping law needs. Local damping multiplies a force that
/// opposes the motion by up to `1 + α`, which raises the effective stiffness by as much, so the stable
/// step shrinks by `1/sqrt(1 + α)` (without this, α = 0.8 at a safety factor of 0.8 diverges).
/// Mass-proportional damping, integrated semi-implicitly, needs no reduction.
pub fn damping_step_factor(damping: &Damping) -> Real {
    match damping {
        Damping::Local { alpha } => 1.0 / (1.0 + alpha).sqrt(),
        Damping::None | Damping::MassProportional { .. } => 1.0,
    }
}

/// What one leapfrog pass reports to the ledger (W/m and J/m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KickPowers {
    /// Kinetic energy in the product form `½ v_{n−½}·M v_{n+½}` (only when asked for).
    pub kinetic: Real,
    /// Power of the damping forces at `v_{n−½}` and at `v_{n+½}` (negative when dissipating).
    pub damp_before: Real,
    /// See `damp_before`.
    pub damp_after: Real,
}

/// One leapfrog step of one element at a time, with its damping law: kick
/// `v_{n+½} = v_{n−½} + Δt M⁻¹ f_n` under the forces in the accumulators `force`/`gforce`
/// (internal forces included), zero the constrained components, then drift
/// `x_{n+1} = x_n + Δt v_{n+½}`. The element stage of a step calls [`Leapfrog::element`] as soon as
/// an element's forces are complete, so a step passes over the element arrays once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leapfrog {
    /// The step, s.
    pub dt: Real,
    /// Damping.
    pub damping: Damping,
    /// Sum the product-form kinetic energy.
    pub kinetic: bool,
}

impl Leapfrog {
    /// Kicks and drifts element `i` of the run `el`, and returns its terms of the kinetic
    /// energy and the damping powers (zero where the step does not ask for them). The stage adds
    /// them up in element order, so the sums are the same on any number of threads.
    #[inline(always)]
    pub(crate) fn element(&self, el: &mut ElementRun<'_>, i: usize) -> KickPowers {
        let mut out = KickPowers::default();
        let dt = self.dt;
        let (fc, g) = (el.force[i], el.gforce[i]);
        let (v0, fd0) = (el.v[i], el.fdot[i]);
        let (m, j, jinv) = (el.mass[i], el.inertia[i], el.inertia_inv[i]);
        let inv_m = el.inv_mass[i];
        let (mut v1, mut fd1) = match self.damping {
            Damping::None => (v0 + fc * (dt * inv_m), fd0 + g * jinv * dt),
            Damping::MassProportional { alpha } => {
                let (a, b) = (1.0 - 0.5 * alpha * dt, 1.0 / (1.0 + 0.5 * alpha * dt));
                (
                    (v0 * a + fc * (dt * inv_m)) * b,
                    (fd0 * a + g * jinv * dt) * b,
                )
            }
            Damping::Local { alpha } => {
                let fc = Vec2::new(local_damp(fc.x, v0.x, alpha), local_damp(fc.y, v0.y, alpha));
                let g = Mat2::new(
                    local_damp(g.m11, fd0.m11, alpha),
                    local_damp(g.m12, fd0.m12, alpha),
                    local_damp(g.m21, fd0.m21, alpha),
                    local_damp(g.m22, fd0.m22, alpha),
                );
                (v0 + fc * (dt * inv_m), fd0 + g * jinv * dt)
            }
        };
        mask_fixed(el.fixity[i], &mut v1, &mut fd1);
        if !matches!(self.damping, Damping::None) {
            // The damping force is whatever the kick did beyond the undamped forces.
            let dc = (v1 - v0) * (m / dt) - fc;
            let dg = (fd1 - fd0) * j / dt - g;
            out.damp_before = v0.dot(&dc) + ddot(&fd0, &dg);
            out.damp_after = v1.dot(&dc) + ddot(&fd1, &dg);
        }
        if self.kinetic {
            out.kinetic = 0.5 * m * v0.dot(&v1) + 0.5 * ddot(&fd0, &(fd1 * j));
        }
        el.v[i] = v1;
        el.fdot[i] = fd1;
        el.c[i] += v1 * dt;
        el.f[i] += fd1 * dt;
        out
    }
}

/// The local-damping reduction of one force component.
#[inline(always)]
pub(crate) fn local_damp(f: Real, v: Real, alpha: Real) -> Real {
    // `f ∓ α|f|` against the sign of v, unchanged at v = 0, written as a product with the sign
    // (±1 or 0, each product exact) so that it compiles to selects: the velocity signs of a
    // vibrating layer are random, and six unpredictable branches per element cost more than the
    // arithmetic.
    let sign = if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    };
    f - alpha * f.abs() * sign
}
