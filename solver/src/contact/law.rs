//! The contact force law and its parameters.
//!
//! At a contact point with penetration `d > 0` and tributary length `L` (m, per unit thickness):
//!
//! * normal force `f_n = (K_n / h) d L`, with `h` the mean size of the two elements (the paper's
//!   `K_n = 1e10 Pa` is read as a penalty in Pa: traction ≈ `K_n d / h`);
//! * tangential force from an incremental spring, `Δf_s = (K_s / h) L Δu_s`, capped by the Coulomb
//!   limit `|f_s| ≤ c L + μ f_n`.
//!
//! Our reading of the paper's interaction values: two faces that have stayed in touch since they
//! first met (the faces of a fresh crack, for example) interact with `c_i = 2 MPa`, `φ_i = 30°`; once
//! the pair has separated (no contact point left in some step), its cohesion and friction drop to the
//! near-zero separation values for good ("during separation, the interaction cohesion and friction
//! parameters will assume near-zero values"). Both sets are parameters, and so is how long a pair
//! must stay apart to count as separated (`separation_time`, default 0: one step).

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Contact parameters (the paper's §2.4 interaction values by default).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactParams {
    /// Normal interaction stiffness K_n, Pa (default: 1e10).
    pub normal_stiffness: Real,
    /// Shear interaction stiffness K_s, Pa (default: 1e10).
    pub shear_stiffness: Real,
    /// Interaction friction angle φ_i while in touch, degrees (default: 30).
    pub friction_deg: Real,
    /// Interaction cohesion c_i while in touch, Pa (default: 2e6).
    pub cohesion: Real,
    /// Friction angle after separation, degrees (default: 0, "near-zero").
    pub separation_friction_deg: Real,
    /// Cohesion after separation, Pa (default: 0, "near-zero").
    pub separation_cohesion: Real,
    /// How long a pair must stay out of touch to have separated, s (default: 0, the first step
    /// without a contact point). A pair that touches again within it keeps the in-touch values,
    /// so a vibration that parts two faces for a few steps does not take their cohesion.
    pub separation_time: Real,
    /// Verlet skin as a fraction of the smallest element size, − (default: 0.5).
    pub skin: Real,
    /// How the normal force is found (default: potential).
    pub method: ContactMethod,
}

/// The normal contact formulation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactMethod {
    /// Half-edges pressing on faces, each point a penalty spring `K_n d / h` ([`super::detect`]).
    /// Not conservative: a point's depth jumps when it changes face, and post-peak fragmenting
    /// runs gained energy until they diverged. Kept to compare with.
    HalfEdge,
    /// The gradient of an energy over the overlap of two polygons ([`super::potential`]),
    /// `p = K_n / 4` (the half-edge traction for squares), with two tangential springs at the
    /// ends of the contact; the normal force is conservative by construction (default).
    #[default]
    Potential,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            normal_stiffness: 1e10,
            shear_stiffness: 1e10,
            friction_deg: 30.0,
            cohesion: 2e6,
            separation_friction_deg: 0.0,
            separation_cohesion: 0.0,
            separation_time: 0.0,
            skin: 0.5,
            method: ContactMethod::Potential,
        }
    }
}

impl ContactParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), crate::validate::InvalidField> {
        use crate::validate::check;
        check(
            "normal_stiffness",
            self.normal_stiffness,
            |v| v > 0.0,
            "a positive stiffness in Pa",
        )?;
        check(
            "shear_stiffness",
            self.shear_stiffness,
            |v| v >= 0.0,
            "a stiffness >= 0 in Pa",
        )?;
        let angle = |v: Real| (0.0..90.0).contains(&v);
        check(
            "friction_deg",
            self.friction_deg,
            angle,
            "an angle in [0, 90) degrees",
        )?;
        check(
            "separation_friction_deg",
            self.separation_friction_deg,
            angle,
            "an angle in [0, 90) degrees",
        )?;
        check(
            "cohesion",
            self.cohesion,
            |v| v >= 0.0,
            "a cohesion >= 0 in Pa",
        )?;
        check(
            "separation_cohesion",
            self.separation_cohesion,
            |v| v >= 0.0,
            "a cohesion >= 0 in Pa",
        )?;
        check(
            "separation_time",
            self.separation_time,
            |v| v >= 0.0,
            "a time >= 0 in s",
        )?;
        check(
            "skin",
            self.skin,
            |v| v > 0.0 && v <= 2.0,
            "a fraction of the element size in (0, 2]",
        )
    }

    /// (cohesion Pa, friction coefficient) for a pair in the given state.
    pub fn strength(&self, state: PairState) -> (Real, Real) {
        match state {
            PairState::InTouch => (self.cohesion, self.friction_deg.to_radians().tan()),
            PairState::Separated => (
                self.separation_cohesion,
                self.separation_friction_deg.to_radians().tan(),
            ),
        }
    }
}

/// History of a contacting pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PairState {
    /// In touch continuously since the faces first met.
    InTouch,
    /// Has separated at least once.
    Separated,
}

/// Normal and tangential force of one contact point.
///
/// `kn`, `ks` are the point stiffnesses (N/m², already multiplied by the tributary length over h),
/// `shear_old` the tangential spring force of the previous step (N/m, on the first body along the
/// tangent), `slip` the tangential displacement of the first body relative to the second in this
/// step (m). Returns the new (normal, tangential) forces on the first body, N/m.
#[inline]
pub fn point_force(
    kn: Real,
    ks: Real,
    depth: Real,
    shear_old: Real,
    slip: Real,
    cohesion_force: Real,
    mu: Real,
) -> (Real, Real) {
    let fn_ = kn * depth;
    let trial = shear_old - ks * slip;
    let limit = cohesion_force + mu * fn_;
    let fs = trial.clamp(-limit, limit);
    (fn_, fs)
}
