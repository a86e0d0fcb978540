//! The macroscopic model of Section II-B-1 and the convergence argument of
//! Section III, on the model alone and against micro runs.
//!
//! Task fractions $x(t)$ obey the reaction-rate equation $\dot x = K x$
//! (Eq 1-2) on a [`graph::TransitionGraph`]. The crate provides
//! - [`rates::RateMatrix`]: K, validated (rates finite and $\ge 0$, only on
//!   edges, columns summing to zero; see [`rates`] for why forager departs
//!   from the paper's Eq 3);
//! - [`solve`]: the exact solution $e^{Kt}x_0$ and a [`solve::Stepper`] for
//!   time-varying $K(t)$, both returning a [`solve::Trajectory`] and stats;
//! - [`spectrum`]: the equilibrium from K's null space, the spectral gap
//!   and the detailed-balance test of Eq 7;
//! - [`lyapunov`]: V (Eq 8), $\dot V$ (Eq 9), Eq 10's terms, and the
//!   [`lyapunov::LyapunovMonitor`] observer for macro or measured series;
//! - [`appendix_a`]: Eq 21 and Eq 24, forager's speed-aware extension, and
//!   both chained to M tasks (forager's generalisation);
//! - [`claims`]: random rate matrices and the survey of Section III's claims.
//! - [`stats`]: mean and sd across repeats and the steady window, shared by
//!   every layer that summarises runs.
//!
//! Tasks are indices `0..M`; in the foraging model 0 is harvesting and 1
//! storing.
//!
//! # Example
//! Two tasks with $k_{01} = 0.3$, $k_{10} = 0.2$: the equilibrium is
//! $(0.4, 0.6)$, the spectral gap $0.5$, and V decays like $e^{-t}$.
//! ```
//! use macro_model::lyapunov::{monitor_macro, MonitorOptions, Target};
//! use macro_model::rates::RateMatrix;
//! use macro_model::solve::{exact, uniform_times};
//! use macro_model::spectrum::{equilibrium, spectrum};
//!
//! // Row-major K in the macro convention: K[j][i] = k_ij, columns sum to 0.
//! let k = RateMatrix::from_k_rows(&[vec![-0.3, 0.2], vec![0.3, -0.2]])?;
//! let x_bar = equilibrium(&k)?.x_bar;
//! assert!((x_bar[1] - 0.6).abs() < 1e-12);
//! assert!((spectrum(&k)?.gap.unwrap() - 0.5).abs() < 1e-12);
//!
//! let solution = exact(&k, &[1.0, 0.0], &uniform_times(10.0, 0.1)?)?;
//! assert!(solution.stats.mass_error_max < 1e-12);
//! let target = Target::new(x_bar)?;
//! let series = monitor_macro(&k, &solution.trajectory, &target, MonitorOptions::new(1e-12, 1e-3)?)?;
//! assert!(series.report.monotone);
//! assert!((series.v[10] - 0.75 * (-1.0f64).exp()).abs() < 1e-12); // V(1) = V(0) e^{-1}
//! # Ok::<(), macro_model::MacroError>(())
//! ```
#![deny(missing_docs)]

pub mod appendix_a;
pub mod claims;
pub mod error;
pub mod graph;
pub mod lyapunov;
pub mod rates;
pub mod solve;
pub mod spectrum;
pub mod stats;

pub use error::{MacroError, Result};
pub use graph::TransitionGraph;
pub use lyapunov::{LyapunovMonitor, LyapunovReport, Target};
pub use rates::{Rate, RateMatrix};
pub use solve::{Solution, SolveStats, Stepper, Trajectory};
