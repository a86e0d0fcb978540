//! A chain of M >= 3 tasks in `forager report` (issue 12): its figures and
//! its rows of the claims table, from a `forager simulate` folder of a chain
//! (`chain-3`, `chain-4` or any `arena.ring_radii` scenario).
//!
//! [`ChainRun`] holds the run as written ([`RunTables`] by task and cache);
//! [`chain_report`] calibrates it (the constant K on the chain graph, the
//! Eq. (5) rates K(t)) and gives
//! - the figures `<stem>-counts` (each task's robots and each cache's objects
//!   over time, mean +- sd across repeats, the chained Appendix A dashed),
//!   `<stem>-lyapunov` (V(t) of the micro mean, along the fitted K and along
//!   the measured K(t)) and `<stem>-arena` (repeat 0 at the start and the end);
//! - the claims of [`CHAIN_CLAIMS`], each test fixed here before any data is
//!   read (MODEL.md section 8, "Claims on chains").

use crate::calibrate::{calibrate, CalibrateOptions, Calibration, Source};
use crate::error::{bad_input, Context, Result};
use crate::figures::{arena_figure, FigureOut};
use crate::records::run::{Counts, RunFolder, RunTables};
use crate::reproduce::macro_part::{measured_k, measured_ks, v_along};
use agent_sim::Scenario;
use calibration::StepWindow;
use macro_model::lyapunov::{dv_dt_macro, eq14_two_group_terms, Target};
use macro_model::solve::Trajectory;
use macro_model::stats::{window_mean, Stat};
use reports::claims::{Claim, Evidence, Test};
use reports::macro_figs::task_colour;
use reports::number::sig4;
use reports::{Figure, LineKind, Panel, Rgb, Series};
use std::path::Path;

/// The ids (after `<run>-`) of the claims every chain gets, in table order.
pub const CHAIN_CLAIMS: [&str; 6] = [
    "fitted-k-v-decreases",
    "settles-to-fitted-equilibrium",
    "kt-v-non-increasing",
    "eq14-two-group-implies-decrease",
    "follows-chained-appendix-a",
    "changes-steep-then-gentle",
];

/// The kinds of figure every chain gets, files `<stem>-<kind>.svg` in page
/// order ([`chain_report`]).
pub const CHAIN_FIGURES: [&str; 3] = ["counts", "lyapunov", "arena"];

/// The file stem of a chain's figures in `report` and `reproduce`: `run-<name>`.
pub fn figure_stem(name: &str) -> String {
    format!("run-{}", crate::figures::file_stem(name))
}

/// A chain's run as `forager simulate` wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainRun {
    /// Scenario name (summary.json's `scenario`).
    pub name: String,
    /// The resolved scenario.
    pub scenario: Scenario,
    /// Its TOML text, as in `scenario.toml`.
    pub scenario_toml: String,
    /// `runs.csv` and `transitions.csv`, by task and cache.
    pub tables: RunTables,
}

impl ChainRun {
    /// A folder read through [`RunFolder::read`]; refuses a two-task run.
    pub fn from_folder(folder: RunFolder) -> Result<Self> {
        let m = folder.tables.tasks.len();
        if m < 3 {
            return Err(bad_input(format!(
                "{}: {m} tasks; a chain has at least 3 (arena.ring_radii)",
                folder.path.display()
            )));
        }
        Ok(ChainRun {
            name: folder.summary.scenario,
            scenario: folder.scenario,
            scenario_toml: folder.scenario_toml,
            tables: folder.tables,
        })
    }

    /// The run of `params` (a chain) in memory.
    pub fn from_run(params: &agent_sim::CheckedScenario, tables: RunTables) -> Self {
        let s = params.scenario();
        ChainRun { name: s.name.clone(), scenario: s.clone(), scenario_toml: s.to_toml_string(), tables }
    }

    /// Reads the simulate folder `dir`.
    pub fn read(dir: &Path) -> Result<Self> {
        Self::from_folder(RunFolder::read(dir)?)
    }

    /// Task names, outer to inner.
    pub fn tasks(&self) -> &[String] {
        &self.tables.tasks
    }

    /// The last step.
    pub fn steps(&self) -> usize {
        self.tables.repeats.first().map_or(0, |r| r.counts.len().saturating_sub(1))
    }

    /// Repeats.
    pub fn repeats(&self) -> usize {
        self.tables.repeats.len()
    }

    /// The chained Appendix A count of each task (Eq 24 chained, N at the start).
    pub fn appendix_a(&self) -> Result<Vec<f64>> {
        let x = macro_model::appendix_a::chain_fractions(&self.scenario.arena.ring_radii())
            .map_err(|e| bad_input(format!("scenario `{}` arena.ring_radii: {e}", self.name)))?;
        Ok(x.iter().map(|x| x * self.scenario.swarm.robots as f64).collect())
    }

