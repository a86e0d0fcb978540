//! The Lyapunov function of Section III and a monitor for any trajectory.
//!
//! For a target distribution $\bar x$ (every $\bar x_i > 0$), Eq 8 is
//! $$V(x) = \sum_{i=1}^M \frac{\bar x_i}{2}\Bigl(1 - \frac{x_i}{\bar x_i}\Bigr)^2
//!        = \sum_i \frac{(x_i - \bar x_i)^2}{2\,\bar x_i},$$
//! half the $\chi^2$ distance from $\bar x$ to $x$, and Eq 9 its rate of
//! change along $\dot x$:
//! $$\dot V = \sum_i \frac{x_i - \bar x_i}{\bar x_i}\,\dot x_i .$$
//! The [`LyapunovMonitor`] is an observer: it reads states, changes
//! nothing, and reports whether V was non-increasing (within a stated
//! tolerance), its largest rise and when, and since when it stays below a
//! given epsilon.

use crate::error::{MacroError, Result};
use crate::rates::RateMatrix;
use crate::solve::{Trajectory, DISTRIBUTION_TOLERANCE};
use serde::{Deserialize, Serialize};

/// A validated Lyapunov target $\bar x$: M fractions, each > 0 (Eq 8
/// divides by them), summing to 1 within [`DISTRIBUTION_TOLERANCE`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<f64>", into = "Vec<f64>")]
pub struct Target(Vec<f64>);

impl Target {
    /// Checks and wraps $\bar x$.
    pub fn new(x_bar: Vec<f64>) -> Result<Self> {
        if x_bar.is_empty() {
            return Err(MacroError::NoTasks);
        }
        if let Some((index, &value)) = x_bar.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
            return Err(MacroError::TargetNotPositive { index, value });
        }
        let sum: f64 = x_bar.iter().sum();
        if (sum - 1.0).abs() > DISTRIBUTION_TOLERANCE {
            return Err(MacroError::NotADistribution {
                what: "target",
                sum,
                tolerance: DISTRIBUTION_TOLERANCE,
            });
        }
        Ok(Self(x_bar))
    }

    /// $\bar x$.
    pub fn x_bar(&self) -> &[f64] {
        &self.0
    }

    /// The number of tasks M.
    pub fn m(&self) -> usize {
        self.0.len()
    }

    fn check(&self, what: &'static str, len: usize) -> Result<()> {
        if len != self.m() {
            return Err(MacroError::DimensionMismatch { what, expected: self.m(), found: len });
        }
        Ok(())
    }
}

impl TryFrom<Vec<f64>> for Target {
    type Error = MacroError;
    fn try_from(v: Vec<f64>) -> Result<Self> {
        Self::new(v)
    }
}

impl From<Target> for Vec<f64> {
    fn from(t: Target) -> Self {
        t.0
    }
}

/// $V(x)$ of Eq 8. `x` must have M entries (checked by the callers that
/// take untrusted input; here a shorter `x` is a bug and panics).
pub fn v(x: &[f64], target: &Target) -> f64 {
    assert_eq!(x.len(), target.m(), "V: x and x_bar differ in size");
    x.iter().zip(target.x_bar()).map(|(x, xb)| (x - xb) * (x - xb) / (2.0 * xb)).sum()
}

/// $\dot V$ of Eq 9 (first line) for a given $\dot x$.
pub fn dv_dt(x: &[f64], dx_dt: &[f64], target: &Target) -> f64 {
    assert!(x.len() == target.m() && dx_dt.len() == target.m(), "dV/dt: sizes differ");
    x.iter().zip(dx_dt).zip(target.x_bar()).map(|((x, dx), xb)| (x - xb) / xb * dx).sum()
}

/// $\dot V$ along the macro model, $\dot x = K x$ (Eq 9, second line).
pub fn dv_dt_macro(k: &RateMatrix, x: &[f64], target: &Target) -> f64 {
    dv_dt(x, &k.apply(x), target)
}

/// One term of Eq 10's double sum, for the edge $(i, j)$:
/// $\bigl(x_j/\bar x_j - x_i/\bar x_i\bigr)\,k_{ij}\,(x_i - \bar x_i)$.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Eq10Term {
    /// Task i.
    pub from: usize,
    /// Task j.
    pub to: usize,
    /// The term's value.
    pub value: f64,
}

