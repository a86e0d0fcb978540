//! Solutions of the reaction-rate equation $\dot x = K(t)\,x$ (Eq 2).
//!
//! Two solvers, cross-checked in the tests:
//! - [`exact`]: $x(t) = e^{K t} x_0$ for a constant K ([`propagator`]:
//!   nalgebra's Padé exponential with column-stochastic squaring),
//!   evaluated afresh at every requested time so that errors do not
//!   accumulate;
//! - [`Stepper`]: a fixed-step integrator for a time-varying $K(t)$ (for
//!   example rates estimated from micro runs, [`PiecewiseConstant`]).
//!
//! Like diffsol's solvers they do not own the state: they take $x_0$ and
//! return a [`Solution`], the [`Trajectory`] plus [`SolveStats`].

use crate::error::{MacroError, Result};
use crate::rates::RateMatrix;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// How far from 1 the sum of given fractions may be (Eq 12).
pub const DISTRIBUTION_TOLERANCE: f64 = 1e-9;

/// Checks that `x` is a vector of M task fractions: finite, non-negative,
/// summing to 1 within [`DISTRIBUTION_TOLERANCE`] (Eq 12). Returns it
/// rescaled to sum to 1 to rounding, so that mass errors measured later are
/// the solver's own.
pub fn check_distribution(what: &'static str, x: &[f64], m: usize) -> Result<Vec<f64>> {
    if x.len() != m {
        return Err(MacroError::DimensionMismatch { what, expected: m, found: x.len() });
    }
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0)) {
        return Err(MacroError::NegativeFraction { what, index, value });
    }
    let sum: f64 = x.iter().sum();
    if (sum - 1.0).abs() > DISTRIBUTION_TOLERANCE {
        return Err(MacroError::NotADistribution { what, sum, tolerance: DISTRIBUTION_TOLERANCE });
    }
    Ok(x.iter().map(|v| v / sum).collect())
}

/// Task fractions over time: `x[n][i]` is $x_i(t_n)$.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Sample times, finite and non-decreasing.
    pub t: Vec<f64>,
    /// One vector of M fractions per sample time.
    pub x: Vec<Vec<f64>>,
}

impl Trajectory {
    /// A checked trajectory: as many states as times, at least one, all of
    /// the same size M >= 1, times finite and non-decreasing. Fractions are
    /// not required to sum to 1 (micro data may be rounded).
    pub fn new(t: Vec<f64>, x: Vec<Vec<f64>>) -> Result<Self> {
        if t.is_empty() {
            return Err(MacroError::EmptySeries);
        }
        if x.len() != t.len() {
            return Err(MacroError::DimensionMismatch {
                what: "the states of the trajectory",
                expected: t.len(),
                found: x.len(),
            });
        }
        let m = x[0].len();
        if m == 0 {
            return Err(MacroError::NoTasks);
        }
        if let Some(bad) = x.iter().find(|s| s.len() != m) {
            return Err(MacroError::DimensionMismatch {
                what: "a state of the trajectory",
                expected: m,
                found: bad.len(),
            });
        }
        for (index, &value) in t.iter().enumerate() {
            if !value.is_finite() || (index > 0 && value < t[index - 1]) {
                return Err(MacroError::BadTime { index, value });
            }
        }
        Ok(Self { t, x })
    }

    /// The number of tasks M.
    pub fn m(&self) -> usize {
        self.x.first().map_or(0, Vec::len)
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// $\max_n |\sum_i x_i(t_n) - 1|$: how far the run strays from Eq 12.
    pub fn mass_error_max(&self) -> f64 {
        self.x.iter().map(|s| (s.iter().sum::<f64>() - 1.0).abs()).fold(0.0, f64::max)
    }

    /// The smallest fraction anywhere (negative values would be unphysical).
    pub fn min_fraction(&self) -> f64 {
        self.x.iter().flatten().copied().fold(f64::INFINITY, f64::min)
    }

    /// The largest $|x_i(t_n) - y_i(t_n)|$ between two trajectories on the
    /// same times; `None` if the times or sizes differ.
    pub fn max_abs_diff(&self, other: &Trajectory) -> Option<f64> {
        if self.t != other.t || self.m() != other.m() {
            return None;
        }
        let diffs =
            self.x.iter().zip(&other.x).flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).abs()));
        Some(diffs.fold(0.0, f64::max))
    }
}

