//! Count estimates of the transition rates (Eq. 5) with bootstrap intervals.
//!
//! The paper defines the rate from task i to task j as
//! $k_{ij}(t) = n_i^j(t) / n_i(t)$ (Eq. 5): the share of the robots doing task
//! i that switch to j per unit time. With the recording convention of
//! `transitions.csv` (a change at step s happens during the update from
//! s - 1 to s) the per-step estimate is
//!
//! $$\hat k_{ij}(s) = \frac{\sum_r n_{i,r}^j(s)}{\sum_r n_{i,r}(s-1)},$$
//!
//! pooled over the repeats r. Over a window W of transition steps the same
//! ratio of sums is taken over s in W: transitions i -> j divided by the
//! robot-steps spent in i. For a chain with constant per-step switching
//! probabilities this is the maximum-likelihood estimate.
//!
//! Intervals: percentile bootstrap over repeats (repeats are the independent
//! units; steps within a repeat are not). With fewer than two repeats no
//! interval is given.

use crate::data::{Observations, StepWindow, TaskGraph};
use crate::error::CalibrationError;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// How to draw bootstrap replicates over repeats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bootstrap {
    /// Number of replicates B.
    pub replicates: usize,
    /// Seed of the resampling stream (Pcg64Mcg).
    pub seed: u64,
}

impl Default for Bootstrap {
    /// 400 replicates, seed 1.
    fn default() -> Self {
        Self { replicates: 400, seed: 1 }
    }
}

impl Bootstrap {
    /// The multiplicity of each repeat in each replicate: `B` vectors of
    /// length `repeats` whose entries sum to `repeats`. Empty if `repeats < 2`.
    pub fn multiplicities(&self, repeats: usize) -> Vec<Vec<u32>> {
        if repeats < 2 {
            return Vec::new();
        }
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        (0..self.replicates)
            .map(|_| {
                let mut m = vec![0u32; repeats];
                for _ in 0..repeats {
                    m[rng.random_range(0..repeats)] += 1;
                }
                m
            })
            .collect()
    }
}

/// A rate estimate for one edge over one window.
#[derive(Debug, Clone, PartialEq)]
pub struct RateEstimate {
    /// Task left (i).
    pub from: usize,
    /// Task taken (j).
    pub to: usize,
    /// $\hat k_{ij}$; `None` when no robot-step was spent in i.
    pub value: Option<f64>,
    /// Percentile-bootstrap 95% interval; `None` with fewer than two repeats
    /// or when most replicates have no exposure.
    pub ci95: Option<[f64; 2]>,
    /// Transitions i -> j counted (all repeats).
    pub transitions: u64,
    /// Robot-steps spent in i (the exposure, all repeats).
    pub robot_steps: u64,
}

/// Per-repeat cumulative sums, so that any window is two look-ups.
struct Cumulative {
    steps: usize,
    edges: Vec<(usize, usize)>,
    /// moves[r][e][s]: transitions on edge e at steps 1..=s.
    moves: Vec<Vec<Vec<u64>>>,
    /// exposure[r][e][s]: sum of n_from(s' - 1) for s' in 1..=s.
    exposure: Vec<Vec<Vec<u64>>>,
}

impl Cumulative {
    fn new(obs: &Observations, graph: &TaskGraph) -> Self {
        let steps = obs.steps();
        let edges = graph.edges().to_vec();
        let mut moves = Vec::with_capacity(obs.repeats());
        let mut exposure = Vec::with_capacity(obs.repeats());
        for r in 0..obs.repeats() {
            let mut m_r = Vec::with_capacity(edges.len());
            let mut e_r = Vec::with_capacity(edges.len());
            for &(i, j) in &edges {
                let mut m = vec![0u64; steps + 1];
                let mut e = vec![0u64; steps + 1];
                for s in 1..=steps {
                    m[s] = m[s - 1] + u64::from(obs.moves_at(r, s, i, j));
                    e[s] = e[s - 1] + u64::from(obs.count(r, s - 1, i));
                }
                m_r.push(m);
                e_r.push(e);
            }
            moves.push(m_r);
            exposure.push(e_r);
        }
        Self { steps, edges, moves, exposure }
    }

    fn window(&self, r: usize, e: usize, w: StepWindow) -> (u64, u64) {
        let m = &self.moves[r][e];
        let x = &self.exposure[r][e];
        (m[w.last] - m[w.first - 1], x[w.last] - x[w.first - 1])
    }

