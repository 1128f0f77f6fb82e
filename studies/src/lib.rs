//! `indent-studies`: the harness around `indent-solver`.
//!
//! For now it runs one case to an output folder ([`case`]), renders frames ([`frames`]) and holds
//! the smoke scene ([`smoke`]); grids, the parallel runner, polars aggregation, plots and
//! snapshot-tested reports arrive with the study-harness capability.

pub mod case;
pub mod frames;
pub mod smoke;
