//! Summary statistics of repeated runs, defined once for every layer:
//! mean and sample sd across repeats ([`Stat`], [`across`]), and the
//! steady-state window of a run ([`steady_window`], [`window_mean`]), the
//! trailing moving mean ([`moving_mean`]) and the settling diagnostic of a
//! mean curve ([`settling_step`], [`settling`]).
//!
//! Every summary forager writes (`summary.json`, `timeseries.csv`), every
//! claim and every figure band uses these, so a number in a table and the
//! same number in a figure are computed the same way.

use serde::{Deserialize, Serialize};

/// Mean, sample standard deviation (divisor n - 1; 0 for one value) and the
/// number of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stat {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one value).
    pub sd: f64,
    /// Number of values.
    pub n: usize,
}

impl Stat {
    /// Of `v` (NaN mean and sd for an empty slice).
    pub fn of(v: &[f64]) -> Stat {
        let n = v.len();
        if n == 0 {
            return Stat { mean: f64::NAN, sd: f64::NAN, n };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt()
        } else {
            0.0
        };
        Stat { mean, sd, n }
    }

    /// Standard error of the mean, sd / sqrt(n).
    pub fn se(&self) -> f64 {
        self.sd / (self.n.max(1) as f64).sqrt()
    }

    /// The mean and sd, as files write them.
    pub fn mean_sd(&self) -> MeanSd {
        MeanSd { mean: self.mean, sd: self.sd }
    }
}

/// A mean and its sample sd, the way `summary.json` writes them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
}

/// Mean and sample sd of `v` ([`Stat::of`]).
pub fn mean_sd(v: &[f64]) -> MeanSd {
    Stat::of(v).mean_sd()
}

/// Mean and sample sd across repeats at each step: `columns[r][t]` gives
/// `(mean[t], sd[t])`, each computed as [`Stat::of`] the values
/// `columns[..][t]` (every column as long as the first).
pub fn across(columns: &[&[f64]]) -> (Vec<f64>, Vec<f64>) {
    let steps = columns.first().map_or(0, |c| c.len());
    let mut value = Vec::with_capacity(columns.len());
    let (mut mean, mut sd) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    for t in 0..steps {
        value.clear();
        value.extend(columns.iter().map(|c| c[t]));
        let s = Stat::of(&value);
        mean.push(s.mean);
        sd.push(s.sd);
    }
    (mean, sd)
}

/// The steady-state window of a run of `steps` steps: states
/// `steps / 2 ..= steps`, the second half (the window of `summary.json`).
pub fn steady_window(steps: u64) -> (u64, u64) {
    (steps / 2, steps)
}

/// Mean of `v` over indices `from..=to` (clipped to `v`; NaN when empty).
pub fn window_mean(v: &[f64], from: usize, to: usize) -> f64 {
    let to = to.min(v.len().saturating_sub(1));
    if from > to || v.is_empty() {
        return f64::NAN;
    }
    v[from..=to].iter().sum::<f64>() / (to - from + 1) as f64
}

/// Width of the trailing moving mean of the time-course readings
/// (reaching, settling, overshoot): 50 steps, 2.5 % of the paper's
/// 2000-step runs.
pub const MOVING_WINDOW: usize = 50;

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

/// The first step from which the [`MOVING_WINDOW`]-step trailing mean of
/// `v` stays within `band` of `target` to the end of the series (`None`:
/// it ends outside).
pub fn settling_step(v: &[f64], target: f64, band: f64) -> Option<usize> {
    let mm = moving_mean(v, MOVING_WINDOW);
    let inside = |m: &Option<f64>| m.is_some_and(|m| (m - target).abs() <= band);
    match mm.iter().rposition(|m| !inside(m)) {
        None => Some(0),
        Some(i) if i + 1 < mm.len() => Some(i + 1),
        Some(_) => None,
    }
}

/// The relative half-width of the settling band: the claims table's 10 %
/// rule ("settles" = stays within 10 % of the steady value).
pub const SETTLING_TOLERANCE: f64 = 0.1;

/// The noise half-width of the settling band, in standard errors of the
/// mean curve.
pub const SETTLING_Z: f64 = 3.0;

/// The rule of [`settling`], in words (`summary.json` writes it).
pub const SETTLING_RULE: &str = "first step from which the 50-step trailing mean of the mean curve across \
     repeats stays within max(10 % of its steady value, 3 standard errors of the mean curve) of the steady \
     value (its mean over the averaging window) to the end of the run; settled = that step <= window_start";

/// Whether a mean curve has settled before its averaging window
/// ([`settling`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settling {
    /// The settling step (`None`: the trailing mean ends outside its band).
    pub step: Option<u64>,
    /// The first step of the averaging window.
    pub window_start: u64,
    /// The band's half-width.
    pub band: f64,
}

