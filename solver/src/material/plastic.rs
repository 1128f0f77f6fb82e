//! Elastic–viscoplastic Mohr–Coulomb law with a tension cut-off and instantaneous softening
//! (the paper's §2.1–2.2), integrated implicitly in principal stress space.
//!
//! # Conventions
//!
//! * **Signs:** tension positive, as everywhere in the solver. The paper's σ1 ≥ σ3 are
//!   compression-positive principal stresses; here σa ≥ σb are the tension-positive *in-plane*
//!   principal stresses of the 2×2 symmetric corotated stress, so the paper's σ1 is −σb and its
//!   σ3 is −σa. The paper's unconfined compressive strength S (eq. 3 inverted) is
//!   `S = 2c cos φ/(1 − sin φ)` ([`Plastic::ucs`], 5.196 MPa at the peak values).
//! * **Plane strain:** the yield functions use the in-plane principal stresses only. The
//!   out-of-plane stress σzz never enters a criterion, so the plastic strain has no zz component
//!   and `σzz = λ tr(ε − εp)` ([`Plastic::sigma_zz`], for output only). Where σzz would be the
//!   extreme principal stress, the true 3D Mohr–Coulomb criterion would differ; the paper's
//!   two-dimensional criteria (its eqs. 2 and 4) are in-plane, and so is this law.
//! * **Strain:** small corotated strain `ε = U − I` in; the plastic strain `εp` is stored in the
//!   same corotated (material) frame, so the law is objective by construction.
//!
//! # Yield surfaces
//!
//! Linear in the principal stresses (σ1, σ2), taken without ordering so that the set is isotropic:
//!
//! * shear `F_s = (σ1 − σ2)/2 + (σ1 + σ2)/2 · sin φ − c cos φ` and its mirror with σ1 ↔ σ2 (for
//!   σ1 = σa ≥ σb = σ2 the mirror is the smaller of the two; it matters only at the apex
//!   `σ1 = σ2 = c cot φ` when the cut-off lies above it, and when a viscoplastic overstress
//!   crosses the principal ordering);
//! * tension cut-off `F_t = σ1 − T` and `σ2 − T` (biaxial tension: both are active at the
//!   cut-off apex `σ1 = σ2 = T`).
//!
//! Each is `F_i = a_i · σ − r_i` with a constant gradient `a_i` in principal space:
//! `a_s = ((1 + sin φ)/2, −(1 − sin φ)/2)`, `r_s = c cos φ`; `a_t = (1, 0)`, `r_t = T`.
//! The flow is associated (Koiter's rule at corners): `Δεp = Σ Δλ_i a_i` in principal space.
//!
//! # Softening
//!
//! The paper's strength loss is instantaneous: at the first step whose elastic trial violates the
//! peak surfaces, the state is marked softened and the residual parameters (c_r, φ_r, T_r, γ_r)
//! govern from then on, including the return of that very step. The peak cohesion and tension
//! are multiplied by the size-dependent `strength_scale` s ≥ 1; residual values are not.
//!
//! # Integration
//!
//! Trial stress `σ_tr = C : (ε − εp_old)`. For isotropic elasticity and surfaces linear in the
//! principal stresses, the return keeps the principal directions of the trial stress, so it is
//! done on the two principal values with the plane-strain elasticity in principal space
//! `C_p = [[λ+2μ, λ], [λ, λ+2μ]]` (valid because `εp_zz = 0`). For one active surface with
//! gradient a, the return moves the stress along `−C_p a` and changes the overstress at the rate
//! `H = a · C_p a` per unit multiplier.
//!
//! **Relaxation at fixed strain.** Perzyna's law `ε̇_vp = γ ⟨Φ(F/F0)⟩ ∂F/∂σ` at fixed total strain
//! gives `σ̇ = −C_p ε̇_vp = −γ Φ C_p a`, so `Ḟ = a · σ̇ = −γ H Φ(F/F0)`. In 1D (a = 1, H = E, Φ
//! linear) this is the classical `F = F_tr exp(−t/τ)` with `τ = F0/(γE)`; in our plane-strain form
//!
//! `F(t) = F_tr exp(−t/τ)`, `τ = F0/(γ H)`.
//!
//! For the shear surface `H_s = μ + (λ + μ) sin²φ`; for the cut-off `H_t = λ + 2μ`. For the paper's
//! ice (E = 3.5 GPa, ν = 0.35: λ = 3.0247 GPa, μ = 1.2963 GPa) at the peak φ = 30°,
//! `H_s = 2.3765 GPa`, and with γ = 1e-2 /s and the default F0 = c cos φ = 1.299 MPa,
//! `τ_s = 0.0547 s`; `H_t = 5.6173 GPa`, `τ_t = 0.0231 s`. At the residual φ_r = 3°,
//! `H_s = 1.3081 GPa`, `τ_s = 0.0993 s` (F0 is not softened).
//!
//! **Under a constant strain rate** (coaxial, one surface), `Ḟ = a · C_p ε̇ − γ H Φ(F/F0)`, so the
//! steady overstress solves `γ H Φ(F_ss/F0) = a · C_p ε̇`: `F_ss = τ a · C_p ε̇` for linear Φ and
//! `F_ss = F0 (a · C_p ε̇/(γ H))^{1/N}` for Φ = (F/F0)^N. With F0 of the order of the yield stress
//! and ε̇ ~ v/B = 0.1 /s the overstress is about `F0 ε̇/γ` ≈ 10 × F0: the rate effect dominates the
//! strength (pure shear at ε̇_xy = 0.1 /s: `a · C_p ε̇ = 2μ ε̇`, F_ss = 14.2 MPa ≈ 11 F0 for the
//! defaults). The paper does not give F0; it is [`Plastic::reference_stress`].
//!
//! **Update used here** (all unconditionally stable):
//!
//! * linear Φ, one active surface: the exact exponential `F_{n+1} = F_tr exp(−Δt/τ)`,
//!   `Δλ = (F_tr − F_{n+1})/H`. It is exact for relaxation at fixed strain, so the result does
//!   not depend on the time step;
//! * linear Φ, several active surfaces (corners, or a large overstress that violates three):
//!   backward Euler on the vector of overstresses, `(H_AA + D) Δλ_A = F_tr,A`, with
//!   `H_ij = a_i · C_p a_j` and `D = diag(H_ii/(exp(Δt/τ_i) − 1))`. This is backward Euler with each
//!   surface's fluidity fitted so that a lone surface gets exactly the exponential above; it makes
//!   the face and corner updates one problem, the unique minimiser of the strictly convex
//!   `½|σ − σ_tr|²_{C⁻¹} + Σ ½ k_i ⟨F_i(σ)⟩²` (`k_i = 1/D_ii`), so exactly one active set is
//!   consistent and the update is continuous across corner boundaries;
//! * power law Φ = (F/F0)^N (N ≥ 1): backward Euler, `F + γΔt H (F/F0)^N = F_tr`, solved by a scalar
//!   Newton iteration started from an upper bound of the root (monotone for this convex increasing
//!   residual). At corners, backward Euler for all surfaces at once: Newton's method with a line
//!   search on the equivalent strictly convex potential of the principal plastic increment (two
//!   unknowns), started from the best of the trial, the single-surface return and a
//!   rate-independent estimate (for steps long against τ);
//! * rate-independent (γ → ∞, [`Mode::RateIndependent`]): plain closest-point return mapping,
//!   `F_{n+1} = 0` on the active set (D = 0; the corner system is Koiter's 2×2).
//!
//! Active sets are enumerated (the set the trial violates first when it has several surfaces, then
//! single surfaces, then larger sets) and accepted only if consistent: every `Δλ_i ≥ 0` on the set
//! and every surface off the set satisfied after the return (otherwise the set is dropped and the
//! next one solved). The plastic increment is mapped back to the tensor
//! with the trial's principal directions, `Δεp = Δεp_1 n1⊗n1 + Δεp_2 n2⊗n2`, and the returned
//! stress is `C : (ε − εp_new)` exactly.

