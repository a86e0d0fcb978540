//! A micro run (`forager macro --from SIMDIR`): V(t) (Eq 8) of a `forager
//! simulate` run's mean task fractions against Appendix A (Eq 24) or a
//! given target, smoothed, with the pointwise noise band of the repeats;
//! and which prediction the steady state is nearer, Eq 24 or the
//! travel-time balance.

use super::{flagged, lyapunov_json, trajectory_csv, MacroOptions, MacroRun};
use crate::error::{bad_input, Result};
use crate::records::run::{read_scenario, Summary, Timeseries, SCENARIO, SUMMARY, TIMESERIES};
use macro_model::appendix_a::{predictions, target_from_n_storing, Predictions};
use macro_model::lyapunov::{monitor_micro, noise_band, MicroOptions, NoiseBand, Target};
use macro_model::solve::Trajectory;
use macro_model::stats::Stat;
use serde_json::{json, Value};
use std::path::Path;

/// The options of a micro run beyond [`MacroOptions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MicroRunOptions {
    /// Moving-average window (steps) of V before the monotonicity test
    /// (1 = none; the flag's default is 51).
    pub window: usize,
    /// Half-width, in standard errors of the across-repeat mean, of the
    /// noise band (the flag's default is 3).
    pub noise_z: f64,
}

/// A `forager simulate` folder's task fractions and what it says about
/// Appendix A.
#[derive(Debug, Clone, PartialEq)]
pub struct MicroRun {
    /// Task names, outer to inner (timeseries.csv's `n_<task>_mean` columns).
    pub tasks: Vec<String>,
    /// x_i = n_i / sum_j n_j of the mean counts, t = step (two tasks: (x_h, x_s)).
    pub fractions: Trajectory,
    /// Standard errors of the fractions' across-repeat means, when the
    /// folder says how many repeats there were.
    pub standard_errors: Option<Vec<Vec<f64>>>,
    /// Repeats (summary.json, else scenario.toml).
    pub repeats: Option<f64>,
    /// Robots (summary.json, else scenario.toml).
    pub robots: Option<f64>,
    /// Appendix A's storing fraction from summary.json.
    pub appendix_a_fraction: Option<f64>,
    /// A chain's fractions of the chained Appendix A and where they came
    /// from (summary.json, else scenario.toml's ring_radii).
    pub chain_appendix_a: Option<(Vec<f64>, String)>,
    /// The steady storing fraction of summary.json.
    pub steady_storing_fraction: Option<f64>,
    /// A chain's steady fraction of every task from summary.json.
    pub chain_steady: Option<Vec<f64>>,
    /// Eq 24 and the travel-time balance for scenario.toml's set-up (two tasks).
    pub predictions: Option<Predictions>,
}

