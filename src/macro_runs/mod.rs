//! The macroscopic model dx/dt = Kx (Eq 1-2) and the Lyapunov monitor of
//! Section III (V of Eq 8, dV/dt of Eq 9), run the four ways `forager macro`
//! offers, one module each:
//!
//! - [`constant`]: a given constant K (`--k`, `--rates`), solved exactly
//!   and cross-checked by RK4, monitored against its equilibrium;
//! - [`micro`]: a `forager simulate` run's task fractions (`--from`),
//!   against Appendix A (Eq 24), with the noise band of the repeats;
//! - [`timeseries`]: the K(t) a run showed (`--rates-timeseries`,
//!   `forager calibrate`'s `rates_timeseries.csv`), beside that run;
//! - [`feedback`]: the closed-loop feedback model of `rates.json`
//!   (`--feedback`).
//!
//! Each returns a [`MacroRun`] (`trajectory.csv`, `summary.json` and a
//! one-line account); this module holds what they share.

pub mod constant;
pub mod feedback;
pub mod micro;
pub mod timeseries;

use crate::error::{bad_input, Error, Result};
use crate::output::Staged;
use macro_model::lyapunov::{LyapunovMonitor, LyapunovReport, MonitorOptions, Target};
use macro_model::solve::{check_distribution, Trajectory};
use macro_model::MacroError;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The options every mode shares (`forager macro`'s flags, parsed).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MacroOptions {
    /// Initial task fractions x(0) (required for a constant K; the other
    /// modes start from their input's start unless given).
    pub x0: Option<Vec<f64>>,
    /// The Lyapunov target x_bar (default: each mode's equilibrium).
    pub target: Option<Vec<f64>>,
    /// End time T (required for a constant K; whole steps otherwise).
    pub t_end: Option<f64>,
    /// Output time step of a constant K (default T / 1000).
    pub dt: Option<f64>,
    /// Level of `time_below_epsilon` (> 0; the flag's default is 1e-3).
    pub epsilon: f64,
    /// Allowed rise of V before it counts as not monotone; none = automatic
    /// ([`AUTO_TOLERANCE_RULE`] for a model, the noise for a micro run).
    pub tolerance: Option<f64>,
}

/// The automatic tolerance of a model's V: rounding only.
pub const AUTO_TOLERANCE_RULE: &str = "1e-12 x max(1, V(0))";

impl MacroOptions {
    fn check(&self) -> Result<()> {
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return Err(bad_input(format!("--epsilon {}: must be a finite number > 0", self.epsilon)));
        }
        Ok(())
    }

    /// The tolerance for a model whose V starts at `v0`: the given one, else
    /// [`AUTO_TOLERANCE_RULE`].
    fn model_tolerance(&self, v0: f64) -> f64 {
        self.tolerance.unwrap_or(1e-12 * v0.max(1.0))
    }

    /// --x0 for `m` tasks (`model` says whose), a distribution.
    fn x0_for(&self, m: usize, model: &str) -> Result<Option<Vec<f64>>> {
        let Some(x) = &self.x0 else { return Ok(None) };
        if x.len() != m {
            return Err(bad_input(format!(
                "--x0: has {} entries but {model}; give one fraction per task",
                x.len()
            )));
        }
        check_distribution("x0", x, m).map(Some).map_err(flagged("--x0"))
    }

    /// --target for `m` tasks, if given.
    fn target_for(&self, m: usize) -> Result<Option<Target>> {
        let Some(x) = &self.target else { return Ok(None) };
        if x.len() != m {
            return Err(bad_input(format!(
                "--target: has {} entries but the model has M = {m} tasks",
                x.len()
            )));
        }
        Target::new(x.clone()).map(Some).map_err(|e| bad_input(format!("--target: {e}")))
    }
}

/// What a mode produced: the two files and a line for the terminal.
#[derive(Debug, Clone, PartialEq)]
pub struct MacroRun {
    /// `trajectory.csv`: `t,x_0..x_{M-1},V,dVdt` and the mode's columns.
    pub trajectory_csv: String,
    /// `summary.json`.
    pub summary: Value,
    /// What happened, in one line (without the output folder).
    pub headline: String,
}

impl MacroRun {
    /// Writes `trajectory.csv` and `summary.json` into the folder `out`
    /// (replaced whole on success); returns it.
    pub fn write(&self, out: &Path) -> Result<PathBuf> {
        let summary = crate::records::json_text(&self.summary)?;
        let staged = Staged::new(out)?;
        std::fs::write(staged.file("trajectory.csv"), &self.trajectory_csv)?;
        std::fs::write(staged.file("summary.json"), summary)?;
        staged.commit()
    }
}

/// Maps a model error on user input to bad input naming `flag`.
fn flagged(flag: &str) -> impl Fn(MacroError) -> Error + '_ {
    move |e| bad_input(format!("{flag}: {e}"))
}

