//! Rates across set-ups: each $k_{ij}$ as a smooth function of the varied
//! parameters of a sweep, fitted as one constrained least-squares problem.
//!
//! Form: $\log k_{ij} = \beta_{ij,0} + \sum_p \beta_{ij,p}\, g_p(v_p)$ with
//! $g_p = \ln$ for a parameter that is positive at every point (radii,
//! speeds, counts) and the identity otherwise. Appendix A's law is inside
//! this family: Eq. (24) is $x_s / x_h = r_s / r_h$, and for two tasks
//! $x_s / x_h = k_{hs} / k_{sh}$, so $\log k_{hs} - \log k_{sh}$ linear in
//! $\ln r_s$ and $\ln r_h$ with coefficients +1 and -1.
//!
//! Monotone where physics says so (two tasks): the storing fraction falls
//! with the harvesting radius (Section V-B, Fig. 7, Eq. 24) and with the
//! storing robots' speed (Section V-C, Fig. 8), and rises with the cache
//! radius (Eq. 24). Since $\log(x_s/x_h) = \log k_{hs} - \log k_{sh}$, that is
//! a sign on $\beta_{hs,p} - \beta_{sh,p}$: one linear inequality per such
//! parameter.
//!
//! A chain of $M \ge 3$ tasks (forager's, not the paper's) has one surface
//! per chain edge. Its equilibrium is a birth-death chain's, so each pair of
//! neighbours has $x_{i+1}/x_i = k_{i,i+1}/k_{i+1,i}$ and the trends become
//! signs on $\beta_{i,i+1,p} - \beta_{i+1,i,p}$, one per pair whose ratio
//! the chained Eq. (24) ($x_{i+1}/x_i = r_{i+1}/r_i$, work radii) or Fig. 8
//! (the task that picks up at a cache, faster, has fewer robots) ties to
//! the parameter: [`neighbour_trends`]. Two tasks keep [`storing_trend`].
//!
//! Rows are weighted by $1/\mathrm{var}(\log \hat k) \approx$ the number of
//! transitions behind $\hat k$ (Poisson counts), when known.

use crate::error::CalibrationError;
use crate::linalg::{appendix_a_fractions, chain_appendix_a_fractions, equilibrium};
use crate::problem::{LinearRow, QuadraticProgram, WeightedLeastSquares};
use crate::qp::{self, SolverReport};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Key of the robot count, used to turn fractions into n_storing.
pub const ROBOTS_KEY: &str = "swarm.robots";
/// Key of $r_s$ (Appendix A).
pub const CACHE_RADIUS_KEY: &str = "arena.cache_outer_radius";
/// Key of $r_h$ (Appendix A).
pub const HARVEST_RADIUS_KEY: &str = "arena.harvest_outer_radius";
/// A chain's ring radii: entry `j` of `[r0, ..., rM]` is `arena.ring_radii.j`
/// (nest, cache rings inside out, wall).
pub const RING_RADII_KEY: &str = "arena.ring_radii";
/// A chain's per-task speeds: entry `t` (outer to inner) is
/// `swarm.task_speed_factors.t`.
pub const TASK_SPEED_FACTORS_KEY: &str = "swarm.task_speed_factors";

/// How a parameter enters the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Transform {
    /// $g(v) = \ln v$ (every swept value positive).
    Log,
    /// $g(v) = v$.
    Linear,
}

impl Transform {
    fn apply(self, v: f64) -> f64 {
        match self {
            Transform::Log => v.ln(),
            Transform::Linear => v,
        }
    }
}

/// Direction of the storing fraction's response to a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Trend {
    /// The storing fraction rises with the parameter.
    Increasing,
    /// The storing fraction falls with the parameter.
    Decreasing,
}

/// What the paper says about the storing fraction's response to `key`
/// (`None`: no claim, no constraint).
pub fn storing_trend(key: &str) -> Option<Trend> {
    match key {
        HARVEST_RADIUS_KEY => Some(Trend::Decreasing), // Fig. 7, Eq. (24)
        "swarm.storing_speed_factor" => Some(Trend::Decreasing), // Fig. 8
        CACHE_RADIUS_KEY => Some(Trend::Increasing),   // Eq. (24)
        _ => None,
    }
}

/// A sign on the response of $\log(x_{inner}/x_{outer})$, neighbouring
/// tasks of a chain, to one parameter (the slope
/// $\beta_{outer,inner,p} - \beta_{inner,outer,p}$).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct NeighbourTrend {
    /// The outer task of the pair (it drops in the cache ring between them).
    pub outer: usize,
    /// The inner task, `outer + 1` (it picks up there).
    pub inner: usize,
    /// How the inner task's share of the pair responds.
    pub trend: Trend,
}

/// `key` as `prefix.N`, N an index.
fn list_entry(key: &str, prefix: &str) -> Option<usize> {
    key.strip_prefix(prefix)?.strip_prefix('.')?.parse().ok()
}

