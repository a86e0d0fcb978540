//! The fit against data whose K is known: the macro model's own trajectories
//! (no noise) and a stochastic simulation of the Markov chain with rates K.

use calibration::{
    bootstrap_constant_rates, equilibrium, fit_constant_rates, fit_constant_rates_to_trajectory,
    linalg::trajectory, window_rates, Bootstrap, ConstantFitOptions, Observations, RunRow, StepWindow,
    TaskGraph, TimeModel, Transition,
};
use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// K in the macro convention from (k_01, k_10).
fn k2(k01: f64, k10: f64) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[-k01, k10, k01, -k10])
}

fn k3() -> DMatrix<f64> {
    // Edges 0->1 (0.03), 1->0 (0.01), 1->2 (0.02), 2->1 (0.04), 0->2 (0.005), 2->0 (0.015).
    let mut k = DMatrix::zeros(3, 3);
    for &(i, j, v) in &[(0, 1, 0.03), (1, 0, 0.01), (1, 2, 0.02), (2, 1, 0.04), (0, 2, 0.005), (2, 0, 0.015)]
    {
        k[(j, i)] = v;
        k[(i, i)] -= v;
    }
    k
}

#[test]
fn macro_euler_trajectories_give_back_k_to_1e_6() {
    for (k, x0) in
        [(k2(0.02, 0.03), vec![1.0, 0.0]), (k2(0.2, 0.05), vec![0.3, 0.7]), (k3(), vec![1.0, 0.0, 0.0])]
    {
        let m = k.nrows();
        let xs = trajectory(&k, TimeModel::Euler, &DVector::from_vec(x0), 300);
        let fit =
            fit_constant_rates_to_trajectory(&xs, &ConstantFitOptions::new(TaskGraph::complete(m))).unwrap();
        assert_eq!(fit.solver.status, "Solved");
        assert!((&fit.k - &k).amax() < 1e-6, "fitted {} true {}", fit.k, k);
        assert!(fit.residual < 1e-12, "residual {}", fit.residual);
        assert!(fit.max_constraint_violation < 1e-9);
        // Columns sum to zero.
        for i in 0..m {
            assert!(fit.k.column(i).sum().abs() < 1e-9);
        }
    }
}

#[test]
fn macro_exact_trajectories_give_back_k_to_1e_6() {
    for (k, x0) in
        [(k2(0.02, 0.03), vec![1.0, 0.0]), (k2(0.5, 0.3), vec![0.0, 1.0]), (k3(), vec![0.2, 0.0, 0.8])]
    {
        let m = k.nrows();
        let xs = trajectory(&k, TimeModel::Exact, &DVector::from_vec(x0), 200);
        let mut opts = ConstantFitOptions::new(TaskGraph::complete(m));
        opts.time_model = TimeModel::Exact;
        let fit = fit_constant_rates_to_trajectory(&xs, &opts).unwrap();
        assert!((&fit.k - &k).amax() < 1e-6, "fitted {} true {}", fit.k, k);
        assert!(fit.generator_violation < 1e-9);
        // The Euler reading of the same data is off by O(k^2): it is a
        // different estimand, not a bug (documented in MODEL.md §4).
        let euler =
            fit_constant_rates_to_trajectory(&xs, &ConstantFitOptions::new(TaskGraph::complete(m))).unwrap();
        assert!((&euler.k - &k).amax() > 1e-6);
    }
}

