//! `forager macro --rates-timeseries FILE.csv`: Eq 1-2 driven by the rates a
//! micro run showed, side by side with that run.
//!
//! `forager calibrate` writes `rates_timeseries.csv` with, for every step s,
//! the micro mean task fractions and the Eq 5 rates of the update s-1 -> s
//! (per step, over a moving window, the fitted constant and the feedback
//! model's). Here K(t) is piecewise constant, one window [s-1, s) per step,
//! from the chosen rate column; x(t) is solved from x(0) (the micro
//! fractions at step 0 unless --x0), V(t) (Eq 8) and dV/dt = sum_i
//! (x_i - x_bar_i)/x_bar_i (K(t) x)_i (Eq 9) are monitored along it, and the
//! solution is compared with the micro fractions. The one-step reading
//! follows `calibrate --time-model`: `euler` (x(s) = (I + K_s) x(s-1); with
//! the per-step column this reproduces the micro means) or `exact`
//! (x(s) = e^{K_s} x(s-1)).

use super::calibrate::{edge_label, TimeArg};
use super::macro_cmd::{flagged, lyapunov_json, parse_list, parse_target, trajectory_csv, verdict, Args};
use crate::error::bad_input;
use crate::error::Result;
use crate::output::Staged;
use macro_model::graph::TransitionGraph;
use macro_model::lyapunov::{LyapunovMonitor, MonitorOptions, Target};
use macro_model::rates::{Rate, RateMatrix};
use macro_model::solve::{check_distribution, PiecewiseConstant, RateSchedule, StepMethod, Stepper};
use macro_model::spectrum::equilibrium;
use serde_json::json;
use std::path::Path;

/// Which rates of rates_timeseries.csv drive K(t).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RateColumn {
    /// The Eq 5 estimate over the centred moving window (`k_ij_window`).
    Window,
    /// The Eq 5 estimate of each single step (`k_ij`).
    Step,
    /// The fitted constant K (`k_ij_fitted`): the constant-rate model.
    Fitted,
    /// The feedback model's rates at the micro observations (`k_ij_feedback`).
    Feedback,
}

impl RateColumn {
    fn suffix(self) -> &'static str {
        match self {
            RateColumn::Window => "_window",
            RateColumn::Step => "",
            RateColumn::Fitted => "_fitted",
            RateColumn::Feedback => "_feedback",
        }
    }

    fn name(self) -> &'static str {
        match self {
            RateColumn::Window => "window",
            RateColumn::Step => "step",
            RateColumn::Fitted => "fitted",
            RateColumn::Feedback => "feedback",
        }
    }
}

/// What the file holds, checked.
struct RatesTable {
    tasks: Vec<String>,
    /// Micro mean fractions at steps 0..=S.
    micro: Vec<Vec<f64>>,
    /// K of the windows [s-1, s), s = 1..=S.
    windows: Vec<RateMatrix>,
    /// The fitted constant K, when the file has its columns.
    fitted: Option<RateMatrix>,
    /// Rate cells left empty (no robots in the task left, or no feedback
    /// model): read as rate 0.
    undefined: usize,
}