use crate::material::Elastic;
use crate::math::{Mat2, Real, Vec2};
use crate::validate::{InvalidField, check};
use serde::{Deserialize, Serialize};

/// Shape of the Perzyna overstress function Φ(F/F0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Flow {
    /// Φ = F/F0 (default): relaxation is exponential with τ = F0/(γ H).
    #[default]
    Linear,
    /// Φ = (F/F0)^N.
    Power {
        /// N, − (≥ 1).
        exponent: Real,
    },
}

/// How the plastic flow is integrated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Perzyna viscoplasticity (default): `ε̇_vp = γ ⟨Φ(F/F0)⟩ ∂F/∂σ`.
    #[default]
    Viscoplastic,
    /// The rate-independent limit γ → ∞: plain return mapping onto the yield surfaces
    /// (fluidity and flow are ignored). For classical limit-load checks.
    RateIndependent,
}

/// Parameters of the viscoplastic Mohr–Coulomb law with tension cut-off and softening.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Plastic {
    /// Peak cohesion c, Pa (default: 1.5e6, the paper's).
    pub cohesion: Real,
    /// Peak friction angle φ, degrees (default: 30, the paper's).
    pub friction_deg: Real,
    /// Peak tensile strength T of the cut-off, Pa (default: 0.5e6, the paper's).
    pub tension: Real,
    /// Residual cohesion c_r, Pa (default: 2, the paper's).
    pub residual_cohesion: Real,
    /// Residual friction angle φ_r, degrees (default: 3, the paper's).
    pub residual_friction_deg: Real,
    /// Residual tensile strength T_r, Pa (default: 1, the paper's).
    pub residual_tension: Real,
    /// Fluidity γ of the intact material, 1/s (default: 1e-2, the paper's).
    pub fluidity: Real,
    /// Fluidity γ_r after softening, 1/s (default: 1e-2, the paper's).
    pub residual_fluidity: Real,
    /// Reference stress F0 of the overstress function Φ(F/F0), Pa (default: 1.299e6 = c cos φ at
    /// the default peak values, the peak shear yield scale; it is not recomputed when c or φ
    /// change, and neither softening nor the strength scale alter it). The paper does not give it,
    /// and it controls the rate effect: the relaxation time is τ = F0/(γ H), and the steady
    /// overstress under a strain rate ε̇ is about F0 ε̇/γ, i.e. ten times F0 at ε̇ ~ v/B = 0.1 /s.
    pub reference_stress: Real,
    /// Shape of Φ (default: linear).
    pub flow: Flow,
    /// Viscoplastic (default) or rate-independent.
    pub mode: Mode,
    /// Instantaneous softening from peak to residual at first yield (default: true, the paper's).
    pub softening: bool,
}

impl Default for Plastic {
    fn default() -> Self {
        let (cohesion, friction_deg): (Real, Real) = (1.5e6, 30.0);
        Self {
            cohesion,
            friction_deg,
            tension: 0.5e6,
            residual_cohesion: 2.0,
            residual_friction_deg: 3.0,
            residual_tension: 1.0,
            fluidity: 1e-2,
            residual_fluidity: 1e-2,
            reference_stress: cohesion * friction_deg.to_radians().cos(),
            flow: Flow::Linear,
            mode: Mode::Viscoplastic,
            softening: true,
        }
    }
}

