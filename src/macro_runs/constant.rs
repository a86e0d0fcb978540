//! A constant K (`forager macro --k ROWS | --rates rates.json`): the exact
//! solution x(t) = e^{Kt} x0 of Eq 2 on a uniform grid, cross-checked by
//! RK4, with the equilibrium, the spectrum (gap, relaxation time), the
//! detailed-balance test of Eq 7 and V(t) (Eq 8) against the target.

use super::{flagged, lyapunov_json, trajectory_csv, verdict, MacroOptions, MacroRun, AUTO_TOLERANCE_RULE};
use crate::error::{bad_input, Context, Result};
use crate::records::rates::Rates;
use macro_model::lyapunov::{monitor_macro, MonitorOptions, Target};
use macro_model::solve::{exact, uniform_times, StepMethod, Stepper, Trajectory};
use macro_model::spectrum::{detailed_balance, equilibrium, spectrum};
use macro_model::RateMatrix;
use serde_json::{json, Value};
use std::path::PathBuf;

/// Relative tolerance of the detailed-balance test (Eq 7) in the summary.
const DETAILED_BALANCE_TOLERANCE: f64 = 1e-9;

/// Most output samples (T / dt) and most RK4 steps a solution may take:
/// bounds the memory of the trajectories (a few hundred bytes a sample).
pub const MAX_SAMPLES: usize = 10_000_000;

/// The largest RK4 step is this over the largest exit rate, so the check's
/// own error (~(h k)^4) is far below any difference worth reporting.
const RK4_STEP_TIMES_RATE: f64 = 0.01;

/// Where K comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum KSource {
    /// Rows of K in the macro convention (`--k`).
    Rows(Vec<Vec<f64>>),
    /// The `K` of a `forager calibrate` rates.json (`--rates`).
    File(PathBuf),
}

impl KSource {
    /// K, and the name of the flag it came from (for messages and the summary).
    pub fn load(&self) -> Result<(RateMatrix, String)> {
        let (rows, flag) = match self {
            KSource::Rows(rows) => (rows.clone(), "--k".to_string()),
            KSource::File(path) => {
                let flag = format!("--rates {}", path.display());
                let rates = Rates::read(path).context("--rates")?;
                if rates.k.is_empty() {
                    return Err(bad_input(format!(
                        "{flag}: no field \"K\" (an array of rows, as forager calibrate writes)"
                    )));
                }
                if !rates.tasks.is_empty() && rates.tasks.len() != rates.k.len() {
                    return Err(bad_input(format!(
                        "{flag}: field \"tasks\" names {} tasks but \"K\" has {} rows",
                        rates.tasks.len(),
                        rates.k.len()
                    )));
                }
                (rates.k, flag)
            }
        };
        let k = RateMatrix::from_k_rows(&rows).map_err(|e| bad_input(format!("{flag}: {e}")))?;
        Ok((k, flag))
    }
}

/// The RK4 step of the cross-check for the output step `dt`, and the
/// sub-steps per output step.
fn rk4_substeps(k: &RateMatrix, dt: f64) -> (f64, f64) {
    let substeps = (dt * k.max_exit_rate() / RK4_STEP_TIMES_RATE).ceil().max(1.0);
    (dt / substeps, substeps)
}

/// Refuses a grid whose samples, or whose RK4 cross-check, would exceed
/// [`MAX_SAMPLES`], before anything is allocated.
fn check_budget(k: &RateMatrix, t_end: f64, dt: f64) -> Result<()> {
    // Both are finite and > 0 here, so the ratios are numbers or +inf.
    let samples = t_end / dt;
    if samples > MAX_SAMPLES as f64 {
        return Err(bad_input(format!(
            "--dt {dt:?} with --t-end {t_end:?}: gives {samples:e} output samples; at most {MAX_SAMPLES} are allowed (raise --dt or lower --t-end)"
        )));
    }
    let (h, _) = rk4_substeps(k, dt);
    let steps = t_end / h;
    if steps > MAX_SAMPLES as f64 {
        return Err(bad_input(format!(
            "--t-end {t_end:?}: the RK4 cross-check (step {h:e}, at most {RK4_STEP_TIMES_RATE} / the largest exit rate) takes {steps:e} steps; at most {MAX_SAMPLES} are allowed (lower --t-end)"
        )));
    }
    Ok(())
}

