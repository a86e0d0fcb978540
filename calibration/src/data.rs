//! In-memory tables of a micro run and their validated, dense form.
//!
//! The command line reads `runs.csv` and `transitions.csv` into [`RunRow`]s
//! and [`Transition`]s; [`Observations::new`] checks them once and lays them
//! out as dense arrays indexed by repeat, step and task.

use crate::error::CalibrationError;
use std::collections::BTreeMap;

/// One row of `runs.csv`: the task counts of one repeat at one step.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// Repeat index as written by the simulation.
    pub repeat: u64,
    /// Step (0 = initial state).
    pub step: u64,
    /// n_i(t): robots doing task i at this step.
    pub n_per_task: Vec<u32>,
    /// Objects lying in the cache (transfer) area at this step, if recorded.
    pub cache_objects: Option<u32>,
}

/// One row of `transitions.csv`: robot `robot` of repeat `repeat` changed
/// from task `from` to task `to` during the update from `step - 1` to `step`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Transition {
    /// Repeat index.
    pub repeat: u64,
    /// Step at which the change is recorded (>= 1).
    pub step: u64,
    /// Robot index (kept for provenance; the estimators do not need it).
    pub robot: u64,
    /// Task left.
    pub from: usize,
    /// Task taken.
    pub to: usize,
}

/// A range of transition steps `first..=last` (both >= 1). Transitions at
/// step s are divided by the counts at step s - 1, so a window uses the
/// counts at steps `first - 1 ..= last - 1` as exposure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepWindow {
    /// First transition step.
    pub first: usize,
    /// Last transition step (inclusive).
    pub last: usize,
}

impl StepWindow {
    /// Every transition step of a run with steps 0..=`steps`.
    pub fn whole(steps: usize) -> Self {
        Self { first: 1, last: steps }
    }

    /// The steady-state window of `summary.json` (`from_step`, `to_step` are
    /// states): the transitions that happen between those two states.
    pub fn between_states(from_step: usize, to_step: usize) -> Self {
        Self { first: from_step + 1, last: to_step }
    }

    /// Number of transition steps in the window.
    pub fn len(&self) -> usize {
        self.last + 1 - self.first
    }

    /// True if the window holds no step.
    pub fn is_empty(&self) -> bool {
        self.last < self.first
    }
}

/// The directed task graph G = (V, E) of Section II-B-1: an edge (i, j) means
/// a robot doing task i may switch to task j.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskGraph {
    tasks: usize,
    edges: Vec<(usize, usize)>,
}

impl TaskGraph {
    /// Every ordered pair i != j is an edge (the foraging task of the paper:
    /// harvesting <-> storing).
    pub fn complete(tasks: usize) -> Self {
        let edges =
            (0..tasks).flat_map(|i| (0..tasks).filter(move |&j| j != i).map(move |j| (i, j))).collect();
        Self { tasks, edges }
    }

    /// A chain of `tasks` tasks, 0 - 1 - ... - (M-1): each task may switch to
    /// its neighbours only (issue 12's chains, K tridiagonal). Edges in the
    /// order (0, 1), (1, 0), (1, 2), (2, 1), ...; for two tasks this is
    /// [`TaskGraph::complete`]`(2)`, edge for edge and in the same order.
    pub fn chain(tasks: usize) -> Self {
        let edges = (1..tasks).flat_map(|j| [(j - 1, j), (j, j - 1)]).collect();
        Self { tasks, edges }
    }

    /// A graph with the given edges; rejects loops, duplicates and indices
    /// outside `0..tasks`.
    pub fn new(tasks: usize, edges: Vec<(usize, usize)>) -> Result<Self, CalibrationError> {
        if tasks < 2 {
            return Err(CalibrationError::BadGraph {
                detail: format!("{tasks} task(s); at least 2 are needed"),
            });
        }
        let mut seen = std::collections::BTreeSet::new();
        for &(i, j) in &edges {
            if i >= tasks || j >= tasks || i == j || !seen.insert((i, j)) {
                return Err(CalibrationError::BadGraph {
                    detail: format!("edge ({i}, {j}) is a loop, a duplicate or out of 0..{tasks}"),
                });
            }
        }
        Ok(Self { tasks, edges })
    }

