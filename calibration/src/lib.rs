//! calibration: work in progress.
#![deny(missing_docs)]