/// The terms of Eq 10 over the edges of K's graph. Their sum equals $\dot V$
/// when Eq 7 (detailed balance with $\bar x$) holds or $\bar x$ is K's
/// equilibrium ($K \bar x = 0$, Eq 7 or not: MODEL.md §6 gives the
/// algebra); off both it can differ; Eq 11 asks each
/// term to be negative, which is sufficient but, for M >= 3, not what
/// happens (see MODEL.md §3: the sum is
/// $-\sum_{i<j} k_{ij}\bar x_i (x_i/\bar x_i - x_j/\bar x_j)^2$ while single
/// terms can be positive).
pub fn eq10_terms(k: &RateMatrix, x: &[f64], target: &Target) -> Vec<Eq10Term> {
    let xb = target.x_bar();
    edge_terms(k, |i, j| (x[j] / xb[j] - x[i] / xb[i]) * k.rate(i, j) * (x[i] - xb[i]))
}

/// `value(i, j)` for every edge of K's graph, in the graph's order.
fn edge_terms(k: &RateMatrix, value: impl Fn(usize, usize) -> f64) -> Vec<Eq10Term> {
    k.graph().edges().into_iter().map(|(i, j)| Eq10Term { from: i, to: j, value: value(i, j) }).collect()
}

/// The terms of Eq 14 as printed, per edge $(i, j)$:
/// $$\Bigl(\frac{1 - \sum_{k \ne i} x_k}{1 - \sum_{k \ne i} \bar x_k} -
///   \frac{x_i}{\bar x_i}\Bigr)\,k_{ij}\,(x_i - \bar x_i).$$
/// Under Eq 12 ($\sum x = \sum \bar x = 1$) the first ratio *is*
/// $x_i/\bar x_i$, so every term vanishes: the printed condition "< 0" can
/// never hold (MODEL.md §3). The two-group reduction the text describes is
/// [`eq14_two_group_terms`]. A ratio 0/0 (task i alone, M = 1) is taken as 0.
pub fn eq14_terms(k: &RateMatrix, x: &[f64], target: &Target) -> Vec<Eq10Term> {
    let xb = target.x_bar();
    let (sum_x, sum_xb): (f64, f64) = (x.iter().sum(), xb.iter().sum());
    edge_terms(k, |i, j| {
        let (rest, rest_bar) = (1.0 - (sum_x - x[i]), 1.0 - (sum_xb - xb[i]));
        let ratio = if rest_bar == 0.0 { 0.0 } else { rest / rest_bar };
        (ratio - x[i] / xb[i]) * k.rate(i, j) * (x[i] - xb[i])
    })
}

/// Eq 14 read as the text around it explains it, "task assignment is
/// regulated between the robots performing task i and the other robots":
/// task i against the lumped rest, as in Eq 13,
/// $$\Bigl(\frac{1 - x_i}{1 - \bar x_i} - \frac{x_i}{\bar x_i}\Bigr)
///   \,k_{ij}\,(x_i - \bar x_i) \le 0 .$$
/// Each term is non-positive by Eq 13's argument, whatever K and
/// $\bar x$ are; their sum is not $\dot V$ for M >= 3, so it proves nothing
/// about V (the claims tests show V rising while every term is negative).
pub fn eq14_two_group_terms(k: &RateMatrix, x: &[f64], target: &Target) -> Vec<Eq10Term> {
    let xb = target.x_bar();
    edge_terms(k, |i, j| ((1.0 - x[i]) / (1.0 - xb[i]) - x[i] / xb[i]) * k.rate(i, j) * (x[i] - xb[i]))
}

