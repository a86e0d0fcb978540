//! The fitting problems: data, cost and constraints, written as convex
//! quadratic programs. Nothing here knows the solver; `qp.rs` hands a
//! [`QuadraticProgram`] to clarabel.

use crate::data::{Observations, StepWindow, TaskGraph};
use crate::error::CalibrationError;
use nalgebra::{DMatrix, DVector};

/// One linear row $a^\top v$ (sparse) with its right-hand side.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearRow {
    /// (variable index, coefficient) pairs.
    pub coefficients: Vec<(usize, f64)>,
    /// Right-hand side.
    pub rhs: f64,
}

/// $\min_v \tfrac12 v^\top P v + q^\top v$ subject to $E v = f$ (rows of
/// `equalities`) and $G v \le h$ (rows of `inequalities`).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadraticProgram {
    /// Number of variables.
    pub n: usize,
    /// Entries (row, col, value) of the symmetric P; both triangles may be
    /// listed, the adapter keeps the upper one.
    pub p: Vec<(usize, usize, f64)>,
    /// Linear term q.
    pub q: Vec<f64>,
    /// Equality rows.
    pub equalities: Vec<LinearRow>,
    /// Inequality rows (a'v <= rhs).
    pub inequalities: Vec<LinearRow>,
}

impl QuadraticProgram {
    /// Largest violation of the constraints at `v` (0 if feasible).
    pub fn max_violation(&self, v: &[f64]) -> f64 {
        let dot = |row: &LinearRow| row.coefficients.iter().map(|&(i, a)| a * v[i]).sum::<f64>();
        let eq = self.equalities.iter().map(|r| (dot(r) - r.rhs).abs());
        let ineq = self.inequalities.iter().map(|r| (dot(r) - r.rhs).max(0.0));
        eq.chain(ineq).fold(0.0, f64::max)
    }
}

/// How a step of the micro run maps onto the macro model dx/dt = K x.
/// Files name it in lower case (`euler`, `exact`), as [`TimeModel::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum TimeModel {
    /// $x(t+1) - x(t) = K x(t)$: one micro step is one Euler step of Eq. (2)
    /// and $k_{ij}$ is the per-step switching probability of Eq. (5) (the
    /// reading of the issue). Default.
    #[default]
    Euler,
    /// $x(t+1) = e^{K} x(t)$: the exact flow of Eq. (2) over one step. The QP
    /// fits the one-step map $\Phi = e^K$ (columns summing to one) and K is
    /// its matrix logarithm. Recovers K from data made by exp(Kt).
    Exact,
}

impl TimeModel {
    /// The name files and flags use: `euler` or `exact`.
    pub fn name(self) -> &'static str {
        match self {
            TimeModel::Euler => "euler",
            TimeModel::Exact => "exact",
        }
    }
}

/// Sufficient statistics of the regression $y(s) \approx A\,x(s-1)$ over a
/// set of rows: $G = \sum x x^\top$, $H = \sum y x^\top$, $\sum \lVert y\rVert^2$.
/// With `Euler` y is $x(s) - x(s-1)$ and A is K; with `Exact` y is $x(s)$
/// and A is $\Phi$.
#[derive(Debug, Clone, PartialEq)]
pub struct RegressionMoments {
    /// $G = \sum x(s-1) x(s-1)^\top$.
    pub g: DMatrix<f64>,
    /// $H = \sum y(s) x(s-1)^\top$.
    pub h: DMatrix<f64>,
    /// $\sum \lVert y(s) \rVert^2$.
    pub yy: f64,
    /// Number of rows (repeat-steps).
    pub rows: usize,
}

impl RegressionMoments {
    /// Zero moments for M tasks.
    pub fn zero(tasks: usize) -> Self {
        Self { g: DMatrix::zeros(tasks, tasks), h: DMatrix::zeros(tasks, tasks), yy: 0.0, rows: 0 }
    }

    /// Moments of repeat `r` over the transition steps of `window`.
    pub fn of_repeat(obs: &Observations, r: usize, window: StepWindow, time: TimeModel) -> Self {
        let m = obs.tasks();
        let mut out = Self::zero(m);
        let mut x = DVector::zeros(m);
        let mut y = DVector::zeros(m);
        for s in window.first..=window.last {
            for i in 0..m {
                x[i] = obs.fraction(r, s - 1, i);
                let next = obs.fraction(r, s, i);
                y[i] = match time {
                    TimeModel::Euler => next - x[i],
                    TimeModel::Exact => next,
                };
            }
            out.g += &x * x.transpose();
            out.h += &y * x.transpose();
            out.yy += y.norm_squared();
            out.rows += 1;
        }
        out
    }

