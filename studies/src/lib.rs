//! `indent-studies`: the study harness around `indent-solver`.
//!
//! What it is: everything around one simulation. A study file ([`study`]) names a base scene and
//! axes over dotted scene paths; expansion gives validated cases with stable ids and content
//! hashes; the runner ([`runner`]) runs them on a rayon pool with a hash-keyed cache, progress and
//! failure isolation, one folder per case ([`case`]); the results are aggregated with polars
//! ([`results`]) into tables and plotters figures ([`plots`]) that make a report ([`report`]).
//! Built-in studies ([`builtin`]) are embedded in the binary `indent`.
//!
//! What it is not: physics. The solver is used only through its public API (`Scene`,
//! `Simulation`, `Observer`).

pub mod builtin;
pub mod calibration;
pub mod case;
pub mod frames;
pub mod hash;
pub mod plots;
pub mod reference;
pub mod report;
pub mod results;
pub mod runner;
pub mod study;