/// forager's identity for $\dot V$ when $\bar x$ is stationary for K
/// ($K\bar x = 0$), with no detailed balance needed:
/// $$\dot V = -\tfrac12 \sum_{(i,j) \in E} k_{ij}\,\bar x_i
///   \Bigl(\frac{x_i}{\bar x_i} - \frac{x_j}{\bar x_j}\Bigr)^2 \le 0 .$$
/// (Write $f_i = x_i/\bar x_i - 1$; stationarity, inflow = outflow at every
/// task, turns Eq 9 into this sum of squares.) Under Eq 7 the two
/// directions of a pair carry equal weight and it equals the symmetrised
/// Eq 10. This function returns the right-hand side; it equals
/// [`dv_dt_macro`] only when `target` is K's stationary distribution.
pub fn dissipation(k: &RateMatrix, x: &[f64], target: &Target) -> f64 {
    let xb = target.x_bar();
    let sum: f64 = k
        .graph()
        .edges()
        .into_iter()
        .map(|(i, j)| {
            let d = x[i] / xb[i] - x[j] / xb[j];
            k.rate(i, j) * xb[i] * d * d
        })
        .sum();
    -0.5 * sum
}

/// What counts as "V did not increase" and "V is small".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonitorOptions {
    /// A rise of V above its running minimum larger than this breaks
    /// monotonicity (>= 0).
    pub tolerance: f64,
    /// The level for [`LyapunovReport::time_below_epsilon`] (> 0).
    pub epsilon: f64,
}

impl MonitorOptions {
    /// Checked options.
    pub fn new(tolerance: f64, epsilon: f64) -> Result<Self> {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(MacroError::InvalidParameter {
                name: "tolerance",
                value: tolerance,
                allowed: "must be finite and >= 0",
            });
        }
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(MacroError::InvalidParameter {
                name: "epsilon",
                value: epsilon,
                allowed: "must be finite and > 0",
            });
        }
        Ok(Self { tolerance, epsilon })
    }
}

/// The verdict on one V(t) series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LyapunovReport {
    /// Whether V never rose above its running minimum by more than the
    /// tolerance.
    pub monotone: bool,
    /// The largest rise $\max_n \bigl(V(t_n) - \min_{m \le n} V(t_m)\bigr)$.
    pub max_increase: f64,
    /// When the rise started: the time of that running minimum.
    pub max_increase_from: Option<f64>,
    /// When the rise peaked.
    pub max_increase_at: Option<f64>,
    /// V at the first sample.
    pub initial: f64,
    /// V at the last sample.
    #[serde(rename = "final")]
    pub final_value: f64,
    /// The first sample time from which V stays below epsilon to the end
    /// (`None` if V ends at or above epsilon).
    pub time_below_epsilon: Option<f64>,
    /// The largest $\dot V$ observed, when rates were given.
    pub max_dv_dt: Option<f64>,
    /// When it was observed.
    pub max_dv_dt_at: Option<f64>,
    /// The tolerance used.
    pub tolerance: f64,
    /// The epsilon used.
    pub epsilon: f64,
    /// The number of samples.
    pub samples: usize,
}

/// An observer of V(t): feed it states in time order, read the report.
#[derive(Debug, Clone)]
pub struct LyapunovMonitor {
    target: Target,
    options: MonitorOptions,
    samples: usize,
    initial: f64,
    last: f64,
    running_min: (f64, f64),
    max_rise: (f64, Option<f64>, Option<f64>),
    below_since: Option<f64>,
    max_dv_dt: Option<(f64, f64)>,
}

impl LyapunovMonitor {
    /// A monitor against `target`.
    pub fn new(target: Target, options: MonitorOptions) -> Self {
        Self {
            target,
            options,
            samples: 0,
            initial: f64::NAN,
            last: f64::NAN,
            running_min: (f64::INFINITY, f64::NAN),
            max_rise: (0.0, None, None),
            below_since: None,
            max_dv_dt: None,
        }
    }

    /// The target.
    pub fn target(&self) -> &Target {
        &self.target
    }

    /// Observes the state `x` at time `t`; returns $V(x)$.
    pub fn observe(&mut self, t: f64, x: &[f64]) -> Result<f64> {
        self.target.check("x", x.len())?;
        let value = v(x, &self.target);
        self.observe_v(t, value);
        Ok(value)
    }

    /// Observes `x` and its rate of change; returns $(V, \dot V)$.
    pub fn observe_with_rate(&mut self, t: f64, x: &[f64], dx_dt: &[f64]) -> Result<(f64, f64)> {
        self.target.check("dx/dt", dx_dt.len())?;
        let value = self.observe(t, x)?;
        let rate = dv_dt(x, dx_dt, &self.target);
        if self.max_dv_dt.is_none_or(|(m, _)| rate > m) {
            self.max_dv_dt = Some((rate, t));
        }
        Ok((value, rate))
    }