/// Plastic state of one element. Splitting copies it to both children.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlasticState {
    /// Plastic strain εp, symmetric, in the corotated frame of ε = U − I, − (no zz component).
    pub plastic_strain: Mat2,
    /// True once the element has yielded (the residual parameters then apply).
    pub softened: bool,
    /// Accumulated equivalent plastic strain `Σ sqrt(2/3 Δεp : Δεp)`, −.
    pub equivalent_plastic_strain: Real,
    /// Accumulated plastic dissipation per unit volume, J/m³: each return books `σ_new : Δεp`,
    /// the backward-Euler dissipation of the stress it ends on, so the stored energy
    /// `½ σ : (ε − εp)` plus this equals the trapezoidal work of the stresses the integrator
    /// applies to second order in the increment (`tests/material.rs`). (The elastic energy a
    /// return releases at fixed total strain, `½ (σ_tr + σ_new) : Δεp`, overcounts by
    /// `½ Δεp : C : Δεp` per return: first order, and 3–6% of the energy at the conforming
    /// continuum's steps.)
    pub dissipation: Real,
}

impl PlasticState {
    /// The elastic strain `ε − εp` for a total corotated strain ε.
    #[inline(always)]
    pub fn elastic_strain(&self, strain: &Mat2) -> Mat2 {
        strain - self.plastic_strain
    }
}

/// `(sin φ, cos φ)` of a law's peak and residual friction angles ([`Plastic::friction`]): the
/// element stage computes them once per law instead of once per element and step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Of the peak angle φ.
    pub peak: (Real, Real),
    /// Of the residual angle φ_r.
    pub residual: (Real, Real),
}

/// The yield parameters in force for one element (peak scaled by the strength scale, or residual).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YieldLimits {
    /// Cohesion c, Pa.
    pub cohesion: Real,
    /// sin φ, −.
    pub sin_friction: Real,
    /// cos φ, −.
    pub cos_friction: Real,
    /// Tension cut-off T, Pa.
    pub tension: Real,
    /// Fluidity γ, 1/s.
    pub fluidity: Real,
}

impl YieldLimits {
    /// Shear yield function `(σa − σb)/2 + (σa + σb)/2 · sin φ − c cos φ`, Pa, for principal stresses
    /// σa ≥ σb (tension positive; > 0 outside).
    #[inline(always)]
    pub fn shear(&self, major: Real, minor: Real) -> Real {
        0.5 * (major - minor) + 0.5 * (major + minor) * self.sin_friction
            - self.cohesion * self.cos_friction
    }

    /// Tension cut-off `σa − T`, Pa (> 0 outside).
    #[inline(always)]
    pub fn tension_cutoff(&self, major: Real) -> Real {
        major - self.tension
    }

    /// The governing yield function `max(F_s, F_t)` of an in-plane stress, Pa (> 0 outside).
    pub fn yield_function(&self, sigma: &Mat2) -> Real {
        let (major, minor) = principal_values(sigma);
        self.shear(major, minor).max(self.tension_cutoff(major))
    }

    /// Unconfined compressive strength `2c cos φ/(1 − sin φ)`, Pa.
    pub fn ucs(&self) -> Real {
        ucs(self.cohesion, self.sin_friction, self.cos_friction)
    }
}

/// Principal decomposition of a symmetric 2×2 tensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Principal {
    /// Major (most tensile) principal value σa.
    pub major: Real,
    /// Minor (most compressive) principal value σb ≤ σa.
    pub minor: Real,
    /// Unit direction of the major value; the minor one is its +90° turn.
    pub direction: Vec2,
}

/// Unconfined compressive strength `S = 2c cos φ/(1 − sin φ)` (the paper's eq. 3 inverted) of
/// cohesion `c` (Pa) and `sin φ`, `cos φ`, Pa. The one place it is computed.
#[inline]
pub fn ucs(cohesion: Real, sin_friction: Real, cos_friction: Real) -> Real {
    2.0 * cohesion * cos_friction / (1.0 - sin_friction)
}

/// In-plane principal values (σa, σb), σa ≥ σb, of the symmetric part of `t`.
#[inline(always)]
pub fn principal_values(t: &Mat2) -> (Real, Real) {
    let mean = 0.5 * (t.m11 + t.m22);
    let half = 0.5 * (t.m11 - t.m22);
    let off = 0.5 * (t.m12 + t.m21);
    let r = (half * half + off * off).sqrt();
    (mean + r, mean - r)
}

/// Principal values and the major direction of the symmetric part of `t`.
pub fn principal(t: &Mat2) -> Principal {
    let (major, minor) = principal_values(t);
    let half = 0.5 * (t.m11 - t.m22);
    let off = 0.5 * (t.m12 + t.m21);
    let r = 0.5 * (major - minor);
    // Eigenvector of the major value from whichever row is better conditioned.
    let v = if half >= 0.0 {
        Vec2::new(r + half, off)
    } else {
        Vec2::new(off, r - half)
    };
    let n = v.norm();
    let direction = if n > 0.0 { v / n } else { Vec2::new(1.0, 0.0) };
    Principal {
        major,
        minor,
        direction,
    }
}

