//! The task transition matrix K of Eq 2, in one convention.
//!
//! # Convention
//! forager writes the reaction-rate equation as $\dot x = K x$ (Eq 2) with
//! the state a **column** vector of task fractions. Eq 1 then fixes
//! $$K_{ji} = k_{ij} \ (i \ne j), \qquad K_{ii} = -\sum_{j \ne i} k_{ij},$$
//! so every **column** of K sums to zero and $\sum_i x_i$ is conserved
//! (Eq 12). The paper's Eq 3 instead writes $K_{ij} = k_{ij}$ with rows
//! summing to zero (the Markov-generator convention, which goes with a row
//! vector, $\dot x^\top = x^\top Q$), and its $K_{ii} = 1 - \sum_j k_{ij}$ is
//! the diagonal of the one-step transition matrix $I + Q$ of a discrete-time
//! chain, not of a rate matrix. Neither matches Eq 1 with a column vector;
//! forager follows Eq 1. [`RateMatrix::from_generator_rows`] accepts the
//! row convention and transposes it.

use crate::error::{MacroError, Result};
use crate::graph::TransitionGraph;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Relative tolerance for a column sum of a given K to count as zero.
pub const COLUMN_SUM_TOLERANCE: f64 = 1e-9;

/// One transition rate $k_{ij}$: the probability per unit time that a robot
/// doing task `from` (i) switches to task `to` (j) (Section II-B-1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    /// Task i the robots leave.
    pub from: usize,
    /// Task j the robots join.
    pub to: usize,
    /// $k_{ij} \ge 0$.
    pub value: f64,
}

/// A validated rate matrix K (Eq 2) over M tasks and the graph it lives on:
/// rates finite and non-negative, non-zero only on edges, columns summing
/// to zero (see the module docs for the convention).
#[derive(Debug, Clone, PartialEq)]
pub struct RateMatrix {
    k: DMatrix<f64>,
    graph: TransitionGraph,
}

impl RateMatrix {
    /// K from the rates $k_{ij}$ on the edges of `graph` (Eq 1). Edges with
    /// no rate listed have rate 0; a pair listed twice keeps the last value.
    pub fn from_rates(graph: TransitionGraph, rates: &[Rate]) -> Result<Self> {
        let m = graph.m();
        let mut k = DMatrix::zeros(m, m);
        for r in rates {
            for index in [r.from, r.to] {
                if index >= m {
                    return Err(MacroError::TaskOutOfRange { index, m });
                }
            }
            if r.from == r.to {
                return Err(MacroError::SelfLoop { task: r.from });
            }
            check_rate(r.from, r.to, r.value)?;
            if r.value != 0.0 && !graph.has_edge(r.from, r.to) {
                return Err(MacroError::RateWithoutEdge { from: r.from, to: r.to, value: r.value });
            }
            k[(r.to, r.from)] = r.value;
        }
        set_diagonal(&mut k);
        Ok(Self { k, graph })
    }

    /// K given in forager's convention, row-major (`rows[j][i]` = $k_{ij}$),
    /// as in `rates.json` and `forager macro --k`. The graph is the support
    /// of K (edges where $k_{ij} > 0$). Columns must sum to zero within
    /// [`COLUMN_SUM_TOLERANCE`] relative to the column's largest entry; the
    /// diagonal is then recomputed as minus the off-diagonal column sum so
    /// that mass is conserved to rounding.
    pub fn from_k_rows(rows: &[Vec<f64>]) -> Result<Self> {
        let m = rows.len();
        if m == 0 {
            return Err(MacroError::NoTasks);
        }
        let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
        if rows.iter().any(|r| r.len() != m) {
            return Err(MacroError::NotSquare { rows: m, cols });
        }
        Self::from_k(DMatrix::from_fn(m, m, |j, i| rows[j][i]))
    }

