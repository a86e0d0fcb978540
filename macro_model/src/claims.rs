//! Random rate matrices and a survey of Section III's Lyapunov claims.
//!
//! The survey draws strongly connected K, start points $x_0$ and targets
//! $\bar x$, solves Eq 2 exactly and records whether V (Eq 8) ever rose.
//! It is what MODEL.md §3's numbers come from and what the reports'
//! claims table can rerun. Every draw comes from the caller's RNG.

use crate::error::{MacroError, Result};
use crate::graph::TransitionGraph;
use crate::lyapunov::{dv_dt_macro, eq10_terms, v, Target};
use crate::rates::{Rate, RateMatrix};
use crate::solve::exact;
use crate::spectrum::{equilibrium, spectrum};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Which rate matrices to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Family {
    /// Any strongly connected graph: a random directed cycle through all
    /// tasks plus each other ordered pair with probability 1/2, rates
    /// log-uniform in [0.05, 5]. For M >= 3 these are almost surely not
    /// reversible.
    StronglyConnected,
    /// Reversible K (Eq 7 holds with its stationary distribution): random
    /// $\bar x$, symmetric fluxes $w_{ij} = w_{ji}$ on a random connected
    /// undirected graph, $k_{ij} = w_{ij} / \bar x_i$.
    Reversible,
}

/// Which target $\bar x$ V is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum TargetChoice {
    /// K's own stationary distribution (Appendix A's role in the paper).
    Stationary,
    /// A uniformly random point of the simplex, independent of K.
    Random,
}

/// What to survey.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurveyConfig {
    /// The number of tasks M >= 2.
    pub m: usize,
    /// How many (K, x0, target) cases.
    pub cases: usize,
    /// The family of K.
    pub family: Family,
    /// The target.
    pub target: TargetChoice,
    /// Sample times per trajectory, uniform on [0, horizon / gap].
    pub samples: usize,
    /// The horizon in units of the relaxation time 1 / gap.
    pub horizon: f64,
}

impl SurveyConfig {
    /// A survey with 200 samples over 8 relaxation times.
    pub fn new(m: usize, cases: usize, family: Family, target: TargetChoice) -> Self {
        Self { m, cases, family, target, samples: 200, horizon: 8.0 }
    }
}

/// One case where V rose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Counterexample {
    /// K row by row (`k_rows[j][i]` = $k_{ij}$).
    pub k_rows: Vec<Vec<f64>>,
    /// The start point.
    pub x0: Vec<f64>,
    /// The target.
    pub x_bar: Vec<f64>,
    /// K's stationary distribution.
    pub stationary: Vec<f64>,
    /// The largest rise of V above its running minimum.
    pub increase: f64,
    /// V(0).
    pub v0: f64,
    /// When the rise started (the running minimum's time).
    pub from_t: f64,
    /// When it peaked.
    pub at_t: f64,
}

/// The survey's findings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveyReport {
    /// What was surveyed.
    pub config: SurveyConfig,
    /// Cases in which V rose above its running minimum by more than the
    /// rounding tolerance $10^{-12}\max(1, V_0)$ at some sample.
    pub increasing_cases: usize,
    /// Cases in which $\dot V$ (Eq 9, exact) was positive at some sample.
    pub positive_dv_dt_cases: usize,
    /// Of the increasing cases, those where the rise is forced because
    /// $V(x_0) < V(x^*)$ for the stationary $x^*$ the run converges to.
    pub forced_cases: usize,
    /// Cases in which some single term of Eq 10 was positive at some sample.
    pub eq10_positive_term_cases: usize,
    /// The largest rise of V seen.
    pub max_increase: f64,
    /// The largest rise relative to V(0).
    pub max_relative_increase: f64,
    /// The case with the largest rise.
    pub worst: Option<Counterexample>,
}

/// A uniformly random distribution on the M-simplex (Dirichlet(1)).
pub fn random_distribution(m: usize, rng: &mut impl Rng) -> Vec<f64> {
    let e: Vec<f64> = (0..m).map(|_| -(1.0 - rng.random::<f64>()).ln()).collect();
    let s: f64 = e.iter().sum();
    e.iter().map(|v| v / s).collect()
}

