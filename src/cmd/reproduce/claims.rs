//! The claims table: one row per claim the paper makes, each with its test
//! and tolerance fixed here, in code, before any data is read.
//!
//! Tolerances follow four rules written down once (MODEL.md §6):
//! - "about X" (a number the paper reads off its figures): within 25 %
//!   relative of X;
//! - a proportion the paper states in per cent ("40 %", "30 %"): within
//!   0.05 absolute;
//! - "the same" between two forager runs: the ratio within 10 % of 1;
//! - "more", "fewer", "faster", "lower": the ratio at least 5 % beyond 1 in
//!   the stated direction (a step count: at least 1 step earlier / later),
//!   so that noise alone does not decide; "doubles" / "half": the ratio
//!   within 25 % of 2 or 0.5; "many more": at least twice.
//!
//! Steady values are each repeat's time average over steps [steps / 2,
//! steps] (as in `summary.json`), then mean +- sd across repeats.
//! Comparisons of two runs are ratios or differences of those means with a
//! standard error. Time-course claims (reaching, settling, overshoot,
//! recovery) are read off the mean curve across repeats, as the paper reads
//! its figures, with a trailing 50-step moving mean; they carry no spread.

use super::data::RunData;
use super::figures::Runs;
use super::stats::{
    self, cache_objects, difference, first_reaching, last, mean_curve, n_storing, nest_deliveries, overshoot,
    ratio, sd_curve, settling_step, slope, steady, steady_fluctuation, steady_window, storing_fraction,
    task_changes, Stat,
};
use reports::claims::{Claim, ClaimsTable, Test};

/// A value forager measured, with its spread and a remark.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measured {
    /// The value (`None`: could not be measured, e.g. never reached).
    pub value: Option<f64>,
    /// Its spread (see the claim's unit).
    pub spread: Option<f64>,
    /// What happened, when worth saying.
    pub note: Option<String>,
}

impl Measured {
    fn stat(s: Stat) -> Self {
        Measured { value: Some(s.mean), spread: Some(s.sd), note: None }
    }
    fn pair((v, se): (f64, f64)) -> Self {
        Measured { value: Some(v), spread: Some(se), note: None }
    }
    fn plain(v: f64) -> Self {
        Measured { value: Some(v), spread: None, note: None }
    }
    fn note(mut self, n: impl Into<String>) -> Self {
        self.note = Some(n.into());
        self
    }
}

/// Results of the macroscopic part that claims read. Every field is
/// optional: what was not computed is "not measured".
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MacroFindings {
    /// Eq. (13): the largest rise of V (Eq. 8) between consecutive samples
    /// of the macro trajectory from the fitted 2-task K, towards its own
    /// equilibrium, relative to V(0).
    pub m2_fitted_v_rise: Option<f64>,
    /// Eq. (13): (cases where V rose, cases) over random 2-task rate matrices.
    pub m2_survey: Option<(usize, usize)>,
    /// Eq. (10)/(14): (cases where V rose, cases) over random strongly
    /// connected rate matrices with M = 3..6 tasks, towards their own
    /// equilibrium.
    pub m3_survey: Option<(usize, usize)>,
    /// The same cases: (cases where a single term of Eq. 10 was positive, cases).
    pub m3_eq10_terms: Option<(usize, usize)>,
    /// (cases where V rose, cases) over random reversible rate matrices
    /// (Eq. 7 holds) with M = 3..6, towards their own equilibrium.
    pub m3_reversible_survey: Option<(usize, usize)>,
    /// Sec. III on the micro swarm: the largest rise of the smoothed V of
    /// the baseline's mean fractions (towards the fitted equilibrium) over
    /// the monitor's noise tolerance.
    pub micro_v_rise: Option<f64>,
    /// Eq. (14) as printed: (cases where it was not < 0, cases) over random
    /// K, x and x_bar with M = 3..6.
    pub eq14_printed_not_negative: Option<(usize, usize)>,
    /// Eq. (14) read as task i against the rest: (cases where every term
    /// was <= 0 yet dV/dt > 0, cases), same draws.
    pub eq14_two_group_misses: Option<(usize, usize)>,
    /// Sec. III along the rates the swarm showed: the largest rise of V
    /// along dx/dt = K(t) x, K(t) the baseline's Eq. (5) rates over a
    /// moving window, towards the fitted equilibrium, relative to V(0).
    pub kt_v_rise: Option<f64>,
    /// Eq. (5): late / early window estimate of k_hs (harvesting -> storing)
    /// in the baseline run, with its standard error.
    pub eq5_rate_ratio: Option<(f64, f64)>,
    /// Why a field is missing (e.g. "calibration failed: ...").
    pub notes: Vec<String>,
}

/// Where a claim's value comes from.
#[derive(Clone, Copy)]
enum Source {
    /// From micro runs, all of which must be present.
    Runs(&'static [&'static str], fn(&Runs) -> Measured),
    /// From the macro findings.
    Macro(fn(&MacroFindings) -> Option<Measured>),
}

/// One claim's fixed definition.
struct Spec {
    id: &'static str,
    claim: &'static str,
    source: &'static str,
    paper: &'static str,
    unit: &'static str,
    test: Test,
    how: Source,
    /// The reading chosen, when the paper's words allow more than one.
    reading: Option<&'static str>,
}

