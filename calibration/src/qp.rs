//! The solver adapter: the only file that touches clarabel.
//!
//! A [`QuadraticProgram`] (built by `problem.rs`) is
//! $\min_v \tfrac12 v^\top P v + q^\top v$ subject to $E v = f$ and
//! $G v \le h$. Clarabel's standard form is $A v + s = b$ with $s$ in a
//! product of cones listed in row order of $A$: the equalities go first with
//! a zero cone, then the inequalities with a nonnegative cone. Clarabel reads
//! only the upper triangle of $P$.

use crate::error::CalibrationError;
use crate::problem::QuadraticProgram;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use serde::{Deserialize, Serialize};

/// What the QP solver reports beside the solution. Read back from a file,
/// a field left out takes its default (an empty status, zeros), so that a
/// hand-written report need only hold what its reader uses.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SolverReport {
    /// Clarabel's status (`Solved`, `AlmostSolved`, ...).
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Objective value $\tfrac12 v^\top P v + q^\top v$ at the solution.
    pub objective: f64,
    /// Primal residual at the solution.
    pub primal_residual: f64,
    /// Dual residual at the solution.
    pub dual_residual: f64,
}

/// Tolerances tighter than clarabel's defaults (1e-8): the synthetic checks
/// recover rates of order 1e-2 to 1e-6 absolute, which needs a small gap.
const TOLERANCE: f64 = 1e-11;

/// Solves `qp` with clarabel. Returns the minimiser and the report; a status
/// other than `Solved` / `AlmostSolved` is an error naming `problem`.
pub(crate) fn solve(
    problem: &'static str,
    qp: &QuadraticProgram,
) -> Result<(Vec<f64>, SolverReport), CalibrationError> {
    let n = qp.n;
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for &(r, c, v) in &qp.p {
        if r <= c {
            pi.push(r);
            pj.push(c);
            pv.push(v);
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
    let rows = qp.equalities.len() + qp.inequalities.len();
    let (mut ai, mut aj, mut av, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (row, lin) in qp.equalities.iter().chain(&qp.inequalities).enumerate() {
        for &(col, v) in &lin.coefficients {
            ai.push(row);
            aj.push(col);
            av.push(v);
        }
        b.push(lin.rhs);
    }
    let a = CscMatrix::new_from_triplets(rows, n, ai, aj, av);
    let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
    if !qp.equalities.is_empty() {
        cones.push(ZeroConeT(qp.equalities.len()));
    }
    if !qp.inequalities.is_empty() {
        cones.push(NonnegativeConeT(qp.inequalities.len()));
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(400)
        .tol_gap_abs(TOLERANCE)
        .tol_gap_rel(TOLERANCE)
        .tol_feas(TOLERANCE)
        .build()
        .map_err(|e| CalibrationError::SolverSetup { problem, detail: e.to_string() })?;
    let mut solver = DefaultSolver::new(&p, &qp.q, &a, &b, &cones, settings)
        .map_err(|e| CalibrationError::SolverSetup { problem, detail: e.to_string() })?;
    solver.solve();
    let sol = &solver.solution;
    let report = SolverReport {
        status: format!("{:?}", sol.status),
        iterations: sol.iterations,
        objective: sol.obj_val,
        primal_residual: sol.r_prim,
        dual_residual: sol.r_dual,
    };
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok((sol.x.clone(), report)),
        _ => Err(CalibrationError::Solver { problem, status: report.status, iterations: report.iterations }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::LinearRow;

    /// min (v0 - 1)^2 + (v1 - 2)^2 s.t. v0 + v1 = 1, v0 >= 0.5:
    /// the unconstrained projection onto the line is (0, 1), the bound moves
    /// it to (0.5, 0.5).
    #[test]
    fn equality_and_inequality_rows_go_to_the_right_cones() {
        let qp = QuadraticProgram {
            n: 2,
            p: vec![(0, 0, 2.0), (1, 1, 2.0)],
            q: vec![-2.0, -4.0],
            equalities: vec![LinearRow { coefficients: vec![(0, 1.0), (1, 1.0)], rhs: 1.0 }],
            inequalities: vec![LinearRow { coefficients: vec![(0, -1.0)], rhs: -0.5 }],
        };
        let (v, report) = solve("test", &qp).unwrap();
        assert_eq!(report.status, "Solved");
        assert!((v[0] - 0.5).abs() < 1e-8 && (v[1] - 0.5).abs() < 1e-8, "{v:?}");
    }

    #[test]
    fn an_infeasible_problem_is_an_error() {
        let qp = QuadraticProgram {
            n: 1,
            p: vec![(0, 0, 1.0)],
            q: vec![0.0],
            equalities: vec![LinearRow { coefficients: vec![(0, 1.0)], rhs: 1.0 }],
            inequalities: vec![LinearRow { coefficients: vec![(0, 1.0)], rhs: 0.0 }],
        };
        let err = solve("infeasible test", &qp).unwrap_err();
        assert!(matches!(err, CalibrationError::Solver { .. }), "{err}");
    }
}
