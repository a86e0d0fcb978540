//! Section III's claims about V (Eq 8), checked over random rate matrices.
//! What they found is written up in MODEL.md §3.

use macro_model::claims::{survey, Family, SurveyConfig, TargetChoice};
use macro_model::graph::TransitionGraph;
use macro_model::lyapunov::{
    dissipation, dv_dt_macro, eq10_terms, eq14_terms, eq14_two_group_terms, monitor_macro, v, MonitorOptions,
    Target,
};
use macro_model::rates::{Rate, RateMatrix};
use macro_model::solve::{exact, FnSchedule, StepMethod, Stepper};
use macro_model::spectrum::{detailed_balance, equilibrium, spectrum};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// Normalises positive weights to a distribution.
fn normalise(w: &[f64]) -> Vec<f64> {
    let s: f64 = w.iter().sum();
    w.iter().map(|v| v / s).collect()
}

/// Any strongly connected K over m tasks: the cycle 0 -> 1 -> ... -> 0 is
/// always there, each other pair is an edge when `mask` says so.
fn strongly_connected(m: usize, mask: &[bool], rates: &[f64]) -> RateMatrix {
    let mut list = Vec::new();
    for i in 0..m {
        for j in (0..m).filter(|&j| j != i) {
            let n = i * m + j;
            if j == (i + 1) % m || mask[n] {
                list.push(Rate { from: i, to: j, value: rates[n] });
            }
        }
    }
    let edges: Vec<_> = list.iter().map(|r| (r.from, r.to)).collect();
    RateMatrix::from_rates(TransitionGraph::new(m, &edges).unwrap(), &list).unwrap()
}

/// A reversible K: symmetric fluxes w_ij on the path 0 - 1 - ... plus the
/// masked pairs, k_ij = w_ij / x_bar_i, so Eq 7 holds with x_bar.
fn reversible(m: usize, x_bar: &[f64], mask: &[bool], fluxes: &[f64]) -> RateMatrix {
    let mut list = Vec::new();
    for i in 0..m {
        for j in (i + 1)..m {
            if j == i + 1 || mask[i * m + j] {
                let w = fluxes[i * m + j];
                list.push(Rate { from: i, to: j, value: w / x_bar[i] });
                list.push(Rate { from: j, to: i, value: w / x_bar[j] });
            }
        }
    }
    let edges: Vec<_> = list.iter().map(|r| (r.from, r.to)).collect();
    RateMatrix::from_rates(TransitionGraph::new(m, &edges).unwrap(), &list).unwrap()
}

/// How far Eq 9 may stray from `dissipation` because the target is only
/// numerically stationary. For any x_bar with residual r = K x_bar and
/// f = x / x_bar - 1, expanding Eq 9 gives exactly
/// dV/dt = dissipation + sum_i r_i (f_i + f_i^2 / 2),
/// plus rounding of the sum's terms (1e-12 of their absolute size).
fn allowance(k: &RateMatrix, x: &[f64], target: &Target) -> f64 {
    let xb = target.x_bar();
    let r = k.apply(xb);
    let r_max = r.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    assert!(
        r_max <= 1e-9 * (1.0 + k.max_exit_rate()),
        "allowance is for stationary targets; |K x_bar| = {r_max:e}"
    );
    let kx_abs: Vec<f64> =
        (0..k.m()).map(|j| (0..k.m()).map(|i| (k.k()[(j, i)] * x[i]).abs()).sum()).collect();
    (0..k.m())
        .map(|i| {
            let f = x[i] / xb[i] - 1.0;
            r[i].abs() * (f.abs() + 0.5 * f * f) + 1e-12 * f.abs() * kx_abs[i]
        })
        .sum::<f64>()
        + 1e-300
}

/// Samples the exact solution over 8 relaxation times and checks that V
/// never rises above its running minimum and dV/dt is never positive,
/// within rounding and the target's stationarity residual ([`allowance`]).
fn assert_v_non_increasing(k: &RateMatrix, x0: &[f64], target: &Target) -> Result<(), TestCaseError> {
    let gap = spectrum(k).unwrap().gap.unwrap();
    let times: Vec<f64> = (0..60).map(|n| 8.0 / gap * f64::from(n) / 59.0).collect();
    let traj = exact(k, x0, &times).unwrap().trajectory;
    let v0 = v(x0, target);
    let tol = 1e-12 * (1.0 + v0);
    let series = monitor_macro(k, &traj, target, MonitorOptions::new(tol, 1e-6).unwrap()).unwrap();
    prop_assert!(
        series.report.monotone,
        "V rose by {:e} (t {:?} -> {:?})",
        series.report.max_increase,
        series.report.max_increase_from,
        series.report.max_increase_at
    );
    for ((t, x), rate) in traj.t.iter().zip(&traj.x).zip(&series.dv_dt) {
        let dv_tol = allowance(k, x, target);
        prop_assert!(*rate <= dv_tol, "dV/dt = {rate:e} > {dv_tol:e} at t = {t}");
    }
    prop_assert!(traj.mass_error_max() < 1e-12, "mass error {:e}", traj.mass_error_max());
    Ok(())
}