    /// K as a matrix in forager's convention (`k[(j, i)]` = $k_{ij}$); see
    /// [`RateMatrix::from_k_rows`].
    pub fn from_k(k: DMatrix<f64>) -> Result<Self> {
        let m = k.nrows();
        if m == 0 {
            return Err(MacroError::NoTasks);
        }
        if k.ncols() != m {
            return Err(MacroError::NotSquare { rows: m, cols: k.ncols() });
        }
        let mut edges = Vec::new();
        for i in 0..m {
            for j in (0..m).filter(|&j| j != i) {
                check_rate(i, j, k[(j, i)])?;
                if k[(j, i)] > 0.0 {
                    edges.push((i, j));
                }
            }
        }
        for i in 0..m {
            let column = k.column(i);
            let sum: f64 = column.iter().sum();
            let scale = column.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            if !sum.is_finite() || sum.abs() > COLUMN_SUM_TOLERANCE * scale {
                return Err(MacroError::ColumnSumNonZero { column: i, sum });
            }
        }
        let mut k = k;
        set_diagonal(&mut k);
        Ok(Self { k, graph: TransitionGraph::new(m, &edges)? })
    }

    /// K from a matrix in the paper's Eq 3 convention, `q[i][j]` = $k_{ij}$
    /// with rows summing to zero; stored transposed (module docs).
    pub fn from_generator_rows(q: &[Vec<f64>]) -> Result<Self> {
        let m = q.len();
        let cols = q.iter().map(Vec::len).max().unwrap_or(0);
        if m == 0 {
            return Err(MacroError::NoTasks);
        }
        if q.iter().any(|r| r.len() != m) {
            return Err(MacroError::NotSquare { rows: m, cols });
        }
        Self::from_k(DMatrix::from_fn(m, m, |j, i| q[i][j]))
    }

    /// The number of tasks M.
    pub fn m(&self) -> usize {
        self.k.nrows()
    }

    /// K itself: `k()[(j, i)]` = $k_{ij}$, columns sum to zero.
    pub fn k(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// K row by row (`rows[j][i]` = $k_{ij}$), the layout of `rates.json`.
    pub fn k_rows(&self) -> Vec<Vec<f64>> {
        (0..self.m()).map(|j| self.k.row(j).iter().copied().collect()).collect()
    }

    /// The rate $k_{ij}$ from task `from` to task `to` (0 on the diagonal).
    pub fn rate(&self, from: usize, to: usize) -> f64 {
        if from == to {
            0.0
        } else {
            self.k[(to, from)]
        }
    }

    /// The rates on the graph's edges, in row order of the edges.
    pub fn rates(&self) -> Vec<Rate> {
        self.graph
            .edges()
            .into_iter()
            .map(|(from, to)| Rate { from, to, value: self.rate(from, to) })
            .collect()
    }

    /// The declared transition graph.
    pub fn graph(&self) -> &TransitionGraph {
        &self.graph
    }

    /// The edges that carry a positive rate: what decides the equilibrium.
    pub fn support(&self) -> TransitionGraph {
        let edges: Vec<_> = self.graph.edges().into_iter().filter(|&(i, j)| self.rate(i, j) > 0.0).collect();
        TransitionGraph::new(self.m(), &edges).expect("edges of a valid graph")
    }

    /// `Ok` when the positive-rate graph is strongly connected, which gives
    /// the unique positive equilibrium that Section II-B-1 relies on
    /// (Halász et al.); else [`MacroError::NotStronglyConnected`].
    pub fn require_unique_equilibrium(&self) -> Result<()> {
        self.support().require_strongly_connected()
    }

    /// $K x$: the right-hand side of Eq 2, i.e. Eq 1 for every task.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let m = self.m();
        (0..m).map(|j| (0..m).map(|i| self.k[(j, i)] * x[i]).sum()).collect()
    }

    /// The largest rate leaving any task, $\max_i |K_{ii}|$: the stiffness
    /// scale for a time step.
    pub fn max_exit_rate(&self) -> f64 {
        (0..self.m()).fold(0.0, |a, i| a.max(-self.k[(i, i)]))
    }

    /// The same graph with every rate multiplied by `factor >= 0`.
    pub fn scaled(&self, factor: f64) -> Result<Self> {
        if !(factor.is_finite() && factor >= 0.0) {
            return Err(MacroError::InvalidParameter {
                name: "factor",
                value: factor,
                allowed: "a rate scale must be finite and >= 0",
            });
        }
        Ok(Self { k: &self.k * factor, graph: self.graph.clone() })
    }
}

fn check_rate(from: usize, to: usize, value: f64) -> Result<()> {
    if !value.is_finite() {
        Err(MacroError::NonFiniteRate { from, to, value })
    } else if value < 0.0 {
        Err(MacroError::NegativeRate { from, to, value })
    } else {
        Ok(())
    }
}

