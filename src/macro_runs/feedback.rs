//! The closed-loop feedback model that `forager calibrate` fits (`forager
//! macro --feedback rates.json`): rates as functions of the cache, the
//! storing fraction and the demand memory, the cache closed by Appendix A's
//! encounter balance (`calibration::feedback`), run forward on its own with
//! V(t) (Eq 8) along it.
//!
//! Where a constant K can only relax, this model can overshoot, as the
//! micro swarm does; the monitor says whether V rises along it.

use super::AUTO_TOLERANCE_RULE;
use super::{flagged, lyapunov_json, monitor_with_rates, trajectory_csv, verdict, MacroOptions, MacroRun};
use crate::error::{bad_input, Context, Result};
use crate::records::rates::{FeedbackBlock, Rates};
use calibration::{FeedbackModel, FeedbackState};
use macro_model::lyapunov::Target;
use macro_model::solve::{check_distribution, Trajectory};
use serde_json::json;
use std::path::Path;

/// Most steps a feedback run may take (memory of the trajectory).
pub const MAX_STEPS: usize = 10_000_000;

/// The feedback block's model, checked: finite coefficients, alpha, beta
/// and O >= 0, a memory of at least one step, N > 0; and its start state
/// (all harvesting with an empty cache when the file has none).
fn checked(block: &FeedbackBlock, flag: &str) -> Result<(FeedbackModel, FeedbackState)> {
    let model = &block.model;
    let finite = |name: &str, v: f64| -> Result<()> {
        match v.is_finite() {
            true => Ok(()),
            false => {
                Err(bad_input(format!("{flag}: field \"feedback\".{name} = {v} is not a finite number")))
            }
        }
    };
    for (name, c) in [("k_hs", &model.k_hs), ("k_sh", &model.k_sh)] {
        c.iter().try_for_each(|v| finite(name, *v))?;
    }
    for (name, v) in [("alpha", model.alpha), ("beta", model.beta), ("objects", model.objects)] {
        finite(name, v)?;
        if v < 0.0 {
            return Err(bad_input(format!("{flag}: field \"feedback\".{name} = {v} must be >= 0")));
        }
    }
    if !(model.memory_steps.is_finite() && model.memory_steps >= 1.0) {
        return Err(bad_input(format!(
            "{flag}: field \"feedback\".memory_steps = {} must be a number >= 1",
            model.memory_steps
        )));
    }
    if !(model.robots.is_finite() && model.robots > 0.0) {
        return Err(bad_input(format!("{flag}: field \"feedback\".robots = {} must be > 0", model.robots)));
    }
    let start = block.start_state.unwrap_or(FeedbackState {
        x_h: 1.0,
        x_s: 0.0,
        cache_objects: 0.0,
        cache_memory: 0.0,
    });
    let x = check_distribution("start_state", &[start.x_h, start.x_s], 2).map_err(flagged(flag))?;
    finite("start_state.cache_objects", start.cache_objects)?;
    finite("start_state.cache_memory", start.cache_memory)?;
    Ok((model.clone(), FeedbackState { x_h: x[0], x_s: x[1], ..start }))
}

/// Runs the feedback model of the rates.json at `path` from its start
/// state (or `opts.x0`) for `opts.t_end` steps (or the file's `steps`).
pub fn run(path: &Path, opts: &MacroOptions) -> Result<MacroRun> {
    opts.check()?;
    let flag = format!("--feedback {}", path.display());
    if opts.dt.is_some() {
        return Err(bad_input("--dt: not with --feedback (the model steps once per micro step)"));
    }
    let rates = Rates::read(path).context("--feedback")?;
    if rates.tasks.len() > 2 {
        // MODEL.md section 8: the feedback form is k_hs, k_sh of one cache.
        return Err(bad_input(format!(
            "{flag}: tasks {:?}: the feedback model has two tasks and one cache (k_hs, k_sh as functions \
             of the cache and x_s); a chain of {} tasks has none (use --rates or --rates-timeseries)",
            rates.tasks,
            rates.tasks.len()
        )));
    }
    let block = rates.feedback.as_ref().ok_or_else(|| {
        bad_input(format!(
            "{flag}: no \"feedback\" object (forager calibrate writes one for 2-task runs with cache counts)"
        ))
    })?;
    let (model, start) = checked(block, &flag)?;
    let start = match opts.x0_for(2, "the feedback model has 2 tasks (harvesting, storing)")? {
        Some(x) => FeedbackState { x_h: x[0], x_s: x[1], ..start },
        None => start,
    };
    let file_steps = Some(rates.steps).filter(|s| (1..=MAX_STEPS).contains(s));
    let steps = match (opts.t_end, file_steps) {
        (Some(t), _) if t.is_finite() && t >= 1.0 && t.fract() == 0.0 && t <= MAX_STEPS as f64 => t as usize,
        (Some(t), _) => {
            return Err(bad_input(format!(
                "--t-end {t}: with --feedback a whole number of steps from 1 to {MAX_STEPS}"
            )))
        }
        (None, Some(s)) => s,
        (None, None) => return Err(bad_input(format!("{flag}: has no \"steps\" to run for; give --t-end"))),
    };
    let states = model.trajectory(start, steps);
    let t: Vec<f64> = (0..=steps).map(|s| s as f64).collect();
    let traj = Trajectory::new(t, states.iter().map(|s| vec![s.x_h, s.x_s]).collect())?;
    let (target, target_source) = match opts.target_for(2)? {
        Some(t) => (t, "--target"),
        None => {
            let end = states[steps];
            let target = Target::new(vec![end.x_h, end.x_s]).map_err(|e| {
                bad_input(format!(
                    "{flag}: the model's end state cannot be a Lyapunov target ({e}); give --target"
                ))
            })?;
            (target, "the model's state at --t-end")
        }
    };
    let k: Vec<[f64; 2]> =
        states.iter().map(|s| model.rates(s.cache_objects / model.robots, s.x_s, s.cache_memory)).collect();
    // The step's change of x, as the model takes it.
    let (vs, dvs, report, tolerance) = monitor_with_rates(&traj, &target, opts, |s| {
        let flow = k[s][0] * states[s].x_h - k[s][1] * states[s].x_s;
        vec![-flow, flow]
    })?;
    let cache: Vec<f64> = states.iter().map(|s| s.cache_objects).collect();
    let (k_hs, k_sh): (Vec<f64>, Vec<f64>) = k.iter().map(|r| (r[0], r[1])).unzip();
    let extra: [(&str, &[f64]); 3] = [("cache_objects", &cache), ("k_hs", &k_hs), ("k_sh", &k_sh)];
    let summary = json!({
        "mode": "feedback",
        "source": flag,
        "tasks": 2,
        "model": model,
        "start": start,
        "steps": steps,
        "x0": traj.x[0],
        "target": target.x_bar(),
        "target_source": target_source,
        "lyapunov": lyapunov_json(&report, AUTO_TOLERANCE_RULE, tolerance),
        "end_state": states[steps],
        "mass_error_max": traj.mass_error_max(),
        "min_fraction": traj.min_fraction(),
    });
    let headline = format!(
        "macro: feedback model over {steps} steps, storing fraction {:.4} -> {:.4}, V {:.4e} -> {:.4e} ({})",
        traj.x[0][1],
        traj.x[steps][1],
        report.initial,
        report.final_value,
        verdict(&report)
    );
    Ok(MacroRun { trajectory_csv: trajectory_csv(&traj, &vs, &dvs, &extra), summary, headline })
}