    /// Moments of a fraction trajectory x(0), ..., x(S) (e.g. the output of
    /// the macro model, or a micro mean) over the transition steps of `window`.
    pub fn of_trajectory(xs: &[DVector<f64>], window: StepWindow, time: TimeModel) -> Self {
        let m = xs.first().map_or(0, |x| x.len());
        let mut out = Self::zero(m);
        for s in window.first..=window.last {
            let x = &xs[s - 1];
            let y = match time {
                TimeModel::Euler => &xs[s] - x,
                TimeModel::Exact => xs[s].clone(),
            };
            out.g += x * x.transpose();
            out.h += &y * x.transpose();
            out.yy += y.norm_squared();
            out.rows += 1;
        }
        out
    }

    /// Adds `weight` copies of `other` (a bootstrap multiplicity).
    pub fn add_weighted(&mut self, other: &Self, weight: f64) {
        self.g += &other.g * weight;
        self.h += &other.h * weight;
        self.yy += other.yy * weight;
        self.rows += (weight as usize) * other.rows;
    }
}

/// Index of $A_{ji}$ (row j, column i of the M x M matrix) among the QP
/// variables: row-major, `j * M + i`.
pub fn var(m: usize, j: usize, i: usize) -> usize {
    j * m + i
}

/// The constant-rate least-squares problem of the issue:
///
/// $$\min_K \sum_{r,s} \lVert x_r(s) - x_r(s-1) - K x_r(s-1) \rVert^2$$
///
/// (divided by the number of rows, which only rescales), subject to the
/// structure of Eq. (1)-(3): $K_{ji} = k_{ij} \ge 0$ on the edges (i, j) of
/// G, $K_{ji} = 0$ off the graph, every column summing to zero, and
/// optionally detailed balance (Eq. 7) towards $\bar x$:
/// $k_{ij}\bar x_i = k_{ji} \bar x_j$. With [`TimeModel::Exact`] the
/// variable is $\Phi$, columns sum to one and the diagonal is nonnegative.
pub fn constant_rate_qp(
    moments: &RegressionMoments,
    graph: &TaskGraph,
    time: TimeModel,
    detailed_balance: Option<&DVector<f64>>,
) -> Result<QuadraticProgram, CalibrationError> {
    let m = graph.tasks();
    if moments.rows == 0 {
        return Err(CalibrationError::NoData { what: "no step to fit K on".into() });
    }
    let scale = 1.0 / moments.rows as f64;
    let mut p = Vec::new();
    let mut q = vec![0.0; m * m];
    for j in 0..m {
        for i in 0..m {
            for l in 0..m {
                p.push((var(m, j, i), var(m, j, l), 2.0 * scale * moments.g[(i, l)]));
            }
            q[var(m, j, i)] = -2.0 * scale * moments.h[(j, i)];
        }
    }
    let column_sum = match time {
        TimeModel::Euler => 0.0,
        TimeModel::Exact => 1.0,
    };
    let mut equalities = Vec::new();
    let mut inequalities = Vec::new();
    for i in 0..m {
        equalities
            .push(LinearRow { coefficients: (0..m).map(|j| (var(m, j, i), 1.0)).collect(), rhs: column_sum });
        for j in (0..m).filter(|&j| j != i) {
            if graph.has_edge(i, j) {
                inequalities.push(LinearRow { coefficients: vec![(var(m, j, i), -1.0)], rhs: 0.0 });
            } else {
                equalities.push(LinearRow { coefficients: vec![(var(m, j, i), 1.0)], rhs: 0.0 });
            }
        }
        if time == TimeModel::Exact {
            inequalities.push(LinearRow { coefficients: vec![(var(m, i, i), -1.0)], rhs: 0.0 });
        }
    }
    if let Some(x_bar) = detailed_balance {
        let x_bar = checked_distribution(x_bar, m)?;
        for i in 0..m {
            for j in (i + 1)..m {
                if graph.has_edge(i, j) || graph.has_edge(j, i) {
                    equalities.push(LinearRow {
                        coefficients: vec![(var(m, j, i), x_bar[i]), (var(m, i, j), -x_bar[j])],
                        rhs: 0.0,
                    });
                }
            }
        }
    }
    Ok(QuadraticProgram { n: m * m, p, q, equalities, inequalities })
}

/// Checks that `x` is a distribution over `m` tasks with positive entries
/// and returns it normalised.
pub fn checked_distribution(x: &DVector<f64>, m: usize) -> Result<DVector<f64>, CalibrationError> {
    let total: f64 = x.iter().sum();
    if x.len() != m || x.iter().any(|v| !v.is_finite() || *v <= 0.0) || total <= 0.0 {
        return Err(CalibrationError::InvalidOption {
            name: "x_bar".into(),
            value: format!("{:?}", x.as_slice()),
            allowed: format!("{m} positive numbers (they are normalised to sum to one)"),
        });
    }
    Ok(x / total)
}

