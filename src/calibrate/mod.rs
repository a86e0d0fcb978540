//! The calibration pipeline of `forager calibrate`, as library calls.
//!
//! [`calibrate`] takes the runs of one set-up (one or more [`Source`]s,
//! pooled) to a [`Calibration`]: the constant K of dx/dt = Kx (Eq 1-2) that
//! best explains the task fractions, with bootstrap intervals over repeats;
//! the count estimates of Eq 5 over the whole run and the steady window; the
//! rates through time; the fitted, micro and Appendix A (Eq 24) equilibria;
//! and, for the two-task arena with cache counts, the closed-loop feedback
//! model. A [`Calibration`] becomes the files' models,
//! [`Rates`](crate::records::rates::Rates) (`rates.json`) and
//! [`RatesTimeseries`](crate::records::rates_timeseries::RatesTimeseries)
//! (`rates_timeseries.csv`). [`calibrate_surface`] fits each rate as a
//! function of a sweep's parameters ([`SurfaceModel`](crate::records::surface::SurfaceModel)),
//! which [`predict`] evaluates at an unseen set-up.
//!
//! The maths lives in the `calibration` crate; this module reads the runs,
//! checks that they can be pooled and gathers the results.

mod document;
mod source;
mod surface;

pub use source::Source;
pub use surface::{calibrate_surface, predict, prediction_json};

use crate::error::{bad_input, Error, Result};
use calibration::{
    appendix_a_fractions, bootstrap_constant_rates, equilibrium, fit_constant_rates, fit_feedback,
    macro_agreement, rate_series, window_rates, Bootstrap, CalibrationError, ConstantFit, ConstantFitOptions,
    DVector, FeedbackFit, FeedbackOptions, Observations, RateEstimate, RateSeries, StepWindow, TaskGraph,
    TimeModel,
};
use macro_model::stats::Stat;
use std::path::PathBuf;

/// Most bootstrap replicates: each one refits K, and the replicates are
/// kept for the intervals, so the count bounds both time and memory.
pub const MAX_BOOTSTRAP: usize = 100_000;

/// How far the entries of an explicit detailed-balance target may sum from 1.
const XBAR_SUM_TOLERANCE: f64 = 1e-6;

/// Options of the pipeline (the flags of `forager calibrate`).
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrateOptions {
    /// How one micro step maps onto dx/dt = Kx (default: Euler, k_ij a
    /// per-step probability as in Eq 5).
    pub time_model: TimeModel,
    /// Half-width, in steps, of the moving window of the rate series (default 25).
    pub window: usize,
    /// First state of the steady window (default: the source's
    /// `summary.json` `steady_state.from_step`, else half the run).
    pub steady_from: Option<usize>,
    /// Bootstrap replicates and seed of the 95% intervals (default 400, seed 1).
    pub bootstrap: Bootstrap,
    /// Sign constraints: Eq 16-17 in the feedback fit, the trends of
    /// Fig. 7-8 / Eq 24 in the surface fit (default on).
    pub monotone: bool,
    /// Constrain K to detailed balance (Eq 7) towards this target:
    /// `appendix-a` (Eq 24), `micro` (the steady micro fractions) or
    /// comma-separated fractions (default: unconstrained).
    pub detailed_balance: Option<String>,
}

impl Default for CalibrateOptions {
    fn default() -> Self {
        CalibrateOptions {
            time_model: TimeModel::Euler,
            window: 25,
            steady_from: None,
            bootstrap: Bootstrap { replicates: 400, seed: 1 },
            monotone: true,
            detailed_balance: None,
        }
    }
}

impl CalibrateOptions {
    /// Refuses a zero window and more than [`MAX_BOOTSTRAP`] replicates.
    pub fn check(&self) -> Result<()> {
        if self.window == 0 {
            return Err(bad_input("--window 0: the moving window needs a half-width of at least 1 step"));
        }
        if self.bootstrap.replicates > MAX_BOOTSTRAP {
            return Err(bad_input(format!(
                "--bootstrap {}: at most {MAX_BOOTSTRAP} replicates are allowed",
                self.bootstrap.replicates
            )));
        }
        Ok(())
    }

    /// The steady window of a run of `steps` steps from `source`: states
    /// `steady_from ..= steps`.
    fn steady_window(&self, source: &Source, steps: usize) -> Result<StepWindow> {
        let from = self
            .steady_from
            .or(source.steady_from)
            .unwrap_or_else(|| macro_model::stats::steady_window(steps as u64).0 as usize);
        if from >= steps {
            return Err(bad_input(format!("--steady-from {from}: must be below the last step {steps}")));
        }
        Ok(StepWindow::between_states(from, steps))
    }
}

