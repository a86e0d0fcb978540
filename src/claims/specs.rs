//! The claims of the table, each with its test fixed before any data is
//! read (the tolerance rules are in [`crate::claims`]), and the few readings
//! of a run they share.

use super::curves::{
    cache_objects, difference, excursion, first_reaching, last, mean_curve, moving_mean, n_harvesting,
    n_storing, nest_deliveries, overshoot, per_repeat, ratio, sd_curve, settling_step, slope, stays_within,
    steady, steady_fluctuation, steady_relative_fluctuation, steady_slope, storing_fraction, switch_rates,
    task_changes, window, Column, SwitchRates, MOVING_WINDOW,
};
use super::{Measured, Source, Spec};
use crate::records::run::RepeatRun;
use crate::runs::{RunData, Runs};
use macro_model::stats::{window_mean, Stat, SETTLING_TOLERANCE};
use reports::claims::{Evidence, Test};

const STEADY: &str = "mean ± sd across repeats of each repeat's average over steps [T/2, T]";
const RATIO: &str = "ratio of steady means ± standard error";
pub(super) const MEAN_CURVE: &str = "steps, on the mean curve across repeats (50-step trailing mean)";

/// The measured values several rows hinge on (`depends_on`).
const BASE_NS: &str = "baseline steady n_s";
const BASE_CACHE: &str = "baseline steady cache count";
const BASE_CHANGES: &str = "baseline total task changes";

/// Task indices of the two-task arena.
const H: usize = 0;
const S: usize = 1;

/// The runs of the proposed method (Eq. 4, 6) without an event: every
/// set-up the paper varies for it.
pub(super) const METHOD_RUNS: &[&str] =
    &["baseline", "double-both", "double-robots", "arena-15", "storing-slow", "storing-fast", "delay-50"];

fn r<'a>(runs: &'a Runs, name: &str) -> &'a RunData {
    &runs[name]
}

fn fraction(run: &RunData) -> Stat {
    steady(run, storing_fraction)
}

fn ratio_of(runs: &Runs, a: &str, b: &str, col: Column) -> Measured {
    Measured::pair(ratio(steady(r(runs, a), col), steady(r(runs, b), col)))
}

fn total_ratio(runs: &Runs, a: &str, b: &str, col: Column) -> Measured {
    Measured::pair(ratio(last(r(runs, a), col), last(r(runs, b), col)))
}

/// Each repeat's steady `a` over its steady `b`: two quantities of one run
/// are paired repeat by repeat, so the spread is their sd across repeats.
fn paired_ratio(run: &RunData, a: Column, b: Column) -> Stat {
    let (from, to) = window(run);
    per_repeat(run, |rep| window_mean(&a(rep), from, to) / window_mean(&b(rep), from, to))
}

/// Steady value of `col` on the mean curve (for time-course claims).
fn curve_steady(run: &RunData, curve: &[f64]) -> f64 {
    let (from, to) = window(run);
    window_mean(curve, from, to)
}

/// First step the moving mean of `col` reaches 90 % of its steady value.
fn t90(run: &RunData, col: Column) -> Option<usize> {
    let c = mean_curve(run, col);
    first_reaching(&c, 0.9 * curve_steady(run, &c))
}

/// First step from which the moving mean of `col` stays within 10 % of its
/// steady value.
fn settle(run: &RunData, col: Column) -> Option<usize> {
    let c = mean_curve(run, col);
    let steady = curve_steady(run, &c);
    settling_step(&c, steady, SETTLING_TOLERANCE * steady.abs())
}

/// [`settle`] as a fraction of the run; a curve that ends outside its band
/// counts as 1 (it settles at the last step at best).
fn settled_at(run: &RunData, col: Column) -> f64 {
    settle(run, col).map_or(1.0, |t| t as f64 / run.steps() as f64)
}

fn step_difference(a: Option<usize>, b: Option<usize>, what: &str) -> Measured {
    match (a, b) {
        (Some(a), Some(b)) => Measured::plain(a as f64 - b as f64).note(format!("{what}: {a} vs {b} steps")),
        _ => Measured::default().note(format!("{what}: not reached in the run ({a:?} vs {b:?})")),
    }
}

fn curve_overshoot(run: &RunData, col: Column) -> f64 {
    let c = mean_curve(run, col);
    overshoot(&c, curve_steady(run, &c))
}

/// Sec. V.A: the early peak of n_s against the steady window's own spread
/// ([`super::curves::Excursion::ratio`]).
fn early_overshoot(run: &RunData) -> Measured {
    let c = mean_curve(run, n_storing);
    let (from, to) = window(run);
    match excursion(&c, from, to) {
        Some(e) => Measured::plain(e.ratio()).note(format!(
            "early peak {:.3} at step {}, steady {:.3}, largest {MOVING_WINDOW}-step mean in [T/2, T] {:.3}",
            e.early_peak, e.early_at, e.steady, e.steady_max
        )),
        None => Measured::default().note("no 50-step mean before T/2: the run is too short"),
    }
}

/// Fig. 4(a): changes per step over steps 0-200 against those after it.
fn steep_then_gentle(run: &RunData) -> Measured {
    let c = mean_curve(run, task_changes);
    let end = run.steps() as usize;
    let early = slope(&c, 0, 200);
    let late = slope(&c, 200, end);
    Measured::plain(early / late).note(format!("{early:.3} then {late:.3} changes per step"))
}

/// Fig. 4(b): delivery rate in the second half of [200, T] over the first.
fn linear_deliveries(run: &RunData) -> Measured {
    let c = mean_curve(run, nest_deliveries);
    let end = run.steps() as usize;
    let mid = (200 + end) / 2;
    let (a, b) = (slope(&c, 200, mid), slope(&c, mid, end));
    Measured::plain(b / a).note(format!("{a:.3} then {b:.3} deliveries per step"))
}

/// Fig. 4(a) per robot: the total-changes ratio of `a` over `b` divided by
/// their ratio of robots.
fn per_robot_total_ratio(runs: &Runs, a: &str, b: &str, col: Column) -> Measured {
    let (ra, rb) = (r(runs, a), r(runs, b));
    let (v, se) = ratio(last(ra, col), last(rb, col));
    let k = ra.robots() / rb.robots();
    let (pa, pb) = (last(ra, col).mean / ra.robots(), last(rb, col).mean / rb.robots());
    Measured::pair((v / k, se / k)).note(format!("{pa:.2} vs {pb:.2} per robot"))
}

/// Fig. 4(a) in time: each repeat's cumulative `col` at T over its value at
/// T/2.
fn growth_over_steady_window(run: &RunData, col: Column) -> Measured {
    let (from, to) = window(run);
    Measured::stat(per_repeat(run, |rep| {
        let v = col(rep);
        v[to.min(v.len() - 1)] / v[from]
    }))
}

/// The storing fraction of a kidnapping run around its event: the levels
/// before it (steps [event/2, event - 1]) and after it (the last half of
/// the rest, [(event + T)/2, T]), each with a band of 2 sd across repeats
/// (the mean sd over the same window).
struct Kidnap {
    event: usize,
    mean: Vec<f64>,
    before: (f64, f64),
    after: (f64, f64),
}