impl MicroRun {
    /// Reads `timeseries.csv` (required: the two tasks harvesting and
    /// storing, or a chain's), and `summary.json` and `scenario.toml` when
    /// present.
    pub fn read(dir: &Path) -> Result<Self> {
        let flag = format!("--from {}", dir.display());
        if !dir.is_dir() {
            return Err(bad_input(format!("{flag}: not a folder; expected forager simulate output")));
        }
        let path = dir.join(TIMESERIES);
        if let Err(e) = std::fs::metadata(&path) {
            return Err(bad_input(format!(
                "{flag}: cannot read {TIMESERIES} ({e}); expected forager simulate output"
            )));
        }
        let ts = Timeseries::read(&path)?;
        if ts.tasks != agent_sim::task::task_names(ts.tasks.len()) {
            return Err(bad_input(format!(
                "{flag}: {TIMESERIES} has the tasks {:?}; --from monitors harvesting, storing or a chain \
                 harvesting, relay_1, ..., storing",
                ts.tasks
            )));
        }
        let (mut t, mut x, mut sds) = (Vec::new(), Vec::new(), Vec::new());
        for (line, row) in ts.rows.iter().enumerate() {
            let n: f64 = row.n.iter().map(|c| c.mean).sum();
            if !(n > 0.0 && row.n.iter().all(|c| c.mean >= 0.0)) {
                let names: Vec<String> = ts.tasks.iter().map(|t| format!("n_{t}_mean")).collect();
                return Err(bad_input(format!(
                    "{flag}: {TIMESERIES} line {}: no robots ({} = {n})",
                    line + 2,
                    names.join(" + ")
                )));
            }
            t.push(row.step as f64);
            x.push(row.n.iter().map(|c| c.mean / n).collect());
            sds.push(row.n.iter().map(|c| c.sd / n).collect::<Vec<f64>>());
        }
        let fractions = Trajectory::new(t, x).map_err(|e| bad_input(format!("{flag}: {TIMESERIES}: {e}")))?;
        // summary.json through its one reader, when the folder has one.
        let summary = match dir.join(SUMMARY).is_file() {
            true => Some(Summary::read(&dir.join(SUMMARY))?),
            false => None,
        };
        let scenario = match dir.join(SCENARIO).is_file() {
            true => Some(read_scenario(dir)?.0),
            false => None,
        };
        let robots =
            summary.as_ref().map(|s| s.robots as f64).or(scenario.as_ref().map(|s| s.swarm.robots as f64));
        let repeats = summary
            .as_ref()
            .map(|s| f64::from(s.repeats))
            .or(scenario.as_ref().map(|s| f64::from(s.run.repeats)));
        let appendix_a_fraction = summary.as_ref().map(|s| s.appendix_a.storing_fraction);
        let steady_storing_fraction = summary.as_ref().map(|s| s.steady_state.storing_fraction.mean);
        let chain_appendix_a = match (&summary, &scenario) {
            (Some(s), _) if s.appendix_a.chain.is_some() => s
                .appendix_a
                .chain
                .as_ref()
                .map(|c| (c.fractions.clone(), "summary.json appendix_a (Eq 24 chained)".to_string())),
            (_, Some(sc)) if sc.arena.is_chain() => {
                let x = macro_model::appendix_a::chain_fractions(&sc.arena.ring_radii())
                    .map_err(|e| bad_input(format!("{flag}: {SCENARIO}: {e}")))?;
                Some((x, "scenario.toml ring_radii (Eq 24 chained)".to_string()))
            }
            _ => None,
        };
        let chain_steady = summary
            .as_ref()
            .and_then(|s| s.steady_state.chain.as_ref())
            .map(|c| c.fractions.iter().map(|f| f.mean).collect());
        let predictions = match &scenario {
            Some(s) if !s.arena.is_chain() => {
                let (a, v_h) = (&s.arena, s.swarm.speed);
                let v_s = v_h * s.swarm.storing_speed_factor;
                let p = predictions(
                    a.cache_outer_radius,
                    a.harvest_outer_radius,
                    v_s,
                    v_h,
                    robots.unwrap_or(1.0),
                )
                .map_err(|e| bad_input(format!("{flag}: {SCENARIO}: {e}")))?;
                Some(p)
            }
            _ => None,
        };
        let standard_errors = match repeats {
            Some(r) if r >= 2.0 => {
                Some(sds.iter().map(|row| row.iter().map(|sd| sd / r.sqrt()).collect()).collect())
            }
            _ => None,
        };
        Ok(MicroRun {
            tasks: ts.tasks.clone(),
            fractions,
            standard_errors,
            repeats,
            robots,
            appendix_a_fraction,
            chain_appendix_a,
            steady_storing_fraction,
            chain_steady,
            predictions,
        })
    }
}

/// Task `i`'s fraction averaged over the last quarter of the series.
fn tail_mean(fractions: &Trajectory, i: usize) -> f64 {
    let n = fractions.len();
    let tail: Vec<f64> = fractions.x[n - n.div_ceil(4)..].iter().map(|x| x[i]).collect();
    Stat::of(&tail).mean
}

