//! # reports: the figures, the claims table and the report page
//!
//! Everything a researcher shows others about a forager reproduction of
//! Lee, Vaughan & Kim, "Task Allocation into a Foraging Task with a Series
//! of Subtasks in Swarm Robotic System": every figure of the paper drawn
//! from forager's own runs, the macro model and the Appendix A equilibrium
//! (Eq. (24), n_s = r_s / (r_s + r_h) N, dashed) on the same axes, and a
//! table of the paper's claims with forager's verdicts.
//!
//! The crate takes plain data, never the simulator's types:
//!
//! - [`chart`]: [`Figure`] -> [`Panel`] -> [`Series`] (mean line, sd or CI
//!   band), [`RefLine`], [`VLine`]; [`panels::render`] draws any of them
//!   to an SVG string with plotters (text as `<text>`, no font files).
//! - [`trace`]: [`trace::ScenarioTrace`], every quantity the paper plots for
//!   one scenario, built from per-repeat counts (the binary reads
//!   `forager simulate` folders and builds them).
//! - one module per figure family: [`paper_figs`] (Figs. 3-10),
//!   [`arena`] (Fig. 2 snapshot and animated SVG), [`macro_figs`] (micro
//!   vs macro, V(t) on a log axis), [`sweep`] (fitted rates vs a swept
//!   parameter), [`run_figs`] (the counts of any one run, preset or not),
//!   [`threshold_figs`] (thresholds over time, specialisation).
//! - [`claims`]: [`claims::Claim`], [`claims::Verdict`], [`claims::Test`];
//!   `claims.md` and `claims.json`. [`page`]: the self-contained
//!   `index.html`. [`number`]: numbers for people (four significant digits).
//!
//! ```
//! use reports::paper_figs::fig7;
//! use reports::synthetic::scenario;
//!
//! // Synthetic runs shaped like the paper's (n_s settles near Eq. (24)).
//! let r5 = scenario("harvest radius 5 m", 50.0, 18.75, 400, 3, 1);
//! let r15 = scenario("harvest radius 15 m", 50.0, 8.33, 400, 3, 2);
//! let svg = fig7(&r5, &r15).unwrap();
//! assert!(svg.starts_with("<svg"));
//! assert!(svg.contains("harvest radius 15 m"));
//! assert!(svg.contains("time [time step]"));
//! // reports::write_svg(std::path::Path::new("fig7.svg"), &svg)?;
//! ```
#![deny(missing_docs)]

pub mod arena;
pub mod chart;
pub mod claims;
pub mod decimate;
pub mod error;
pub mod macro_figs;
pub mod markup;
pub mod number;
pub mod page;
pub mod panels;
pub mod paper_figs;
pub mod reading_figs;
pub mod run_figs;
pub mod sweep;
pub mod synthetic;
pub mod threshold_figs;
pub mod trace;

pub use chart::{Band, Figure, LineKind, Panel, RefLine, Rgb, Series, VLine, YAxis};
pub use error::{ReportError, Result};
pub use panels::{render, write_svg};