fn kidnap(run: &RunData) -> Option<Kidnap> {
    let event = run.kidnap_step()? as usize;
    let mean = mean_curve(run, storing_fraction);
    let sd = sd_curve(run, storing_fraction);
    let level = |from: usize, to: usize| (window_mean(&mean, from, to), 2.0 * window_mean(&sd, from, to));
    let end = mean.len().saturating_sub(1);
    let (before, after) = (level(event / 2, event.saturating_sub(1)), level((event + end) / 2, end));
    Some(Kidnap { event, mean, before, after })
}

/// Fig. 10: steps after the kidnapping until the mean storing fraction
/// enters the band of `level` (its level before the event, or its own new
/// level) and stays inside to the end of the run.
fn stays_back(run: &RunData, new_level: bool) -> Measured {
    let Some(k) = kidnap(run) else {
        return Measured::default().note("the run has no kidnapping of storers");
    };
    let (level, band) = if new_level { k.after } else { k.before };
    let levels = format!("x_s before {:.3}, after {:.3}; band ± {band:.3}", k.before.0, k.after.0);
    match stays_within(&k.mean, k.event, level, band) {
        Some(t) => {
            Measured::plain((t - k.event) as f64).note(format!("{levels}; inside for good from step {t}"))
        }
        None => Measured::plain((k.mean.len() - k.event) as f64)
            .note(format!("{levels}; ends outside {level:.3} ± {band:.3}; the value is a lower bound")),
    }
}

/// Fig. 10: the mean cache count over the last half of the rest of the run
/// after the kidnapping, over the peak of its 50-step mean since the event.
fn demand_reduced(run: &RunData) -> Measured {
    let Some(event) = run.kidnap_step().map(|e| e as usize) else {
        return Measured::default().note("the run has no kidnapping of storers");
    };
    let c = mean_curve(run, cache_objects);
    let end = c.len().saturating_sub(1);
    let peak =
        moving_mean(&c, MOVING_WINDOW)[event.min(end)..].iter().flatten().copied().fold(f64::NAN, f64::max);
    let late = window_mean(&c, (event + end) / 2, end);
    Measured::plain(late / peak).note(format!("cache peak {peak:.2} after the event, then {late:.2}"))
}

/// Sec. V.A, Eq. (15) reading: each repeat's (n_s / d_s) / (n_h / d_h) from
/// its steady averages, with d_s = the cache count and d_h = the objects
/// outside the cache (Eq. 22's d_h = N - d_s).
fn demand_balance(run: &RunData) -> Stat {
    let (from, to) = window(run);
    let objects = run.scenario.swarm.objects as f64;
    per_repeat(run, |rep| {
        let m = |v: Vec<f64>| window_mean(&v, from, to);
        let (h, s, c) = (m(n_harvesting(rep)), m(n_storing(rep)), m(cache_objects(rep)));
        (s / c) / (h / (objects - c))
    })
}

/// Sec. VII: the steady storing fraction x_s over the storing demand's
/// fraction d_s / (d_s + d_h) = cache / objects, for each run of the
/// method; the value farthest from 1.
fn robots_as_demands(runs: &Runs) -> Measured {
    let c: Vec<(&str, f64)> = METHOD_RUNS
        .iter()
        .map(|&n| {
            let run = r(runs, n);
            let demand = steady(run, cache_objects).mean / run.scenario.swarm.objects as f64;
            (n, fraction(run).mean / demand)
        })
        .collect();
    let worst =
        c.iter().map(|p| p.1).fold(1.0_f64, |w, v| if (v - 1.0).abs() > (w - 1.0).abs() { v } else { w });
    let each: Vec<String> = c.iter().map(|(n, v)| format!("{n} {v:.3}")).collect();
    Measured::plain(worst).note(format!("x_s / (cache / objects): {}", each.join(", ")))
}

/// Sec. V.A, Fig. 3(c)-(d): the latest settling step of x_s among the three
/// runs of Fig. 3, as a fraction of the run.
fn fig3_fractions_settle(runs: &Runs) -> Measured {
    let names = ["baseline", "double-both", "double-robots"];
    let at: Vec<f64> = names.iter().map(|n| settled_at(r(runs, n), storing_fraction)).collect();
    let each: Vec<String> = names.iter().zip(&at).map(|(n, a)| format!("{n} {a:.3}")).collect();
    Measured::plain(at.iter().copied().fold(f64::NEG_INFINITY, f64::max))
        .note(format!("x_s settles at {} of the run", each.join(", ")))
}

/// The storing speed runs' cache count against equal speeds: the ratio
/// nearer 1, as |ratio - 1| with its standard error.
fn cache_changes_with_speed(runs: &Runs) -> Measured {
    let slow =
        ratio(steady(r(runs, "storing-slow"), cache_objects), steady(r(runs, "baseline"), cache_objects));
    let fast =
        ratio(steady(r(runs, "storing-fast"), cache_objects), steady(r(runs, "baseline"), cache_objects));
    let nearer = if (slow.0 - 1.0).abs() <= (fast.0 - 1.0).abs() { slow } else { fast };
    Measured::pair(((nearer.0 - 1.0).abs(), nearer.1))
        .note(format!("cache over equal speeds: storers x0.5 {:.3}, x4 {:.3}", slow.0, fast.0))
}

/// The steady window's states classed by the cache count against the
/// repeat's own mean over the window: above (`true`) or below (`false`).
fn cache_above_mean(rep: &RepeatRun, (from, to): (usize, usize)) -> Vec<Option<bool>> {
    let cache: Vec<f64> = rep.counts.iter().map(|c| f64::from(c.caches[0])).collect();
    let level = window_mean(&cache, from, to);
    let inside = |t: usize| (from..=to).contains(&t);
    cache.iter().enumerate().map(|(t, &c)| (inside(t) && c != level).then_some(c > level)).collect()
}

/// Every state classed by the sign of d - n = cache count - n_s (Eq. 6's
/// sign, global counts): `true` for d > n, `false` for d < n.
fn demand_exceeds_storers(rep: &RepeatRun) -> Vec<Option<bool>> {
    rep.counts.iter().map(|c| (c.caches[0] != c.n[S]).then_some(c.caches[0] > c.n[S])).collect()
}

fn negated(classes: Vec<Option<bool>>) -> Vec<Option<bool>> {
    classes.into_iter().map(|c| c.map(|b| !b)).collect()
}

/// rate(true) / rate(false) of [`SwitchRates`], with the two rates and
/// counts in the note.
fn rate_ratio(s: SwitchRates, what: &str, yes: &str, no: &str) -> Measured {
    let m = Measured::pair(s.ratio());
    m.note(format!(
        "{what} {:.5} per robot-step {yes}, {:.5} {no} ({} and {} changes)",
        s.rate(true),
        s.rate(false),
        s.changes[1],
        s.changes[0]
    ))
}

/// Sec. V.A: k_hs (or k_sh, `to_storing` false) with the cache above the
/// repeat's mean over the steady window against below it (or the reverse).
fn switching_by_demand(run: &RunData, to_storing: bool) -> Measured {
    let w = window(run);
    let states = (w.0, w.1);
    if to_storing {
        let s = switch_rates(run, H, S, states, |rep| cache_above_mean(rep, w));
        rate_ratio(s, "k_hs", "with the cache above its mean", "below")
    } else {
        let s = switch_rates(run, S, H, states, |rep| negated(cache_above_mean(rep, w)));
        rate_ratio(s, "k_sh", "with the cache below its mean", "above")
    }
}

