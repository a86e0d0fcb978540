//! `forager macro`: the reaction-rate model dx/dt = Kx (Eq 1-2) and the
//! Lyapunov monitor of Section III, on a given K or on a micro run.
//!
//! `--rates FILE.json | --k ROWS` solves the model exactly from `--x0` to
//! `--t-end` (cross-checked by RK4) and monitors V (Eq 8) against
//! `--target` or K's equilibrium; `--from SIMDIR` monitors V of a
//! `forager simulate` run's task fractions against Appendix A (Eq 24) or
//! `--target`; `--rates-timeseries FILE.csv` solves it with the K(t) a micro
//! run showed (`forager calibrate`'s rates_timeseries.csv, see
//! `macro_timeseries.rs`) beside that run. Every way DIR gets
//! `trajectory.csv` and `summary.json`.

use super::calibrate::TimeArg;
use super::macro_timeseries::RateColumn;
use crate::error::bad_input;
use crate::error::{Context, Result};
use crate::output::Staged;
use macro_model::appendix_a::{predictions, target_from_n_storing, Predictions};
use macro_model::lyapunov::{
    monitor_macro, monitor_micro, noise_band, LyapunovReport, MicroOptions, MonitorOptions, NoiseBand, Target,
};
use macro_model::solve::{check_distribution, exact, uniform_times, StepMethod, Stepper, Trajectory};
use macro_model::spectrum::{detailed_balance, equilibrium, spectrum};
use macro_model::{MacroError, RateMatrix};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Relative tolerance of the detailed-balance test (Eq 7) in the summary.
const DETAILED_BALANCE_TOLERANCE: f64 = 1e-9;

/// Most output samples (--t-end / --dt) a solution may have: bounds the
/// memory of the trajectory (a few hundred bytes a sample).
const MAX_SAMPLES: usize = 10_000_000;