    /// Mean and sd across repeats of `f(counts)` at every step.
    fn curve(&self, f: impl Fn(&Counts) -> f64) -> (Vec<f64>, Vec<f64>) {
        let cols = self.tables.columns(f);
        (0..=self.steps())
            .map(|s| {
                let v: Vec<f64> = cols.iter().map(|c| c[s]).collect();
                let st = Stat::of(&v);
                (st.mean, st.sd)
            })
            .unzip()
    }

    /// Each repeat's mean of `f(counts)` over the steady window (states
    /// `w.first - 1 ..= w.last`), as mean and sd across repeats.
    fn steady(&self, w: StepWindow, f: impl Fn(&Counts) -> f64) -> Stat {
        let per: Vec<f64> =
            self.tables.columns(f).iter().map(|c| window_mean(c, w.first - 1, w.last + 1)).collect();
        Stat::of(&per)
    }
}

/// A chain's figures and claims.
#[derive(Debug, Clone)]
pub struct ChainReport {
    /// The figures, in page order.
    pub figures: Vec<FigureOut>,
    /// The claims, in [`CHAIN_CLAIMS`] order.
    pub claims: Vec<Claim>,
    /// The calibration the macro claims read.
    pub calibration: Calibration,
}

/// The calibration of the run with `forager calibrate`'s defaults.
fn calibrated(run: &ChainRun) -> Result<Calibration> {
    let source = Source::from_tables(&run.name, run.scenario.clone(), &run.tables, None)?;
    calibrate(&[source], &CalibrateOptions::default())
}

/// The largest rise of V between two samples, over V at the first sample.
fn largest_rise(v: &[f64]) -> Option<f64> {
    let v0 = *v.first()?;
    let rise = v.windows(2).map(|w| w[1] - w[0]).fold(f64::NEG_INFINITY, f64::max);
    (v0 > 0.0).then(|| rise.max(0.0) / v0)
}

/// Figures and claims of `run`, drawn into files `<stem>-*.svg`.
pub fn chain_report(run: &ChainRun, stem: &str) -> Result<ChainReport> {
    let cal = calibrated(run).with_context(|| format!("calibrating {}", run.name))?;
    let obs = &cal.obs;
    let target = Target::new(cal.fitted_eq.iter().copied().collect())
        .map_err(|e| bad_input(format!("{}: the fitted equilibrium: {e}", run.name)))?;
    let t: Vec<f64> = (0..=obs.steps()).map(|s| s as f64).collect();
    let fitted =
        Trajectory::new(t.clone(), cal.macro_traj.iter().map(|x| x.iter().copied().collect()).collect())?;
    let micro = Trajectory::new(
        t.clone(),
        (0..=obs.steps()).map(|s| (0..obs.tasks()).map(|i| obs.mean_fraction(s, i)).collect()).collect(),
    )?;
    let kt = measured_k(obs)?;
    let (v_fit, v_micro, v_kt) =
        (v_along(&fitted, &target)?, v_along(&micro, &target)?, v_along(&kt, &target)?);
    let figures = vec![
        counts_figure(run, stem, &t)?,
        lyapunov_figure(run, stem, &t, &v_micro, &v_fit, &v_kt)?,
        arena(run, stem)?,
    ];
    let claims = claims(run, &cal, &target, &v_fit, &v_kt)?;
    Ok(ChainReport { figures, claims, calibration: cal })
}

fn svg(fig: &Figure) -> Result<String> {
    Ok(reports::panels::render(fig)?)
}

fn counts_figure(run: &ChainRun, stem: &str, t: &[f64]) -> Result<FigureOut> {
    let a = run.appendix_a()?;
    let mut tasks = Panel::new("(a) robots per task", "time [time step]", "robots");
    for (i, name) in run.tasks().iter().enumerate() {
        let (mean, sd) = run.curve(|c| f64::from(c.n[i]));
        let colour = task_colour(name, i);
        tasks.series.push(Series::new(name.clone(), t.to_vec(), mean).with_sd(sd).colour(colour));
        tasks.series.push(
            Series::new(format!("{name}, Appendix A chained"), vec![t[0], t[t.len() - 1]], vec![a[i], a[i]])
                .colour(colour)
                .line(LineKind::Dashed),
        );
    }
    let mut caches = Panel::new("(b) objects lying in each cache ring", "time [time step]", "objects");
    for k in 0..run.tasks().len() - 1 {
        let (mean, sd) = run.curve(|c| f64::from(c.caches[k]));
        caches.series.push(
            Series::new(format!("cache_{}", k + 1), t.to_vec(), mean).with_sd(sd).colour(Rgb::palette(k + 1)),
        );
    }
    let fig = Figure::new(format!("forager: {}, tasks and caches", run.name), vec![tasks, caches]).columns(2);
    Ok(FigureOut {
        id: format!("{stem}-counts"),
        caption: format!(
            "{}: robots per task (outer to inner) and objects lying in each cache ring over time, mean ± sd \
             across {} repeats; dashed: the chained Appendix A count n_i = N r_i / Σ r_j (forager's \
             generalisation, not the paper's)",
            run.name,
            run.repeats()
        ),
        svg: svg(&fig)?,
        run: Some(run.name.clone()),
    })
}