/// **forager's generalisation to a chain of `m` tasks, not the paper's.**
/// The trends of [`storing_trend`] per cache ring, i.e. per pair of
/// neighbouring tasks (outer `i`, inner `i + 1`), where the two-task
/// reasoning carries over:
/// - `arena.ring_radii.j`, `j >= 1`, is the work radius of task
///   $t = m - j$ (the outer radius of the ring it picks up in, as the
///   chained Eq. 24 takes it: $x_{i+1}/x_i = r_{i+1}/r_i$), so the inner
///   share rises with it on the pair $(t-1, t)$ (as $x_s/x_h$ with $r_s$)
///   and falls on $(t, t+1)$ (as with $r_h$). The nest radius `j = 0` is free,
///   as for two tasks.
/// - `swarm.task_speed_factors.t`, `t >= 1`: the task picking up at cache
///   ring $(t-1, t)$ moves faster, so it has the smaller share there
///   (Fig. 8, `storing_speed_factor`). The speed of the pair's outer task
///   is free on both sides, as harvesting's is for two tasks (the paper
///   never varies it).
///
/// Pairs whose chained Eq. 24 ratio does not involve the parameter get no
/// sign. For `m = 2` this is [`storing_trend`] of the paper key the entry
/// names (a test checks it).
pub fn neighbour_trends(key: &str, m: usize) -> Vec<NeighbourTrend> {
    let pair = |outer: usize, trend| NeighbourTrend { outer, inner: outer + 1, trend };
    if let Some(j) = list_entry(key, RING_RADII_KEY).filter(|&j| (1..=m).contains(&j)) {
        let t = m - j;
        let inner_side = (t >= 1).then(|| pair(t - 1, Trend::Increasing));
        let outer_side = (t + 1 < m).then(|| pair(t, Trend::Decreasing));
        return inner_side.into_iter().chain(outer_side).collect();
    }
    match list_entry(key, TASK_SPEED_FACTORS_KEY) {
        Some(t) if (1..m).contains(&t) => vec![pair(t - 1, Trend::Decreasing)],
        _ => Vec::new(),
    }
}

/// One edge's rate estimate at one sweep point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointRate {
    /// Task left.
    pub from: usize,
    /// Task taken.
    pub to: usize,
    /// $\hat k_{ij} > 0$.
    pub value: f64,
    /// Weight of $\log \hat k_{ij}$ in the fit ($\approx$ transitions counted).
    pub weight: f64,
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The varied values, in the order of the keys given to [`fit_surface`].
    pub values: Vec<f64>,
    /// Rate estimates, one per edge (the same edges at every point).
    pub rates: Vec<PointRate>,
    /// The micro steady-state fraction of each task, in task order, if
    /// known (for the fit report).
    pub fractions: Option<Vec<f64>>,
}

/// A swept parameter as the surface knows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceParameter {
    /// `section.key`.
    pub key: String,
    /// How it enters.
    pub transform: Transform,
    /// Smallest swept value.
    pub min: f64,
    /// Largest swept value.
    pub max: f64,
    /// Value used when a prediction does not set it (centre of the range:
    /// geometric for log, arithmetic for linear).
    pub default: f64,
    /// The sign constraint applied, if any (two tasks).
    pub storing_trend: Option<Trend>,
    /// The sign constraints applied on a chain, one per pair of neighbours
    /// ([`neighbour_trends`]; absent for two tasks).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub neighbour_trends: Vec<NeighbourTrend>,
}

impl SurfaceParameter {
    /// Every sign constraint on this parameter, as pairs of neighbours:
    /// two tasks' [`storing_trend`](Self::storing_trend) is the pair (0, 1).
    fn trends(&self) -> impl Iterator<Item = NeighbourTrend> + '_ {
        let two_task = self.storing_trend.map(|trend| NeighbourTrend { outer: 0, inner: 1, trend });
        two_task.into_iter().chain(self.neighbour_trends.iter().copied())
    }
}

/// The fitted log-rate of one edge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceRate {
    /// Task left.
    pub from: usize,
    /// Task taken.
    pub to: usize,
    /// $\beta_0$.
    pub intercept: f64,
    /// $\beta_p$, in parameter order.
    pub coefficients: Vec<f64>,
}

/// Diagnostics of the surface fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceFitReport {
    /// Number of sweep points.
    pub points: usize,
    /// Weighted sum of squares of the log-rate residuals.
    pub residual: f64,
    /// Unweighted RMS of $\log \hat k - \log k$ over points and edges.
    pub rms_log_rate_error: f64,
    /// RMS of predicted minus micro storing fraction over the points that
    /// have one (in-sample).
    pub rms_storing_fraction_error: Option<f64>,
    /// The same with each point left out of its own fit (leave-one-out).
    /// A chain's storing fractions are its innermost task's.
    pub loo_rms_storing_fraction_error: Option<f64>,
    /// A chain's RMS of predicted minus micro fraction per task, in task
    /// order (in-sample; absent for two tasks, whose harvesting error is
    /// the storing one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms_fraction_error: Option<Vec<f64>>,
    /// The same, leave-one-out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loo_rms_fraction_error: Option<Vec<f64>>,
}

/// A fitted rate surface: what `model.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateSurface {
    /// Always `forager-rate-surface`.
    pub kind: String,
    /// Task names.
    pub tasks: Vec<String>,
    /// The form, in words.
    pub form: String,
    /// Swept parameters.
    pub parameters: Vec<SurfaceParameter>,
    /// One entry per edge.
    pub rates: Vec<SurfaceRate>,
    /// Values of the sweep's base scenario that did not vary (robots,
    /// radii), used for n_storing and Appendix A.
    pub fixed: BTreeMap<String, f64>,
    /// Fit diagnostics.
    pub fit: SurfaceFitReport,
    /// Clarabel's report.
    pub solver: SolverReport,
}

/// Options of the surface fit.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SurfaceOptions {
    /// Impose [`storing_trend`] (two tasks) or [`neighbour_trends`] (a
    /// chain) as constraints.
    pub monotone: bool,
}

impl Default for SurfaceOptions {
    /// Monotone constraints on.
    fn default() -> Self {
        Self { monotone: true }
    }
}