/// Runs `forager macro --rates-timeseries`.
pub(super) fn exec(
    args: &Args,
    path: &Path,
    column: RateColumn,
    time: TimeArg,
    tolerance: Option<f64>,
) -> Result<()> {
    let flag = format!("--rates-timeseries {}", path.display());
    if args.dt.is_some() {
        return Err(bad_input(
            "--dt: not with --rates-timeseries (K(t) changes every step; the solution is sampled once a step)",
        ));
    }
    let table = read_table(path, &flag, column)?;
    let m = table.tasks.len();
    let steps = table.windows.len();
    let (x0, x0_source) = match &args.x0 {
        Some(text) => {
            let x = parse_list("--x0", text)?;
            if x.len() != m {
                return Err(bad_input(format!(
                    "--x0: has {} entries but {flag} has M = {m} tasks; give one fraction per task",
                    x.len()
                )));
            }
            (check_distribution("x0", &x, m).map_err(flagged("--x0"))?, "--x0")
        }
        None => (
            check_distribution("x0", &table.micro[0], m).map_err(flagged(&flag))?,
            "micro fractions at step 0",
        ),
    };
    let t_end = match args.t_end {
        None => steps,
        Some(t) if t.is_finite() && t >= 1.0 && t.fract() == 0.0 && t <= steps as f64 => t as usize,
        Some(t) => {
            return Err(bad_input(format!(
                "--t-end {t}: with --rates-timeseries a whole number of steps from 1 to {steps} (the file's last step)"
            )))
        }
    };
    let (target, target_source) = match (&args.target, &table.fitted) {
        (Some(text), _) => (parse_target(text, m)?, "--target".to_string()),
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

    let schedule = PiecewiseConstant::per_step(table.windows.clone())?;
    let method = match time {
        TimeArg::Euler => StepMethod::Euler,
        TimeArg::Exact => StepMethod::ExponentialMidpoint,
    };
    let solution = Stepper::new(1.0, method)?.integrate(&schedule, &x0, 0.0, t_end as f64)?;
    let traj = &solution.trajectory;

    let v0 = macro_model::lyapunov::v(&x0, &target);
    let tolerance = tolerance.unwrap_or(1e-12 * v0.max(1.0));
    let mut monitor = LyapunovMonitor::new(target.clone(), MonitorOptions::new(tolerance, args.epsilon)?);
    let (mut vs, mut dvs) = (Vec::with_capacity(traj.len()), Vec::with_capacity(traj.len()));
    for (t, x) in traj.t.iter().zip(&traj.x) {
        // dV/dt with the rates of the window starting at t (the last
        // window's at the end).
        let dx = schedule.at(*t).apply(x);
        let (v, dv) = monitor.observe_with_rate(*t, x, &dx)?;
        vs.push(v);
        dvs.push(dv);
    }
    let report = monitor.report();

    // The solution against the micro means, sample by sample.
    let (mut sum2, mut count, mut max_abs, mut max_abs_at) = (0.0, 0usize, 0.0f64, 0usize);
    for (n, x) in traj.x.iter().enumerate() {
        for (a, b) in x.iter().zip(&table.micro[n]) {
            let d = (a - b).abs();
            sum2 += d * d;
            count += 1;
            if d > max_abs {
                (max_abs, max_abs_at) = (d, n);
            }
        }
    }
    let rms = (sum2 / count as f64).sqrt();
    let micro_columns: Vec<(String, Vec<f64>)> = (0..m)
        .map(|i| (format!("x_{i}_micro"), (0..traj.len()).map(|n| table.micro[n][i]).collect()))
        .collect();
    let extra: Vec<(&str, &[f64])> = micro_columns.iter().map(|(n, c)| (n.as_str(), c.as_slice())).collect();

    let staged = Staged::new(&args.out)?;
    std::fs::write(staged.file("trajectory.csv"), trajectory_csv(traj, &vs, &dvs, &extra))?;
    let summary = json!({
        "mode": "rates-timeseries",
        "source": flag,
        "tasks": m,
        "task_names": table.tasks,
        "rate_column": column.name(),
        "time_model": time.name(),
        "steps": t_end,
        "x0": x0,
        "x0_source": x0_source,
        "target": target.x_bar(),
        "target_source": target_source,
        "undefined_rates": table.undefined,
        "lyapunov": lyapunov_json(&report, "1e-12 x max(1, V(0))", tolerance),
        "mass_error_max": solution.stats.mass_error_max,
        "min_fraction": solution.stats.min_fraction,
        "agreement": {
            "rms": rms,
            "max_abs": max_abs,
            "max_abs_at": traj.t[max_abs_at],
            "final_abs": traj.x[traj.len() - 1].iter().zip(&table.micro[traj.len() - 1])
                .map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
        },
    });
    std::fs::write(staged.file("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
    let out = staged.commit()?;
    let verdict = verdict(&report);
    eprintln!(
        "macro: K(t) from {} rates over {t_end} steps ({}); rms vs micro {rms:.4}, V {:.4e} -> {:.4e} ({verdict}) -> {}",
        column.name(),
        time.name(),
        report.initial,
        report.final_value,
        out.display()
    );
    Ok(())
}

fn read_table(path: &Path, flag: &str, column: RateColumn) -> Result<RatesTable> {
    let file = std::fs::File::open(path).map_err(|e| bad_input(format!("{flag}: cannot read: {e}")))?;
    let mut rd = csv::ReaderBuilder::new().has_headers(true).from_reader(file);
    let head: Vec<String> = rd
        .headers()
        .map_err(|e| bad_input(format!("{flag}: not CSV: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    let at = |name: &str| head.iter().position(|h| h == name);
    if at("step") != Some(0) {
        return Err(bad_input(format!(
            "{flag}: the first column must be \"step\" (forager calibrate's rates_timeseries.csv)"
        )));
    }
    let tasks: Vec<String> = head
        .iter()
        .filter_map(|h| h.strip_prefix("x_").and_then(|r| r.strip_suffix("_micro")).map(str::to_string))
        .collect();
    if tasks.len() < 2 {
        return Err(bad_input(format!(
            "{flag}: needs x_<task>_micro columns for at least 2 tasks (forager calibrate's rates_timeseries.csv)"
        )));
    }
    let m = tasks.len();
    let micro_cols: Vec<usize> =
        tasks.iter().map(|t| at(&format!("x_{t}_micro")).expect("found above")).collect();
    // The edges are the pairs whose rate columns are there.
    let mut edges = Vec::new();
    let mut fitted_edges = Vec::new();
    for i in 0..m {
        for j in (0..m).filter(|&j| j != i) {
            let label = edge_label(&tasks, i, j);
            if let Some(c) = at(&format!("{label}{}", column.suffix())) {
                edges.push((i, j, c));
            }
            if let Some(c) = at(&format!("{label}_fitted")) {
                fitted_edges.push((i, j, c));
            }
        }
    }
    if edges.is_empty() {
        return Err(bad_input(format!(
            "{flag}: has no rate columns k_<from><to>{} for --rate-column {}",
            column.suffix(),
            column.name()
        )));
    }
    let graph_of = |list: &[(usize, usize, usize)]| {
        TransitionGraph::new(m, &list.iter().map(|&(i, j, _)| (i, j)).collect::<Vec<_>>())
            .map_err(flagged(flag))
    };
    let graph = graph_of(&edges)?;
    let fitted_graph = graph_of(&fitted_edges)?;

    let mut micro = Vec::new();
    let mut windows = Vec::new();
    let mut fitted = None;
    let mut undefined = 0;
    for (n, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{flag}: row {}: {e}", n + 2)))?;
        let cell = |c: usize| -> Result<Option<f64>> {
            let text = rec.get(c).unwrap_or("").trim();
            if text.is_empty() {
                return Ok(None);
            }
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(bad_input(format!(
                    "{flag}: row {} column {}: {text:?} is not a finite number",
                    n + 2,
                    head[c]
                ))),
            }
        };
        match cell(0)? {
            Some(s) if s == n as f64 => {}
            other => {
                return Err(bad_input(format!(
                    "{flag}: row {}: step {} where {n} was expected (steps must run 0, 1, 2, ...)",
                    n + 2,
                    other.map_or("(empty)".to_string(), |s| s.to_string())
                )))
            }
        }
        let x = micro_cols
            .iter()
            .map(|&c| {
                cell(c)?.ok_or_else(|| bad_input(format!("{flag}: row {}: {} is empty", n + 2, head[c])))
            })
            .collect::<Result<Vec<f64>>>()?;
        micro.push(x);
        let rates = |list: &[(usize, usize, usize)],
                     graph: &TransitionGraph,
                     undefined: &mut usize|
         -> Result<RateMatrix> {
            let mut rates = Vec::with_capacity(list.len());
            for &(i, j, c) in list {
                let value = match cell(c)? {
                    Some(v) if v < 0.0 => {
                        return Err(bad_input(format!(
                            "{flag}: row {} column {}: rate {v} is negative; rates must be >= 0",
                            n + 2,
                            head[c]
                        )))
                    }
                    Some(v) => v,
                    None => {
                        *undefined += 1;
                        0.0
                    }
                };
                rates.push(Rate { from: i, to: j, value });
            }
            RateMatrix::from_rates(graph.clone(), &rates).map_err(flagged(flag))
        };
        if n == 1 && !fitted_edges.is_empty() {
            let mut ignore = 0;
            fitted = Some(rates(&fitted_edges, &fitted_graph, &mut ignore)?);
        }
        // Row s >= 1 holds the rates of the update s-1 -> s.
        if n >= 1 {
            windows.push(rates(&edges, &graph, &mut undefined)?);
        }
    }
    if windows.is_empty() {
        return Err(bad_input(format!("{flag}: has no steps after step 0")));
    }
    Ok(RatesTable { tasks, micro, windows, fitted, undefined })
}
