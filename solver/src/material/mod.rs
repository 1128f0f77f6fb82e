//! Constitutive laws of the blocks.
//!
//! Sign convention: tension positive (solid mechanics). Stresses and strains are 2×2 symmetric
//! in-plane tensors; the out-of-plane stress of plane strain, `σ_zz = λ tr ε` for the elastic law, is
//! not needed by the in-plane equations and is reported only where a criterion uses it.

mod elastic;
mod plastic;

pub use elastic::Elastic;
pub use plastic::{Flow, Mode, Plastic, PlasticState, Principal, Strength, principal};