/// Options of `forager macro`.
///
/// Tasks are 0-based indices; for the foraging model 0 = harvesting,
/// 1 = storing.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("model").required(true).args(["rates", "k", "from", "rates_timeseries", "feedback"])))]
pub struct Args {
    /// Rate matrix K from `forager calibrate` (its rates.json; the "K" field,
    /// row-major, macro convention as for --k).
    #[arg(long, value_name = "FILE.json")]
    pub rates: Option<PathBuf>,
    /// Rate matrix K itself, rows separated by ';' and entries by ',', e.g.
    /// "-0.3,0.2;0.3,-0.2". Macro convention, dx/dt = Kx: the off-diagonal
    /// K[j][i] = k_ij >= 0 is the rate from task i to task j and every column
    /// sums to 0 (K_ii = -sum of column i's other entries). This is the
    /// transpose of the paper's Eq 3.
    #[arg(long, value_name = "ROWS", allow_hyphen_values = true)]
    pub k: Option<String>,
    /// A `forager simulate` output folder: monitor V(t) of its task fractions
    /// (timeseries.csv, t = step) against Appendix A (summary.json, else Eq 24
    /// from scenario.toml's radii) or --target.
    #[arg(long, value_name = "SIMDIR")]
    pub from: Option<PathBuf>,
    /// A `forager calibrate` rates_timeseries.csv: solve dx/dt = K(t) x with
    /// K(t) constant over each step [s-1, s) at that step's rates
    /// (--rate-column), from the micro fractions at step 0 (or --x0) to the
    /// last step (or --t-end), beside the micro fractions; V against
    /// --target or the fitted constant K's equilibrium.
    #[arg(long, value_name = "FILE.csv")]
    pub rates_timeseries: Option<PathBuf>,
    /// A `forager calibrate` rates.json with a "feedback" block: run that
    /// closed-loop feedback model (rates from the cache, the storing
    /// fraction and the demand memory) from its start state (or --x0) for
    /// --t-end steps [default: the file's steps]; V against --target or the
    /// model's end state.
    #[arg(long, value_name = "FILE.json")]
    pub feedback: Option<PathBuf>,
    /// Which rates drive K(t) with --rates-timeseries: `window` (Eq 5 over
    /// the moving window), `step` (Eq 5 per step), `fitted` (the constant
    /// fit) or `feedback` (the feedback model at the micro observations)
    /// [default: window].
    #[arg(long, value_enum)]
    pub rate_column: Option<RateColumn>,
    /// How one step maps onto dx/dt = K x with --rates-timeseries, as in
    /// `forager calibrate`: `euler` (x(s) = (I + K_s) x(s-1)) or `exact`
    /// (x(s) = exp(K_s) x(s-1)) [default: euler].
    #[arg(long, value_enum)]
    pub time_model: Option<TimeArg>,
    /// Initial task fractions x(0), one per task, summing to 1 (required
    /// with --rates/--k; with --rates-timeseries [default: the micro
    /// fractions at step 0]).
    #[arg(
        long,
        value_name = "a,b,...",
        allow_hyphen_values = true,
        conflicts_with = "from",
        required_unless_present_any = ["from", "rates_timeseries", "feedback"]
    )]
    pub x0: Option<String>,
    /// Lyapunov target x_bar, one fraction per task, each > 0 (V divides by
    /// it), summing to 1 [default: the equilibrium of K; with --from:
    /// Appendix A].
    #[arg(long, value_name = "a,b,...", allow_hyphen_values = true)]
    pub target: Option<String>,
    /// End time T of the solution (required with --rates/--k; with
    /// --rates-timeseries a whole number of steps [default: the last]).
    #[arg(
        long,
        value_name = "T",
        allow_hyphen_values = true,
        conflicts_with = "from",
        required_unless_present_any = ["from", "rates_timeseries", "feedback"]
    )]
    pub t_end: Option<f64>,
    /// Output time step [default: T / 1000].
    #[arg(long, value_name = "D", allow_hyphen_values = true, conflicts_with = "from")]
    pub dt: Option<f64>,
    /// Level for lyapunov.time_below_epsilon: the first time after which V
    /// stays below it (on the smoothed V with --from).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub epsilon: f64,
    /// Allowed rise of V above its running minimum before it counts as not
    /// monotone: a number >= 0, or "auto" (macro: 1e-12 x max(1, V(0)),
    /// rounding; --from: the noise band of --noise-z when timeseries.csv has
    /// sd columns and summary.json the repeats, else six robust standard
    /// errors of the smoothed V). A number applies to the smoothed V.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    pub tolerance: String,
    /// Moving-average window (samples = steps) applied to V of a micro run
    /// before the monotonicity test (--from only; 1 = none).
    #[arg(long, default_value_t = 51)]
    pub window: usize,
    /// Half-width, in standard errors of the across-repeat mean, of the
    /// pointwise noise band of a micro V (--from only): V counts as rising
    /// only when its band at a later step lies wholly above the band at an
    /// earlier one.
    #[arg(long, default_value_t = 3.0)]
    pub noise_z: f64,
    /// Output folder: trajectory.csv and summary.json (replaced whole on
    /// success).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `forager macro`.
pub fn exec(args: Args) -> Result<()> {
    if !(args.epsilon.is_finite() && args.epsilon > 0.0) {
        return Err(bad_input(format!("--epsilon {}: must be a finite number > 0", args.epsilon)));
    }
    let tolerance = parse_tolerance(&args.tolerance)?;
    if let Some(path) = &args.rates_timeseries {
        let column = args.rate_column.unwrap_or(RateColumn::Window);
        return super::macro_timeseries::exec(
            &args,
            path,
            column,
            args.time_model.unwrap_or(TimeArg::Euler),
            tolerance,
        );
    }
    if args.rate_column.is_some() || args.time_model.is_some() {
        return Err(bad_input("--rate-column and --time-model: only with --rates-timeseries"));
    }
    if let Some(path) = &args.feedback {
        return super::macro_feedback::exec(&args, path, tolerance);
    }
    match &args.from {
        Some(dir) => exec_micro(&args, dir, tolerance),
        None => exec_macro(&args, tolerance),
    }
}

fn parse_tolerance(text: &str) -> Result<Option<f64>> {
    if text.trim() == "auto" {
        return Ok(None);
    }
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(Some(v)),
        _ => Err(bad_input(format!("--tolerance {text}: expected \"auto\" or a finite number >= 0"))),
    }
}