#[test]
fn the_macro_models_own_exact_solution_gives_back_k_to_1e_6() {
    // Data made by macro_model::solve::exact (x(t) = e^{Kt} x0 at t = 0, 1,
    // ..., 300), fitted with the exact time model; the fitted K is accepted
    // by macro_model's RateMatrix as it stands (what `forager macro --rates` reads).
    for (k, x0) in [(k2(0.02, 0.03), vec![1.0, 0.0]), (k3(), vec![1.0, 0.0, 0.0])] {
        let m = k.nrows();
        let rates = macro_model::RateMatrix::from_k(k.clone()).unwrap();
        let times: Vec<f64> = (0..=300).map(f64::from).collect();
        let sol = macro_model::solve::exact(&rates, &x0, &times).unwrap();
        let xs: Vec<DVector<f64>> =
            (0..times.len()).map(|n| DVector::from_fn(m, |i, _| sol.trajectory.x[n][i])).collect();
        let mut opts = ConstantFitOptions::new(TaskGraph::complete(m));
        opts.time_model = TimeModel::Exact;
        let fit = fit_constant_rates_to_trajectory(&xs, &opts).unwrap();
        assert!((&fit.k - &k).amax() < 1e-6, "fitted {} true {}", fit.k, k);
        let back = macro_model::RateMatrix::from_k(fit.k.clone()).unwrap();
        assert_eq!(back.m(), m);
    }
}

#[test]
fn rates_off_the_graph_stay_zero_and_rates_stay_nonnegative() {
    // True K uses 0->2 and 2->0, which the graph forbids: the fit must keep
    // them at zero and explain what it can with the allowed edges.
    let k = k3();
    let xs = trajectory(&k, TimeModel::Euler, &DVector::from_vec(vec![1.0, 0.0, 0.0]), 300);
    let graph = TaskGraph::new(3, vec![(0, 1), (1, 0), (1, 2), (2, 1)]).unwrap();
    let fit = fit_constant_rates_to_trajectory(&xs, &ConstantFitOptions::new(graph)).unwrap();
    assert!(fit.k[(2, 0)].abs() < 1e-9 && fit.k[(0, 2)].abs() < 1e-9);
    for i in 0..3 {
        for j in 0..3 {
            if i != j {
                assert!(fit.k[(j, i)] > -1e-9);
            }
        }
        assert!(fit.k.column(i).sum().abs() < 1e-9);
    }
    assert!(fit.residual > 1e-8, "a restricted graph cannot fit exactly");
}

#[test]
fn detailed_balance_pins_the_equilibrium_to_x_bar() {
    let k = k2(0.02, 0.03);
    let xs = trajectory(&k, TimeModel::Euler, &DVector::from_vec(vec![1.0, 0.0]), 300);
    let mut opts = ConstantFitOptions::new(TaskGraph::complete(2));
    // Appendix A for r_s = 3, r_h = 5: x_bar = (5/8, 3/8).
    opts.detailed_balance = Some(DVector::from_vec(vec![5.0, 3.0]));
    let fit = fit_constant_rates_to_trajectory(&xs, &opts).unwrap();
    let x = equilibrium(&fit.k).unwrap();
    assert!((x[1] - 0.375).abs() < 1e-8, "{x}");
    // k_01 xbar_0 = k_10 xbar_1 (Eq. 7).
    assert!((fit.k[(1, 0)] * 0.625 - fit.k[(0, 1)] * 0.375).abs() < 1e-10);
    // The unconstrained equilibrium is 0.4, so the constraint costs residual.
    assert!(fit.residual > 1e-6);
}

/// N robots, each in task i switches to j with probability k_ij per step
/// (the discrete chain whose mean is x(t+1) = (I + K) x(t)).
fn markov_chain(
    k: &DMatrix<f64>,
    robots: usize,
    steps: usize,
    repeats: usize,
    seed: u64,
) -> (Vec<RunRow>, Vec<Transition>) {
    let m = k.nrows();
    let mut runs = Vec::new();
    let mut transitions = Vec::new();
    for r in 0..repeats {
        let mut rng = Pcg64Mcg::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(r as u64));
        let mut task = vec![0usize; robots];
        let counts = |task: &[usize]| {
            let mut n = vec![0u32; m];
            for &t in task {
                n[t] += 1;
            }
            n
        };
        runs.push(RunRow { repeat: r as u64, step: 0, n_per_task: counts(&task), cache_objects: None });
        for s in 1..=steps {
            for (robot, t) in task.iter_mut().enumerate() {
                let u: f64 = rng.random();
                let mut acc = 0.0;
                for j in (0..m).filter(|&j| j != *t) {
                    acc += k[(j, *t)];
                    if u < acc {
                        transitions.push(Transition {
                            repeat: r as u64,
                            step: s as u64,
                            robot: robot as u64,
                            from: *t,
                            to: j,
                        });
                        *t = j;
                        break;
                    }
                }
            }
            runs.push(RunRow {
                repeat: r as u64,
                step: s as u64,
                n_per_task: counts(&task),
                cache_objects: None,
            });
        }
    }
    (runs, transitions)
}

