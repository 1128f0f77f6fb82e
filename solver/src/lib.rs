//! `indent-solver`: a 2D plane-strain discrete-element solver for brittle solids that fragment
//! under a rigid indenter, in the DECICE family (deformable blocks, bonded mesh lines that can break,
//! penalty contact).
//!
//! What it is: the physics and numerics of one case — elements, bonds, boundary conditions, explicit
//! time integration, energy accounting — with no file or terminal I/O. What it is not: a study
//! runner; grids, caching, tables and plots live in the `indent-studies` crate.
//!
//! Units are SI throughout; quantities are per unit thickness (plane strain). Stresses are
//! tension-positive unless a doc comment says otherwise.

pub mod bond;
pub mod boundary;
pub mod contact;
pub mod element;
pub mod energy;
pub mod fracture;
pub mod geometry;
pub mod indenter;
pub mod integrator;
pub mod material;
pub mod math;
pub mod mesh;
pub mod observer;
pub mod scene;
pub mod simulation;
pub mod status;
pub mod strength;
pub mod system;
pub mod validate;

pub use bond::{BondParams, BondState, Bonds};
pub use boundary::{Boundary, Support};
pub use element::{ElementId, Elements};
pub use energy::Energies;
pub use fracture::{FailureParams, MeshLine, PeakStrengths};
pub use indenter::Indenter;
pub use integrator::{Damping, IntegratorParams};
pub use material::{Elastic, ElementLaw, Plastic};
pub use mesh::Mesh;
pub use scene::Scene;
pub use simulation::{Outcome, Simulation};
pub use status::{Halt, Status};
pub use strength::{SizeEffect, SizeMeasure, SizeStrength};
pub use system::System;
pub use validate::InvalidField;