/// Parses "a,b,c" into numbers; `flag` names the option in messages.
pub(super) fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(n, s)| {
            let s = s.trim();
            s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                bad_input(format!(
                    "{flag}: entry {} is {s:?}, not a finite number; expected a,b,... (comma-separated)",
                    n + 1
                ))
            })
        })
        .collect()
}

/// Parses --k "r11,r12;r21,r22" into rows.
fn parse_k(text: &str) -> Result<Vec<Vec<f64>>> {
    let rows: Vec<Vec<f64>> = text
        .split(';')
        .enumerate()
        .map(|(r, row)| parse_list(&format!("--k row {}", r + 1), row))
        .collect::<Result<_>>()?;
    let m = rows.len();
    if let Some((r, row)) = rows.iter().enumerate().find(|(_, row)| row.len() != m) {
        return Err(bad_input(format!(
            "--k: row {} has {} entries but K has {m} rows; K must be square, rows separated by ';', entries by ','",
            r + 1,
            row.len()
        )));
    }
    Ok(rows)
}

/// K from --k or --rates, and the name of the flag it came from.
fn load_k(args: &Args) -> Result<(RateMatrix, String)> {
    let (rows, flag) = if let Some(text) = &args.k {
        (parse_k(text)?, "--k".to_string())
    } else {
        let path = args.rates.as_ref().expect("clap requires --rates, --k or --from");
        let flag = format!("--rates {}", path.display());
        (read_rates_file(path, &flag)?, flag)
    };
    let k = RateMatrix::from_k_rows(&rows).map_err(|e| bad_input(format!("{flag}: {e}")))?;
    Ok((k, flag))
}

/// The "K" field of a `forager calibrate` rates.json.
fn read_rates_file(path: &Path, flag: &str) -> Result<Vec<Vec<f64>>> {
    let text = std::fs::read_to_string(path).map_err(|e| bad_input(format!("{flag}: cannot read: {e}")))?;
    let doc: Value = serde_json::from_str(&text).map_err(|e| bad_input(format!("{flag}: not JSON: {e}")))?;
    let rows = doc.get("K").and_then(Value::as_array).ok_or_else(|| {
        bad_input(format!("{flag}: no field \"K\" (an array of rows, as forager calibrate writes)"))
    })?;
    let rows: Vec<Vec<f64>> = rows
        .iter()
        .enumerate()
        .map(|(j, row)| {
            let entries = row
                .as_array()
                .ok_or_else(|| bad_input(format!("{flag}: field \"K\"[{j}] is not an array")))?;
            entries
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    v.as_f64().ok_or_else(|| {
                        bad_input(format!("{flag}: field \"K\"[{j}][{i}] = {v} is not a number"))
                    })
                })
                .collect()
        })
        .collect::<Result<_>>()?;
    if let Some(tasks) = doc.get("tasks").and_then(Value::as_array) {
        if tasks.len() != rows.len() {
            return Err(bad_input(format!(
                "{flag}: field \"tasks\" names {} tasks but \"K\" has {} rows",
                tasks.len(),
                rows.len()
            )));
        }
    }
    Ok(rows)
}

pub(super) fn parse_target(text: &str, m: usize) -> Result<Target> {
    let x = parse_list("--target", text)?;
    if x.len() != m {
        return Err(bad_input(format!("--target: has {} entries but the model has M = {m} tasks", x.len())));
    }
    Target::new(x).map_err(|e| bad_input(format!("--target: {e}")))
}

/// Maps a model error on user input to bad input naming `flag`.
pub(super) fn flagged(flag: &str) -> impl Fn(MacroError) -> crate::error::Error + '_ {
    move |e| bad_input(format!("{flag}: {e}"))
}

