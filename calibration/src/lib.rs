//! Estimating and fitting the transition rates $k_{ij}$ of Lee, Vaughan &
//! Kim's reaction-rate model from micro runs (the only crate that imports
//! clarabel).
//!
//! - [`data`]: the in-memory tables of a run ([`RunRow`], [`Transition`]) and
//!   their validated dense form [`Observations`]; the task graph [`TaskGraph`].
//! - [`estimate`]: count estimates of Eq. (5), per step, over windows and at
//!   steady state, with bootstrap intervals over repeats.
//! - [`problem`]: the fitting problems (data, cost, constraints) as QPs;
//!   [`qp`] hands them to clarabel.
//! - [`fit`]: a constant K (macro convention, columns summing to zero) that
//!   best explains the observed fractions.
//! - [`feedback`]: rates as functions of the robots' observations (cache
//!   objects, storing robots) with a cache balance, for the transient.
//! - [`surface`]: each rate as a log-linear function of swept parameters,
//!   with the paper's monotone trends as constraints (per pair of
//!   neighbours on a chain); predictions.
//! - [`linalg`]: equilibrium, matrix logarithm, trajectories, Appendix A.
//!
//! ```
//! use calibration::{fit_constant_rates, ConstantFitOptions, Observations, RunRow, TaskGraph};
//! // A noise-free 2-task run made by x(t+1) = (I + K) x(t) with
//! // k_01 = 0.05, k_10 = 0.10, fractions written as counts out of 1e6.
//! let (a, b) = (0.05, 0.10);
//! let mut x = [1.0f64, 0.0];
//! let mut runs = Vec::new();
//! for step in 0..40u64 {
//!     let n = x.map(|v| (v * 1e6).round() as u32);
//!     runs.push(RunRow { repeat: 0, step, n_per_task: n.to_vec(), cache_objects: None });
//!     x = [x[0] - a * x[0] + b * x[1], x[1] + a * x[0] - b * x[1]];
//! }
//! let obs = Observations::new(2, &runs, &[]).unwrap();
//! let fit = fit_constant_rates(&obs, &ConstantFitOptions::new(TaskGraph::complete(2))).unwrap();
//! assert_eq!(fit.solver.status, "Solved");
//! assert!((fit.k[(1, 0)] - a).abs() < 1e-4 && (fit.k[(0, 1)] - b).abs() < 1e-4);
//! ```
#![deny(missing_docs)]

pub mod data;
pub mod error;
pub mod estimate;
pub mod feedback;
pub mod fit;
pub mod linalg;
pub mod problem;
pub mod qp;
pub mod surface;

pub use data::{Observations, RunRow, StepWindow, TaskGraph, Transition};
pub use error::CalibrationError;
pub use estimate::{rate_series, window_rates, Bootstrap, RateEstimate, RateSeries};
pub use feedback::{fit_feedback, FeedbackFit, FeedbackModel, FeedbackOptions, FeedbackState};
pub use fit::{
    bootstrap_constant_rates, fit_constant_rates, fit_constant_rates_to_trajectory, macro_agreement,
    micro_mean_standard_error, ConstantFit, ConstantFitOptions,
};
pub use linalg::{appendix_a_fractions, chain_appendix_a_fractions, equilibrium};
pub use nalgebra::{DMatrix, DVector};
pub use problem::TimeModel;
pub use qp::SolverReport;
pub use surface::{
    fit_surface, neighbour_trends, NeighbourTrend, PointRate, Prediction, RateSurface, SurfaceOptions,
    SweepPoint,
};