/// `x^n`, with the much cheaper `powi` for integer exponents.
#[inline(always)]
fn pow(x: Real, n: Real) -> Real {
    if n == n.round() && n.abs() <= 64.0 {
        x.powi(n as i32)
    } else {
        x.powf(n)
    }
}

/// `x > 0` (false for NaN).
#[inline(always)]
fn positive(x: Real) -> bool {
    x > 0.0
}

/// Number of yield surfaces in principal space: shear, mirrored shear, cut-off on σ1, on σ2.
const NS: usize = 4;

/// The surfaces `F_i = a_i · σ − r_i` in principal space with their elastic couplings.
struct Surfaces {
    /// Gradients a_i.
    a: [[Real; 2]; NS],
    /// Offsets r_i, Pa.
    r: [Real; NS],
    /// `H_ij = a_i · C_p a_j`, Pa.
    h: [[Real; NS]; NS],
}

impl Surfaces {
    fn new(s: &YieldLimits, m: Real, l: Real) -> Self {
        let (p, q) = (0.5 * (1.0 + s.sin_friction), 0.5 * (1.0 - s.sin_friction));
        let a = [[p, -q], [-q, p], [1.0, 0.0], [0.0, 1.0]];
        let k = s.cohesion * s.cos_friction;
        let r = [k, k, s.tension, s.tension];
        let ca = a.map(|g| [m * g[0] + l * g[1], l * g[0] + m * g[1]]);
        let mut h = [[0.0; NS]; NS];
        for i in 0..NS {
            for j in 0..NS {
                h[i][j] = a[i][0] * ca[j][0] + a[i][1] * ca[j][1];
            }
        }
        Self { a, r, h }
    }

    #[inline(always)]
    fn values(&self, sig: [Real; 2]) -> [Real; NS] {
        std::array::from_fn(|i| self.a[i][0] * sig[0] + self.a[i][1] * sig[1] - self.r[i])
    }

    /// Plastic strain increment `Σ Δλ_i a_i` in principal space.
    fn plastic_increment(&self, dl: &[Real; NS]) -> [Real; 2] {
        let mut e = [0.0; 2];
        for (d, a) in dl.iter().zip(&self.a) {
            e[0] += d * a[0];
            e[1] += d * a[1];
        }
        e
    }

    /// How far a candidate return with multipliers `dl` on the set `mask` is from consistency,
    /// Pa: the largest negative `Δλ_i H_ii` on the set and the largest overstress off it.
    fn violation(&self, mask: usize, dl: &[Real; NS], f_tr: &[Real; NS]) -> Real {
        let mut v: Real = 0.0;
        for j in 0..NS {
            if mask & (1 << j) != 0 {
                v = v.max(-dl[j] * self.h[j][j]);
            } else {
                let f = f_tr[j] - (0..NS).map(|i| self.h[j][i] * dl[i]).sum::<Real>();
                v = v.max(f);
            }
        }
        v
    }
}

