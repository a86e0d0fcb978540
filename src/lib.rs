//! # forager: the experiment layer
//!
//! What turns runs of the agent-based model ([`agent_sim`]) and the
//! macroscopic model ([`macro_model`]) into findings about Lee, Vaughan &
//! Kim's claims: the typed files forager writes and reads, the calibration
//! pipeline, the claims table and the Section III surveys, reproduce's plan.
//! The `forager` binary is options and printing over this library.
//!
//! Main modules:
//! - [`bench`]: speed and memory of the simulation;
//! - [`error`]: the one error type ([`Error`], bad input told apart);
//! - [`output`]: output folders and files that are never half-written;
//! - [`records`]: one typed model per file format, one writer and one reader;
//! - [`scenario`]: a scenario from a preset or a file, with overrides;
//! - [`sweep`]: grids of scenarios, shards and their merge;
//! - [`slurm`]: sweeps as Slurm array jobs.
#![deny(missing_docs)]

pub mod bench;
pub mod error;
pub mod output;
pub mod records;
pub mod scenario;
pub mod slurm;
pub mod sweep;

pub use error::{bad_input, Context, Error, Result};
