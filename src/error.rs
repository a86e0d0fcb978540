//! The experiment layer's one error type.
//!
//! Bad input (a missing file, an unknown key, a value out of range) is
//! [`Error::BadInput`], with a one-line message naming the field and what is
//! allowed; the binary maps it to exit status 2 and everything else to 1.
//! [`Context`] adds what was being done, the way `anyhow::Context` does,
//! while keeping the error typed: [`Error::is_bad_input`] looks through it.

use std::fmt::Display;

/// A failure of the experiment layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad input from the user; the message names the field and what is allowed.
    #[error("{0}")]
    BadInput(String),
    /// A failure while running that no lower crate describes.
    #[error("{0}")]
    Failed(String),
    /// What was being done when `source` happened (shown as `what: source`).
    #[error("{what}")]
    Context {
        /// What was being done.
        what: String,
        /// The failure.
        #[source]
        source: Box<Error>,
    },
    /// A scenario that does not validate (bad input).
    #[error(transparent)]
    Config(#[from] agent_sim::ConfigError),
    /// The agent-based model refused or failed.
    #[error(transparent)]
    Sim(#[from] agent_sim::Error),
    /// The macroscopic model refused or failed.
    #[error(transparent)]
    Macro(#[from] macro_model::MacroError),
    /// Rate estimation or fitting failed.
    #[error(transparent)]
    Calibration(#[from] calibration::CalibrationError),
    /// A figure or page could not be drawn.
    #[error(transparent)]
    Report(#[from] reports::ReportError),
    /// Reading or writing a file.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// A JSON document.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A CSV table.
    #[error(transparent)]
    Csv(#[from] csv::Error),
}

/// The experiment layer's result.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Wraps a message as bad input (exit status 2).
pub fn bad_input(msg: impl Into<String>) -> Error {
    Error::BadInput(msg.into())
}

/// A failure while running (exit status 1).
pub fn failed(msg: impl Into<String>) -> Error {
    Error::Failed(msg.into())
}

impl Error {
    /// True when this error, or any error it wraps, is bad input.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::BadInput(_) | Error::Config(_) => true,
            Error::Context { source, .. } => source.is_bad_input(),
            _ => false,
        }
    }

    /// This error with `what` said in front of it.
    pub fn context(self, what: impl Display) -> Error {
        Error::Context { what: what.to_string(), source: Box::new(self) }
    }
}

/// Adds what was being done to a failure (`anyhow::Context`, typed).
pub trait Context<T> {
    /// Says `what` in front of the error.
    fn context<C: Display>(self, what: C) -> Result<T>;
    /// Says `what()` in front of the error (computed only on failure).
    fn with_context<C: Display, F: FnOnce() -> C>(self, what: F) -> Result<T>;
}

impl<T, E: Into<Error>> Context<T> for std::result::Result<T, E> {
    fn context<C: Display>(self, what: C) -> Result<T> {
        self.map_err(|e| e.into().context(what))
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, what: F) -> Result<T> {
        self.map_err(|e| e.into().context(what()))
    }
}

/// An error and every cause under it, on one line: `what: why: ...`.
pub fn chain(err: &(dyn std::error::Error + 'static)) -> String {
    let mut text = err.to_string();
    let mut cause = err.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}

impl<T> Context<T> for Option<T> {
    fn context<C: Display>(self, what: C) -> Result<T> {
        self.ok_or_else(|| failed(what.to_string()))
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, what: F) -> Result<T> {
        self.ok_or_else(|| failed(what().to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_seen_through_context() {
        let e = bad_input("--out x: not a folder").context("writing").context("simulate");
        assert!(e.is_bad_input());
        assert!(!failed("solver").context("fit").is_bad_input());
        let io: Result<()> = Err(std::io::Error::other("disk full")).context("writing runs.csv");
        let e = io.unwrap_err();
        assert_eq!(e.to_string(), "writing runs.csv");
        assert_eq!(std::error::Error::source(&e).unwrap().to_string(), "disk full");
    }
}
