//! `rates.json` of `forager calibrate`: the fitted constant K, its
//! intervals, the count estimates of Eq 5, the equilibria, the fit's
//! diagnostics and the feedback model, as one serde type [`Rates`] with one
//! writer ([`Rates::to_json`]) and one reader ([`Rates::read`]).
//!
//! `forager macro --rates` reads `K` (and `tasks`) from it, `--feedback` the
//! `feedback` block and `steps`. The reader takes a field left out as its
//! default, so a hand-written file needs only what its reader uses (a `K`, or
//! a `feedback` block); the feedback model itself must be whole.

use crate::error::{bad_input, Result};
use calibration::{FeedbackModel, FeedbackState, RateEstimate, SolverReport, TimeModel};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file name `forager calibrate` writes.
pub const RATES: &str = "rates.json";

/// `rates.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Rates {
    /// Task names, in index order.
    pub tasks: Vec<String>,
    /// K row-major in the macro convention (dx/dt = Kx, `K[j][i]` = k_ij,
    /// columns summing to zero: the transpose of the paper's Eq 3).
    #[serde(rename = "K")]
    pub k: Vec<Vec<f64>>,
    /// One entry per edge of the task graph.
    pub rates: Vec<RateEntry>,
    /// The fitted, micro and Appendix A equilibria.
    pub equilibrium: Equilibria,
    /// How well the constant K explains the runs.
    pub fit: FitReport,
    /// Clarabel on the constant-K QP.
    pub solver: SolverReport,
    /// The QP value against the count estimate.
    pub cross_check: CrossCheck,
    /// The steady-state window (states `from_step ..= to_step`).
    pub steady_state: StepRange,
    /// The feedback model (two tasks with cache counts), else none.
    pub feedback: Option<FeedbackBlock>,
    /// The simulate folders pooled.
    pub sources: Vec<String>,
    /// Repeats pooled.
    pub repeats: usize,
    /// Steps of every repeat.
    pub steps: usize,
    /// Count changes that no recorded transition explains.
    pub unexplained_changes: u64,
    /// Bootstrap of the intervals.
    pub bootstrap: BootstrapInfo,
}

/// One edge i -> j of `rates.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RateEntry {
    /// Task left, i.
    pub from: usize,
    /// Task taken, j.
    pub to: usize,
    /// `k_<i><j>` by task initials (`k_hs`), else `k_<i>_<j>`.
    pub name: String,
    /// k_ij of the constant-K fit.
    pub value: f64,
    /// Its 95% bootstrap interval over repeats.
    pub ci95: Option<[f64; 2]>,
    /// Eq 5 over the whole run.
    pub count_whole_run: CountEstimate,
    /// Eq 5 over the steady-state window.
    pub count_steady_state: CountEstimate,
}

/// A count estimate of Eq 5: transitions over robot-steps.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CountEstimate {
    /// The estimate (none without exposure).
    pub value: Option<f64>,
    /// Its 95% bootstrap interval.
    pub ci95: Option<[f64; 2]>,
    /// Transitions counted.
    pub transitions: u64,
    /// Robot-steps spent in the task left.
    pub robot_steps: u64,
}

impl From<&RateEstimate> for CountEstimate {
    fn from(e: &RateEstimate) -> Self {
        CountEstimate { value: e.value, ci95: e.ci95, transitions: e.transitions, robot_steps: e.robot_steps }
    }
}

/// The equilibria of `rates.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Equilibria {
    /// The null vector of the fitted K.
    pub fitted: Vec<f64>,
    /// The micro mean fractions over the steady-state window.
    pub micro: Vec<f64>,
    /// Appendix A, Eq 24 (harvesting, storing with the arena radii), else none.
    pub appendix_a: Option<Vec<f64>>,
}