fn exec_macro(args: &Args, tolerance: Option<f64>) -> Result<()> {
    let (k, flag) = load_k(args)?;
    let m = k.m();
    let x0_text = args.x0.as_deref().expect("clap requires --x0 without --from");
    let x0 = parse_list("--x0", x0_text)?;
    if x0.len() != m {
        return Err(bad_input(format!(
            "--x0: has {} entries but K ({flag}) is {m} x {m}; give one fraction per task",
            x0.len()
        )));
    }
    let x0 = check_distribution("x0", &x0, m).map_err(flagged("--x0"))?;
    let t_end = args.t_end.expect("clap requires --t-end without --from");
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(bad_input(format!("--t-end {t_end}: must be a finite number > 0")));
    }
    let dt = args.dt.unwrap_or(t_end / 1000.0);
    if !(dt.is_finite() && dt > 0.0 && dt <= t_end) {
        return Err(bad_input(format!("--dt {dt}: must be a finite number > 0 and <= --t-end {t_end}")));
    }
    // Both are finite and > 0 here, so the ratio is a number or +inf.
    let samples = t_end / dt;
    if samples > MAX_SAMPLES as f64 {
        return Err(bad_input(format!(
            "--dt {dt:?} with --t-end {t_end:?}: gives {samples:e} output samples; at most {MAX_SAMPLES} are allowed (raise --dt or lower --t-end)"
        )));
    }
    let eq = equilibrium(&k).map_err(flagged(&flag))?;
    let (target, target_source) = match &args.target {
        Some(text) => (parse_target(text, m)?, "--target"),
        None => (
            Target::new(eq.x_bar.clone()).context("the equilibrium of K cannot be a Lyapunov target")?,
            "equilibrium of K",
        ),
    };
    let spec = spectrum(&k)?;
    let balance = detailed_balance(&k, &eq.x_bar, DETAILED_BALANCE_TOLERANCE)?;

    let times = uniform_times(t_end, dt)?;
    let solution = exact(&k, &x0, &times)?;
    let v0 = macro_model::lyapunov::v(&x0, &target);
    let tolerance = tolerance.unwrap_or(1e-12 * v0.max(1.0));
    let series =
        monitor_macro(&k, &solution.trajectory, &target, MonitorOptions::new(tolerance, args.epsilon)?)?;
    let cross = rk4_cross_check(&k, &x0, dt, t_end, &solution.trajectory)?;

    let staged = Staged::new(&args.out)?;
    std::fs::write(
        staged.file("trajectory.csv"),
        trajectory_csv(&solution.trajectory, &series.v, &series.dv_dt, &[]),
    )?;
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
        "lyapunov": lyapunov_json(&series.report, "1e-12 x max(1, V(0))", tolerance),
        "mass_error_max": solution.stats.mass_error_max,
        "min_fraction": solution.stats.min_fraction,
        "cross_check": cross,
    });
    std::fs::write(staged.file("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
    let out = staged.commit()?;
    let r = &series.report;
    let verdict = verdict(r);
    eprintln!(
        "macro: M = {m}, equilibrium {:?}, gap {}, V {:.4e} -> {:.4e} ({verdict}) -> {}",
        eq.x_bar,
        spec.gap.map_or("none".into(), |g| format!("{g:.4}")),
        r.initial,
        r.final_value,
        out.display()
    );
    Ok(())
}

/// RK4 on a sub-step of the output step with h x (largest exit rate) <=
/// 0.01, so its error (~(h k)^4) is far below any difference worth
/// reporting, compared with the exact solution on the output grid.
fn rk4_cross_check(k: &RateMatrix, x0: &[f64], dt: f64, t_end: f64, exact: &Trajectory) -> Result<Value> {
    let substeps = ((dt * k.max_exit_rate() / 0.01).ceil() as usize).max(1);
    let h = dt / substeps as f64;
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

/// The monitor's verdict in a few words, for the closing line on stderr.
pub(super) fn verdict(r: &LyapunovReport) -> String {
    if r.monotone {
        "non-increasing".to_string()
    } else {
        format!("rises by {:.3e} by t = {}", r.max_increase, r.max_increase_at.unwrap_or(f64::NAN))
    }
}

pub(super) fn lyapunov_json(r: &LyapunovReport, auto_rule: &str, tolerance: f64) -> Value {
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
pub(super) fn trajectory_csv(
    traj: &Trajectory,
    v: &[f64],
    dv_dt: &[f64],
    extra: &[(&str, &[f64])],
) -> String {
    let mut out = String::from("t");
    for i in 0..traj.m() {
        write!(out, ",x_{i}").expect("write to String");
    }
    out.push_str(",V,dVdt");
    for (name, _) in extra {
        write!(out, ",{name}").expect("write to String");
    }
    out.push('\n');
    for (n, (t, x)) in traj.t.iter().zip(&traj.x).enumerate() {
        out.push_str(&fmt_num(*t));
        for xi in x {
            out.push(',');
            out.push_str(&fmt_num(*xi));
        }
        write!(out, ",{},{}", fmt_num(v[n]), fmt_num(dv_dt[n])).expect("write to String");
        for (_, column) in extra {
            write!(out, ",{}", fmt_num(column[n])).expect("write to String");
        }
        out.push('\n');
    }
    out
}

/// A `forager simulate` folder's task fractions and what it says about
/// Appendix A.
struct MicroRun {
    fractions: Trajectory,
    /// Standard errors of the fractions' across-repeat means, when the
    /// folder says how many repeats there were.
    standard_errors: Option<Vec<Vec<f64>>>,
    repeats: Option<f64>,
    robots: Option<f64>,
    appendix_a_fraction: Option<f64>,
    steady_storing_fraction: Option<f64>,
    predictions: Option<Predictions>,
}

fn read_micro_run(dir: &Path) -> Result<MicroRun> {
    let flag = format!("--from {}", dir.display());
    if !dir.is_dir() {
        return Err(bad_input(format!("{flag}: not a folder; expected forager simulate output")));
    }
    let (fractions, sds) = read_timeseries(&dir.join("timeseries.csv"), &flag)?;
    let summary: Option<Value> = match std::fs::read_to_string(dir.join("summary.json")) {
        Ok(text) => Some(
            serde_json::from_str(&text)
                .map_err(|e| bad_input(format!("{flag}: summary.json is not JSON: {e}")))?,
        ),
        Err(_) => None,
    };
    let scenario: Option<toml::Table> = match std::fs::read_to_string(dir.join("scenario.toml")) {
        Ok(text) => Some(
            text.parse::<toml::Table>()
                .map_err(|e| bad_input(format!("{flag}: scenario.toml is not TOML: {}", e.message())))?,
        ),
        Err(_) => None,
    };
    let field = |v: Option<&Value>, path: &[&str]| -> Option<f64> {
        path.iter().try_fold(v?, |v, key| v.get(key)).and_then(Value::as_f64)
    };
    let toml_num = |section: &str, key: &str| -> Option<f64> {
        let v = scenario.as_ref()?.get(section)?.get(key)?;
        v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
    };
    let robots = field(summary.as_ref(), &["robots"]).or_else(|| toml_num("swarm", "robots"));
    let repeats = field(summary.as_ref(), &["repeats"]).or_else(|| toml_num("run", "repeats"));
    let appendix_a_fraction = field(summary.as_ref(), &["appendix_a", "storing_fraction"]).or_else(|| {
        let n_s = field(summary.as_ref(), &["appendix_a", "n_storing"])?;
        Some(n_s / robots?)
    });
    let steady_storing_fraction = field(summary.as_ref(), &["steady_state", "storing_fraction", "mean"]);
    let predictions =
        match (toml_num("arena", "cache_outer_radius"), toml_num("arena", "harvest_outer_radius")) {
            (Some(r_s), Some(r_h)) => {
                let v_h = toml_num("swarm", "speed").unwrap_or(1.0);
                let v_s = v_h * toml_num("swarm", "storing_speed_factor").unwrap_or(1.0);
                let n = robots.unwrap_or(1.0);
                Some(
                    predictions(r_s, r_h, v_s, v_h, n)
                        .map_err(|e| bad_input(format!("{flag}: scenario.toml: {e}")))?,
                )
            }
            _ => None,
        };
    let standard_errors = match (sds, repeats) {
        (Some(sds), Some(r)) if r >= 2.0 => {
            Some(sds.iter().map(|row| row.iter().map(|sd| sd / r.sqrt()).collect()).collect())
        }
        _ => None,
    };
    Ok(MicroRun {
        fractions,
        standard_errors,
        repeats,
        robots,
        appendix_a_fraction,
        steady_storing_fraction,
        predictions,
    })
}

/// timeseries.csv as fractions (x_h, x_s) = (n_h, n_s) / (n_h + n_s),
/// t = step, and (when the sd columns are there) the across-repeat sd of
/// each fraction, sd(n) / (n_h + n_s).
fn read_timeseries(path: &Path, flag: &str) -> Result<(Trajectory, Option<Vec<Vec<f64>>>)> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| {
        bad_input(format!("{flag}: cannot read timeseries.csv ({e}); expected forager simulate output"))
    })?;
    let headers = reader.headers().map_err(|e| bad_input(format!("{flag}: timeseries.csv: {e}")))?.clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| bad_input(format!("{flag}: timeseries.csv has no column {name}")))
    };
    let (c_step, c_h, c_s) = (column("step")?, column("n_harvesting_mean")?, column("n_storing_mean")?);
    let sd_columns = column("n_harvesting_sd").ok().zip(column("n_storing_sd").ok());
    let (mut t, mut x, mut sds) = (Vec::new(), Vec::new(), Vec::new());
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad_input(format!("{flag}: timeseries.csv: {e}")))?;
        let num = |c: usize| -> Result<f64> {
            let value = record.get(c).and_then(|s| s.trim().parse::<f64>().ok()).filter(|v| v.is_finite());
            value.ok_or_else(|| {
                bad_input(format!(
                    "{flag}: timeseries.csv line {}: column {} is not a number",
                    line + 2,
                    &headers[c]
                ))
            })
        };
        let (step, n_h, n_s) = (num(c_step)?, num(c_h)?, num(c_s)?);
        let n = n_h + n_s;
        if !(n > 0.0 && n_h >= 0.0 && n_s >= 0.0) {
            return Err(bad_input(format!(
                "{flag}: timeseries.csv line {}: no robots (n_harvesting_mean + n_storing_mean = {n})",
                line + 2
            )));
        }
        t.push(step);
        x.push(vec![n_h / n, n_s / n]);
        if let Some((c_hsd, c_ssd)) = sd_columns {
            sds.push(vec![num(c_hsd)? / n, num(c_ssd)? / n]);
        }
    }
    let trajectory = Trajectory::new(t, x).map_err(|e| bad_input(format!("{flag}: timeseries.csv: {e}")))?;
    Ok((trajectory, sd_columns.map(|_| sds)))
}