    /// Number of tasks M.
    pub fn tasks(&self) -> usize {
        self.tasks
    }

    /// The edges (i, j) in a fixed order: this order is the order of every
    /// per-edge result of the crate.
    pub fn edges(&self) -> &[(usize, usize)] {
        &self.edges
    }

    /// True if (i, j) is an edge.
    pub fn has_edge(&self, i: usize, j: usize) -> bool {
        self.edges.contains(&(i, j))
    }
}

/// Validated observations of a micro run: counts n_i per repeat and step,
/// transition counts n_i^j per repeat and step, and the cache occupancy.
#[derive(Debug, Clone, PartialEq)]
pub struct Observations {
    tasks: usize,
    repeats: usize,
    /// Last step S; steps are 0..=S.
    steps: usize,
    /// counts[(r * (S + 1) + s) * M + i]
    counts: Vec<u32>,
    /// moves[(r * (S + 1) + s) * M * M + i * M + j]: transitions i -> j recorded at step s.
    moves: Vec<u32>,
    /// cache[r * (S + 1) + s], when every row had it.
    cache: Option<Vec<u32>>,
    repeat_ids: Vec<u64>,
}

impl Observations {
    /// Checks the tables and lays them out densely.
    ///
    /// Every repeat must hold every step 0..=S exactly once; transitions must
    /// name known repeats, steps 1..=S, tasks in `0..tasks` with `from != to`,
    /// and at step s no more robots may leave task i than were in it at s - 1.
    pub fn new(tasks: usize, runs: &[RunRow], transitions: &[Transition]) -> Result<Self, CalibrationError> {
        if tasks < 2 {
            return Err(CalibrationError::BadGraph {
                detail: format!("{tasks} task(s); at least 2 are needed"),
            });
        }
        if runs.is_empty() {
            return Err(CalibrationError::NoData { what: "the run table has no row".into() });
        }
        let mut by_repeat: BTreeMap<u64, Vec<&RunRow>> = BTreeMap::new();
        for row in runs {
            if row.n_per_task.len() != tasks {
                return Err(CalibrationError::RaggedRuns {
                    detail: format!(
                        "repeat {} step {}: {} task counts, expected {tasks}",
                        row.repeat,
                        row.step,
                        row.n_per_task.len()
                    ),
                });
            }
            by_repeat.entry(row.repeat).or_default().push(row);
        }
        let repeat_ids: Vec<u64> = by_repeat.keys().copied().collect();
        let repeats = repeat_ids.len();
        let steps = by_repeat.values().next().map_or(0, |rows| rows.len()) - 1;
        if steps == 0 {
            return Err(CalibrationError::NoData { what: "the runs hold only step 0".into() });
        }
        let stride = steps + 1;
        let mut counts = vec![0u32; repeats * stride * tasks];
        let has_cache = runs.iter().all(|r| r.cache_objects.is_some());
        let mut cache = vec![0u32; repeats * stride];
        for (r, (id, rows)) in by_repeat.iter().enumerate() {
            if rows.len() != stride {
                return Err(CalibrationError::RaggedRuns {
                    detail: format!(
                        "repeat {id} has {} rows, repeat {} has {stride}",
                        rows.len(),
                        repeat_ids[0]
                    ),
                });
            }
            let mut seen = vec![false; stride];
            for row in rows {
                let s = row.step as usize;
                if s > steps || seen[s] {
                    return Err(CalibrationError::RaggedRuns {
                        detail: format!("repeat {id}: step {} is repeated or outside 0..={steps}", row.step),
                    });
                }
                seen[s] = true;
                let at = (r * stride + s) * tasks;
                counts[at..at + tasks].copy_from_slice(&row.n_per_task);
                cache[r * stride + s] = row.cache_objects.unwrap_or(0);
            }
        }
        let index: BTreeMap<u64, usize> = repeat_ids.iter().enumerate().map(|(r, &id)| (id, r)).collect();
        let mut moves = vec![0u32; repeats * stride * tasks * tasks];
        for t in transitions {
            let context = format!("transition repeat {} step {} robot {}", t.repeat, t.step, t.robot);
            for task in [t.from, t.to] {
                if task >= tasks {
                    return Err(CalibrationError::TaskOutOfRange { task, tasks, context });
                }
            }
            if t.from == t.to {
                return Err(CalibrationError::InconsistentTransition {
                    detail: format!("{context}: from and to are both task {}", t.from),
                });
            }
            let r = *index.get(&t.repeat).ok_or_else(|| CalibrationError::InconsistentTransition {
                detail: format!("{context}: repeat not in the run table"),
            })?;
            let s = t.step as usize;
            if s == 0 || s > steps {
                return Err(CalibrationError::InconsistentTransition {
                    detail: format!("{context}: step outside 1..={steps}"),
                });
            }
            moves[(r * stride + s) * tasks * tasks + t.from * tasks + t.to] += 1;
        }
        let obs =
            Self { tasks, repeats, steps, counts, moves, cache: has_cache.then_some(cache), repeat_ids };
        obs.check_departures()?;
        Ok(obs)
    }