/// Fits the surface. `keys` name the columns of [`SweepPoint::values`];
/// `tasks` names the tasks; `fixed` is copied into the result.
pub fn fit_surface(
    tasks: &[String],
    keys: &[String],
    points: &[SweepPoint],
    fixed: BTreeMap<String, f64>,
    opts: &SurfaceOptions,
) -> Result<RateSurface, CalibrationError> {
    let p = keys.len();
    let first =
        points.first().ok_or_else(|| CalibrationError::NoData { what: "the sweep has no point".into() })?;
    if points.len() < p + 1 {
        return Err(CalibrationError::NoData {
            what: format!("{} sweep points for {p} parameters; at least {} are needed", points.len(), p + 1),
        });
    }
    let edges: Vec<(usize, usize)> = first.rates.iter().map(|r| (r.from, r.to)).collect();
    for (n, pt) in points.iter().enumerate() {
        if pt.values.len() != p || pt.rates.iter().map(|r| (r.from, r.to)).ne(edges.iter().copied()) {
            return Err(CalibrationError::InvalidOption {
                name: format!("sweep point {n}"),
                value: format!("{} values, {} rates", pt.values.len(), pt.rates.len()),
                allowed: format!("{p} values and the edges {edges:?}"),
            });
        }
        if let Some(x) = pt.fractions.as_ref().filter(|x| x.len() != tasks.len()) {
            return Err(CalibrationError::InvalidOption {
                name: format!("fractions of sweep point {n}"),
                value: format!("{} entries", x.len()),
                allowed: format!("one per task ({})", tasks.len()),
            });
        }
        for (k, v) in keys.iter().zip(&pt.values) {
            if !v.is_finite() {
                return Err(CalibrationError::InvalidOption {
                    name: k.clone(),
                    value: v.to_string(),
                    allowed: "a finite number".into(),
                });
            }
        }
        for r in &pt.rates {
            if !(r.value > 0.0 && r.value.is_finite() && r.weight > 0.0) {
                return Err(CalibrationError::InvalidOption {
                    name: format!("k_{}{} at sweep point {n}", r.from, r.to),
                    value: format!("{} (weight {})", r.value, r.weight),
                    allowed: "a positive rate with a positive weight (log-rate fit)".into(),
                });
            }
        }
    }
    let parameters: Vec<SurfaceParameter> = keys
        .iter()
        .enumerate()
        .map(|(a, key)| {
            let vals = points.iter().map(|pt| pt.values[a]);
            let min = vals.clone().fold(f64::INFINITY, f64::min);
            let max = vals.fold(f64::NEG_INFINITY, f64::max);
            let transform = if min > 0.0 { Transform::Log } else { Transform::Linear };
            let default = match transform {
                Transform::Log => (min * max).sqrt(),
                Transform::Linear => 0.5 * (min + max),
            };
            let two_tasks = tasks.len() == 2 && edges.len() == 2;
            let storing_trend = if opts.monotone && two_tasks { storing_trend(key) } else { None };
            let both_ways = |t: &NeighbourTrend| {
                edges.contains(&(t.outer, t.inner)) && edges.contains(&(t.inner, t.outer))
            };
            let neighbour_trends = if opts.monotone && tasks.len() > 2 {
                neighbour_trends(key, tasks.len()).into_iter().filter(both_ways).collect()
            } else {
                Vec::new()
            };
            SurfaceParameter {
                key: key.clone(),
                transform,
                min,
                max,
                default,
                storing_trend,
                neighbour_trends,
            }
        })
        .collect();
    let all: Vec<usize> = (0..points.len()).collect();
    let (rates, solver, residual) = solve_surface(&parameters, &edges, points, &all)?;
    let mut surface = RateSurface {
        kind: "forager-rate-surface".into(),
        tasks: tasks.to_vec(),
        form: "log k_ij = intercept + sum_p coefficient_p * g_p(value_p), g_p = ln (transform log) or identity (linear)".into(),
        parameters,
        rates,
        fixed,
        fit: SurfaceFitReport {
            points: points.len(),
            residual,
            rms_log_rate_error: 0.0,
            rms_storing_fraction_error: None,
            loo_rms_storing_fraction_error: None,
            rms_fraction_error: None,
            loo_rms_fraction_error: None,
        },
        solver,
    };
    let mut se_log = 0.0;
    for pt in points {
        for (r, fitted) in pt.rates.iter().zip(surface.log_rates(&pt.values)) {
            se_log += (r.value.ln() - fitted).powi(2);
        }
    }
    surface.fit.rms_log_rate_error = (se_log / (points.len() * edges.len()) as f64).sqrt();
    let m = tasks.len();
    let in_sample = rms_fractions(points, m, |n| Ok(surface.fractions(&points[n].values)))?;
    let loo = if points.len() > p + 1 {
        let left_out = |n: usize| {
            let keep: Vec<usize> = all.iter().copied().filter(|&i| i != n).collect();
            let (rates, _, _) = solve_surface(&surface.parameters, &edges, points, &keep)?;
            let s = RateSurface { rates, ..surface.clone() };
            Ok(s.fractions(&points[n].values))
        };
        rms_fractions(points, m, left_out)?
    } else {
        None
    };
    // The storing fraction is the innermost task's; a chain also gets
    // every task's (for two tasks the harvesting error is the same number).
    surface.fit.rms_storing_fraction_error = in_sample.as_ref().map(|e| e[m - 1]);
    surface.fit.loo_rms_storing_fraction_error = loo.as_ref().map(|e| e[m - 1]);
    if m > 2 {
        surface.fit.rms_fraction_error = in_sample;
        surface.fit.loo_rms_fraction_error = loo;
    }
    Ok(surface)
}

