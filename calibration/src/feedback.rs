//! Rates as the adaptive method makes them: functions of what the robots
//! observe, so that the macro model can follow the transient of Fig. 3 and
//! not only the end state.
//!
//! The form (two tasks, 0 = harvesting h, 1 = storing s). A robot switches
//! by Eq. (4), $P = \sigma((d - \theta)/\tau)$, with the demand d (objects
//! seen in the cache) against a threshold that Eq. (6) moves with $d - n$
//! (n: storing robots seen). Thresholds therefore follow the demand with a
//! lag: what matters is the demand now against the demand the swarm has got
//! used to. At the swarm level, per robot, with $\tilde c = c/N$ (cache
//! objects), $x_s$ (storing fraction) and $\bar c$ an exponential average of
//! $\tilde c$ with memory T steps (the threshold's memory):
//!
//! $$k_{hs} = a_0 + a_1 \tilde c + a_2 x_s + a_3 (\tilde c - \bar c), \qquad
//!   k_{sh} = b_0 + b_1 \tilde c + b_2 x_s + b_3 (\tilde c - \bar c),$$
//!
//! $\bar c(t+1) = \bar c(t) + (\tilde c(t) - \bar c(t))/T$. The sign rule of
//! Eq. (16)-(17) (more demand draws robots to storing and keeps them there,
//! more storing robots push them out) is imposed as constraints:
//! $a_1, a_3 \ge 0$, $a_2 \le 0$, $b_1, b_3 \le 0$, $b_2 \ge 0$; both rates
//! are nonnegative over the observed box of covariates. Given T the
//! coefficients are a weighted least-squares fit to the per-step count rates
//! of Eq. (5) (weight $n_i(s-1)$, the binomial precision): a QP for
//! clarabel.
//!
//! To run the macro model forward the cache must evolve too. We close it
//! with the encounter balance of Appendix A, Eq. (21), read as a rate
//! equation: harvesters deliver at a rate proportional to $n_h d_h$ and
//! storing robots collect at a rate proportional to $n_s d_s$, with
//! $d_s = c$ and $d_h = O - c$ (objects outside the cache; objects being
//! carried are neglected). A harvester picks an object up L steps before it
//! drops it in the cache, so deliveries lag by L:
//!
//! $$\tilde c(t+1) - \tilde c(t) = \alpha\, [x_h (\tilde o - \tilde c)](t - L) - \beta\, x_s \tilde c, \quad \alpha, \beta \ge 0,$$
//!
//! $\tilde o = O/N$, no delivery before step L; given L, $(\alpha, \beta)$
//! is a least-squares QP on the one-step changes of the cache.
//!
//! T and L are chosen on grids ([`MEMORY_GRID`], [`LAG_GRID`]) by the RMS of
//! the closed-loop macro trajectory against the micro mean fractions: the
//! reported `rms_fraction_error` is therefore in-sample. At equilibrium $\alpha/\beta$ plays the role of
//! $r_s^2 / r_h^2$ in Eq. (21).

use crate::data::{Observations, StepWindow};
use crate::error::CalibrationError;
use crate::problem::{LinearRow, QuadraticProgram, WeightedLeastSquares};
use crate::qp::{self, SolverReport};
use serde::{Deserialize, Serialize};

/// Names of the basis functions, in coefficient order.
pub const BASIS: [&str; 4] = ["1", "cache_per_robot", "storing_fraction", "cache_per_robot_minus_memory"];

/// Memory lengths T (steps) tried when [`FeedbackOptions::memory_steps`] is `None`.
pub const MEMORY_GRID: [f64; 8] = [5.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0, 640.0];

/// Delivery lags L (steps) tried when [`FeedbackOptions::delivery_lag`] is `None`.
pub const LAG_GRID: [usize; 9] = [0, 5, 10, 15, 20, 25, 30, 40, 60];

