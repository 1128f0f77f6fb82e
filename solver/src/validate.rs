//! Validation of parameters: the error every parameter struct reports, and the check that makes it.
//!
//! The bottom layer: every parameter module (material, bond, contact, fracture, integrator, mesh,
//! scene) validates its own fields with [`check`] and names them; the scene prefixes the path.

use crate::math::Real;

/// A parameter outside its valid range. The message names the field and what was expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("invalid `{field}` = {value}: expected {expected}")]
pub struct InvalidField {
    /// Dotted path of the field.
    pub field: String,
    /// The offending value.
    pub value: Real,
    /// What was expected (with unit).
    pub expected: &'static str,
}

impl InvalidField {
    /// Prefixes the field path with `outer.`.
    pub fn within(mut self, outer: &str) -> Self {
        self.field = format!("{outer}.{}", self.field);
        self
    }
}

/// Checks `value` with `ok` (NaN always fails).
pub fn check(
    field: &str,
    value: Real,
    ok: impl Fn(Real) -> bool,
    expected: &'static str,
) -> Result<(), InvalidField> {
    if value.is_finite() && ok(value) {
        Ok(())
    } else {
        Err(InvalidField {
            field: field.to_string(),
            value,
            expected,
        })
    }
}