    /// Observes an already computed value of V (e.g. a smoothed one).
    pub fn observe_v(&mut self, t: f64, value: f64) {
        if self.samples == 0 {
            self.initial = value;
        }
        self.samples += 1;
        self.last = value;
        if value < self.running_min.0 {
            self.running_min = (value, t);
        }
        let rise = value - self.running_min.0;
        if rise > self.max_rise.0 {
            self.max_rise = (rise, Some(self.running_min.1), Some(t));
        }
        if value < self.options.epsilon {
            self.below_since.get_or_insert(t);
        } else {
            self.below_since = None;
        }
    }

    /// The verdict so far.
    pub fn report(&self) -> LyapunovReport {
        LyapunovReport {
            monotone: self.max_rise.0 <= self.options.tolerance,
            max_increase: self.max_rise.0,
            max_increase_from: self.max_rise.1,
            max_increase_at: self.max_rise.2,
            initial: self.initial,
            final_value: self.last,
            time_below_epsilon: self.below_since,
            max_dv_dt: self.max_dv_dt.map(|p| p.0),
            max_dv_dt_at: self.max_dv_dt.map(|p| p.1),
            tolerance: self.options.tolerance,
            epsilon: self.options.epsilon,
            samples: self.samples,
        }
    }
}

/// V and $\dot V$ along a trajectory, with the monitor's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LyapunovSeries {
    /// $V(t_n)$ (Eq 8).
    pub v: Vec<f64>,
    /// $\dot V(t_n)$ (Eq 9).
    pub dv_dt: Vec<f64>,
    /// The verdict.
    pub report: LyapunovReport,
}

/// V(t) and the exact $\dot V = \sum_i (x_i - \bar x_i)/\bar x_i\,(Kx)_i$
/// along a macro trajectory of K.
pub fn monitor_macro(
    k: &RateMatrix,
    trajectory: &Trajectory,
    target: &Target,
    options: MonitorOptions,
) -> Result<LyapunovSeries> {
    target.check("the trajectory's states", trajectory.m())?;
    if k.m() != target.m() {
        return Err(MacroError::DimensionMismatch { what: "K", expected: target.m(), found: k.m() });
    }
    let mut monitor = LyapunovMonitor::new(target.clone(), options);
    let (mut vs, mut rates) = (Vec::with_capacity(trajectory.len()), Vec::with_capacity(trajectory.len()));
    for (t, x) in trajectory.t.iter().zip(&trajectory.x) {
        let (value, rate) = monitor.observe_with_rate(*t, x, &k.apply(x))?;
        vs.push(value);
        rates.push(rate);
    }
    Ok(LyapunovSeries { v: vs, dv_dt: rates, report: monitor.report() })
}

/// How the monitor of a noisy series treats the noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MicroOptions {
    /// Width (samples) of the centred moving average applied to V before
    /// the monotonicity test; 1 = no smoothing.
    pub window: usize,
    /// The allowed rise of the smoothed V; `None` = [`auto_tolerance`].
    pub tolerance: Option<f64>,
    /// The level for the time below epsilon (on the smoothed V).
    pub epsilon: f64,
}

/// V(t) of a measured (micro) series of fractions: raw, smoothed, the
/// finite-difference $\dot V$, and the verdict on the smoothed series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MicroLyapunov {
    /// $V(t_n)$ of the raw fractions.
    pub v_raw: Vec<f64>,
    /// The centred moving average of `v_raw`.
    pub v_smoothed: Vec<f64>,
    /// Eq 9 with $\dot x$ from central differences of the raw fractions.
    pub dv_dt: Vec<f64>,
    /// The robust noise level of V: 1.4826 x median |V_raw - V_smoothed|.
    pub noise_sd: f64,
    /// Whether the tolerance was given or derived by [`auto_tolerance`].
    pub tolerance_auto: bool,
    /// The verdict on `v_smoothed`.
    pub report: LyapunovReport,
}