/// Per task, the RMS of `predict(point)` minus the point's micro fractions
/// over the points that have them (`None` if none has).
fn rms_fractions(
    points: &[SweepPoint],
    m: usize,
    mut predict: impl FnMut(usize) -> Result<Vec<f64>, CalibrationError>,
) -> Result<Option<Vec<f64>>, CalibrationError> {
    let (mut se, mut n) = (vec![0.0; m], 0usize);
    for (i, pt) in points.iter().enumerate() {
        if let Some(obs) = &pt.fractions {
            for (se, (x, o)) in se.iter_mut().zip(predict(i)?.iter().zip(obs)) {
                *se += (x - o).powi(2);
            }
            n += 1;
        }
    }
    Ok((n > 0).then(|| se.iter().map(|se| (se / n as f64).sqrt()).collect()))
}

fn basis(parameters: &[SurfaceParameter], values: &[f64]) -> Vec<f64> {
    std::iter::once(1.0).chain(parameters.iter().zip(values).map(|(p, &v)| p.transform.apply(v))).collect()
}

fn solve_surface(
    parameters: &[SurfaceParameter],
    edges: &[(usize, usize)],
    points: &[SweepPoint],
    rows: &[usize],
) -> Result<(Vec<SurfaceRate>, SolverReport, f64), CalibrationError> {
    let k = parameters.len() + 1;
    let mut blocks: Vec<WeightedLeastSquares> = edges.iter().map(|_| WeightedLeastSquares::new(k)).collect();
    for &n in rows {
        let phi = basis(parameters, &points[n].values);
        for (e, r) in points[n].rates.iter().enumerate() {
            blocks[e].push(&phi, r.value.ln(), r.weight);
        }
    }
    let mut qp_data = QuadraticProgram {
        n: k * edges.len(),
        p: Vec::new(),
        q: vec![0.0; k * edges.len()],
        equalities: Vec::new(),
        inequalities: Vec::new(),
    };
    for (e, b) in blocks.iter().enumerate() {
        b.add_to(&mut qp_data, e * k);
    }
    // For neighbours (o, i) of a chain (two tasks: h, s), at equilibrium
    // d log(x_i / x_o) / d g_p = beta_oi,p - beta_io,p.
    let position = |edge: (usize, usize)| edges.iter().position(|&e| e == edge);
    for (a, par) in parameters.iter().enumerate() {
        for t in par.trends() {
            let (Some(up), Some(down)) = (position((t.outer, t.inner)), position((t.inner, t.outer))) else {
                continue;
            };
            let sign = match t.trend {
                Trend::Decreasing => 1.0,
                Trend::Increasing => -1.0,
            };
            qp_data.inequalities.push(LinearRow {
                coefficients: vec![(up * k + a + 1, sign), (down * k + a + 1, -sign)],
                rhs: 0.0,
            });
        }
    }
    let (theta, report) = qp::solve("rate surface fit", &qp_data)?;
    let residual = blocks.iter().enumerate().map(|(e, b)| b.residual(&theta[e * k..(e + 1) * k])).sum();
    let rates = edges
        .iter()
        .enumerate()
        .map(|(e, &(from, to))| SurfaceRate {
            from,
            to,
            intercept: theta[e * k],
            coefficients: theta[e * k + 1..(e + 1) * k].to_vec(),
        })
        .collect();
    Ok((rates, report, residual))
}

/// A prediction of [`RateSurface::predict`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prediction {
    /// Every parameter value used (set or defaulted).
    pub values: BTreeMap<String, f64>,
    /// Parameters that were not set and took their default.
    pub defaulted: Vec<String>,
    /// Parameters set outside the swept range (the surface extrapolates).
    pub extrapolated: Vec<String>,
    /// Predicted $k_{ij}$, one per edge as (from, to, value).
    pub rates: Vec<(usize, usize, f64)>,
    /// K, macro convention, row-major.
    pub k: Vec<Vec<f64>>,
    /// Equilibrium task fractions of K.
    pub equilibrium: Vec<f64>,
    /// Robots in each task at equilibrium, in task order (`None` if the
    /// robot count is unknown).
    pub n: Option<Vec<f64>>,
    /// Storing robots at equilibrium, the innermost task's (`None` if the
    /// robot count is unknown).
    pub n_storing: Option<f64>,
    /// A chain's Appendix A count per task (the chained Eq. 24,
    /// `macro_model::appendix_a::chain_fractions` times the robots), if
    /// every ring radius and the robot count are known; `None` for two tasks.
    pub appendix_a_n: Option<Vec<f64>>,
    /// Appendix A's n_storing (Eq. 24; a chain: the chained Eq. 24's
    /// innermost count) for the same set-up, if the radii and robot count
    /// are known.
    pub appendix_a_n_storing: Option<f64>,
}

impl RateSurface {
    /// The fitted $\log k_{ij}$ at `values` (parameter order), per edge.
    pub fn log_rates(&self, values: &[f64]) -> Vec<f64> {
        let phi = basis(&self.parameters, values);
        self.rates
            .iter()
            .map(|r| r.intercept + r.coefficients.iter().zip(&phi[1..]).map(|(b, g)| b * g).sum::<f64>())
            .collect()
    }

    fn k_matrix(&self, values: &[f64]) -> DMatrix<f64> {
        let m = self.tasks.len();
        let mut k = DMatrix::zeros(m, m);
        for (r, lk) in self.rates.iter().zip(self.log_rates(values)) {
            k[(r.to, r.from)] += lk.exp();
            k[(r.from, r.from)] -= lk.exp();
        }
        k
    }

