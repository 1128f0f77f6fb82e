//! The cache key of a case: a hash of its resolved scene ([`canonical`]) and of the solver
//! ([`SOLVER_VERSION`], with a fingerprint of the solver's source). Study expansion
//! ([`crate::study`]) computes it, the case folder ([`crate::case_dir`]) checks it, and the
//! manifest ([`crate::plan`]) records it; it lives below all three.

use crate::hash;
use solver::Scene;

/// The solver version that case hashes include: the crate version (shared by the workspace) plus
/// a fingerprint of the solver's source, so that any change to the physics invalidates the cache.
pub const SOLVER_VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    "+src.",
    env!("SOLVER_FINGERPRINT")
);

/// The canonical text a case hash covers: the resolved scene as TOML (fields in declaration
/// order, floats in shortest round-trip form) without `run.frames` (frames observe, they do not
/// change results), then the solver version.
pub fn canonical(scene: &Scene) -> String {
    let mut s = scene.clone();
    s.run.frames.clear();
    let text = toml::to_string(&s).unwrap_or_else(|e| format!("unserialisable scene: {e}"));
    format!("{text}\n# solver {SOLVER_VERSION}\n")
}

/// The content hash of a case: [`hash::fnv1a_hex`] of [`canonical`].
pub fn case_hash(scene: &Scene) -> String {
    hash::fnv1a_hex(canonical(scene).as_bytes())
}