/// The default allowed rise for a smoothed micro V:
/// $6\,\sigma/\sqrt{w}$, six standard errors of a w-sample mean of noise
/// with robust standard deviation $\sigma$ (`noise_sd`). A running-minimum
/// rise of a stationary smoothed noise over a few dozen independent windows
/// is about 4-5 standard errors, so 6 flags only rises that noise alone
/// rarely makes.
pub fn auto_tolerance(noise_sd: f64, window: usize) -> f64 {
    6.0 * noise_sd / (window.max(1) as f64).sqrt()
}

/// Runs the monitor on a measured series (Section V's fractions, or any
/// micro run), against `target`.
pub fn monitor_micro(series: &Trajectory, target: &Target, options: MicroOptions) -> Result<MicroLyapunov> {
    target.check("the series' states", series.m())?;
    if options.window == 0 {
        return Err(MacroError::InvalidParameter {
            name: "window",
            value: 0.0,
            allowed: "the moving-average window must be >= 1 sample",
        });
    }
    let v_raw: Vec<f64> = series.x.iter().map(|x| v(x, target)).collect();
    let v_smoothed = moving_average(&v_raw, options.window);
    let residuals: Vec<f64> = v_raw.iter().zip(&v_smoothed).map(|(r, s)| (r - s).abs()).collect();
    let noise_sd = 1.4826 * median(residuals);
    let tolerance_auto = options.tolerance.is_none();
    let tolerance = options.tolerance.unwrap_or_else(|| auto_tolerance(noise_sd, options.window));
    let mut monitor = LyapunovMonitor::new(target.clone(), MonitorOptions::new(tolerance, options.epsilon)?);
    for (t, value) in series.t.iter().zip(&v_smoothed) {
        monitor.observe_v(*t, *value);
    }
    let rates = central_differences(series);
    let dv: Vec<f64> = series.x.iter().zip(&rates).map(|(x, dx)| dv_dt(x, dx, target)).collect();
    Ok(MicroLyapunov { v_raw, v_smoothed, dv_dt: dv, noise_sd, tolerance_auto, report: monitor.report() })
}

/// A pointwise noise band for V of a measured series, and the rise of V
/// that the band cannot explain.
///
/// With standard errors $s_i(t)$ of the fractions (e.g. the across-repeat
/// sd over $\sqrt{R}$), each $x_i(t)$ lies in $[x_i - z s_i, x_i + z s_i]$;
/// $V_{lo}(t)$ and $V_{hi}(t)$ are the smallest and largest Eq 8 terms over
/// those intervals, summed (each moving-averaged over `window`; 1 keeps the
/// band pointwise, which avoids smearing a steep transient into it). V has
/// risen beyond its noise if for some $s < t$ the band at $t$ lies wholly
/// above the band at $s$: `significant_increase` =
/// $\max_t \bigl(V_{lo}(t) - \min_{s \le t} V_{hi}(s)\bigr)^+$. Unlike a
/// single tolerance this needs no assumption that the noise is
/// uncorrelated in time (task fractions of a micro run are strongly
/// autocorrelated) and scales with the level of V.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoiseBand {
    /// The band half-width in standard errors.
    pub z: f64,
    /// $V_{lo}(t)$, smoothed.
    pub v_low: Vec<f64>,
    /// $V_{hi}(t)$, smoothed.
    pub v_high: Vec<f64>,
    /// The largest rise of the band's floor above the running minimum of
    /// its ceiling (0 if none).
    pub significant_increase: f64,
    /// When the ceiling had that minimum.
    pub from: Option<f64>,
    /// When the floor was that high.
    pub at: Option<f64>,
    /// Whether V is non-increasing within its noise: no rise beyond
    /// rounding ($10^{-12}\max(1, \max V_{hi})$).
    pub monotone: bool,
}

