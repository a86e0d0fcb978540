//! macro_model: work in progress.
#![deny(missing_docs)]
