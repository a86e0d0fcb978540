//! The macroscopic part of the report: constant rates fitted to the micro
//! runs (calibration), the macro trajectory dx/dt = K x against the micro
//! mean, V(t) of Eq. (8) for both, the fitted rates across the presets that
//! vary r_h and the storing speed, and the findings the claims table reads.

use crate::claims::{MacroFindings, NoiseRise};
use crate::error::Result;
use crate::figures::FigureOut;
use crate::runs::{RunData, Runs};
use calibration::{
    fit_constant_rates, macro_agreement, rate_series, window_rates, Bootstrap, ConstantFit,
    ConstantFitOptions, Observations, StepWindow, TaskGraph, TimeModel,
};
use macro_model::claims::{random_distribution, random_rate_matrix, section_iii, Family, SectionIII};
use macro_model::lyapunov::{
    eq10_terms, monitor_macro, monitor_micro, noise_band, v, LyapunovMonitor, MicroOptions, MonitorOptions,
    Target,
};
use macro_model::solve::{exact, PiecewiseConstant, StepMethod, Stepper, Trajectory};
use macro_model::stats::{steady_window, window_mean, Stat};
use macro_model::RateMatrix;
use reports::macro_figs::{lyapunov, micro_vs_macro, MicroMacro, TaskFraction, VTrace};
use reports::number::sig4;
use reports::sweep::{rates_sweep, RateCurve, RateSweep};
use reports::trace::MeanSd;
use reports::Rgb;

/// Figures and findings of the macro part.
#[derive(Debug, Default)]
pub struct MacroOut {
    /// forager's own figures.
    pub figures: Vec<FigureOut>,
    /// Figures that could not be drawn, with the reason.
    pub skipped: Vec<String>,
    /// What the claims read.
    pub findings: MacroFindings,
}

/// The tasks, in index order (0 harvesting, 1 storing).
const TASKS: [&str; 2] = ["harvesting", "storing"];
/// Bootstrap of the rate intervals (replicates, seed).
const BOOTSTRAP: Bootstrap = Bootstrap { replicates: 200, seed: 1 };

/// The run's observations ([`RunData::observations`]) and the constant K
/// fitted to them over the whole run (complete 2-task graph).
fn fit(run: &RunData) -> Result<(Observations, ConstantFit)> {
    let obs = run.observations()?;
    let f = fit_constant_rates(&obs, &ConstantFitOptions::new(TaskGraph::complete(2)))?;
    Ok((obs, f))
}

/// Runs the macro part on whatever runs are present.
pub fn run(runs: &Runs) -> Result<MacroOut> {
    let mut out = MacroOut::default();
    match runs.get("baseline") {
        None => {
            out.skipped.push("micro-vs-macro: needs runs baseline".into());
            out.findings.notes.push("needs runs baseline".into());
        }
        Some(base) => {
            out.findings.run = Some(base.name.clone());
            baseline_part(base, &mut out)
        }
    }
    sweep_part(runs, &mut out);
    if let Err(e) = surveys(&mut out.findings) {
        out.findings.notes.push(format!("the Section III survey failed: {e:#}"));
    }
    Ok(out)
}

fn baseline_part(base: &RunData, out: &mut MacroOut) {
    let (obs, k) = match fit(base) {
        Ok(x) => x,
        Err(e) => {
            out.skipped.push(format!("micro-vs-macro: fitting baseline failed: {e:#}"));
            out.findings.notes.push(format!("fitting baseline failed: {e:#}"));
            return;
        }
    };
    let measured = match measured_k(&obs) {
        Ok(m) => Some(m),
        Err(e) => {
            out.findings.notes.push(format!("the measured K(t) failed: {e:#}"));
            None
        }
    };
    match micro_macro_figure(base, &obs, &k, measured.as_ref()) {
        Ok(f) => out.figures.push(f),
        Err(e) => out.skipped.push(format!("micro-vs-macro: {e:#}")),
    }
    match eq5_ratio(base, &obs) {
        Ok(r) => out.findings.eq5_rate_ratio = r,
        Err(e) => out.findings.notes.push(format!("Eq. (5) estimate failed: {e:#}")),
    }
    match lyapunov_part(base, &k, measured.as_ref(), &mut out.findings) {
        Ok(f) => out.figures.push(f),
        Err(e) => {
            out.skipped.push(format!("lyapunov: {e:#}"));
            out.findings.notes.push(format!("the Lyapunov monitor failed: {e:#}"));
        }
    }
}