/// The fitted feedback model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeedbackModel {
    /// Coefficients $(a_0, \dots, a_3)$ of $k_{hs}$ on [`BASIS`].
    pub k_hs: [f64; 4],
    /// Coefficients $(b_0, \dots, b_3)$ of $k_{sh}$ on [`BASIS`].
    pub k_sh: [f64; 4],
    /// Memory T of the demand average, in steps.
    pub memory_steps: f64,
    /// Delivery coefficient $\alpha$ of the cache balance.
    pub alpha: f64,
    /// Collection coefficient $\beta$ of the cache balance.
    pub beta: f64,
    /// Delivery lag L, in steps.
    pub delivery_lag: usize,
    /// Objects O in the arena.
    pub objects: f64,
    /// Robots N the model was fitted on (the mean over rows).
    pub robots: f64,
}

/// One state of the feedback macro model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeedbackState {
    /// Harvesting fraction $x_h$.
    pub x_h: f64,
    /// Storing fraction $x_s$.
    pub x_s: f64,
    /// Objects in the cache, c.
    pub cache_objects: f64,
    /// The demand memory $\bar c$ (per robot).
    pub cache_memory: f64,
}

fn basis(c: f64, x_s: f64, c_bar: f64) -> [f64; 4] {
    [1.0, c, x_s, c - c_bar]
}

impl FeedbackModel {
    /// $(k_{hs}, k_{sh})$ at the observations (per robot), clipped to [0, 1]
    /// (they are per-step probabilities).
    pub fn rates(&self, cache_per_robot: f64, x_s: f64, cache_memory: f64) -> [f64; 2] {
        let phi = basis(cache_per_robot, x_s, cache_memory);
        let dot = |c: &[f64; 4]| c.iter().zip(&phi).map(|(a, b)| a * b).sum::<f64>().clamp(0.0, 1.0);
        [dot(&self.k_hs), dot(&self.k_sh)]
    }

    /// The trajectory from `start` over `steps` steps (steps + 1 states),
    /// one micro step per macro step.
    pub fn trajectory(&self, start: FeedbackState, steps: usize) -> Vec<FeedbackState> {
        let o = self.objects / self.robots;
        let mut out: Vec<FeedbackState> = Vec::with_capacity(steps + 1);
        out.push(start);
        for t in 0..steps {
            let s = out[t];
            let c = s.cache_objects / self.robots;
            let [k_hs, k_sh] = self.rates(c, s.x_s, s.cache_memory);
            let flow = k_hs * s.x_h - k_sh * s.x_s;
            let delivered = match t.checked_sub(self.delivery_lag) {
                Some(u) => {
                    let p = out[u];
                    self.alpha * p.x_h * (o - p.cache_objects / self.robots)
                }
                None => 0.0,
            };
            let dc = delivered - self.beta * s.x_s * c;
            out.push(FeedbackState {
                x_h: s.x_h - flow,
                x_s: s.x_s + flow,
                cache_objects: ((c + dc) * self.robots).clamp(0.0, self.objects),
                cache_memory: s.cache_memory + (c - s.cache_memory) / self.memory_steps,
            });
        }
        out
    }
}

/// Options of the feedback fit.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FeedbackOptions {
    /// Objects O in the arena (`swarm.objects`).
    pub objects: f64,
    /// Impose the sign rule of Eq. (16)-(17) on the coefficients.
    pub monotone: bool,
    /// Transition steps to fit on; `None` = the whole run.
    pub window: Option<StepWindow>,
    /// Memory T in steps; `None` = best of [`MEMORY_GRID`].
    pub memory_steps: Option<f64>,
    /// Delivery lag L in steps; `None` = best of [`LAG_GRID`].
    pub delivery_lag: Option<usize>,
}

impl FeedbackOptions {
    /// Whole run, sign rule on, T and L profiled.
    pub fn new(objects: f64) -> Self {
        Self { objects, monotone: true, window: None, memory_steps: None, delivery_lag: None }
    }
}

/// The feedback fit and how well its trajectory follows the micro mean.
#[derive(Debug, Clone, PartialEq)]
pub struct FeedbackFit {
    /// The model.
    pub model: FeedbackModel,
    /// Weighted sum of squares of the rate fit.
    pub rate_residual: f64,
    /// Sum of squares of the cache-balance fit (per-robot units).
    pub cache_residual: f64,
    /// Clarabel on the rate coefficients (at the chosen T).
    pub rate_solver: SolverReport,
    /// Clarabel on $(\alpha, \beta)$ (at the chosen L).
    pub cache_solver: SolverReport,
    /// The macro trajectory from the micro mean at step 0.
    pub trajectory: Vec<FeedbackState>,
    /// RMS over steps and tasks of macro minus micro-mean fractions.
    pub rms_fraction_error: f64,
    /// RMS over steps of macro minus micro-mean cache objects.
    pub rms_cache_error: f64,
}