    fn check_departures(&self) -> Result<(), CalibrationError> {
        for r in 0..self.repeats {
            for s in 1..=self.steps {
                for i in 0..self.tasks {
                    let out: u32 = (0..self.tasks).map(|j| self.moves_at(r, s, i, j)).sum();
                    if out > self.count(r, s - 1, i) {
                        return Err(CalibrationError::InconsistentTransition {
                            detail: format!(
                                "repeat {} step {s}: {out} robots leave task {i} but only {} were in it at step {}",
                                self.repeat_ids[r],
                                self.count(r, s - 1, i),
                                s - 1
                            ),
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Pools several validated runs of the same set-up: the repeats of
    /// `others` follow those of `self` (their ids are renumbered 0..).
    pub fn pooled(parts: &[Observations]) -> Result<Self, CalibrationError> {
        let first =
            parts.first().ok_or_else(|| CalibrationError::NoData { what: "no run to pool".into() })?;
        for p in parts {
            if p.tasks != first.tasks || p.steps != first.steps {
                return Err(CalibrationError::RaggedRuns {
                    detail: format!(
                        "cannot pool a run of {} tasks x {} steps with one of {} tasks x {} steps",
                        p.tasks, p.steps, first.tasks, first.steps
                    ),
                });
            }
        }
        let repeats = parts.iter().map(|p| p.repeats).sum();
        let cache = parts.iter().map(|p| p.cache.clone()).collect::<Option<Vec<_>>>().map(|v| v.concat());
        Ok(Self {
            tasks: first.tasks,
            repeats,
            steps: first.steps,
            counts: parts.iter().flat_map(|p| p.counts.iter().copied()).collect(),
            moves: parts.iter().flat_map(|p| p.moves.iter().copied()).collect(),
            cache,
            repeat_ids: (0..repeats as u64).collect(),
        })
    }

    /// Number of tasks M.
    pub fn tasks(&self) -> usize {
        self.tasks
    }

    /// Number of repeats R.
    pub fn repeats(&self) -> usize {
        self.repeats
    }

    /// Last step S (the runs hold steps 0..=S).
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The repeat ids, in the order of the repeat index used everywhere else.
    pub fn repeat_ids(&self) -> &[u64] {
        &self.repeat_ids
    }

    /// n_i at step `s` of repeat index `r`.
    pub fn count(&self, r: usize, s: usize, i: usize) -> u32 {
        self.counts[(r * (self.steps + 1) + s) * self.tasks + i]
    }

    /// N at step `s` of repeat `r`: the sum of the task counts.
    pub fn robots(&self, r: usize, s: usize) -> u32 {
        (0..self.tasks).map(|i| self.count(r, s, i)).sum()
    }

    /// x_i = n_i / N at step `s` of repeat `r` (0 if no robot is left).
    pub fn fraction(&self, r: usize, s: usize, i: usize) -> f64 {
        let n = self.robots(r, s);
        if n == 0 {
            0.0
        } else {
            f64::from(self.count(r, s, i)) / f64::from(n)
        }
    }

    /// n_i^j: transitions i -> j recorded at step `s` of repeat `r`.
    pub fn moves_at(&self, r: usize, s: usize, i: usize, j: usize) -> u32 {
        self.moves[(r * (self.steps + 1) + s) * self.tasks * self.tasks + i * self.tasks + j]
    }

    /// The first recorded transition that is not an edge of `graph`, as
    /// (repeat index, step, from, to), in repeat, step, from, to order.
    pub fn first_move_off(&self, graph: &TaskGraph) -> Option<(usize, usize, usize, usize)> {
        let m = self.tasks;
        (0..self.repeats).find_map(|r| {
            (0..=self.steps).find_map(|s| {
                (0..m).find_map(|i| {
                    (0..m)
                        .find(|&j| j != i && !graph.has_edge(i, j) && self.moves_at(r, s, i, j) > 0)
                        .map(|j| (r, s, i, j))
                })
            })
        })
    }

    /// Objects in the cache at step `s` of repeat `r`, if recorded.
    pub fn cache_objects(&self, r: usize, s: usize) -> Option<u32> {
        self.cache.as_ref().map(|c| c[r * (self.steps + 1) + s])
    }

    /// True if the cache occupancy was recorded for every row.
    pub fn has_cache(&self) -> bool {
        self.cache.is_some()
    }

    /// Mean fraction x_i over repeats at step `s` (the micro mean of Fig. 3).
    pub fn mean_fraction(&self, s: usize, i: usize) -> f64 {
        (0..self.repeats).map(|r| self.fraction(r, s, i)).sum::<f64>() / self.repeats as f64
    }

    /// Count changes that the transitions do not explain:
    /// sum over repeats, steps and tasks of |n_i(s) - n_i(s-1) - (in - out)|.
    /// Zero for a closed swarm; events that add or remove robots show here.
    pub fn unexplained_changes(&self) -> u64 {
        let mut total = 0u64;
        for r in 0..self.repeats {
            for s in 1..=self.steps {
                for i in 0..self.tasks {
                    let inflow: i64 = (0..self.tasks).map(|j| i64::from(self.moves_at(r, s, j, i))).sum();
                    let outflow: i64 = (0..self.tasks).map(|j| i64::from(self.moves_at(r, s, i, j))).sum();
                    let change = i64::from(self.count(r, s, i)) - i64::from(self.count(r, s - 1, i));
                    total += (change - inflow + outflow).unsigned_abs();
                }
            }
        }
        total
    }

    /// Checks that `window` lies inside 1..=S.
    pub fn check_window(&self, window: StepWindow) -> Result<(), CalibrationError> {
        if window.first == 0 || window.is_empty() || window.last > self.steps {
            return Err(CalibrationError::BadWindow {
                first: window.first,
                last: window.last,
                steps: self.steps,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(repeat: u64, step: u64, n: [u32; 2]) -> RunRow {
        RunRow { repeat, step, n_per_task: n.to_vec(), cache_objects: Some(0) }
    }

    fn tr(repeat: u64, step: u64, from: usize, to: usize) -> Transition {
        Transition { repeat, step, robot: 0, from, to }
    }

    #[test]
    fn dense_layout_reads_back_the_rows_in_any_order() {
        let runs = vec![row(7, 1, [2, 1]), row(7, 0, [3, 0]), row(3, 0, [3, 0]), row(3, 1, [3, 0])];
        let obs = Observations::new(2, &runs, &[tr(7, 1, 0, 1)]).unwrap();
        assert_eq!(obs.repeats(), 2);
        assert_eq!(obs.steps(), 1);
        assert_eq!(obs.repeat_ids(), &[3, 7]);
        assert_eq!(obs.count(1, 1, 0), 2);
        assert_eq!(obs.moves_at(1, 1, 0, 1), 1);
        assert_eq!(obs.moves_at(0, 1, 0, 1), 0);
        assert_eq!(obs.unexplained_changes(), 0);
        assert!((obs.mean_fraction(1, 1) - 1.0 / 6.0).abs() < 1e-15);
    }

    #[test]
    fn more_departures_than_robots_is_rejected() {
        let runs = vec![row(0, 0, [1, 1]), row(0, 1, [0, 2])];
        let err = Observations::new(2, &runs, &[tr(0, 1, 0, 1), tr(0, 1, 0, 1)]).unwrap_err();
        assert!(matches!(err, CalibrationError::InconsistentTransition { .. }), "{err}");
    }

    #[test]
    fn ragged_grids_bad_steps_and_bad_tasks_are_rejected() {
        let ragged = vec![row(0, 0, [1, 1]), row(0, 1, [1, 1]), row(1, 0, [1, 1])];
        assert!(matches!(Observations::new(2, &ragged, &[]), Err(CalibrationError::RaggedRuns { .. })));
        let dup = vec![row(0, 0, [1, 1]), row(0, 0, [1, 1])];
        assert!(matches!(Observations::new(2, &dup, &[]), Err(CalibrationError::RaggedRuns { .. })));
        let ok = vec![row(0, 0, [1, 1]), row(0, 1, [1, 1])];
        assert!(matches!(
            Observations::new(2, &ok, &[tr(0, 0, 0, 1)]),
            Err(CalibrationError::InconsistentTransition { .. })
        ));
        assert!(matches!(
            Observations::new(2, &ok, &[tr(0, 1, 0, 2)]),
            Err(CalibrationError::TaskOutOfRange { task: 2, .. })
        ));
        assert!(matches!(
            Observations::new(2, &ok, &[tr(5, 1, 0, 1)]),
            Err(CalibrationError::InconsistentTransition { .. })
        ));
    }

    #[test]
    fn removed_robots_show_as_unexplained_changes() {
        let runs = vec![row(0, 0, [2, 2]), row(0, 1, [2, 0])];
        let obs = Observations::new(2, &runs, &[]).unwrap();
        assert_eq!(obs.unexplained_changes(), 2);
    }

    #[test]
    fn pooling_appends_repeats() {
        let a = Observations::new(2, &[row(0, 0, [2, 0]), row(0, 1, [1, 1])], &[tr(0, 1, 0, 1)]).unwrap();
        let b = Observations::new(2, &[row(4, 0, [2, 0]), row(4, 1, [2, 0])], &[]).unwrap();
        let p = Observations::pooled(&[a, b]).unwrap();
        assert_eq!(p.repeats(), 2);
        assert_eq!(p.moves_at(0, 1, 0, 1), 1);
        assert_eq!(p.count(1, 1, 0), 2);
    }

    #[test]
    fn graph_rejects_loops_and_duplicates() {
        assert!(TaskGraph::new(2, vec![(0, 0)]).is_err());
        assert!(TaskGraph::new(2, vec![(0, 1), (0, 1)]).is_err());
        assert!(TaskGraph::new(3, vec![(0, 3)]).is_err());
        let g = TaskGraph::complete(3);
        assert_eq!(g.edges().len(), 6);
        assert!(g.has_edge(2, 0));
        assert_eq!(TaskGraph::chain(2), TaskGraph::complete(2));
        let c = TaskGraph::chain(4);
        assert_eq!(c.edges(), &[(0, 1), (1, 0), (1, 2), (2, 1), (2, 3), (3, 2)]);
        assert!(!c.has_edge(0, 2) && !c.has_edge(3, 0));
    }
}