    fn estimate(&self, e: usize, w: StepWindow, resamples: &[Vec<u32>]) -> RateEstimate {
        let repeats = self.moves.len();
        let per_repeat: Vec<(u64, u64)> = (0..repeats).map(|r| self.window(r, e, w)).collect();
        let transitions: u64 = per_repeat.iter().map(|p| p.0).sum();
        let robot_steps: u64 = per_repeat.iter().map(|p| p.1).sum();
        let value = (robot_steps > 0).then(|| transitions as f64 / robot_steps as f64);
        let replicate_values: Vec<f64> = resamples
            .iter()
            .filter_map(|m| {
                let (t, x) = m.iter().zip(&per_repeat).fold((0u64, 0u64), |acc, (&k, p)| {
                    (acc.0 + u64::from(k) * p.0, acc.1 + u64::from(k) * p.1)
                });
                (x > 0).then(|| t as f64 / x as f64)
            })
            .collect();
        let ci95 = (value.is_some() && 2 * replicate_values.len() > resamples.len())
            .then(|| percentile_interval(replicate_values, 0.95));
        let (from, to) = self.edges[e];
        RateEstimate { from, to, value, ci95, transitions, robot_steps }
    }
}

/// The central `level` interval of `values` by the percentile method
/// (linear interpolation between order statistics).
pub fn percentile_interval(mut values: Vec<f64>, level: f64) -> [f64; 2] {
    values.sort_by(f64::total_cmp);
    let alpha = (1.0 - level) / 2.0;
    [quantile_sorted(&values, alpha), quantile_sorted(&values, 1.0 - alpha)]
}

fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let h = p * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The window estimate $\sum_{s \in W} n_i^j(s) / \sum_{s \in W} n_i(s-1)$
/// for every edge of `graph`, with bootstrap intervals. Over the steady-state
/// window this is the steady-state estimate of the issue (transitions i -> j
/// divided by the robot-steps spent in i).
pub fn window_rates(
    obs: &Observations,
    graph: &TaskGraph,
    window: StepWindow,
    bootstrap: &Bootstrap,
) -> Result<Vec<RateEstimate>, CalibrationError> {
    check_graph(obs, graph)?;
    obs.check_window(window)?;
    let cum = Cumulative::new(obs, graph);
    let resamples = bootstrap.multiplicities(obs.repeats());
    Ok((0..graph.edges().len()).map(|e| cum.estimate(e, window, &resamples)).collect())
}

pub(crate) fn check_graph(obs: &Observations, graph: &TaskGraph) -> Result<(), CalibrationError> {
    if graph.tasks() != obs.tasks() {
        return Err(CalibrationError::BadGraph {
            detail: format!("graph has {} tasks, the run {}", graph.tasks(), obs.tasks()),
        });
    }
    Ok(())
}

/// Rates through time: the per-step estimate $\hat k_{ij}(s)$ and a centred
/// moving-window estimate over steps `s - half_width ..= s + half_width`
/// (clipped to the run), each with bootstrap intervals.
#[derive(Debug, Clone, PartialEq)]
pub struct RateSeries {
    /// The edges, in the graph's order.
    pub edges: Vec<(usize, usize)>,
    /// Half-width of the moving window, in steps.
    pub half_width: usize,
    /// `per_step[s - 1][e]` for transition steps s = 1..=S.
    pub per_step: Vec<Vec<RateEstimate>>,
    /// `windowed[s - 1][e]`, the moving-window estimate centred on s.
    pub windowed: Vec<Vec<RateEstimate>>,
}

