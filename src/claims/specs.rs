//! The 42 claims of the table, each with its test fixed before any data is
//! read (the tolerance rules are in [`crate::claims`]), and the few readings
//! of a run they share.

use super::curves::{
    self, cache_objects, difference, first_reaching, last, mean_curve, n_storing, nest_deliveries, overshoot,
    ratio, sd_curve, settling_step, slope, steady, steady_fluctuation, storing_fraction, task_changes,
    window,
};
use super::{Measured, Source, Spec};
use crate::runs::{RunData, Runs};
use macro_model::stats::{window_mean, Stat};
use reports::claims::Test;

const STEADY: &str = "mean ± sd across repeats of each repeat's average over steps [T/2, T]";
const RATIO: &str = "ratio of steady means ± standard error";
pub(super) const MEAN_CURVE: &str = "steps, on the mean curve across repeats (50-step trailing mean)";

fn r<'a>(runs: &'a Runs, name: &str) -> &'a RunData {
    &runs[name]
}

fn fraction(run: &RunData) -> Stat {
    steady(run, storing_fraction)
}

fn ratio_of(runs: &Runs, a: &str, b: &str, col: curves::Column) -> Measured {
    Measured::pair(ratio(steady(r(runs, a), col), steady(r(runs, b), col)))
}

fn total_ratio(runs: &Runs, a: &str, b: &str, col: curves::Column) -> Measured {
    Measured::pair(ratio(last(r(runs, a), col), last(r(runs, b), col)))
}

/// Steady value of `col` on the mean curve (for time-course claims).
fn curve_steady(run: &RunData, curve: &[f64]) -> f64 {
    let (from, to) = window(run);
    window_mean(curve, from, to)
}

/// First step the moving mean of `col` reaches 90 % of its steady value.
fn t90(run: &RunData, col: curves::Column) -> Option<usize> {
    let c = mean_curve(run, col);
    first_reaching(&c, 0.9 * curve_steady(run, &c))
}

/// First step from which the moving mean of `col` stays within 10 % of its
/// steady value.
fn settle(run: &RunData, col: curves::Column) -> Option<usize> {
    let c = mean_curve(run, col);
    settling_step(&c, curve_steady(run, &c), 0.1)
}

fn step_difference(a: Option<usize>, b: Option<usize>, what: &str) -> Measured {
    match (a, b) {
        (Some(a), Some(b)) => Measured::plain(a as f64 - b as f64).note(format!("{what}: {a} vs {b} steps")),
        _ => Measured::default().note(format!("{what}: not reached in the run ({a:?} vs {b:?})")),
    }
}

fn curve_overshoot(run: &RunData, col: curves::Column) -> f64 {
    let c = mean_curve(run, col);
    overshoot(&c, curve_steady(run, &c))
}

/// Fig. 4(a): changes per step over steps 0-200 against the steady window.
fn steep_then_gentle(run: &RunData) -> Measured {
    let c = mean_curve(run, task_changes);
    let (from, to) = window(run);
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
    let level = window_mean(&mean, from, to);
    let band = 2.0 * window_mean(&sd, from, to);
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

/// Every claim of the table, in the order the paper makes them.
pub fn specs() -> Vec<Spec> {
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