/// What a solver did, beside what it found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolveStats {
    /// Time steps taken (matrix exponentials, for [`exact`]).
    pub steps: usize,
    /// Evaluations of the rate schedule K(t).
    pub k_evaluations: usize,
    /// $\max_n |\sum_i x_i(t_n) - 1|$ (Eq 12).
    pub mass_error_max: f64,
    /// The smallest fraction on the trajectory.
    pub min_fraction: f64,
}

/// A trajectory and the solver's diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// The solution.
    pub trajectory: Trajectory,
    /// How it was obtained.
    pub stats: SolveStats,
}

impl Solution {
    fn new(trajectory: Trajectory, steps: usize, k_evaluations: usize) -> Self {
        let stats = SolveStats {
            steps,
            k_evaluations,
            mass_error_max: trajectory.mass_error_max(),
            min_fraction: trajectory.min_fraction(),
        };
        Self { trajectory, stats }
    }
}

/// The grid $t_n = n\,\Delta t$ for $n = 0, 1, \dots$ up to `t_end`, with
/// `t_end` itself as the last point (a shorter last interval when `t_end`
/// is not a multiple of `dt`). Times are computed as products, not sums.
pub fn uniform_times(t_end: f64, dt: f64) -> Result<Vec<f64>> {
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(MacroError::InvalidParameter {
            name: "t_end",
            value: t_end,
            allowed: "the end time must be finite and > 0",
        });
    }
    if !(dt.is_finite() && dt > 0.0 && dt <= t_end) {
        return Err(MacroError::InvalidParameter {
            name: "dt",
            value: dt,
            allowed: "the time step must be finite, > 0 and <= the end time",
        });
    }
    let full = (t_end / dt * (1.0 + 1e-12)).floor() as usize;
    let mut times: Vec<f64> = (0..=full).map(|n| n as f64 * dt).collect();
    let last = *times.last().expect("n = 0 is always there");
    if t_end - last > 1e-9 * dt {
        times.push(t_end);
    } else {
        *times.last_mut().expect("non-empty") = t_end;
    }
    Ok(times)
}

/// The exact solution $x(t) = e^{K t} x_0$ of Eq 2 for a constant K, at
/// each of `times` (finite, non-decreasing, >= 0). `x0` must be a
/// distribution ([`check_distribution`]).
pub fn exact(k: &RateMatrix, x0: &[f64], times: &[f64]) -> Result<Solution> {
    let x0 = DVector::from_vec(check_distribution("x0", x0, k.m())?);
    for (index, &value) in times.iter().enumerate() {
        if !(value.is_finite() && value >= 0.0) {
            return Err(MacroError::BadTime { index, value });
        }
    }
    let x: Vec<Vec<f64>> =
        times.iter().map(|&t| (propagator(k.k(), t) * &x0).iter().copied().collect()).collect();
    Ok(Solution::new(Trajectory::new(times.to_vec(), x)?, times.len(), 1))
}

/// A rate matrix that may change with time, $K(t)$.
pub trait RateSchedule {
    /// The number of tasks M (the same at every time).
    fn m(&self) -> usize;
    /// $K(t)$.
    fn at(&self, t: f64) -> Cow<'_, RateMatrix>;
}

impl RateSchedule for RateMatrix {
    fn m(&self) -> usize {
        RateMatrix::m(self)
    }
    fn at(&self, _t: f64) -> Cow<'_, RateMatrix> {
        Cow::Borrowed(self)
    }
}

