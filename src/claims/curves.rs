//! The few statistics the claims table reads off a run, each defined once:
//! steady-state averages, moving means, the step a curve reaches a level or
//! settles or stays within a band, overshoot beyond the steady state's own
//! spread, Eq. (5) switching rates in two classes of steps (from
//! `transitions.csv`), and comparisons of two scenarios with their standard
//! errors. Mean and sd ([`Stat`]) and the steady window are
//! [`macro_model::stats`]'s, the one implementation every layer uses.
//!
//! Steps and indices coincide: every run records steps 0..=steps, so index
//! i of a series is step i.

use crate::records::run::RepeatRun;
use crate::runs::RunData;
use macro_model::stats::{across, settling, steady_window, window_mean, Stat};
use reports::trace::RepeatTrace;

pub use macro_model::stats::{moving_mean, settling_step, MOVING_WINDOW};

/// Sample sd of `v` over indices `from..=to` (the fluctuation in time).
pub fn window_sd(v: &[f64], from: usize, to: usize) -> f64 {
    let to = to.min(v.len().saturating_sub(1));
    if from > to {
        return f64::NAN;
    }
    Stat::of(&v[from..=to]).sd
}

/// The steady window of `run` ([`steady_window`]) as indices.
pub fn window(run: &RunData) -> (usize, usize) {
    let (from, to) = steady_window(run.steps());
    (from as usize, to as usize)
}

/// x_s = n_s / (n_h + n_s) at each step of one repeat (0 for an empty swarm).
pub fn storing_fraction(r: &RepeatTrace) -> Vec<f64> {
    r.n_harvesting
        .iter()
        .zip(&r.n_storing)
        .map(|(&h, &s)| if h + s > 0.0 { s / (h + s) } else { 0.0 })
        .collect()
}

/// A per-repeat series of a run.
pub type Column = fn(&RepeatTrace) -> Vec<f64>;

/// n_h.
pub fn n_harvesting(r: &RepeatTrace) -> Vec<f64> {
    r.n_harvesting.clone()
}
/// n_s.
pub fn n_storing(r: &RepeatTrace) -> Vec<f64> {
    r.n_storing.clone()
}
/// Cache objects.
pub fn cache_objects(r: &RepeatTrace) -> Vec<f64> {
    r.cache_objects.clone()
}
/// Cumulative task changes.
pub fn task_changes(r: &RepeatTrace) -> Vec<f64> {
    r.task_changes.clone()
}
/// Cumulative nest deliveries.
pub fn nest_deliveries(r: &RepeatTrace) -> Vec<f64> {
    r.nest_deliveries.clone()
}

/// One value per repeat, `f(repeat)`, then mean and sd across repeats.
pub fn per_repeat(run: &RunData, f: impl Fn(&RepeatTrace) -> f64) -> Stat {
    Stat::of(&run.repeats().iter().map(f).collect::<Vec<_>>())
}

/// The steady value of `col`: each repeat's time average over the steady
/// window, then mean and sd across repeats (as `summary.json`).
pub fn steady(run: &RunData, col: Column) -> Stat {
    let (from, to) = window(run);
    per_repeat(run, |r| window_mean(&col(r), from, to))
}

/// The fluctuation of `col`: each repeat's sd in time over the steady
/// window, then mean and sd across repeats.
pub fn steady_fluctuation(run: &RunData, col: Column) -> Stat {
    let (from, to) = window(run);
    per_repeat(run, |r| window_sd(&col(r), from, to))
}

/// The relative fluctuation of `col`: each repeat's sd in time over the
/// steady window divided by its mean there (coefficient of variation), then
/// mean and sd across repeats.
pub fn steady_relative_fluctuation(run: &RunData, col: Column) -> Stat {
    let (from, to) = window(run);
    per_repeat(run, |r| {
        let v = col(r);
        window_sd(&v, from, to) / window_mean(&v, from, to)
    })
}

/// The rate of a cumulative `col` over the steady window: each repeat's
/// increase from step T/2 to T per step ([`slope`]), then mean and sd
/// across repeats.
pub fn steady_slope(run: &RunData, col: Column) -> Stat {
    let (from, to) = window(run);
    per_repeat(run, |r| slope(&col(r), from, to))
}

/// The last value of `col` in each repeat, mean and sd across repeats.
pub fn last(run: &RunData, col: Column) -> Stat {
    per_repeat(run, |r| col(r).last().copied().unwrap_or(f64::NAN))
}

/// The mean of `col` across repeats at each step ([`across`]).
pub fn mean_curve(run: &RunData, col: Column) -> Vec<f64> {
    across_repeats(run, col).0
}