/// The macro figures of one run, whatever its scenario: `<stem>-micro-vs-macro`
/// (the run's mean fractions against dx/dt = K x with K fitted to it, and
/// K(t) from its own Eq. (5) rates) and `<stem>-lyapunov` (V(t) of the
/// macro solutions and of each repeat against the fitted K's equilibrium
/// and against Appendix A). Figures that cannot be drawn (a run whose
/// rates cannot be fitted, e.g. one without task changes) are listed in
/// `skipped` with the reason.
pub fn run_figures(run: &RunData, stem: &str, figures: &mut Vec<FigureOut>, skipped: &mut Vec<String>) {
    let (obs, k) = match fit(run) {
        Ok(x) => x,
        Err(e) => {
            skipped
                .push(format!("{stem}-micro-vs-macro, {stem}-lyapunov: fitting {} failed: {e:#}", run.name));
            return;
        }
    };
    // Without K(t) the figures still show the fitted K (its grey curve is left out).
    let measured = measured_k(&obs).ok();
    let mut each = |id: String, drawn: Result<(String, String)>| match drawn {
        Ok((caption, svg)) => figures.push(FigureOut { id, caption, svg, run: Some(run.name.clone()) }),
        Err(e) => skipped.push(format!("{id}: {e:#}")),
    };
    let mm = micro_macro(run, &obs, &k, measured.as_ref()).map(|m| {
        let caption = format!(
            "{}: micro mean (± sd) of each task's fraction against dx/dt = K x (Eq. 2) with K fitted to the \
             run (Euler steps, whole run): k_hs = {}, k_sh = {} per step, equilibrium x_s = {} (dotted), \
             RMS difference {}; dashed: Appendix A; grey: dx/dt = K(t) x with the run's own Eq. (5) rates \
             over ±25 steps",
            run.name,
            sig4(k.k[(1, 0)]),
            sig4(k.k[(0, 1)]),
            sig4(m.x_bar[1]),
            sig4(m.rms)
        );
        (caption, m.svg)
    });
    each(format!("{stem}-micro-vs-macro"), mm);
    let ly = lyapunov_of(run, &k, measured.as_ref()).map(|l| {
        let caption = format!(
            "{}: V(t) of Eq. (8), log axis. Macro, fitted K (black), towards its own equilibrium x_s = {}: \
             largest rise {} of V(0) = {}. Macro with the run's K(t) (grey). Micro: V of each repeat's \
             fractions (mean ± sd) towards the fitted equilibrium (blue) and towards Appendix A, x_s = {} (red)",
            run.name,
            sig4(l.x_bar[1]),
            sig4(l.macro_rise),
            sig4(l.macro_v0),
            sig4(l.appendix_x_s)
        );
        (caption, l.svg)
    });
    each(format!("{stem}-lyapunov"), ly);
}
/// Appendix A's storing fraction x_s = r_s / (r_s + r_h): Eq. (24) for N = 1.
fn appendix_x_s(run: &RunData) -> Result<f64> {
    let a = &run.scenario.arena;
    Ok(macro_model::appendix_a::eq24_n_storing(a.cache_outer_radius, a.harvest_outer_radius, 1.0)?)
}

/// Per-repeat task fractions [x_h, x_s] at every step.
fn fractions(run: &RunData) -> Vec<Vec<[f64; 2]>> {
    run.repeats()
        .iter()
        .map(|r| {
            r.n_harvesting
                .iter()
                .zip(&r.n_storing)
                .map(|(&h, &s)| if h + s > 0.0 { [h / (h + s), s / (h + s)] } else { [0.0, 0.0] })
                .collect()
        })
        .collect()
}