/// $K(t) = K_n$ for $t \in [s_n, s_{n+1})$: rates estimated per window of a
/// micro run. Before $s_0$ the first matrix holds, after the last start the
/// last. For exact results, choose a time step that divides the windows.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseConstant {
    starts: Vec<f64>,
    ks: Vec<RateMatrix>,
}

impl PiecewiseConstant {
    /// Windows starting at `starts` (finite, strictly increasing) with rate
    /// matrices `ks` of one size.
    pub fn new(starts: Vec<f64>, ks: Vec<RateMatrix>) -> Result<Self> {
        if starts.is_empty() {
            return Err(MacroError::EmptySeries);
        }
        if ks.len() != starts.len() {
            return Err(MacroError::DimensionMismatch {
                what: "the rate matrices of the schedule",
                expected: starts.len(),
                found: ks.len(),
            });
        }
        for (index, &value) in starts.iter().enumerate() {
            if !value.is_finite() || (index > 0 && value <= starts[index - 1]) {
                return Err(MacroError::BadTime { index, value });
            }
        }
        let m = ks[0].m();
        if let Some(bad) = ks.iter().find(|k| k.m() != m) {
            return Err(MacroError::DimensionMismatch {
                what: "a rate matrix of the schedule",
                expected: m,
                found: bad.m(),
            });
        }
        Ok(Self { starts, ks })
    }
}

impl PiecewiseConstant {
    /// One window per unit step: `ks[s]` on [s, s + 1) (the per-step rates of
    /// a micro run, Eq 5).
    pub fn per_step(ks: Vec<RateMatrix>) -> Result<Self> {
        Self::new((0..ks.len()).map(|s| s as f64).collect(), ks)
    }
}

impl RateSchedule for PiecewiseConstant {
    fn m(&self) -> usize {
        self.ks[0].m()
    }
    fn at(&self, t: f64) -> Cow<'_, RateMatrix> {
        let n = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        Cow::Borrowed(&self.ks[n])
    }
}

/// $K(t)$ given by a function, e.g. an analytic test case.
#[derive(Debug, Clone)]
pub struct FnSchedule<F> {
    m: usize,
    f: F,
}

impl<F: Fn(f64) -> RateMatrix> FnSchedule<F> {
    /// A schedule over `m` tasks; `f` must return M x M matrices.
    pub fn new(m: usize, f: F) -> Self {
        Self { m, f }
    }
}

impl<F: Fn(f64) -> RateMatrix> RateSchedule for FnSchedule<F> {
    fn m(&self) -> usize {
        self.m
    }
    fn at(&self, t: f64) -> Cow<'_, RateMatrix> {
        let k = (self.f)(t);
        assert_eq!(k.m(), self.m, "FnSchedule: K(t) changed size");
        Cow::Owned(k)
    }
}

/// The one-step rule of a [`Stepper`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum StepMethod {
    /// Classical fourth-order Runge–Kutta on $\dot x = K(t) x$. Conserves
    /// mass to rounding (every stage has zero column sums).
    Rk4,
    /// $x_{n+1} = e^{K(t_n + h/2)\,h}\,x_n$: exact for a constant K and for
    /// a piecewise-constant K whose windows the steps divide, second order
    /// otherwise, and positivity preserving ($e^{Kh}$ is stochastic).
    ExponentialMidpoint,
    /// Forward Euler, $x_{n+1} = (I + h K(t_n))\,x_n$: with h = 1 the
    /// one-step reading of Eq 3 ($K_{ii} = 1 - \sum_j k_{ij}$ is the
    /// diagonal of $I + K$), under which Eq 5's per-step counts reproduce the
    /// micro mean fractions step by step. Conserves mass to rounding; stays
    /// non-negative while every $h \sum_j k_{ij} \le 1$.
    Euler,
}

/// A fixed-step integrator for $\dot x = K(t)\,x$ (Eq 2 with time-varying
/// rates, as Eq 5 makes them in the micro model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepper {
    dt: f64,
    method: StepMethod,
}

