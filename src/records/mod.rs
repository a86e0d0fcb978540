//! One typed model per file format forager writes, each with one writer and
//! one reader; every command and the report go through these, and nothing
//! else opens the files.
//!
//! - [`run`]: the `forager simulate` folder (`scenario.toml`, `runs.csv`,
//!   `transitions.csv`, `timeseries.csv`, `summary.json`);
//! - [`sweep`]: `sweep.json` and `sweep.csv` of `forager sweep`;
//! - [`claims`]: `claims.json` of `forager reproduce` and `forager report`.

pub mod claims;
pub mod run;
pub mod sweep;
