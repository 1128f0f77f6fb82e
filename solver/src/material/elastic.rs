//! Isotropic linear elasticity in plane strain.

use crate::math::{Mat2, Real};
use serde::{Deserialize, Serialize};

/// Isotropic linear elastic constants, plane strain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Elastic {
    /// Young's modulus E, Pa (default: 3.5e9, the paper's ice).
    pub young: Real,
    /// Poisson's ratio ν, − (default: 0.35).
    pub poisson: Real,
    /// Density ρ, kg/m³ (default: 917; the paper gives none).
    pub density: Real,
}

impl Default for Elastic {
    fn default() -> Self {
        Self {
            young: 3.5e9,
            poisson: 0.35,
            density: 917.0,
        }
    }
}

impl Elastic {
    /// Lamé's first parameter λ = Eν/((1+ν)(1−2ν)), Pa.
    pub fn lambda(&self) -> Real {
        self.young * self.poisson / ((1.0 + self.poisson) * (1.0 - 2.0 * self.poisson))
    }

    /// Shear modulus μ = E/(2(1+ν)), Pa.
    pub fn shear_modulus(&self) -> Real {
        self.young / (2.0 * (1.0 + self.poisson))
    }

    /// Plane-strain P-wave (constrained) modulus M = λ + 2μ, Pa.
    pub fn p_wave_modulus(&self) -> Real {
        self.lambda() + 2.0 * self.shear_modulus()
    }

    /// Plane-strain P-wave speed sqrt(M/ρ), m/s (2475 m/s for the paper's ice at ρ = 917).
    pub fn p_wave_speed(&self) -> Real {
        (self.p_wave_modulus() / self.density).sqrt()
    }

    /// Shear wave speed sqrt(μ/ρ), m/s (1189 m/s for the paper's ice).
    pub fn s_wave_speed(&self) -> Real {
        (self.shear_modulus() / self.density).sqrt()
    }

    /// Stress `σ = λ tr(ε) I + 2μ ε` for a symmetric in-plane strain, Pa.
    #[inline(always)]
    pub fn stress(&self, eps: &Mat2) -> Mat2 {
        let (l, m2) = (self.lambda(), 2.0 * self.shear_modulus());
        let tr = l * (eps.m11 + eps.m22);
        Mat2::new(
            tr + m2 * eps.m11,
            m2 * eps.m12,
            m2 * eps.m21,
            tr + m2 * eps.m22,
        )
    }

    /// Strain of a given in-plane stress under plane strain (inverse of [`Elastic::stress`]).
    pub fn strain(&self, sigma: &Mat2) -> Mat2 {
        let (l, mu) = (self.lambda(), self.shear_modulus());
        // tr σ = 2(λ + μ) tr ε
        let tr_eps = (sigma.m11 + sigma.m22) / (2.0 * (l + mu));
        (sigma - Mat2::identity() * (l * tr_eps)) / (2.0 * mu)
    }

    /// Checks the constants; the error names the field.
    pub fn validate(&self) -> Result<(), crate::validate::InvalidField> {
        use crate::validate::check;
        check("young", self.young, |v| v > 0.0, "a positive modulus in Pa")?;
        check(
            "poisson",
            self.poisson,
            |v| v > -1.0 && v < 0.5,
            "a ratio in (-1, 0.5)",
        )?;
        check(
            "density",
            self.density,
            |v| v > 0.0,
            "a positive density in kg/m^3",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's ice has plane-strain wave speeds c_p = 2475 m/s and c_s = 1189 m/s at ρ = 917
    /// (design reference values, to 1 m/s).
    #[test]
    fn ice_wave_speeds() {
        let ice = Elastic::default();
        assert!(
            (ice.p_wave_speed() - 2475.0).abs() < 1.0,
            "{}",
            ice.p_wave_speed()
        );
        assert!(
            (ice.s_wave_speed() - 1189.0).abs() < 1.0,
            "{}",
            ice.s_wave_speed()
        );
    }

    /// `strain` inverts `stress` to round-off.
    #[test]
    fn strain_inverts_stress() {
        let ice = Elastic::default();
        let eps = Mat2::new(1e-4, -3e-5, -3e-5, 2e-5);
        assert!((ice.strain(&ice.stress(&eps)) - eps).norm() < 1e-18);
    }
}
