//! Constitutive laws of the blocks.
//!
//! Sign convention: tension positive (solid mechanics). Stresses and strains are 2×2 symmetric
//! in-plane tensors; the out-of-plane stress of plane strain, `σ_zz = λ tr ε` for the elastic law, is
//! not needed by the in-plane equations and is reported only where a criterion uses it.

mod elastic;
mod plastic;

pub use elastic::Elastic;
pub use plastic::{
    Flow, Friction, Mode, Plastic, PlasticState, Principal, YieldLimits, prandtl_bearing_capacity,
    principal, principal_values, ucs,
};

use crate::math::{Mat2, Real};

/// A constitutive law as the element stage of a step sees it: one interface, so the stage's loop
/// has no branches on the material (it is monomorphised per law).
pub trait ConstitutiveLaw {
    /// Whether [`ConstitutiveLaw::advance`] reads the principal values of the trial stress (when
    /// false and no failure check needs them either, the element stage does not compute them).
    const NEEDS_PRINCIPAL: bool;

    /// The elastic constants.
    fn elastic(&self) -> &Elastic;

    /// The corotated stress at the end of a step of `dt` s (Pa, tension positive) for total
    /// corotated strain `strain`, given the trial stress `trial = C : (ε − εp)` of the current
    /// state and its principal values `(σa, σb)`; advances `state` (call once per element per
    /// step). `size_factor` is s(L) on the peak strengths.
    fn advance(
        &self,
        strain: &Mat2,
        trial: &Mat2,
        principal: (Real, Real),
        dt: Real,
        size_factor: Real,
        state: &mut PlasticState,
    ) -> Mat2;
}

impl ConstitutiveLaw for Elastic {
    const NEEDS_PRINCIPAL: bool = false;

    #[inline(always)]
    fn elastic(&self) -> &Elastic {
        self
    }

    /// Linear elasticity: the trial is the stress.
    #[inline(always)]
    fn advance(
        &self,
        _: &Mat2,
        trial: &Mat2,
        _: (Real, Real),
        _: Real,
        _: Real,
        _: &mut PlasticState,
    ) -> Mat2 {
        *trial
    }
}

/// The elastic–viscoplastic law: elastic constants plus the Mohr–Coulomb flow of [`Plastic`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticPlastic {
    /// Elastic constants.
    elastic: Elastic,
    /// Yield, flow and softening.
    plastic: Plastic,
    /// `plastic`'s friction trigonometry, computed once.
    friction: Friction,
}

impl ElasticPlastic {
    /// The law of `elastic` and `plastic`.
    pub fn new(elastic: Elastic, plastic: Plastic) -> Self {
        Self {
            elastic,
            plastic,
            friction: plastic.friction(),
        }
    }

    /// Yield, flow and softening.
    pub fn plastic(&self) -> &Plastic {
        &self.plastic
    }
}

impl ConstitutiveLaw for ElasticPlastic {
    const NEEDS_PRINCIPAL: bool = true;

    #[inline(always)]
    fn elastic(&self) -> &Elastic {
        &self.elastic
    }

    #[inline(always)]
    fn advance(
        &self,
        strain: &Mat2,
        trial: &Mat2,
        principal: (Real, Real),
        dt: Real,
        size_factor: Real,
        state: &mut PlasticState,
    ) -> Mat2 {
        self.plastic.update_with(
            &self.elastic,
            strain,
            trial,
            principal,
            (dt, size_factor),
            &self.friction,
            state,
        )
    }
}

/// The law of a system's elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElementLaw {
    /// Linear elastic.
    Elastic(Elastic),
    /// Elastic–viscoplastic Mohr–Coulomb with softening.
    ElasticPlastic(ElasticPlastic),
}

impl ElementLaw {
    /// The elastic constants.
    pub fn elastic(&self) -> &Elastic {
        match self {
            ElementLaw::Elastic(e) => e,
            ElementLaw::ElasticPlastic(l) => &l.elastic,
        }
    }
}
