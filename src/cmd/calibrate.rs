//! `forager calibrate`: transition rates from `forager simulate` output.
//!
//! One set-up (`--from SIMDIR`, repeatable to pool runs of the same
//! scenario) gives `DIR/rates.json` and `DIR/rates_timeseries.csv`; a sweep
//! (`--from SWEEPDIR --surface`) gives a rate surface `model.json` for
//! `forager predict`. File reading lives here; the maths in `calibration`.

use crate::error::bad_input;
use crate::error::{Context, Result};
use crate::output::{write_file_atomic, Staged};
use calibration::{
    appendix_a_fractions, bootstrap_constant_rates, equilibrium, fit_constant_rates, fit_feedback,
    fit_surface, macro_agreement, micro_mean_standard_error, rate_series, window_rates, Bootstrap,
    CalibrationError, ConstantFit, ConstantFitOptions, DVector, FeedbackFit, FeedbackOptions, Observations,
    PointRate, RateEstimate, RunRow, StepWindow, SurfaceOptions, SweepPoint, TaskGraph, TimeModel,
    Transition,
};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Options of `forager calibrate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A `forager simulate` output folder (repeatable: the repeats of runs of
    /// the same scenario are pooled); with --surface, one `forager sweep` folder.
    #[arg(long = "from", value_name = "DIR", required = true)]
    pub from: Vec<PathBuf>,
    /// Fit each rate as a function of the swept parameters (log-rate linear
    /// in log value) and write the surface to --out as JSON.
    #[arg(long)]
    pub surface: bool,
    /// Constrain K to detailed balance towards --xbar (Eq. 7: k_ij xbar_i = k_ji xbar_j).
    #[arg(long)]
    pub detailed_balance: bool,
    /// Target distribution of --detailed-balance: `appendix-a` (Eq. 24),
    /// `micro` (the micro steady state) or fractions such as `0.6,0.4`.
    #[arg(long, default_value = "appendix-a", value_name = "XBAR")]
    pub xbar: String,
    /// How one micro step maps onto dx/dt = Kx: `euler` (x(t+1) - x(t) = K x(t),
    /// k_ij a per-step probability as in Eq. 5) or `exact` (x(t+1) = exp(K) x(t)).
    #[arg(long, value_enum, default_value_t = TimeArg::Euler)]
    pub time_model: TimeArg,
    /// Half-width, in steps, of the moving window of rates_timeseries.csv.
    #[arg(long, default_value_t = 25, value_name = "STEPS")]
    pub window: usize,
    /// First state of the steady-state window [default: summary.json's
    /// steady_state.from_step, else half the run].
    #[arg(long, value_name = "STEP")]
    pub steady_from: Option<usize>,
    /// Bootstrap replicates (resampling repeats) for the 95% intervals.
    #[arg(long, default_value_t = 400, value_name = "B")]
    pub bootstrap: usize,
    /// Seed of the bootstrap resampling.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Drop the sign constraints: Eq. (16)-(17) in the feedback fit, the
    /// trends of Fig. 7-8 / Eq. (24) in the surface fit.
    #[arg(long)]
    pub no_monotone: bool,
    /// Output folder (rates.json, rates_timeseries.csv); with --surface, the model JSON file.
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
}

/// `--time-model` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TimeArg {
    /// x(t+1) - x(t) = K x(t).
    Euler,
    /// x(t+1) = exp(K) x(t).
    Exact,
}

impl TimeArg {
    fn model(self) -> TimeModel {
        match self {
            TimeArg::Euler => TimeModel::Euler,
            TimeArg::Exact => TimeModel::Exact,
        }
    }

    pub(super) fn name(self) -> &'static str {
        match self {
            TimeArg::Euler => "euler",
            TimeArg::Exact => "exact",
        }
    }
}

/// Runs `forager calibrate`.
pub fn exec(args: Args) -> Result<()> {
    if args.window == 0 {
        return Err(bad_input("--window 0: the moving window needs a half-width of at least 1 step"));
    }
    if args.bootstrap > MAX_BOOTSTRAP {
        return Err(bad_input(format!(
            "--bootstrap {}: at most {MAX_BOOTSTRAP} replicates are allowed",
            args.bootstrap
        )));
    }
    if args.surface {
        surface(&args)
    } else {
        single(&args)
    }
}

/// Maps a calibration error to the CLI's exit codes: data that cannot be
/// used is bad input (2); a solver or linear-algebra failure is a failure
/// while running (1).
fn classify(err: CalibrationError, context: &str) -> crate::error::Error {
    match err {
        CalibrationError::Solver { .. }
        | CalibrationError::SolverSetup { .. }
        | CalibrationError::Numerical { .. } => crate::error::Error::from(err).context(context.to_string()),
        other => bad_input(format!("{context}: {other}")),
    }
}

// ---------------------------------------------------------------- reading

/// One `forager simulate` output folder, read and validated.
pub struct SimDir {
    /// The folder.
    pub path: PathBuf,
    /// `scenario.toml`.
    pub scenario: toml::Table,
    /// Task names, from the `n_<task>` columns of runs.csv.
    pub tasks: Vec<String>,
    /// The runs.
    pub obs: Observations,
    /// `summary.json`, if present.
    pub summary: Option<Value>,
}

impl SimDir {
    /// A number from scenario.toml, `section.key`.
    pub fn number(&self, key: &str) -> Option<f64> {
        scenario_number(&self.scenario, key)
    }
}

fn scenario_number(table: &toml::Table, key: &str) -> Option<f64> {
    let (section, name) = key.split_once('.')?;
    match table.get(section)?.get(name)? {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn not_simulate_output(dir: &Path, why: &str) -> crate::error::Error {
    bad_input(format!("--from {}: not `forager simulate` output ({why})", dir.display()))
}

fn csv_reader(path: &Path, dir: &Path) -> Result<csv::Reader<std::fs::File>> {
    let file = std::fs::File::open(path)
        .map_err(|e| not_simulate_output(dir, &format!("cannot open {}: {e}", file_name(path))))?;
    Ok(csv::ReaderBuilder::new().has_headers(true).from_reader(file))
}

/// A TOML error on one line: where it is and what is wrong (the error's
/// Display spans several lines with a source excerpt).
fn one_line(text: &str, e: &toml::de::Error) -> String {
    let what = e.message().lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}: {what}")
        }
        None => what,
    }
}

fn file_name(p: &Path) -> String {
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

fn parse_field<T: std::str::FromStr>(
    rec: &csv::StringRecord,
    idx: usize,
    file: &Path,
    column: &str,
) -> Result<T> {
    let text = rec.get(idx).unwrap_or("");
    text.trim().parse::<T>().map_err(|_| {
        let line = rec.position().map_or(0, |p| p.line());
        bad_input(format!("{} line {line}: {column} = `{text}` is not a valid number", file.display()))
    })
}

/// Reads and checks a simulate output folder.
pub fn read_simdir(dir: &Path) -> Result<SimDir> {
    if !dir.is_dir() {
        return Err(bad_input(format!("--from {}: not a folder", dir.display())));
    }
    for f in ["scenario.toml", "runs.csv", "transitions.csv"] {
        if !dir.join(f).is_file() {
            return Err(not_simulate_output(dir, &format!("no {f}")));
        }
    }
    let text = std::fs::read_to_string(dir.join("scenario.toml"))
        .with_context(|| format!("reading {}", dir.join("scenario.toml").display()))?;
    let scenario: toml::Table = toml::from_str(&text).map_err(|e| {
        not_simulate_output(dir, &format!("scenario.toml does not parse: {}", one_line(&text, &e)))
    })?;

    let runs_path = dir.join("runs.csv");
    let mut rd = csv_reader(&runs_path, dir)?;
    let header = rd.headers().map_err(|e| not_simulate_output(dir, &format!("runs.csv: {e}")))?.clone();
    let cols: Vec<&str> = header.iter().collect();
    if cols.len() < 4 || cols[0] != "repeat" || cols[1] != "step" {
        return Err(not_simulate_output(dir, "runs.csv header does not start with repeat,step"));
    }
    let task_cols: Vec<(usize, String)> = cols
        .iter()
        .enumerate()
        .skip(2)
        .filter_map(|(i, c)| c.strip_prefix("n_").map(|t| (i, t.to_string())))
        .collect();
    if task_cols.len() < 2 {
        return Err(not_simulate_output(dir, "runs.csv has fewer than two n_<task> columns"));
    }
    let cache_col = cols.iter().position(|c| *c == "cache_objects");
    let mut runs = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", runs_path.display())))?;
        let mut n = Vec::with_capacity(task_cols.len());
        for (i, name) in &task_cols {
            n.push(parse_field::<u32>(&rec, *i, &runs_path, &format!("n_{name}"))?);
        }
        runs.push(RunRow {
            repeat: parse_field(&rec, 0, &runs_path, "repeat")?,
            step: parse_field(&rec, 1, &runs_path, "step")?,
            n_per_task: n,
            cache_objects: cache_col
                .map(|c| parse_field(&rec, c, &runs_path, "cache_objects"))
                .transpose()?,
        });
    }

    let tr_path = dir.join("transitions.csv");
    let mut rd = csv_reader(&tr_path, dir)?;
    let header = rd.headers().map_err(|e| not_simulate_output(dir, &format!("transitions.csv: {e}")))?;
    if header.iter().collect::<Vec<_>>() != ["repeat", "step", "robot", "from", "to"] {
        return Err(not_simulate_output(dir, "transitions.csv header is not repeat,step,robot,from,to"));
    }
    let mut transitions = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", tr_path.display())))?;
        transitions.push(Transition {
            repeat: parse_field(&rec, 0, &tr_path, "repeat")?,
            step: parse_field(&rec, 1, &tr_path, "step")?,
            robot: parse_field(&rec, 2, &tr_path, "robot")?,
            from: parse_field(&rec, 3, &tr_path, "from")?,
            to: parse_field(&rec, 4, &tr_path, "to")?,
        });
    }
    let tasks: Vec<String> = task_cols.into_iter().map(|(_, t)| t).collect();
    let obs = Observations::new(tasks.len(), &runs, &transitions).map_err(|e| {
        // Name the file the inconsistency is in.
        let file = match e {
            CalibrationError::RaggedRuns { .. } | CalibrationError::NoData { .. } => "runs.csv",
            _ => "transitions.csv (against runs.csv)",
        };
        classify(e, &format!("--from {}: {file}", dir.display()))
    })?;
    let summary_path = dir.join("summary.json");
    let summary = if summary_path.exists() {
        let text = std::fs::read_to_string(&summary_path)
            .map_err(|e| not_simulate_output(dir, &format!("cannot read summary.json: {e}")))?;
        let doc = serde_json::from_str::<Value>(&text).map_err(|e| {
            not_simulate_output(
                dir,
                &format!("summary.json is not valid JSON ({e}); remove it or rerun simulate"),
            )
        })?;
        Some(doc)
    } else {
        None
    };
    Ok(SimDir { path: dir.to_path_buf(), scenario, tasks, obs, summary })
}

/// The scenario tables that must agree for runs to be pooled.
fn setup_of(s: &toml::Table) -> Vec<(String, Option<toml::Value>)> {
    ["arena", "swarm", "policy", "events"].iter().map(|k| (k.to_string(), s.get(*k).cloned())).collect()
}

// ---------------------------------------------------------------- one set-up

pub(super) fn edge_label(tasks: &[String], i: usize, j: usize) -> String {
    let initials: Vec<char> = tasks.iter().map(|t| t.chars().next().unwrap_or('?')).collect();
    let unique = initials.iter().collect::<std::collections::BTreeSet<_>>().len() == initials.len();
    if unique {
        format!("k_{}{}", initials[i], initials[j])
    } else {
        format!("k_{i}_{j}")
    }
}

fn steady_window(args: &Args, first: &SimDir, steps: usize) -> Result<StepWindow> {
    let from = match args.steady_from {
        Some(s) => s,
        None => first
            .summary
            .as_ref()
            .and_then(|s| s.pointer("/steady_state/from_step"))
            .and_then(Value::as_u64)
            .map_or(steps / 2, |v| v as usize),
    };
    if from >= steps {
        return Err(bad_input(format!("--steady-from {from}: must be below the last step {steps}")));
    }
    Ok(StepWindow::between_states(from, steps))
}

fn micro_steady_fractions(obs: &Observations, w: StepWindow) -> Vec<f64> {
    // States from_step ..= to_step, i.e. w.first - 1 ..= w.last.
    let states = (w.first - 1)..=w.last;
    let n = (states.clone().count() * obs.repeats()) as f64;
    (0..obs.tasks())
        .map(|i| {
            states
                .clone()
                .flat_map(|s| (0..obs.repeats()).map(move |r| (r, s)))
                .map(|(r, s)| obs.fraction(r, s, i))
                .sum::<f64>()
                / n
        })
        .collect()
}

fn estimate_json(e: &RateEstimate) -> Value {
    json!({
        "value": e.value,
        "ci95": e.ci95,
        "transitions": e.transitions,
        "robot_steps": e.robot_steps,
    })
}

/// How far the entries of an explicit --xbar may sum from 1.
const XBAR_SUM_TOLERANCE: f64 = 1e-6;

/// Most bootstrap replicates: each one refits K, and the replicates are
/// kept for the intervals, so the count bounds both time and memory.
const MAX_BOOTSTRAP: usize = 100_000;

fn parse_xbar(text: &str, tasks: usize) -> Result<Vec<f64>> {
    let v: Vec<f64> =
        text.split(',').map(|t| t.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| {
            bad_input(format!(
                "--xbar {text}: expected appendix-a, micro or {tasks} comma-separated fractions"
            ))
        })?;
    if v.len() != tasks || v.iter().any(|x| !(*x > 0.0 && x.is_finite())) {
        return Err(bad_input(format!("--xbar {text}: expected {tasks} finite fractions > 0 summing to 1")));
    }
    let sum: f64 = v.iter().sum();
    if (sum - 1.0).abs() > XBAR_SUM_TOLERANCE {
        return Err(bad_input(format!(
            "--xbar {text}: the fractions sum to {sum}; they must sum to 1 (within {XBAR_SUM_TOLERANCE:e})"
        )));
    }
    Ok(v)
}

fn single(args: &Args) -> Result<()> {
    let dirs: Vec<SimDir> = args.from.iter().map(|d| read_simdir(d)).collect::<Result<_>>()?;
    let first = &dirs[0];
    for d in &dirs[1..] {
        if d.tasks != first.tasks {
            return Err(bad_input(format!(
                "--from {}: tasks {:?} differ from {:?} in --from {}",
                d.path.display(),
                d.tasks,
                first.tasks,
                first.path.display()
            )));
        }
        for ((k, a), (_, b)) in setup_of(&d.scenario).iter().zip(setup_of(&first.scenario)) {
            if *a != b {
                return Err(bad_input(format!(
                    "--from {}: scenario [{k}] differs from --from {}; only runs of one set-up can be pooled",
                    d.path.display(),
                    first.path.display()
                )));
            }
        }
    }
    let parts: Vec<Observations> = dirs.iter().map(|d| d.obs.clone()).collect();
    let obs = Observations::pooled(&parts).map_err(|e| classify(e, "--from"))?;
    let tasks = first.tasks.clone();
    let m = tasks.len();
    let steps = obs.steps();
    let graph = TaskGraph::complete(m);
    let boot = Bootstrap { replicates: args.bootstrap, seed: args.seed };
    let steady = steady_window(args, first, steps)?;
    let time = args.time_model.model();

    let micro_eq = micro_steady_fractions(&obs, steady);
    let is_foraging = tasks == ["harvesting", "storing"];
    let appendix_a =
        match (first.number("arena.cache_outer_radius"), first.number("arena.harvest_outer_radius")) {
            (Some(r_s), Some(r_h)) if is_foraging => Some(
                appendix_a_fractions(r_s, r_h).map_err(|e| classify(e, "scenario.toml [arena]"))?.to_vec(),
            ),
            _ => None,
        };

    let mut opts = ConstantFitOptions::new(graph.clone());
    opts.time_model = time;
    if args.detailed_balance {
        let xbar = match args.xbar.as_str() {
            "appendix-a" => appendix_a.clone().ok_or_else(|| {
                bad_input("--xbar appendix-a: needs the tasks harvesting,storing and the arena radii in scenario.toml")
            })?,
            "micro" => micro_eq.clone(),
            other => parse_xbar(other, m)?,
        };
        opts.detailed_balance = Some(DVector::from_vec(xbar));
    }
    let fit = fit_constant_rates(&obs, &opts).map_err(|e| classify(e, "constant-K fit"))?;
    let ci = bootstrap_constant_rates(&obs, &opts, &boot)
        .map_err(|e| classify(e, "bootstrap of the constant-K fit"))?;
    let fitted_eq = equilibrium(&fit.k).map_err(|e| classify(e, "equilibrium of the fitted K"))?;
    let (macro_traj, rms) = macro_agreement(&obs, &fit, time);

    let whole = StepWindow::whole(steps);
    let count_whole = window_rates(&obs, &graph, whole, &boot).map_err(|e| classify(e, "count estimate"))?;
    let count_steady =
        window_rates(&obs, &graph, steady, &boot).map_err(|e| classify(e, "steady-state estimate"))?;
    let series = rate_series(&obs, &graph, args.window, &boot).map_err(|e| classify(e, "rate series"))?;

    let objects = first.number("swarm.objects");
    let feedback = match objects {
        Some(o) if m == 2 && obs.has_cache() => {
            let mut fo = FeedbackOptions::new(o);
            fo.monotone = !args.no_monotone;
            Some(fit_feedback(&obs, &fo).map_err(|e| classify(e, "feedback fit"))?)
        }
        _ => None,
    };

    let calibrated = Calibrated {
        obs,
        tasks,
        graph,
        fit,
        ci,
        fitted_eq,
        rms,
        macro_traj,
        micro_eq,
        appendix_a,
        count_whole,
        count_steady,
        steady,
        feedback,
        xbar: opts.detailed_balance.clone(),
    };
    let rates_json = rates_document(args, &dirs, &calibrated);
    let Calibrated {
        obs, tasks, graph, fit, macro_traj, feedback, fitted_eq, micro_eq, appendix_a, rms, ..
    } = calibrated;
    let csv = timeseries_csv(&obs, &tasks, &graph, &fit, &macro_traj, &series, feedback.as_ref());

    let staged = Staged::new(&args.out)?;
    std::fs::write(staged.path().join("rates.json"), serde_json::to_string_pretty(&rates_json)? + "\n")?;
    std::fs::write(staged.path().join("rates_timeseries.csv"), csv)?;
    let out = staged.commit()?;

    let rates_text: Vec<String> = graph
        .edges()
        .iter()
        .map(|&(i, j)| format!("{} = {:.5}", edge_label(&tasks, i, j), fit.k[(j, i)]))
        .collect();
    eprintln!(
        "calibrate: {} repeats x {} steps; K ({}, {} iterations): {}; equilibrium {} fitted {:.3}, micro {:.3}{}; rms fraction error {:.4}{} -> {}",
        obs.repeats(),
        steps,
        fit.solver.status,
        fit.solver.iterations,
        rates_text.join(", "),
        tasks[m - 1],
        fitted_eq[m - 1],
        micro_eq[m - 1],
        appendix_a.as_ref().map(|a| format!(", Appendix A {:.3}", a[m - 1])).unwrap_or_default(),
        rms,
        feedback.as_ref().map(|f| format!(" (feedback model {:.4})", f.rms_fraction_error)).unwrap_or_default(),
        out.display()
    );
    Ok(())
}

/// Everything one calibration of a set-up produces.
struct Calibrated {
    obs: Observations,
    tasks: Vec<String>,
    graph: TaskGraph,
    fit: ConstantFit,
    ci: Vec<Option<[f64; 2]>>,
    fitted_eq: DVector<f64>,
    rms: f64,
    macro_traj: Vec<DVector<f64>>,
    micro_eq: Vec<f64>,
    appendix_a: Option<Vec<f64>>,
    count_whole: Vec<RateEstimate>,
    count_steady: Vec<RateEstimate>,
    steady: StepWindow,
    feedback: Option<FeedbackFit>,
    xbar: Option<DVector<f64>>,
}

fn rates_document(args: &Args, dirs: &[SimDir], c: &Calibrated) -> Value {
    let Calibrated {
        obs,
        tasks,
        graph,
        fit,
        ci,
        fitted_eq,
        rms,
        macro_traj,
        micro_eq,
        appendix_a,
        count_whole,
        count_steady,
        ..
    } = c;
    let (steady, feedback, xbar) = (c.steady, c.feedback.as_ref(), c.xbar.as_ref());
    let m = tasks.len();
    let k_rows: Vec<Vec<f64>> = (0..m).map(|j| (0..m).map(|i| fit.k[(j, i)]).collect()).collect();
    let mut max_rel = 0.0f64;
    let rates: Vec<Value> = graph
        .edges()
        .iter()
        .enumerate()
        .map(|(e, &(i, j))| {
            let value = fit.k[(j, i)];
            if let Some(c) = count_whole[e].value {
                if c > 0.0 {
                    max_rel = max_rel.max((value - c).abs() / c);
                }
            }
            json!({
                "from": i,
                "to": j,
                "name": edge_label(tasks, i, j),
                "value": value,
                "ci95": ci[e],
                "count_whole_run": estimate_json(&count_whole[e]),
                "count_steady_state": estimate_json(&count_steady[e]),
            })
        })
        .collect();
    let feedback_json = feedback.map(|f| {
        let end = f.trajectory.last().copied();
        json!({
            "form": "k_hs = a0 + a1 c/N + a2 x_s + a3 (c/N - m), k_sh = b0 + b1 c/N + b2 x_s + b3 (c/N - m), m(t+1) = m + (c/N - m)/T (a1, a3 >= 0, a2 <= 0, b1, b3 <= 0, b2 >= 0 unless --no-monotone); cache: c/N(t+1) - c/N(t) = alpha [x_h (O - c)/N](t - L) - beta x_s c/N",
            "memory_steps": f.model.memory_steps,
            "delivery_lag": f.model.delivery_lag,
            "basis": calibration::feedback::BASIS,
            "k_hs": f.model.k_hs,
            "k_sh": f.model.k_sh,
            "alpha": f.model.alpha,
            "beta": f.model.beta,
            "objects": f.model.objects,
            "robots": f.model.robots,
            "monotone": !args.no_monotone,
            "rate_residual": f.rate_residual,
            "cache_residual": f.cache_residual,
            "rms_fraction_error": f.rms_fraction_error,
            "rms_fraction_error_transient": rms_until(obs, |s| DVector::from_vec(vec![f.trajectory[s].x_h, f.trajectory[s].x_s]), steady.first - 1),
            "rms_cache_error": f.rms_cache_error,
            "start_state": f.trajectory.first(),
            "end_state": end,
            "solver": {"rates": f.rate_solver, "cache": f.cache_solver},
        })
    });
    json!({
        "tasks": tasks,
        "K": k_rows,
        "rates": rates,
        "equilibrium": {
            "fitted": fitted_eq.iter().copied().collect::<Vec<f64>>(),
            "micro": micro_eq,
            "appendix_a": appendix_a,
        },
        "fit": {
            "residual": fit.residual,
            "rms_fraction_error": rms,
            "rms_fraction_error_transient": rms_until(obs, |s| macro_traj[s].clone(), steady.first - 1),
            "micro_mean_standard_error": micro_mean_standard_error(obs),
            "rows": fit.rows,
            "time_model": args.time_model.name(),
            "detailed_balance": xbar_json(args, xbar),
            "max_constraint_violation": fit.max_constraint_violation,
            "min_information": fit.min_information,
            "generator_violation": fit.generator_violation,
        },
        "solver": {
            "status": fit.solver.status,
            "iterations": fit.solver.iterations,
            "objective": fit.solver.objective,
            "primal_residual": fit.solver.primal_residual,
            "dual_residual": fit.solver.dual_residual,
        },
        "cross_check": {
            "what": "QP value against the count estimate over the whole run (transitions / robot-steps); equal in expectation when the rates are constant",
            "max_relative_difference": max_rel,
        },
        "steady_state": {"from_step": steady.first - 1, "to_step": steady.last},
        "feedback": feedback_json,
        "sources": dirs.iter().map(|d| d.path.display().to_string()).collect::<Vec<_>>(),
        "repeats": obs.repeats(),
        "steps": obs.steps(),
        "unexplained_changes": obs.unexplained_changes(),
        "bootstrap": {"replicates": args.bootstrap, "seed": args.seed},
    })
}

/// RMS over steps 0..=`last` and tasks of a macro trajectory against the
/// micro mean: the transient of Fig. 3 when `last` is the steady start.
fn rms_until(obs: &Observations, traj: impl Fn(usize) -> DVector<f64>, last: usize) -> f64 {
    let (mut se, mut n) = (0.0, 0usize);
    for s in 0..=last.min(obs.steps()) {
        let x = traj(s);
        for i in 0..obs.tasks() {
            se += (x[i] - obs.mean_fraction(s, i)).powi(2);
            n += 1;
        }
    }
    (se / n.max(1) as f64).sqrt()
}

fn xbar_json(args: &Args, xbar: Option<&DVector<f64>>) -> Value {
    match xbar {
        Some(x) => json!({"target": args.xbar, "xbar": x.iter().copied().collect::<Vec<f64>>()}),
        None => Value::Null,
    }
}

fn num(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn timeseries_csv(
    obs: &Observations,
    tasks: &[String],
    graph: &TaskGraph,
    fit: &ConstantFit,
    macro_traj: &[DVector<f64>],
    series: &calibration::RateSeries,
    feedback: Option<&FeedbackFit>,
) -> String {
    let mut head = vec!["step".to_string()];
    for t in tasks {
        head.push(format!("x_{t}_micro"));
        head.push(format!("x_{t}_fitted"));
        if feedback.is_some() {
            head.push(format!("x_{t}_feedback"));
        }
    }
    if feedback.is_some() {
        head.push("cache_objects_micro".into());
        head.push("cache_objects_feedback".into());
    }
    for &(i, j) in graph.edges() {
        let l = edge_label(tasks, i, j);
        for suffix in ["", "_lo", "_hi", "_window", "_window_lo", "_window_hi", "_fitted"] {
            head.push(format!("{l}{suffix}"));
        }
        if feedback.is_some() {
            head.push(format!("{l}_feedback"));
        }
    }
    let mut out = head.join(",") + "\n";
    let mean_cache = |s: usize| {
        (0..obs.repeats()).map(|r| f64::from(obs.cache_objects(r, s).unwrap_or(0))).sum::<f64>()
            / obs.repeats() as f64
    };
    // The demand memory of the feedback form, run on the micro mean cache.
    let mut memory = Vec::with_capacity(obs.steps() + 1);
    if let Some(f) = feedback {
        let mut m = mean_cache(0) / f.model.robots;
        for s in 0..=obs.steps() {
            memory.push(m);
            m += (mean_cache(s) / f.model.robots - m) / f.model.memory_steps;
        }
    }
    for s in 0..=obs.steps() {
        let mut row = vec![s.to_string()];
        for (i, x_fit) in macro_traj[s].iter().enumerate() {
            row.push(obs.mean_fraction(s, i).to_string());
            row.push(x_fit.to_string());
            if let Some(f) = feedback {
                let st = f.trajectory[s];
                row.push((if i == 0 { st.x_h } else { st.x_s }).to_string());
            }
        }
        if let Some(f) = feedback {
            row.push(mean_cache(s).to_string());
            row.push(f.trajectory[s].cache_objects.to_string());
        }
        for (e, &(i, j)) in graph.edges().iter().enumerate() {
            if s == 0 {
                row.extend(std::iter::repeat_n(String::new(), 6));
            } else {
                let p = &series.per_step[s - 1][e];
                let w = &series.windowed[s - 1][e];
                row.push(num(p.value));
                row.push(num(p.ci95.map(|c| c[0])));
                row.push(num(p.ci95.map(|c| c[1])));
                row.push(num(w.value));
                row.push(num(w.ci95.map(|c| c[0])));
                row.push(num(w.ci95.map(|c| c[1])));
            }
            row.push(fit.k[(j, i)].to_string());
            if let Some(f) = feedback {
                // The fitted rate at the micro mean observations of step s - 1.
                if s == 0 {
                    row.push(String::new());
                } else {
                    let n = (0..obs.repeats()).map(|r| f64::from(obs.robots(r, s - 1))).sum::<f64>()
                        / obs.repeats() as f64;
                    let c = mean_cache(s - 1) / n.max(1.0);
                    let [k_hs, k_sh] = f.model.rates(c, obs.mean_fraction(s - 1, 1), memory[s - 1]);
                    row.push((if i == 0 { k_hs } else { k_sh }).to_string());
                }
            }
        }
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}

// ---------------------------------------------------------------- sweep

/// Columns of sweep.csv after the varied keys (the contract with `forager sweep`).
const SWEEP_TAIL: [&str; 6] =
    ["n_storing_mean", "n_storing_sd", "cache_objects_mean", "storing_fraction_mean", "k_hs", "k_sh"];

fn surface(args: &Args) -> Result<()> {
    if args.from.len() != 1 {
        return Err(bad_input("--surface: give exactly one --from SWEEPDIR"));
    }
    let dir = &args.from[0];
    let csv_path = dir.join("sweep.csv");
    if !dir.is_dir() || !csv_path.is_file() {
        return Err(bad_input(format!(
            "--from {}: not `forager sweep` output (no sweep.csv)",
            dir.display()
        )));
    }
    let file = std::fs::File::open(&csv_path).with_context(|| format!("opening {}", csv_path.display()))?;
    let mut rd = csv::ReaderBuilder::new().has_headers(true).from_reader(file);
    let header: Vec<String> = rd
        .headers()
        .map_err(|e| bad_input(format!("{}: {e}", csv_path.display())))?
        .iter()
        .map(str::to_string)
        .collect();
    let tail_at = header.iter().position(|c| c == SWEEP_TAIL[0]);
    let (keys, tail) = match tail_at {
        Some(t) if header.len() >= 2 && header[0] == "point" && header[1] == "dir" && t > 2 => {
            (header[2..t].to_vec(), header[t..].to_vec())
        }
        _ => {
            return Err(bad_input(format!(
                "{}: header must be point,dir,<section.key>...,{}",
                csv_path.display(),
                SWEEP_TAIL.join(",")
            )))
        }
    };
    if tail != SWEEP_TAIL {
        return Err(bad_input(format!(
            "{}: columns after the keys must be {}",
            csv_path.display(),
            SWEEP_TAIL.join(",")
        )));
    }
    if let Some(k) = keys.iter().find(|k| !k.contains('.')) {
        return Err(bad_input(format!("{}: varied column `{k}` is not section.key", csv_path.display())));
    }
    let col = |name: &str| header.iter().position(|c| c == name).expect("checked above");
    let rows: Vec<csv::StringRecord> = rd
        .records()
        .collect::<Result<_, _>>()
        .map_err(|e| bad_input(format!("{}: {e}", csv_path.display())))?;
    if rows.is_empty() {
        return Err(bad_input(format!("{}: no point", csv_path.display())));
    }
    // Rates from each point's own transitions when every sub-folder is there;
    // else from the k_hs / k_sh columns.
    let sub = |rec: &csv::StringRecord| {
        let name = rec.get(1).unwrap_or("");
        [dir.join(name), dir.join("points").join(name)].into_iter().find(|p| p.join("runs.csv").is_file())
    };
    let from_folders = rows.iter().all(|r| sub(r).is_some());
    let mut points = Vec::new();
    let mut first_scenario: Option<toml::Table> = None;
    for rec in &rows {
        let values: Vec<f64> = keys
            .iter()
            .enumerate()
            .map(|(a, k)| parse_field::<f64>(rec, 2 + a, &csv_path, k))
            .collect::<Result<_>>()?;
        let storing_fraction =
            Some(parse_field::<f64>(rec, col("storing_fraction_mean"), &csv_path, "storing_fraction_mean")?);
        let rates = if from_folders {
            let sd = read_simdir(&sub(rec).expect("checked"))?;
            if sd.tasks != ["harvesting", "storing"] {
                return Err(bad_input(format!(
                    "{}: tasks {:?}, expected harvesting,storing",
                    sd.path.display(),
                    sd.tasks
                )));
            }
            let steps = sd.obs.steps();
            let w = steady_window(args, &sd, steps)?;
            let est =
                window_rates(&sd.obs, &TaskGraph::complete(2), w, &Bootstrap { replicates: 0, seed: 0 })
                    .map_err(|e| classify(e, &format!("{}", sd.path.display())))?;
            if first_scenario.is_none() {
                first_scenario = Some(sd.scenario.clone());
            }
            // (T + 1/2) / E keeps a point with no transition finite; the weight
            // is the Poisson precision of log k, about T + 1/2.
            est.iter()
                .map(|e| PointRate {
                    from: e.from,
                    to: e.to,
                    value: (e.transitions as f64 + 0.5) / (e.robot_steps.max(1) as f64),
                    weight: e.transitions as f64 + 0.5,
                })
                .collect()
        } else {
            let k_hs = parse_field::<f64>(rec, col("k_hs"), &csv_path, "k_hs")?;
            let k_sh = parse_field::<f64>(rec, col("k_sh"), &csv_path, "k_sh")?;
            vec![
                PointRate { from: 0, to: 1, value: k_hs, weight: 1.0 },
                PointRate { from: 1, to: 0, value: k_sh, weight: 1.0 },
            ]
        };
        points.push(SweepPoint { values, rates, storing_fraction });
    }
    let mut fixed = BTreeMap::new();
    if let Some(s) = &first_scenario {
        for key in [
            calibration::surface::ROBOTS_KEY,
            "swarm.objects",
            calibration::surface::CACHE_RADIUS_KEY,
            calibration::surface::HARVEST_RADIUS_KEY,
            "swarm.speed",
            "swarm.storing_speed_factor",
        ] {
            if !keys.iter().any(|k| k == key) {
                if let Some(v) = scenario_number(s, key) {
                    fixed.insert(key.to_string(), v);
                }
            }
        }
    }
    let tasks = vec!["harvesting".to_string(), "storing".to_string()];
    let mut opts = SurfaceOptions::default();
    opts.monotone = !args.no_monotone;
    let surface =
        fit_surface(&tasks, &keys, &points, fixed, &opts).map_err(|e| classify(e, "surface fit"))?;
    let mut doc = serde_json::to_value(&surface)?;
    doc["rates_from"] = Value::String(
        if from_folders {
            "point sub-folders (steady-state count estimates)"
        } else {
            "sweep.csv k_hs, k_sh columns"
        }
        .into(),
    );
    doc["source"] = Value::String(dir.display().to_string());
    write_file_atomic(&args.out, (serde_json::to_string_pretty(&doc)? + "\n").as_bytes())?;
    eprintln!(
        "calibrate --surface: {} points, {} parameters ({}); clarabel {} in {} iterations; rms log-rate error {:.3}, storing fraction rms {} (leave-one-out {}) -> {}",
        points.len(),
        keys.len(),
        keys.join(", "),
        surface.solver.status,
        surface.solver.iterations,
        surface.fit.rms_log_rate_error,
        surface.fit.rms_storing_fraction_error.map_or("-".into(), |v| format!("{v:.4}")),
        surface.fit.loo_rms_storing_fraction_error.map_or("-".into(), |v| format!("{v:.4}")),
        args.out.display()
    );
    Ok(())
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

    #[test]
    fn command_lines_parse_or_fail_as_documented() {
        let ok: &[&[&str]] = &[
            &["x", "--from", "a", "--out", "o"],
            &["x", "--from", "a", "--from", "b", "--detailed-balance", "--xbar", "micro", "--out", "o"],
            &["x", "--from", "s", "--surface", "--out", "m.json", "--no-monotone"],
            &[
                "x",
                "--from",
                "a",
                "--time-model",
                "exact",
                "--window",
                "10",
                "--steady-from",
                "500",
                "--out",
                "o",
            ],
        ];
        for line in ok {
            assert!(Cli::try_parse_from(*line).is_ok(), "{line:?}");
        }
        let bad: &[&[&str]] = &[
            &["x", "--out", "o"],
            &["x", "--from", "a"],
            &["x", "--from", "a", "--out", "o", "--time-model", "rk4"],
            &["x", "--from", "a", "--out", "o", "--bootstrap", "-1"],
        ];
        for line in bad {
            assert!(Cli::try_parse_from(*line).is_err(), "{line:?}");
        }
    }

    #[test]
    fn edge_labels_use_initials_when_unique() {
        let t = vec!["harvesting".to_string(), "storing".to_string()];
        assert_eq!(edge_label(&t, 0, 1), "k_hs");
        let t = vec!["sa".to_string(), "sb".to_string()];
        assert_eq!(edge_label(&t, 1, 0), "k_1_0");
    }

    #[test]
    fn xbar_lists_are_checked() {
        assert_eq!(parse_xbar("0.6, 0.4", 2).unwrap(), vec![0.6, 0.4]);
        assert!(parse_xbar("0.6", 2).is_err());
        assert!(parse_xbar("1,-1", 2).is_err());
        assert!(parse_xbar("a,b", 2).is_err());
        assert!(parse_xbar("0.5,0.6", 2).is_err());
        assert_eq!(parse_xbar("0.5,0.5000000001", 2).unwrap(), vec![0.5, 0.5000000001]);
    }
}
