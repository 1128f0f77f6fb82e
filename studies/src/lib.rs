//! `indent-studies`: the study harness around `indent-solver`.
//!
//! What it is: everything around one simulation. A study file ([`study`]) names a base scene and
//! axes over dotted scene paths; expansion gives validated cases with stable ids and content
//! hashes; the runner ([`runner`]) runs them ([`case`]) on a rayon pool with progress and failure
//! isolation, each in its folder ([`case_dir`]: the files and the hash-keyed cache), with a typed
//! status ([`status`]), after guards against runaway input ([`guard`]); the results are
//! aggregated with polars ([`results`]) into a report ([`report`]) of figure sections, one module
//! per figure kind ([`figures`]: tables, SVG), and findings whose numbers are rendered from the
//! results ([`findings`]). Built-in studies ([`builtin`]) are embedded in the binary `indent`.
//!
//! What it is not: physics. The solver is used only through its public API (`Scene`,
//! `Simulation`, `Observer`).
//!
//! # Layers
//!
//! The modules form layers, and a module imports only from its own layer or the ones below it
//! (within a layer the imports have no cycle either); `tests/layers.rs` reads the sources and
//! fails naming any import that goes up. From the bottom:
//!
//! 1. **foundation**: [`hash`] (FNV-1a), [`case_key`] (a case's content hash and the solver
//!    version), [`status`], [`reference`] (the paper's and the field's numbers), [`frames`]
//!    (drawing a frame as SVG and VTU).
//! 2. **study files**: [`scene`] (scene files), [`presets`], [`report_spec`] (the `[report]`
//!    table and its figure entries), [`study`] (parsing, checking, expansion into cases),
//!    [`builtin`].
//! 3. **cases**: [`case_dir`] (a case's folder and the cache), [`case`] (running one case),
//!    [`guard`] (limits and the element estimate), [`plan`] (cost estimates and the manifest),
//!    [`slurm`].
//! 4. **runs**: [`runner`] (a study's cases on a pool, with progress).
//! 5. **tables**: [`results`] (the results table and the histories), [`markdown`] (tables at
//!    fixed precision).
//! 6. **figures**: [`figures`], one module per kind.
//! 7. **report**: [`findings`] (placeholders rendered from the results; [`findings::checked`]
//!    checks a study's findings when it is read), [`report`].

pub mod builtin;
pub mod case;
pub mod case_dir;
pub mod case_key;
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
pub mod report_spec;
pub mod results;
pub mod runner;
pub mod scene;
pub mod slurm;
pub mod status;
pub mod study;
