//! A [`Calibration`] as the files' models: `rates.json` ([`Rates`]) and
//! `rates_timeseries.csv` ([`RatesTimeseries`]).

use super::Calibration;
use crate::error::Result;
use crate::output::Staged;
use crate::records::rates::{
    edge_label, BootstrapInfo, CrossCheck, DetailedBalance, Equilibria, FeedbackBlock, FeedbackSolvers,
    FitReport, RateEntry, Rates, StepRange, RATES,
};
use crate::records::rates_timeseries::{Column, RateKind, RatesTimeseries, Series, RATES_TIMESERIES};
use calibration::feedback::{mean_cache, BASIS};
use calibration::{micro_mean_standard_error, DVector, Observations};
use macro_model::stats::Stat;
use std::path::{Path, PathBuf};

/// The feedback model's form, in words (`rates.json` `feedback.form`).
const FEEDBACK_FORM: &str = "k_hs = a0 + a1 c/N + a2 x_s + a3 (c/N - m), k_sh = b0 + b1 c/N + b2 x_s + b3 (c/N - m), m(t+1) = m + (c/N - m)/T (a1, a3 >= 0, a2 <= 0, b1, b3 <= 0, b2 >= 0 unless --no-monotone); cache: c/N(t+1) - c/N(t) = alpha [x_h (O - c)/N](t - L) - beta x_s c/N";

/// What the cross-check compares (`rates.json` `cross_check.what`).
const CROSS_CHECK: &str = "QP value against the count estimate over the whole run (transitions / robot-steps); equal in expectation when the rates are constant";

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

impl Calibration {
    /// `rates.json`.
    pub fn rates(&self) -> Rates {
        let (obs, fit, tasks) = (&self.obs, &self.fit, &self.tasks);
        let m = tasks.len();
        let transient_end = self.steady.first - 1;
        let mut max_rel = 0.0f64;
        let rates = self
            .graph
            .edges()
            .iter()
            .enumerate()
            .map(|(e, &(i, j))| {
                let value = fit.k[(j, i)];
                if let Some(c) = self.count_whole[e].value.filter(|c| *c > 0.0) {
                    max_rel = max_rel.max((value - c).abs() / c);
                }
                RateEntry {
                    from: i,
                    to: j,
                    name: edge_label(tasks, i, j),
                    value,
                    ci95: self.ci[e],
                    count_whole_run: (&self.count_whole[e]).into(),
                    count_steady_state: (&self.count_steady[e]).into(),
                }
            })
            .collect();
        let feedback = self.feedback.as_ref().map(|f| FeedbackBlock {
            model: f.model.clone(),
            form: FEEDBACK_FORM.into(),
            basis: BASIS.map(String::from).to_vec(),
            monotone: self.options.monotone,
            rate_residual: f.rate_residual,
            cache_residual: f.cache_residual,
            rms_fraction_error: f.rms_fraction_error,
            rms_fraction_error_transient: rms_until(
                obs,
                |s| DVector::from_vec(vec![f.trajectory[s].x_h, f.trajectory[s].x_s]),
                transient_end,
            ),
            rms_cache_error: f.rms_cache_error,
            start_state: f.trajectory.first().copied(),
            end_state: f.trajectory.last().copied(),
            solver: FeedbackSolvers { rates: f.rate_solver.clone(), cache: f.cache_solver.clone() },
        });
        Rates {
            tasks: tasks.clone(),
            k: (0..m).map(|j| (0..m).map(|i| fit.k[(j, i)]).collect()).collect(),
            rates,
            equilibrium: Equilibria {
                fitted: self.fitted_eq.iter().copied().collect(),
                micro: self.micro_eq.clone(),
                appendix_a: self.appendix_a.clone(),
            },
            fit: FitReport {
                residual: fit.residual,
                rms_fraction_error: self.rms,
                rms_fraction_error_transient: rms_until(obs, |s| self.macro_traj[s].clone(), transient_end),
                micro_mean_standard_error: micro_mean_standard_error(obs),
                rows: fit.rows,
                time_model: self.options.time_model,
                detailed_balance: self.xbar.as_ref().map(|x| DetailedBalance {
                    target: self.options.detailed_balance.clone().unwrap_or_default(),
                    xbar: x.iter().copied().collect(),
                }),
                max_constraint_violation: fit.max_constraint_violation,
                min_information: fit.min_information,
                generator_violation: fit.generator_violation,
            },
            solver: fit.solver.clone(),
            cross_check: CrossCheck { what: CROSS_CHECK.into(), max_relative_difference: max_rel },
            steady_state: StepRange { from_step: self.steady.first - 1, to_step: self.steady.last },
            feedback,
            sources: self.sources.clone(),
            repeats: obs.repeats(),
            steps: obs.steps(),
            unexplained_changes: obs.unexplained_changes(),
            bootstrap: BootstrapInfo {
                replicates: self.options.bootstrap.replicates,
                seed: self.options.bootstrap.seed,
            },
        }
    }

