//! The constant-K fit: the QP of [`crate::problem::constant_rate_qp`]
//! solved with clarabel, its diagnostics, and bootstrap intervals over repeats.

use crate::data::{Observations, StepWindow, TaskGraph};
use crate::error::CalibrationError;
use crate::estimate::{check_graph, percentile_interval, Bootstrap};
use crate::linalg::{logm, trajectory};
use crate::problem::{constant_rate_qp, var, RegressionMoments, TimeModel};
use crate::qp::{self, SolverReport};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// Options of the constant-K fit.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ConstantFitOptions {
    /// Which switches are allowed (edges of G).
    pub graph: TaskGraph,
    /// How a micro step maps onto dx/dt = K x.
    pub time_model: TimeModel,
    /// Transition steps to fit on; `None` = the whole run.
    pub window: Option<StepWindow>,
    /// Impose detailed balance (Eq. 7) towards this $\bar x$.
    pub detailed_balance: Option<DVector<f64>>,
}

impl ConstantFitOptions {
    /// Whole run, Euler steps, no detailed balance.
    pub fn new(graph: TaskGraph) -> Self {
        Self { graph, time_model: TimeModel::Euler, window: None, detailed_balance: None }
    }
}

/// A fitted constant K with its diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantFit {
    /// K in the macro convention: `k[(j, i)]` = $k_{ij}$, columns sum to zero.
    pub k: DMatrix<f64>,
    /// The fitted one-step map (I + K for Euler, $\Phi$ for Exact).
    pub step_map: DMatrix<f64>,
    /// $\sum_{r,s} \lVert y_r(s) - A x_r(s-1) \rVert^2$ at the solution.
    pub residual: f64,
    /// Rows (repeat-steps) in the fit.
    pub rows: usize,
    /// Largest violation of the QP constraints at the returned point.
    pub max_constraint_violation: f64,
    /// Smallest eigenvalue of $G / \text{rows}$; near 0 means the data (e.g.
    /// a run that starts at equilibrium) cannot tell the rates apart.
    pub min_information: f64,
    /// Exact only: how far $\log \Phi$ is from a rate matrix on G (largest
    /// negative edge rate or off-graph entry, in absolute value); 0 for Euler.
    pub generator_violation: f64,
    /// Clarabel's report.
    pub solver: SolverReport,
}

impl ConstantFit {
    /// $k_{ij}$ for each edge of `graph`, in its order.
    pub fn edge_rates(&self, graph: &TaskGraph) -> Vec<f64> {
        graph.edges().iter().map(|&(i, j)| self.k[(j, i)]).collect()
    }
}

fn window_of(obs: &Observations, opts: &ConstantFitOptions) -> Result<StepWindow, CalibrationError> {
    let w = opts.window.unwrap_or(StepWindow::whole(obs.steps()));
    obs.check_window(w)?;
    Ok(w)
}

fn per_repeat_moments(
    obs: &Observations,
    opts: &ConstantFitOptions,
) -> Result<Vec<RegressionMoments>, CalibrationError> {
    check_graph(obs, &opts.graph)?;
    let w = window_of(obs, opts)?;
    Ok((0..obs.repeats()).map(|r| RegressionMoments::of_repeat(obs, r, w, opts.time_model)).collect())
}

/// Makes `k` an exact rate matrix on `graph`: edge rates clipped at 0 (the
/// interior-point solution may sit 1e-12 below a bound), zero off the graph,
/// the diagonal minus the column sum, so columns sum to zero to rounding.
/// The pre-clip violation is reported by the fit's diagnostics.
fn as_rate_matrix(mut k: DMatrix<f64>, graph: &TaskGraph) -> DMatrix<f64> {
    let m = k.nrows();
    for i in 0..m {
        let mut out = 0.0;
        for j in (0..m).filter(|&j| j != i) {
            let v = if graph.has_edge(i, j) { k[(j, i)].max(0.0) } else { 0.0 };
            k[(j, i)] = v;
            out += v;
        }
        k[(i, i)] = -out;
    }
    k
}

/// Fits a constant K to all repeats of `obs`.
pub fn fit_constant_rates(
    obs: &Observations,
    opts: &ConstantFitOptions,
) -> Result<ConstantFit, CalibrationError> {
    let parts = per_repeat_moments(obs, opts)?;
    let mut total = RegressionMoments::zero(obs.tasks());
    for p in &parts {
        total.add_weighted(p, 1.0);
    }
    fit_from_moments(&total, opts)
}

/// Fits a constant K to one fraction trajectory x(0..=S) (no counts: the
/// macro model's own output, or a mean). `opts.window` applies as for runs.
pub fn fit_constant_rates_to_trajectory(
    xs: &[DVector<f64>],
    opts: &ConstantFitOptions,
) -> Result<ConstantFit, CalibrationError> {
    let steps = xs.len().saturating_sub(1);
    let w = opts.window.unwrap_or(StepWindow::whole(steps));
    if steps == 0 || w.first == 0 || w.is_empty() || w.last > steps {
        return Err(CalibrationError::BadWindow { first: w.first, last: w.last, steps });
    }
    if xs.iter().any(|x| x.len() != opts.graph.tasks()) {
        return Err(CalibrationError::BadGraph {
            detail: format!("trajectory entries do not all have {} tasks", opts.graph.tasks()),
        });
    }
    fit_from_moments(&RegressionMoments::of_trajectory(xs, w, opts.time_model), opts)
}

