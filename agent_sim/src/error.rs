//! The crate's error type.

use std::fmt;

/// A scenario field that is missing, malformed or out of range.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigError {
    /// The field as `section.key` (or `events[i].step`).
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl ConfigError {
    /// An error about `field`.
    pub fn new(field: &str, message: impl Into<String>) -> Self {
        Self { field: field.to_string(), message: message.into() }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for ConfigError {}

/// Errors of the agent-based simulation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The scenario is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A scenario file did not parse.
    #[error("{0}")]
    Parse(String),
    /// An invariant of the model was violated during a run (a bug).
    #[error("invariant violated at step {step}: {what}")]
    Invariant {
        /// The step at which the check failed.
        step: u64,
        /// What was found.
        what: String,
    },
    /// Snapshot bytes are not a snapshot (malformed JSON, a missing or
    /// unknown field, a value of the wrong type).
    #[error("not a snapshot: {0}")]
    SnapshotFormat(#[from] serde_json::Error),
    /// A snapshot written in another version of the snapshot format.
    #[error("snapshot format {found} is not the format {expected} this build reads")]
    SnapshotVersion {
        /// The version in the snapshot.
        found: u32,
        /// The version this build writes and reads.
        expected: u32,
    },
    /// A snapshot loaded against a scenario it was not taken from.
    #[error(
        "the snapshot belongs to another scenario: {field} is {snapshot} in the snapshot, {current} here"
    )]
    SnapshotMismatch {
        /// What differs: `name`, `run.seed`, `arena`, `swarm`, `policy` or
        /// `events`.
        field: &'static str,
        /// Its value in the snapshot.
        snapshot: String,
        /// Its value in the scenario resumed.
        current: String,
    },
    /// A snapshot whose state cannot be a state of its scenario (edited or
    /// truncated by hand, or past the end of the run).
    #[error("snapshot at step {step} is inconsistent: {what}")]
    SnapshotState {
        /// The step the snapshot is at.
        step: u64,
        /// What was found.
        what: String,
    },
}
