//! Eq 1-2 driven by the rates a micro run showed (`forager macro
//! --rates-timeseries rates_timeseries.csv`), side by side with that run.
//!
//! `forager calibrate` writes, for every step s, the micro mean task
//! fractions and the Eq 5 rates of the update s-1 -> s (per step, over a
//! moving window, the fitted constant and the feedback model's). Here K(t)
//! is piecewise constant, one window [s-1, s) per step, from the chosen rate
//! column; x(t) is solved from x(0) (the micro fractions at step 0 unless
//! given), V(t) (Eq 8) and dV/dt = sum_i (x_i - x_bar_i)/x_bar_i (K(t) x)_i
//! (Eq 9) are monitored along it, and the solution is compared with the
//! micro fractions. The one-step reading follows `calibrate --time-model`:
//! Euler (x(s) = (I + K_s) x(s-1); with the per-step column this reproduces
//! the micro means) or exact (x(s) = e^{K_s} x(s-1)).

use super::AUTO_TOLERANCE_RULE;
use super::{flagged, lyapunov_json, monitor_with_rates, trajectory_csv, verdict, MacroOptions, MacroRun};
use crate::error::{bad_input, Context, Result};
use crate::records::rates_timeseries::{RateKind, RatesTimeseries, Series};
use calibration::TimeModel;
use macro_model::graph::TransitionGraph;
use macro_model::lyapunov::Target;
use macro_model::rates::{Rate, RateMatrix};
use macro_model::solve::{check_distribution, PiecewiseConstant, RateSchedule, StepMethod, Stepper};
use macro_model::spectrum::equilibrium;
use serde_json::json;
use std::path::Path;

/// The K of every window [s-1, s) from one rate column of the table.
struct Windows {
    /// K of the windows, s = 1..=S.
    ks: Vec<RateMatrix>,
    /// The fitted constant K, when the file has its columns.
    fitted: Option<RateMatrix>,
    /// Rate cells left empty (no robots in the task left, or no feedback
    /// model): read as rate 0.
    undefined: usize,
}

/// The edges (i, j) whose `kind` column is in the table, with the graph.
fn edges_of(table: &RatesTimeseries, kind: RateKind, flag: &str) -> Result<(Vec<Series>, TransitionGraph)> {
    let m = table.tasks.len();
    let series: Vec<Series> = (0..m)
        .flat_map(|from| (0..m).filter(move |&to| to != from).map(move |to| Series::Rate { from, to, kind }))
        .filter(|s| table.column(*s).is_some())
        .collect();
    let pairs: Vec<(usize, usize)> = series
        .iter()
        .map(|s| match *s {
            Series::Rate { from, to, .. } => (from, to),
            _ => unreachable!("rate series only"),
        })
        .collect();
    Ok((series, TransitionGraph::new(m, &pairs).map_err(flagged(flag))?))
}

/// K at row `row` from the `series` columns: empty cells count as 0 (and
/// in `undefined`), a negative rate is refused.
fn k_at(
    table: &RatesTimeseries,
    series: &[Series],
    graph: &TransitionGraph,
    row: usize,
    undefined: &mut usize,
    flag: &str,
) -> Result<RateMatrix> {
    let mut rates = Vec::with_capacity(series.len());
    for s in series {
        let Series::Rate { from, to, .. } = *s else { unreachable!("rate series only") };
        let value = match table.column(*s).expect("present")[row] {
            Some(v) if v < 0.0 => {
                return Err(bad_input(format!(
                    "{flag}: row {} column {}: rate {v} is negative; rates must be >= 0",
                    row + 2,
                    s.name(&table.tasks)
                )))
            }
            Some(v) => v,
            None => {
                *undefined += 1;
                0.0
            }
        };
        rates.push(Rate { from, to, value });
    }
    RateMatrix::from_rates(graph.clone(), &rates).map_err(flagged(flag))
}

fn windows(table: &RatesTimeseries, kind: RateKind, flag: &str) -> Result<Windows> {
    let (series, graph) = edges_of(table, kind, flag)?;
    if series.is_empty() {
        return Err(bad_input(format!(
            "{flag}: has no rate columns k_<from><to>{} for --rate-column {}",
            kind.suffix(),
            kind.name()
        )));
    }
    let (fitted_series, fitted_graph) = edges_of(table, RateKind::Fitted, flag)?;
    let mut undefined = 0;
    let mut ks = Vec::with_capacity(table.rows());
    let mut fitted = None;
    for row in 1..table.rows() {
        if row == 1 && !fitted_series.is_empty() {
            fitted = Some(k_at(table, &fitted_series, &fitted_graph, row, &mut 0, flag)?);
        }
        // Row s >= 1 holds the rates of the update s-1 -> s.
        ks.push(k_at(table, &series, &graph, row, &mut undefined, flag)?);
    }
    if ks.is_empty() {
        return Err(bad_input(format!("{flag}: has no steps after step 0")));
    }
    Ok(Windows { ks, fitted, undefined })
}