#[test]
fn bootstrap_intervals_cover_the_true_rates_in_most_seeds() {
    let k = k2(0.02, 0.03);
    let truth = [0.02, 0.03];
    let graph = TaskGraph::complete(2);
    let seeds = 100;
    let (mut count_hits, mut qp_hits, mut total) = (0, 0, 0);
    let mut max_gap = 0.0f64;
    for seed in 0..seeds {
        let (runs, trans) = markov_chain(&k, 50, 400, 20, seed);
        let obs = Observations::new(2, &runs, &trans).unwrap();
        assert_eq!(obs.unexplained_changes(), 0);
        let boot = Bootstrap { replicates: 400, seed: 1000 + seed };
        let counts = window_rates(&obs, &graph, StepWindow::whole(400), &boot).unwrap();
        let opts = ConstantFitOptions::new(graph.clone());
        let fit = fit_constant_rates(&obs, &opts).unwrap();
        let qp_ci =
            bootstrap_constant_rates(&obs, &opts, &Bootstrap { replicates: 200, seed: 2000 + seed }).unwrap();
        for (e, &true_rate) in truth.iter().enumerate() {
            let [lo, hi] = counts[e].ci95.unwrap();
            count_hits += usize::from(lo <= true_rate && true_rate <= hi);
            let [lo, hi] = qp_ci[e].unwrap();
            qp_hits += usize::from(lo <= true_rate && true_rate <= hi);
            total += 1;
            // Cross-check: QP and count estimate the same constant rate.
            let gap = (fit.edge_rates(&graph)[e] - counts[e].value.unwrap()).abs();
            max_gap = max_gap.max(gap / true_rate);
        }
    }
    let count_cov = count_hits as f64 / total as f64;
    let qp_cov = qp_hits as f64 / total as f64;
    println!("coverage over {seeds} seeds x 2 rates: count {count_cov:.3}, QP {qp_cov:.3}; max |QP - count| / k = {max_gap:.3}");
    assert!(count_cov >= 0.85, "count-estimate coverage {count_cov}");
    assert!(qp_cov >= 0.85, "QP coverage {qp_cov}");
    assert!(max_gap < 0.25, "QP and count estimates disagree by {max_gap} of the rate");
}

#[test]
fn large_swarm_chain_estimates_converge_to_k() {
    // 2000 robots x 20 repeats: the count estimate's relative error is a few
    // 1e-3; the QP fit of the fractions is noisier but unbiased.
    let k = k3();
    let (runs, trans) = markov_chain(&k, 2000, 200, 10, 7);
    let obs = Observations::new(3, &runs, &trans).unwrap();
    let graph = TaskGraph::complete(3);
    let counts = window_rates(&obs, &graph, StepWindow::whole(200), &Bootstrap::default()).unwrap();
    for est in &counts {
        let truth = k[(est.to, est.from)];
        assert!((est.value.unwrap() - truth).abs() < 0.05 * truth, "{est:?} vs {truth}");
    }
    let fit = fit_constant_rates(&obs, &ConstantFitOptions::new(graph)).unwrap();
    assert!((&fit.k - &k).amax() < 0.004, "{}", fit.k);
}