/// V (Eq 8) and dV/dt (Eq 9) along `traj` against `target`, with the
/// change of x at sample n given by `dx(n)`; the model tolerance rule.
fn monitor_with_rates(
    traj: &Trajectory,
    target: &Target,
    opts: &MacroOptions,
    dx: impl Fn(usize) -> Vec<f64>,
) -> Result<(Vec<f64>, Vec<f64>, LyapunovReport, f64)> {
    let tolerance = opts.model_tolerance(macro_model::lyapunov::v(&traj.x[0], target));
    let mut monitor = LyapunovMonitor::new(target.clone(), MonitorOptions::new(tolerance, opts.epsilon)?);
    let (mut vs, mut dvs) = (Vec::with_capacity(traj.len()), Vec::with_capacity(traj.len()));
    for (n, (t, x)) in traj.t.iter().zip(&traj.x).enumerate() {
        let (v, dv) = monitor.observe_with_rate(*t, x, &dx(n))?;
        vs.push(v);
        dvs.push(dv);
    }
    Ok((vs, dvs, monitor.report(), tolerance))
}

/// The monitor's verdict in a few words, for the closing line.
fn verdict(r: &LyapunovReport) -> String {
    if r.monotone {
        "non-increasing".to_string()
    } else {
        format!("rises by {:.3e} by t = {}", r.max_increase, r.max_increase_at.unwrap_or(f64::NAN))
    }
}

/// The `lyapunov` block of `summary.json`.
fn lyapunov_json(r: &LyapunovReport, auto_rule: &str, tolerance: f64) -> Value {
    json!({
        "monotone": r.monotone,
        "max_increase": r.max_increase,
        "max_increase_from": r.max_increase_from,
        "max_increase_at": r.max_increase_at,
        "initial": r.initial,
        "final": r.final_value,
        "time_below_epsilon": r.time_below_epsilon,
        "epsilon": r.epsilon,
        "tolerance": tolerance,
        "tolerance_rule": auto_rule,
        "max_dVdt": r.max_dv_dt,
        "max_dVdt_at": r.max_dv_dt_at,
        "samples": r.samples,
    })
}

/// Numbers in CSV: shortest round-trip text, exponent form for tiny values.
fn fmt_num(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-6 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `t,x_0..x_{M-1},V,dVdt` then any `extra` named columns.
fn trajectory_csv(traj: &Trajectory, v: &[f64], dv_dt: &[f64], extra: &[(&str, &[f64])]) -> String {
    let mut out = String::from("t");
    for i in 0..traj.m() {
        let _ = write!(out, ",x_{i}");
    }
    out.push_str(",V,dVdt");
    for (name, _) in extra {
        let _ = write!(out, ",{name}");
    }
    out.push('\n');
    for (n, (t, x)) in traj.t.iter().zip(&traj.x).enumerate() {
        out.push_str(&fmt_num(*t));
        for xi in x {
            out.push(',');
            out.push_str(&fmt_num(*xi));
        }
        let _ = write!(out, ",{},{}", fmt_num(v[n]), fmt_num(dv_dt[n]));
        for (_, column) in extra {
            let _ = write!(out, ",{}", fmt_num(column[n]));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_numbers_round_trip_and_tiny_ones_use_exponents() {
        assert_eq!(fmt_num(0.1), "0.1");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(1.5e-30), "1.5e-30");
        assert_eq!(fmt_num(-2.5e-7).parse::<f64>().unwrap(), -2.5e-7);
        let traj = Trajectory::new(vec![0.0, 0.5], vec![vec![1.0, 0.0], vec![0.75, 0.25]]).unwrap();
        let csv = trajectory_csv(&traj, &[0.5, 0.125], &[-1.0, -0.25], &[]);
        assert_eq!(csv, "t,x_0,x_1,V,dVdt\n0,1,0,0.5,-1\n0.5,0.75,0.25,0.125,-0.25\n");
        let csv = trajectory_csv(&traj, &[0.5, 0.125], &[-1.0, -0.25], &[("V_smoothed", &[0.4, 0.2])]);
        assert!(csv.starts_with("t,x_0,x_1,V,dVdt,V_smoothed\n0,1,0,0.5,-1,0.4\n"), "{csv}");
    }

    #[test]
    fn x0_and_target_are_checked_against_the_model() {
        let opts = MacroOptions {
            x0: Some(vec![0.5, 0.3, 0.2]),
            target: Some(vec![1.0, 0.0]),
            ..Default::default()
        };
        let e = opts.x0_for(2, "K (--k) is 2 x 2").unwrap_err().to_string();
        assert!(e.contains("--x0: has 3 entries but K (--k) is 2 x 2"), "{e}");
        let e = opts.target_for(2).unwrap_err().to_string();
        assert!(e.starts_with("--target: target x_bar[1] = 0"), "{e}");
        assert!(MacroOptions { epsilon: 0.0, ..Default::default() }.check().is_err());
        assert_eq!(MacroOptions::default().x0_for(2, "-").unwrap(), None);
    }
}