/// The [`NoiseBand`] of a series with per-sample standard errors
/// `standard_errors[n][i]` of $x_i(t_n)$.
pub fn noise_band(
    series: &Trajectory,
    standard_errors: &[Vec<f64>],
    target: &Target,
    z: f64,
    window: usize,
) -> Result<NoiseBand> {
    target.check("the series' states", series.m())?;
    if standard_errors.len() != series.len() {
        return Err(MacroError::DimensionMismatch {
            what: "the standard errors of the series",
            expected: series.len(),
            found: standard_errors.len(),
        });
    }
    if !(z.is_finite() && z >= 0.0) {
        return Err(MacroError::InvalidParameter { name: "z", value: z, allowed: "must be finite and >= 0" });
    }
    let xb = target.x_bar();
    let (mut low, mut high) = (Vec::with_capacity(series.len()), Vec::with_capacity(series.len()));
    for (x, se) in series.x.iter().zip(standard_errors) {
        target.check("a row of standard errors", se.len())?;
        let (mut v_lo, mut v_hi) = (0.0, 0.0);
        for i in 0..xb.len() {
            let half = z * se[i].abs();
            let (a, b) = ((x[i] - half).max(0.0), (x[i] + half).min(1.0));
            let far = (a - xb[i]).abs().max((b - xb[i]).abs());
            let near = if (a..=b).contains(&xb[i]) { 0.0 } else { (a - xb[i]).abs().min((b - xb[i]).abs()) };
            v_hi += far * far / (2.0 * xb[i]);
            v_lo += near * near / (2.0 * xb[i]);
        }
        low.push(v_lo);
        high.push(v_hi);
    }
    let (v_low, v_high) = (moving_average(&low, window), moving_average(&high, window));
    let (mut ceiling_min, mut ceiling_t) = (f64::INFINITY, f64::NAN);
    let (mut rise, mut from, mut at) = (0.0_f64, None, None);
    for ((t, lo), hi) in series.t.iter().zip(&v_low).zip(&v_high) {
        if *hi < ceiling_min {
            (ceiling_min, ceiling_t) = (*hi, *t);
        }
        if lo - ceiling_min > rise {
            (rise, from, at) = (lo - ceiling_min, Some(ceiling_t), Some(*t));
        }
    }
    // Moving sums round; a rise at the level of rounding is no rise.
    let rounding = 1e-12 * v_high.iter().copied().fold(1.0, f64::max);
    let monotone = rise <= rounding;
    Ok(NoiseBand { z, v_low, v_high, significant_increase: rise, from, at, monotone })
}

/// The centred moving average over `window` samples (an even window is
/// widened by one so it is centred); near the ends the window shrinks
/// symmetrically, so the first and last values are kept as they are.
pub fn moving_average(values: &[f64], window: usize) -> Vec<f64> {
    // Direct sums, not prefix-sum differences: those round by the size of
    // the whole series' total, which shows where V is small.
    let half = window / 2;
    let n = values.len();
    (0..n)
        .map(|i| {
            let h = half.min(i).min(n - 1 - i);
            values[i - h..=i + h].iter().sum::<f64>() / (2 * h + 1) as f64
        })
        .collect()
}

/// $\dot x(t_n)$ by central differences (one-sided at the ends; zero for a
/// single sample or repeated times).
pub fn central_differences(series: &Trajectory) -> Vec<Vec<f64>> {
    let n = series.len();
    let m = series.m();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let dt = series.t[b] - series.t[a];
            (0..m).map(|c| if dt > 0.0 { (series.x[b][c] - series.x[a][c]) / dt } else { 0.0 }).collect()
        })
        .collect()
}

fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if !n.is_multiple_of(2) {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::{exact, uniform_times};

    fn target(x: &[f64]) -> Target {
        Target::new(x.to_vec()).unwrap()
    }

    #[test]
    fn v_and_dv_dt_by_hand_for_two_tasks() {
        // x_bar = (0.4, 0.6), x = (1, 0): V = 0.36/0.8 + 0.36/1.2 = 0.75.
        let tb = target(&[0.4, 0.6]);
        assert!((v(&[1.0, 0.0], &tb) - 0.75).abs() < 1e-15);
        assert_eq!(v(&[0.4, 0.6], &tb), 0.0);
        // K with k_01 = 0.3, k_10 = 0.2 at x = (1, 0): dx/dt = (-0.3, 0.3),
        // dV/dt = 1.5 * -0.3 + (-1) * 0.3 = -0.75 = -2 * gap * V (gap 0.5).
        let k = RateMatrix::from_k_rows(&[vec![-0.3, 0.2], vec![0.3, -0.2]]).unwrap();
        assert!((dv_dt_macro(&k, &[1.0, 0.0], &tb) + 0.75).abs() < 1e-15);
    }

    /// For M = 2, x_1 - x_bar_1 = c e^{-(a+b)t}, so V(t) = V(0) e^{-2(a+b)t}.
    #[test]
    fn two_task_v_decays_at_twice_the_gap() {
        let k = RateMatrix::from_k_rows(&[vec![-0.3, 0.2], vec![0.3, -0.2]]).unwrap();
        let tb = target(&[0.4, 0.6]);
        let traj = exact(&k, &[1.0, 0.0], &uniform_times(10.0, 0.1).unwrap()).unwrap().trajectory;
        let series = monitor_macro(&k, &traj, &tb, MonitorOptions::new(1e-12, 1e-3).unwrap()).unwrap();
        for ((t, value), rate) in traj.t.iter().zip(&series.v).zip(&series.dv_dt) {
            let expected = 0.75 * (-t).exp();
            assert!((value - expected).abs() < 1e-14, "t = {t}");
            assert!((rate + expected).abs() < 1e-14, "t = {t}");
        }
        let report = &series.report;
        assert!(report.monotone);
        assert_eq!(report.max_increase, 0.0);
        // V < 1e-3 once e^{-t} < 1/750, i.e. t > ln 750 = 6.62: first grid point 6.7.
        assert!((report.time_below_epsilon.unwrap() - 6.7).abs() < 1e-9, "{report:?}");
        assert!((report.initial - 0.75).abs() < 1e-15);
        assert!(report.max_dv_dt.unwrap() < 0.0);
    }

    #[test]
    fn the_monitor_reports_the_largest_rise_and_its_times() {
        let mut m = LyapunovMonitor::new(target(&[0.5, 0.5]), MonitorOptions::new(0.01, 0.2).unwrap());
        for (t, value) in
            [(0.0, 1.0), (1.0, 0.5), (2.0, 0.1), (3.0, 0.4), (4.0, 0.05), (5.0, 0.3), (6.0, 0.1)]
        {
            m.observe_v(t, value);
        }
        let r = m.report();
        assert!(!r.monotone);
        assert!((r.max_increase - 0.3).abs() < 1e-15);
        assert_eq!((r.max_increase_from, r.max_increase_at), (Some(2.0), Some(3.0)));
        assert_eq!(r.time_below_epsilon, Some(6.0));
        assert_eq!((r.initial, r.final_value, r.samples), (1.0, 0.1, 7));
        m.observe_v(7.0, 0.3);
        assert_eq!(m.report().time_below_epsilon, None);
    }

    #[test]
    fn targets_must_be_positive_distributions() {
        assert_eq!(Target::new(vec![1.0, 0.0]), Err(MacroError::TargetNotPositive { index: 1, value: 0.0 }));
        assert!(matches!(Target::new(vec![0.5, 0.6]), Err(MacroError::NotADistribution { .. })));
        assert!(Target::new(vec![0.25; 4]).is_ok());
        let json: std::result::Result<Target, _> = serde_json::from_str("[0.5, 0.0, 0.5]");
        assert!(json.is_err());
    }

    #[test]
    fn moving_average_is_centred_and_shrinks_at_the_ends() {
        let v = [0.0, 3.0, 6.0, 9.0, 12.0];
        assert_eq!(moving_average(&v, 3), vec![0.0, 3.0, 6.0, 9.0, 12.0]);
        assert_eq!(
            moving_average(&[1.0, 0.0, 1.0, 0.0, 1.0], 3),
            vec![1.0, 2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]
        );
        assert_eq!(moving_average(&[1.0, 0.0, 1.0, 0.0, 1.0], 5)[2], 0.6);
        assert_eq!(moving_average(&v, 1), v.to_vec());
        assert_eq!(moving_average(&v, 4), moving_average(&v, 5));
    }

    #[test]
    fn micro_monitor_passes_a_noisy_decay_and_flags_an_overshoot() {
        // A decaying x_1 with deterministic +-0.01 jitter: smoothed V is
        // monotone within the auto tolerance.
        let t: Vec<f64> = (0..400).map(f64::from).collect();
        let jitter = |n: usize| if n.is_multiple_of(2) { 0.01 } else { -0.01 };
        let decay: Vec<Vec<f64>> = t
            .iter()
            .enumerate()
            .map(|(n, t)| {
                let x1 = 0.4 * (1.0 - (-t / 40.0).exp()) + jitter(n) * (1.0 - (-t / 40.0).exp());
                vec![1.0 - x1, x1]
            })
            .collect();
        let series = Trajectory::new(t.clone(), decay).unwrap();
        let opts = MicroOptions { window: 21, tolerance: None, epsilon: 1e-3 };
        let r = monitor_micro(&series, &target(&[0.6, 0.4]), opts).unwrap();
        assert!(r.report.monotone, "{:?}", r.report);
        assert!(r.tolerance_auto && r.noise_sd > 0.0);
        // An overshoot to x_1 = 0.55 before settling at 0.4 breaks it.
        let overshoot: Vec<Vec<f64>> = t
            .iter()
            .map(|t| {
                let x1 = 0.4 + 0.15 * (-((t - 80.0) / 30.0).powi(2)).exp() - 0.4 * (-t / 20.0).exp();
                vec![1.0 - x1, x1]
            })
            .collect();
        let series = Trajectory::new(t, overshoot).unwrap();
        let r = monitor_micro(&series, &target(&[0.6, 0.4]), opts).unwrap();
        assert!(!r.report.monotone);
        let at = r.report.max_increase_at.unwrap();
        assert!((70.0..=90.0).contains(&at), "peak of the overshoot at {at}");
        // x_1 crosses 0.4 near t = 45 (V = 0) and peaks near t = 80 at
        // d = 0.15 - 0.4 e^{-4}, V = d^2 (1/1.2 + 1/0.8). Smoothing can only
        // lower the peak, here by less than a fifth.
        let d = 0.15 - 0.4 * (-4.0f64).exp();
        let peak = d * d * (1.0 / 1.2 + 1.0 / 0.8);
        let rise = r.report.max_increase;
        assert!(rise <= peak && rise > 0.8 * peak, "rise {rise} vs raw peak {peak}");
    }

    #[test]
    fn the_noise_band_separates_a_real_rise_from_wobble_within_the_errors() {
        let tb = target(&[0.5, 0.5]);
        let t: Vec<f64> = (0..5).map(f64::from).collect();
        // x_1 wobbles by 0.02 around the target with standard error 0.01:
        // with z = 2 the bands overlap, so no significant rise.
        let wobble = [0.5, 0.52, 0.5, 0.48, 0.52];
        let series = Trajectory::new(t.clone(), wobble.iter().map(|x| vec![1.0 - x, *x]).collect()).unwrap();
        let se = vec![vec![0.01, 0.01]; 5];
        let band = noise_band(&series, &se, &tb, 2.0, 1).unwrap();
        assert!(band.monotone && band.significant_increase == 0.0, "{band:?}");
        // By hand at x_1 = 0.52, se 0.01, z 2: interval [0.50, 0.54] holds the
        // target, so V_lo = 0; V_hi = 2 * 0.04^2 / (2 * 0.5) = 0.0032.
        assert_eq!(band.v_low[1], 0.0);
        assert!((band.v_high[1] - 0.0032).abs() < 1e-15);
        // A move away to x_1 = 0.6 after sitting on the target is significant:
        // floor at t = 4 is 2 * 0.08^2 = 0.0128, ceiling at t = 0 is 2 * 0.02^2 = 0.0008.
        let away = [0.5, 0.5, 0.5, 0.55, 0.6];
        let series = Trajectory::new(t, away.iter().map(|x| vec![1.0 - x, *x]).collect()).unwrap();
        let band = noise_band(&series, &se, &tb, 2.0, 1).unwrap();
        assert!(!band.monotone);
        assert!((band.significant_increase - (0.0128 - 0.0008)).abs() < 1e-12, "{band:?}");
        assert_eq!((band.from, band.at), (Some(0.0), Some(4.0)));
        assert!(noise_band(&series, &se[..2], &tb, 2.0, 1).is_err());
    }

    #[test]
    fn central_differences_of_a_line_are_its_slope() {
        let series =
            Trajectory::new(vec![0.0, 1.0, 3.0], vec![vec![1.0, 0.0], vec![0.9, 0.1], vec![0.7, 0.3]])
                .unwrap();
        let d = central_differences(&series);
        for row in &d {
            assert!((row[1] - 0.1).abs() < 1e-15 && (row[0] + 0.1).abs() < 1e-15, "{d:?}");
        }
    }
}