/// The `fit` block: residuals and diagnostics of the constant-K fit.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct FitReport {
    /// Sum of squares at the solution.
    pub residual: f64,
    /// RMS of the macro trajectory against the micro mean fractions.
    pub rms_fraction_error: f64,
    /// The same up to the start of the steady window (the transient, Fig. 3).
    pub rms_fraction_error_transient: f64,
    /// The standard error of the micro mean fractions (the noise floor).
    pub micro_mean_standard_error: f64,
    /// Rows (repeat-steps) fitted.
    pub rows: usize,
    /// How a micro step maps onto dx/dt = Kx.
    pub time_model: TimeModel,
    /// The detailed-balance target of Eq 7, when imposed.
    pub detailed_balance: Option<DetailedBalance>,
    /// Largest QP constraint violation at the solution.
    pub max_constraint_violation: f64,
    /// Smallest eigenvalue of the information matrix per row.
    pub min_information: f64,
    /// Exact time model: distance of log(Phi) from a rate matrix.
    pub generator_violation: f64,
}

/// The target of `--detailed-balance` (Eq 7: k_ij xbar_i = k_ji xbar_j).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct DetailedBalance {
    /// As given: `appendix-a`, `micro` or the fractions.
    pub target: String,
    /// The fractions imposed.
    pub xbar: Vec<f64>,
}

/// The cross-check of the QP value against the whole-run count estimate.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CrossCheck {
    /// What is compared.
    pub what: String,
    /// Largest |k_QP - k_count| / k_count over the edges.
    pub max_relative_difference: f64,
}

/// A window of states `from_step ..= to_step`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct StepRange {
    /// First state.
    pub from_step: usize,
    /// Last state.
    pub to_step: usize,
}

/// Replicates and seed of the bootstrap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct BootstrapInfo {
    /// Replicates (resampling repeats).
    pub replicates: usize,
    /// Seed of the resampling.
    pub seed: u64,
}

/// The `feedback` block: the closed-loop model of `calibration::feedback`
/// (its fields flattened in) and how well it follows the runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeedbackBlock {
    /// The model: coefficients, memory, lag, cache balance, O and N.
    #[serde(flatten)]
    pub model: FeedbackModel,
    /// The form, in words.
    #[serde(default)]
    pub form: String,
    /// Names of the basis functions ([`calibration::feedback::BASIS`]).
    #[serde(default)]
    pub basis: Vec<String>,
    /// Whether the sign rule of Eq 16-17 was imposed.
    #[serde(default)]
    pub monotone: bool,
    /// Weighted sum of squares of the rate fit.
    #[serde(default)]
    pub rate_residual: f64,
    /// Sum of squares of the cache-balance fit.
    #[serde(default)]
    pub cache_residual: f64,
    /// RMS of the model's fractions against the micro mean.
    #[serde(default)]
    pub rms_fraction_error: f64,
    /// The same up to the start of the steady window.
    #[serde(default)]
    pub rms_fraction_error_transient: f64,
    /// RMS of the model's cache objects against the micro mean.
    #[serde(default)]
    pub rms_cache_error: f64,
    /// The model's first state (none: all harvesting, empty cache).
    #[serde(default)]
    pub start_state: Option<FeedbackState>,
    /// The model's last state.
    #[serde(default)]
    pub end_state: Option<FeedbackState>,
    /// Clarabel on the two fits.
    #[serde(default)]
    pub solver: FeedbackSolvers,
}

/// The solver reports of the feedback fit.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct FeedbackSolvers {
    /// The rate coefficients.
    pub rates: SolverReport,
    /// The cache balance (alpha, beta).
    pub cache: SolverReport,
}

/// The name of the rate k_ij among `tasks`: `k_` and the two tasks'
/// initials when the initials tell the tasks apart (`k_hs`), else `k_i_j`.
/// `rates.json` names its entries so, and `rates_timeseries.csv` its columns.
pub fn edge_label(tasks: &[String], i: usize, j: usize) -> String {
    let initials: Vec<char> = tasks.iter().map(|t| t.chars().next().unwrap_or('?')).collect();
    let unique = initials.iter().collect::<std::collections::BTreeSet<_>>().len() == initials.len();
    if unique {
        format!("k_{}{}", initials[i], initials[j])
    } else {
        format!("k_{i}_{j}")
    }
}