/// RK4 on a sub-step of the output step, compared with the exact solution
/// on the output grid.
fn rk4_cross_check(k: &RateMatrix, x0: &[f64], dt: f64, t_end: f64, exact: &Trajectory) -> Result<Value> {
    let (h, substeps) = rk4_substeps(k, dt);
    let substeps = substeps as usize;
    let rk4 = Stepper::new(h, StepMethod::Rk4)?.integrate(k, x0, 0.0, t_end)?;
    let n = rk4.trajectory.len();
    let max_abs_diff = exact
        .x
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let at = if i + 1 == exact.len() { n - 1 } else { (i * substeps).min(n - 1) };
            x.iter().zip(&rk4.trajectory.x[at]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    Ok(json!({
        "method": "rk4",
        "step": h,
        "steps": rk4.stats.steps,
        "max_abs_diff": max_abs_diff,
        "mass_error_max": rk4.stats.mass_error_max,
    }))
}

/// Solves and monitors dx/dt = Kx for K from `source`, from `opts.x0` to
/// `opts.t_end` every `opts.dt`.
pub fn run(source: &KSource, opts: &MacroOptions) -> Result<MacroRun> {
    opts.check()?;
    let (k, flag) = source.load()?;
    let m = k.m();
    let x0 = opts
        .x0_for(m, &format!("K ({flag}) is {m} x {m}"))?
        .ok_or_else(|| bad_input("--x0: required with --k or --rates"))?;
    let t_end = opts.t_end.ok_or_else(|| bad_input("--t-end: required with --k or --rates"))?;
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(bad_input(format!("--t-end {t_end}: must be a finite number > 0")));
    }
    let dt = opts.dt.unwrap_or(t_end / 1000.0);
    if !(dt.is_finite() && dt > 0.0 && dt <= t_end) {
        return Err(bad_input(format!("--dt {dt}: must be a finite number > 0 and <= --t-end {t_end}")));
    }
    check_budget(&k, t_end, dt)?;
    let eq = equilibrium(&k).map_err(flagged(&flag))?;
    let (target, target_source) = match opts.target_for(m)? {
        Some(t) => (t, "--target"),
        None => (
            Target::new(eq.x_bar.clone()).context("the equilibrium of K cannot be a Lyapunov target")?,
            "equilibrium of K",
        ),
    };
    let spec = spectrum(&k)?;
    let balance = detailed_balance(&k, &eq.x_bar, DETAILED_BALANCE_TOLERANCE)?;

    let times = uniform_times(t_end, dt)?;
    let solution = exact(&k, &x0, &times)?;
    let tolerance = opts.model_tolerance(macro_model::lyapunov::v(&x0, &target));
    let series =
        monitor_macro(&k, &solution.trajectory, &target, MonitorOptions::new(tolerance, opts.epsilon)?)?;
    let cross = rk4_cross_check(&k, &x0, dt, t_end, &solution.trajectory)?;

    let summary = json!({
        "mode": "macro",
        "source": flag,
        "tasks": m,
        "K": k.k_rows(),
        "x0": x0,
        "t_end": t_end,
        "dt": dt,
        "target": target.x_bar(),
        "target_source": target_source,
        "equilibrium": eq.x_bar,
        "equilibrium_diagnostics": {"residual": eq.residual, "sigma_min": eq.sigma_min, "sigma_next": eq.sigma_next},
        "eigenvalues": spec.eigenvalues,
        "spectral_gap": spec.gap,
        "relaxation_time": spec.gap.map(|g| 1.0 / g),
        "detailed_balance": balance.holds,
        "detailed_balance_diagnostics": balance,
        "lyapunov": lyapunov_json(&series.report, AUTO_TOLERANCE_RULE, tolerance),
        "mass_error_max": solution.stats.mass_error_max,
        "min_fraction": solution.stats.min_fraction,
        "cross_check": cross,
    });
    let r = &series.report;
    let headline = format!(
        "macro: M = {m}, equilibrium {:?}, gap {}, V {:.4e} -> {:.4e} ({})",
        eq.x_bar,
        spec.gap.map_or("none".into(), |g| format!("{g:.4}")),
        r.initial,
        r.final_value,
        verdict(r)
    );
    Ok(MacroRun {
        trajectory_csv: trajectory_csv(&solution.trajectory, &series.v, &series.dv_dt, &[]),
        summary,
        headline,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_huge_t_end_is_refused_by_the_budget_with_or_without_dt() {
        let k = RateMatrix::from_k_rows(&[vec![-0.1, 0.2], vec![0.1, -0.2]]).unwrap();
        for (t_end, dt) in [(1e20, 1e17), (1e20, 1.0), (1e300, 1e-300)] {
            let e = check_budget(&k, t_end, dt).unwrap_err();
            assert!(e.is_bad_input() && e.to_string().contains("at most 10000000 are allowed"), "{e}");
        }
        check_budget(&k, 2000.0, 2.0).unwrap();
    }
}
