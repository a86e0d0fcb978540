//! The transition graph G = (V, E) of Section II-B-1.

use crate::error::{MacroError, Result};

/// The directed graph of allowed task changes: vertex `i` is task `i`
/// (0-based), edge `(i, j)` means a robot doing task `i` may switch to task
/// `j` (Section II-B-1). Self-loops are not edges.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TransitionGraph {
    m: usize,
    /// Row-major adjacency: `adj[i * m + j]` is edge i -> j.
    adj: Vec<bool>,
}

impl TransitionGraph {
    /// A graph over `m` tasks with the given edges `(from, to)`.
    pub fn new(m: usize, edges: &[(usize, usize)]) -> Result<Self> {
        if m == 0 {
            return Err(MacroError::NoTasks);
        }
        let mut graph = Self { m, adj: vec![false; m * m] };
        for &(i, j) in edges {
            for index in [i, j] {
                if index >= m {
                    return Err(MacroError::TaskOutOfRange { index, m });
                }
            }
            if i == j {
                return Err(MacroError::SelfLoop { task: i });
            }
            graph.adj[i * m + j] = true;
        }
        Ok(graph)
    }

    /// The complete graph: every task can change to every other task.
    pub fn complete(m: usize) -> Result<Self> {
        let edges: Vec<_> =
            (0..m).flat_map(|i| (0..m).filter(move |&j| j != i).map(move |j| (i, j))).collect();
        Self::new(m, &edges)
    }

    /// The number of tasks M.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Whether a robot doing task `from` may switch to task `to`.
    pub fn has_edge(&self, from: usize, to: usize) -> bool {
        from < self.m && to < self.m && self.adj[from * self.m + to]
    }

    /// All edges `(from, to)` in row order.
    pub fn edges(&self) -> Vec<(usize, usize)> {
        (0..self.m)
            .flat_map(|i| (0..self.m).map(move |j| (i, j)))
            .filter(|&(i, j)| self.has_edge(i, j))
            .collect()
    }

    /// `Ok` when a path exists between any two tasks (Section II-B-1), else
    /// [`MacroError::NotStronglyConnected`] naming a pair with no path.
    ///
    /// Searches forward from task 0 (every task reachable from 0) and
    /// backward (0 reachable from every task); both together are strong
    /// connectivity.
    pub fn require_strongly_connected(&self) -> Result<()> {
        let forward = self.reachable_from(0, false);
        if let Some(v) = forward.iter().position(|&r| !r) {
            return Err(MacroError::NotStronglyConnected { from: 0, unreachable: v });
        }
        let backward = self.reachable_from(0, true);
        if let Some(v) = backward.iter().position(|&r| !r) {
            return Err(MacroError::NotStronglyConnected { from: v, unreachable: 0 });
        }
        Ok(())
    }

    /// Whether the graph is strongly connected.
    pub fn is_strongly_connected(&self) -> bool {
        self.require_strongly_connected().is_ok()
    }

    fn reachable_from(&self, start: usize, reversed: bool) -> Vec<bool> {
        let mut seen = vec![false; self.m];
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(v) = stack.pop() {
            for (w, seen_w) in seen.iter_mut().enumerate() {
                let edge = if reversed { self.has_edge(w, v) } else { self.has_edge(v, w) };
                if edge && !*seen_w {
                    *seen_w = true;
                    stack.push(w);
                }
            }
        }
        seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_directed_cycle_is_strongly_connected() {
        let g = TransitionGraph::new(4, &[(0, 1), (1, 2), (2, 3), (3, 0)]).unwrap();
        assert!(g.is_strongly_connected());
        assert_eq!(g.edges(), vec![(0, 1), (1, 2), (2, 3), (3, 0)]);
    }

    #[test]
    fn a_chain_names_the_task_that_cannot_get_back() {
        let g = TransitionGraph::new(3, &[(0, 1), (1, 2), (1, 0)]).unwrap();
        assert_eq!(
            g.require_strongly_connected(),
            Err(MacroError::NotStronglyConnected { from: 2, unreachable: 0 })
        );
        let g = TransitionGraph::new(3, &[(0, 1), (1, 0), (2, 0)]).unwrap();
        assert_eq!(
            g.require_strongly_connected(),
            Err(MacroError::NotStronglyConnected { from: 0, unreachable: 2 })
        );
    }

    #[test]
    fn bad_edges_are_rejected() {
        assert_eq!(TransitionGraph::new(0, &[]), Err(MacroError::NoTasks));
        assert_eq!(TransitionGraph::new(2, &[(0, 2)]), Err(MacroError::TaskOutOfRange { index: 2, m: 2 }));
        assert_eq!(TransitionGraph::new(2, &[(1, 1)]), Err(MacroError::SelfLoop { task: 1 }));
    }

    #[test]
    fn one_task_is_trivially_connected_and_complete_graphs_have_all_pairs() {
        assert!(TransitionGraph::new(1, &[]).unwrap().is_strongly_connected());
        let g = TransitionGraph::complete(3).unwrap();
        assert_eq!(g.edges().len(), 6);
        assert!(!g.has_edge(1, 1));
        assert!(!TransitionGraph::new(2, &[(0, 1)]).unwrap().is_strongly_connected());
    }
}