/// Solves the dense `n×n` system `a x = b` (n ≤ 4) by Gaussian elimination with partial pivoting;
/// `None` if singular relative to `scale`.
fn solve_small(
    mut a: [[Real; NS]; NS],
    mut b: [Real; NS],
    n: usize,
    scale: Real,
) -> Option<[Real; NS]> {
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if !positive(a[p][k].abs() - 1e-12 * scale) {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (pivot, bk) = (a[k], b[k]);
        for (row, bi) in a[k + 1..n].iter_mut().zip(&mut b[k + 1..n]) {
            let f = row[k] / pivot[k];
            for (x, y) in row[k..n].iter_mut().zip(&pivot[k..n]) {
                *x -= f * y;
            }
            *bi -= f * bk;
        }
    }
    let mut x = [0.0; NS];
    for k in (0..n).rev() {
        let s: Real = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    Some(x)
}

/// How the multipliers of one return are found.
#[derive(Clone, Copy)]
enum Law {
    /// Linear Φ (exponential / fitted backward Euler) or rate-independent: `D_ii` and the decay
    /// `1 − exp(−Δt/τ_i)` per surface.
    Linear { d: [Real; NS], decay: [Real; NS] },
    /// Power law, backward Euler: `γΔt`, F0, N.
    Power { gdt: Real, f0: Real, n: Real },
}

impl Plastic {
    /// Unconfined compressive strength at the peak values `S = 2c cos φ/(1 − sin φ)`, Pa
    /// (5.196e6 at the defaults; the paper's eq. 3 inverted).
    pub fn ucs(&self) -> Real {
        self.limits(1.0, false).ucs()
    }

    /// The parameters in force: peak c and T times `strength_scale` before softening, residual
    /// (unscaled) after.
    pub fn limits(&self, strength_scale: Real, softened: bool) -> YieldLimits {
        self.limits_with(strength_scale, softened, &self.friction())
    }

    /// `(sin φ, cos φ)` of the peak and the residual friction angle, for
    /// [`Plastic::update_with`].
    pub fn friction(&self) -> Friction {
        Friction {
            peak: self.friction_deg.to_radians().sin_cos(),
            residual: self.residual_friction_deg.to_radians().sin_cos(),
        }
    }

    /// [`Plastic::limits`] with the trigonometry of the friction angles given.
    #[inline(always)]
    fn limits_with(
        &self,
        strength_scale: Real,
        softened: bool,
        friction: &Friction,
    ) -> YieldLimits {
        let (c, (sin_friction, cos_friction), t, g) = if softened {
            (
                self.residual_cohesion,
                friction.residual,
                self.residual_tension,
                self.residual_fluidity,
            )
        } else {
            (
                self.cohesion * strength_scale,
                friction.peak,
                self.tension * strength_scale,
                self.fluidity,
            )
        };
        YieldLimits {
            cohesion: c,
            sin_friction,
            cos_friction,
            tension: t,
            fluidity: g,
        }
    }

    /// Out-of-plane stress of plane strain `σzz = λ tr(ε − εp)`, Pa (for output; no criterion
    /// uses it).
    pub fn sigma_zz(&self, elastic: &Elastic, strain: &Mat2, state: &PlasticState) -> Real {
        elastic.lambda() * state.elastic_strain(strain).trace()
    }

    /// Stress update of one element for one time step.
    ///
    /// `strain` is the total corotated small strain ε = U − I (symmetric), `dt` the step (s),
    /// `strength_scale` s ≥ 1 the size factor on the peak c and T. Returns the corotated stress
    /// (Pa, tension positive), always equal to `C : (ε − εp_new)`, and advances `state`: call it
    /// exactly once per element per step (a force evaluation that does not advance time must use
    /// `elastic.stress(&state.elastic_strain(ε))` instead). Elastic steps return `C : (ε − εp)`
    /// exactly and leave the state untouched. In viscoplastic mode `dt ≤ 0` gives no flow (the
    /// softening switch still happens); the rate-independent mode ignores `dt`.
    pub fn update(
        &self,
        elastic: &Elastic,
        strain: &Mat2,
        dt: Real,
        strength_scale: Real,
        state: &mut PlasticState,
    ) -> Mat2 {
        let trial = elastic.stress(&state.elastic_strain(strain));
        let principal = principal_values(&trial);
        self.update_from_trial(
            elastic,
            strain,
            &trial,
            principal,
            dt,
            strength_scale,
            state,
        )
    }

    /// As [`Plastic::update`], given the trial stress `trial = C : (ε − εp)` of the current state
    /// and its principal values `(σa, σb)` (the element stage computes both once and shares them
    /// with the failure criteria).
    #[allow(clippy::too_many_arguments)]
    pub fn update_from_trial(
        &self,
        elastic: &Elastic,
        strain: &Mat2,
        trial: &Mat2,
        principal: (Real, Real),
        dt: Real,
        strength_scale: Real,
        state: &mut PlasticState,
    ) -> Mat2 {
        let friction = self.friction();
        self.update_with(
            elastic,
            strain,
            trial,
            principal,
            (dt, strength_scale),
            &friction,
            state,
        )
    }

    /// As [`Plastic::update_from_trial`], with the friction trigonometry [`Plastic::friction`]
    /// computed once for all elements; `(dt, strength_scale)` as there.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn update_with(
        &self,
        elastic: &Elastic,
        strain: &Mat2,
        trial: &Mat2,
        (major, minor): (Real, Real),
        (dt, strength_scale): (Real, Real),
        friction: &Friction,
        state: &mut PlasticState,
    ) -> Mat2 {
        let trial = *trial;
        let mut strength = self.limits_with(strength_scale, state.softened, friction);
        if strength.shear(major, minor) <= 0.0 && strength.tension_cutoff(major) <= 0.0 {
            return trial;
        }
        if self.softening && !state.softened {
            state.softened = true;
            strength = self.limits_with(strength_scale, true, friction);
            if strength.shear(major, minor) <= 0.0 && strength.tension_cutoff(major) <= 0.0 {
                return trial;
            }
        }
        let (m, l) = (elastic.p_wave_modulus(), elastic.lambda());
        let surfaces = Surfaces::new(&strength, m, l);
        let sig_tr = [major, minor];
        let f_tr = surfaces.values(sig_tr);
        let law = match (self.mode, self.flow) {
            (Mode::RateIndependent, _) => Law::Linear {
                d: [0.0; NS],
                decay: [1.0; NS],
            },
            (Mode::Viscoplastic, _) if !positive(dt) => return trial,
            (Mode::Viscoplastic, Flow::Linear) => {
                let mut d = [0.0; NS];
                let mut decay = [0.0; NS];
                for i in 0..NS {
                    let h = surfaces.h[i][i];
                    // Δt/τ_i with τ_i = F0/(γ H_ii).
                    let x = strength.fluidity * h * dt / self.reference_stress;
                    d[i] = h / x.exp_m1();
                    decay[i] = -(-x).exp_m1();
                }
                Law::Linear { d, decay }
            }
            (Mode::Viscoplastic, Flow::Power { exponent }) => Law::Power {
                // Capped where the step is rate-independent to round-off, against overflow.
                gdt: (strength.fluidity * dt).min(1e100),
                f0: self.reference_stress,
                n: exponent,
            },
        };
        let scale = major.abs() + minor.abs() + surfaces.r.iter().fold(0.0, |a: Real, &b| a.max(b));
        let e = return_map(&surfaces, law, &f_tr, scale, (m, l));

        // Back to the tensor with the trial's principal directions.
        let n1 = principal(&trial).direction;
        let n2 = Vec2::new(-n1.y, n1.x);
        let d_eps = crate::math::outer(&n1, &n1) * e[0] + crate::math::outer(&n2, &n2) * e[1];
        let sig_new = [
            sig_tr[0] - (m * e[0] + l * e[1]),
            sig_tr[1] - (l * e[0] + m * e[1]),
        ];
        state.plastic_strain += d_eps;
        state.equivalent_plastic_strain += ((2.0 / 3.0) * (e[0] * e[0] + e[1] * e[1])).sqrt();
        state.dissipation += sig_new[0] * e[0] + sig_new[1] * e[1];
        elastic.stress(&state.elastic_strain(strain))
    }

    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidField> {
        check(
            "cohesion",
            self.cohesion,
            |v| v >= 0.0,
            "a cohesion >= 0 in Pa",
        )?;
        check(
            "friction_deg",
            self.friction_deg,
            |v| (0.0..90.0).contains(&v),
            "an angle in [0, 90) degrees",
        )?;
        check(
            "tension",
            self.tension,
            |v| v >= 0.0,
            "a tensile strength >= 0 in Pa",
        )?;
        check(
            "residual_cohesion",
            self.residual_cohesion,
            |v| v >= 0.0,
            "a cohesion >= 0 in Pa",
        )?;
        check(
            "residual_friction_deg",
            self.residual_friction_deg,
            |v| (0.0..90.0).contains(&v),
            "an angle in [0, 90) degrees",
        )?;
        check(
            "residual_tension",
            self.residual_tension,
            |v| v >= 0.0,
            "a tensile strength >= 0 in Pa",
        )?;
        check(
            "fluidity",
            self.fluidity,
            |v| v > 0.0,
            "a positive fluidity in 1/s",
        )?;
        check(
            "residual_fluidity",
            self.residual_fluidity,
            |v| v > 0.0,
            "a positive fluidity in 1/s",
        )?;
        check(
            "reference_stress",
            self.reference_stress,
            |v| v > 0.0,
            "a positive stress in Pa",
        )?;
        if let Flow::Power { exponent } = self.flow {
            check("flow.exponent", exponent, |v| v >= 1.0, "an exponent >= 1")?;
        }
        Ok(())
    }
}