impl Rates {
    /// `rates.json`'s text: keys in alphabetical order at every level (the
    /// file has always been written through `serde_json::Value`), numbers as
    /// serde_json writes them, `null` for an absent or non-finite value.
    pub fn to_json(&self) -> Result<String> {
        // Through a Value: its keys come out sorted, as the file always had them.
        super::json_text(&serde_json::to_value(self)?)
    }

    /// Reads `rates.json` at `path` (missing fields take their defaults).
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
        serde_json::from_str(&text).map_err(|e| {
            bad_input(format!("{}: not a rates.json of `forager calibrate`: {e}", path.display()))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solver(status: &str) -> SolverReport {
        SolverReport {
            status: status.into(),
            iterations: 9,
            objective: -7.9e-6,
            primal_residual: 2.4e-15,
            dual_residual: 3.9e-15,
        }
    }

    fn example() -> Rates {
        let state = |x_s: f64| FeedbackState { x_h: 1.0 - x_s, x_s, cache_objects: 19.5, cache_memory: 0.39 };
        Rates {
            tasks: vec!["harvesting".into(), "storing".into()],
            k: vec![vec![-0.0079, 0.0209], vec![0.0079, -0.0209]],
            rates: vec![RateEntry {
                from: 0,
                to: 1,
                name: "k_hs".into(),
                value: 0.0079,
                ci95: Some([0.0075, 0.0082]),
                count_whole_run: CountEstimate {
                    value: Some(0.003),
                    ci95: None,
                    transitions: 4392,
                    robot_steps: 1460919,
                },
                count_steady_state: CountEstimate::default(),
            }],
            equilibrium: Equilibria {
                fitted: vec![0.7255, 0.2745],
                micro: vec![0.72, 0.28],
                appendix_a: Some(vec![0.625, 0.375]),
            },
            fit: FitReport {
                residual: 7.5,
                rows: 40000,
                time_model: TimeModel::Exact,
                detailed_balance: Some(DetailedBalance { target: "micro".into(), xbar: vec![0.7, 0.3] }),
                min_information: 1.0 / 3.0,
                ..FitReport::default()
            },
            solver: solver("Solved"),
            cross_check: CrossCheck { what: "QP against counts".into(), max_relative_difference: 1.74 },
            steady_state: StepRange { from_step: 1000, to_step: 2000 },
            feedback: Some(FeedbackBlock {
                model: FeedbackModel {
                    k_hs: [0.005, 1.2e-11, -0.009, 0.04],
                    k_sh: [0.02, -0.08, 0.07, -0.04],
                    memory_steps: 20.0,
                    alpha: 0.016,
                    beta: 0.065,
                    delivery_lag: 10,
                    objects: 50.0,
                    robots: 50.0,
                },
                form: "k_hs = ...".into(),
                basis: calibration::feedback::BASIS.iter().map(|b| b.to_string()).collect(),
                monotone: true,
                rate_residual: 435.4,
                cache_residual: 15.4,
                rms_fraction_error: 0.016,
                rms_fraction_error_transient: 0.021,
                rms_cache_error: 1.57,
                start_state: Some(state(0.0)),
                end_state: Some(state(0.27)),
                solver: FeedbackSolvers { rates: solver("Solved"), cache: solver("AlmostSolved") },
            }),
            sources: vec!["runs/baseline".into()],
            repeats: 20,
            steps: 2000,
            unexplained_changes: 0,
            bootstrap: BootstrapInfo { replicates: 400, seed: 1 },
        }
    }

    #[test]
    fn edge_labels_use_initials_when_unique() {
        let t = vec!["harvesting".to_string(), "storing".to_string()];
        assert_eq!(edge_label(&t, 0, 1), "k_hs");
        let t = vec!["sa".to_string(), "sb".to_string()];
        assert_eq!(edge_label(&t, 1, 0), "k_1_0");
    }

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        let dir = std::env::temp_dir().join(format!("forager-rates-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(RATES);
        for rates in [example(), Rates { feedback: None, ..example() }] {
            let text = rates.to_json().unwrap();
            std::fs::write(&path, &text).unwrap();
            let back = Rates::read(&path).unwrap();
            assert_eq!(back, rates);
            assert_eq!(back.to_json().unwrap(), text);
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_chain_of_three_tasks_round_trips() {
        let tasks: Vec<String> = ["harvesting", "relay_1", "storing"].map(String::from).to_vec();
        let edge = |from: usize, to: usize, value: f64| RateEntry {
            from,
            to,
            name: edge_label(&tasks, from, to),
            value,
            ci95: Some([value * 0.9, value * 1.1]),
            ..RateEntry::default()
        };
        let chain = Rates {
            tasks: tasks.clone(),
            k: vec![vec![-0.01, 0.02, 0.0], vec![0.01, -0.028, 0.007], vec![0.0, 0.008, -0.007]],
            rates: vec![edge(0, 1, 0.01), edge(1, 0, 0.02), edge(1, 2, 0.008), edge(2, 1, 0.007)],
            equilibrium: Equilibria {
                fitted: vec![0.48, 0.25, 0.27],
                micro: vec![0.6, 0.21, 0.19],
                appendix_a: Some(vec![7.0 / 15.0, 1.0 / 3.0, 0.2]),
            },
            feedback: None,
            ..example()
        };
        assert_eq!(
            chain.rates.iter().map(|e| e.name.as_str()).collect::<Vec<_>>(),
            ["k_hr", "k_rh", "k_rs", "k_sr"]
        );
        let dir = std::env::temp_dir().join(format!("forager-rates-chain-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(RATES);
        let text = chain.to_json().unwrap();
        std::fs::write(&path, &text).unwrap();
        let back = Rates::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(back, chain);
        assert_eq!(back.to_json().unwrap(), text);
    }

    #[test]
    fn keys_are_sorted_and_absent_values_are_null() {
        let text = Rates { feedback: None, ..example() }.to_json().unwrap();
        assert!(text.starts_with("{\n  \"K\": ["), "{text}");
        assert!(text.contains("\"feedback\": null,\n  \"fit\": {\n    \"detailed_balance\": {"), "{text}");
        assert!(text.contains("\"ci95\": null,"), "{text}");
        assert!(text.contains("\"time_model\": \"exact\""), "{text}");
        let fb = example().to_json().unwrap();
        assert!(fb.contains("\"alpha\": 0.016,\n    \"basis\": ["), "the model's fields sort in: {fb}");
        assert!(fb.contains("\"memory_steps\": 20.0,"), "{fb}");
    }

    #[test]
    fn a_hand_written_file_needs_only_what_its_reader_uses() {
        let dir = std::env::temp_dir().join(format!("forager-rates-hand-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(RATES);
        std::fs::write(&path, r#"{"K": [[-1, 1], [1, -1]], "solver": {"status": "Solved"}}"#).unwrap();
        let r = Rates::read(&path).unwrap();
        assert_eq!((r.k.len(), r.feedback.is_none(), r.solver.status.as_str()), (2, true, "Solved"));
        std::fs::write(&path, r#"{"feedback": {"k_hs": [0, 0, 0, 0]}}"#).unwrap();
        let e = Rates::read(&path).unwrap_err().to_string();
        assert!(e.contains("missing field") && e.contains(RATES), "{e}");
        std::fs::write(&path, r#"{"K": [[null, 1], [1, -1]]}"#).unwrap();
        assert!(Rates::read(&path).unwrap_err().is_bad_input());
        std::fs::remove_dir_all(&dir).ok();
    }
}