const STEADY: &str = "mean ± sd across repeats of each repeat's average over steps [T/2, T]";
const RATIO: &str = "ratio of steady means ± standard error";
const MEAN_CURVE: &str = "steps, on the mean curve across repeats (50-step trailing mean)";

fn r<'a>(runs: &'a Runs, name: &str) -> &'a RunData {
    &runs[name]
}

fn fraction(run: &RunData) -> Stat {
    steady(run, storing_fraction)
}

fn ratio_of(runs: &Runs, a: &str, b: &str, col: stats::Column) -> Measured {
    Measured::pair(ratio(steady(r(runs, a), col), steady(r(runs, b), col)))
}

fn total_ratio(runs: &Runs, a: &str, b: &str, col: stats::Column) -> Measured {
    Measured::pair(ratio(last(r(runs, a), col), last(r(runs, b), col)))
}

/// Steady value of `col` on the mean curve (for time-course claims).
fn curve_steady(run: &RunData, curve: &[f64]) -> f64 {
    let (from, to) = steady_window(run.steps());
    stats::window_mean(curve, from, to)
}

/// First step the moving mean of `col` reaches 90 % of its steady value.
fn t90(run: &RunData, col: stats::Column) -> Option<usize> {
    let c = mean_curve(run, col);
    first_reaching(&c, 0.9 * curve_steady(run, &c))
}

/// First step from which the moving mean of `col` stays within 10 % of its
/// steady value.
fn settle(run: &RunData, col: stats::Column) -> Option<usize> {
    let c = mean_curve(run, col);
    settling_step(&c, curve_steady(run, &c), 0.1)
}

fn step_difference(a: Option<usize>, b: Option<usize>, what: &str) -> Measured {
    match (a, b) {
        (Some(a), Some(b)) => Measured::plain(a as f64 - b as f64).note(format!("{what}: {a} vs {b} steps")),
        _ => Measured::default().note(format!("{what}: not reached in the run ({a:?} vs {b:?})")),
    }
}

fn curve_overshoot(run: &RunData, col: stats::Column) -> f64 {
    let c = mean_curve(run, col);
    overshoot(&c, curve_steady(run, &c))
}

/// Fig. 4(a): changes per step over steps 0-200 against the steady window.
fn steep_then_gentle(run: &RunData) -> Measured {
    let c = mean_curve(run, task_changes);
    let (from, to) = steady_window(run.steps());
    let early = slope(&c, 0, 200);
    let late = slope(&c, from, to);
    Measured::plain(early / late).note(format!("{early:.3} vs {late:.3} changes per step"))
}

/// Fig. 4(b): delivery rate in the second half of [200, T] over the first.
fn linear_deliveries(run: &RunData) -> Measured {
    let c = mean_curve(run, nest_deliveries);
    let end = run.steps() as usize;
    let mid = (200 + end) / 2;
    let (a, b) = (slope(&c, 200, mid), slope(&c, mid, end));
    Measured::plain(b / a).note(format!("{a:.3} then {b:.3} deliveries per step"))
}

/// Fig. 10: steps after the kidnapping until the mean storing fraction is
/// back within 2 sd of its level before the event.
fn recovery(run: &RunData) -> Measured {
    let Some(ev) = run.kidnap_step().map(|e| e as usize) else {
        return Measured::default().note("the run has no kidnapping of storers");
    };
    let mean = mean_curve(run, storing_fraction);
    let sd = sd_curve(run, storing_fraction);
    let (from, to) = (ev / 2, ev.saturating_sub(1));
    let level = stats::window_mean(&mean, from, to);
    let band = 2.0 * stats::window_mean(&sd, from, to);
    let back = (ev..mean.len()).find(|&t| (mean[t] - level).abs() <= band);
    match back {
        Some(t) => Measured::plain((t - ev) as f64)
            .note(format!("x_s before: {level:.3}, band ± {band:.3}; back at step {t}")),
        None => Measured::plain((mean.len() - ev) as f64)
            .note(format!("x_s never back within {level:.3} ± {band:.3}; the value is a lower bound")),
    }
}

fn survey(s: Option<(usize, usize)>, what: &str) -> Option<Measured> {
    s.map(|(k, n)| Measured::plain(k as f64).note(format!("{what} in {k} of {n} cases")))
}