/// Finds the principal plastic strain increment of one return.
fn return_map(
    s: &Surfaces,
    law: Law,
    f_tr: &[Real; NS],
    scale: Real,
    moduli: (Real, Real),
) -> [Real; 2] {
    let tol = 1e-12 * scale;
    let (dl, consistent) = multipliers(s, law, f_tr, tol);
    match law {
        Law::Power { gdt, f0, n } if !consistent => {
            // No single surface is consistent: backward Euler on all surfaces at once, started
            // from the best of the trial, the best single-surface return and (for steps long
            // against the relaxation time) the rate-independent return with each active
            // overstress set to its estimate F0 (Δλ/γΔt)^{1/N}.
            let ri = Law::Linear {
                d: [0.0; NS],
                decay: [1.0; NS],
            };
            let (dl_ri, _) = multipliers(s, ri, f_tr, tol);
            let stiff = stiff_start(s, &dl_ri, f_tr, (gdt, f0, n), moduli);
            let starts = [[0.0; 2], s.plastic_increment(&dl), stiff];
            power_corner(s, (gdt, f0, n), f_tr, &starts, moduli)
        }
        _ => s.plastic_increment(&dl),
    }
}

/// Multipliers of the first consistent active set, and whether one was found (otherwise the
/// least inconsistent). Power law: single surfaces only.
fn multipliers(s: &Surfaces, law: Law, f_tr: &[Real; NS], tol: Real) -> ([Real; NS], bool) {
    let violated: usize = (0..NS).filter(|&i| f_tr[i] > 0.0).map(|i| 1 << i).sum();
    let mut best = ([0.0; NS], Real::INFINITY);
    let mut consistent = |mask: usize| {
        let dl = solve_set(s, law, mask, f_tr)?;
        let v = s.violation(mask, &dl, f_tr);
        if v < best.1 {
            best = (dl, v);
        }
        (v <= tol).then_some(dl)
    };
    // The set the trial violates is tried first when it has several surfaces: for a small
    // viscoplastic step it is the answer, and it often is at a rate-independent corner.
    if violated.count_ones() > 1
        && let Some(dl) = consistent(violated)
    {
        return (dl, true);
    }
    // Then single surfaces, then larger sets; only sets with a violated surface can be active.
    let largest = if matches!(law, Law::Power { .. }) {
        1
    } else {
        NS as u32
    };
    for size in 1..=largest {
        for mask in 1..(1usize << NS) {
            if mask.count_ones() != size || mask & violated == 0 || (size > 1 && mask == violated) {
                continue;
            }
            if let Some(dl) = consistent(mask) {
                return (dl, true);
            }
        }
    }
    (best.0, false)
}

/// Start for the power-law corner when the step is long against the relaxation time: the
/// rate-independent multipliers `dl` give each active overstress `F̂_i = F0 (Δλ_i/γΔt)^{1/N}`, and
/// the increment e is set so that `F_i(e) = F̂_i` on the (one or two) active surfaces.
fn stiff_start(
    s: &Surfaces,
    dl: &[Real; NS],
    f_tr: &[Real; NS],
    (gdt, f0, n): (Real, Real, Real),
    (m, l): (Real, Real),
) -> [Real; 2] {
    let active: Vec<usize> = (0..NS).filter(|&i| dl[i] > 0.0).collect();
    let target = |i: usize| f_tr[i] - f0 * pow(dl[i] / gdt, 1.0 / n);
    match active[..] {
        [i] => {
            let x = target(i) / s.h[i][i];
            [x * s.a[i][0], x * s.a[i][1]]
        }
        [i, j] => {
            // b·e = target with b = C_p a, for both surfaces.
            let bi = [m * s.a[i][0] + l * s.a[i][1], l * s.a[i][0] + m * s.a[i][1]];
            let bj = [m * s.a[j][0] + l * s.a[j][1], l * s.a[j][0] + m * s.a[j][1]];
            let det = bi[0] * bj[1] - bi[1] * bj[0];
            let (ti, tj) = (target(i), target(j));
            [
                (ti * bj[1] - tj * bi[1]) / det,
                (bi[0] * tj - bj[0] * ti) / det,
            ]
        }
        _ => [0.0; 2],
    }
}