/// Solves dx/dt = K(t) x with K(t) from the `kind` columns of the table at
/// `path`, read the way `time` says, beside the micro fractions.
pub fn run(path: &Path, kind: RateKind, time: TimeModel, opts: &MacroOptions) -> Result<MacroRun> {
    opts.check()?;
    let flag = format!("--rates-timeseries {}", path.display());
    if opts.dt.is_some() {
        return Err(bad_input(
            "--dt: not with --rates-timeseries (K(t) changes every step; the solution is sampled once a step)",
        ));
    }
    let table = RatesTimeseries::read(path).context("--rates-timeseries")?;
    let w = windows(&table, kind, &flag)?;
    let m = table.tasks.len();
    let steps = w.ks.len();
    let (x0, x0_source) = match opts.x0_for(m, &format!("{flag} has M = {m} tasks"))? {
        Some(x) => (x, "--x0"),
        None => (
            check_distribution("x0", &table.micro(0), m).map_err(flagged(&flag))?,
            "micro fractions at step 0",
        ),
    };
    let t_end = match opts.t_end {
        None => steps,
        Some(t) if t.is_finite() && t >= 1.0 && t.fract() == 0.0 && t <= steps as f64 => t as usize,
        Some(t) => {
            return Err(bad_input(format!(
                "--t-end {t}: with --rates-timeseries a whole number of steps from 1 to {steps} (the file's last step)"
            )))
        }
    };
    let (target, target_source) = match (opts.target_for(m)?, &w.fitted) {
        (Some(t), _) => (t, "--target".to_string()),
        (None, Some(k)) => {
            let eq = equilibrium(k).map_err(flagged(&flag))?;
            let target = Target::new(eq.x_bar).map_err(|e| {
                bad_input(format!(
                    "{flag}: the fitted K's equilibrium cannot be a Lyapunov target ({e}); give --target"
                ))
            })?;
            (target, "equilibrium of the fitted constant K (the k_*_fitted columns)".to_string())
        }
        (None, None) => {
            return Err(bad_input(format!(
                "{flag}: has no k_*_fitted columns to take the Lyapunov target from; give --target"
            )))
        }
    };

    let schedule = PiecewiseConstant::per_step(w.ks)?;
    let method = match time {
        TimeModel::Exact => StepMethod::ExponentialMidpoint,
        _ => StepMethod::Euler,
    };
    let solution = Stepper::new(1.0, method)?.integrate(&schedule, &x0, 0.0, t_end as f64)?;
    let traj = &solution.trajectory;
    // dV/dt with the rates of the window starting at t (the last window's at the end).
    let (vs, dvs, report, tolerance) =
        monitor_with_rates(traj, &target, opts, |n| schedule.at(traj.t[n]).apply(&traj.x[n]))?;

    // The solution against the micro means, sample by sample.
    let micro: Vec<Vec<f64>> = (0..traj.len()).map(|n| table.micro(n)).collect();
    let (mut sum2, mut count, mut max_abs, mut max_abs_at) = (0.0, 0usize, 0.0f64, 0usize);
    for (n, x) in traj.x.iter().enumerate() {
        for (a, b) in x.iter().zip(&micro[n]) {
            let d = (a - b).abs();
            sum2 += d * d;
            count += 1;
            if d > max_abs {
                (max_abs, max_abs_at) = (d, n);
            }
        }
    }
    let rms = (sum2 / count as f64).sqrt();
    let micro_columns: Vec<(String, Vec<f64>)> =
        (0..m).map(|i| (format!("x_{i}_micro"), micro.iter().map(|x| x[i]).collect())).collect();
    let extra: Vec<(&str, &[f64])> = micro_columns.iter().map(|(n, c)| (n.as_str(), c.as_slice())).collect();
    let last = traj.len() - 1;
    let summary = json!({
        "mode": "rates-timeseries",
        "source": flag,
        "tasks": m,
        "task_names": table.tasks,
        "rate_column": kind.name(),
        "time_model": time.name(),
        "steps": t_end,
        "x0": x0,
        "x0_source": x0_source,
        "target": target.x_bar(),
        "target_source": target_source,
        "undefined_rates": w.undefined,
        "lyapunov": lyapunov_json(&report, AUTO_TOLERANCE_RULE, tolerance),
        "mass_error_max": solution.stats.mass_error_max,
        "min_fraction": solution.stats.min_fraction,
        "agreement": {
            "rms": rms,
            "max_abs": max_abs,
            "max_abs_at": traj.t[max_abs_at],
            "final_abs": traj.x[last].iter().zip(&micro[last]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
        },
    });
    let headline = format!(
        "macro: K(t) from {} rates over {t_end} steps ({}); rms vs micro {rms:.4}, V {:.4e} -> {:.4e} ({})",
        kind.name(),
        time.name(),
        report.initial,
        report.final_value,
        verdict(&report)
    );
    Ok(MacroRun { trajectory_csv: trajectory_csv(traj, &vs, &dvs, &extra), summary, headline })
}