impl Stepper {
    /// A stepper with step `dt > 0`.
    pub fn new(dt: f64, method: StepMethod) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(MacroError::InvalidParameter {
                name: "dt",
                value: dt,
                allowed: "the time step must be finite and > 0",
            });
        }
        Ok(Self { dt, method })
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Integrates from $x(t_0) = x_0$ to `t_end` and returns every step
    /// (the grid of [`uniform_times`] shifted by `t0`).
    pub fn integrate(
        &self,
        schedule: &impl RateSchedule,
        x0: &[f64],
        t0: f64,
        t_end: f64,
    ) -> Result<Solution> {
        let m = schedule.m();
        let x0 = check_distribution("x0", x0, m)?;
        if !t0.is_finite() {
            return Err(MacroError::InvalidParameter {
                name: "t0",
                value: t0,
                allowed: "the start time must be finite",
            });
        }
        let times: Vec<f64> =
            uniform_times(t_end - t0, self.dt.min(t_end - t0))?.into_iter().map(|s| t0 + s).collect();
        let mut x = DVector::from_vec(x0);
        let mut states = Vec::with_capacity(times.len());
        states.push(x.iter().copied().collect());
        let mut k_evaluations = 0;
        for w in times.windows(2) {
            let (t, h) = (w[0], w[1] - w[0]);
            x = match self.method {
                StepMethod::Rk4 => {
                    let k0 = schedule.at(t);
                    let kh = schedule.at(t + 0.5 * h);
                    let k1 = schedule.at(t + h);
                    k_evaluations += 3;
                    rk4_step(k0.k(), kh.k(), k1.k(), &x, h)
                }
                StepMethod::Euler => {
                    let k0 = schedule.at(t);
                    k_evaluations += 1;
                    &x + k0.k() * &x * h
                }
                StepMethod::ExponentialMidpoint => {
                    let kh = schedule.at(t + 0.5 * h);
                    k_evaluations += 1;
                    propagator(kh.k(), h) * &x
                }
            };
            states.push(x.iter().copied().collect());
        }
        let steps = times.len() - 1;
        Ok(Solution::new(Trajectory::new(times, states)?, steps, k_evaluations))
    }
}

/// $e^{Kt}$ by scaling and squaring that keeps the propagator
/// column-stochastic, as the exact one is: $P_0 = e^{K t / 2^s}$ (Padé,
/// nalgebra) with $\|K t\|_1 / 2^s \le 1/2$, then $s$ squarings, every
/// column rescaled to sum 1 after each. Plain squaring doubles a column-sum
/// error at every step, so a stiff K over a long time (the claims tests
/// found $\|Kt\|_1 \approx 10^5$) lost Eq 12 by $3 \times 10^{-12}$; the
/// rescaling removes exactly that error, which mixing does not damp.
pub fn propagator(k: &DMatrix<f64>, t: f64) -> DMatrix<f64> {
    let norm = k.column_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max) * t.abs();
    let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let mut p = (k * (t / 2f64.powi(squarings))).exp();
    normalise_columns(&mut p);
    for _ in 0..squarings {
        p = &p * &p;
        normalise_columns(&mut p);
    }
    p
}

fn normalise_columns(p: &mut DMatrix<f64>) {
    for mut column in p.column_iter_mut() {
        let sum: f64 = column.iter().sum();
        if sum != 0.0 {
            column /= sum;
        }
    }
}