/// V (Eq. 8) of each repeat's fractions against `target`, mean and sd
/// across repeats.
fn micro_v(per_repeat: &[Vec<[f64; 2]>], target: &Target) -> MeanSd {
    let vs: Vec<Vec<f64>> = per_repeat.iter().map(|r| r.iter().map(|x| v(x, target)).collect()).collect();
    MeanSd::across(&vs.iter().map(Vec::as_slice).collect::<Vec<_>>())
}

/// V(t) of one run ([`lyapunov_of`]) and the numbers its captions and
/// the claims read.
struct Lyapunov {
    /// The figure.
    svg: String,
    /// The fitted K's equilibrium x̄.
    x_bar: Vec<f64>,
    /// Largest rise of V along the macro solution, relative to V(0) (or
    /// absolute when V(0) = 0).
    macro_rise: f64,
    /// V(0) of the macro solution.
    macro_v0: f64,
    /// The same along dx/dt = K(t) x, when K(t) was computed.
    kt_rise: Option<f64>,
    /// The micro monitor on the mean fractions: largest rise of the
    /// smoothed V, and its noise tolerance.
    micro_max_increase: f64,
    micro_tolerance: f64,
    /// Appendix A's x_s = r_s / (r_s + r_h).
    appendix_x_s: f64,
    /// V of the mean fractions against Appendix A's target (the paper's
    /// x̄), beyond the noise of the repeats.
    paper_target: NoiseRise,
}

/// The macro monitor on the fitted K (Eq. 13 for M = 2), the micro monitor
/// on the run's mean fractions, and V(t) of both on a log axis.
fn lyapunov_of(run: &RunData, fit: &ConstantFit, measured: Option<&Trajectory>) -> Result<Lyapunov> {
    let k =
        RateMatrix::from_k_rows(&[vec![fit.k[(0, 0)], fit.k[(0, 1)]], vec![fit.k[(1, 0)], fit.k[(1, 1)]]])?;
    let x_bar = macro_model::spectrum::equilibrium(&k)?.x_bar;
    let target = Target::new(x_bar.clone())?;
    let per_repeat = fractions(run);
    let t = run.t();
    let n = t.len();
    let mean: Vec<Vec<f64>> = (0..n)
        .map(|s| {
            (0..2)
                .map(|i| per_repeat.iter().map(|r| r[s][i]).sum::<f64>() / per_repeat.len() as f64)
                .collect()
        })
        .collect();
    // The macro model from the micro start (all harvesting), sampled at every step.
    let solution = exact(&k, &mean[0], &t)?;
    let series = monitor_macro(&k, &solution.trajectory, &target, MonitorOptions::new(0.0, 1e-6)?)?;
    let r = &series.report;
    let macro_rise = if r.initial > 0.0 { r.max_increase / r.initial } else { r.max_increase };
    let mean = Trajectory::new(t.clone(), mean)?;
    let micro = monitor_micro(&mean, &target, MicroOptions { window: 50, tolerance: None, epsilon: 1e-3 })?;
    let (kt_t, kt_v) = match measured {
        Some(m) => (m.t.clone(), v_along(m, &target)?),
        None => (Vec::new(), Vec::new()),
    };
    let kt_initial = kt_v.first().copied().unwrap_or(0.0);
    let kt_rise = kt_v.iter().scan(f64::INFINITY, |low, &v| {
        *low = low.min(v);
        Some(v - *low)
    });
    let kt_rise = kt_rise.fold(0.0, f64::max);
    let kt_rise = measured.map(|_| if kt_initial > 0.0 { kt_rise / kt_initial } else { kt_rise });
    let x_s = appendix_x_s(run)?;
    let appendix = Target::new(vec![1.0 - x_s, x_s])?;
    let paper_target = beyond_noise(&mean, &per_repeat, &appendix, run.steps())?;
    let traces = [
        VTrace {
            label: "macro, dx/dt = K x (fitted K), x̄ = its equilibrium".into(),
            t: t.clone(),
            v: MeanSd { mean: series.v.clone(), sd: None },
            colour: Some(Rgb::BLACK),
        },
        VTrace {
            label: "macro, dx/dt = K(t) x (Eq. 5 rates, ±25 steps), x̄ = fitted equilibrium".into(),
            t: kt_t,
            v: MeanSd { mean: kt_v, sd: None },
            colour: Some(Rgb::GREY),
        },
        VTrace {
            label: "micro, each repeat (mean ± sd), x̄ = fitted equilibrium".into(),
            t: t.clone(),
            v: micro_v(&per_repeat, &target),
            colour: Some(Rgb::STORING),
        },
        VTrace {
            label: "micro, each repeat (mean ± sd), x̄ = Appendix A (Eq. 24)".into(),
            t: t.clone(),
            v: micro_v(&per_repeat, &appendix),
            colour: Some(Rgb::HARVESTING),
        },
    ];
    Ok(Lyapunov {
        svg: lyapunov(&run.name, &traces)?,
        x_bar,
        macro_rise,
        macro_v0: r.initial,
        kt_rise,
        micro_max_increase: micro.report.max_increase,
        micro_tolerance: micro.report.tolerance,
        appendix_x_s: x_s,
        paper_target,
    })
}

