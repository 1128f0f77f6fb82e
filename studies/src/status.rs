//! How a case ended, as one typed value: the solver's [`Status`], or "could not run" (an I/O
//! error, a panic). Tables and files hold its text (`finished`, `collapsed`, `degenerate`,
//! `diverged`, `error`); reports and figures parse it back once and match on the enum.

use solver::Status;
use std::fmt;

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CaseStatus {
    /// The solver ran it, and it ended so.
    Ran(Status),
    /// It could not run at all (the message is the case's `reason`).
    Error,
}

impl CaseStatus {
    /// Every status, in the order legends show them.
    pub const ALL: [CaseStatus; 5] = [
        CaseStatus::Ran(Status::Finished),
        CaseStatus::Ran(Status::Collapsed),
        CaseStatus::Ran(Status::Degenerate),
        CaseStatus::Ran(Status::Diverged),
        CaseStatus::Error,
    ];

    /// The text in tables and files (the solver's serde names, and `error`).
    pub fn as_str(self) -> &'static str {
        match self {
            CaseStatus::Ran(Status::Finished) => "finished",
            CaseStatus::Ran(Status::Collapsed) => "collapsed",
            CaseStatus::Ran(Status::Degenerate) => "degenerate",
            CaseStatus::Ran(Status::Diverged) => "diverged",
            CaseStatus::Error => "error",
        }
    }

    /// The status with this text, if any.
    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.as_str() == text)
    }

    /// The case diverged or could not run. A degenerate case is not a failure: an element at the
    /// minimum split size is how the paper's runs end.
    pub fn failed(self) -> bool {
        matches!(self, CaseStatus::Ran(Status::Diverged) | CaseStatus::Error)
    }

    /// How bad it is, for the worst status of several cases: finished 0, collapsed 1, degenerate
    /// 2, diverged 3, error 4.
    pub fn severity(self) -> i32 {
        match self {
            CaseStatus::Ran(Status::Finished) => 0,
            CaseStatus::Ran(Status::Collapsed) => 1,
            CaseStatus::Ran(Status::Degenerate) => 2,
            CaseStatus::Ran(Status::Diverged) => 3,
            CaseStatus::Error => 4,
        }
    }
}

impl From<Status> for CaseStatus {
    fn from(s: Status) -> Self {
        CaseStatus::Ran(s)
    }
}

impl fmt::Display for CaseStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text is the solver's serde name (what `summary.json` holds), and parses back.
    #[test]
    fn text_matches_the_solver_serde_names_and_round_trips() {
        for s in CaseStatus::ALL {
            assert_eq!(CaseStatus::parse(s.as_str()), Some(s));
            if let CaseStatus::Ran(status) = s {
                let json = serde_json::to_value(status).unwrap_or_default();
                assert_eq!(json.as_str(), Some(s.as_str()));
            }
        }
        assert_eq!(CaseStatus::parse("exploded"), None);
    }
}