fn lyapunov_figure(
    run: &ChainRun,
    stem: &str,
    t: &[f64],
    micro: &[f64],
    fit: &[f64],
    kt: &[f64],
) -> Result<FigureOut> {
    let mut p = Panel::new("V(t) towards the fitted K's equilibrium", "time [time step]", "V (Eq. 8)")
        .y_axis(reports::YAxis::LOG);
    p.series.push(Series::new("micro mean", t.to_vec(), micro.to_vec()).colour(Rgb::BLUE));
    p.series.push(Series::new("macro, fitted K", t.to_vec(), fit.to_vec()).colour(Rgb::BLACK));
    p.series.push(
        Series::new("macro, measured K(t)", t[..kt.len()].to_vec(), kt.to_vec())
            .colour(Rgb::GREY)
            .line(LineKind::Dotted),
    );
    let fig = Figure::new(format!("forager: {}, V(t)", run.name), vec![p]);
    Ok(FigureOut {
        id: format!("{stem}-lyapunov"),
        caption: format!(
            "{}: V(t) (Eq. 8) towards the equilibrium of the K fitted on the chain graph, of the micro mean \
             fractions (blue), along dx/dt = K x (black) and along dx/dt = K(t) x with the run's Eq. (5) \
             rates over ±25 steps (grey)",
            run.name
        ),
        svg: svg(&fig)?,
        run: Some(run.name.clone()),
    })
}

fn arena(run: &ChainRun, stem: &str) -> Result<FigureOut> {
    let last = run.steps() as u64;
    let caption = format!(
        "{}: the arena with its {} rings, repeat 0 at the start and at its last step, step {last}",
        run.name,
        run.tasks().len() + 1
    );
    arena_figure(&run.name, &run.scenario, last, stem, caption)
}

/// One chain claim: id `<run>-<what>`, measured on the run.
#[allow(clippy::too_many_arguments)]
fn claim(
    run: &ChainRun,
    what: &str,
    text: String,
    source: &str,
    paper: &str,
    unit: &str,
    test: Test,
    measured: Option<f64>,
    evidence: Evidence,
    note: String,
) -> Claim {
    let matches = agent_sim::presets::chains().into_iter().find(|p| p.scenario.name == run.name).map(|p| {
        let mut a = p.scenario;
        a.run = run.scenario.run.clone();
        a == run.scenario
    });
    Claim::judged(format!("{}-{what}", run.name), text, source, paper, unit, test, measured, None)
        .evidence(evidence)
        .measured_on(vec![run.name.clone()], Some(matches.unwrap_or(false)))
        .note(note)
}

