//! `forager macro --feedback rates.json`: the closed-loop feedback model
//! that `forager calibrate` fits (rates as functions of the cache, the
//! storing fraction and the demand memory; the cache closed by Appendix A's
//! encounter balance, `calibration::feedback`), run forward on its own,
//! with V(t) (Eq 8) along it.
//!
//! Where a constant K can only relax, this model can overshoot, as the
//! micro swarm does; the monitor says whether V rises along it.

use super::macro_cmd::{flagged, lyapunov_json, parse_list, parse_target, trajectory_csv, verdict, Args};
use crate::error::bad_input;
use crate::error::Result;
use crate::output::Staged;
use calibration::{FeedbackModel, FeedbackState};
use macro_model::lyapunov::{LyapunovMonitor, MonitorOptions, Target};
use macro_model::solve::{check_distribution, Trajectory};
use serde_json::{json, Value};
use std::path::Path;

/// Most steps a feedback run may take (memory of the trajectory).
const MAX_STEPS: usize = 10_000_000;

/// Runs `forager macro --feedback`.
pub(super) fn exec(args: &Args, path: &Path, tolerance: Option<f64>) -> Result<()> {
    let flag = format!("--feedback {}", path.display());
    if args.dt.is_some() {
        return Err(bad_input("--dt: not with --feedback (the model steps once per micro step)"));
    }
    let (model, start, file_steps) = read_model(path, &flag)?;
    let start = match &args.x0 {
        Some(text) => {
            let x = parse_list("--x0", text)?;
            if x.len() != 2 {
                return Err(bad_input(format!(
                    "--x0: has {} entries but the feedback model has 2 tasks (harvesting, storing)",
                    x.len()
                )));
            }
            let x = check_distribution("x0", &x, 2).map_err(flagged("--x0"))?;
            FeedbackState { x_h: x[0], x_s: x[1], ..start }
        }
        None => start,
    };
    let steps = match (args.t_end, file_steps) {
        (Some(t), _) if t.is_finite() && t >= 1.0 && t.fract() == 0.0 && t <= MAX_STEPS as f64 => t as usize,
        (Some(t), _) => {
            return Err(bad_input(format!(
                "--t-end {t}: with --feedback a whole number of steps from 1 to {MAX_STEPS}"
            )))
        }
        (None, Some(s)) => s,
        (None, None) => {
            return Err(bad_input(format!("{flag}: has no \"steps\" to run for; give --t-end")));
        }
    };
    let states = model.trajectory(start, steps);
    let t: Vec<f64> = (0..=steps).map(|s| s as f64).collect();
    let xs: Vec<Vec<f64>> = states.iter().map(|s| vec![s.x_h, s.x_s]).collect();
    let traj = Trajectory::new(t, xs)?;
    let (target, target_source) = match &args.target {
        Some(text) => (parse_target(text, 2)?, "--target"),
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
    let v0 = macro_model::lyapunov::v(&traj.x[0], &target);
    let tolerance = tolerance.unwrap_or(1e-12 * v0.max(1.0));
    let mut monitor = LyapunovMonitor::new(target.clone(), MonitorOptions::new(tolerance, args.epsilon)?);
    let (mut vs, mut dvs, mut k_hs, mut k_sh) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (s, state) in states.iter().enumerate() {
        let [hs, sh] = model.rates(state.cache_objects / model.robots, state.x_s, state.cache_memory);
        // The step's change of x, as the model takes it.
        let flow = hs * state.x_h - sh * state.x_s;
        let (v, dv) = monitor.observe_with_rate(s as f64, &traj.x[s], &[-flow, flow])?;
        vs.push(v);
        dvs.push(dv);
        k_hs.push(hs);
        k_sh.push(sh);
    }
    let report = monitor.report();
    let cache: Vec<f64> = states.iter().map(|s| s.cache_objects).collect();
    let extra: [(&str, &[f64]); 3] = [("cache_objects", &cache), ("k_hs", &k_hs), ("k_sh", &k_sh)];

    let staged = Staged::new(&args.out)?;
    std::fs::write(staged.file("trajectory.csv"), trajectory_csv(&traj, &vs, &dvs, &extra))?;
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
        "lyapunov": lyapunov_json(&report, "1e-12 x max(1, V(0))", tolerance),
        "end_state": states[steps],
        "mass_error_max": traj.mass_error_max(),
        "min_fraction": traj.min_fraction(),
    });
    std::fs::write(staged.file("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
    let out = staged.commit()?;
    eprintln!(
        "macro: feedback model over {steps} steps, storing fraction {:.4} -> {:.4}, V {:.4e} -> {:.4e} ({}) -> {}",
        traj.x[0][1],
        traj.x[steps][1],
        report.initial,
        report.final_value,
        verdict(&report),
        out.display()
    );
    Ok(())
}

/// The feedback block of a calibrate rates.json, its start state (the micro
/// start when the file does not say) and the file's step count.
fn read_model(path: &Path, flag: &str) -> Result<(FeedbackModel, FeedbackState, Option<usize>)> {
    let text = std::fs::read_to_string(path).map_err(|e| bad_input(format!("{flag}: cannot read: {e}")))?;
    let doc: Value = serde_json::from_str(&text).map_err(|e| bad_input(format!("{flag}: not JSON: {e}")))?;
    let block = match doc.get("feedback") {
        Some(Value::Object(_)) => &doc["feedback"],
        _ => {
            return Err(bad_input(format!(
            "{flag}: no \"feedback\" object (forager calibrate writes one for 2-task runs with cache counts)"
        )))
        }
    };
    let model: FeedbackModel = serde_json::from_value(block.clone())
        .map_err(|e| bad_input(format!("{flag}: field \"feedback\": {e}")))?;
    let finite = |name: &str, v: f64| -> Result<()> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(bad_input(format!("{flag}: field \"feedback\".{name} = {v} is not a finite number")))
        }
    };
    for (name, c) in [("k_hs", &model.k_hs), ("k_sh", &model.k_sh)] {
        for v in c {
            finite(name, *v)?;
        }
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
    let start = match block.get("start_state") {
        Some(v) => serde_json::from_value::<FeedbackState>(v.clone())
            .map_err(|e| bad_input(format!("{flag}: field \"feedback\".start_state: {e}")))?,
        None => FeedbackState { x_h: 1.0, x_s: 0.0, cache_objects: 0.0, cache_memory: 0.0 },
    };
    let x = check_distribution("start_state", &[start.x_h, start.x_s], 2).map_err(flagged(flag))?;
    finite("start_state.cache_objects", start.cache_objects)?;
    finite("start_state.cache_memory", start.cache_memory)?;
    let start = FeedbackState { x_h: x[0], x_s: x[1], ..start };
    let steps =
        doc.get("steps").and_then(Value::as_u64).map(|s| s as usize).filter(|s| (1..=MAX_STEPS).contains(s));
    Ok((model, start, steps))
}