/// Everything one calibration of a set-up produces.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The sources pooled, by name.
    pub sources: Vec<String>,
    /// The options it ran with.
    pub options: CalibrateOptions,
    /// Task names.
    pub tasks: Vec<String>,
    /// The pooled runs.
    pub obs: Observations,
    /// The task graph the rates live on: the chain 0 - 1 - ... - (M-1).
    pub graph: TaskGraph,
    /// The steady window.
    pub steady: StepWindow,
    /// The constant-K fit.
    pub fit: ConstantFit,
    /// Bootstrap 95% interval of each edge's rate.
    pub ci: Vec<Option<[f64; 2]>>,
    /// The detailed-balance target imposed, if any.
    pub xbar: Option<DVector<f64>>,
    /// The equilibrium of the fitted K.
    pub fitted_eq: DVector<f64>,
    /// The macro trajectory of the fitted K from the micro start, steps 0..=S.
    pub macro_traj: Vec<DVector<f64>>,
    /// Its RMS against the micro mean fractions.
    pub rms: f64,
    /// The micro mean fractions over the steady window.
    pub micro_eq: Vec<f64>,
    /// Appendix A's fractions: Eq 24 for the two-task arena, the chained
    /// Eq 24 for a chain.
    pub appendix_a: Option<Vec<f64>>,
    /// Eq 5 over the whole run, per edge.
    pub count_whole: Vec<RateEstimate>,
    /// Eq 5 over the steady window, per edge.
    pub count_steady: Vec<RateEstimate>,
    /// The rates through time (per step and windowed).
    pub series: RateSeries,
    /// The feedback model, for two tasks with cache counts.
    pub feedback: Option<FeedbackFit>,
}

/// Maps a calibration error to the exit codes: data that cannot be used is
/// bad input; a solver or linear-algebra failure is a failure while running.
pub(crate) fn classify(err: CalibrationError, context: &str) -> Error {
    match err {
        CalibrationError::Solver { .. }
        | CalibrationError::SolverSetup { .. }
        | CalibrationError::Numerical { .. } => Error::from(err).context(context.to_string()),
        other => bad_input(format!("{context}: {other}")),
    }
}

/// Checks `opts`, reads the simulate folders `dirs` and calibrates them
/// ([`calibrate`]).
pub fn calibrate_folders(dirs: &[PathBuf], opts: &CalibrateOptions) -> Result<Calibration> {
    opts.check()?;
    let sources: Vec<Source> = dirs.iter().map(|d| Source::read(d)).collect::<Result<_>>()?;
    calibrate(&sources, opts)
}

/// The sources must be runs of one set-up: the same tasks and the same
/// `[arena]`, `[swarm]`, `[policy]` and events.
fn check_poolable(sources: &[Source]) -> Result<()> {
    let first = sources.first().ok_or_else(|| bad_input("--from: no simulate output given"))?;
    for d in &sources[1..] {
        if d.tasks != first.tasks {
            return Err(bad_input(format!(
                "--from {}: tasks {:?} differ from {:?} in --from {}",
                d.name, d.tasks, first.tasks, first.name
            )));
        }
        let (a, b) = (&d.scenario, &first.scenario);
        let differs = [
            ("arena", a.arena != b.arena),
            ("swarm", a.swarm != b.swarm),
            ("policy", a.policy != b.policy),
            ("events", a.events != b.events),
        ];
        if let Some((k, _)) = differs.iter().find(|(_, differ)| *differ) {
            return Err(bad_input(format!(
                "--from {}: scenario [{k}] differs from --from {}; only runs of one set-up can be pooled",
                d.name, first.name
            )));
        }
    }
    Ok(())
}

/// Every change recorded in `obs` (the runs of `name`) is an edge of
/// `graph`: a K with zeros off the graph could not explain one that is not.
fn require_moves_on(obs: &Observations, graph: &TaskGraph, name: &str) -> Result<()> {
    match obs.first_move_off(graph) {
        None => Ok(()),
        Some((r, s, i, j)) => Err(bad_input(format!(
            "--from {name}: transitions.csv: a change from task {i} to task {j} (repeat {}, step {s}); \
             robots change only between neighbouring tasks of the chain",
            obs.repeat_ids()[r]
        ))),
    }
}