    /// `rates_timeseries.csv`: per task the micro mean and fitted fractions
    /// (and the feedback model's, with the cache), then per edge the rates
    /// of every [`RateKind`] (feedback only with a feedback model).
    pub fn timeseries(&self) -> RatesTimeseries {
        let (obs, fit, feedback) = (&self.obs, &self.fit, self.feedback.as_ref());
        let rows = obs.steps() + 1;
        let column = |series: Series, cell: &dyn Fn(usize) -> Option<f64>| Column {
            series,
            cells: (0..rows).map(cell).collect(),
        };
        let mut columns = Vec::new();
        for i in 0..self.tasks.len() {
            columns.push(column(Series::Micro(i), &|s| Some(obs.mean_fraction(s, i))));
            columns.push(column(Series::Fitted(i), &|s| Some(self.macro_traj[s][i])));
            if let Some(f) = feedback {
                let x = |s: usize| if i == 0 { f.trajectory[s].x_h } else { f.trajectory[s].x_s };
                columns.push(column(Series::Feedback(i), &|s| Some(x(s))));
            }
        }
        let cache = mean_cache(obs);
        // The feedback model's demand memory, run on the micro mean cache.
        let mut memory = Vec::with_capacity(rows);
        if let Some(f) = feedback {
            columns.push(column(Series::CacheMicro, &|s| Some(cache[s])));
            columns.push(column(Series::CacheFeedback, &|s| Some(f.trajectory[s].cache_objects)));
            let mut m = cache[0] / f.model.robots;
            for c in &cache {
                memory.push(m);
                m += (c / f.model.robots - m) / f.model.memory_steps;
            }
        }
        for (e, &(i, j)) in self.graph.edges().iter().enumerate() {
            for kind in RateKind::ALL {
                if kind == RateKind::Feedback && feedback.is_none() {
                    continue;
                }
                let cell = |s: usize| -> Option<f64> {
                    if kind == RateKind::Fitted {
                        return Some(fit.k[(j, i)]);
                    }
                    let t = s.checked_sub(1)?;
                    let (p, w) = (&self.series.per_step[t][e], &self.series.windowed[t][e]);
                    match kind {
                        RateKind::Step => p.value,
                        RateKind::StepLo => p.ci95.map(|c| c[0]),
                        RateKind::StepHi => p.ci95.map(|c| c[1]),
                        RateKind::Window => w.value,
                        RateKind::WindowLo => w.ci95.map(|c| c[0]),
                        RateKind::WindowHi => w.ci95.map(|c| c[1]),
                        RateKind::Fitted => unreachable!("answered above"),
                        RateKind::Feedback => {
                            // The fitted rate at the micro mean observations of step t.
                            let f = feedback?;
                            let robots: Vec<f64> =
                                (0..obs.repeats()).map(|r| f64::from(obs.robots(r, t))).collect();
                            let c = cache[t] / Stat::of(&robots).mean.max(1.0);
                            let [k_hs, k_sh] = f.model.rates(c, obs.mean_fraction(t, 1), memory[t]);
                            Some(if i == 0 { k_hs } else { k_sh })
                        }
                    }
                };
                columns.push(column(Series::Rate { from: i, to: j, kind }, &cell));
            }
        }
        RatesTimeseries { tasks: self.tasks.clone(), columns }
    }

    /// Writes `rates.json` and `rates_timeseries.csv` into the folder `out`
    /// (replaced whole, never half-written); returns it.
    pub fn write(&self, out: &Path) -> Result<PathBuf> {
        let (rates, timeseries) = (self.rates().to_json()?, self.timeseries().to_csv());
        let staged = Staged::new(out)?;
        std::fs::write(staged.file(RATES), rates)?;
        std::fs::write(staged.file(RATES_TIMESERIES), timeseries)?;
        staged.commit()
    }
}