fn specs() -> Vec<Spec> {
    use Source::{Macro, Runs as R};
    vec![
        // Section V.A, Fig. 3
        Spec {
            id: "fig3a-storing-about-20",
            claim: "Baseline (50 robots, 50 objects): about 20 robots do the storing task",
            source: "Fig. 3(a), Sec. V.A",
            paper: "about 20",
            unit: STEADY,
            test: Test::Relative { expected: 20.0, tol: 0.25 },
            how: R(&["baseline"], |x| Measured::stat(steady(r(x, "baseline"), n_storing))),
            reading: None,
        },
        Spec {
            id: "fig3b-cache-about-20",
            claim: "Baseline: about 20 objects remain in the transfer (cache) area",
            source: "Fig. 3(b), Sec. V.A",
            paper: "approximately 20",
            unit: STEADY,
            test: Test::Relative { expected: 20.0, tol: 0.25 },
            how: R(&["baseline"], |x| Measured::stat(steady(r(x, "baseline"), cache_objects))),
            reading: None,
        },
        Spec {
            id: "eq20-storing-appendix-a",
            claim: "Baseline n_s is near Appendix A's n_s = r_s / (r_s + r_h) N = 3/8 x 50",
            source: "Eq. (20), (24); Sec. V.A",
            paper: "18.8",
            unit: STEADY,
            test: Test::Relative { expected: 18.75, tol: 0.25 },
            how: R(&["baseline"], |x| Measured::stat(steady(r(x, "baseline"), n_storing))),
            reading: None,
        },
        Spec {
            id: "fig3-early-overshoot",
            claim: "There is some overshoot of n_s early in the run (tipping effect)",
            source: "Sec. V.A",
            paper: "some overshoot",
            unit: "(peak of the 50-step mean of the mean n_s curve - steady) / steady",
            test: Test::AtLeast { bound: 0.05 },
            how: R(&["baseline"], |x| Measured::plain(curve_overshoot(r(x, "baseline"), n_storing))),
            reading: Some("read as an overshoot of n_s; 'some' = at least 5 % above the steady value"),
        },
        Spec {
            id: "fig3-double-both-storing-doubles",
            claim: "Doubling robots and objects doubles n_s",
            source: "Fig. 3(a), Sec. V.A",
            paper: "doubled",
            unit: RATIO,
            test: Test::Relative { expected: 2.0, tol: 0.25 },
            how: R(&["double-both", "baseline"], |x| ratio_of(x, "double-both", "baseline", n_storing)),
            reading: None,
        },
        Spec {
            id: "fig3-double-both-cache-doubles",
            claim: "Doubling robots and objects doubles the objects in the transfer area",
            source: "Fig. 3(b), Sec. V.A",
            paper: "doubled",
            unit: RATIO,
            test: Test::Relative { expected: 2.0, tol: 0.25 },
            how: R(&["double-both", "baseline"], |x| ratio_of(x, "double-both", "baseline", cache_objects)),
            reading: None,
        },
        Spec {
            id: "fig3-double-both-same-fractions",
            claim: "Doubling robots and objects keeps similar proportions of harvesters and storers",
            source: "Fig. 3(c)-(d), Sec. V.A",
            paper: "similar proportions",
            unit: "x_s(100/100) - x_s(50/50), steady means ± standard error",
            test: Test::Absolute { expected: 0.0, tol: 0.05 },
            how: R(&["double-both", "baseline"], |x| {
                Measured::pair(difference(fraction(r(x, "double-both")), fraction(r(x, "baseline"))))
            }),
            reading: None,
        },
        Spec {
            id: "fig3-double-robots-cache-20",
            claim: "Doubling only the robots keeps the objects in the transfer area at about 20",
            source: "Fig. 3(b), Sec. V.A",
            paper: "remain at 20",
            unit: STEADY,
            test: Test::Relative { expected: 20.0, tol: 0.25 },
            how: R(&["double-robots"], |x| Measured::stat(steady(r(x, "double-robots"), cache_objects))),
            reading: None,
        },
        Spec {
            id: "fig3-double-robots-lower-fraction",
            claim: "Doubling only the robots lowers the storing fraction",
            source: "Fig. 3(c)-(d), Sec. V.A",
            paper: "fewer robots compared to the total",
            unit: "x_s(100 robots, 50 objects) / x_s(50/50), steady means ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["double-robots", "baseline"], |x| {
                Measured::pair(ratio(fraction(r(x, "double-robots")), fraction(r(x, "baseline"))))
            }),
            reading: None,
        },
        // Fig. 4
        Spec {
            id: "fig4a-changes-steep-then-gentle",
            claim: "Task changes rise steeply in the first 200 steps, then gently",
            source: "Fig. 4(a), Sec. V.A",
            paper: "steep increase, then a gentle slope",
            unit: "changes per step over steps 0-200 / over [T/2, T], mean curve",
            test: Test::AtLeast { bound: 3.0 },
            how: R(&["baseline"], |x| steep_then_gentle(r(x, "baseline"))),
            reading: Some("'steep then gentle' = the early rate at least 3x the steady-window rate"),
        },
        Spec {
            id: "fig4a-double-robots-changes-do-not-increase",
            claim: "With more robots than objects the number of task changes does not increase",
            source: "Fig. 4(a), Sec. V.A",
            paper: "does not increase",
            unit: "total task changes, 100 robots / 50 objects over 50/50, ± standard error",
            test: Test::AtMost { bound: 1.0 },
            how: R(&["double-robots", "baseline"], |x| total_ratio(x, "double-robots", "baseline", task_changes)),
            reading: Some("read as: no more task changes in total than the 50/50 run"),
        },
        Spec {
            id: "fig4b-deliveries-linear",
            claim: "Nest deliveries grow about linearly",
            source: "Fig. 4(b), Sec. V.A",
            paper: "increases linearly without fluctuation",
            unit: "delivery rate, second half of steps [200, T] / first half, mean curve",
            test: Test::Relative { expected: 1.0, tol: 0.15 },
            how: R(&["baseline"], |x| linear_deliveries(r(x, "baseline"))),
            reading: Some("'linear' = the two halves' rates within 15 % of each other (after the 200-step start-up)"),
        },
        Spec {
            id: "fig4b-double-both-more-deliveries",
            claim: "More robots and objects store more objects in the nest",
            source: "Fig. 4(b), Sec. V.A",
            paper: "improved performance",
            unit: "total deliveries, 100/100 over 50/50, ± standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["double-both", "baseline"], |x| total_ratio(x, "double-both", "baseline", nest_deliveries)),
            reading: None,
        },
        // Fig. 5
        Spec {
            id: "fig5a-no-threshold-cache-faster",
            claim: "Without thresholds the transfer area reaches its level faster",
            source: "Fig. 5(a), Sec. V.A",
            paper: "reaches the desired level faster",
            unit: "first step at 90 % of the steady cache count, no-threshold minus threshold; MEAN_CURVE",
            test: Test::AtMost { bound: -1.0 },
            how: R(&["no-threshold", "baseline"], |x| {
                step_difference(t90(r(x, "no-threshold"), cache_objects), t90(r(x, "baseline"), cache_objects), "t90")
            }),
            reading: None,
        },
        Spec {
            id: "fig5b-no-threshold-fewer-storers",
            claim: "Without thresholds fewer robots are assigned to storing",
            source: "Fig. 5(b), Sec. V.A",
            paper: "fewer robots",
            unit: RATIO,
            test: Test::AtMost { bound: 0.95 },
            how: R(&["no-threshold", "baseline"], |x| ratio_of(x, "no-threshold", "baseline", n_storing)),
            reading: None,
        },
        Spec {
            id: "fig5b-no-threshold-noisier",
            claim: "Without thresholds n_s varies more",
            source: "Fig. 5(b), Sec. V.A",
            paper: "larger variations",
            unit: "sd in time of n_s over [T/2, T] (mean over repeats), no-threshold / threshold, ± standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["no-threshold", "baseline"], |x| {
                Measured::pair(ratio(
                    steady_fluctuation(r(x, "no-threshold"), n_storing),
                    steady_fluctuation(r(x, "baseline"), n_storing),
                ))
            }),
            reading: Some("'variations' read as fluctuation in time within a run"),
        },
        Spec {
            id: "fig5c-no-threshold-many-more-changes",
            claim: "Without thresholds many more task changes are needed",
            source: "Fig. 5(c), Sec. V.A",
            paper: "many more task changes",
            unit: "total task changes, no-threshold / threshold, ± standard error",
            test: Test::AtLeast { bound: 2.0 },
            how: R(&["no-threshold", "baseline"], |x| total_ratio(x, "no-threshold", "baseline", task_changes)),
            reading: None,
        },
        // Fig. 6
        Spec {
            id: "fig6a-known-target-settles-faster",
            claim: "With the known target (Eq. 19) the stable state is reached quickly",
            source: "Fig. 6(a), Sec. V.A",
            paper: "reached quickly",
            unit: "settling step of n_s (stays within 10 % of steady), known-target minus threshold; MEAN_CURVE",
            test: Test::AtMost { bound: -1.0 },
            how: R(&["known-target", "baseline"], |x| {
                step_difference(settle(r(x, "known-target"), n_storing), settle(r(x, "baseline"), n_storing), "settling")
            }),
            reading: Some("'quickly' compared with the threshold run under the same conditions"),
        },
        Spec {
            id: "fig6b-known-target-fewer-changes",
            claim: "With the known target fewer task changes are needed",
            source: "Fig. 6(b), Sec. V.A",
            paper: "fewer task changes",
            unit: "total task changes, known-target / threshold, ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["known-target", "baseline"], |x| total_ratio(x, "known-target", "baseline", task_changes)),
            reading: None,
        },
        Spec {
            id: "fig6a-known-target-same-storers",
            claim: "With the known target n_s is the same as in Fig. 3(a)",
            source: "Fig. 6(a), Sec. V.A",
            paper: "the same as Fig. 3(a)",
            unit: RATIO,
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["known-target", "baseline"], |x| ratio_of(x, "known-target", "baseline", n_storing)),
            reading: None,
        },
        // Fig. 7
        Spec {
            id: "fig7b-arena-15-under-10",
            claim: "With a 15 m harvest radius a little less than 10 robots store",
            source: "Fig. 7(b), Sec. V.B",
            paper: "a little less than 10",
            unit: STEADY,
            test: Test::AtMost { bound: 10.0 },
            how: R(&["arena-15"], |x| Measured::stat(steady(r(x, "arena-15"), n_storing))),
            reading: None,
        },
        Spec {
            id: "eq20-arena-15-appendix-a",
            claim: "With a 15 m harvest radius n_s agrees with Eq. (20): 3/(3+15) x 50",
            source: "Eq. (20), Sec. V.B",
            paper: "8.3",
            unit: STEADY,
            test: Test::Relative { expected: 8.333_333_333_333_334, tol: 0.25 },
            how: R(&["arena-15"], |x| Measured::stat(steady(r(x, "arena-15"), n_storing))),
            reading: None,
        },
        Spec {
            id: "fig7-arena-15-half-storers",
            claim: "With a 15 m harvest radius half as many robots store as with 5 m",
            source: "Fig. 7(b), Sec. V.B",
            paper: "half as many",
            unit: RATIO,
            test: Test::Relative { expected: 0.5, tol: 0.25 },
            how: R(&["arena-15", "baseline"], |x| ratio_of(x, "arena-15", "baseline", n_storing)),
            reading: None,
        },
        // Fig. 8
        Spec {
            id: "fig8d-baseline-40-percent",
            claim: "With equal speeds the storing fraction converges to 40 %",
            source: "Fig. 8(d), Sec. V.C",
            paper: "40 %",
            unit: STEADY,
            test: Test::Absolute { expected: 0.40, tol: 0.05 },
            how: R(&["baseline"], |x| Measured::stat(fraction(r(x, "baseline")))),
            reading: None,
        },
        Spec {
            id: "fig8b-storing-slow-more-storers",
            claim: "Storers at half speed: more robots are assigned to storing",
            source: "Fig. 8(b), Sec. V.C",
            paper: "more robots",
            unit: RATIO,
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["storing-slow", "baseline"], |x| ratio_of(x, "storing-slow", "baseline", n_storing)),
            reading: None,
        },
        Spec {
            id: "fig8d-storing-fast-30-percent",
            claim: "Storers four times faster: the storing fraction falls to 30 %",
            source: "Fig. 8(d), Sec. V.C",
            paper: "30 %",
            unit: STEADY,
            test: Test::Absolute { expected: 0.30, tol: 0.05 },
            how: R(&["storing-fast"], |x| Measured::stat(fraction(r(x, "storing-fast")))),
            reading: None,
        },
        // Fig. 9
        Spec {
            id: "fig9-delay-overshoots",
            claim: "A 50-step pause after each task change causes overshoots",
            source: "Fig. 9, Sec. V.D",
            paper: "many overshoots",
            unit: "overshoot of n_s (as fig3-early-overshoot), delay-50 minus no delay",
            test: Test::AtLeast { bound: 0.05 },
            how: R(&["delay-50", "baseline"], |x| {
                let (d, b) = (curve_overshoot(r(x, "delay-50"), n_storing), curve_overshoot(r(x, "baseline"), n_storing));
                Measured::plain(d - b).note(format!("overshoot {d:.3} vs {b:.3}"))
            }),
            reading: Some("'overshoots' = the n_s peak at least 5 points (of the steady value) higher than without delay"),
        },
        Spec {
            id: "fig9-delay-settles-later",
            claim: "With the pause, time is needed for the robots to become stable",
            source: "Fig. 9, Sec. V.D",
            paper: "time is required to become stable",
            unit: "settling step of n_s, delay-50 minus no delay; MEAN_CURVE",
            test: Test::AtLeast { bound: 1.0 },
            how: R(&["delay-50", "baseline"], |x| {
                step_difference(settle(r(x, "delay-50"), n_storing), settle(r(x, "baseline"), n_storing), "settling")
            }),
            reading: None,
        },
        Spec {
            id: "fig9-delay-more-changes",
            claim: "With the pause, more task changes occur",
            source: "Fig. 9, Sec. V.D",
            paper: "higher numbers of task changes",
            unit: "total task changes, delay-50 / no delay, ± standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["delay-50", "baseline"], |x| total_ratio(x, "delay-50", "baseline", task_changes)),
            reading: None,
        },
        Spec {
            id: "fig9-delay-same-storers",
            claim: "With the pause the same number of robots store in the end",
            source: "Fig. 9(b), Sec. V.D",
            paper: "the same number",
            unit: RATIO,
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["delay-50", "baseline"], |x| ratio_of(x, "delay-50", "baseline", n_storing)),
            reading: None,
        },
        Spec {
            id: "fig9-delay-same-cache",
            claim: "With the pause the same number of objects remain in the transfer area",
            source: "Fig. 9(a), Sec. V.D",
            paper: "the same number",
            unit: RATIO,
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["delay-50", "baseline"], |x| ratio_of(x, "delay-50", "baseline", cache_objects)),
            reading: None,
        },
        // Fig. 10
        Spec {
            id: "fig10-kidnap-recovers",
            claim: "After every storer is kidnapped the proportion converges to a stable state within a short time",
            source: "Fig. 10, Sec. V.E",
            paper: "within a short time",
            unit: "steps after the event until the mean x_s is within 2 sd (across repeats) of its pre-event level",
            test: Test::AtMost { bound: 300.0 },
            how: R(&["kidnap-1000"], |x| recovery(r(x, "kidnap-1000"))),
            reading: Some("the storing fraction, not the count, is compared: the swarm is smaller after the event and Eq. (24) keeps the fraction; 'short' = at most 300 steps (15 % of the run)"),
        },
        // Section II-III, the macroscopic model
        Spec {
            id: "eq5-rates-decrease",
            claim: "The transition rate k_ij decreases as the system converges",
            source: "Eq. (5), Sec. II.B.2",
            paper: "will decrease",
            unit: "Eq. (5) estimate of k_hs over [T/2, T] / over steps 1-200, baseline, ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: Macro(|m| m.eq5_rate_ratio.map(Measured::pair)),
            reading: None,
        },
        Spec {
            id: "eq13-v-decreasing-m2-fitted",
            claim: "For M = 2, V (Eq. 8) never increases along dx/dt = K x (baseline's fitted K)",
            source: "Eq. (8), (13), Sec. III",
            paper: "dV/dt < 0",
            unit: "largest rise of V between samples / V(0)",
            test: Test::AtMost { bound: 1e-9 },
            how: Macro(|m| m.m2_fitted_v_rise.map(Measured::plain)),
            reading: Some("x̄ = the fitted K's own equilibrium (the only point Eq. 2 converges to)"),
        },
        Spec {
            id: "eq13-v-decreasing-m2-survey",
            claim: "For M = 2, V never increases for any rate matrix",
            source: "Eq. (13), Sec. III",
            paper: "always satisfies dV/dt < 0",
            unit: "random 2-task K, 200 cases, x̄ = K's equilibrium (cases where V rose)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.m2_survey, "V rose")),
            reading: None,
        },
        Spec {
            id: "eq10-m3-v-can-rise",
            claim: "For M >= 3, Eq. (10) might produce a positive value: V can rise",
            source: "Eq. (10), (14), Sec. III",
            paper: "might produce a positive value",
            unit: "random strongly connected K, M = 3..6, 100 cases each, x̄ = K's equilibrium (cases where V rose)",
            test: Test::AtLeast { bound: 1.0 },
            how: Macro(|m| survey(m.m3_survey, "V rose")),
            reading: Some("Eq. (10) read as its value, dV/dt; Eq. (7) (detailed balance) not imposed"),
        },
        Spec {
            id: "eq10-m3-terms-can-be-positive",
            claim: "For M >= 3, single terms of Eq. (10) can be positive",
            source: "Eq. (10), (11), Sec. III",
            paper: "might produce a positive value",
            unit: "the cases of eq10-m3-v-can-rise (cases where some term of Eq. 10 was positive)",
            test: Test::AtLeast { bound: 1.0 },
            how: Macro(|m| survey(m.m3_eq10_terms, "a term of Eq. (10) was positive")),
            reading: Some("Eq. (10) read term by term, as Eq. (11) asks each term to be negative"),
        },
        Spec {
            id: "eq7-m3-reversible-v-decreasing",
            claim: "For M >= 3 with the balancing condition Eq. (7), V never increases",
            source: "Eq. (7), (11), Sec. III",
            paper: "dV/dt < 0",
            unit: "random reversible K, M = 3..6, 100 cases each (cases where V rose)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.m3_reversible_survey, "V rose")),
            reading: None,
        },
        Spec {
            id: "eq14-printed-negative",
            claim: "For M >= 3, with task i regulated against the other robots, Eq. (14) is negative",
            source: "Eq. (14), Sec. III",
            paper: "satisfies the convergence condition (< 0)",
            unit: "random strongly connected K, x and x̄ on the simplex, M = 3..6, 100 cases each (cases where Eq. 14 as printed was not < 0)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.eq14_printed_not_negative, "Eq. (14) as printed was not negative")),
            reading: Some("Eq. (14) as printed: under Eq. (12), 1 - Σ_{k≠i} x_k = x_i and 1 - Σ_{k≠i} x̄_k = x̄_i, so its bracket is 0 (macro_model::lyapunov::eq14_terms)"),
        },
        Spec {
            id: "eq14-two-group-implies-decrease",
            claim: "Regulating each task against the rest (Eq. 14 as Eq. 13 per task) makes V decrease",
            source: "Eq. (13), (14), Sec. III",
            paper: "converges asymptotically",
            unit: "the draws of eq14-printed-negative (cases where every two-group term was <= 0 yet dV/dt > 0)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.eq14_two_group_misses, "every two-group term was <= 0 while V rose")),
            reading: Some("the text's reduction, ((1 - x_i)/(1 - x̄_i) - x_i/x̄_i) k_ij (x_i - x̄_i) per edge (macro_model::lyapunov::eq14_two_group_terms); x̄ random, not K's equilibrium"),
        },
        Spec {
            id: "sec3-macro-kt-v-non-increasing",
            claim: "Along dx/dt = K(t) x with the rates the swarm showed, V does not rise",
            source: "Eq. (2), (5), (8), (11), Sec. III",
            paper: "dV/dt < 0",
            unit: "largest rise of V / V(0) along Eq. (2) with K(t) = Eq. (5) over ±25 steps (baseline, Euler steps), x̄ = fitted equilibrium",
            test: Test::AtMost { bound: 1e-9 },
            how: Macro(|m| m.kt_v_rise.map(Measured::plain)),
            reading: Some("as forager macro --rates-timeseries --rate-column window on the baseline's calibration"),
        },
        Spec {
            id: "sec3-micro-v-non-increasing",
            claim: "The swarm converges to the target distribution: V of the micro mean does not rise",
            source: "Sec. III (Eq. 8, 11), Sec. V",
            paper: "converge almost certainly",
            unit: "largest rise of the 50-step mean of V(micro mean x), baseline, x̄ = fitted equilibrium, over the monitor's noise tolerance",
            test: Test::AtMost { bound: 1.0 },
            how: Macro(|m| m.micro_v_rise.map(Measured::plain)),
            reading: Some("x̄ = the equilibrium of the K fitted to the run; tolerance = 6 robust sd of V's noise / sqrt(50) (macro_model::lyapunov::auto_tolerance)"),
        },
    ]
}