/// The sd of `col` across repeats at each step ([`across`]).
pub fn sd_curve(run: &RunData, col: Column) -> Vec<f64> {
    across_repeats(run, col).1
}

fn across_repeats(run: &RunData, col: Column) -> (Vec<f64>, Vec<f64>) {
    let cols: Vec<Vec<f64>> = run.repeats().iter().map(col).collect();
    across(&cols.iter().map(Vec::as_slice).collect::<Vec<_>>())
}

/// The counts a claim's settledness is judged on (the two-task counts of
/// `summary.json`'s `settling` block).
const SETTLING_COUNTS: [(&str, Column); 3] =
    [("n_harvesting", n_harvesting), ("n_storing", n_storing), ("cache_objects", cache_objects)];

/// The counts of `run` whose mean curve, cut to steps `segment.0..=segment.1`,
/// has not settled before `window` (steps, inside the segment) by
/// [`settling`], each as "baseline n_storing settles at step S (window from
/// W)"; empty when every count settled.
pub fn unsettled(run: &RunData, segment: (usize, usize), window: (usize, usize)) -> Vec<String> {
    let end = segment.1.min(run.steps() as usize);
    let repeats = run.repeats().len();
    let mut out = Vec::new();
    for (name, col) in SETTLING_COUNTS {
        let (mean, sd) = across_repeats(run, col);
        if segment.0 > end || end >= mean.len() {
            continue;
        }
        let cut = |v: &[f64]| v[segment.0..=end].to_vec();
        let s =
            settling(&cut(&mean), &cut(&sd), repeats, (window.0 - segment.0, window.1.min(end) - segment.0));
        if !s.settled() {
            let at = s
                .step
                .map_or("never settles".into(), |t| format!("settles at step {}", t as usize + segment.0));
            out.push(format!("{} {name} {at} (window from step {})", run.name, window.0));
        }
    }
    out
}

/// The first step at which the moving mean of `v` is at least `level`.
pub fn first_reaching(v: &[f64], level: f64) -> Option<usize> {
    moving_mean(v, MOVING_WINDOW).iter().position(|m| m.is_some_and(|m| m >= level))
}

/// The first step at or after `from` from which `v` stays within `band`
/// of `level` to the end of the series (`None`: it ends outside).
pub fn stays_within(v: &[f64], from: usize, level: f64, band: f64) -> Option<usize> {
    let inside = |t: usize| (v[t] - level).abs() <= band;
    match (from..v.len()).rev().find(|&t| !inside(t)) {
        None => (from < v.len()).then_some(from),
        Some(t) if t + 1 < v.len() => Some(t + 1),
        Some(_) => None,
    }
}

/// An early peak against the steady window's own spread, both on the
/// moving mean of a curve ([`excursion`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excursion {
    /// The largest moving mean before the steady window.
    pub early_peak: f64,
    /// Its step.
    pub early_at: usize,
    /// The steady value (mean of the raw curve over the window).
    pub steady: f64,
    /// The largest moving mean inside the steady window.
    pub steady_max: f64,
}

impl Excursion {
    /// (early peak - steady) / (steady max - steady): how far the early
    /// peak rises above the steady value, in units of the largest rise the
    /// steady window itself shows (> 1: beyond the steady state's own
    /// spread; NaN or infinite for a flat steady window).
    pub fn ratio(&self) -> f64 {
        (self.early_peak - self.steady) / (self.steady_max - self.steady)
    }
}

/// The early peak of the moving mean of `v` (steps before `from`) and the
/// largest moving mean in the window [`from`, `to`], with the window's
/// steady value; `None` when no moving mean exists before `from`.
pub fn excursion(v: &[f64], from: usize, to: usize) -> Option<Excursion> {
    let mm = moving_mean(v, MOVING_WINDOW);
    let to = to.min(mm.len().saturating_sub(1));
    let (early_at, early_peak) = mm[..from.min(mm.len())]
        .iter()
        .enumerate()
        .filter_map(|(t, m)| m.map(|m| (t, m)))
        .fold(None, |best: Option<(usize, f64)>, (t, m)| match best {
            Some((_, b)) if b >= m => best,
            _ => Some((t, m)),
        })?;
    let steady_max = mm[from..=to].iter().flatten().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(Excursion { early_peak, early_at, steady: window_mean(v, from, to), steady_max })
}

