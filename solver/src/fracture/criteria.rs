//! Failure criteria: when a mesh line (bond) breaks and when an element splits through its
//! centroid, from the peak strengths and the element's size factor `s(L)`.
//!
//! Signs: stresses are tension-positive in the code; the paper's compression-positive principal
//! stresses `σ1 ≥ σ3` are `σ1 = −σb`, `σ3 = −σa` of the tension-positive pair `σa ≥ σb`.

use crate::material::ucs;
use crate::math::{Mat2, Real, Vec2, perp};
use serde::{Deserialize, Serialize};

/// Peak strengths of the material that failure criteria use (before the size factor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeakStrengths {
    /// Cohesion c, Pa.
    pub cohesion: Real,
    /// Friction angle φ, radians.
    pub friction_rad: Real,
    /// Tensile strength T, Pa.
    pub tension: Real,
}

impl PeakStrengths {
    /// Unconfined compressive strength `S = 2c cos φ/(1 − sin φ)` (paper eq. 3 inverted), Pa.
    #[inline]
    pub fn ucs(&self) -> Real {
        let (sin, cos) = self.friction_rad.sin_cos();
        ucs(self.cohesion, sin, cos)
    }

    /// Passive coefficient `tan²(π/4 + φ/2) = (1 + sin φ)/(1 − sin φ)`.
    pub fn passive(&self) -> Real {
        (1.0 + self.friction_rad.sin()) / (1.0 - self.friction_rad.sin())
    }

    /// Friction coefficient μ = tan φ of the mesh-line criterion (paper eq. 1).
    pub fn friction_coefficient(&self) -> Real {
        self.friction_rad.tan()
    }
}

/// The centroid-failure limits of [`PeakStrengths`], with the trigonometry done once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitLimits {
    /// T, Pa.
    pub tension: Real,
    /// S = 2c cos φ/(1 − sin φ), Pa.
    pub ucs: Real,
    /// tan²(π/4 + φ/2).
    pub passive: Real,
    /// φ, radians.
    pub friction_rad: Real,
}

impl From<PeakStrengths> for SplitLimits {
    fn from(s: PeakStrengths) -> Self {
        Self {
            tension: s.tension,
            ucs: s.ucs(),
            passive: s.passive(),
            friction_rad: s.friction_rad,
        }
    }
}

/// Which criterion breaks a bond (failure along a mesh line).
///
/// The paper states `τ > c + μσ` (its eq. 1) for mesh lines and the tension cut-off `σ3 = T`
/// (eq. 4) for elements; its heading speaks of "Mohr–Coulomb/tension cut-off" criteria without
/// saying whether the cut-off also applies to mesh lines. Both readings are offered.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshLine {
    /// `|t_s| > c + μ max(σ_n, 0)` or `t_n > T`: Mohr–Coulomb in compression, friction-free
    /// cohesion in tension, and a tension cut-off at the tensile strength T.
    #[default]
    CutOff,
    /// `|t_s| > c + μ σ_n` with σ_n signed (compression positive): eq. 1 alone. The shear
    /// strength falls under tension, and a bond opens in pure tension at the apex `c/μ`.
    MohrCoulomb,
}

impl MeshLine {
    /// The peak (tensile limit, cohesion) of a bond before its size factor, Pa: the cut-off
    /// reading opens at T; eq. 1 alone opens in pure tension at the apex `c/μ`.
    pub fn peak_limits(&self, peak: &PeakStrengths) -> (Real, Real) {
        let c = peak.cohesion;
        match self {
            MeshLine::CutOff => (peak.tension, c),
            MeshLine::MohrCoulomb => (c / peak.friction_coefficient(), c),
        }
    }

    /// Whether tension lowers the shear strength (eq. 1 with signed σ_n).
    pub fn friction_in_tension(&self) -> bool {
        *self == MeshLine::MohrCoulomb
    }
}

/// How an element fails through its centroid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SplitMode {
    /// Mohr–Coulomb shear, eq. (2).
    Shear,
    /// Tension, eq. (4).
    Tension,
}

/// Centroid-failure check of one element (paper eqs. 2, 4) from its corotated stress `sigma`
/// (tension positive), that stress's principal values `(σa, σb)`, `σa ≥ σb` (computed once per
/// element by the element stage; see [`crate::material::principal_values`]), and its size factor.
/// Returns the mode and the two candidate split line directions in the corotated frame.
///
/// Shear: `σ1 > s S + σ3 tan²(π/4 + φ/2)` with the compression-positive `σ1 = −σb`, `σ3 = −σa`,
/// along a plane at `±(π/4 − φ/2)` from σ1. Tension: `σa > s T`, perpendicular to σa.
#[inline]
pub fn split_check(
    sigma: &Mat2,
    (sa, sb): (Real, Real),
    factor: Real,
    st: &SplitLimits,
) -> Option<(SplitMode, Vec2, Vec2)> {
    let tension = sa > factor * st.tension;
    let shear = -sb > factor * st.ucs + -sa * st.passive;
    if !(tension || shear) {
        return None;
    }
    // Directions only for the (rare) failing elements: σa at angle θ, σb perpendicular.
    let d = 0.5 * (sigma.m11 - sigma.m22);
    let theta = 0.5 * sigma.m12.atan2(d);
    let dir_b = perp(&Vec2::new(theta.cos(), theta.sin()));
    if tension {
        return Some((SplitMode::Tension, dir_b, dir_b));
    }
    let beta = std::f64::consts::FRAC_PI_4 - 0.5 * st.friction_rad;
    let rot = |a: Real| {
        Vec2::new(
            dir_b.x * a.cos() - dir_b.y * a.sin(),
            dir_b.x * a.sin() + dir_b.y * a.cos(),
        )
    };
    Some((SplitMode::Shear, rot(beta), rot(-beta)))
}
