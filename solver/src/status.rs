//! How a run ends.

use serde::{Deserialize, Serialize};

/// Final status of a case. A diverged or degenerate run is a result, never a panic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Reached the end time or end penetration.
    Finished,
    /// The contact pressure fell below the collapse fraction of its peak after the peak.
    Collapsed,
    /// An element became degenerate (near-zero area or inverted), as the paper's run stops.
    Degenerate,
    /// The numerical solution blew up (non-finite values or energy growth).
    Diverged,
}

/// Why stepping stopped early.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Halt {
    /// A non-finite value appeared.
    NonFinite {
        /// Step at which it was detected.
        step: u64,
    },
    /// The mechanical energy grew beyond the divergence bound.
    EnergyGrowth {
        /// Step at which it was detected.
        step: u64,
        /// Mechanical energy over the energy put in.
        ratio: f64,
    },
    /// The energy ledger no longer balances: work in minus energy stored, kinetic and dissipated
    /// departs from its initial value by more than the limit, as a fraction of the energy scale.
    /// An instability that local damping absorbs shows here before the energy grows.
    EnergyBalance {
        /// Step at which it was detected.
        step: u64,
        /// The relative balance error.
        error: f64,
    },
    /// An element met a split criterion but no split of it passes the guards (its pieces would
    /// be below the minimum size, or slivers): the paper's stop on "elements with near-zero
    /// area".
    MinimumSize {
        /// Step at which it was detected.
        step: u64,
        /// The element.
        element: u32,
    },
    /// An element inverted or its area collapsed (det F below the limit).
    Degenerate {
        /// Step at which it was detected.
        step: u64,
        /// The element.
        element: u32,
        /// Its det F.
        det: f64,
    },
}

impl Halt {
    /// The status this halt maps to.
    pub fn status(&self) -> Status {
        match self {
            Halt::NonFinite { .. } | Halt::EnergyGrowth { .. } | Halt::EnergyBalance { .. } => {
                Status::Diverged
            }
            Halt::Degenerate { .. } | Halt::MinimumSize { .. } => Status::Degenerate,
        }
    }
}

impl std::fmt::Display for Halt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Halt::NonFinite { step } => write!(f, "non-finite state at step {step}"),
            Halt::EnergyGrowth { step, ratio } => {
                write!(
                    f,
                    "energy grew to {ratio:.3e} times the input at step {step}"
                )
            }
            Halt::EnergyBalance { step, error } => write!(
                f,
                "energy balance error {error:.3e} (relative) at step {step}"
            ),
            Halt::MinimumSize { step, element } => write!(
                f,
                "element {element} meets a split criterion but cannot split (minimum size or sliver) at step {step}"
            ),
            Halt::Degenerate { step, element, det } => {
                write!(
                    f,
                    "element {element} degenerate (det F = {det:.3e}) at step {step}"
                )
            }
        }
    }
}

impl std::error::Error for Halt {}