/// Task changes from one task to another per robot-step in two classes of
/// steps: the Eq. (5) rate k_ij = n_i^j / n_i, pooled over steps and
/// repeats ([`switch_rates`]). Index 1 is the class `true`, 0 `false`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwitchRates {
    /// Task changes i -> j in each class.
    pub changes: [u64; 2],
    /// Robot-steps in task i before those steps, in each class.
    pub exposure: [f64; 2],
}

impl SwitchRates {
    /// The rate in class `class`, changes per robot-step.
    pub fn rate(&self, class: bool) -> f64 {
        let c = usize::from(class);
        self.changes[c] as f64 / self.exposure[c]
    }

    /// rate(true) / rate(false), with its standard error for Poisson
    /// counts by the delta method: ratio sqrt(1 / c_true + 1 / c_false).
    pub fn ratio(&self) -> (f64, f64) {
        let r = self.rate(true) / self.rate(false);
        let rel = (1.0 / self.changes[1] as f64 + 1.0 / self.changes[0] as f64).sqrt();
        (r, r * rel)
    }
}

/// Eq. (5) rates of changes `from` -> `to` (task indices) over the updates
/// from the states at steps `states.0 .. states.1` (exclusive) to the next
/// step, in two classes: `class(repeat)[t]` classes the state at step t of
/// that repeat (`None`: left out). A change recorded at step t + 1 happened
/// during the update from t, so it is counted against n_from(t).
pub fn switch_rates(
    run: &RunData,
    from: usize,
    to: usize,
    states: (usize, usize),
    class: impl Fn(&RepeatRun) -> Vec<Option<bool>>,
) -> SwitchRates {
    let mut out = SwitchRates::default();
    for r in &run.tables().repeats {
        let mut at = vec![0u64; r.counts.len() + 1];
        for c in r.changes.iter().filter(|c| c.from == from && c.to == to) {
            if let Some(n) = at.get_mut(c.step as usize) {
                *n += 1;
            }
        }
        let classes = class(r);
        for t in states.0..states.1.min(r.counts.len().saturating_sub(1)) {
            if let Some(Some(k)) = classes.get(t) {
                let k = usize::from(*k);
                out.changes[k] += at[t + 1];
                out.exposure[k] += f64::from(r.counts[t].n[from]);
            }
        }
    }
    out
}

/// Overshoot: the peak of the moving mean of `v` relative to `steady`,
/// (peak - steady) / steady (negative when the curve never exceeds it).
pub fn overshoot(v: &[f64], steady: f64) -> f64 {
    let peak = moving_mean(v, MOVING_WINDOW).into_iter().flatten().fold(f64::NEG_INFINITY, f64::max);
    (peak - steady) / steady
}

/// The mean slope of a cumulative curve between steps `a` and `b`.
pub fn slope(v: &[f64], a: usize, b: usize) -> f64 {
    let b = b.min(v.len().saturating_sub(1));
    if b <= a {
        return f64::NAN;
    }
    (v[b] - v[a]) / (b - a) as f64
}

/// a / b of two independent means, with its standard error by the delta
/// method: (a / b) sqrt((se_a / a)^2 + (se_b / b)^2).
pub fn ratio(a: Stat, b: Stat) -> (f64, f64) {
    let r = a.mean / b.mean;
    let rel = ((a.se() / a.mean).powi(2) + (b.se() / b.mean).powi(2)).sqrt();
    (r, (r * rel).abs())
}