/// [`lyapunov_of`] the baseline, with the findings the claims read: Sec.
/// III's V along the fitted K, along K(t) and of the micro mean.
fn lyapunov_part(
    base: &RunData,
    fit: &ConstantFit,
    measured: Option<&Trajectory>,
    findings: &mut MacroFindings,
) -> Result<FigureOut> {
    let l = lyapunov_of(base, fit, measured)?;
    findings.m2_fitted_v_rise = Some(l.macro_rise);
    let tol = l.micro_tolerance;
    findings.micro_v_rise = Some(if tol > 0.0 { l.micro_max_increase / tol } else { f64::INFINITY });
    if l.kt_rise.is_some() {
        findings.kt_v_rise = l.kt_rise;
    }
    findings.micro_v_paper_target = Some(l.paper_target);
    Ok(FigureOut {
        id: "lyapunov".into(),
        caption: format!(
            "forager: V(t) of Eq. (8) for the baseline run. Macro (black): largest rise {} of V(0) = {}. \
             Macro with the measured K(t) (grey): largest rise {} of V(0). \
             Micro (blue, red): V of each repeat's fractions, mean ± sd; the smoothed V of the mean fractions \
             rose by {} at most against a noise tolerance of {}. x̄ fitted: x_s = {}; Appendix A: x_s = {}",
            sig4(findings.m2_fitted_v_rise.unwrap_or(f64::NAN)),
            sig4(l.macro_v0),
            sig4(findings.kt_v_rise.unwrap_or(f64::NAN)),
            sig4(l.micro_max_increase),
            sig4(tol),
            sig4(l.x_bar[1]),
            sig4(l.appendix_x_s)
        ),
        svg: l.svg,
        run: None,
    })
}

/// Half-width, in standard errors, of V's noise band (`forager macro
/// --from`'s default `--noise-z`).
const NOISE_Z: f64 = 3.0;

/// V of the mean fractions against `target` and its rise beyond the noise
/// band of the repeats (standard errors = sd across repeats / sqrt(R),
/// pointwise, as `forager macro --from` judges a run).
fn beyond_noise(
    mean: &Trajectory,
    per_repeat: &[Vec<[f64; 2]>],
    target: &Target,
    steps: u64,
) -> Result<NoiseRise> {
    let se: Vec<Vec<f64>> = (0..mean.len())
        .map(|s| {
            (0..2).map(|i| Stat::of(&per_repeat.iter().map(|r| r[s][i]).collect::<Vec<_>>()).se()).collect()
        })
        .collect();
    let band = noise_band(mean, &se, target, NOISE_Z, 1)?;
    let vs: Vec<f64> = mean.x.iter().map(|x| v(x, target)).collect();
    let (from, to) = steady_window(steps);
    Ok(NoiseRise {
        z: NOISE_Z,
        increase: band.significant_increase,
        from: band.from,
        at: band.at,
        v_start: vs.first().copied().unwrap_or(f64::NAN),
        v_steady: window_mean(&vs, from as usize, to as usize),
    })
}