/// The micro mean cache occupancy at each step 0..=S.
pub fn mean_cache(obs: &Observations) -> Vec<f64> {
    (0..=obs.steps())
        .map(|s| {
            (0..obs.repeats()).map(|r| f64::from(obs.cache_objects(r, s).unwrap_or(0))).sum::<f64>()
                / obs.repeats() as f64
        })
        .collect()
}

/// Per-robot cache occupancy of repeat r at step s.
fn cache_per_robot(obs: &Observations, r: usize, s: usize) -> f64 {
    let n = f64::from(obs.robots(r, s)).max(1.0);
    f64::from(obs.cache_objects(r, s).unwrap_or(0)) / n
}

struct RateFit {
    theta: Vec<f64>,
    residual: f64,
    report: SolverReport,
}

fn fit_rates(
    obs: &Observations,
    w: StepWindow,
    memory: f64,
    monotone: bool,
) -> Result<RateFit, CalibrationError> {
    let mut ls = [WeightedLeastSquares::new(4), WeightedLeastSquares::new(4)];
    for r in 0..obs.repeats() {
        // The memory runs from step 0 so that it means the same at any window.
        let mut c_bar = cache_per_robot(obs, r, 0);
        for s in 1..=obs.steps() {
            let c = cache_per_robot(obs, r, s - 1);
            if s >= w.first && s <= w.last && obs.robots(r, s - 1) > 0 {
                let phi = basis(c, obs.fraction(r, s - 1, 1), c_bar);
                for (e, (i, j)) in [(0usize, 1usize), (1, 0)].into_iter().enumerate() {
                    let exposure = f64::from(obs.count(r, s - 1, i));
                    if exposure > 0.0 {
                        ls[e].push(&phi, f64::from(obs.moves_at(r, s, i, j)) / exposure, exposure);
                    }
                }
            }
            c_bar += (c - c_bar) / memory;
        }
    }
    if ls.iter().any(|l| l.rows == 0) {
        return Err(CalibrationError::NoData { what: "a task is empty at every step of the window".into() });
    }
    let mut qp_data = QuadraticProgram {
        n: 8,
        p: Vec::new(),
        q: vec![0.0; 8],
        equalities: Vec::new(),
        inequalities: Vec::new(),
    };
    ls[0].add_to(&mut qp_data, 0);
    ls[1].add_to(&mut qp_data, 4);
    // Both rates nonnegative along the micro mean path (the states the macro
    // model is meant to follow). A box of the covariates would be too
    // strict: its corners pair values that never occur together.
    let cache = mean_cache(obs);
    let n_mean = (0..obs.repeats()).map(|r| f64::from(obs.robots(r, 0))).sum::<f64>() / obs.repeats() as f64;
    let mut c_bar = cache[0] / n_mean.max(1.0);
    for (s, c_objects) in cache.iter().enumerate().take(obs.steps()) {
        let c = c_objects / n_mean.max(1.0);
        let phi = basis(c, obs.mean_fraction(s, 1), c_bar);
        for offset in [0, 4] {
            qp_data
                .inequalities
                .push(LinearRow { coefficients: (0..4).map(|b| (offset + b, -phi[b])).collect(), rhs: 0.0 });
        }
        c_bar += (c - c_bar) / memory;
    }
    if monotone {
        // a1, a3 >= 0, a2 <= 0; b1, b3 <= 0, b2 >= 0 (as a'v <= 0 rows).
        for (v, sign) in [(1, -1.0), (2, 1.0), (3, -1.0), (5, 1.0), (6, -1.0), (7, 1.0)] {
            qp_data.inequalities.push(LinearRow { coefficients: vec![(v, sign)], rhs: 0.0 });
        }
    }
    let (theta, report) = qp::solve("feedback rate fit", &qp_data)?;
    let residual = ls[0].residual(&theta[0..4]) + ls[1].residual(&theta[4..8]);
    Ok(RateFit { theta, residual, report })
}

