//! One typed model per file format forager writes, each with one writer and
//! one reader; every command and the report go through these, and nothing
//! else opens the files.
//!
//! - [`run`]: the `forager simulate` folder (`scenario.toml`, `runs.csv`,
//!   `transitions.csv`, `timeseries.csv`, `summary.json`);
//! - [`sweep`]: `sweep.json` and `sweep.csv` of `forager sweep`;
//! - [`claims`]: `claims.json` of `forager reproduce` and `forager report`;
//! - [`rates`]: `rates.json` of `forager calibrate`;
//! - [`rates_timeseries`]: `rates_timeseries.csv` of `forager calibrate`;
//! - [`surface`]: the rate surface of `forager calibrate --surface`.

pub mod claims;
pub mod rates;
pub mod rates_timeseries;
pub mod run;
pub mod surface;
pub mod sweep;