impl Settling {
    /// Settled no later than the averaging window starts.
    pub fn settled(&self) -> bool {
        self.step.is_some_and(|s| s <= self.window_start)
    }
}

/// The settling diagnostic of a count: `mean[t]` and `sd[t]` are its mean
/// and sd across `repeats` repeats at step t ([`across`]), `window` the
/// averaging window (indices, inclusive). The steady value x is the mean
/// of `mean` over the window; the band is
/// max([`SETTLING_TOLERANCE`] |x|, [`SETTLING_Z`] se), se the window's
/// average of sd\[t\] / sqrt(repeats) (so a count near 0 is not held to a
/// band narrower than the noise of its own mean curve); the step is
/// [`settling_step`] of `mean` in that band ([`SETTLING_RULE`]).
pub fn settling(mean: &[f64], sd: &[f64], repeats: usize, window: (usize, usize)) -> Settling {
    let (from, to) = window;
    let steady = window_mean(mean, from, to);
    let se = window_mean(sd, from, to) / (repeats.max(1) as f64).sqrt();
    let band = (SETTLING_TOLERANCE * steady.abs()).max(SETTLING_Z * se);
    Settling { step: settling_step(mean, steady, band).map(|s| s as u64), window_start: from as u64, band }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_by_hand() {
        // 1, 2, 4: mean 7/3, ss = 16/9 + 1/9 + 25/9 = 42/9, sd = sqrt(21/9).
        let s = Stat::of(&[1.0, 2.0, 4.0]);
        assert_eq!(s.n, 3);
        assert!((s.mean - 7.0 / 3.0).abs() < 1e-15);
        assert!((s.sd - (21.0f64 / 9.0).sqrt()).abs() < 1e-15);
        assert!((s.se() - s.sd / 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(Stat::of(&[5.0]).sd, 0.0);
        assert!(Stat::of(&[]).mean.is_nan());
    }

    #[test]
    fn across_is_stat_of_each_step() {
        let a = [0.0, 1.0, 2.0];
        let b = [2.0, 1.0, 6.0];
        let (mean, sd) = across(&[&a, &b]);
        assert_eq!(mean, vec![1.0, 1.0, 4.0]);
        assert_eq!(sd[1], 0.0);
        assert!((sd[0] - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(across(&[]), (vec![], vec![]));
    }

    #[test]
    fn windows() {
        assert_eq!(steady_window(2000), (1000, 2000));
        assert_eq!(steady_window(3), (1, 3));
        assert_eq!(window_mean(&[1.0, 2.0, 3.0, 6.0], 1, 3), 11.0 / 3.0);
        assert_eq!(window_mean(&[1.0, 2.0], 1, 9), 2.0);
        assert!(window_mean(&[1.0], 2, 3).is_nan());
    }

    #[test]
    fn moving_mean_is_trailing() {
        let m = moving_mean(&[1.0, 2.0, 3.0, 4.0], 2);
        assert_eq!(m, vec![None, Some(1.5), Some(2.5), Some(3.5)]);
        assert_eq!(moving_mean(&[2.0], 1), vec![Some(2.0)]);
    }

    #[test]
    fn settling_of_a_ramp_by_hand() {
        // A ramp 0 -> 20 over steps 0..=100, then 20 to step 400; steady 20,
        // band 2. The 50-step mean at step 117 is (0.2 (68 + ... + 100) +
        // 17 x 20) / 50 = 17.888, at 118 (0.2 (69 + ... + 100) + 18 x 20) /
        // 50 = 18.016: it settles at 118.
        let v: Vec<f64> = (0..=400).map(|i| 20.0 * (i.min(100) as f64) / 100.0).collect();
        let sd = vec![0.0; v.len()];
        let s = settling(&v, &sd, 4, (200, 400));
        assert_eq!(s.step, Some(118));
        assert_eq!(s.window_start, 200);
        assert!(s.settled());
        assert!((s.band - 2.0).abs() < 1e-12);
        // Noise widens the band: sd 40 over 4 repeats is se 20, band 60,
        // which the whole curve is inside of from the first full mean on.
        let wide = settling(&v, &vec![40.0; v.len()], 4, (200, 400));
        assert_eq!((wide.band, wide.step), (60.0, Some(49)));
        // A curve that ramps through its window has not settled.
        let late: Vec<f64> = (0..=400).map(|i| i as f64).collect();
        let l = settling(&late, &sd, 4, (200, 400));
        assert!(!l.settled(), "{l:?}");
        assert_eq!(settling_step(&[0.0; 60], 20.0, 2.0), None);
    }
}