/// Half-width, in steps, of the Eq. (5) window for K(t) (calibrate's default).
const KT_HALF_WIDTH: usize = 25;

/// The Eq. (5) rates of the run over a moving window of +-[`KT_HALF_WIDTH`]
/// steps as one rate matrix per step, on the chain graph of its tasks (two
/// tasks: harvesting <-> storing). An undefined rate (nobody in task i) is
/// 0, as in `forager macro --rates-timeseries`.
pub(crate) fn measured_ks(obs: &Observations) -> Result<Vec<RateMatrix>> {
    let m = obs.tasks();
    let graph = TaskGraph::chain(m);
    let series = rate_series(obs, &graph, KT_HALF_WIDTH, &Bootstrap { replicates: 0, seed: 1 })?;
    let ks = series
        .windowed
        .iter()
        .map(|row| {
            let mut k = vec![vec![0.0; m]; m];
            for (e, &(i, j)) in series.edges.iter().enumerate() {
                let r = row[e].value.unwrap_or(0.0);
                k[j][i] += r;
                k[i][i] -= r;
            }
            RateMatrix::from_k_rows(&k)
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    Ok(ks)
}

/// dx/dt = K(t) x from the micro start, K(t) = [`measured_ks`], constant
/// over each step and taken one Euler step at a time (as `forager macro
/// --rates-timeseries --rate-column window`).
pub(crate) fn measured_k(obs: &Observations) -> Result<Trajectory> {
    let ks = measured_ks(obs)?;
    let steps = ks.len() as f64;
    let schedule = PiecewiseConstant::per_step(ks)?;
    let x0: Vec<f64> = (0..obs.tasks()).map(|i| obs.mean_fraction(0, i)).collect();
    let sol = Stepper::new(1.0, StepMethod::Euler)?.integrate(&schedule, &x0, 0.0, steps)?;
    Ok(sol.trajectory)
}

/// V (Eq. 8) along a trajectory against `target`.
pub(crate) fn v_along(trajectory: &Trajectory, target: &Target) -> Result<Vec<f64>> {
    let mut monitor = LyapunovMonitor::new(target.clone(), MonitorOptions::new(0.0, 1e-6)?);
    let vs = trajectory.t.iter().zip(&trajectory.x).map(|(t, x)| monitor.observe(*t, x));
    Ok(vs.collect::<std::result::Result<Vec<_>, _>>()?)
}

/// Seed of the Section III surveys (one stream per family and M).
pub const SURVEY_SEED: u64 = 20_261_214;

/// Section III on the macro model alone ([`section_iii`]: random rate
/// matrices, V towards each K's own equilibrium, and Eq. (14)'s draws),
/// with agent_sim's named generator seeded from ([`SURVEY_SEED`], stream),
/// so the surveys are reproducible without a generator of our own.
pub fn surveys(findings: &mut MacroFindings) -> Result<()> {
    let s: SectionIII = section_iii(|stream| agent_sim::repeat_rng(SURVEY_SEED, stream))?;
    findings.m2_survey = Some(s.m2_rose);
    findings.m3_survey = Some(s.m3_rose);
    findings.m3_eq10_terms = Some(s.m3_eq10_terms);
    findings.m3_reversible_survey = Some(s.m3_reversible_rose);
    findings.eq14_printed_not_negative = Some(s.eq14_printed_not_negative);
    findings.eq14_two_group_misses = Some(s.eq14_two_group_misses);
    let [stationary, random] = eq10_sum_survey()?;
    findings.m3_eq10_sum_positive = Some(stationary);
    findings.m3_eq10_sum_positive_random_target = Some(random);
    Ok(())
}

/// Eq. (10)'s whole sum where Eq. (7) fails: for M = 3..6, 100 random
/// strongly connected K each (almost surely not reversible) and x uniform
/// on the simplex; x̄ = K's equilibrium, then x̄ uniform on the simplex
/// (not K's equilibrium). Returns (cases where the sum was positive beyond
/// rounding, cases) for each target. Stream 300 + M of [`SURVEY_SEED`].
fn eq10_sum_survey() -> Result<[(usize, usize); 2]> {
    let mut out = [(0, 0); 2];
    for m in 3..=6 {
        let mut rng = agent_sim::repeat_rng(SURVEY_SEED, 300 + m as u32);
        for _ in 0..100 {
            let k = random_rate_matrix(m, Family::StronglyConnected, &mut rng)?;
            let x = random_distribution(m, &mut rng);
            let stationary = Target::new(macro_model::spectrum::equilibrium(&k)?.x_bar)?;
            let random = Target::new(random_distribution(m, &mut rng))?;
            for (slot, target) in out.iter_mut().zip([stationary, random]) {
                let sum: f64 = eq10_terms(&k, &x, &target).iter().map(|t| t.value).sum();
                // The survey's rounding floor for a rate of V (macro_model::claims::survey).
                slot.0 += usize::from(sum > 1e-10 * k.max_exit_rate() * v(&x, &target).max(1.0));
                slot.1 += 1;
            }
        }
    }
    Ok(out)
}

/// The micro-vs-macro figure of one run and the numbers its captions read.
struct MicroVsMacro {
    /// The figure.
    svg: String,
    /// The fitted K's equilibrium.
    x_bar: Vec<f64>,
    /// RMS difference of the macro trajectory from the micro mean.
    rms: f64,
}

/// The run's mean fractions (± sd) against dx/dt = K x with the fitted
/// K, Appendix A dashed, the fitted equilibrium dotted and K(t) grey.
fn micro_macro(
    run: &RunData,
    obs: &Observations,
    k: &ConstantFit,
    measured: Option<&Trajectory>,
) -> Result<MicroVsMacro> {
    let (traj, rms) = macro_agreement(obs, k, TimeModel::Euler);
    let eq = calibration::equilibrium(&k.k)?;
    let tr = run.trace(&run.name)?;
    let x_s = appendix_x_s(run)?;
    let appendix = [1.0 - x_s, x_s];
    let micro = [&tr.fraction_harvesting, &tr.fraction_storing];
    let tasks = (0..2)
        .map(|i| TaskFraction {
            name: TASKS[i].into(),
            micro: MeanSd { mean: micro[i].mean.clone(), sd: micro[i].sd.clone() },
            macro_x: traj.iter().map(|x| x[i]).collect(),
            macro_measured: measured.map(|m| m.x.iter().map(|x| x[i]).collect()),
            appendix_a: Some(appendix[i]),
            fitted_equilibrium: Some(eq[i]),
        })
        .collect();
    let data = MicroMacro { scenario: run.name.clone(), t: tr.t.clone(), macro_t: tr.t.clone(), tasks };
    Ok(MicroVsMacro { svg: micro_vs_macro(&data)?, x_bar: eq.iter().copied().collect(), rms })
}

fn micro_macro_figure(
    base: &RunData,
    obs: &Observations,
    k: &ConstantFit,
    measured: Option<&Trajectory>,
) -> Result<FigureOut> {
    let m = micro_macro(base, obs, k, measured)?;
    Ok(FigureOut {
        id: "micro-vs-macro".into(),
        caption: format!(
            "forager: micro mean (± sd) of the baseline run against dx/dt = K x (Eq. 2) with K fitted \
             to it (Euler steps, whole run): k_hs = {}, k_sh = {} per step, equilibrium x_s = {}, \
             RMS difference {}. Grey: dx/dt = K(t) x with the run's own Eq. (5) rates over ±25 steps",
            sig4(k.k[(1, 0)]),
            sig4(k.k[(0, 1)]),
            sig4(m.x_bar[1]),
            sig4(m.rms)
        ),
        svg: m.svg,
        run: None,
    })
}

/// Eq. (5) window estimate of k_hs over the steady window against the
/// first 200 steps: (ratio, standard error from the bootstrap intervals).
fn eq5_ratio(base: &RunData, obs: &Observations) -> Result<Option<(f64, f64)>> {
    let steps = base.steps() as usize;
    let graph = TaskGraph::complete(2);
    let early = window_rates(obs, &graph, StepWindow { first: 1, last: 200.min(steps) }, &BOOTSTRAP)?;
    let late = window_rates(obs, &graph, StepWindow::between_states(steps / 2, steps), &BOOTSTRAP)?;
    let pick = |v: &[calibration::RateEstimate]| v.iter().find(|e| (e.from, e.to) == (0, 1)).cloned();
    let (Some(e), Some(l)) = (pick(&early), pick(&late)) else { return Ok(None) };
    let (Some(ev), Some(lv)) = (e.value, l.value) else { return Ok(None) };
    // A 95 % interval is about +- 1.96 se.
    let se = |ci: Option<[f64; 2]>| ci.map(|[lo, hi]| (hi - lo) / (2.0 * 1.96)).unwrap_or(0.0);
    let r = lv / ev;
    let rel = ((se(e.ci95) / ev).powi(2) + (se(l.ci95) / lv).powi(2)).sqrt();
    Ok(Some((r, r * rel)))
}

/// Fitted k_hs and k_sh with bootstrap 95 % intervals for each of `names`.
fn sweep(runs: &Runs, parameter: &str, unit: &str, points: &[(&str, f64)]) -> Result<Option<RateSweep>> {
    let present: Vec<(&RunData, f64)> =
        points.iter().filter_map(|(n, x)| runs.get(*n).map(|r| (r, *x))).collect();
    if present.len() < 2 {
        return Ok(None);
    }
    let graph = TaskGraph::complete(2);
    let opts = ConstantFitOptions::new(graph.clone());
    let mut values = [Vec::new(), Vec::new()];
    let mut lo = [Vec::new(), Vec::new()];
    let mut hi = [Vec::new(), Vec::new()];
    for (run, _) in &present {
        let (obs, f) = fit(run)?;
        let cis = calibration::bootstrap_constant_rates(&obs, &opts, &BOOTSTRAP)?;
        for (e, &(i, j)) in graph.edges().iter().enumerate() {
            let slot = if (i, j) == (0, 1) { 0 } else { 1 };
            let v = f.k[(j, i)];
            values[slot].push(v);
            let [l, h] = cis[e].unwrap_or([v, v]);
            lo[slot].push(l);
            hi[slot].push(h);
        }
    }
    let label = ["k_hs (harvesting -> storing)", "k_sh (storing -> harvesting)"];
    let colour = [Rgb::HARVESTING, Rgb::STORING];
    let rates = (0..2)
        .map(|s| RateCurve {
            label: label[s].into(),
            value: values[s].clone(),
            ci95: Some((lo[s].clone(), hi[s].clone())),
            colour: Some(colour[s]),
        })
        .collect();
    Ok(Some(RateSweep {
        parameter: parameter.into(),
        unit: unit.into(),
        x: present.iter().map(|p| p.1).collect(),
        rates,
    }))
}

fn sweep_part(runs: &Runs, out: &mut MacroOut) {
    let sweeps = [
        sweep(runs, "harvest outer radius r_h", "m", &[("baseline", 5.0), ("arena-15", 15.0)]),
        sweep(
            runs,
            "storing speed factor",
            "x harvesting speed",
            &[("storing-slow", 0.5), ("baseline", 1.0), ("storing-fast", 4.0)],
        ),
    ];
    let mut ok = Vec::new();
    for s in sweeps {
        match s {
            Ok(Some(s)) => ok.push(s),
            Ok(None) => {}
            Err(e) => out.skipped.push(format!("rates-sweep: a fit failed: {e:#}")),
        }
    }
    if ok.is_empty() {
        out.skipped.push("rates-sweep: needs baseline with arena-15 or the storing-speed runs".into());
        return;
    }
    match rates_sweep(&ok) {
        Ok(svg) => out.figures.push(FigureOut {
            run: None,
            id: "rates-sweep".into(),
            caption: "forager: constant k_hs and k_sh fitted to each preset (whole run, Euler steps) \
                      against the harvest radius (baseline, arena-15) and the storing speed \
                      (storing-slow, baseline, storing-fast); bands: bootstrap 95 % intervals over repeats"
                .into(),
            svg,
        }),
        Err(e) => out.skipped.push(format!("rates-sweep: {e:#}")),
    }
}