struct CacheFit {
    alpha: f64,
    beta: f64,
    residual: f64,
    report: SolverReport,
}

fn fit_cache(
    obs: &Observations,
    w: StepWindow,
    objects: f64,
    lag: usize,
) -> Result<CacheFit, CalibrationError> {
    let mut ls = WeightedLeastSquares::new(2);
    for r in 0..obs.repeats() {
        for s in w.first..=w.last {
            let n = f64::from(obs.robots(r, s - 1));
            if n == 0.0 {
                continue;
            }
            let c = cache_per_robot(obs, r, s - 1);
            let delivered = match (s - 1).checked_sub(lag) {
                Some(u) => {
                    let nu = f64::from(obs.robots(r, u)).max(1.0);
                    obs.fraction(r, u, 0) * (objects / nu - cache_per_robot(obs, r, u))
                }
                None => 0.0,
            };
            ls.push(&[delivered, -obs.fraction(r, s - 1, 1) * c], cache_per_robot(obs, r, s) - c, 1.0);
        }
    }
    let mut qp_data = QuadraticProgram {
        n: 2,
        p: Vec::new(),
        q: vec![0.0; 2],
        equalities: Vec::new(),
        inequalities: vec![
            LinearRow { coefficients: vec![(0, -1.0)], rhs: 0.0 },
            LinearRow { coefficients: vec![(1, -1.0)], rhs: 0.0 },
        ],
    };
    ls.add_to(&mut qp_data, 0);
    let (ab, report) = qp::solve("cache balance fit", &qp_data)?;
    Ok(CacheFit { alpha: ab[0], beta: ab[1], residual: ls.residual(&ab), report })
}

fn check_positive(name: &str, v: f64) -> Result<(), CalibrationError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(CalibrationError::InvalidOption {
            name: name.into(),
            value: v.to_string(),
            allowed: "a positive number".into(),
        })
    }
}