/// Multipliers of the active set `mask`, or `None` if its system is singular.
fn solve_set(s: &Surfaces, law: Law, mask: usize, f_tr: &[Real; NS]) -> Option<[Real; NS]> {
    let mut members = [0usize; NS];
    let mut count = 0;
    for i in (0..NS).filter(|i| mask & (1 << i) != 0) {
        members[count] = i;
        count += 1;
    }
    let idx = &members[..count];
    let mut dl = [0.0; NS];
    match law {
        Law::Linear { d, decay } => {
            if let [i] = idx[..] {
                // Exact exponential relaxation of a lone overstress,
                // Δλ = F_tr (1 − exp(−Δt/τ))/H (decay = 1: rate-independent).
                dl[i] = f_tr[i] * decay[i] / s.h[i][i];
                return Some(dl);
            }
            let n = idx.len();
            let mut a = [[0.0; NS]; NS];
            let mut b = [0.0; NS];
            let mut scale: Real = 0.0;
            for (p, &i) in idx.iter().enumerate() {
                for (q, &j) in idx.iter().enumerate() {
                    a[p][q] = s.h[i][j];
                }
                a[p][p] += d[i];
                b[p] = f_tr[i];
                scale = scale.max(a[p][p].abs());
            }
            let x = solve_small(a, b, n, scale)?;
            for (p, &i) in idx.iter().enumerate() {
                dl[i] = x[p];
            }
            Some(dl)
        }
        Law::Power { gdt, f0, n } => {
            let [i] = idx[..] else {
                return None;
            };
            let f = power_single(f_tr[i], gdt * s.h[i][i], f0, n);
            // Δλ = γΔt Φ(F_{n+1}) (= (F_tr − F_{n+1})/H at the root, without the cancellation).
            dl[i] = gdt * pow(f / f0, n);
            Some(dl)
        }
    }
}

/// Root of `F + A (F/F0)^N = F_tr` for `F_tr > 0`, `A ≥ 0`, N ≥ 1 (backward Euler of one surface).
fn power_single(f_tr: Real, a: Real, f0: Real, n: Real) -> Real {
    if !positive(f_tr) || !positive(a) {
        return f_tr;
    }
    // Both are upper bounds of the root; from above, Newton on this convex increasing residual
    // decreases monotonically to it.
    let mut f = f_tr.min(f0 * pow(f_tr / a, 1.0 / n));
    for _ in 0..100 {
        let x = f / f0;
        let r = f + a * pow(x, n) - f_tr;
        let dr = 1.0 + a * n * pow(x, n - 1.0) / f0;
        let step = r / dr;
        f = (f - step).max(0.0);
        // Relative to F itself: Δλ = γΔt Φ(F) needs F to full precision even when F ≪ F_tr.
        if step.abs() <= 1e-15 * f {
            break;
        }
    }
    f
}

/// Backward Euler of the power law with all surfaces at once. The principal plastic increment e
/// minimises the strictly convex
/// `Π(e) = ½ e·C_p e + γΔt F0/(N+1) Σ ⟨F_i(e)/F0⟩^{N+1}`, `F_i(e) = F_i,tr − a_i·C_p e`
/// (stationarity: `e = γΔt Σ Φ(F_i/F0) a_i`), found by Newton's method with a backtracking line
/// search from the start of lowest Π. Working in e rather than in σ keeps a small increment to full relative
/// precision, and no flow-rule evaluation amplifies the round-off of a tiny F at a huge γΔt.
fn power_corner(
    s: &Surfaces,
    (gdt, f0, n): (Real, Real, Real),
    f_tr: &[Real; NS],
    starts: &[[Real; 2]],
    (m, l): (Real, Real),
) -> [Real; 2] {
    let cp = |v: [Real; 2]| [m * v[0] + l * v[1], l * v[0] + m * v[1]];
    let b: [[Real; 2]; NS] = std::array::from_fn(|i| cp(s.a[i]));
    let overstress = |e: [Real; 2]| -> [Real; NS] {
        std::array::from_fn(|i| f_tr[i] - (b[i][0] * e[0] + b[i][1] * e[1]))
    };
    let pot = |e: [Real; 2]| {
        let ce = cp(e);
        0.5 * (e[0] * ce[0] + e[1] * ce[1])
            + overstress(e)
                .iter()
                .map(|&fi| gdt * f0 / (n + 1.0) * pow(fi.max(0.0) / f0, n + 1.0))
                .sum::<Real>()
    };
    // Gradient of Π (a stress) and its Hessian.
    let grad = |e: [Real; 2]| {
        let mut g = cp(e);
        let mut hs = [[m, l], [l, m]];
        for (bi, fi) in b.iter().zip(overstress(e)) {
            if fi > 0.0 {
                let x = fi / f0;
                let phi = gdt * pow(x, n);
                let dphi = gdt * n * pow(x, n - 1.0) / f0;
                g[0] -= phi * bi[0];
                g[1] -= phi * bi[1];
                hs[0][0] += dphi * bi[0] * bi[0];
                hs[0][1] += dphi * bi[0] * bi[1];
                hs[1][0] += dphi * bi[1] * bi[0];
                hs[1][1] += dphi * bi[1] * bi[1];
            }
        }
        (g, hs)
    };
    let mut e = [0.0; 2];
    let mut lowest = Real::INFINITY;
    for &start in starts {
        let p = pot(start);
        if p.is_finite() && p < lowest {
            (e, lowest) = (start, p);
        }
    }
    let (mut g, mut hs) = grad(e);
    for _ in 0..60 {
        let det = hs[0][0] * hs[1][1] - hs[0][1] * hs[1][0];
        let dx = [
            -(hs[1][1] * g[0] - hs[0][1] * g[1]) / det,
            -(hs[0][0] * g[1] - hs[1][0] * g[0]) / det,
        ];
        if !(dx[0].is_finite() && dx[1].is_finite()) {
            break;
        }
        let full = [e[0] + dx[0], e[1] + dx[1]];
        if dx[0].abs() + dx[1].abs() <= 1e-14 * (full[0].abs() + full[1].abs()) {
            e = full;
            break;
        }
        // The full step is taken if it lowers Π or the gradient (near the minimum, Π's decrease
        // falls below its round-off while the gradient still converges quadratically); otherwise
        // backtrack on Π (Armijo).
        let (g_full, h_full) = grad(full);
        let slope = g[0] * dx[0] + g[1] * dx[1];
        let p0 = pot(e);
        if pot(full) <= p0 + 1e-4 * slope || g_full[0].hypot(g_full[1]) < g[0].hypot(g[1]) {
            (e, g, hs) = (full, g_full, h_full);
            continue;
        }
        let mut t = 0.5;
        let mut next = [e[0] + t * dx[0], e[1] + t * dx[1]];
        while pot(next) > p0 + 1e-4 * t * slope && t > 1e-12 {
            t *= 0.5;
            next = [e[0] + t * dx[0], e[1] + t * dx[1]];
        }
        e = next;
        (g, hs) = grad(e);
    }
    e
}