fn log_uniform(lo: f64, hi: f64, rng: &mut impl Rng) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

fn permutation(m: usize, rng: &mut impl Rng) -> Vec<usize> {
    let mut p: Vec<usize> = (0..m).collect();
    for i in (1..m).rev() {
        p.swap(i, rng.random_range(0..=i));
    }
    p
}

/// A random strongly connected rate matrix of `family` over `m >= 2` tasks.
pub fn random_rate_matrix(m: usize, family: Family, rng: &mut impl Rng) -> Result<RateMatrix> {
    if m < 2 {
        return Err(MacroError::InvalidParameter {
            name: "M",
            value: m as f64,
            allowed: "random rate matrices need M >= 2",
        });
    }
    let order = permutation(m, rng);
    let mut pairs = vec![false; m * m];
    match family {
        Family::StronglyConnected => {
            for w in 0..m {
                pairs[order[w] * m + order[(w + 1) % m]] = true;
            }
        }
        Family::Reversible => {
            // A random tree: each task in `order` joins an earlier one.
            for w in 1..m {
                let parent = order[rng.random_range(0..w)];
                pairs[order[w] * m + parent] = true;
                pairs[parent * m + order[w]] = true;
            }
        }
    }
    for i in 0..m {
        for j in 0..m {
            let extra = i != j && rng.random_bool(0.5);
            match family {
                Family::StronglyConnected => pairs[i * m + j] |= extra,
                Family::Reversible if i < j && extra => {
                    pairs[i * m + j] = true;
                    pairs[j * m + i] = true;
                }
                Family::Reversible => {}
            }
        }
    }
    let edges: Vec<(usize, usize)> =
        (0..m).flat_map(|i| (0..m).map(move |j| (i, j))).filter(|&(i, j)| pairs[i * m + j]).collect();
    let rates: Vec<Rate> = match family {
        Family::StronglyConnected => {
            edges.iter().map(|&(from, to)| Rate { from, to, value: log_uniform(0.05, 5.0, rng) }).collect()
        }
        Family::Reversible => {
            let weights: Vec<f64> = (0..m).map(|_| log_uniform(0.1, 10.0, rng)).collect();
            let total: f64 = weights.iter().sum();
            let x_bar: Vec<f64> = weights.iter().map(|w| w / total).collect();
            let mut rates = Vec::new();
            for &(i, j) in edges.iter().filter(|(i, j)| i < j) {
                let flux = log_uniform(0.05, 5.0, rng) / m as f64;
                rates.push(Rate { from: i, to: j, value: flux / x_bar[i] });
                rates.push(Rate { from: j, to: i, value: flux / x_bar[j] });
            }
            rates
        }
    };
    RateMatrix::from_rates(TransitionGraph::new(m, &edges)?, &rates)
}