/// The claims table from the runs at hand and the macro findings.
pub fn table(runs: &Runs, macro_findings: &MacroFindings) -> ClaimsTable {
    let claims = specs()
        .into_iter()
        .map(|s| {
            let (m, missing) = match s.how {
                Source::Runs(needs, f) => {
                    let missing: Vec<&str> =
                        needs.iter().copied().filter(|n| !runs.contains_key(*n)).collect();
                    if missing.is_empty() {
                        (f(runs), None)
                    } else {
                        (Measured::default(), Some(format!("needs runs {}", missing.join(", "))))
                    }
                }
                Source::Macro(f) => match f(macro_findings) {
                    Some(m) => (m, None),
                    None => {
                        let why = if macro_findings.notes.is_empty() {
                            "the macro part was not run".to_string()
                        } else {
                            macro_findings.notes.join("; ")
                        };
                        (Measured::default(), Some(why))
                    }
                },
            };
            let unit = s.unit.replace("MEAN_CURVE", MEAN_CURVE);
            let mut c = Claim::judged(s.id, s.claim, s.source, s.paper, unit, s.test, m.value, m.spread);
            let notes: Vec<String> =
                [s.reading.map(|x| format!("reading: {x}")), m.note, missing].into_iter().flatten().collect();
            if !notes.is_empty() {
                c = c.note(notes.join("; "));
            }
            c
        })
        .collect();
    ClaimsTable { claims }
}