/// a - b of two independent means, with its standard error
/// sqrt(se_a^2 + se_b^2).
pub fn difference(a: Stat, b: Stat) -> (f64, f64) {
    (a.mean - b.mean, (a.se().powi(2) + b.se().powi(2)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_by_hand() {
        let s = Stat::of(&[1.0, 2.0, 3.0, 6.0]);
        assert_eq!(s.mean, 3.0);
        // ((4 + 1 + 0 + 9) / 3)^0.5
        assert!((s.sd - (14.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!((s.se() - s.sd / 2.0).abs() < 1e-12);
        assert_eq!(Stat::of(&[5.0]).sd, 0.0);
        assert!(Stat::of(&[]).mean.is_nan());
    }

    #[test]
    fn reaching_settling_and_overshoot_on_a_ramp() {
        // 0 for 100 steps, then a ramp to 20 over 100 steps, then 20.
        let v: Vec<f64> = (0..400)
            .map(|i| {
                if i < 100 {
                    0.0
                } else if i < 200 {
                    (i - 100) as f64 * 0.2
                } else {
                    20.0
                }
            })
            .collect();
        // Window a..=i with a = i - 49 >= 150: the ramp part sums to
        // 0.1 (a - 1)(200 - a), the flat part to 20 (a - 150); the mean is
        // >= 18 first at a = 169 (900.8 / 50 = 18.016; a = 168 gives 17.89).
        assert_eq!(first_reaching(&v, 18.0), Some(218));
        // It never leaves [18, 22] again, so it settles there too.
        assert_eq!(settling_step(&v, 20.0, 2.0), Some(218));
        assert!(overshoot(&v, 20.0).abs() < 1e-12);
        // A spike of 30 on steps 250..300: overshoot (30 - 20) / 20 = 0.5.
        let mut w = v.clone();
        for x in &mut w[250..300] {
            *x = 30.0;
        }
        assert!((overshoot(&w, 20.0) - 0.5).abs() < 1e-12);
        // For i >= 299 the window holds k = 349 - i spike steps, mean
        // 20 + 10 k / 50 > 22 iff k > 10 iff i < 339: settles at 339.
        assert_eq!(settling_step(&w, 20.0, 2.0), Some(339));
        assert_eq!(settling_step(&[0.0; 60], 20.0, 2.0), None);
    }

    #[test]
    fn slope_ratio_and_difference() {
        let v: Vec<f64> = (0..11).map(|i| (i * i) as f64).collect();
        assert_eq!(slope(&v, 0, 10), 10.0);
        assert_eq!(slope(&v, 5, 10), 15.0);
        let a = Stat { mean: 4.0, sd: 2.0, n: 4 }; // se 1
        let b = Stat { mean: 2.0, sd: 1.0, n: 4 }; // se 0.5
        let (r, se) = ratio(a, b);
        assert_eq!(r, 2.0);
        // relative errors 1 / 4 and 0.5 / 2: both 0.25
        assert!((se - 2.0 * (0.0625f64 + 0.0625).sqrt()).abs() < 1e-12);
        let (d, se) = difference(a, b);
        assert_eq!(d, 2.0);
        assert!((se - 1.25f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn stays_within_ignores_an_early_entry_that_leaves_again() {
        // Enters [0.9, 1.1] at 2, leaves at 4 (1.3), back for good from 5.
        let v = [0.0, 0.5, 0.95, 1.05, 1.3, 1.1, 0.9, 1.0];
        assert_eq!(stays_within(&v, 0, 1.0, 0.1 + 1e-12), Some(5));
        assert_eq!(stays_within(&v, 6, 1.0, 0.1 + 1e-12), Some(6));
        // Ends outside: never; and nothing at or after the end.
        assert_eq!(stays_within(&[1.0, 2.0], 0, 1.0, 0.5), None);
        assert_eq!(stays_within(&v, 8, 1.0, 0.1), None);
        assert_eq!(stays_within(&[1.0; 3], 0, 1.0, 0.0), Some(0));
    }

    #[test]
    fn an_early_peak_is_measured_against_the_steady_windows_own_spread() {
        // 0..100: 0; 100..150: 30; 150..: alternately 19 and 21 (steady 20).
        // Moving means (w = 50): the early peak is 30 (at step 149); in the
        // steady window [200, 399] every moving mean of the alternating tail
        // is 20 exactly (25 of each): a flat window, the ratio is infinite.
        // One bump at step 300 (19 -> 25) lifts the 50 moving means that
        // hold it to 20 + 6 / 50 = 20.12.
        let mut v: Vec<f64> = (0..400)
            .map(|i| {
                if i < 100 {
                    0.0
                } else if i < 150 {
                    30.0
                } else {
                    19.0 + 2.0 * (i % 2) as f64
                }
            })
            .collect();
        let flat = excursion(&v, 200, 399).unwrap();
        assert_eq!((flat.early_peak, flat.early_at), (30.0, 149));
        assert!(flat.ratio().is_infinite() || flat.ratio().is_nan() || flat.ratio() > 1e9);
        v[300] = 25.0; // was 19 (300 is even)
        let e = excursion(&v, 200, 399).unwrap();
        // steady = (100 x 19 + 100 x 21 + 6) / 200 = 20.03
        assert!((e.steady - 20.03).abs() < 1e-12);
        assert!((e.steady_max - 20.12).abs() < 1e-9, "{e:?}");
        assert!((e.ratio() - (30.0 - 20.03) / (20.12 - 20.03)).abs() < 1e-6);
        // A peak no higher than the steady window's own: ratio <= 1.
        let mut low = v.clone();
        for x in &mut low[100..150] {
            *x = 20.1;
        }
        assert!(excursion(&low, 200, 399).unwrap().ratio() <= 1.0);
        // No moving mean before the window: nothing to compare.
        assert!(excursion(&v, 10, 399).is_none());
    }

    /// A two-task run of one repeat with the given (n_h, n_s, cache) per
    /// step and task changes (step, from, to).
    fn tabled(states: &[(u32, u32, u32)], changes: &[(u64, usize, usize)]) -> RunData {
        use crate::records::run::{Change, Counts, RunTables};
        let counts = states
            .iter()
            .enumerate()
            .map(|(t, &(h, s, c))| Counts {
                step: t as u64,
                n: vec![h, s],
                caches: vec![c],
                task_changes: 0,
                nest_deliveries: 0,
                activity: None,
            })
            .collect();
        let changes = changes
            .iter()
            .enumerate()
            .map(|(k, &(step, from, to))| Change { step, robot: k as u32, from, to })
            .collect();
        let tables = RunTables {
            tasks: vec!["harvesting".into(), "storing".into()],
            repeats: vec![RepeatRun { repeat: 0, counts, changes }],
        };
        let sc = agent_sim::Scenario::default();
        RunData::new("hand".into(), sc.clone(), sc.to_toml_string(), tables).unwrap()
    }

    #[test]
    fn switch_rates_count_changes_against_the_state_before_them() {
        // States at steps 0..=4; the change at step t + 1 is counted against
        // the state at t. High cache (> 5) at steps 1 and 3.
        let run = tabled(
            &[(10, 0, 0), (8, 2, 9), (8, 2, 1), (5, 5, 9), (5, 5, 0)],
            &[(1, 0, 1), (1, 0, 1), (2, 0, 1), (2, 0, 1), (2, 0, 1), (4, 0, 1), (4, 1, 0)],
        );
        let high = |r: &RepeatRun| r.counts.iter().map(|c| Some(c.caches[0] > 5)).collect();
        let s = switch_rates(&run, 0, 1, (0, 4), high);
        // true: states 1 (8 harvesters, 3 changes h -> s at step 2) and 3
        // (5, 1 at step 4); false: states 0 (10, 2 at step 1) and 2 (8, 0).
        assert_eq!(s.changes, [2, 4]);
        assert_eq!(s.exposure, [18.0, 13.0]);
        assert!((s.rate(true) - 4.0 / 13.0).abs() < 1e-15);
        let (r, se) = s.ratio();
        assert!((r - (4.0 / 13.0) / (2.0 / 18.0)).abs() < 1e-12);
        assert!((se - r * (1.0f64 / 4.0 + 1.0 / 2.0).sqrt()).abs() < 1e-12);
        // Storing -> harvesting: one change at step 4; storers in states 0..=3.
        let back =
            switch_rates(&run, 1, 0, (0, 4), |r: &RepeatRun| r.counts.iter().map(|_| Some(true)).collect());
        assert_eq!((back.changes, back.exposure), ([0, 1], [0.0, 0.0 + 2.0 + 2.0 + 5.0]));
        // Left-out states and a range that ends early.
        let none = switch_rates(&run, 0, 1, (0, 2), |r: &RepeatRun| vec![None; r.counts.len()]);
        assert_eq!(none, SwitchRates::default());
        assert!(none.rate(true).is_nan());
    }

    #[test]
    fn steady_slope_and_relative_fluctuation_by_hand() {
        // Steps 0..=4, window [2, 4]: deliveries 0, 0, 2, 4, 8 -> slope 3;
        // n_s over the window 2, 4, 6: mean 4, sd 2, cv 0.5.
        let mut run = tabled(&[(0, 0, 0); 5], &[]);
        run.repeats = vec![RepeatTrace {
            n_storing: vec![9.0, 9.0, 2.0, 4.0, 6.0],
            nest_deliveries: vec![0.0, 0.0, 2.0, 4.0, 8.0],
            ..RepeatTrace::default()
        }];
        assert_eq!(window(&run), (2, 4));
        assert_eq!(steady_slope(&run, nest_deliveries).mean, 3.0);
        assert!((steady_relative_fluctuation(&run, n_storing).mean - 0.5).abs() < 1e-15);
        assert_eq!(per_repeat(&run, |r| r.n_storing[0]).mean, 9.0);
    }

    #[test]
    fn window_means_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(window_mean(&v, 1, 3), 3.0);
        assert_eq!(window_mean(&v, 3, 99), 4.5);
        assert!((window_sd(&v, 0, 4) - 2.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(steady_window(2000), (1000, 2000));
        let r =
            RepeatTrace { n_harvesting: vec![3.0, 0.0], n_storing: vec![1.0, 0.0], ..RepeatTrace::default() };
        assert_eq!(storing_fraction(&r), vec![0.25, 0.0]);
    }
}