fn rk4_step(
    k0: &DMatrix<f64>,
    kh: &DMatrix<f64>,
    k1: &DMatrix<f64>,
    x: &DVector<f64>,
    h: f64,
) -> DVector<f64> {
    let s1 = k0 * x;
    let s2 = kh * (x + &s1 * (0.5 * h));
    let s3 = kh * (x + &s2 * (0.5 * h));
    let s4 = k1 * (x + &s3 * h);
    x + (s1 + s2 * 2.0 + s3 * 2.0 + s4) * (h / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::TransitionGraph;
    use crate::rates::Rate;

    fn two_task(a: f64, b: f64) -> RateMatrix {
        RateMatrix::from_rates(
            TransitionGraph::complete(2).unwrap(),
            &[Rate { from: 0, to: 1, value: a }, Rate { from: 1, to: 0, value: b }],
        )
        .unwrap()
    }

    /// For two tasks with k_01 = a, k_10 = b:
    /// x_1(t) = b_ratio + (x_1(0) - b_ratio) e^{-(a+b)t}, b_ratio = a/(a+b).
    fn closed_form_x1(a: f64, b: f64, x1_0: f64, t: f64) -> f64 {
        let x1_bar = a / (a + b);
        x1_bar + (x1_0 - x1_bar) * (-(a + b) * t).exp()
    }

    #[test]
    fn exact_matches_the_two_task_closed_form() {
        let (a, b) = (0.3, 0.2);
        let k = two_task(a, b);
        let times = uniform_times(20.0, 0.5).unwrap();
        let sol = exact(&k, &[1.0, 0.0], &times).unwrap();
        for (t, x) in sol.trajectory.t.iter().zip(&sol.trajectory.x) {
            let x1 = closed_form_x1(a, b, 0.0, *t);
            assert!((x[1] - x1).abs() < 1e-14, "t = {t}: {} vs {x1}", x[1]);
            assert!((x[0] - (1.0 - x1)).abs() < 1e-14);
        }
        // Hand value: t = 2, x_1 = 0.6 (1 - e^{-1}) = 0.379272335297...
        let x_at_2 = &sol.trajectory.x[4];
        assert!((x_at_2[1] - 0.379_272_335_297_134_6).abs() < 1e-12);
        assert!(sol.stats.mass_error_max <= 1e-15);
    }

    #[test]
    fn euler_is_the_one_step_chain_and_reads_each_window_at_its_start() {
        // Constant K, h = 1: x1 = (0.9, 0.1), x2 = x1 + K x1 = (0.83, 0.17).
        let k = two_task(0.1, 0.2);
        let sol = Stepper::new(1.0, StepMethod::Euler).unwrap().integrate(&k, &[1.0, 0.0], 0.0, 2.0).unwrap();
        let want = [[1.0, 0.0], [0.9, 0.1], [0.83, 0.17]];
        for (x, w) in sol.trajectory.x.iter().zip(want) {
            assert!((x[0] - w[0]).abs() < 1e-15 && (x[1] - w[1]).abs() < 1e-15, "{x:?} vs {w:?}");
        }
        assert_eq!(sol.stats.k_evaluations, 2);
        // Windows [0, 1) and [1, 2): the step from t = 1 uses the second.
        let schedule =
            PiecewiseConstant::new(vec![0.0, 1.0], vec![two_task(0.5, 0.0), two_task(0.0, 1.0)]).unwrap();
        let sol = Stepper::new(1.0, StepMethod::Euler)
            .unwrap()
            .integrate(&schedule, &[1.0, 0.0], 0.0, 2.0)
            .unwrap();
        assert_eq!(sol.trajectory.x[1], vec![0.5, 0.5]);
        assert_eq!(sol.trajectory.x[2], vec![1.0, 0.0]);
    }

    #[test]
    fn rk4_and_exponential_midpoint_agree_with_exact_for_constant_k() {
        for m in [2usize, 3, 5] {
            let rates: Vec<Rate> = (0..m)
                .flat_map(|i| {
                    (0..m).filter(move |&j| j != i).map(move |j| Rate {
                        from: i,
                        to: j,
                        value: 0.1 + 0.07 * ((3 * i + 5 * j) % 7) as f64,
                    })
                })
                .collect();
            let k = RateMatrix::from_rates(TransitionGraph::complete(m).unwrap(), &rates).unwrap();
            let mut x0 = vec![0.0; m];
            x0[0] = 1.0;
            let exact_sol = exact(&k, &x0, &uniform_times(10.0, 0.01).unwrap()).unwrap();
            // RK4's global error is O(h^4); the exponential step is exact for constant K.
            for (method, tol) in [(StepMethod::Rk4, 1e-9), (StepMethod::ExponentialMidpoint, 1e-12)] {
                let sol = Stepper::new(0.01, method).unwrap().integrate(&k, &x0, 0.0, 10.0).unwrap();
                let diff = sol.trajectory.max_abs_diff(&exact_sol.trajectory).unwrap();
                assert!(diff < tol, "M = {m}, {method:?}: {diff:e}");
                assert!(sol.stats.mass_error_max < 1e-12, "{:e}", sol.stats.mass_error_max);
                assert_eq!(sol.stats.steps, 1000);
            }
        }
    }

    /// K(t) = a(t) K_1 commutes with itself at all times, so
    /// x(t) = exp(A(t) K_1) x_0 with A(t) = \int_0^t a. Here a = 1 + sin t/2.
    #[test]
    fn the_stepper_solves_a_time_varying_k_with_a_known_solution() {
        let k1 = two_task(0.4, 0.1);
        let schedule = FnSchedule::new(2, |t: f64| k1.scaled(1.0 + 0.5 * t.sin()).unwrap());
        let a_integral = |t: f64| t + 0.5 * (1.0 - t.cos());
        let x0 = [0.2, 0.8];
        for (method, dt, tol) in
            [(StepMethod::Rk4, 0.05, 1e-8), (StepMethod::ExponentialMidpoint, 0.01, 1e-5)]
        {
            let sol = Stepper::new(dt, method).unwrap().integrate(&schedule, &x0, 0.0, 8.0).unwrap();
            for (t, x) in sol.trajectory.t.iter().zip(&sol.trajectory.x) {
                let x1 = closed_form_x1(0.4, 0.1, 0.8, a_integral(*t));
                assert!((x[1] - x1).abs() < tol, "{method:?} t = {t}: {:e}", (x[1] - x1).abs());
            }
        }
    }

    #[test]
    fn piecewise_constant_rates_are_exact_with_aligned_exponential_steps() {
        let (ka, kb) = (two_task(0.5, 0.5), two_task(0.1, 0.9));
        let schedule = PiecewiseConstant::new(vec![0.0, 2.0], vec![ka.clone(), kb.clone()]).unwrap();
        assert_eq!(schedule.at(1.999).as_ref(), &ka);
        assert_eq!(schedule.at(2.0).as_ref(), &kb);
        assert_eq!(schedule.at(-1.0).as_ref(), &ka);
        let sol = Stepper::new(0.25, StepMethod::ExponentialMidpoint)
            .unwrap()
            .integrate(&schedule, &[1.0, 0.0], 0.0, 5.0)
            .unwrap();
        let x_at_2 = closed_form_x1(0.5, 0.5, 0.0, 2.0);
        let expected = closed_form_x1(0.1, 0.9, x_at_2, 3.0);
        let last = sol.trajectory.x.last().unwrap();
        assert!((last[1] - expected).abs() < 1e-14, "{} vs {expected}", last[1]);
        assert!(PiecewiseConstant::new(vec![0.0, 0.0], vec![ka.clone(), kb]).is_err());
        assert!(PiecewiseConstant::new(vec![0.0, 1.0], vec![ka]).is_err());
    }

    /// Found by the claims proptest: a reversible 5-task chain with rates
    /// from 0.014 to 222 sampled to t = 8 / gap, where plain scaling and
    /// squaring broke Eq 12 by 2.6e-12.
    #[test]
    fn exact_keeps_mass_for_a_stiff_k_over_a_long_horizon() {
        let (a, b, c, d) = (0.014412488766842521, 0.23828481289503303, 20.53321759689644, 201.54892347927296);
        let k = RateMatrix::from_k_rows(&[
            vec![-a, b, 0.0, 0.0, 0.0],
            vec![a, -(b + c), c, 0.0, 0.0],
            vec![0.0, c, -(c + d), d, 0.0],
            vec![0.0, 0.0, d, -(c + d), c],
            vec![0.0, 0.0, 0.0, c, -c],
        ])
        .unwrap();
        let t_end = 8.0 / 0.0140;
        let times: Vec<f64> = (0..60).map(|n| t_end * f64::from(n) / 59.0).collect();
        let x0 = [0.0, 0.0, 0.0, 0.0, 1.0];
        let sol = exact(&k, &x0, &times).unwrap();
        assert!(sol.stats.mass_error_max < 1e-14, "{:e}", sol.stats.mass_error_max);
        assert!(sol.stats.min_fraction > -1e-15);
        // Cross-check with RK4 at a step well inside its stability region.
        let rk4 = Stepper::new(0.002, StepMethod::Rk4).unwrap().integrate(&k, &x0, 0.0, times[1]).unwrap();
        let last = rk4.trajectory.x.last().unwrap();
        for (p, q) in last.iter().zip(&sol.trajectory.x[1]) {
            assert!((p - q).abs() < 1e-9, "{last:?} vs {:?}", sol.trajectory.x[1]);
        }
    }

    #[test]
    fn the_propagator_matches_nalgebra_where_no_squaring_is_needed_and_is_stochastic() {
        let k = two_task(0.3, 0.2);
        let p = propagator(k.k(), 1.0);
        let q = (k.k() * 1.0).exp();
        assert!((p - q).abs().max() < 1e-15);
        let p = propagator(k.k(), 1e4);
        for column in p.column_iter() {
            assert!((column.sum() - 1.0).abs() < 1e-15);
            assert!((column[1] - 0.6).abs() < 1e-13, "{p}");
        }
    }

    #[test]
    fn uniform_times_end_exactly_at_t_end() {
        assert_eq!(uniform_times(1.0, 0.25).unwrap(), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(uniform_times(1.0, 0.4).unwrap(), vec![0.0, 0.4, 0.8, 1.0]);
        let t = uniform_times(1.0, 0.1).unwrap();
        assert_eq!(t.len(), 11);
        assert_eq!(*t.last().unwrap(), 1.0);
        assert!(uniform_times(0.0, 0.1).is_err());
        assert!(uniform_times(1.0, 2.0).is_err());
        assert!(uniform_times(1.0, f64::NAN).is_err());
    }

    #[test]
    fn distributions_are_checked_and_rescaled() {
        assert_eq!(check_distribution("x0", &[0.5, 0.5], 2).unwrap(), vec![0.5, 0.5]);
        assert!(matches!(check_distribution("x0", &[0.5, 0.4], 2), Err(MacroError::NotADistribution { .. })));
        assert!(matches!(
            check_distribution("x0", &[1.5, -0.5], 2),
            Err(MacroError::NegativeFraction { index: 1, .. })
        ));
        assert!(matches!(
            check_distribution("x0", &[1.0], 2),
            Err(MacroError::DimensionMismatch { found: 1, .. })
        ));
        let scaled = check_distribution("x0", &[0.5 + 4e-10, 0.5], 2).unwrap();
        assert!((scaled.iter().sum::<f64>() - 1.0).abs() <= f64::EPSILON);
    }

    #[test]
    fn trajectories_reject_ragged_or_backward_data() {
        assert_eq!(Trajectory::new(vec![], vec![]), Err(MacroError::EmptySeries));
        assert!(Trajectory::new(vec![0.0, 1.0], vec![vec![1.0]]).is_err());
        assert!(Trajectory::new(vec![0.0, 1.0], vec![vec![1.0], vec![0.5, 0.5]]).is_err());
        assert_eq!(
            Trajectory::new(vec![1.0, 0.0], vec![vec![1.0], vec![1.0]]),
            Err(MacroError::BadTime { index: 1, value: 0.0 })
        );
    }
}
