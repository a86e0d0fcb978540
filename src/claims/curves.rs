//! The few statistics the claims table reads off a run, each defined once:
//! steady-state averages, moving means, the step a curve reaches a level or
//! settles, overshoot, and comparisons of two scenarios with their standard
//! errors. Mean and sd ([`Stat`]) and the steady window are
//! [`macro_model::stats`]'s, the one implementation every layer uses.
//!
//! Steps and indices coincide: every run records steps 0..=steps, so index
//! i of a series is step i.

use crate::runs::RunData;
use macro_model::stats::{across, steady_window, window_mean, Stat};
use reports::trace::RepeatTrace;

/// Width of the moving mean used for "reaches", "settles" and "overshoot"
/// (50 steps: 2.5 % of the paper's 2000-step runs).
pub const MOVING_WINDOW: usize = 50;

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

/// The steady value of `col`: each repeat's time average over the steady
/// window, then mean and sd across repeats (as `summary.json`).
pub fn steady(run: &RunData, col: Column) -> Stat {
    let (from, to) = window(run);
    Stat::of(&run.repeats().iter().map(|r| window_mean(&col(r), from, to)).collect::<Vec<_>>())
}

/// The fluctuation of `col`: each repeat's sd in time over the steady
/// window, then mean and sd across repeats.
pub fn steady_fluctuation(run: &RunData, col: Column) -> Stat {
    let (from, to) = window(run);
    Stat::of(&run.repeats().iter().map(|r| window_sd(&col(r), from, to)).collect::<Vec<_>>())
}

/// The last value of `col` in each repeat, mean and sd across repeats.
pub fn last(run: &RunData, col: Column) -> Stat {
    Stat::of(&run.repeats().iter().map(|r| col(r).last().copied().unwrap_or(f64::NAN)).collect::<Vec<_>>())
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

/// Trailing moving mean: entry i is the mean of `v[i + 1 - w ..= i]`;
/// `None` for the first w - 1 entries.
pub fn moving_mean(v: &[f64], w: usize) -> Vec<Option<f64>> {
    let w = w.max(1);
    let mut out = Vec::with_capacity(v.len());
    let mut sum = 0.0;
    for i in 0..v.len() {
        sum += v[i];
        if i >= w {
            sum -= v[i - w];
        }
        out.push((i + 1 >= w).then(|| sum / w as f64));
    }
    out
}

/// The first step at which the moving mean of `v` is at least `level`.
pub fn first_reaching(v: &[f64], level: f64) -> Option<usize> {
    moving_mean(v, MOVING_WINDOW).iter().position(|m| m.is_some_and(|m| m >= level))
}

/// The first step from which the moving mean of `v` stays within
/// `tol * |target|` of `target` to the end of the run.
pub fn settling_step(v: &[f64], target: f64, tol: f64) -> Option<usize> {
    let mm = moving_mean(v, MOVING_WINDOW);
    let inside = |m: &Option<f64>| m.is_some_and(|m| (m - target).abs() <= tol * target.abs());
    let last_outside = mm.iter().rposition(|m| !inside(m));
    match last_outside {
        None => Some(0),
        Some(i) if i + 1 < mm.len() => Some(i + 1),
        Some(_) => None,
    }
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
    fn moving_mean_is_trailing() {
        let m = moving_mean(&[1.0, 2.0, 3.0, 4.0], 2);
        assert_eq!(m, vec![None, Some(1.5), Some(2.5), Some(3.5)]);
        assert_eq!(moving_mean(&[2.0], 1), vec![Some(2.0)]);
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
        assert_eq!(settling_step(&v, 20.0, 0.1), Some(218));
        assert!(overshoot(&v, 20.0).abs() < 1e-12);
        // A spike of 30 on steps 250..300: overshoot (30 - 20) / 20 = 0.5.
        let mut w = v.clone();
        for x in &mut w[250..300] {
            *x = 30.0;
        }
        assert!((overshoot(&w, 20.0) - 0.5).abs() < 1e-12);
        // For i >= 299 the window holds k = 349 - i spike steps, mean
        // 20 + 10 k / 50 > 22 iff k > 10 iff i < 339: settles at 339.
        assert_eq!(settling_step(&w, 20.0, 0.1), Some(339));
        assert_eq!(settling_step(&[0.0; 60], 20.0, 0.1), None);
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