/// Eq. (15)-(17): k_hs when d > n against d < n (or k_sh when d < n
/// against d > n), over the whole run.
fn rates_follow_demand(run: &RunData, to_storing: bool) -> Measured {
    let states = (0, run.steps() as usize);
    if to_storing {
        let s = switch_rates(run, H, S, states, demand_exceeds_storers);
        rate_ratio(s, "k_hs", "when cache > n_s", "when cache < n_s")
    } else {
        let s = switch_rates(run, S, H, states, |rep| negated(demand_exceeds_storers(rep)));
        rate_ratio(s, "k_sh", "when cache < n_s", "when cache > n_s")
    }
}

/// A run's thresholds are needed: a run without `thresholds.csv` is not
/// measured, and says so.
const NO_THRESHOLDS: &str = "the run has no thresholds.csv (forager simulate --record-thresholds K)";

fn thresholds_stat(stat: Option<Stat>) -> Measured {
    stat.map_or_else(|| Measured::default().note(NO_THRESHOLDS), Measured::stat)
}

/// Sec. V.A: the sd of theta across a repeat's robots at step 0, with the
/// spread at the last step beside it.
fn initial_threshold_spread(run: &RunData) -> Measured {
    use crate::specialisation::spread_at;
    match (spread_at(run, 0), spread_at(run, run.steps())) {
        (Some(start), Some(end)) => {
            Measured::plain(start).note(format!("sd across robots at the last step: {end:.3}"))
        }
        _ => Measured::default().note(NO_THRESHOLDS),
    }
}

/// Sec. V.A specialisation, with Pearson's r of final theta and changes.
fn low_threshold_fewer_changes(run: &RunData) -> Measured {
    use crate::specialisation::{high_over_low_theta_changes, theta_changes_correlation};
    let m = thresholds_stat(high_over_low_theta_changes(run));
    match theta_changes_correlation(run) {
        Some(r) => m.note(format!(
            "Pearson r of final theta and task changes per robot: {:.3} ± {:.3}",
            r.mean, r.sd
        )),
        None => m,
    }
}

/// Each repeat's activity `f` per robot-step over the whole run
/// ([`crate::records::run::window_rate`] over steps 1..=T).
fn activity_rate(run: &RunData, f: fn(&crate::records::run::Activity) -> u64) -> Option<Stat> {
    let tables = run.tables();
    if !tables.has_activity() {
        return None;
    }
    let steps = run.steps();
    let per: Vec<f64> =
        tables.repeats.iter().map(|r| crate::records::run::window_rate(&r.counts, 1, steps, f)).collect();
    Some(Stat::of(&per))
}

const NO_ACTIVITY: &str = "the run's runs.csv has no wandering_steps,avoidance_turns columns";

/// Fig. 4's runs: the largest over the smallest wandering rate.
fn wandering_constant(runs: &Runs) -> Measured {
    let names = ["baseline", "double-both", "double-robots"];
    let rates: Option<Vec<Stat>> =
        names.iter().map(|n| activity_rate(r(runs, n), |a| a.wandering_steps)).collect();
    let Some(rates) = rates else { return Measured::default().note(NO_ACTIVITY) };
    let means: Vec<f64> = rates.iter().map(|s| s.mean).collect();
    let max = means.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = means.iter().copied().fold(f64::INFINITY, f64::min);
    let listed: Vec<String> = names.iter().zip(&means).map(|(n, m)| format!("{n} {m:.4}")).collect();
    Measured::plain(max / min).note(format!("wandering steps per robot-step: {}", listed.join(", ")))
}

/// Sec. VII: no-partition's avoidance turns per robot-step over the
/// baseline's.
fn interference_ratio(runs: &Runs) -> Measured {
    let f = |n: &str| activity_rate(r(runs, n), |a| a.avoidance_turns);
    match (f("no-partition"), f("baseline")) {
        (Some(a), Some(b)) => Measured::pair(ratio(a, b)).note(format!(
            "avoidance turns per robot-step: no-partition {:.4}, baseline {:.4}",
            a.mean, b.mean
        )),
        _ => Measured::default().note(NO_ACTIVITY),
    }
}

/// Sec. V.E: the harvesters left at the kidnapping that switch to storing
/// within 100 steps against those that do not, by mean theta at the event.
fn low_thresholds_switch(run: &RunData) -> Measured {
    let Some(event) = run.kidnap_step() else {
        return Measured::default().note("the run has no kidnapping of storers");
    };
    match crate::specialisation::switchers_theta_ratio(run, event, 100) {
        Some((v, yes, no)) => {
            Measured::plain(v).note(format!("{yes} switchers, {no} stayers over the repeats"))
        }
        None => Measured::default().note(format!(
            "no thresholds recorded at step {event}, or no harvester switched or stayed ({NO_THRESHOLDS})"
        )),
    }
}

fn survey(s: Option<(usize, usize)>, what: &str) -> Option<Measured> {
    s.map(|(k, n)| Measured::plain(k as f64).note(format!("{what} in {k} of {n} cases")))
}

/// The reading of the rows a theorem settles (MODEL.md §3).
const THEOREM: &str = "holds for every K by a theorem: towards K's own equilibrium V (half the chi-square divergence) never rises along dx/dt = K x (macro_model::lyapunov::dissipation); shown for completeness, not a measurement";