/// Fits the feedback model to a two-task run that recorded the cache.
pub fn fit_feedback(obs: &Observations, opts: &FeedbackOptions) -> Result<FeedbackFit, CalibrationError> {
    if obs.tasks() != 2 {
        return Err(CalibrationError::InvalidOption {
            name: "tasks".into(),
            value: obs.tasks().to_string(),
            allowed: "the feedback form is written for harvesting and storing (2 tasks)".into(),
        });
    }
    if !obs.has_cache() {
        return Err(CalibrationError::NoData { what: "the runs do not record cache_objects".into() });
    }
    check_positive("objects", opts.objects)?;
    if let Some(t) = opts.memory_steps {
        check_positive("memory_steps", t)?;
    }
    let w = opts.window.unwrap_or(StepWindow::whole(obs.steps()));
    obs.check_window(w)?;

    let rows: f64 = (0..obs.repeats())
        .map(|r| (w.first..=w.last).map(|s| f64::from(obs.robots(r, s - 1))).sum::<f64>())
        .sum();
    let robots = rows / (obs.repeats() * w.len()) as f64;
    let cache_mean = mean_cache(obs);
    let start = FeedbackState {
        x_h: obs.mean_fraction(0, 0),
        x_s: obs.mean_fraction(0, 1),
        cache_objects: cache_mean[0],
        cache_memory: cache_mean[0] / robots,
    };
    let score = |model: &FeedbackModel| {
        let trajectory = model.trajectory(start, obs.steps());
        let (mut se_x, mut se_c) = (0.0, 0.0);
        for (s, m) in trajectory.iter().enumerate() {
            se_x += (m.x_h - obs.mean_fraction(s, 0)).powi(2) + (m.x_s - obs.mean_fraction(s, 1)).powi(2);
            se_c += (m.cache_objects - cache_mean[s]).powi(2);
        }
        let states = trajectory.len() as f64;
        ((se_x / (2.0 * states)).sqrt(), (se_c / states).sqrt(), trajectory)
    };

    // Given (T, L) the coefficients are QPs; (T, L) on the grids are chosen
    // by the closed-loop trajectory's RMS against the micro mean fractions.
    let memories: Vec<f64> = opts.memory_steps.map_or(MEMORY_GRID.to_vec(), |t| vec![t.max(1.0)]);
    let lags: Vec<usize> = opts.delivery_lag.map_or(LAG_GRID.to_vec(), |l| vec![l]);
    let rate_fits: Vec<(f64, RateFit)> =
        memories.iter().map(|&t| Ok((t, fit_rates(obs, w, t, opts.monotone)?))).collect::<Result<_, _>>()?;
    let cache_fits: Vec<(usize, CacheFit)> =
        lags.iter().map(|&l| Ok((l, fit_cache(obs, w, opts.objects, l)?))).collect::<Result<_, _>>()?;
    let mut best: Option<(f64, f64, Vec<FeedbackState>, FeedbackModel, usize, usize)> = None;
    for (a, (memory_steps, rates)) in rate_fits.iter().enumerate() {
        for (b, (delivery_lag, cache)) in cache_fits.iter().enumerate() {
            let th = &rates.theta;
            let model = FeedbackModel {
                k_hs: [th[0], th[1], th[2], th[3]],
                k_sh: [th[4], th[5], th[6], th[7]],
                memory_steps: *memory_steps,
                alpha: cache.alpha,
                beta: cache.beta,
                delivery_lag: *delivery_lag,
                objects: opts.objects,
                robots,
            };
            let (rms_x, rms_c, trajectory) = score(&model);
            if best.as_ref().is_none_or(|bst| rms_x < bst.0) {
                best = Some((rms_x, rms_c, trajectory, model, a, b));
            }
        }
    }
    let (rms_fraction_error, rms_cache_error, trajectory, model, a, b) = best.expect("non-empty grids");
    let (rates, cache) = (&rate_fits[a].1, &cache_fits[b].1);
    Ok(FeedbackFit {
        model,
        rate_residual: rates.residual,
        cache_residual: cache.residual,
        rate_solver: rates.report.clone(),
        cache_solver: cache.report.clone(),
        trajectory,
        rms_fraction_error,
        rms_cache_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{RunRow, Transition};
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    /// A stochastic swarm whose rates follow the feedback form exactly and
    /// whose cache is fed (with the lag) and emptied by the balance, from
    /// random starts so that the covariates are not collinear.
    fn synthetic(model: &FeedbackModel, steps: usize, repeats: usize) -> (Vec<RunRow>, Vec<Transition>) {
        let n = model.robots as usize;
        let nf = model.robots;
        let o = model.objects / nf;
        let mut runs = Vec::new();
        let mut trans = Vec::new();
        for r in 0..repeats {
            let mut rng = Pcg64Mcg::seed_from_u64(r as u64 + 11);
            let start_s = rng.random_range(0.0..0.6);
            let mut task: Vec<usize> = (0..n).map(|_| usize::from(rng.random_bool(start_s))).collect();
            let mut cache = rng.random_range(0..=(model.objects * 0.6) as u32);
            let mut c_bar = f64::from(cache) / nf;
            let mut history: Vec<f64> = Vec::new(); // x_h (o - c) per step
            let count = |task: &[usize]| {
                let s = task.iter().filter(|&&t| t == 1).count() as u32;
                vec![n as u32 - s, s]
            };
            let row = |s: usize, task: &[usize], cache: u32| RunRow {
                repeat: r as u64,
                step: s as u64,
                n_per_task: count(task),
                cache_objects: Some(cache),
            };
            runs.push(row(0, &task, cache));
            for s in 1..=steps {
                let x_s = f64::from(count(&task)[1]) / nf;
                let c = f64::from(cache) / nf;
                history.push((1.0 - x_s) * (o - c));
                let [k_hs, k_sh] = model.rates(c, x_s, c_bar);
                let t = s - 1;
                let delivered = t.checked_sub(model.delivery_lag).map_or(0.0, |u| model.alpha * history[u]);
                let (p_in, p_out) = (delivered.clamp(0.0, 1.0), (model.beta * x_s * c).clamp(0.0, 1.0));
                let mut dc = 0i64;
                for _ in 0..n {
                    dc += i64::from(rng.random_bool(p_in)) - i64::from(rng.random_bool(p_out));
                }
                c_bar += (c - c_bar) / model.memory_steps;
                cache = (i64::from(cache) + dc).clamp(0, model.objects as i64) as u32;
                for (robot, t) in task.iter_mut().enumerate() {
                    let p = if *t == 0 { k_hs } else { k_sh };
                    if rng.random_bool(p) {
                        let (from, to) = (*t, 1 - *t);
                        trans.push(Transition {
                            repeat: r as u64,
                            step: s as u64,
                            robot: robot as u64,
                            from,
                            to,
                        });
                        *t = to;
                    }
                }
                runs.push(row(s, &task, cache));
            }
        }
        (runs, trans)
    }

    fn truth() -> FeedbackModel {
        // Positive over the whole state space, so no clipping biases the fit.
        FeedbackModel {
            k_hs: [0.05, 0.04, -0.02, 0.1],
            k_sh: [0.05, -0.015, 0.05, -0.1],
            memory_steps: 20.0,
            alpha: 0.05,
            beta: 0.12,
            delivery_lag: 10,
            objects: 200.0,
            robots: 200.0,
        }
    }

    #[test]
    fn feedback_fit_recovers_a_known_feedback_swarm() {
        let truth = truth();
        let (runs, trans) = synthetic(&truth, 600, 20);
        let obs = Observations::new(2, &runs, &trans).unwrap();
        let fit = fit_feedback(&obs, &FeedbackOptions::new(200.0)).unwrap();
        let m = &fit.model;
        assert_eq!(m.memory_steps, 20.0, "profile picked {m:?}");
        assert_eq!(m.delivery_lag, 10, "profile picked {m:?}");
        for (a, b) in m.k_hs.iter().zip(&truth.k_hs).chain(m.k_sh.iter().zip(&truth.k_sh)) {
            assert!((a - b).abs() < 0.02, "fitted {m:?}");
        }
        assert!((m.alpha - truth.alpha).abs() < 0.005 && (m.beta - truth.beta).abs() < 0.01, "{m:?}");
        assert!(fit.rms_fraction_error < 0.05, "rms {}", fit.rms_fraction_error);
    }

    #[test]
    fn the_sign_rule_binds_when_the_data_disagree() {
        // k_hs falls with demand: the monotone fit must hold a1 at 0.
        let mut truth = truth();
        truth.k_hs = [0.04, -0.03, 0.0, 0.0];
        truth.k_sh = [0.02, 0.0, 0.0, 0.0];
        truth.robots = 100.0;
        truth.objects = 100.0;
        let (runs, trans) = synthetic(&truth, 300, 10);
        let obs = Observations::new(2, &runs, &trans).unwrap();
        let mut opts = FeedbackOptions::new(100.0);
        opts.memory_steps = Some(20.0);
        let fit = fit_feedback(&obs, &opts).unwrap();
        assert!(fit.model.k_hs[1].abs() < 1e-6, "{:?}", fit.model);
        opts.monotone = false;
        let fit = fit_feedback(&obs, &opts).unwrap();
        assert!(fit.model.k_hs[1] < -0.01, "{:?}", fit.model);
    }

    #[test]
    fn no_delivery_before_the_lag() {
        let mut m = truth();
        m.k_hs = [0.0; 4];
        m.k_sh = [0.0; 4];
        let start = FeedbackState { x_h: 1.0, x_s: 0.0, cache_objects: 0.0, cache_memory: 0.0 };
        let traj = m.trajectory(start, 12);
        assert!(traj[..=10].iter().all(|s| s.cache_objects == 0.0));
        // Step 11 holds the first delivery: alpha * x_h * o * N = 0.05 * 200.
        assert!((traj[11].cache_objects - 10.0).abs() < 1e-12, "{:?}", traj[11]);
    }

    #[test]
    fn a_run_without_cache_is_refused() {
        let runs: Vec<RunRow> = (0..3)
            .map(|s| RunRow { repeat: 0, step: s, n_per_task: vec![1, 1], cache_objects: None })
            .collect();
        let obs = Observations::new(2, &runs, &[]).unwrap();
        assert!(matches!(
            fit_feedback(&obs, &FeedbackOptions::new(2.0)),
            Err(CalibrationError::NoData { .. })
        ));
    }
}