/// Computes [`RateSeries`] for every transition step of the run.
pub fn rate_series(
    obs: &Observations,
    graph: &TaskGraph,
    half_width: usize,
    bootstrap: &Bootstrap,
) -> Result<RateSeries, CalibrationError> {
    check_graph(obs, graph)?;
    let cum = Cumulative::new(obs, graph);
    let resamples = bootstrap.multiplicities(obs.repeats());
    let steps = cum.steps;
    let edges = graph.edges().len();
    let row = |w: StepWindow| (0..edges).map(|e| cum.estimate(e, w, &resamples)).collect();
    let per_step = (1..=steps).map(|s| row(StepWindow { first: s, last: s })).collect();
    let windowed = (1..=steps)
        .map(|s| {
            row(StepWindow { first: s.saturating_sub(half_width).max(1), last: (s + half_width).min(steps) })
        })
        .collect();
    Ok(RateSeries { edges: graph.edges().to_vec(), half_width, per_step, windowed })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{RunRow, Transition};

    /// Two repeats of 3 steps, hand-made: repeat 0 has 4 robots start in task
    /// 0, one moves at step 1, one at step 2; repeat 1 has one move at step 3.
    fn tiny() -> Observations {
        let n = |r: u64, s: u64, a: u32, b: u32| RunRow {
            repeat: r,
            step: s,
            n_per_task: vec![a, b],
            cache_objects: None,
        };
        let runs = vec![
            n(0, 0, 4, 0),
            n(0, 1, 3, 1),
            n(0, 2, 2, 2),
            n(0, 3, 2, 2),
            n(1, 0, 4, 0),
            n(1, 1, 4, 0),
            n(1, 2, 4, 0),
            n(1, 3, 3, 1),
        ];
        let t = |r: u64, s: u64| Transition { repeat: r, step: s, robot: 0, from: 0, to: 1 };
        Observations::new(2, &runs, &[t(0, 1), t(0, 2), t(1, 3)]).unwrap()
    }

    #[test]
    fn window_estimate_is_transitions_over_robot_steps() {
        let obs = tiny();
        let g = TaskGraph::complete(2);
        let est = window_rates(&obs, &g, StepWindow::whole(3), &Bootstrap::default()).unwrap();
        // 0 -> 1: 3 moves; exposure = n_0 at steps 0,1,2 = (4+3+2) + (4+4+4) = 21.
        assert_eq!((est[0].transitions, est[0].robot_steps), (3, 21));
        assert!((est[0].value.unwrap() - 3.0 / 21.0).abs() < 1e-15);
        // 1 -> 0: no move; exposure n_1 at steps 0..2 = (0+1+2) + 0 = 3.
        assert_eq!((est[1].transitions, est[1].robot_steps), (0, 3));
        assert_eq!(est[1].value, Some(0.0));
        let ci = est[0].ci95.unwrap();
        assert!(ci[0] <= 3.0 / 21.0 && 3.0 / 21.0 <= ci[1]);
        // Replicates use only repeat 0 (2/9), only repeat 1 (1/12) or both.
        assert!(ci[0] >= 1.0 / 12.0 - 1e-12 && ci[1] <= 2.0 / 9.0 + 1e-12);
    }

    #[test]
    fn per_step_estimate_divides_by_the_previous_counts() {
        let obs = tiny();
        let g = TaskGraph::complete(2);
        let series = rate_series(&obs, &g, 1, &Bootstrap { replicates: 50, seed: 3 }).unwrap();
        // Step 2: one move, n_0(1) = 3 + 4.
        assert!((series.per_step[1][0].value.unwrap() - 1.0 / 7.0).abs() < 1e-15);
        // Step 1 for 1 -> 0: nobody was in task 1 at step 0.
        assert_eq!(series.per_step[0][1].value, None);
        // Window around step 1 with half-width 1: steps 1..=2.
        assert_eq!(series.windowed[0][0].transitions, 2);
        assert_eq!(series.windowed[0][0].robot_steps, 4 + 4 + 3 + 4);
    }

    #[test]
    fn one_repeat_gives_no_interval() {
        let runs: Vec<RunRow> = (0..3)
            .map(|s| RunRow { repeat: 0, step: s, n_per_task: vec![2, 0], cache_objects: None })
            .collect();
        let obs = Observations::new(2, &runs, &[]).unwrap();
        let est =
            window_rates(&obs, &TaskGraph::complete(2), StepWindow::whole(2), &Bootstrap::default()).unwrap();
        assert_eq!(est[0].ci95, None);
        assert_eq!(est[1].value, None);
    }

    #[test]
    fn percentile_interval_interpolates() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        let [lo, hi] = percentile_interval(v, 0.95);
        assert!((lo - 2.5).abs() < 1e-12 && (hi - 97.5).abs() < 1e-12);
    }

    #[test]
    fn a_window_outside_the_run_is_an_error() {
        let obs = tiny();
        let g = TaskGraph::complete(2);
        let bad = StepWindow { first: 2, last: 9 };
        assert!(matches!(
            window_rates(&obs, &g, bad, &Bootstrap::default()),
            Err(CalibrationError::BadWindow { .. })
        ));
    }
}
