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
//!
//! Where things live, bottom layer first (a module uses only those above it in this list, except
//! that parameter types are shared):
//!
//! | module | what |
//! |---|---|
//! | [`math`], [`validate`], `parallel` | the scalar, vector and tensor aliases; the parameter error and its check; how a pass uses threads |
//! | [`geometry`], [`mesh`] | convex polygons, clipping; meshes (quadtree layer, test meshes) |
//! | [`element`] | the elements' state as a struct of arrays, their kinematics |
//! | [`nodes`] | the nodes of the conforming continuum: gather, scatter, lumped leapfrog, cracks |
//! | [`material`] | elastic and viscoplastic laws behind [`material::ConstitutiveLaw`] |
//! | [`bond`], [`boundary`] | the bond law on mesh lines; supports and dead loads |
//! | [`contact`] | broad phase, detection, force law, history, the contact manager |
//! | [`indenter`] | the rigid indenter |
//! | [`strength`], [`fracture`] | the size effect; failure criteria, topology of splits, the failure model |
//! | [`integrator`], [`energy`] | leapfrog with damping; the energy ledger |
//! | [`system`] | the assembly and its staged step |
//! | [`scene`], [`simulation`], [`observer`], [`status`] | one indentation case end to end |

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
pub mod nodes;
pub mod observer;
mod parallel;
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
pub use integrator::{Damping, IntegratorParams, StrainMeasure};
pub use material::{Elastic, ElementLaw, Plastic};
pub use mesh::Mesh;
pub use nodes::Nodes;
pub use scene::{Cells, Continuum, FarSide, Scene};
pub use simulation::{Outcome, Simulation};
pub use status::{Halt, Status};
pub use strength::{SizeEffect, SizeMeasure, SizeStrength};
pub use system::System;
pub use validate::InvalidField;
