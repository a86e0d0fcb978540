//! # forager: the experiment layer
//!
//! What turns runs of the agent-based model ([`agent_sim`]) and the
//! macroscopic model ([`macro_model`]) into findings about Lee, Vaughan &
//! Kim's claims: the typed files forager writes and reads, the calibration
//! pipeline, the claims table and the Section III surveys, reproduce's plan.
//! The `forager` binary is options and printing over this library.
//!
//! Main modules:
//! - [`calibrate`]: the calibration pipeline (runs to K, intervals, count
//!   estimates, rate series, feedback model; sweeps to rate surfaces);
//! - [`error`]: the one error type ([`Error`], bad input told apart);
//! - [`macro_runs`]: dx/dt = Kx and the Lyapunov monitor on a K, a micro
//!   run, the K(t) a run showed, or the feedback model;
//! - [`output`]: output folders and files that are never half-written;
//! - [`records`]: one typed model per file format, one writer and one reader;
//! - [`scenario`]: a scenario from a preset or a file, with overrides;
//! - [`sweep`]: grids of scenarios, shards and their merge.
#![deny(missing_docs)]

pub mod calibrate;
pub mod error;
pub mod macro_runs;
pub mod output;
pub mod records;
pub mod scenario;
pub mod sweep;

pub use error::{bad_input, Context, Error, Result};