/// Every claim of the table, in the order the paper makes them.
pub fn specs() -> Vec<Spec> {
    use Evidence::{Macro as MacroK, Swarm, Theorem};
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: Some(BASE_CACHE),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "fig3-storers-match-cache",
            claim: "Baseline: about as many robots store as there are objects in the transfer area",
            source: "Sec. V.A",
            paper: "\"almost the same number of storing robots as the number of food objects in the transfer area will be maintained\"",
            unit: "n_s / cache objects, each repeat's averages over [T/2, T], mean ± sd across repeats",
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["baseline"], |x| Measured::stat(paired_ratio(r(x, "baseline"), n_storing, cache_objects))),
            reading: Some("'almost the same' = the table's 'the same' rule, the ratio within 10 % of 1; the baseline, the run the sentence follows"),
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: Some(BASE_CACHE),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "fig3cd-fractions-settle",
            claim: "In all three runs of Fig. 3 the proportion of robots on each task converges to a stable state",
            source: "Fig. 3(c)-(d), Sec. V.A",
            paper: "\"the proportion of robots assigned to each task converges to a stable state\"",
            unit: "settling step of x_s (stays within 10 % of its steady value) / run length, the latest of baseline, double-both, double-robots; on the mean curve across repeats (50-step trailing mean)",
            test: Test::AtMost { bound: 0.5 },
            how: R(&["baseline", "double-both", "double-robots"], fig3_fractions_settle),
            reading: Some("'converges to a stable state' = settles (the table's rule) no later than T/2, so the steady window [T/2, T] is stable; x_s's band (10 % of ~0.3) is narrower than x_h's, so x_s decides"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig3-double-robots-cache-20",
            claim: "Doubling only the robots keeps the objects in the transfer area at about 20",
            source: "Fig. 3(b), Sec. V.A",
            paper: "remain at 20",
            unit: STEADY,
            test: Test::Relative { expected: 20.0, tol: 0.25 },
            how: R(&["double-robots"], |x| Measured::stat(steady(r(x, "double-robots"), cache_objects))),
            reading: Some("'remain at 20' read as 'about 20' (25 %); fig3-double-robots-cache-unchanged reads it as unchanged from the baseline"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig3-double-robots-cache-unchanged",
            claim: "Doubling only the robots leaves the objects in the transfer area where they were",
            source: "Fig. 3(b), Sec. V.A",
            paper: "\"the objects in the transfer area remain at 20\"",
            unit: "cache objects, 100 robots / 50 objects over 50/50; ratio of steady means ± standard error",
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["double-robots", "baseline"], |x| ratio_of(x, "double-robots", "baseline", cache_objects)),
            reading: Some("'remain' = unchanged from the 50/50 run: the table's 'the same' rule (ratio within 10 % of 1)"),
            evidence: Swarm,
            depends_on: Some(BASE_CACHE),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "sec5a-high-demand-more-switching-to-storing",
            claim: "Harvesters switch to storing more often when many objects wait in the transfer area",
            source: "Sec. V.A",
            paper: "\"when the group harvesting the resource confronts a higher task demand at the transfer area ... some harvesting robots have a higher probability of switching to the storing subtask\"",
            unit: "Eq. (5) k_hs (changes per harvester-step, from transitions.csv) with the cache above its repeat's mean over [T/2, T] / below it, baseline, pooled over repeats ± Poisson standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline"], |x| switching_by_demand(r(x, "baseline"), true)),
            reading: Some("the demand is the cache count (Sec. IV-B), global rather than each robot's view; the steady window, so the start-up's learning does not decide; 'higher' = the table's 'more' rule"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec5a-low-demand-more-switching-to-harvesting",
            claim: "Storers switch to harvesting more often when few objects wait in the transfer area",
            source: "Sec. V.A",
            paper: "\"When the storing group experiences a lower task demand, some robots storing objects will therefore be more likely to switch to the harvesting task\"",
            unit: "Eq. (5) k_sh (changes per storer-step) with the cache below its repeat's mean over [T/2, T] / above it, baseline, pooled over repeats ± Poisson standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline"], |x| switching_by_demand(r(x, "baseline"), false)),
            reading: Some("as sec5a-high-demand-more-switching-to-storing, the other direction"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec5a-cache-reaches-equilibrium",
            claim: "The number of objects in the transfer area reaches an equilibrium",
            source: "Fig. 3(b), Sec. V.A",
            paper: "\"The number of objects remaining in the transfer area will gradually reach the equilibrium state\"",
            unit: "settling step of the cache count (stays within 10 % of its steady value) / run length, baseline; on the mean curve across repeats (50-step trailing mean)",
            test: Test::AtMost { bound: 0.5 },
            how: R(&["baseline"], |x| Measured::plain(settled_at(r(x, "baseline"), cache_objects))),
            reading: Some("'reach the equilibrium state' = settles (the table's rule) no later than T/2; 'gradually' is not scored"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec5a-groups-equal-halves",
            claim: "The two groups become equal in size: half the robots store",
            source: "Fig. 3(c)-(d), Sec. V.A",
            paper: "\"the proportion of the two groups will become equal\"",
            unit: STEADY,
            test: Test::Absolute { expected: 0.5, tol: 0.05 },
            how: R(&["baseline"], |x| Measured::stat(fraction(r(x, "baseline")))),
            reading: Some("first of two readings: the proportions x_h and x_s become equal, 50 %, within 0.05 (the per-cent rule); sec5a-groups-equal-to-demand is the other"),
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "sec5a-groups-equal-to-demand",
            claim: "Each group's robots per object of its demand become equal (Eq. 15: n_s / d_s = n_h / d_h)",
            source: "Sec. V.A, Eq. (15), (21)",
            paper: "\"the proportion of the two groups will become equal\"",
            unit: "(n_s / d_s) / (n_h / d_h), d_s = cache objects, d_h = objects - d_s, each repeat's averages over [T/2, T], baseline, mean ± sd across repeats",
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["baseline"], |x| Measured::stat(demand_balance(r(x, "baseline")))),
            reading: Some("second reading: x_i / x̄_i equal for both groups with x̄ estimated by the demands (Eq. 15), i.e. n_s / d_s = n_h / d_h; d_h = objects outside the cache, as Eq. (22) takes d_h = N - d_s; 'equal' = the 'the same' rule"),
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "fig3-early-overshoot",
            claim: "There is some overshoot of n_s early in the run (tipping effect)",
            source: "Sec. V.A",
            paper: "\"There is some overshoot at an earlier time due to the tipping effect\"",
            unit: "(early peak - steady) / (largest 50-step mean in [T/2, T] - steady), 50-step trailing mean of the mean n_s curve, early = before T/2, baseline",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline"], |x| early_overshoot(r(x, "baseline"))),
            reading: Some("an overshoot is a peak beyond the steady state's own spread: the early peak rises above the steady value at least 5 % more (the 'more' rule) than the largest rise the steady window [T/2, T] itself shows, on the same smoothed curve"),
            evidence: Swarm,
            depends_on: None,
        },
        // Fig. 4
        Spec {
            id: "fig4a-changes-steep-then-gentle",
            claim: "Task changes rise steeply in the first 200 steps, then gently",
            source: "Fig. 4(a), Sec. V.A",
            paper: "\"during the first 200 simulation time steps, a steep increase is observed at the number of task changes, but after that time, the curve follows a gentle slope\"",
            unit: "changes per step over steps 0-200 / over steps 200-T, mean curve, baseline",
            test: Test::AtLeast { bound: 2.0 },
            how: R(&["baseline"], |x| steep_then_gentle(r(x, "baseline"))),
            reading: Some("'steep, then gentle' = the early rate at least twice the later one (the table's 'many more' rule); 'after that time' = steps 200 to T"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig4a-double-robots-changes-do-not-increase",
            claim: "With more robots than objects the number of task changes does not increase",
            source: "Fig. 4(a), Sec. V.A",
            paper: "does not increase",
            unit: "total task changes, 100 robots / 50 objects over 50/50, ± standard error",
            test: Test::AtMost { bound: 1.05 },
            how: R(&["double-robots", "baseline"], |x| total_ratio(x, "double-robots", "baseline", task_changes)),
            reading: Some("first of three readings: the swarm's total, as Fig. 4(a) plots it, is not more than the 50/50 run's; 'does not increase' = not 'more' by the table's rule (ratio below 1.05)"),
            evidence: Swarm,
            depends_on: Some(BASE_CHANGES),
        },
        Spec {
            id: "fig4a-double-robots-changes-per-robot-do-not-increase",
            claim: "With more robots than objects each robot does not change task more often",
            source: "Fig. 4(a), Sec. V.A",
            paper: "\"When there are more robots than objects (blue line), the number of task changes does not increase\"",
            unit: "total task changes per robot, 100 robots / 50 objects over 50/50, ± standard error",
            test: Test::AtMost { bound: 1.05 },
            how: R(&["double-robots", "baseline"], |x| {
                per_robot_total_ratio(x, "double-robots", "baseline", task_changes)
            }),
            reading: Some("second reading: per robot, so swarms of different size compare; not 'more' by the table's rule"),
            evidence: Swarm,
            depends_on: Some(BASE_CHANGES),
        },
        Spec {
            id: "fig4a-double-robots-changes-flat",
            claim: "With more robots than objects the task-change curve stays flat",
            source: "Fig. 4(a), Sec. V.A",
            paper: "\"When there are more robots than objects (blue line), the number of task changes does not increase\"",
            unit: "cumulative task changes at T / at T/2, 100 robots / 50 objects, mean ± sd across repeats",
            test: Test::AtMost { bound: 1.05 },
            how: R(&["double-robots"], |x| growth_over_steady_window(r(x, "double-robots"), task_changes)),
            reading: Some("third reading: the blue curve itself does not increase in time over the steady window; not 'more' by the table's rule"),
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            reading: Some("first of two readings: 'variations' = fluctuation in time within a run, in robots, as the figure shows it; fig5b-no-threshold-noisier-relative divides by the mean"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig5b-no-threshold-noisier-relative",
            claim: "Without thresholds n_s varies more relative to its mean",
            source: "Fig. 5(b), Sec. V.A",
            paper: "\"fewer robots with larger variations are assigned to the storing task\"",
            unit: "coefficient of variation in time of n_s over [T/2, T] (sd / mean, mean over repeats), no-threshold / threshold, ± standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["no-threshold", "baseline"], |x| {
                Measured::pair(ratio(
                    steady_relative_fluctuation(r(x, "no-threshold"), n_storing),
                    steady_relative_fluctuation(r(x, "baseline"), n_storing),
                ))
            }),
            reading: Some("second reading: the two runs have different means, so the sd in time is divided by each repeat's mean; 'larger' = the 'more' rule"),
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: Some(BASE_CHANGES),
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
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig6b-known-target-fewer-changes",
            claim: "With the known target fewer task changes are needed than with the threshold method",
            source: "Fig. 6(b), Sec. V.A",
            paper: "fewer task changes",
            unit: "total task changes, known-target / threshold, ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["known-target", "baseline"], |x| total_ratio(x, "known-target", "baseline", task_changes)),
            reading: Some("first of two readings: against the threshold method (Fig. 5's black line); fig6b-known-target-fewer-changes-than-no-threshold compares with Fig. 5's red line"),
            evidence: Swarm,
            depends_on: Some(BASE_CHANGES),
        },
        Spec {
            id: "fig6b-known-target-fewer-changes-than-no-threshold",
            claim: "With the known target fewer task changes are needed than without thresholds",
            source: "Fig. 6(b), Sec. V.A",
            paper: "\"fewer task changes are needed using this approach under the same simulation conditions with Fig. 5\"",
            unit: "total task changes, known-target / no-threshold, ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["known-target", "no-threshold"], |x| {
                total_ratio(x, "known-target", "no-threshold", task_changes)
            }),
            reading: Some("second reading: 'Fig. 5' as the method Fig. 5 compares with, Eq. (18) without thresholds"),
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "fig6a-known-target-storing-about-20",
            claim: "With the known target about 20 robots store",
            source: "Fig. 6(a), Sec. V.A",
            paper: "\"In Fig. 3(a) and Fig. 6(a), the number of robots performing storing tasks (n_s) is approximately 20\"",
            unit: STEADY,
            test: Test::Relative { expected: 20.0, tol: 0.25 },
            how: R(&["known-target"], |x| Measured::stat(steady(r(x, "known-target"), n_storing))),
            reading: None,
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "eq20-known-target-appendix-a",
            claim: "With the known target n_s is near Appendix A's 3/8 x 50",
            source: "Eq. (20), Fig. 6(a), Sec. V.A",
            paper: "\"which is similar to the theoretical expectation\" (18.8)",
            unit: STEADY,
            test: Test::Relative { expected: 18.75, tol: 0.25 },
            how: R(&["known-target"], |x| Measured::stat(steady(r(x, "known-target"), n_storing))),
            reading: None,
            evidence: Swarm,
            depends_on: None,
        },
        // Fig. 7
        Spec {
            id: "fig7b-arena-15-under-10",
            claim: "With a 15 m harvest radius a little less than 10 robots store",
            source: "Fig. 7(b), Sec. V.B",
            paper: "a little less than 10",
            unit: STEADY,
            test: Test::Between { lo: 7.5, hi: 10.0 },
            how: R(&["arena-15"], |x| Measured::stat(steady(r(x, "arena-15"), n_storing))),
            reading: Some("'a little less than 10' = the table's 'about 10' band (25 %) on its side below 10: 7.5 to 10"),
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig7-arena-15-lower-transfer-rate",
            claim: "With a 15 m harvest radius fewer objects are transferred per step",
            source: "Sec. V.B",
            paper: "\"the object-transfer rate is reduced\"",
            unit: "nest deliveries per step over [T/2, T] (each repeat), 15 m over 5 m, ratio of means ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["arena-15", "baseline"], |x| {
                Measured::pair(ratio(
                    steady_slope(r(x, "arena-15"), nest_deliveries),
                    steady_slope(r(x, "baseline"), nest_deliveries),
                ))
            }),
            reading: Some("in the steady state the cache count is flat, so the rate objects reach the transfer area equals the rate they reach the nest, which runs.csv records; 'reduced' = the 'fewer' rule"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig7-arena-15-more-harvesters",
            claim: "With a 15 m harvest radius more robots harvest",
            source: "Sec. V.B",
            paper: "\"more robots are assigned to the foraging task\"",
            unit: "n_h, 15 m over 5 m; RATIO",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["arena-15", "baseline"], |x| ratio_of(x, "arena-15", "baseline", n_harvesting)),
            reading: Some("'the foraging task' = the harvesting subtask (the sentence's robots 'gather food objects and transport them to the transfer area')"),
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "fig7a-arena-15-fewer-cache-objects",
            claim: "With a 15 m harvest radius fewer objects wait in the transfer area",
            source: "Fig. 7(a), Sec. V.B",
            paper: "\"the lower number of food objects present in the transfer area\"",
            unit: "cache objects, 15 m over 5 m; RATIO",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["arena-15", "baseline"], |x| ratio_of(x, "arena-15", "baseline", cache_objects)),
            reading: None,
            evidence: Swarm,
            depends_on: Some(BASE_CACHE),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
        },
        Spec {
            id: "fig8b-storing-fast-fewer-storers",
            claim: "Storers four times faster: fewer robots are assigned to storing",
            source: "Fig. 8(b), Sec. V.C",
            paper: "\"fewer robots are needed to transport objects to the nest\"",
            unit: RATIO,
            test: Test::AtMost { bound: 0.95 },
            how: R(&["storing-fast", "baseline"], |x| ratio_of(x, "storing-fast", "baseline", n_storing)),
            reading: None,
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig8a-cache-changes-with-speed",
            claim: "With storers at half or four times the speed, the objects in the transfer area change",
            source: "Fig. 8(a), Sec. V.C",
            paper: "\"In each case, the number of objects in the transfer area changes\"",
            unit: "|cache ratio - 1| for the storing-speed run nearer equal speeds (x0.5 or x4 over x1), ratio of steady means ± standard error",
            test: Test::AtLeast { bound: 0.05 },
            how: R(&["storing-slow", "storing-fast", "baseline"], cache_changes_with_speed),
            reading: Some("'changes' = the ratio at least 5 % beyond 1 either way (the 'more / fewer' rule without a direction), 'in each case' = in both runs, so the one nearer 1 decides"),
            evidence: Swarm,
            depends_on: Some(BASE_CACHE),
        },
        // Fig. 9
        Spec {
            id: "fig9-delay-fewer-deliveries",
            claim: "With a 50-step pause after each task change fewer objects are stored",
            source: "Fig. 9, Sec. V.D",
            paper: "\"the performances are overall worse\"",
            unit: "total deliveries, delay-50 / no delay, ± standard error",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["delay-50", "baseline"], |x| total_ratio(x, "delay-50", "baseline", nest_deliveries)),
            reading: Some("'performance' as Sec. V.A measures it, the objects stored in the nest (Fig. 4(b)); 'worse' = the 'fewer' rule; the overshoots, settling and task changes the paper lists next are rows of their own"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig9-delay-overshoots",
            claim: "A 50-step pause after each task change causes overshoots",
            source: "Fig. 9, Sec. V.D",
            paper: "many overshoots",
            unit: "(peak of the 50-step mean of the mean n_s curve - steady) / steady, delay-50 minus no delay",
            test: Test::AtLeast { bound: 0.05 },
            how: R(&["delay-50", "baseline"], |x| {
                let (d, b) = (curve_overshoot(r(x, "delay-50"), n_storing), curve_overshoot(r(x, "baseline"), n_storing));
                Measured::plain(d - b).note(format!("overshoot {d:.3} vs {b:.3}"))
            }),
            reading: Some("'overshoots' = the n_s peak at least 5 points (of the steady value) higher than without delay"),
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: None,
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
            evidence: Swarm,
            depends_on: Some(BASE_CHANGES),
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
            evidence: Swarm,
            depends_on: Some(BASE_NS),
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
            evidence: Swarm,
            depends_on: Some(BASE_CACHE),
        },
        // Fig. 10
        Spec {
            id: "fig10-kidnap-demand-reduced",
            claim: "After every storer is kidnapped the storing demand rises and is eventually reduced again",
            source: "Fig. 10(a), Sec. V.E",
            paper: "\"it eventually reduces the task demand of the storing task\"",
            unit: "mean cache count over the last half of the steps after the event / peak of its 50-step mean since the event",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["kidnap-1000"], |x| demand_reduced(r(x, "kidnap-1000"))),
            reading: Some("the storing task's demand is the cache count (Sec. IV-B); 'reduces' = the late level at least 5 % below the post-event peak (the 'lower' rule)"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig10-kidnap-recovers",
            claim: "After every storer is kidnapped the proportion returns to its old level within a short time and stays there",
            source: "Fig. 10, Sec. V.E",
            paper: "within a short time",
            unit: "steps after the event until the mean x_s stays within 2 sd (across repeats) of its pre-event level to the end of the run",
            test: Test::AtMost { bound: 300.0 },
            how: R(&["kidnap-1000"], |x| stays_back(r(x, "kidnap-1000"), false)),
            reading: Some("first of two readings: back to the level before the event (the storing fraction, not the count: the swarm is smaller after the event and Eq. (24) keeps the fraction), entering the band for good; 'short' = at most 300 steps (15 % of the run)"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig10-kidnap-settles-at-new-level",
            claim: "After every storer is kidnapped the proportion settles at a new stable level within a short time",
            source: "Fig. 10, Sec. V.E",
            paper: "\"A new proportion of robots are assigned to each task, and the proportion converges to a stable state within a short time\"",
            unit: "steps after the event until the mean x_s stays within 2 sd (across repeats) of its own level over the last half of the steps after the event",
            test: Test::AtMost { bound: 300.0 },
            how: R(&["kidnap-1000"], |x| stays_back(r(x, "kidnap-1000"), true)),
            reading: Some("second reading: 'a new proportion' need not be the old one, so the band is around the level the run ends at; 'short' = at most 300 steps"),
            evidence: Swarm,
            depends_on: None,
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
            evidence: MacroK,
            depends_on: None,
        },
        Spec {
            id: "eq13-v-decreasing-m2-fitted",
            claim: "For M = 2, V (Eq. 8) never increases along dx/dt = K x (baseline's fitted K)",
            source: "Eq. (8), (13), Sec. III",
            paper: "dV/dt < 0",
            unit: "largest rise of V between samples / V(0)",
            test: Test::AtMost { bound: 1e-9 },
            how: Macro(|m| m.m2_fitted_v_rise.map(Measured::plain)),
            reading: Some(THEOREM),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq13-v-decreasing-m2-survey",
            claim: "For M = 2, V never increases for any rate matrix",
            source: "Eq. (13), Sec. III",
            paper: "always satisfies dV/dt < 0",
            unit: "random 2-task K, 200 cases, x̄ = K's equilibrium (cases where V rose)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.m2_survey, "V rose")),
            reading: Some(THEOREM),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq10-m3-v-can-rise",
            claim: "For M >= 3, Eq. (10) might produce a positive value: V can rise",
            source: "Eq. (10), (14), Sec. III",
            paper: "might produce a positive value",
            unit: "random strongly connected K, M = 3..6, 100 cases each, x̄ = K's equilibrium (cases where V rose)",
            test: Test::AtLeast { bound: 1.0 },
            how: Macro(|m| survey(m.m3_survey, "V rose")),
            reading: Some("Eq. (10) read as its value, dV/dt, Eq. (7) not imposed; cannot hold for any K by a theorem: towards K's own equilibrium V never rises along dx/dt = K x, whatever M (macro_model::lyapunov::dissipation); eq10-m3-whole-sum-can-be-positive reads Eq. (10) as written"),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq10-m3-terms-can-be-positive",
            claim: "For M >= 3, single terms of Eq. (10) can be positive",
            source: "Eq. (10), (11), Sec. III",
            paper: "might produce a positive value",
            unit: "the cases of eq10-m3-v-can-rise (cases where some term of Eq. 10 was positive)",
            test: Test::AtLeast { bound: 1.0 },
            how: Macro(|m| survey(m.m3_eq10_terms, "a term of Eq. (10) was positive")),
            reading: Some("Eq. (10) read term by term, as Eq. (11) asks each term to be negative; a statement about Eq. (10) for random K, not about the swarm"),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq10-m3-whole-sum-can-be-positive",
            claim: "For M >= 3 without the balancing condition Eq. (7), Eq. (10)'s whole expression can be positive",
            source: "Eq. (7), (10), Sec. III",
            paper: "\"If there are more than two types of tasks, (M >= 3), Eq. (10) might produce a positive value\"",
            unit: "random strongly connected K (not reversible), M = 3..6, 100 cases each, x uniform on the simplex, x̄ = K's equilibrium (cases where the sum of Eq. 10's terms was positive beyond rounding)",
            test: Test::AtLeast { bound: 1.0 },
            how: Macro(|m| survey(m.m3_eq10_sum_positive, "the sum of Eq. (10) was positive")),
            reading: Some("Eq. (10) as written, its last line summed over the edges, where Eq. (7) fails because K is not reversible; cannot hold for any K by a theorem: with x̄ stationary the sum equals dV/dt exactly, Eq. (7) or not (the difference is Σ_ij (u_i - 1) u_j (k_ji x̄_j - k_ij x̄_i) = 0 by antisymmetry and inflow = outflow, u = x / x̄), so it is forager's dissipation, <= 0"),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq10-m3-whole-sum-off-equilibrium-can-be-positive",
            claim: "For M >= 3, with a target x̄ that is not K's equilibrium (Eq. 7 fails), Eq. (10)'s whole expression can be positive",
            source: "Eq. (7), (10), Sec. III",
            paper: "\"If there are more than two types of tasks, (M >= 3), Eq. (10) might produce a positive value\"",
            unit: "the K and x of eq10-m3-whole-sum-can-be-positive with x̄ uniform on the simplex (cases where the sum of Eq. 10's terms was positive)",
            test: Test::AtLeast { bound: 1.0 },
            how: Macro(|m| survey(m.m3_eq10_sum_positive_random_target, "the sum of Eq. (10) was positive")),
            reading: Some("the other way Eq. (7) fails: x̄ is not stationary for K; what decides the sign is x̄ being K's equilibrium, not M or Eq. (7); decided by examples on random K"),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq7-m3-reversible-v-decreasing",
            claim: "For M >= 3 with the balancing condition Eq. (7), V never increases",
            source: "Eq. (7), (11), Sec. III",
            paper: "dV/dt < 0",
            unit: "random reversible K, M = 3..6, 100 cases each (cases where V rose)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.m3_reversible_survey, "V rose")),
            reading: Some(THEOREM),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq14-printed-negative",
            claim: "For M >= 3, with task i regulated against the other robots, Eq. (14) is negative",
            source: "Eq. (14), Sec. III",
            paper: "satisfies the convergence condition (< 0)",
            unit: "random strongly connected K, x and x̄ on the simplex, M = 3..6, 100 cases each (cases where Eq. 14 as printed was not < 0)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.eq14_printed_not_negative, "Eq. (14) as printed was not negative")),
            reading: Some("Eq. (14) as printed: under Eq. (12), 1 - Σ_{k≠i} x_k = x_i and 1 - Σ_{k≠i} x̄_k = x̄_i, so its bracket is 0 for every K (macro_model::lyapunov::eq14_terms)"),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq14-two-group-implies-decrease",
            claim: "Regulating each task against the rest (Eq. 14 as Eq. 13 per task) makes V decrease",
            source: "Eq. (13), (14), Sec. III",
            paper: "converges asymptotically",
            unit: "the draws of eq14-printed-negative (cases where every two-group term was <= 0 yet dV/dt > 0)",
            test: Test::AtMost { bound: 0.0 },
            how: Macro(|m| survey(m.eq14_two_group_misses, "every two-group term was <= 0 while V rose")),
            reading: Some("the text's reduction, ((1 - x_i)/(1 - x̄_i) - x_i/x̄_i) k_ij (x_i - x̄_i) per edge (macro_model::lyapunov::eq14_two_group_terms); x̄ random, not K's equilibrium; decided by counterexamples on random K"),
            evidence: Theorem,
            depends_on: None,
        },
        Spec {
            id: "eq17-k-hs-higher-when-demand-exceeds-storers",
            claim: "Harvesters switch to storing at a higher rate while the demand exceeds the storers (d > n)",
            source: "Eq. (6), (15)-(17), Sec. III",
            paper: "\"decreasing the threshold θ_i(t) for task i, which induces an increasing number of robots performing that task, so the transition rates k_ij and k_ji are regulated adaptively\"",
            unit: "Eq. (5) k_hs (changes per harvester-step, from transitions.csv) at steps with cache > n_s / with cache < n_s, whole run, baseline, pooled over repeats ± Poisson standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline"], |x| rates_follow_demand(r(x, "baseline"), true)),
            reading: Some("d and n are the global cache count and n_s (each robot sees them within 3 m); the sign of d - n is the sign Eq. (6) acts on; the whole run, as the sentence is about the regulation over time; 'higher' = the 'more' rule"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "eq17-k-sh-higher-when-storers-exceed-demand",
            claim: "Storers switch to harvesting at a higher rate while the storers exceed the demand (d < n)",
            source: "Eq. (6), (15)-(17), Sec. III",
            paper: "\"the transition rates k_ij and k_ji are regulated adaptively at the overall system level\"",
            unit: "Eq. (5) k_sh (changes per storer-step) at steps with cache < n_s / with cache > n_s, whole run, baseline, pooled over repeats ± Poisson standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline"], |x| rates_follow_demand(r(x, "baseline"), false)),
            reading: Some("as eq17-k-hs-higher-when-demand-exceeds-storers, k_ji"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec3-macro-kt-v-non-increasing",
            claim: "Along Eq. (2) driven by the swarm's own time-varying Eq. (5) rates, V towards the fitted K's equilibrium never rises",
            source: "Eq. (2), (5), (8), (11), Sec. III",
            paper: "dV/dt < 0",
            unit: "largest rise of V / V(0) along Eq. (2) with K(t) = Eq. (5) over ±25 steps (baseline, Euler steps), x̄ = fitted equilibrium",
            test: Test::AtMost { bound: 1e-9 },
            how: Macro(|m| m.kt_v_rise.map(Measured::plain)),
            reading: Some("tests whether the measured K(t) keeps Eq. (11) at every step; no theorem covers a K(t) whose own equilibrium moves, so a rise is a finding, not noise: the trajectory is computed from the rates, and 1e-9 is rounding (as forager macro --rates-timeseries --rate-column window on the baseline's calibration)"),
            evidence: MacroK,
            depends_on: None,
        },
        Spec {
            id: "sec3-micro-v-non-increasing",
            claim: "V of the swarm's mean fractions towards the fitted K's equilibrium never rises beyond its smoothed noise",
            source: "Sec. III (Eq. 8, 11), Sec. V",
            paper: "converge almost certainly",
            unit: "largest rise of the 50-step mean of V(micro mean x), baseline, x̄ = fitted equilibrium, over the monitor's noise tolerance",
            test: Test::AtMost { bound: 1.0 },
            how: Macro(|m| m.micro_v_rise.map(Measured::plain)),
            reading: Some("tests Eq. (11) on the swarm with x̄ = the equilibrium of the K fitted to the run, not the paper's target (that is sec3-micro-v-paper-target); any rise counts, the early overshoot the paper itself reports included; tolerance = 6 robust sd of V's noise / sqrt(50) (macro_model::lyapunov::auto_tolerance)"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec3-micro-v-paper-target",
            claim: "The robot population converges to the paper's target x̄ (Appendix A): V of the swarm's mean fractions does not rise beyond its noise",
            source: "Sec. III (Eq. 8, 11), Appendix A (Eq. 24)",
            paper: "\"the robot population will converge almost certainly to x̄\"",
            unit: "largest rise of V(micro mean x) beyond its noise band (x ± 3 standard errors of the mean across repeats, pointwise), baseline, x̄ = Eq. (24)'s (1 - r_s/(r_s + r_h), r_s/(r_s + r_h))",
            test: Test::AtMost { bound: 1e-12 },
            how: Macro(|m| {
                m.micro_v_paper_target.map(|b| {
                    Measured::plain(b.increase).note(format!(
                        "V(0) = {:.4}, V over [T/2, T] = {:.4}; rise from step {} to {}",
                        b.v_start,
                        b.v_steady,
                        b.from.map_or("-".into(), |t| t.to_string()),
                        b.at.map_or("-".into(), |t| t.to_string())
                    ))
                })
            }),
            reading: Some("x̄ = the paper's desired distribution; a rise counts when V's band at a later step lies wholly above an earlier band (macro_model::lyapunov::noise_band, the verdict of forager macro --from); 1e-12 is rounding"),
            evidence: Swarm,
            depends_on: None,
        },
        // Sections VI-VII
        Spec {
            id: "sec7-fractions-equal-demand-fractions",
            claim: "In every set-up of the method the storing fraction equals the storing demand's fraction",
            source: "Sec. VII (Sec. II-B)",
            paper: "\"regulating the fraction of robots proportionally to the fraction of task demands\"",
            unit: "x_s / (cache objects / objects), steady means, the value farthest from 1 over baseline, double-both, double-robots, arena-15, storing-slow, storing-fast, delay-50",
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(METHOD_RUNS, robots_as_demands),
            reading: Some("fractions of robots proportional to fractions of demands that both sum to 1 must be equal (Sec. II-B: 'equal to the proportion of subtasks to be done'); d_s = the cache count, d_h = objects outside it; 'equal' = the 'the same' rule in each set-up"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec7-partition-more-deliveries",
            claim: "Task partitioning gives better overall swarm performance than every robot carrying its own item to the nest",
            source: "Sec. VII (Sec. VI's first strategy)",
            paper: "\"This approach has the effect of reducing interference among the individual robots because different types of workers become more segregated and the improved transport efficiency allows for better overall swarm performance\"",
            unit: "total nest deliveries at T, baseline / no-partition, ratio of means ± standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline", "no-partition"], |x| total_ratio(x, "baseline", "no-partition", nest_deliveries)),
            reading: Some("performance = objects stored in the nest (Sec. V, Fig. 4(b)); the strategy without allocation = Sec. VI's first: every robot carries its item from the harvest ring straight to the nest (no-partition: the baseline's arena, robots and objects); 'better' = the 'more' rule"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec7-partition-less-interference",
            claim: "Task partitioning reduces interference among the robots: fewer IR-avoidance turns than without partitioning",
            source: "Sec. VII",
            paper: "\"reducing interference among the individual robots because different types of workers become more segregated\"",
            unit: "IR-avoidance turns per robot-step over the whole run, no-partition / baseline, ratio of means ± standard error",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline", "no-partition"], interference_ratio),
            reading: Some("interference = robots turning away from each other or the arena's rim on their IR scan (Sec. IV-B; MODEL.md, 'Activity'), per robot-step; 'reducing' = the baseline at least 5 % below no-partition (the 'fewer' rule)"),
            evidence: Swarm,
            depends_on: None,
        },
        // Thresholds and activity (issue 16, section 2)
        Spec {
            id: "sec5a-initial-thresholds-identical",
            claim: "The initial thresholds of all robots are identical",
            source: "Sec. V.A (Sec. IV-B)",
            paper: "\"This occurs because the initial thresholds of all robots are identical and improvements occur once individual thresholds begin to fluctuate\"",
            unit: "sd of theta across a repeat's robots at step 0, mean over repeats (thresholds.csv)",
            test: Test::AtMost { bound: 0.0 },
            how: R(&["baseline"], |x| initial_threshold_spread(r(x, "baseline"))),
            reading: Some("the premise of the sentence, read off the recorded thresholds (true by Sec. IV-B's set-up: every robot starts at theta_min); that it causes the overshoot is not tested (it would need a run with spread initial thresholds)"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec5a-thresholds-differ",
            claim: "After updating, each robot has a different threshold",
            source: "Sec. V.A",
            paper: "\"all robots start with the minimum threshold and after updating the threshold, the distribution of thresholds changes. Each robot thus has a different threshold\"",
            unit: "share of pairs of robots of a repeat whose thresholds differ at the last step, mean ± sd across repeats",
            test: Test::AtLeast { bound: 0.9 },
            how: R(&["baseline"], |x| thresholds_stat(crate::specialisation::pairs_differing(r(x, "baseline")))),
            reading: Some("'each robot a different threshold' = almost every pair of robots differs (at least 90 % of pairs); thresholds move by whole numbers under Eq. (6) (d and n are counts, eta = 1), so at most theta_max - theta_min + 1 = 50 values exist and 'all distinct' is not the reading"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "sec5a-low-threshold-fewer-changes",
            claim: "A robot with a lower threshold changes task less often",
            source: "Sec. V.A",
            paper: "\"A robot with lower thresholds has higher tendency to perform a specific task without task change (specializes at one task) and this leads to less frequent task changes for the individual robots\"",
            unit: "each repeat's mean task changes of the robots whose final theta is above the median over those at or below it, mean ± sd across repeats",
            test: Test::AtLeast { bound: 1.05 },
            how: R(&["baseline"], |x| low_threshold_fewer_changes(r(x, "baseline"))),
            reading: Some("the threshold is the robot's storing threshold (the only one, Sec. IV-B) at the last step; 'less frequent' = the low half's changes at least 5 % below the high half's (the 'fewer' rule)"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig4-wandering-almost-constant",
            claim: "The total number of wandering steps is almost constant across the runs of Fig. 4",
            source: "Sec. V.A (Fig. 4)",
            paper: "\"The total number of wandering steps is almost constant and the energy required for performing foraging tasks is mainly dependent on the number of foraged objects and the number of task changes\"",
            unit: "wandering steps per robot-step over the whole run (runs.csv), largest over smallest of baseline, double-both, double-robots",
            test: Test::Relative { expected: 1.0, tol: 0.10 },
            how: R(&["baseline", "double-both", "double-robots"], wandering_constant),
            reading: Some("'among results' of Fig. 4, per robot (an individual robot's energy, as [12] counts it), since swarms of 100 wander twice as many robot-steps as 50; wandering = active, unladen, in the task's pick-up ring with no item in sight (MODEL.md, 'Activity'); 'almost constant' = the 'the same' rule"),
            evidence: Swarm,
            depends_on: None,
        },
        Spec {
            id: "fig10-low-threshold-harvesters-switch",
            claim: "After the kidnapping, the harvesters with low thresholds are the ones that switch to storing",
            source: "Fig. 10, Sec. V.E",
            paper: "\"the robots with low thresholds switch their current task to the storing task\"",
            unit: "mean theta at the event of the harvesters that switch to storing within 100 steps after it over that of the harvesters that do not, pooled over repeats",
            test: Test::AtMost { bound: 0.95 },
            how: R(&["kidnap-1000"], |x| low_thresholds_switch(r(x, "kidnap-1000"))),
            reading: Some("'low' relative to the other harvesters, at the event (the thresholds recorded at step 1000); 'soon after' = 100 steps (5 % of the run); 'lower' = at least 5 % below (the 'lower' rule)"),
            evidence: Swarm,
            depends_on: None,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::run::Counts;

    fn repeat(states: &[(u32, u32)]) -> RepeatRun {
        let counts = states
            .iter()
            .enumerate()
            .map(|(t, &(s, c))| Counts {
                step: t as u64,
                n: vec![10 - s, s],
                caches: vec![c],
                task_changes: 0,
                nest_deliveries: 0,
                activity: None,
            })
            .collect();
        RepeatRun { repeat: 0, counts, changes: vec![] }
    }

    #[test]
    fn states_are_classed_by_demand() {
        // (n_s, cache) per step.
        let rep = repeat(&[(0, 0), (2, 9), (3, 1), (3, 9), (1, 0)]);
        // Window [1, 3]: mean cache 19 / 3 = 6.33; outside the window: none.
        assert_eq!(cache_above_mean(&rep, (1, 3)), vec![None, Some(true), Some(false), Some(true), None]);
        // d > n: 9 > 2, 9 > 3; d < n: 1 < 3, 0 < 1; d = n: left out.
        assert_eq!(
            demand_exceeds_storers(&rep),
            vec![None, Some(true), Some(false), Some(true), Some(false)]
        );
        assert_eq!(negated(vec![None, Some(true)]), vec![None, Some(false)]);
        // A window whose mean is a count: its states at the mean are left out.
        let flat = repeat(&[(0, 4), (0, 4), (0, 2), (0, 6)]);
        assert_eq!(cache_above_mean(&flat, (0, 3)), vec![None, None, Some(false), Some(true)]);
    }
}
