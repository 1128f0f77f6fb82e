//! `indent-studies`: the study harness around `indent-solver`.
//!
//! What it is: everything around one simulation. A study file ([`study`]) names a base scene and
//! axes over dotted scene paths; expansion gives validated cases with stable ids and content
//! hashes; the runner ([`runner`]) runs them ([`case`]) on a rayon pool with progress and failure
//! isolation, each in its folder ([`case_dir`]: the files and the hash-keyed cache), with a typed
//! status ([`status`]), after guards against runaway input ([`guard`]); the results are aggregated with polars ([`results`]) into a report
//! ([`report`]) of figure sections, one module per figure kind ([`figures`]: check, tables,
//! SVG), and findings whose numbers are rendered from the results ([`findings`]). Built-in
//! studies ([`builtin`]) are embedded in the binary `indent`.
//!
//! What it is not: physics. The solver is used only through its public API (`Scene`,
//! `Simulation`, `Observer`).

pub mod builtin;
pub mod case;
pub mod case_dir;
pub mod figures;
pub mod findings;
pub mod frames;
pub mod guard;
pub mod hash;
pub mod markdown;
pub mod plan;
pub mod presets;
pub mod reference;
pub mod report;
pub mod results;
pub mod runner;
pub mod slurm;
pub mod status;
pub mod study;