/// The claim ids, in table order.
#[cfg(test)]
pub fn ids() -> Vec<&'static str> {
    specs().iter().map(|s| s.id).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use reports::claims::Verdict;
    use reports::trace::RepeatTrace;

    /// A run with repeats given as (n_h, n_s, cache) constant after a
    /// linear ramp over the first `ramp` steps from all-harvesting.
    fn synthetic(
        name: &str,
        steps: usize,
        repeats: &[(f64, f64, f64)],
        ramp: usize,
        changes_per_step: f64,
    ) -> RunData {
        let mut scenario = agent_sim::presets::get(name).map(|p| p.scenario).unwrap_or_default();
        scenario.run.steps = steps as u64;
        let reps = repeats
            .iter()
            .map(|&(h, s, c)| {
                let n = h + s;
                let f = |t: usize| (t.min(ramp) as f64) / ramp as f64;
                RepeatTrace {
                    n_storing: (0..=steps).map(|t| s * f(t)).collect(),
                    n_harvesting: (0..=steps).map(|t| n - s * f(t)).collect(),
                    cache_objects: (0..=steps).map(|t| c * f(t)).collect(),
                    task_changes: (0..=steps).map(|t| changes_per_step * t as f64).collect(),
                    nest_deliveries: (0..=steps).map(|t| t as f64).collect(),
                }
            })
            .collect();
        RunData {
            name: name.into(),
            scenario_toml: scenario.to_toml_string(),
            scenario,
            t: (0..=steps).map(|t| t as f64).collect(),
            repeats: reps,
            transitions: vec![],
        }
    }

    fn claim<'a>(t: &'a ClaimsTable, id: &str) -> &'a reports::claims::Claim {
        t.claims.iter().find(|c| c.id == id).unwrap()
    }

    #[test]
    fn ids_are_unique_and_every_row_has_a_verdict() {
        let ids = ids();
        let mut sorted = ids.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), ids.len());
        let t = table(&Runs::new(), &MacroFindings::default());
        assert_eq!(t.claims.len(), ids.len());
        assert!(t.claims.iter().all(|c| c.verdict == Verdict::NotMeasured));
        assert!(claim(&t, "fig5b-no-threshold-fewer-storers")
            .note
            .as_ref()
            .unwrap()
            .contains("needs runs no-threshold, baseline"));
    }

    #[test]
    fn steady_claims_by_hand() {
        // Two repeats at 19 and 21 storers, 30 and 10 cache objects.
        let mut runs = Runs::new();
        runs.insert(
            "baseline".into(),
            synthetic("baseline", 400, &[(31.0, 19.0, 30.0), (29.0, 21.0, 10.0)], 100, 0.1),
        );
        runs.insert(
            "double-both".into(),
            synthetic("double-both", 400, &[(60.0, 40.0, 40.0), (60.0, 40.0, 40.0)], 100, 0.0),
        );
        let t = table(&runs, &MacroFindings::default());
        let c = claim(&t, "fig3a-storing-about-20");
        assert_eq!(c.measured, Some(20.0));
        assert!((c.spread.unwrap() - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(c.verdict, Verdict::Holds);
        // cache: mean 20, within 25 %
        assert_eq!(claim(&t, "fig3b-cache-about-20").measured, Some(20.0));
        // 40 / 20 = 2 exactly
        let d = claim(&t, "fig3-double-both-storing-doubles");
        assert!((d.measured.unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(d.verdict, Verdict::Holds);
        // x_s: 0.4 vs 0.4 -> difference 0
        assert!(claim(&t, "fig3-double-both-same-fractions").measured.unwrap().abs() < 1e-12);
        // 40 % by hand
        assert!((claim(&t, "fig8d-baseline-40-percent").measured.unwrap() - 0.4).abs() < 1e-12);
        // ramp over 100 steps, no overshoot: does not hold
        let o = claim(&t, "fig3-early-overshoot");
        assert!(o.measured.unwrap().abs() < 1e-12);
        assert_eq!(o.verdict, Verdict::DoesNotHold);
        // deliveries exactly linear -> ratio 1
        assert!((claim(&t, "fig4b-deliveries-linear").measured.unwrap() - 1.0).abs() < 1e-12);
        // constant change rate: early / late = 1 < 3, does not hold
        let s = claim(&t, "fig4a-changes-steep-then-gentle");
        assert_eq!(s.verdict, Verdict::DoesNotHold);
        // macro rows say why they are empty
        assert!(claim(&t, "eq10-m3-v-can-rise").note.as_ref().unwrap().contains("macro part was not run"));
    }

    #[test]
    fn faster_ramp_reaches_the_level_earlier() {
        let mut runs = Runs::new();
        runs.insert("baseline".into(), synthetic("baseline", 600, &[(30.0, 20.0, 20.0)], 200, 0.1));
        runs.insert("no-threshold".into(), synthetic("no-threshold", 600, &[(35.0, 15.0, 20.0)], 100, 0.5));
        let t = table(&runs, &MacroFindings::default());
        // cache = 20 min(t, L) / L, steady 20, level 18. L = 200: the window
        // 156..=205 sums to 0.1 (156 + ... + 200) + 5 x 20 = 901 (18.02; at
        // 204: 17.93). L = 100: window 69..=118 sums to 0.2 (69 + ... + 100)
        // + 18 x 20 = 900.8 (18.016; at 117: 17.89).
        let c = claim(&t, "fig5a-no-threshold-cache-faster");
        assert_eq!(c.measured, Some(118.0 - 205.0));
        assert_eq!(c.verdict, Verdict::Holds);
        // 15 / 20 = 0.75 <= 0.95
        assert_eq!(claim(&t, "fig5b-no-threshold-fewer-storers").verdict, Verdict::Holds);
        // 5x the changes
        let m = claim(&t, "fig5c-no-threshold-many-more-changes");
        assert!((m.measured.unwrap() - 5.0).abs() < 1e-12);
        // constant runs have no fluctuation: 0 / 0 is not a measurement
        assert_eq!(claim(&t, "fig5b-no-threshold-noisier").verdict, Verdict::NotMeasured);
    }

    #[test]
    fn recovery_counts_steps_back_to_the_band() {
        // x_s = 0.4 before the event at 100 (two repeats, 0.38 and 0.42:
        // sd 0.0283, band 0.0566), 0 at the event, back to 0.4 linearly
        // over 50 steps: within the band from 0.4 - 0.0566 = 0.3434, i.e.
        // 0.4 k / 50 >= 0.3434 at k = 43 (42.9).
        let steps = 300;
        let mut run = synthetic("kidnap-1000", steps, &[(31.0, 19.0, 0.0), (29.0, 21.0, 0.0)], 1, 0.0);
        run.scenario.events[0].step = 100;
        for (rep, base) in run.repeats.iter_mut().zip([0.38, 0.42]) {
            for t in 0..=steps {
                let x = if t < 100 { base } else { base * ((t - 100).min(50) as f64 / 50.0) };
                rep.n_storing[t] = 50.0 * x;
                rep.n_harvesting[t] = 50.0 * (1.0 - x);
            }
        }
        let mut runs = Runs::new();
        runs.insert("kidnap-1000".into(), run);
        let t = table(&runs, &MacroFindings::default());
        let c = claim(&t, "fig10-kidnap-recovers");
        assert_eq!(c.measured, Some(43.0), "{c:?}");
        assert_eq!(c.verdict, Verdict::Holds);
    }

    #[test]
    fn macro_rows_read_the_findings() {
        let m = MacroFindings {
            m2_fitted_v_rise: Some(0.0),
            m2_survey: Some((0, 100)),
            m3_survey: Some((7, 100)),
            m3_eq10_terms: Some((3, 100)),
            m3_reversible_survey: Some((0, 100)),
            micro_v_rise: Some(0.5),
            eq14_printed_not_negative: Some((0, 100)),
            eq14_two_group_misses: Some((0, 100)),
            kt_v_rise: Some(0.0),
            eq5_rate_ratio: Some((0.5, 0.1)),
            notes: vec![],
        };
        let t = table(&Runs::new(), &m);
        for id in [
            "eq5-rates-decrease",
            "eq13-v-decreasing-m2-fitted",
            "eq13-v-decreasing-m2-survey",
            "eq10-m3-v-can-rise",
            "eq10-m3-terms-can-be-positive",
            "eq7-m3-reversible-v-decreasing",
            "eq14-printed-negative",
            "eq14-two-group-implies-decrease",
            "sec3-macro-kt-v-non-increasing",
            "sec3-micro-v-non-increasing",
        ] {
            assert_eq!(claim(&t, id).verdict, Verdict::Holds, "{id}");
        }
        let printed =
            MacroFindings { eq14_printed_not_negative: Some((100, 100)), kt_v_rise: Some(0.02), ..m.clone() };
        let t = table(&Runs::new(), &printed);
        for id in ["eq14-printed-negative", "sec3-macro-kt-v-non-increasing"] {
            assert_eq!(claim(&t, id).verdict, Verdict::DoesNotHold, "{id}");
        }
        let none_rose = MacroFindings { m3_survey: Some((0, 100)), ..m };
        assert_eq!(
            claim(&table(&Runs::new(), &none_rose), "eq10-m3-v-can-rise").verdict,
            Verdict::DoesNotHold
        );
    }
}
