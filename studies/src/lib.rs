//! `indent-studies`: the harness around `indent-solver`.
//!
//! For now it holds the built-in smoke scene; grids, the parallel runner, polars aggregation, plots
//! and snapshot-tested reports arrive with the study-harness capability.

pub mod case;
pub mod frames;
pub mod smoke;