/// $K_{ii} = -\sum_{j \ne i} K_{ji}$ (Eq 1).
fn set_diagonal(k: &mut DMatrix<f64>) {
    for i in 0..k.ncols() {
        let off: f64 = (0..k.nrows()).filter(|&j| j != i).map(|j| k[(j, i)]).sum();
        k[(i, i)] = -off;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_task(a: f64, b: f64) -> RateMatrix {
        RateMatrix::from_rates(
            TransitionGraph::complete(2).unwrap(),
            &[Rate { from: 0, to: 1, value: a }, Rate { from: 1, to: 0, value: b }],
        )
        .unwrap()
    }

    #[test]
    fn eq1_places_k_ij_in_row_j_column_i() {
        let k = two_task(0.3, 0.2);
        assert_eq!(k.k_rows(), vec![vec![-0.3, 0.2], vec![0.3, -0.2]]);
        assert_eq!(k.rate(0, 1), 0.3);
        assert_eq!(k.rate(1, 0), 0.2);
        assert_eq!(k.apply(&[1.0, 0.0]), vec![-0.3, 0.3]);
        assert_eq!(k.max_exit_rate(), 0.3);
    }

    #[test]
    fn the_row_form_of_k_round_trips_and_the_generator_form_is_its_transpose() {
        let k = two_task(0.3, 0.2);
        assert_eq!(RateMatrix::from_k_rows(&k.k_rows()).unwrap(), k);
        let q = vec![vec![-0.3, 0.3], vec![0.2, -0.2]];
        assert_eq!(RateMatrix::from_generator_rows(&q).unwrap().k(), k.k());
    }

    #[test]
    fn invalid_k_is_rejected_with_the_offending_entry() {
        assert_eq!(
            RateMatrix::from_k_rows(&[vec![-0.3, -0.2], vec![0.3, 0.2]]),
            Err(MacroError::NegativeRate { from: 1, to: 0, value: -0.2 })
        );
        assert!(matches!(
            RateMatrix::from_k_rows(&[vec![-0.3, 0.2], vec![0.2, -0.2]]),
            Err(MacroError::ColumnSumNonZero { column: 0, .. })
        ));
        assert_eq!(
            RateMatrix::from_k_rows(&[vec![0.0, 0.0]]),
            Err(MacroError::NotSquare { rows: 1, cols: 2 })
        );
        assert!(matches!(
            RateMatrix::from_k_rows(&[vec![0.0, f64::NAN], vec![0.0, 0.0]]),
            Err(MacroError::NonFiniteRate { from: 1, to: 0, .. })
        ));
        assert_eq!(RateMatrix::from_k_rows(&[]), Err(MacroError::NoTasks));
    }

    #[test]
    fn rates_only_on_edges() {
        let g = TransitionGraph::new(3, &[(0, 1), (1, 2), (2, 0)]).unwrap();
        let err = RateMatrix::from_rates(g.clone(), &[Rate { from: 1, to: 0, value: 0.5 }]);
        assert_eq!(err, Err(MacroError::RateWithoutEdge { from: 1, to: 0, value: 0.5 }));
        let k = RateMatrix::from_rates(g, &[Rate { from: 0, to: 1, value: 0.5 }]).unwrap();
        assert_eq!(k.rates().len(), 3);
        // Edges 1->2 and 2->0 carry rate 0: the support is not strongly connected.
        assert_eq!(
            k.require_unique_equilibrium(),
            Err(MacroError::NotStronglyConnected { from: 0, unreachable: 2 })
        );
    }

    #[test]
    fn the_diagonal_is_recomputed_so_columns_sum_to_zero_to_rounding() {
        let k = RateMatrix::from_k_rows(&[
            vec![-0.7 + 1e-12, 0.1, 0.2],
            vec![0.3, -0.1, 0.2],
            vec![0.4, 0.0, -0.4],
        ])
        .unwrap();
        for i in 0..3 {
            let sum: f64 = k.k().column(i).iter().sum();
            assert!(sum.abs() <= 1e-16, "column {i} sums to {sum:e}");
        }
        assert_eq!(k.scaled(2.0).unwrap().rate(0, 2), 0.8);
        assert!(k.scaled(-1.0).is_err());
    }
}