/// Prandtl's bearing capacity `c N_c` (Pa) of a weightless Mohr–Coulomb half-space under a strip
/// punch, for cohesion `c` (Pa) and friction angle `phi_deg` (degrees): `N_c = (N_q − 1) cot φ`,
/// `N_q = e^{π tan φ} tan²(45° + φ/2)`, and its limit `(2 + π) c` at φ = 0 (Tresca). Smooth and
/// rough punches agree for the weightless half-space. For the paper's c = 1.5 MPa and φ = 30°,
/// 45.2 MPa.
pub fn prandtl_bearing_capacity(c: Real, phi_deg: Real) -> Real {
    if phi_deg.abs() < 1e-9 {
        return (2.0 + std::f64::consts::PI) * c;
    }
    let phi = phi_deg.to_radians();
    let nq = (std::f64::consts::PI * phi.tan()).exp()
        * (std::f64::consts::FRAC_PI_4 + 0.5 * phi).tan().powi(2);
    c * (nq - 1.0) / phi.tan()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default reference stress is c cos φ = 1.299e6 Pa and the peak UCS is 5.196e6 Pa
    /// (design reference values, to 1 kPa).
    #[test]
    fn material_defaults() {
        let p = Plastic::default();
        assert!((p.reference_stress - 1.299038e6).abs() < 1.0);
        assert!((p.ucs() - 5.196152e6).abs() < 1e3, "{}", p.ucs());
        assert!(p.validate().is_ok());
    }

    /// `validate` names the offending field.
    #[test]
    fn material_validate_names_field() {
        let p = Plastic {
            residual_fluidity: 0.0,
            ..Plastic::default()
        };
        assert_eq!(
            p.validate().map_err(|e| e.field),
            Err("residual_fluidity".to_string())
        );
        let p = Plastic {
            flow: Flow::Power { exponent: 0.5 },
            ..Plastic::default()
        };
        assert_eq!(
            p.validate().map_err(|e| e.field),
            Err("flow.exponent".to_string())
        );
    }

    /// The couplings are `H_s = μ + (λ+μ) sin²φ` (2.3765e9 Pa for the paper's ice at 30°) and
    /// `H_t = λ + 2μ`, to 1e-12 relative; the shear relaxation time is τ = 0.0547 s.
    #[test]
    fn material_couplings() {
        let e = Elastic::default();
        let p = Plastic::default();
        let st = p.limits(1.0, false);
        let s = Surfaces::new(&st, e.p_wave_modulus(), e.lambda());
        let (l, mu) = (e.lambda(), e.shear_modulus());
        let hs = mu + (l + mu) * st.sin_friction.powi(2);
        assert!((s.h[0][0] - hs).abs() < 1e-12 * hs && (s.h[1][1] - hs).abs() < 1e-12 * hs);
        assert!((s.h[2][2] - e.p_wave_modulus()).abs() < 1e-3);
        assert!((hs - 2.3765e9).abs() < 1e5, "{hs}");
        let tau = p.reference_stress / (p.fluidity * hs);
        assert!((tau - 0.05466).abs() < 1e-5, "{tau}");
    }

    /// Principal decomposition: σa ≥ σb, the direction is an eigenvector (to 1e-12 relative).
    #[test]
    fn material_principal() {
        for t in [
            Mat2::new(3.0, 1.0, 1.0, -2.0),
            Mat2::new(-3.0, 0.5, 0.5, 2.0),
            Mat2::new(1.0, 0.0, 0.0, 1.0),
            Mat2::new(0.0, -2.0, -2.0, 0.0),
        ] {
            let p = principal(&t);
            assert!(p.major >= p.minor);
            let r = t * p.direction - p.direction * p.major;
            assert!(r.norm() < 1e-12 * t.norm(), "{t} {p:?}");
        }
    }
}