    /// Equilibrium fraction of each task at `values` (NaN everywhere if K
    /// has no unique equilibrium).
    pub fn fractions(&self, values: &[f64]) -> Vec<f64> {
        equilibrium(&self.k_matrix(values))
            .map_or_else(|_| vec![f64::NAN; self.tasks.len()], |x| x.iter().copied().collect())
    }

    /// Predicts rates, K, equilibrium and n_storing with `set` overriding
    /// the defaults (later entries win). Keys the surface was not fitted on
    /// are an error naming the key.
    pub fn predict(&self, set: &[(String, f64)]) -> Result<Prediction, CalibrationError> {
        let known = || self.parameters.iter().map(|p| p.key.as_str()).collect::<Vec<_>>().join(", ");
        let mut values: Vec<Option<f64>> = vec![None; self.parameters.len()];
        for (key, v) in set {
            let a = self
                .parameters
                .iter()
                .position(|p| &p.key == key)
                .ok_or_else(|| CalibrationError::UnknownParameter { key: key.clone(), known: known() })?;
            let par = &self.parameters[a];
            if !v.is_finite() || (par.transform == Transform::Log && *v <= 0.0) {
                return Err(CalibrationError::InvalidOption {
                    name: key.clone(),
                    value: v.to_string(),
                    allowed: match par.transform {
                        Transform::Log => {
                            "a positive number (the surface is in log of this parameter)".into()
                        }
                        Transform::Linear => "a finite number".into(),
                    },
                });
            }
            values[a] = Some(*v);
        }
        let mut defaulted = Vec::new();
        let mut extrapolated = Vec::new();
        let mut used = BTreeMap::new();
        let vals: Vec<f64> = self
            .parameters
            .iter()
            .zip(values)
            .map(|(p, v)| {
                let x = v.unwrap_or_else(|| {
                    defaulted.push(p.key.clone());
                    p.default
                });
                if x < p.min || x > p.max {
                    extrapolated.push(p.key.clone());
                }
                used.insert(p.key.clone(), x);
                x
            })
            .collect();
        let k = self.k_matrix(&vals);
        let x = equilibrium(&k)?;
        let lookup = |key: &str| used.get(key).or_else(|| self.fixed.get(key)).copied();
        let robots = lookup(ROBOTS_KEY);
        let m = self.tasks.len();
        let (appendix_a_n, appendix_a) = if m == 2 {
            let eq24 = match (lookup(CACHE_RADIUS_KEY), lookup(HARVEST_RADIUS_KEY), robots) {
                (Some(r_s), Some(r_h), Some(n)) => Some(appendix_a_fractions(r_s, r_h)?[1] * n),
                _ => None,
            };
            (None, eq24)
        } else {
            let radii: Vec<Option<f64>> = (0..=m).map(|j| lookup(&format!("{RING_RADII_KEY}.{j}"))).collect();
            require_increasing(&radii)?;
            let counts = match (radii.iter().copied().collect::<Option<Vec<f64>>>(), robots) {
                (Some(r), Some(n)) => {
                    Some(chain_appendix_a_fractions(&r)?.iter().map(|x| x * n).collect::<Vec<f64>>())
                }
                _ => None,
            };
            let innermost = counts.as_ref().map(|c| c[m - 1]);
            (counts, innermost)
        };
        let n = robots.map(|n| x.iter().map(|x| x * n).collect::<Vec<f64>>());
        Ok(Prediction {
            values: used,
            defaulted,
            extrapolated,
            rates: self.rates.iter().map(|r| (r.from, r.to, k[(r.to, r.from)])).collect(),
            k: (0..k.nrows()).map(|j| k.row(j).iter().copied().collect()).collect(),
            equilibrium: x.iter().copied().collect(),
            n_storing: n.as_ref().map(|n| n[m - 1]),
            n,
            appendix_a_n,
            appendix_a_n_storing: appendix_a,
        })
    }
}