fn exec_micro(args: &Args, dir: &Path, tolerance: Option<f64>) -> Result<()> {
    if args.window == 0 {
        return Err(bad_input("--window 0: the moving-average window must be >= 1 sample"));
    }
    if !(args.noise_z.is_finite() && args.noise_z >= 0.0) {
        return Err(bad_input(format!("--noise-z {}: must be a finite number >= 0", args.noise_z)));
    }
    let run = read_micro_run(dir)?;
    let (target, target_source) = match (&args.target, run.appendix_a_fraction, &run.predictions) {
        (Some(text), _, _) => (parse_target(text, 2)?, "--target".to_string()),
        (None, Some(x_s), _) => (
            target_from_n_storing(x_s, 1.0).map_err(flagged("--from summary.json appendix_a"))?,
            "summary.json appendix_a (Eq 24)".to_string(),
        ),
        (None, None, Some(p)) => (
            target_from_n_storing(p.eq24_storing_fraction, 1.0).map_err(flagged("--from scenario.toml"))?,
            "scenario.toml radii (Eq 24)".to_string(),
        ),
        (None, None, None) => {
            return Err(bad_input(format!(
            "--from {}: neither summary.json appendix_a nor scenario.toml arena radii found; give --target",
            dir.display()
        )))
        }
    };
    let options = MicroOptions { window: args.window, tolerance, epsilon: args.epsilon };
    let micro = monitor_micro(&run.fractions, &target, options)?;
    let band: Option<NoiseBand> = match &run.standard_errors {
        Some(se) => Some(noise_band(&run.fractions, se, &target, args.noise_z, 1)?),
        None => None,
    };
    let r = &micro.report;
    // The verdict: an explicit --tolerance on the smoothed V, else the noise
    // band when the folder allows one, else the smoothed V's auto tolerance.
    let (monotone, verdict_rule, verdict) = match (&band, tolerance) {
        (Some(b), None) => (
            b.monotone,
            format!(
                "no significant rise: V's pointwise band (x +- {} standard errors of the mean over {} \
                 repeats) never lies wholly above an earlier band",
                args.noise_z,
                run.repeats.unwrap_or(f64::NAN),
            ),
            format!(
                "rises beyond its noise by {:.3e} from t = {} to t = {}",
                b.significant_increase,
                b.from.unwrap_or(f64::NAN),
                b.at.unwrap_or(f64::NAN)
            ),
        ),
        _ => (
            r.monotone,
            if micro.tolerance_auto {
                format!(
                    "smoothed V rises by at most 6 x noise_sd / sqrt(window), noise_sd = 1.4826 x median \
                     |V - V_smoothed| = {} (no sd columns or repeats for a noise band)",
                    micro.noise_sd
                )
            } else {
                format!("smoothed V rises by at most --tolerance {}", r.tolerance)
            },
            format!(
                "smoothed V rises by {:.3e} (tolerance {:.3e}) from t = {} to t = {}",
                r.max_increase,
                r.tolerance,
                r.max_increase_from.unwrap_or(f64::NAN),
                r.max_increase_at.unwrap_or(f64::NAN)
            ),
        ),
    };
    let steady = run.steady_storing_fraction.unwrap_or_else(|| tail_mean_storing(&run.fractions));
    let nearest = run.predictions.map(|p| {
        let (d24, dtt) =
            ((p.eq24_storing_fraction - steady).abs(), (p.travel_time_storing_fraction - steady).abs());
        if d24 <= dtt {
            "eq24"
        } else {
            "travel_time"
        }
    });

    let staged = Staged::new(&args.out)?;
    let mut extra: Vec<(&str, &[f64])> = vec![("V_smoothed", &micro.v_smoothed)];
    if let Some(b) = &band {
        extra.push(("V_low", &b.v_low));
        extra.push(("V_high", &b.v_high));
    }
    let csv = trajectory_csv(&run.fractions, &micro.v_raw, &micro.dv_dt, &extra);
    std::fs::write(staged.file("trajectory.csv"), csv)?;
    let mut lyapunov = lyapunov_json(r, &verdict_rule, r.tolerance);
    lyapunov["monotone"] = json!(monotone);
    lyapunov["smoothed_monotone"] = json!(r.monotone);
    lyapunov["significant_increase"] = json!(band.as_ref().map(|b| b.significant_increase));
    lyapunov["significant_increase_from"] = json!(band.as_ref().and_then(|b| b.from));
    lyapunov["significant_increase_at"] = json!(band.as_ref().and_then(|b| b.at));
    lyapunov["noise_z"] = json!(band.as_ref().map(|b| b.z));
    let summary = json!({
        "mode": "micro",
        "source": dir.display().to_string(),
        "tasks": 2,
        "task_names": ["harvesting", "storing"],
        "robots": run.robots,
        "repeats": run.repeats,
        "target": target.x_bar(),
        "target_source": target_source,
        "equilibrium": [1.0 - steady, steady],
        "equilibrium_source": if run.steady_storing_fraction.is_some() {
            "summary.json steady_state.storing_fraction"
        } else {
            "mean of the last quarter of timeseries.csv"
        },
        "spectral_gap": Value::Null,
        "detailed_balance": Value::Null,
        "notes": "a micro run has no K: spectral_gap and detailed_balance are null (forager calibrate fits K)",
        "window": args.window,
        "noise_sd": micro.noise_sd,
        "lyapunov": lyapunov,
        "lyapunov_raw": {
            "initial": micro.v_raw.first(),
            "final": micro.v_raw.last(),
            "min": micro.v_raw.iter().copied().fold(f64::INFINITY, f64::min),
        },
        "predictions": run.predictions.map(|p| json!({
            "eq24_storing_fraction": p.eq24_storing_fraction,
            "travel_time_storing_fraction": p.travel_time_storing_fraction,
            "travel_time_note": "forager's extension (not in the paper): n_s v_s / r_s = n_h v_h / r_h",
            "micro_storing_fraction": steady,
            "nearest": nearest,
        })),
        "mass_error_max": run.fractions.mass_error_max(),
    });
    std::fs::write(staged.file("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
    let out = staged.commit()?;
    eprintln!(
        "macro --from: V {:.4e} -> {:.4e} (smoothed over {} steps) against {:?} ({target_source}); {} -> {}",
        r.initial,
        r.final_value,
        args.window,
        target.x_bar(),
        if monotone { "non-increasing within its noise".to_string() } else { verdict },
        out.display()
    );
    Ok(())
}

/// The storing fraction averaged over the last quarter of the series.
fn tail_mean_storing(fractions: &Trajectory) -> f64 {
    let n = fractions.len();
    let tail = &fractions.x[n - n.div_ceil(4)..];
    tail.iter().map(|x| x[1]).sum::<f64>() / tail.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    fn parse(line: &[&str]) -> std::result::Result<Args, clap::Error> {
        Cli::try_parse_from(std::iter::once("macro").chain(line.iter().copied())).map(|c| c.args)
    }

    #[test]
    fn command_lines_valid_and_invalid() {
        let ok: &[&[&str]] = &[
            &["--k", "-0.3,0.2;0.3,-0.2", "--x0", "1,0", "--t-end", "10", "--out", "o"],
            &[
                "--rates", "r.json", "--x0", "0.5,0.5", "--t-end", "5", "--dt", "0.1", "--target", "0.4,0.6",
                "--out", "o",
            ],
            &["--from", "sim", "--out", "o"],
            &["--from", "sim", "--window", "11", "--tolerance", "0.001", "--epsilon", "1e-4", "--out", "o"],
        ];
        for line in ok {
            assert!(parse(line).is_ok(), "{line:?}: {:?}", parse(line).err());
        }
        let bad: &[&[&str]] = &[
            &["--x0", "1,0", "--t-end", "10", "--out", "o"],
            &["--k", "-1,1;1,-1", "--rates", "r.json", "--x0", "1,0", "--t-end", "1", "--out", "o"],
            &["--k", "-1,1;1,-1", "--t-end", "1", "--out", "o"],
            &["--k", "-1,1;1,-1", "--x0", "1,0", "--out", "o"],
            &["--from", "sim", "--x0", "1,0", "--out", "o"],
            &["--from", "sim", "--t-end", "3", "--out", "o"],
            &["--k", "-1,1;1,-1", "--x0", "1,0", "--t-end", "1"],
            &["--k", "-1,1;1,-1", "--x0", "1,0", "--t-end", "x", "--out", "o"],
        ];
        for line in bad {
            assert!(parse(line).is_err(), "{line:?} parsed");
        }
        let a = parse(ok[0]).unwrap();
        assert_eq!((a.epsilon, a.tolerance.as_str(), a.window), (1e-3, "auto", 51));
    }

    #[test]
    fn k_rows_parse_and_ragged_or_non_numeric_k_is_bad_input() {
        assert_eq!(parse_k("-0.3, 0.2; 0.3, -0.2").unwrap(), vec![vec![-0.3, 0.2], vec![0.3, -0.2]]);
        let err = parse_k("-0.3,0.2;0.3").unwrap_err().to_string();
        assert!(err.contains("row 2 has 1 entries"), "{err}");
        let err = parse_k("-0.3,a;0.3,-0.2").unwrap_err().to_string();
        assert!(err.contains("--k row 1: entry 2"), "{err}");
        assert!(parse_list("--x0", "0.5,,0.5").is_err());
    }

    #[test]
    fn tolerance_is_auto_or_a_non_negative_number() {
        assert_eq!(parse_tolerance("auto").unwrap(), None);
        assert_eq!(parse_tolerance("0.01").unwrap(), Some(0.01));
        assert!(parse_tolerance("-1").is_err());
        assert!(parse_tolerance("lots").is_err());
    }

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
}