/// Fits a constant K to precomputed regression moments.
pub fn fit_from_moments(
    moments: &RegressionMoments,
    opts: &ConstantFitOptions,
) -> Result<ConstantFit, CalibrationError> {
    let m = opts.graph.tasks();
    let qp_data = constant_rate_qp(moments, &opts.graph, opts.time_model, opts.detailed_balance.as_ref())?;
    let (v, solver) = qp::solve("constant-K fit", &qp_data)?;
    let max_constraint_violation = qp_data.max_violation(&v);
    // The QP variable is K itself (Euler) or the one-step map Phi (Exact).
    let a = DMatrix::from_fn(m, m, |j, i| v[var(m, j, i)]);
    let (k, generator_violation) = match opts.time_model {
        TimeModel::Euler => (a.clone(), 0.0),
        TimeModel::Exact => {
            let k = logm(&a)?;
            let mut worst = 0.0f64;
            for i in 0..m {
                for j in (0..m).filter(|&j| j != i) {
                    let kij = k[(j, i)];
                    let bad = if opts.graph.has_edge(i, j) { (-kij).max(0.0) } else { kij.abs() };
                    worst = worst.max(bad);
                }
            }
            (k, worst)
        }
    };
    let residual = (solver.objective * moments.rows as f64 + moments.yy).max(0.0);
    let info = SymmetricEigen::new(&moments.g / moments.rows as f64).eigenvalues.min();
    let k = as_rate_matrix(k, &opts.graph);
    let step_map = match opts.time_model {
        TimeModel::Euler => a + DMatrix::identity(m, m),
        TimeModel::Exact => a,
    };
    Ok(ConstantFit {
        step_map,
        k,
        residual,
        rows: moments.rows,
        max_constraint_violation,
        min_information: info,
        generator_violation,
        solver,
    })
}

/// Percentile-bootstrap 95% intervals of the fitted $k_{ij}$ (edge order of
/// the graph), refitting the QP on repeats drawn with replacement. `None`
/// with fewer than two repeats.
pub fn bootstrap_constant_rates(
    obs: &Observations,
    opts: &ConstantFitOptions,
    bootstrap: &Bootstrap,
) -> Result<Vec<Option<[f64; 2]>>, CalibrationError> {
    let parts = per_repeat_moments(obs, opts)?;
    let resamples = bootstrap.multiplicities(obs.repeats());
    let edges = opts.graph.edges().len();
    if resamples.is_empty() {
        return Ok(vec![None; edges]);
    }
    let mut draws: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples.len()); edges];
    for mult in &resamples {
        let mut total = RegressionMoments::zero(obs.tasks());
        for (p, &w) in parts.iter().zip(mult) {
            if w > 0 {
                total.add_weighted(p, f64::from(w));
            }
        }
        let fit = fit_from_moments(&total, opts)?;
        for (e, rate) in fit.edge_rates(&opts.graph).into_iter().enumerate() {
            draws[e].push(rate);
        }
    }
    Ok(draws.into_iter().map(|d| Some(percentile_interval(d, 0.95))).collect())
}

/// The micro mean fractions $\langle x_i(s) \rangle$ over repeats, s = 0..=S.
pub fn micro_mean_trajectory(obs: &Observations) -> Vec<DVector<f64>> {
    (0..=obs.steps()).map(|s| DVector::from_fn(obs.tasks(), |i, _| obs.mean_fraction(s, i))).collect()
}

/// RMS over steps and tasks of the difference between two trajectories.
pub fn rms_difference(a: &[DVector<f64>], b: &[DVector<f64>]) -> f64 {
    let (sum, n) =
        a.iter().zip(b).fold((0.0, 0usize), |(sum, n), (x, y)| (sum + (x - y).norm_squared(), n + x.len()));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

/// The macro trajectory of the fitted K from the micro mean at step 0, and
/// its RMS distance to the micro mean over the whole run (all steps, all
/// tasks): `rms_fraction_error` of `rates.json`.
pub fn macro_agreement(obs: &Observations, fit: &ConstantFit, time: TimeModel) -> (Vec<DVector<f64>>, f64) {
    let micro = micro_mean_trajectory(obs);
    let traj = trajectory(&fit.k, time, &micro[0], obs.steps());
    let rms = rms_difference(&traj, &micro);
    (traj, rms)
}

/// The RMS standard error of the micro mean fractions over steps and tasks,
/// $\sqrt{\overline{\mathrm{var}_r(x_i(s)) / R}}$: the RMS distance a
/// perfect macro model would still show against a mean of R repeats. Zero
/// with one repeat (unknown).
pub fn micro_mean_standard_error(obs: &Observations) -> f64 {
    let r = obs.repeats();
    if r < 2 {
        return 0.0;
    }
    let mut total = 0.0;
    for s in 0..=obs.steps() {
        for i in 0..obs.tasks() {
            let mean = obs.mean_fraction(s, i);
            let var = (0..r).map(|k| (obs.fraction(k, s, i) - mean).powi(2)).sum::<f64>() / (r - 1) as f64;
            total += var / r as f64;
        }
    }
    (total / ((obs.steps() + 1) * obs.tasks()) as f64).sqrt()
}