/// The micro mean fractions over the states of the steady window,
/// `w.first - 1 ..= w.last`, pooled over repeats.
fn micro_steady_fractions(obs: &Observations, w: StepWindow) -> Vec<f64> {
    let states = (w.first - 1)..=w.last;
    (0..obs.tasks())
        .map(|i| {
            let v: Vec<f64> = states
                .clone()
                .flat_map(|s| (0..obs.repeats()).map(move |r| (r, s)))
                .map(|(r, s)| obs.fraction(r, s, i))
                .collect();
            Stat::of(&v).mean
        })
        .collect()
}

/// An explicit detailed-balance target: `tasks` finite fractions > 0
/// summing to 1.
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

/// Calibrates the runs of one set-up, pooled over `sources`.
pub fn calibrate(sources: &[Source], opts: &CalibrateOptions) -> Result<Calibration> {
    opts.check()?;
    check_poolable(sources)?;
    let first = &sources[0];
    let parts: Vec<Observations> = sources.iter().map(|d| d.obs.clone()).collect();
    let obs = Observations::pooled(&parts).map_err(|e| classify(e, "--from"))?;
    let tasks = first.tasks.clone();
    let m = tasks.len();
    let steps = obs.steps();
    // Robots change only between neighbouring tasks (agent_sim's chain; for
    // two tasks the chain is the complete graph), so K is tridiagonal with
    // exact zeros off the chain.
    let graph = TaskGraph::chain(m);
    require_moves_on(&obs, &graph, &first.name)?;
    let boot = opts.bootstrap;
    let steady = opts.steady_window(first, steps)?;

    let micro_eq = micro_steady_fractions(&obs, steady);
    let arena = &first.scenario.arena;
    let appendix_a = if tasks == ["harvesting", "storing"] {
        let x = appendix_a_fractions(arena.cache_outer_radius, arena.harvest_outer_radius)
            .map_err(|e| classify(e, "scenario.toml [arena]"))?;
        Some(x.to_vec())
    } else if arena.is_chain() && arena.tasks() == m {
        // The chained Eq 24 (forager's generalisation): x_i = r_i / sum_j r_j.
        let x = macro_model::appendix_a::chain_fractions(&arena.ring_radii())
            .map_err(|e| bad_input(format!("scenario.toml arena.ring_radii: {e}")))?;
        Some(x)
    } else {
        None
    };

    let mut fit_opts = ConstantFitOptions::new(graph.clone());
    fit_opts.time_model = opts.time_model;
    if let Some(target) = &opts.detailed_balance {
        let xbar = match target.as_str() {
            "appendix-a" => appendix_a.clone().ok_or_else(|| {
                bad_input("--xbar appendix-a: needs the tasks of the arena (harvesting,storing or a chain's) and its radii in scenario.toml")
            })?,
            "micro" => micro_eq.clone(),
            other => parse_xbar(other, m)?,
        };
        fit_opts.detailed_balance = Some(DVector::from_vec(xbar));
    }
    let fit = fit_constant_rates(&obs, &fit_opts).map_err(|e| classify(e, "constant-K fit"))?;
    let ci = bootstrap_constant_rates(&obs, &fit_opts, &boot)
        .map_err(|e| classify(e, "bootstrap of the constant-K fit"))?;
    let fitted_eq = equilibrium(&fit.k).map_err(|e| classify(e, "equilibrium of the fitted K"))?;
    let (macro_traj, rms) = macro_agreement(&obs, &fit, opts.time_model);

    let whole = StepWindow::whole(steps);
    let count_whole = window_rates(&obs, &graph, whole, &boot).map_err(|e| classify(e, "count estimate"))?;
    let count_steady =
        window_rates(&obs, &graph, steady, &boot).map_err(|e| classify(e, "steady-state estimate"))?;
    let series = rate_series(&obs, &graph, opts.window, &boot).map_err(|e| classify(e, "rate series"))?;

    let feedback = if m == 2 && obs.has_cache() {
        let mut fo = FeedbackOptions::new(first.scenario.swarm.objects as f64);
        fo.monotone = opts.monotone;
        Some(fit_feedback(&obs, &fo).map_err(|e| classify(e, "feedback fit"))?)
    } else {
        None
    };

    Ok(Calibration {
        sources: sources.iter().map(|s| s.name.clone()).collect(),
        options: opts.clone(),
        tasks,
        obs,
        graph,
        steady,
        fit,
        ci,
        xbar: fit_opts.detailed_balance,
        fitted_eq,
        macro_traj,
        rms,
        micro_eq,
        appendix_a,
        count_whole,
        count_steady,
        series,
        feedback,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