/// A chain's ring radii `[r0, ..., rM]` must increase outwards wherever
/// two neighbouring entries are known (a prediction for an arena that
/// cannot be built is refused, naming both entries).
fn require_increasing(radii: &[Option<f64>]) -> Result<(), CalibrationError> {
    for j in 1..radii.len() {
        if let (Some(inner), Some(outer)) = (radii[j - 1], radii[j]) {
            if outer <= inner {
                return Err(CalibrationError::InvalidOption {
                    name: format!("{RING_RADII_KEY}.{j}"),
                    value: outer.to_string(),
                    allowed: format!(
                        "must be above {RING_RADII_KEY}.{} = {inner} (the ring radii increase outwards)",
                        j - 1
                    ),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tasks() -> Vec<String> {
        vec!["harvesting".into(), "storing".into()]
    }

    /// Points made by an Appendix A world: k_hs = 0.01 r_s / r_h^0.5,
    /// k_sh = 0.01 r_h^0.5 -> x_s / x_h = r_s / r_h (Eq. 24).
    fn appendix_world(radii: &[(f64, f64)]) -> Vec<SweepPoint> {
        radii
            .iter()
            .map(|&(r_s, r_h)| {
                let k_hs = 0.01 * r_s / r_h.sqrt();
                let k_sh = 0.01 * r_h.sqrt();
                SweepPoint {
                    values: vec![r_s, r_h],
                    rates: vec![
                        PointRate { from: 0, to: 1, value: k_hs, weight: 1.0 },
                        PointRate { from: 1, to: 0, value: k_sh, weight: 1.0 },
                    ],
                    fractions: Some(vec![r_h / (r_s + r_h), r_s / (r_s + r_h)]),
                }
            })
            .collect()
    }

    #[test]
    fn an_exact_log_linear_world_is_recovered_and_predicts_appendix_a() {
        let keys = vec![CACHE_RADIUS_KEY.to_string(), HARVEST_RADIUS_KEY.to_string()];
        let pts = appendix_world(&[(3.0, 5.0), (3.0, 10.0), (3.0, 15.0), (2.0, 5.0), (4.0, 12.0)]);
        let mut fixed = BTreeMap::new();
        fixed.insert(ROBOTS_KEY.to_string(), 50.0);
        let s = fit_surface(&tasks(), &keys, &pts, fixed, &SurfaceOptions::default()).unwrap();
        assert!(s.fit.rms_log_rate_error < 1e-6, "{:?}", s.fit);
        let hs = &s.rates[0];
        assert!((hs.coefficients[0] - 1.0).abs() < 1e-5 && (hs.coefficients[1] + 0.5).abs() < 1e-5);
        let p = s
            .predict(&[(HARVEST_RADIUS_KEY.to_string(), 11.0), (CACHE_RADIUS_KEY.to_string(), 3.0)])
            .unwrap();
        let want = 3.0 / 14.0 * 50.0;
        assert!((p.n_storing.unwrap() - want).abs() < 1e-4, "{p:?}");
        assert!((p.appendix_a_n_storing.unwrap() - want).abs() < 1e-12);
        assert!(p.extrapolated.is_empty() && p.defaulted.is_empty());
        assert!(s.fit.loo_rms_storing_fraction_error.unwrap() < 1e-5);
    }

    #[test]
    fn unknown_keys_and_bad_values_are_errors_naming_the_key() {
        let keys = vec![CACHE_RADIUS_KEY.to_string(), HARVEST_RADIUS_KEY.to_string()];
        let pts = appendix_world(&[(3.0, 5.0), (3.0, 10.0), (2.0, 15.0)]);
        let s = fit_surface(&tasks(), &keys, &pts, BTreeMap::new(), &SurfaceOptions::default()).unwrap();
        let err = s.predict(&[("swarm.speed".into(), 0.2)]).unwrap_err();
        assert!(err.to_string().contains("swarm.speed"), "{err}");
        let err = s.predict(&[(HARVEST_RADIUS_KEY.into(), -1.0)]).unwrap_err();
        assert!(err.to_string().contains(HARVEST_RADIUS_KEY), "{err}");
        let p = s.predict(&[(HARVEST_RADIUS_KEY.into(), 30.0)]).unwrap();
        assert_eq!(p.extrapolated, vec![HARVEST_RADIUS_KEY.to_string()]);
        assert_eq!(p.defaulted, vec![CACHE_RADIUS_KEY.to_string()]);
        assert_eq!(p.n_storing, None, "robot count unknown");
    }

    #[test]
    fn the_trend_constraint_holds_against_contrary_data() {
        // Data where the storing fraction rises with the harvest radius: the
        // monotone fit must flatten it (beta_hs - beta_sh = 0 for r_h).
        let keys = vec![HARVEST_RADIUS_KEY.to_string()];
        let pts: Vec<SweepPoint> = [5.0f64, 8.0, 12.0, 15.0]
            .iter()
            .map(|&r_h| SweepPoint {
                values: vec![r_h],
                rates: vec![
                    PointRate { from: 0, to: 1, value: 0.001 * r_h, weight: 1.0 },
                    PointRate { from: 1, to: 0, value: 0.01, weight: 1.0 },
                ],
                fractions: None,
            })
            .collect();
        let s = fit_surface(&tasks(), &keys, &pts, BTreeMap::new(), &SurfaceOptions::default()).unwrap();
        let d = s.rates[0].coefficients[0] - s.rates[1].coefficients[0];
        assert!(d <= 1e-7, "trend violated: {d}");
        let free =
            fit_surface(&tasks(), &keys, &pts, BTreeMap::new(), &SurfaceOptions { monotone: false }).unwrap();
        let d = free.rates[0].coefficients[0] - free.rates[1].coefficients[0];
        assert!((d - 1.0).abs() < 1e-5, "unconstrained slope {d}");
    }

    #[test]
    fn too_few_points_and_zero_rates_are_refused() {
        let keys = vec![CACHE_RADIUS_KEY.to_string(), HARVEST_RADIUS_KEY.to_string()];
        let pts = appendix_world(&[(3.0, 5.0), (3.0, 10.0)]);
        assert!(matches!(
            fit_surface(&tasks(), &keys, &pts, BTreeMap::new(), &SurfaceOptions::default()),
            Err(CalibrationError::NoData { .. })
        ));
        let mut pts = appendix_world(&[(3.0, 5.0), (3.0, 10.0), (2.0, 7.0)]);
        pts[1].rates[0].value = 0.0;
        assert!(matches!(
            fit_surface(&tasks(), &keys, &pts, BTreeMap::new(), &SurfaceOptions::default()),
            Err(CalibrationError::InvalidOption { .. })
        ));
    }

    #[test]
    fn model_json_round_trips() {
        let keys = vec![CACHE_RADIUS_KEY.to_string(), HARVEST_RADIUS_KEY.to_string()];
        let pts = appendix_world(&[(3.0, 5.0), (3.0, 10.0), (2.0, 15.0)]);
        let s = fit_surface(&tasks(), &keys, &pts, BTreeMap::new(), &SurfaceOptions::default()).unwrap();
        let text = serde_json::to_string(&s).unwrap();
        assert!(
            text.contains("\"transform\":\"log\"") && text.contains("\"storing_trend\":\"decreasing\""),
            "{text}"
        );
        let back: RateSurface = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
    }

    fn chain_tasks() -> Vec<String> {
        vec!["harvesting".into(), "relay_1".into(), "storing".into()]
    }

    const WALL: &str = "arena.ring_radii.3";
    const RELAY_SPEED: &str = "swarm.task_speed_factors.1";

    /// Rates of a 3-task chain, log-linear in the wall radius `r` and the
    /// relay's speed `v` with known exponents (signs as the chain's trends
    /// allow): k_01 = 0.02 (r/7)^-1 v^-0.5, k_10 = 0.04 (r/7)^0.5 v^0.5,
    /// k_12 = 0.03 v^0.3, k_21 = 0.03 (r/7)^0.2. At r = 7, v = 1 they are
    /// 0.02, 0.04, 0.03, 0.03.
    fn chain_rates(r: f64, v: f64) -> [f64; 4] {
        let q = r / 7.0;
        [
            0.02 * q.powf(-1.0) * v.powf(-0.5),
            0.04 * q.powf(0.5) * v.powf(0.5),
            0.03 * v.powf(0.3),
            0.03 * q.powf(0.2),
        ]
    }

    /// A birth-death chain's equilibrium by hand: x_1 / x_0 = k_01 / k_10,
    /// x_2 / x_1 = k_12 / k_21.
    fn chain_equilibrium([k01, k10, k12, k21]: [f64; 4]) -> [f64; 3] {
        let u = [1.0, k01 / k10, k01 / k10 * k12 / k21];
        let sum: f64 = u.iter().sum();
        u.map(|u| u / sum)
    }

    fn chain_world(grid: &[(f64, f64)]) -> Vec<SweepPoint> {
        grid.iter()
            .map(|&(r, v)| {
                let k = chain_rates(r, v);
                let edges = [(0, 1), (1, 0), (1, 2), (2, 1)];
                SweepPoint {
                    values: vec![r, v],
                    rates: edges
                        .iter()
                        .zip(k)
                        .map(|(&(from, to), value)| PointRate { from, to, value, weight: 1.0 })
                        .collect(),
                    fractions: Some(chain_equilibrium(k).to_vec()),
                }
            })
            .collect()
    }

    #[test]
    fn an_exact_log_linear_chain_world_is_recovered_and_predicts_the_hand_computed_equilibrium() {
        let keys = vec![WALL.to_string(), RELAY_SPEED.to_string()];
        let grid: Vec<(f64, f64)> = [6.0, 7.0, 8.0, 9.0].iter().flat_map(|&r| [(r, 1.0), (r, 2.0)]).collect();
        let mut fixed = BTreeMap::new();
        fixed.insert(ROBOTS_KEY.to_string(), 100.0);
        for (j, r) in [1.0, 3.0, 5.0].iter().enumerate() {
            fixed.insert(format!("{RING_RADII_KEY}.{j}"), *r);
        }
        let s = fit_surface(&chain_tasks(), &keys, &chain_world(&grid), fixed, &SurfaceOptions::default())
            .unwrap();
        assert_eq!(s.solver.status, "Solved");
        assert!(s.fit.rms_log_rate_error < 1e-6, "{:?}", s.fit);
        // Exponents of (r, v) per edge, in chain order.
        let want = [[-1.0, -0.5], [0.5, 0.5], [0.0, 0.3], [0.2, 0.0]];
        for (rate, want) in s.rates.iter().zip(want) {
            for (b, w) in rate.coefficients.iter().zip(want) {
                assert!((b - w).abs() < 1e-5, "edge ({}, {}): {b} against {w}", rate.from, rate.to);
            }
        }
        // The wall is harvesting's work radius, the relay picks up in cache_1:
        // both make the relay's share of the pair (0, 1) fall, neither
        // touches (1, 2).
        let decreasing_01 = vec![NeighbourTrend { outer: 0, inner: 1, trend: Trend::Decreasing }];
        assert_eq!(s.parameters[0].neighbour_trends, decreasing_01);
        assert_eq!(s.parameters[1].neighbour_trends, decreasing_01);
        assert!(s.parameters.iter().all(|p| p.storing_trend.is_none()));
        let (rms, loo) =
            (s.fit.rms_fraction_error.clone().unwrap(), s.fit.loo_rms_fraction_error.clone().unwrap());
        assert_eq!((rms.len(), loo.len()), (3, 3));
        assert!(rms.iter().chain(&loo).all(|e| *e < 1e-6), "{:?}", s.fit);
        assert_eq!(s.fit.rms_storing_fraction_error, Some(rms[2]), "the innermost task's");

        let p = s.predict(&[(WALL.into(), 7.0), (RELAY_SPEED.into(), 1.0)]).unwrap();
        // x proportional to (1, 0.02/0.04, 0.5 * 0.03/0.03) = (1, 0.5, 0.5).
        for (x, want) in p.equilibrium.iter().zip([0.5, 0.25, 0.25]) {
            assert!((x - want).abs() < 1e-6, "{:?}", p.equilibrium);
        }
        for (n, want) in p.n.as_ref().unwrap().iter().zip([50.0, 25.0, 25.0]) {
            assert!((n - want).abs() < 1e-4, "{:?}", p.n);
        }
        assert_eq!(p.n_storing, Some(p.n.as_ref().unwrap()[2]));
        // K tridiagonal: nothing between harvesting and storing.
        assert_eq!((p.k[0][2], p.k[2][0]), (0.0, 0.0));
        assert!((0..3).all(|i| (0..3).map(|j| p.k[j][i]).sum::<f64>().abs() < 1e-15), "columns sum to 0");
        // The chained Eq 24 on [1, 3, 5, 7]: work radii (7, 5, 3) / 15 of 100.
        let a = p.appendix_a_n.as_ref().unwrap();
        for (n, want) in a.iter().zip([700.0 / 15.0, 500.0 / 15.0, 20.0]) {
            assert!((n - want).abs() < 1e-12, "{a:?}");
        }
        assert_eq!(p.appendix_a_n_storing, Some(a[2]));

        // An unseen set-up inside the grid: the hand-computed equilibrium.
        let p = s.predict(&[(WALL.into(), 8.5), (RELAY_SPEED.into(), 1.5)]).unwrap();
        for (x, want) in p.equilibrium.iter().zip(chain_equilibrium(chain_rates(8.5, 1.5))) {
            assert!((x - want).abs() < 1e-6, "{:?}", p.equilibrium);
        }
        assert!(p.extrapolated.is_empty() && p.defaulted.is_empty());
    }

    #[test]
    fn a_chain_prediction_for_an_arena_that_cannot_be_built_is_refused_naming_the_entries() {
        let keys = vec![WALL.to_string(), RELAY_SPEED.to_string()];
        let grid = [(6.0, 1.0), (7.0, 2.0), (9.0, 1.0)];
        let fixed: BTreeMap<String, f64> =
            [1.0, 3.0, 5.0].iter().enumerate().map(|(j, r)| (format!("{RING_RADII_KEY}.{j}"), *r)).collect();
        let s = fit_surface(&chain_tasks(), &keys, &chain_world(&grid), fixed, &SurfaceOptions::default())
            .unwrap();
        let err = s.predict(&[(WALL.into(), 4.5)]).unwrap_err();
        assert!(matches!(err, CalibrationError::InvalidOption { .. }), "{err}");
        let text = err.to_string();
        assert!(text.contains("arena.ring_radii.3") && text.contains("arena.ring_radii.2 = 5"), "{text}");
        let p = s.predict(&[(WALL.into(), 5.5)]).unwrap();
        assert_eq!(p.n, None, "robot count unknown");
        assert_eq!(p.appendix_a_n, None);
    }

    #[test]
    fn chain_trends_hold_against_contrary_data() {
        // A relay ring's outer radius (arena.ring_radii.2 of 3 tasks) is the
        // relay's work radius: its share must not fall against harvesting
        // nor rise against storing. Data that does both get flattened.
        let key = "arena.ring_radii.2".to_string();
        let pts: Vec<SweepPoint> = [4.5f64, 5.0, 5.5, 6.0]
            .iter()
            .map(|&r| SweepPoint {
                values: vec![r],
                rates: [(0, 1, 0.02 / r), (1, 0, 0.02), (1, 2, 0.01 * r), (2, 1, 0.01)]
                    .iter()
                    .map(|&(from, to, value)| PointRate { from, to, value, weight: 1.0 })
                    .collect(),
                fractions: None,
            })
            .collect();
        let slope = |s: &RateSurface, up: usize, down: usize| {
            s.rates[up].coefficients[0] - s.rates[down].coefficients[0]
        };
        let s = fit_surface(
            &chain_tasks(),
            std::slice::from_ref(&key),
            &pts,
            BTreeMap::new(),
            &SurfaceOptions::default(),
        )
        .unwrap();
        assert_eq!(
            s.parameters[0].neighbour_trends,
            vec![
                NeighbourTrend { outer: 0, inner: 1, trend: Trend::Increasing },
                NeighbourTrend { outer: 1, inner: 2, trend: Trend::Decreasing },
            ]
        );
        assert!(slope(&s, 0, 1) >= -1e-7, "relay against harvesting: {}", slope(&s, 0, 1));
        assert!(slope(&s, 2, 3) <= 1e-7, "storing against relay: {}", slope(&s, 2, 3));
        let free =
            fit_surface(&chain_tasks(), &[key], &pts, BTreeMap::new(), &SurfaceOptions { monotone: false })
                .unwrap();
        assert!(free.parameters[0].neighbour_trends.is_empty());
        assert!((slope(&free, 0, 1) + 1.0).abs() < 1e-5 && (slope(&free, 2, 3) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn neighbour_trends_of_two_tasks_are_the_paper_trends_of_the_keys_the_entries_name() {
        let as_pair = |key: &str| {
            storing_trend(key)
                .map(|trend| NeighbourTrend { outer: 0, inner: 1, trend })
                .into_iter()
                .collect::<Vec<_>>()
        };
        for (entry, paper) in [
            ("arena.ring_radii.0", "arena.nest_radius"),
            ("arena.ring_radii.1", CACHE_RADIUS_KEY),
            ("arena.ring_radii.2", HARVEST_RADIUS_KEY),
            ("swarm.task_speed_factors.1", "swarm.storing_speed_factor"),
            ("swarm.task_speed_factors.0", "swarm.speed"),
        ] {
            assert_eq!(neighbour_trends(entry, 2), as_pair(paper), "{entry} / {paper}");
        }
        // Out of range or not a list entry: no trend.
        for key in [
            "arena.ring_radii.4",
            "arena.ring_radii",
            "arena.ring_radii.x",
            "swarm.task_speed_factors.3",
            "swarm.robots",
        ] {
            assert!(neighbour_trends(key, 3).is_empty(), "{key}");
        }
        // Chain-4's innermost cache radius is storing's work radius.
        assert_eq!(
            neighbour_trends("arena.ring_radii.1", 4),
            vec![NeighbourTrend { outer: 2, inner: 3, trend: Trend::Increasing }]
        );
    }
}