fn simplex_point(m: usize) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        1 => (0..m).prop_map(move |i| { let mut x = vec![0.0; m]; x[i] = 1.0; x }),
        3 => prop::collection::vec(0.001f64..1.0, m).prop_map(|w| normalise(&w)),
    ]
}

fn rates(m: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec((-2.0f64..1.0).prop_map(|e| 10f64.powf(e)), m * m)
}

fn strongly_connected_case(
    ms: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = (RateMatrix, Vec<f64>)> {
    ms.prop_flat_map(|m| (prop::collection::vec(any::<bool>(), m * m), rates(m), simplex_point(m)))
        .prop_map(|(mask, r, x0)| (strongly_connected(x0.len(), &mask, &r), x0))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Eq 13: for M = 2, V decreases towards the equilibrium. Each term of
    /// Eq 13 is <= 0 on its own and they sum to dV/dt.
    #[test]
    fn eq13_two_tasks_v_always_decreases(a in 0.01f64..10.0, b in 0.01f64..10.0, x0 in simplex_point(2)) {
        let k = RateMatrix::from_k_rows(&[vec![-a, b], vec![a, -b]]).unwrap();
        let target = Target::new(equilibrium(&k).unwrap().x_bar).unwrap();
        assert_v_non_increasing(&k, &x0, &target)?;
        let terms = eq10_terms(&k, &x0, &target);
        let rate = dv_dt_macro(&k, &x0, &target);
        prop_assert!(terms.iter().all(|t| t.value <= 1e-15), "{terms:?}");
        let sum: f64 = terms.iter().map(|t| t.value).sum();
        prop_assert!((sum - rate).abs() <= 1e-12 * (1.0 + rate.abs()), "{sum} vs {rate}");
    }

    /// Eq 14 as printed: under Eq 12 its bracket is x_i/xb_i - x_i/xb_i, so
    /// every term is 0 for any K, x and x_bar (M = 2..6).
    #[test]
    fn eq14_as_printed_vanishes_under_eq12(
        (k, x) in strongly_connected_case(2..=6),
        w in prop::collection::vec(0.01f64..1.0, 6),
    ) {
        let target = Target::new(normalise(&w[..k.m()])).unwrap();
        for t in eq14_terms(&k, &x, &target) {
            prop_assert!(t.value.abs() <= 1e-12 * k.rate(t.from, t.to).max(1.0) / target.x_bar()[t.from], "{t:?}");
        }
    }

    /// Eq 14 read as task i against the rest: every term <= 0, for any K and
    /// any target, stationary or not (so the terms say nothing about V).
    #[test]
    fn eq14_two_group_terms_are_never_positive(
        (k, x) in strongly_connected_case(2..=6),
        w in prop::collection::vec(0.01f64..1.0, 6),
    ) {
        let target = Target::new(normalise(&w[..k.m()])).unwrap();
        let terms = eq14_two_group_terms(&k, &x, &target);
        prop_assert!(terms.iter().all(|t| t.value <= 1e-15), "{terms:?}");
    }

    /// Eq 7-11: a reversible K (detailed balance with x_bar) makes V
    /// decrease towards x_bar, for M = 2..6; Eq 10's sum is dV/dt.
    #[test]
    fn reversible_k_v_decreases_towards_its_stationary_distribution(
        (k, x_bar, x0) in (2usize..=6).prop_flat_map(|m| (
            prop::collection::vec(0.05f64..1.0, m),
            prop::collection::vec(any::<bool>(), m * m),
            rates(m),
            simplex_point(m),
        )).prop_map(|(w, mask, fluxes, x0)| {
            let x_bar = normalise(&w);
            (reversible(x0.len(), &x_bar, &mask, &fluxes), x_bar, x0)
        })
    ) {
        prop_assert!(detailed_balance(&k, &x_bar, 1e-9).unwrap().holds);
        let eq = equilibrium(&k).unwrap();
        for (a, b) in eq.x_bar.iter().zip(&x_bar) {
            prop_assert!((a - b).abs() < 1e-9, "{:?} vs {x_bar:?}", eq.x_bar);
        }
        // The constructed x_bar is stationary to rounding; the SVD's agrees.
        let target = Target::new(x_bar).unwrap();
        assert_v_non_increasing(&k, &x0, &target)?;
        let sum: f64 = eq10_terms(&k, &x0, &target).iter().map(|t| t.value).sum();
        let rate = dv_dt_macro(&k, &x0, &target);
        prop_assert!((sum - rate).abs() <= 1e-10 * (1.0 + rate.abs()), "Eq 10 {sum} vs Eq 9 {rate}");
        let identity = dissipation(&k, &x0, &target);
        prop_assert!((identity - rate).abs() <= allowance(&k, &x0, &target), "{identity} vs {rate}");
    }

    /// The paper (before Eq 14) expects V may rise for M >= 3 without
    /// Eq 7. It does not, as long as x_bar is K's stationary distribution:
    /// dV/dt equals the sum of squares of `dissipation` at every x.
    #[test]
    fn nonreversible_k_v_still_decreases_towards_its_stationary_distribution(
        (k, x0) in strongly_connected_case(3..=6),
        probe in prop::collection::vec(0.001f64..1.0, 6),
    ) {
        let target = Target::new(equilibrium(&k).unwrap().x_bar).unwrap();
        assert_v_non_increasing(&k, &x0, &target)?;
        let x = normalise(&probe[..k.m()]);
        let (rate, identity) = (dv_dt_macro(&k, &x, &target), dissipation(&k, &x, &target));
        prop_assert!(identity <= 0.0);
        let tol = allowance(&k, &x, &target);
        prop_assert!((rate - identity).abs() <= tol, "Eq 9 {rate:e} vs identity {identity:e} (allowed {tol:e})");
    }

    /// A target that is not stationary: x(t) still converges to K's
    /// stationary x*, so V(t) -> V(x*) > 0, and whenever V(x0) < V(x*) V
    /// must rise; the monitor says so.
    #[test]
    fn a_target_that_is_not_stationary_makes_v_rise_whenever_v0_is_below_its_limit(
        (k, x0) in strongly_connected_case(2..=6),
        w in prop::collection::vec(0.05f64..1.0, 6),
    ) {
        let target = Target::new(normalise(&w[..k.m()])).unwrap();
        let x_star = equilibrium(&k).unwrap().x_bar;
        let limit = v(&x_star, &target);
        let gap = spectrum(&k).unwrap().gap.unwrap();
        let times: Vec<f64> = (0..80).map(|n| 40.0 / gap * f64::from(n) / 79.0).collect();
        let traj = exact(&k, &x0, &times).unwrap().trajectory;
        let series = monitor_macro(&k, &traj, &target, MonitorOptions::new(1e-12, 1e-9).unwrap()).unwrap();
        prop_assert!((series.report.final_value - limit).abs() <= 1e-9 * (1.0 + limit));
        if v(&x0, &target) + 1e-9 < limit {
            prop_assert!(!series.report.monotone);
        }
    }

    /// Time-varying rates K(t) = a(t) K_1 + b(t) K_2 with a common
    /// stationary x_bar (K_2 a pure circulation around a cycle) keep V
    /// non-increasing along the stepper's solution.
    #[test]
    fn time_varying_rates_with_a_common_stationary_target_keep_v_non_increasing(
        (k1, x_bar, x0) in (3usize..=5).prop_flat_map(|m| (
            prop::collection::vec(0.05f64..1.0, m),
            prop::collection::vec(any::<bool>(), m * m),
            rates(m),
            simplex_point(m),
        )).prop_map(|(w, mask, fluxes, x0)| {
            let x_bar = normalise(&w);
            (reversible(x0.len(), &x_bar, &mask, &fluxes), x_bar, x0)
        }),
        c in 0.01f64..1.0,
    ) {
        let m = k1.m();
        let cycle: Vec<Rate> = (0..m).map(|i| Rate { from: i, to: (i + 1) % m, value: c / x_bar[i] }).collect();
        let edges: Vec<_> = cycle.iter().map(|r| (r.from, r.to)).collect();
        let k2 = RateMatrix::from_rates(TransitionGraph::new(m, &edges).unwrap(), &cycle).unwrap();
        prop_assert!(!detailed_balance(&k2, &x_bar, 1e-9).unwrap().holds);
        let combined = |t: f64| {
            let k = k1.scaled(1.0 + 0.9 * t.sin()).unwrap().k() + k2.scaled(1.0 + 0.9 * (2.0 * t).cos()).unwrap().k();
            RateMatrix::from_k(k).unwrap()
        };
        let schedule = FnSchedule::new(m, combined);
        let sol = Stepper::new(0.01, StepMethod::ExponentialMidpoint).unwrap().integrate(&schedule, &x0, 0.0, 10.0).unwrap();
        let target = Target::new(x_bar).unwrap();
        let mut prev = f64::INFINITY;
        for (t, x) in sol.trajectory.t.iter().zip(&sol.trajectory.x) {
            let value = v(x, &target);
            prop_assert!(value <= prev + 1e-12 * (1.0 + prev.min(1e6)), "V rose to {value} at t = {t}");
            prev = value;
        }
        prop_assert!(sol.stats.mass_error_max < 1e-12);
    }
}

/// Regression: the smallest counterexample for a target that is not
/// stationary. k_01 = 0.3, k_10 = 0.2 (x* = (0.4, 0.6)), target (0.5, 0.5),
/// x0 = (1, 0). V(0) = 0.5 > V(x*) = 0.02, so the rise is not forced by the
/// start: x_1(t) = 0.6 (1 - e^{-t/2}) passes 0.5 at t = 2 ln 6 where V = 0,
/// then V climbs back to 0.02.
#[test]
fn v_rises_after_the_trajectory_passes_a_target_that_is_not_stationary() {
    let k = RateMatrix::from_k_rows(&[vec![-0.3, 0.2], vec![0.3, -0.2]]).unwrap();
    let target = Target::new(vec![0.5, 0.5]).unwrap();
    assert!((v(&[1.0, 0.0], &target) - 0.5).abs() < 1e-15);
    assert!((v(&[0.4, 0.6], &target) - 0.02).abs() < 1e-15);
    let times: Vec<f64> = (0..=400).map(|n| f64::from(n) * 0.1).collect();
    let traj = exact(&k, &[1.0, 0.0], &times).unwrap().trajectory;
    let series = monitor_macro(&k, &traj, &target, MonitorOptions::new(1e-12, 1e-3).unwrap()).unwrap();
    let r = &series.report;
    assert!(!r.monotone);
    let crossing = 2.0 * 6f64.ln();
    assert!((r.max_increase_from.unwrap() - crossing).abs() <= 0.05, "{r:?}");
    assert!((r.max_increase - 0.02).abs() < 1e-5, "{r:?}");
    assert_eq!(r.time_below_epsilon, None);
    let first_positive = traj.t.iter().zip(&series.dv_dt).find(|(_, d)| **d > 0.0).map(|(t, _)| *t).unwrap();
    assert!((first_positive - crossing).abs() <= 0.1, "dV/dt turns positive at {first_positive}");
}

/// Regression: Eq 11 asks every term of Eq 10 to be negative. For the
/// reversible 3-task chain below and x = (0.6, 0.1, 0.3), the term of edge
/// (1, 2) is positive while the sum, dV/dt, is negative.
#[test]
fn a_single_eq10_term_can_be_positive_while_v_decreases() {
    // Symmetric fluxes 0.1 on 0-1 and 1-2 with x_bar = (1/3, 1/3, 1/3).
    let k =
        RateMatrix::from_k_rows(&[vec![-0.3, 0.3, 0.0], vec![0.3, -0.6, 0.3], vec![0.0, 0.3, -0.3]]).unwrap();
    let target = Target::new(vec![1.0 / 3.0; 3]).unwrap();
    let x = [0.6, 0.1, 0.3];
    let terms = eq10_terms(&k, &x, &target);
    let t12 = terms.iter().find(|t| (t.from, t.to) == (1, 2)).unwrap().value;
    // (x_2/xb - x_1/xb) k_12 (x_1 - xb) = (0.9 - 0.3) * 0.3 * (0.1 - 1/3) < 0;
    // edge (2, 1): (0.3 - 0.9) * 0.3 * (0.3 - 1/3) = +0.006.
    let t21 = terms.iter().find(|t| (t.from, t.to) == (2, 1)).unwrap().value;
    assert!(t12 < 0.0);
    assert!((t21 - 0.006).abs() < 1e-12, "{t21}");
    let rate = dv_dt_macro(&k, &x, &target);
    let sum: f64 = terms.iter().map(|t| t.value).sum();
    assert!((rate - sum).abs() < 1e-12 && rate < 0.0, "{rate} {sum}");
    // By hand: -sum_{i<j} k_ij xb_i (u_i - u_j)^2 with u = 3x = (1.8, 0.3, 0.9):
    // -(0.1 * 1.5^2 + 0.1 * 0.6^2) = -0.261.
    assert!((rate + 0.261).abs() < 1e-12, "{rate}");
    assert!((dissipation(&k, &x, &target) + 0.261).abs() < 1e-12);
}

/// Eq 14 by hand. As printed, with x off the simplex (sum 1.1) so that the
/// bracket is not trivially 0: chain 0-1-2, k = 0.3 both ways, x_bar =
/// (1/2, 1/4, 1/4), y = (0.5, 0.3, 0.3): edge (1, 0) has rest 1 - 0.8 = 0.2
/// over 1 - 0.75 = 0.25, so (0.8 - 1.2) * 0.3 * 0.05 = -0.006; edges out of
/// task 0 are 0 (y_0 = xb_0). On the simplex every term is 0.
#[test]
fn eq14_as_printed_by_hand() {
    let k =
        RateMatrix::from_k_rows(&[vec![-0.3, 0.3, 0.0], vec![0.3, -0.6, 0.3], vec![0.0, 0.3, -0.3]]).unwrap();
    let target = Target::new(vec![0.5, 0.25, 0.25]).unwrap();
    let terms = eq14_terms(&k, &[0.5, 0.3, 0.3], &target);
    for t in &terms {
        let want = if t.from == 0 { 0.0 } else { -0.006 };
        assert!((t.value - want).abs() < 1e-15, "{t:?}");
    }
    assert!(eq14_terms(&k, &[0.4925, 0.2575, 0.25], &target).iter().all(|t| t.value.abs() < 1e-16));
}

/// The two-group reading of Eq 14 does not imply convergence: same chain
/// and x_bar (not stationary: K x_bar = (-0.075, 0.075, 0)), at
/// x = x_bar + 0.1 K x_bar = (0.4925, 0.2575, 0.25). By hand (exact
/// fractions): every two-group term <= 0, summing to -2.475e-4, while
/// dV/dt = sum (x_i - xb_i)/xb_i (K x)_i = 621/200000 = +3.105e-3.
#[test]
fn eq14_two_group_terms_are_negative_while_v_rises() {
    let k =
        RateMatrix::from_k_rows(&[vec![-0.3, 0.3, 0.0], vec![0.3, -0.6, 0.3], vec![0.0, 0.3, -0.3]]).unwrap();
    let target = Target::new(vec![0.5, 0.25, 0.25]).unwrap();
    let x = [0.4925, 0.2575, 0.25];
    let terms = eq14_two_group_terms(&k, &x, &target);
    let want = [((0, 1), -6.75e-5), ((1, 0), -9e-5), ((1, 2), -9e-5), ((2, 1), 0.0)];
    for ((from, to), value) in want {
        let t = terms.iter().find(|t| (t.from, t.to) == (from, to)).unwrap();
        assert!((t.value - value).abs() < 1e-17, "{t:?} vs {value}");
    }
    let sum: f64 = terms.iter().map(|t| t.value).sum();
    assert!((sum + 2.475e-4).abs() < 1e-17, "{sum}");
    let rate = dv_dt_macro(&k, &x, &target);
    assert!((rate - 3.105e-3).abs() < 1e-15, "{rate}");
}

/// The survey behind MODEL.md §3, on a smaller seeded sample: no rise of
/// V towards the stationary distribution for any M, reversible or not;
/// rises for random targets at every M, some not forced by V(x0) < V(x*).
#[test]
fn the_survey_reproduces_the_claims_table_pattern() {
    for m in 2..=6 {
        for family in [Family::StronglyConnected, Family::Reversible] {
            let mut rng = Pcg64Mcg::seed_from_u64(100 + m as u64);
            let r = survey(SurveyConfig::new(m, 100, family, TargetChoice::Stationary), &mut rng).unwrap();
            assert_eq!((r.increasing_cases, r.positive_dv_dt_cases), (0, 0), "M = {m} {family:?}");
            if m >= 3 {
                assert!(r.eq10_positive_term_cases > 50, "M = {m}: {}", r.eq10_positive_term_cases);
            } else {
                assert_eq!(r.eq10_positive_term_cases, 0);
            }
            let r = survey(SurveyConfig::new(m, 100, family, TargetChoice::Random), &mut rng).unwrap();
            assert!(r.increasing_cases > 30, "M = {m} {family:?}: {r:?}");
            assert!(r.increasing_cases > r.forced_cases, "M = {m}: every rise was forced");
        }
    }
}