fn claims(
    run: &ChainRun,
    cal: &Calibration,
    target: &Target,
    v_fit: &[f64],
    v_kt: &[f64],
) -> Result<Vec<Claim>> {
    let m = run.tasks().len();
    let w = cal.steady;
    let mut out = Vec::new();
    let fmt = |v: &[f64]| v.iter().map(|x| sig4(*x)).collect::<Vec<_>>().join(", ");

    // 1. Sec. III for M >= 3: V of the fitted K decreases along dx/dt = Kx.
    out.push(claim(
        run,
        CHAIN_CLAIMS[0],
        format!("For the {m}-task chain, V of the fitted K decreases along Eq. (2) (Sec. III, M >= 3)"),
        "Eq. (2), (8), (11), Sec. III",
        "dV/dt < 0",
        "largest rise of V / V(0) along dx/dt = Kx from the micro start, K fitted on the chain graph (Euler steps), x̄ = its equilibrium",
        Test::AtMost { bound: 1e-9 },
        largest_rise(v_fit),
        Evidence::Macro,
        format!("V {} -> {}", sig4(v_fit[0]), sig4(*v_fit.last().unwrap_or(&f64::NAN))),
    ));

    // 2. "converge almost certainly": the swarm's steady fractions against the fitted equilibrium.
    let r = run.repeats() as f64;
    let z: Vec<f64> = (0..m)
        .map(|i| {
            let s = run.steady(w, |c| f64::from(c.n[i]) / c.n.iter().map(|&n| f64::from(n)).sum::<f64>());
            (s.mean - cal.fitted_eq[i]).abs() / (s.sd / r.sqrt())
        })
        .collect();
    out.push(claim(
        run,
        CHAIN_CLAIMS[1],
        format!("The {m}-task swarm settles to the fitted K's equilibrium within its noise"),
        "Sec. III (\"converge almost certainly\")",
        "converges",
        "largest |steady micro fraction - fitted equilibrium| over the tasks, in standard errors of the mean across repeats",
        Test::AtMost { bound: 3.0 },
        z.iter().copied().reduce(f64::max),
        Evidence::Macro,
        format!("per task {}; fitted {}, micro {}", fmt(&z), fmt(cal.fitted_eq.as_slice()), fmt(&cal.micro_eq)),
    ));

    // 3. V along the measured K(t).
    out.push(claim(
        run,
        CHAIN_CLAIMS[2],
        format!("Along Eq. (2) driven by the {m}-task swarm's own Eq. (5) rates, V towards the fitted equilibrium never rises"),
        "Eq. (2), (5), (8), (11), Sec. III",
        "dV/dt < 0",
        "largest rise of V / V(0) along Eq. (2) with K(t) = Eq. (5) over ±25 steps (Euler steps), x̄ = fitted equilibrium",
        Test::AtMost { bound: 1e-9 },
        largest_rise(v_kt),
        Evidence::Macro,
        "as sec3-macro-kt-v-non-increasing, on the chain".into(),
    ));

    // 4. Eq. 14's two-group reading on the measured rates at the micro mean.
    let ks = measured_ks(&cal.obs)?;
    let (mut qualifying, mut misses) = (0usize, 0usize);
    for (s, k) in ks.iter().enumerate() {
        let x: Vec<f64> = (0..m).map(|i| cal.obs.mean_fraction(s, i)).collect();
        if eq14_two_group_terms(k, &x, target).iter().all(|t| t.value <= 0.0) {
            qualifying += 1;
            if dv_dt_macro(k, &x, target) > 0.0 {
                misses += 1;
            }
        }
    }
    out.push(claim(
        run,
        CHAIN_CLAIMS[3],
        format!("On the {m}-task swarm's measured rates, whenever every two-group term of Eq. (14) is <= 0, dV/dt <= 0"),
        "Eq. (14), Sec. III",
        "dV/dt <= 0 when every term is <= 0",
        "steps where every two-group term was <= 0 yet dV/dt > 0 (K(t) = Eq. (5) over ±25 steps at the micro mean x(s-1), x̄ = fitted equilibrium)",
        Test::AtMost { bound: 0.0 },
        Some(misses as f64),
        Evidence::Macro,
        format!("{qualifying} of {} steps had every two-group term <= 0", ks.len()),
    ));

    // 5. The allocation against the chained Appendix A.
    let a = run.appendix_a()?;
    let n: Vec<f64> = (0..m).map(|i| run.steady(w, |c| f64::from(c.n[i])).mean).collect();
    let dev: Vec<f64> = n.iter().zip(&a).map(|(n, a)| n / a - 1.0).collect();
    out.push(claim(
        run,
        CHAIN_CLAIMS[4],
        format!("The {m}-task allocation follows the chained Appendix A (n_i / r_i equal) within 25 %"),
        "Appendix A, Eq. (21)-(24) chained (forager's generalisation)",
        &format!("n = {}", fmt(&a)),
        "largest |steady n_i / Appendix A n_i - 1| over the tasks",
        Test::AtMost { bound: 0.25 },
        dev.iter().map(|d| d.abs()).reduce(f64::max),
        Evidence::Swarm,
        format!("steady n {} against {}", fmt(&n), fmt(&a)),
    ));

    // 6. Task changes rise steeply then gently (Fig. 4(a)'s rule, on the chain).
    let (changes, _) = run.curve(|c| c.task_changes as f64);
    let end = run.steps();
    let slope =
        |a: usize, b: usize| if b > a { (changes[b] - changes[a]) / (b - a) as f64 } else { f64::NAN };
    let (early, late) = (slope(0, 200.min(end)), slope(200.min(end), end));
    out.push(claim(
        run,
        CHAIN_CLAIMS[5],
        format!("On the {m}-task chain, task changes rise steeply in the first 200 steps, then gently"),
        "Fig. 4(a), Sec. V",
        "steep, then gentle",
        "mean changes per step over steps 0-200 / over steps 200-T",
        Test::AtLeast { bound: 2.0 },
        Some(early / late).filter(|v| v.is_finite()),
        Evidence::Swarm,
        format!("{early:.3} then {late:.3} changes per step"),
    ));
    Ok(out)
}
