//! The crate's one error type.

use std::fmt;

/// Why a run stopped early: a follower's state left the set where the model is valid.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// Sample time at which the bad state was measured (s).
    pub t: f64,
    /// Sample index of that time (`t = k·T`).
    pub k: u64,
    /// The follower, 1-based as in files.
    pub agent: usize,
    /// What was wrong (non-finite component, or which bound was crossed).
    pub reason: String,
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "run diverged at t = {} s (sample {}): agent {}: {}",
            self.t, self.k, self.agent, self.reason
        )
    }
}

/// A scenario that cannot be run, with the JSON path of the offending field.
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidField {
    /// JSON path of the field (`controller.k`, `plant.initial_states[3]`); `.` for the root.
    pub path: String,
    /// Why the value is rejected.
    pub reason: String,
}

impl fmt::Display for InvalidField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "field `{}`: {}", self.path, self.reason)
    }
}

impl InvalidField {
    /// A rejection of the field at `path`.
    pub fn new(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            reason: reason.into(),
        }
    }
}

/// Everything that can go wrong in `synctrack-sim`.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A scenario file is unreadable, malformed, or fails validation.
    #[error("{origin}: {field}")]
    Scenario {
        /// Where the scenario came from (a file name, or `<string>`).
        origin: String,
        /// The offending field and the reason.
        field: InvalidField,
    },
    /// A run configuration built in code is inconsistent (dimension mismatch and the like).
    #[error("invalid run setup: {0}")]
    Setup(String),
    /// The run diverged; what was recorded up to then is kept by the observers.
    #[error("{0}")]
    Diverged(Divergence),
    /// The adaptive integrator failed on a period.
    #[error("integrator failed at t = {t} s, agent {agent}: {reason}")]
    Integrator {
        /// Start of the period (s).
        t: f64,
        /// Follower, 1-based; 0 for the leader's filter.
        agent: usize,
        /// The solver's message.
        reason: String,
    },
    /// An observer asked the run to stop ([`crate::observe::Observer::stop_requested`]),
    /// after sample `k` at time `t`; no outcome is produced.
    #[error("run interrupted at t = {t} s (sample {k})")]
    Interrupted {
        /// Time of the last sample computed (s).
        t: f64,
        /// Its index.
        k: u64,
    },
    /// Writing an output failed.
    #[error("I/O: {0}")]
    Io(#[from] std::io::Error),
    /// Serialising the summary failed.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
}

impl SimError {
    /// Whether this error is bad input (exit 2 in the CLI) rather than a failed run (exit 1).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, SimError::Scenario { .. })
    }
}
