//! The one error type of the reports crate.

use std::path::PathBuf;

/// Everything that can go wrong while building a figure, a table or the page.
///
/// Each variant carries the values at the failure point, so that a message
/// names the figure, the series and the index that was wrong.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A series has vectors of different lengths.
    #[error("series `{series}`: {what} has {len} values but t has {expected}")]
    LengthMismatch {
        /// Label of the offending series.
        series: String,
        /// Which vector (mean, sd, lower, upper, ...).
        what: &'static str,
        /// Its length.
        len: usize,
        /// The length of the time (or x) axis.
        expected: usize,
    },
    /// A series value is NaN or infinite.
    #[error("series `{series}`: {what}[{index}] = {value} is not finite")]
    NonFinite {
        /// Label of the offending series.
        series: String,
        /// Which vector.
        what: &'static str,
        /// Index of the first bad value.
        index: usize,
        /// The bad value.
        value: f64,
    },
    /// A figure, panel or series that needs data has none.
    #[error("{what} is empty")]
    Empty {
        /// What was empty (e.g. "figure `Fig. 3`", "series `baseline`").
        what: String,
    },
    /// Inputs that must agree do not (e.g. frames with different arenas).
    #[error("{what}")]
    Inconsistent {
        /// Description with the disagreeing values.
        what: String,
    },
    /// plotters failed while drawing.
    #[error("drawing `{figure}`: {message}")]
    Draw {
        /// Title of the figure being drawn.
        figure: String,
        /// plotters' message.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A run-folder file could not be parsed.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What was wrong, with the row or key where known.
        message: String,
    },
    /// JSON (de)serialisation failed.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// Result with [`ReportError`].
pub type Result<T> = std::result::Result<T, ReportError>;
