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
}
