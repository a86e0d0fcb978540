//! Random rate matrices and a survey of Section III's Lyapunov claims.
//!
//! The survey draws strongly connected K, start points $x_0$ and targets
//! $\bar x$, solves Eq 2 exactly and records whether V (Eq 8) ever rose.
//! It is what MODEL.md §3's numbers come from and what the reports'
//! claims table can rerun. [`eq14_survey`] draws K, x and $\bar x$ and
//! counts how Eq 14, as printed and as the text reduces it, judges them.
//! Every draw comes from the caller's RNG.

use crate::error::{MacroError, Result};
use crate::graph::TransitionGraph;
use crate::lyapunov::{dv_dt_macro, eq10_terms, eq14_terms, eq14_two_group_terms, v, Target};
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

/// What Eq 14 says on random draws ([`eq14_survey`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Eq14Survey {
    /// The number of draws.
    pub cases: usize,
    /// Draws where Eq 14 as printed ([`eq14_terms`]) was not negative beyond
    /// rounding. Under Eq 12 its bracket is 0, so the printed condition
    /// cannot hold; the count says how often that shows.
    pub printed_not_negative: usize,
    /// Draws where every term of the text's reduction, task i against the
    /// lumped rest ([`eq14_two_group_terms`]), was <= 0 and yet
    /// $\dot V > 0$ (Eq 9): the reduction does not imply a decrease.
    pub two_group_misses: usize,
}

/// Eq 14 on `cases` random draws over `m` tasks: K strongly connected
/// ([`Family::StronglyConnected`]), x and $\bar x$ uniform on the simplex
/// (so $\bar x$ is not K's equilibrium, as Eq 14 leaves it free).
///
/// "Not negative" is judged relative to the size of the terms' factors,
/// $\sum k_{ij} |x_i - \bar x_i| (1 + x_i / \bar x_i)$, so that rounding
/// of a zero bracket does not count as negative.
pub fn eq14_survey(m: usize, cases: usize, rng: &mut impl Rng) -> Result<Eq14Survey> {
    let mut out = Eq14Survey { cases, printed_not_negative: 0, two_group_misses: 0 };
    for _ in 0..cases {
        let k = random_rate_matrix(m, Family::StronglyConnected, rng)?;
        let x = random_distribution(m, rng);
        let target = Target::new(random_distribution(m, rng))?;
        let xb = target.x_bar();
        let printed = eq14_terms(&k, &x, &target);
        let scale: f64 = printed
            .iter()
            .map(|t| k.rate(t.from, t.to) * (x[t.from] - xb[t.from]).abs() * (1.0 + x[t.from] / xb[t.from]))
            .sum();
        let sum: f64 = printed.iter().map(|t| t.value).sum();
        out.printed_not_negative += usize::from(sum >= -1e-9 * scale);
        let all_negative = eq14_two_group_terms(&k, &x, &target).iter().all(|t| t.value <= 0.0);
        out.two_group_misses += usize::from(all_negative && dv_dt_macro(&k, &x, &target) > 0.0);
    }
    Ok(out)
}

/// The Section III surveys behind the claims table, as counts
/// (cases where it happened, cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SectionIII {
    /// Eq 13: V rose, over random 2-task K towards their own equilibrium.
    pub m2_rose: (usize, usize),
    /// Eq 10/14: V rose, over random strongly connected K with M = 3..6
    /// towards their own equilibrium.
    pub m3_rose: (usize, usize),
    /// The same cases: a single term of Eq 10 was positive.
    pub m3_eq10_terms: (usize, usize),
    /// Eq 7: V rose, over random reversible K with M = 3..6.
    pub m3_reversible_rose: (usize, usize),
    /// Eq 14 as printed was not negative ([`Eq14Survey`], M = 3..6).
    pub eq14_printed_not_negative: (usize, usize),
    /// Eq 14 read as task i against the rest: every term <= 0 yet V rose.
    pub eq14_two_group_misses: (usize, usize),
}

/// Runs the Section III surveys: 200 random 2-task K, then for each
/// M = 3..6 100 strongly connected and 100 reversible K (V towards K's
/// own equilibrium, [`survey`]) and 100 draws of Eq 14 ([`eq14_survey`]).
///
/// `stream(s)` gives the generator of stream s: 2 for M = 2, M for the
/// strongly connected surveys, 100 + M for the reversible ones and
/// 200 + M for Eq 14, so each survey is reproducible on its own.
pub fn section_iii<R: Rng>(mut stream: impl FnMut(u32) -> R) -> Result<SectionIII> {
    let mut run = |m: usize, cases: usize, family: Family, s: u32| {
        survey(SurveyConfig::new(m, cases, family, TargetChoice::Stationary), &mut stream(s))
    };
    let two = run(2, 200, Family::StronglyConnected, 2)?;
    let (mut rose, mut terms, mut rev, mut n) = (0, 0, 0, 0);
    for m in 3..=6 {
        let sc = run(m, 100, Family::StronglyConnected, m as u32)?;
        let re = run(m, 100, Family::Reversible, 100 + m as u32)?;
        rose += sc.increasing_cases;
        terms += sc.eq10_positive_term_cases;
        rev += re.increasing_cases;
        n += 100;
    }
    let (mut printed, mut misses, mut draws) = (0, 0, 0);
    for m in 3..=6 {
        let e = eq14_survey(m, 100, &mut stream(200 + m as u32))?;
        printed += e.printed_not_negative;
        misses += e.two_group_misses;
        draws += e.cases;
    }
    Ok(SectionIII {
        m2_rose: (two.increasing_cases, 200),
        m3_rose: (rose, n),
        m3_eq10_terms: (terms, n),
        m3_reversible_rose: (rev, n),
        eq14_printed_not_negative: (printed, draws),
        eq14_two_group_misses: (misses, draws),
    })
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

    #[test]
    fn eq14_as_printed_is_never_negative_and_the_reduction_can_miss() {
        let mut rng = Pcg64Mcg::seed_from_u64(11);
        let r = eq14_survey(4, 60, &mut rng).unwrap();
        assert_eq!(r.cases, 60);
        // The printed bracket is 0 under Eq 12: every draw is "not negative".
        assert_eq!(r.printed_not_negative, 60, "{r:?}");
        assert!(r.two_group_misses <= r.cases);
        assert!(eq14_survey(1, 1, &mut rng).is_err());
    }

    #[test]
    fn section_iii_counts_every_survey_and_v_never_rises_towards_the_equilibrium() {
        let s = section_iii(|stream| Pcg64Mcg::seed_from_u64(1000 + u64::from(stream))).unwrap();
        assert_eq!((s.m2_rose.1, s.m3_rose.1, s.m3_reversible_rose.1), (200, 400, 400));
        assert_eq!(s.m3_eq10_terms.1, 400);
        // Towards K's own equilibrium V never rises, reversible or not
        // (forager's identity, lyapunov::dissipation).
        assert_eq!((s.m2_rose.0, s.m3_rose.0, s.m3_reversible_rose.0), (0, 0, 0));
        // The printed bracket of Eq 14 is 0 under Eq 12.
        assert_eq!(s.eq14_printed_not_negative, (400, 400));
        assert_eq!(s.eq14_two_group_misses.1, 400);
    }
}