/// Runs the survey: for each case draws K, x0 (a vertex, i.e. all robots on
/// one task as at the start of Section V, with probability 1/4, else
/// uniform on the simplex) and the target, then samples the exact solution.
pub fn survey(config: SurveyConfig, rng: &mut impl Rng) -> Result<SurveyReport> {
    if config.samples < 2 || !(config.horizon.is_finite() && config.horizon > 0.0) {
        return Err(MacroError::InvalidParameter {
            name: "samples / horizon",
            value: config.samples as f64,
            allowed: "a survey needs >= 2 samples over a positive horizon",
        });
    }
    let mut report = SurveyReport {
        config,
        increasing_cases: 0,
        positive_dv_dt_cases: 0,
        forced_cases: 0,
        eq10_positive_term_cases: 0,
        max_increase: 0.0,
        max_relative_increase: 0.0,
        worst: None,
    };
    for _ in 0..config.cases {
        let k = random_rate_matrix(config.m, config.family, rng)?;
        let stationary = equilibrium(&k)?.x_bar;
        let x0 = if rng.random_bool(0.25) {
            let mut x = vec![0.0; config.m];
            x[rng.random_range(0..config.m)] = 1.0;
            x
        } else {
            random_distribution(config.m, rng)
        };
        let target = match config.target {
            TargetChoice::Stationary => Target::new(stationary.clone())?,
            TargetChoice::Random => Target::new(random_distribution(config.m, rng))?,
        };
        let gap = spectrum(&k)?.gap.expect("M >= 2");
        let t_end = config.horizon / gap;
        let times: Vec<f64> =
            (0..config.samples).map(|n| t_end * n as f64 / (config.samples - 1) as f64).collect();
        let trajectory = exact(&k, &x0, &times)?.trajectory;
        let v0 = v(&x0, &target);
        let tol = 1e-12 * v0.max(1.0);
        let dv_tol = 1e-10 * k.max_exit_rate() * v0.max(1.0);
        let (mut run_min, mut run_min_t) = (f64::INFINITY, 0.0);
        let (mut rise, mut rise_from, mut rise_at) = (0.0_f64, 0.0, 0.0);
        let (mut dv_positive, mut eq10_positive) = (false, false);
        for (t, x) in trajectory.t.iter().zip(&trajectory.x) {
            let value = v(x, &target);
            if value < run_min {
                (run_min, run_min_t) = (value, *t);
            }
            if value - run_min > rise {
                (rise, rise_from, rise_at) = (value - run_min, run_min_t, *t);
            }
            dv_positive |= dv_dt_macro(&k, x, &target) > dv_tol;
            eq10_positive |= eq10_terms(&k, x, &target).iter().any(|term| term.value > dv_tol);
        }
        report.positive_dv_dt_cases += usize::from(dv_positive);
        report.eq10_positive_term_cases += usize::from(eq10_positive);
        if rise > tol {
            report.increasing_cases += 1;
            report.forced_cases += usize::from(v0 < v(&stationary, &target));
            report.max_relative_increase =
                report.max_relative_increase.max(if v0 > 0.0 { rise / v0 } else { f64::INFINITY });
            if rise > report.max_increase {
                report.max_increase = rise;
                report.worst = Some(Counterexample {
                    k_rows: k.k_rows(),
                    x0,
                    x_bar: target.x_bar().to_vec(),
                    stationary,
                    increase: rise,
                    v0,
                    from_t: rise_from,
                    at_t: rise_at,
                });
            }
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::detailed_balance;
    use rand::SeedableRng;
    use rand_pcg::Pcg64Mcg;

    #[test]
    fn random_matrices_are_strongly_connected_and_reversible_ones_satisfy_eq7() {
        let mut rng = Pcg64Mcg::seed_from_u64(7);
        for m in 2..=6 {
            for _ in 0..50 {
                let k = random_rate_matrix(m, Family::StronglyConnected, &mut rng).unwrap();
                assert!(k.require_unique_equilibrium().is_ok());
                let k = random_rate_matrix(m, Family::Reversible, &mut rng).unwrap();
                let x_bar = equilibrium(&k).unwrap().x_bar;
                assert!(detailed_balance(&k, &x_bar, 1e-9).unwrap().holds);
            }
        }
        assert!(random_rate_matrix(1, Family::Reversible, &mut rng).is_err());
    }

    #[test]
    fn random_distributions_lie_on_the_simplex() {
        let mut rng = Pcg64Mcg::seed_from_u64(1);
        for m in 1..=6 {
            let x = random_distribution(m, &mut rng);
            assert!(x.iter().all(|v| *v > 0.0));
            assert!((x.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn the_survey_finds_the_trivial_increase_when_the_target_is_not_stationary() {
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        let r = survey(SurveyConfig::new(2, 40, Family::StronglyConnected, TargetChoice::Random), &mut rng)
            .unwrap();
        assert!(r.increasing_cases > 0, "{r:?}");
        assert!(r.forced_cases <= r.increasing_cases);
        let worst = r.worst.unwrap();
        assert!(worst.increase == r.max_increase && worst.at_t > worst.from_t);
    }
}
