//! Summary statistics of repeated runs, defined once for every layer:
//! mean and sample sd across repeats ([`Stat`], [`across`]), and the
//! steady-state window of a run ([`steady_window`], [`window_mean`]).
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
}