/// A weighted linear least-squares problem $\min_\theta \sum_k w_k (y_k -
/// \phi_k^\top \theta)^2$ in normal-equation form, with the scale removed
/// ($P = 2\Phi^\top W \Phi / \sum w$, $q = -2 \Phi^\top W y / \sum w$).
/// Used by the feedback and surface fits, which add their own constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedLeastSquares {
    /// $\Phi^\top W \Phi$.
    pub ftwf: DMatrix<f64>,
    /// $\Phi^\top W y$.
    pub ftwy: DVector<f64>,
    /// $\sum w y^2$.
    pub ywy: f64,
    /// $\sum w$.
    pub weight: f64,
    /// Number of rows with positive weight.
    pub rows: usize,
}

impl WeightedLeastSquares {
    /// Empty sums for `k` basis functions.
    pub fn new(k: usize) -> Self {
        Self { ftwf: DMatrix::zeros(k, k), ftwy: DVector::zeros(k), ywy: 0.0, weight: 0.0, rows: 0 }
    }

    /// Adds the row (phi, y) with weight w.
    pub fn push(&mut self, phi: &[f64], y: f64, w: f64) {
        if w <= 0.0 {
            return;
        }
        for a in 0..phi.len() {
            self.ftwy[a] += w * phi[a] * y;
            for b in 0..phi.len() {
                self.ftwf[(a, b)] += w * phi[a] * phi[b];
            }
        }
        self.ywy += w * y * y;
        self.weight += w;
        self.rows += 1;
    }

    /// Writes this block into `qp` at variable offset `offset`.
    pub fn add_to(&self, qp: &mut QuadraticProgram, offset: usize) {
        let scale = if self.weight > 0.0 { 1.0 / self.weight } else { 0.0 };
        let k = self.ftwy.len();
        for a in 0..k {
            for b in 0..k {
                qp.p.push((offset + a, offset + b, 2.0 * scale * self.ftwf[(a, b)]));
            }
            qp.q[offset + a] -= 2.0 * scale * self.ftwy[a];
        }
    }

    /// The weighted sum of squares at `theta` (unscaled).
    pub fn residual(&self, theta: &[f64]) -> f64 {
        let t = DVector::from_column_slice(theta);
        let quad = (t.transpose() * &self.ftwf * &t)[(0, 0)];
        (quad - 2.0 * t.dot(&self.ftwy) + self.ywy).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structure_rows_match_the_graph() {
        let g = TaskGraph::new(3, vec![(0, 1), (1, 2), (2, 0)]).unwrap();
        let mut mom = RegressionMoments::zero(3);
        mom.rows = 1;
        let qp = constant_rate_qp(&mom, &g, TimeModel::Euler, None).unwrap();
        // 3 column sums + 3 zero entries off the cycle; 3 nonnegative edges.
        assert_eq!(qp.equalities.len(), 6);
        assert_eq!(qp.inequalities.len(), 3);
        let xb = DVector::from_vec(vec![1.0, 1.0, 2.0]);
        let qp = constant_rate_qp(&mom, &g, TimeModel::Exact, Some(&xb)).unwrap();
        // + 3 detailed-balance pairs; + 3 nonnegative diagonal entries.
        assert_eq!(qp.equalities.len(), 9);
        assert_eq!(qp.inequalities.len(), 6);
        // The pair (0, 1): k_01 xbar_0 - k_10 xbar_1 with xbar = (1/4, 1/4, 1/2).
        let db = &qp.equalities[6];
        assert_eq!(db.coefficients, vec![(var(3, 1, 0), 0.25), (var(3, 0, 1), -0.25)]);
    }

    #[test]
    fn a_bad_target_distribution_is_rejected() {
        let mut mom = RegressionMoments::zero(2);
        mom.rows = 1;
        let g = TaskGraph::complete(2);
        let bad = DVector::from_vec(vec![1.0, 0.0]);
        assert!(matches!(
            constant_rate_qp(&mom, &g, TimeModel::Euler, Some(&bad)),
            Err(CalibrationError::InvalidOption { .. })
        ));
    }

    #[test]
    fn weighted_least_squares_residual_matches_the_direct_sum() {
        let mut ls = WeightedLeastSquares::new(2);
        let rows = [([1.0, 0.5], 2.0, 3.0), ([1.0, -1.0], 0.5, 1.0), ([1.0, 2.0], 1.0, 0.5)];
        for (phi, y, w) in rows {
            ls.push(&phi, y, w);
        }
        let theta = [0.3, -0.7];
        let direct: f64 =
            rows.iter().map(|(phi, y, w)| w * (y - phi[0] * theta[0] - phi[1] * theta[1]).powi(2)).sum();
        assert!((ls.residual(&theta) - direct).abs() < 1e-12);
    }
}