/// Monitors V of the run in `dir`.
pub fn run(dir: &Path, micro: &MicroRunOptions, opts: &MacroOptions) -> Result<MacroRun> {
    opts.check()?;
    if micro.window == 0 {
        return Err(bad_input("--window 0: the moving-average window must be >= 1 sample"));
    }
    if !(micro.noise_z.is_finite() && micro.noise_z >= 0.0) {
        return Err(bad_input(format!("--noise-z {}: must be a finite number >= 0", micro.noise_z)));
    }
    let run = MicroRun::read(dir)?;
    let m = run.tasks.len();
    let chain_target = match (&run.chain_appendix_a, m > 2) {
        (Some((x, source)), true) => {
            Some((Target::new(x.clone()).map_err(flagged("--from appendix_a"))?, source.clone()))
        }
        _ => None,
    };
    let (target, target_source) = match (opts.target_for(m)?, run.appendix_a_fraction, &run.predictions) {
        (Some(t), _, _) => (t, "--target".to_string()),
        (None, _, _) if m > 2 => chain_target.ok_or_else(|| {
            bad_input(format!(
                "--from {}: neither summary.json appendix_a nor scenario.toml ring_radii found; give --target",
                dir.display()
            ))
        })?,
        (None, Some(x_s), _) => (
            target_from_n_storing(x_s, 1.0).map_err(flagged("--from summary.json appendix_a"))?,
            "summary.json appendix_a (Eq 24)".to_string(),
        ),
        (None, None, Some(p)) => (
            target_from_n_storing(p.eq24_storing_fraction, 1.0).map_err(flagged("--from scenario.toml"))?,
            "scenario.toml radii (Eq 24)".to_string(),
        ),
        (None, None, None) => {
            return Err(bad_input(format!(
            "--from {}: neither summary.json appendix_a nor scenario.toml arena radii found; give --target",
            dir.display()
        )))
        }
    };
    let options = MicroOptions { window: micro.window, tolerance: opts.tolerance, epsilon: opts.epsilon };
    let lyap = monitor_micro(&run.fractions, &target, options)?;
    let band: Option<NoiseBand> = match &run.standard_errors {
        Some(se) => Some(noise_band(&run.fractions, se, &target, micro.noise_z, 1)?),
        None => None,
    };
    let r = &lyap.report;
    // The verdict: an explicit tolerance on the smoothed V, else the noise
    // band when the folder allows one, else the smoothed V's auto tolerance.
    let (monotone, verdict_rule, verdict) = match (&band, opts.tolerance) {
        (Some(b), None) => (
            b.monotone,
            format!(
                "no significant rise: V's pointwise band (x +- {} standard errors of the mean over {} \
                 repeats) never lies wholly above an earlier band",
                micro.noise_z,
                run.repeats.unwrap_or(f64::NAN),
            ),
            format!(
                "rises beyond its noise by {:.3e} from t = {} to t = {}",
                b.significant_increase,
                b.from.unwrap_or(f64::NAN),
                b.at.unwrap_or(f64::NAN)
            ),
        ),
        _ => (
            r.monotone,
            if lyap.tolerance_auto {
                format!(
                    "smoothed V rises by at most 6 x noise_sd / sqrt(window), noise_sd = 1.4826 x median \
                     |V - V_smoothed| = {} (no sd columns or repeats for a noise band)",
                    lyap.noise_sd
                )
            } else {
                format!("smoothed V rises by at most --tolerance {}", r.tolerance)
            },
            format!(
                "smoothed V rises by {:.3e} (tolerance {:.3e}) from t = {} to t = {}",
                r.max_increase,
                r.tolerance,
                r.max_increase_from.unwrap_or(f64::NAN),
                r.max_increase_at.unwrap_or(f64::NAN)
            ),
        ),
    };
    let steady = run.steady_storing_fraction.unwrap_or_else(|| tail_mean(&run.fractions, m - 1));
    let equilibrium: Vec<f64> = match (m, &run.chain_steady) {
        (2, _) => vec![1.0 - steady, steady],
        (_, Some(x)) => x.clone(),
        _ => (0..m).map(|i| tail_mean(&run.fractions, i)).collect(),
    };
    let steady_source = match (m, &run.chain_steady, run.steady_storing_fraction) {
        (2, _, Some(_)) => "summary.json steady_state.storing_fraction",
        (_, Some(_), _) if m > 2 => "summary.json steady_state.<task>_fraction",
        _ => "mean of the last quarter of timeseries.csv",
    };
    let nearest = run.predictions.map(|p| {
        let (d24, dtt) =
            ((p.eq24_storing_fraction - steady).abs(), (p.travel_time_storing_fraction - steady).abs());
        if d24 <= dtt {
            "eq24"
        } else {
            "travel_time"
        }
    });

    let mut extra: Vec<(&str, &[f64])> = vec![("V_smoothed", &lyap.v_smoothed)];
    if let Some(b) = &band {
        extra.push(("V_low", &b.v_low));
        extra.push(("V_high", &b.v_high));
    }
    let mut lyapunov = lyapunov_json(r, &verdict_rule, r.tolerance);
    lyapunov["monotone"] = json!(monotone);
    lyapunov["smoothed_monotone"] = json!(r.monotone);
    lyapunov["significant_increase"] = json!(band.as_ref().map(|b| b.significant_increase));
    lyapunov["significant_increase_from"] = json!(band.as_ref().and_then(|b| b.from));
    lyapunov["significant_increase_at"] = json!(band.as_ref().and_then(|b| b.at));
    lyapunov["noise_z"] = json!(band.as_ref().map(|b| b.z));
    let summary = json!({
        "mode": "micro",
        "source": dir.display().to_string(),
        "tasks": m,
        "task_names": run.tasks,
        "robots": run.robots,
        "repeats": run.repeats,
        "target": target.x_bar(),
        "target_source": target_source,
        "equilibrium": equilibrium,
        "equilibrium_source": steady_source,
        "spectral_gap": Value::Null,
        "detailed_balance": Value::Null,
        "notes": "a micro run has no K: spectral_gap and detailed_balance are null (forager calibrate fits K)",
        "window": micro.window,
        "noise_sd": lyap.noise_sd,
        "lyapunov": lyapunov,
        "lyapunov_raw": {
            "initial": lyap.v_raw.first(),
            "final": lyap.v_raw.last(),
            "min": lyap.v_raw.iter().copied().fold(f64::INFINITY, f64::min),
        },
        "predictions": run.predictions.map(|p| json!({
            "eq24_storing_fraction": p.eq24_storing_fraction,
            "travel_time_storing_fraction": p.travel_time_storing_fraction,
            "travel_time_note": "forager's extension (not in the paper): n_s v_s / r_s = n_h v_h / r_h",
            "micro_storing_fraction": steady,
            "nearest": nearest,
        })),
        "mass_error_max": run.fractions.mass_error_max(),
    });
    let headline = format!(
        "macro --from: V {:.4e} -> {:.4e} (smoothed over {} steps) against {:?} ({target_source}); {}",
        r.initial,
        r.final_value,
        micro.window,
        target.x_bar(),
        if monotone { "non-increasing within its noise".to_string() } else { verdict },
    );
    Ok(MacroRun {
        trajectory_csv: trajectory_csv(&run.fractions, &lyap.v_raw, &lyap.dv_dt, &extra),
        summary,
        headline,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::run::{write_folder, RunTables};

    #[test]
    fn a_simulate_folder_reads_with_its_summary_facts() {
        let mut sc = agent_sim::presets::get("baseline").unwrap().scenario;
        (sc.run.steps, sc.run.repeats) = (30, 2);
        let p = sc.check().unwrap();
        let tables = RunTables::from_records(&agent_sim::run_all(&p, false).unwrap());
        let dir = std::env::temp_dir().join(format!("forager-micro-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let summary = write_folder(&dir, &p, &tables, 0.1).unwrap();
        let run = MicroRun::read(&dir).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(run.robots, Some(summary.robots as f64));
        assert_eq!(run.repeats, Some(2.0));
        assert_eq!(run.appendix_a_fraction, Some(summary.appendix_a.storing_fraction));
        assert_eq!(run.steady_storing_fraction, Some(summary.steady_state.storing_fraction.mean));
        assert_eq!(run.fractions.len(), 31);
        assert!(run.standard_errors.is_some() && run.predictions.is_some());
    }
}
