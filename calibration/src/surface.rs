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
//! Rows are weighted by $1/\mathrm{var}(\log \hat k) \approx$ the number of
//! transitions behind $\hat k$ (Poisson counts), when known.

use crate::error::CalibrationError;
use crate::linalg::{appendix_a_fractions, equilibrium};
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
    /// The micro steady-state storing fraction, if known (for diagnostics).
    pub storing_fraction: Option<f64>,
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
    /// The sign constraint applied, if any.
    pub storing_trend: Option<Trend>,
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
    pub loo_rms_storing_fraction_error: Option<f64>,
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
    /// Impose [`storing_trend`] as constraints (two tasks only).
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
            SurfaceParameter { key: key.clone(), transform, min, max, default, storing_trend }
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
    if tasks.len() == 2 {
        surface.fit.rms_storing_fraction_error =
            rms_storing(points, |n| Ok(surface.storing_fraction(&points[n].values)))?;
        if points.len() > p + 1 {
            let loo = |n: usize| {
                let keep: Vec<usize> = all.iter().copied().filter(|&m| m != n).collect();
                let (rates, _, _) = solve_surface(&surface.parameters, &edges, points, &keep)?;
                let s = RateSurface { rates, ..surface.clone() };
                Ok(s.storing_fraction(&points[n].values))
            };
            surface.fit.loo_rms_storing_fraction_error = rms_storing(points, loo)?;
        }
    }
    Ok(surface)
}

fn rms_storing(
    points: &[SweepPoint],
    mut predict: impl FnMut(usize) -> Result<f64, CalibrationError>,
) -> Result<Option<f64>, CalibrationError> {
    let (mut se, mut n) = (0.0, 0usize);
    for (i, pt) in points.iter().enumerate() {
        if let Some(obs) = pt.storing_fraction {
            se += (predict(i)? - obs).powi(2);
            n += 1;
        }
    }
    Ok((n > 0).then(|| (se / n as f64).sqrt()))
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
    // Two tasks: edge (0, 1) is k_hs, edge (1, 0) is k_sh.
    let hs = edges.iter().position(|&e| e == (0, 1));
    let sh = edges.iter().position(|&e| e == (1, 0));
    if let (Some(hs), Some(sh)) = (hs, sh) {
        for (a, par) in parameters.iter().enumerate() {
            // d log(x_s / x_h) / d g_p = beta_hs,p - beta_sh,p.
            let sign = match par.storing_trend {
                Some(Trend::Decreasing) => 1.0,
                Some(Trend::Increasing) => -1.0,
                None => continue,
            };
            qp_data.inequalities.push(LinearRow {
                coefficients: vec![(hs * k + a + 1, sign), (sh * k + a + 1, -sign)],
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
    /// Storing robots at equilibrium (`None` if the robot count is unknown).
    pub n_storing: Option<f64>,
    /// Appendix A's n_storing (Eq. 24) for the same set-up, if the radii and
    /// robot count are known.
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

    /// Equilibrium storing fraction (task 1) at `values`; two tasks only
    /// (NaN if K has no unique equilibrium).
    pub fn storing_fraction(&self, values: &[f64]) -> f64 {
        equilibrium(&self.k_matrix(values)).map_or(f64::NAN, |x| x[1])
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
        let storing = (self.tasks.len() == 2).then(|| x[1]);
        let appendix_a = match (lookup(CACHE_RADIUS_KEY), lookup(HARVEST_RADIUS_KEY), robots) {
            (Some(r_s), Some(r_h), Some(n)) if self.tasks.len() == 2 => {
                Some(appendix_a_fractions(r_s, r_h)?[1] * n)
            }
            _ => None,
        };
        Ok(Prediction {
            values: used,
            defaulted,
            extrapolated,
            rates: self.rates.iter().map(|r| (r.from, r.to, k[(r.to, r.from)])).collect(),
            k: (0..k.nrows()).map(|j| k.row(j).iter().copied().collect()).collect(),
            equilibrium: x.iter().copied().collect(),
            n_storing: storing.zip(robots).map(|(s, n)| s * n),
            appendix_a_n_storing: appendix_a,
        })
    }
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
                    storing_fraction: Some(r_s / (r_s + r_h)),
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
                storing_fraction: None,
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
}
