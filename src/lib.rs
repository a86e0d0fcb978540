//! # forager: the experiment layer
//!
//! What turns runs of the agent-based model ([`agent_sim`]) and the
//! macroscopic model ([`macro_model`]) into findings about Lee, Vaughan &
//! Kim's claims: the typed files forager writes and reads, the calibration
//! pipeline, the claims table and the Section III surveys, reproduce's plan.
//! The `forager` binary is options and printing over this library.
//!
//! Main modules:
//! - [`bench`](mod@bench): speed and memory of the simulation;
//! - [`calibrate`]: the calibration pipeline (runs to K, intervals, count
//!   estimates, rate series, feedback model; sweeps to rate surfaces);
//! - [`error`]: the one error type ([`Error`], bad input told apart);
//! - [`macro_runs`]: dx/dt = Kx and the Lyapunov monitor on a K, a micro
//!   run, the K(t) a run showed, or the feedback model;
//! - [`output`]: output folders and files that are never half-written;
//! - [`records`]: one typed model per file format, one writer and one reader;
//! - [`scenario`]: a scenario from a preset or a file, with overrides;
//! - [`sweep`]: grids of scenarios, shards and their merge;
//! - [`slurm`]: sweeps as Slurm array jobs;
//! - [`readings`]: the claims under every reading of the paper;
//! - [`runs`]: one scenario's run in memory, as figures and claims read it;
//! - [`claims`]: the claims table (one spec per checkable statement, with its evidence kind, and their evaluator);
//! - [`figures`]: the paper's figures from the runs at hand; [`frames`]:
//!   pictures of the arena (Fig. 2, `forager snapshot`);
//! - [`reproduce`]: reproduce's plan, runs, macro part (with the Section III
//!   surveys of [`macro_model::claims`]) and report; `forager report`.
//!
//! ```no_run
//! // The whole of `forager reproduce --quick --out report`, without the CLI.
//! let plan = forager::reproduce::plan(None, true)?;
//! let pool = forager::scenario::pool(0)?;
//! let opts = forager::reproduce::Options { quick: true, resume: false };
//! let done = forager::reproduce::run(&plan, "report".as_ref(), &pool, &opts, &())?;
//! println!("{}", done.tally());
//! # Ok::<(), forager::Error>(())
//! ```
#![deny(missing_docs)]

pub mod bench;
pub mod calibrate;
pub mod chains;
pub mod claims;
pub mod error;
pub mod figures;
pub mod frames;
pub mod macro_runs;
pub mod output;
pub mod readings;
pub mod records;
pub mod reproduce;
pub mod runs;
pub mod scenario;
pub mod slurm;
pub mod specialisation;
pub mod sweep;

pub use error::{bad_input, Context, Error, Result};
