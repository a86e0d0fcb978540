//! The rate surface of a sweep (`forager calibrate --surface`) and its
//! predictions (`forager predict`).

use super::{classify, CalibrateOptions, Source};
use crate::error::{bad_input, Error, Result};
use crate::records::run::RUNS;
use crate::records::surface::SurfaceModel;
use crate::records::sweep::{PointStats, SweepRow, SweepTable, TABLE};
use agent_sim::Scenario;
use calibration::surface::{CACHE_RADIUS_KEY, HARVEST_RADIUS_KEY, ROBOTS_KEY};
use calibration::{
    fit_surface, window_rates, Bootstrap, CalibrationError, PointRate, Prediction, SurfaceOptions,
    SweepPoint, TaskGraph,
};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The set-up values of `scenario` that predictions need beside the swept
/// ones (robots, objects, radii, speeds), by `section.key`.
fn set_up_values(scenario: &Scenario) -> [(&'static str, f64); 6] {
    let (a, s) = (&scenario.arena, &scenario.swarm);
    [
        (ROBOTS_KEY, s.robots as f64),
        ("swarm.objects", s.objects as f64),
        (CACHE_RADIUS_KEY, a.cache_outer_radius),
        (HARVEST_RADIUS_KEY, a.harvest_outer_radius),
        ("swarm.speed", s.speed),
        ("swarm.storing_speed_factor", s.storing_speed_factor),
    ]
}

/// The paper's key that an entry of a two-task list names (`arena.ring_radii.1`
/// is `arena.cache_outer_radius`), so that a surface swept either way has
/// the same parameter, trend (Fig. 7-8, Eq 24) and Appendix A; any other key
/// as it is.
fn two_task_key(key: &str) -> String {
    match key {
        "arena.ring_radii.0" => "arena.nest_radius",
        "arena.ring_radii.1" => CACHE_RADIUS_KEY,
        "arena.ring_radii.2" => HARVEST_RADIUS_KEY,
        "swarm.task_speed_factors.1" => "swarm.storing_speed_factor",
        other => other,
    }
    .to_string()
}

/// A point's own simulate folder, if it is there (`DIR/<dir>` or
/// `DIR/points/<dir>`).
fn point_folder(dir: &Path, row: &SweepRow) -> Option<PathBuf> {
    [dir.join(&row.dir), dir.join("points").join(&row.dir)].into_iter().find(|p| p.join(RUNS).is_file())
}

/// A point's steady-state rates from its own transitions. (T + 1/2) / E
/// keeps a point with no transition finite; the weight is the Poisson
/// precision of log k, about T + 1/2.
fn folder_rates(folder: &Path, opts: &CalibrateOptions) -> Result<(Vec<PointRate>, Scenario)> {
    let sd = Source::read(folder)?;
    if sd.tasks != ["harvesting", "storing"] {
        return Err(bad_input(format!("{}: tasks {:?}, expected harvesting,storing", sd.name, sd.tasks)));
    }
    let w = opts.steady_window(&sd, sd.obs.steps())?;
    let est = window_rates(&sd.obs, &TaskGraph::complete(2), w, &Bootstrap { replicates: 0, seed: 0 })
        .map_err(|e| classify(e, &sd.name))?;
    let rates = est
        .iter()
        .map(|e| PointRate {
            from: e.from,
            to: e.to,
            value: (e.transitions as f64 + 0.5) / (e.robot_steps.max(1) as f64),
            weight: e.transitions as f64 + 0.5,
        })
        .collect();
    Ok((rates, sd.scenario))
}

/// Fits each rate of the sweep in `dir` as a log-linear function of the
/// swept parameters (`calibration::surface`), with the trends of Fig. 7-8 /
/// Eq 24 as constraints when `opts.monotone`. The points' rates come from
/// their own folders (steady-state count estimates) when every one is
/// there, else from `sweep.csv`'s `k_hs`, `k_sh`.
pub fn calibrate_surface(dir: &Path, opts: &CalibrateOptions) -> Result<SurfaceModel> {
    opts.check()?;
    let csv_path = dir.join(TABLE);
    if !dir.is_dir() || !csv_path.is_file() {
        return Err(bad_input(format!(
            "--from {}: not `forager sweep` output (no sweep.csv)",
            dir.display()
        )));
    }
    let at = csv_path.display();
    let table = SweepTable::read(&csv_path)?;
    if table.tasks.len() != 2 {
        return Err(bad_input(format!(
            "{at}: a sweep of a chain of {} tasks; the rate surface is written for two tasks (k_hs, k_sh, \
             Eq 24's n_storing), fit each point with forager calibrate --from instead",
            table.tasks.len()
        )));
    }
    if table.rows.is_empty() {
        return Err(bad_input(format!("{at}: no point")));
    }
    let number = |row: &SweepRow, column: &str, text: &str| -> Result<f64> {
        text.trim().parse::<f64>().map_err(|_| {
            bad_input(format!("{at}: point {}: {column} = `{text}` is not a valid number", row.point))
        })
    };
    let from_folders = table.rows.iter().all(|r| point_folder(dir, r).is_some());
    let mut points = Vec::new();
    let mut first_scenario: Option<Scenario> = None;
    for row in &table.rows {
        let PointStats::TwoTask(two) = &row.stats else { unreachable!("a two-task table has two-task rows") };
        let values: Vec<f64> =
            table.keys.iter().zip(&row.values).map(|(k, v)| number(row, k, v)).collect::<Result<_>>()?;
        let rates = if from_folders {
            let (rates, scenario) = folder_rates(&point_folder(dir, row).expect("checked above"), opts)?;
            first_scenario.get_or_insert(scenario);
            rates
        } else {
            let rate = |column: &str, v: Option<f64>| match v {
                Some(v) => Ok(v),
                None => number(row, column, ""),
            };
            vec![
                PointRate { from: 0, to: 1, value: rate("k_hs", two.k_hs)?, weight: 1.0 },
                PointRate { from: 1, to: 0, value: rate("k_sh", two.k_sh)?, weight: 1.0 },
            ]
        };
        points.push(SweepPoint { values, rates, storing_fraction: Some(two.storing_fraction_mean) });
    }
    let fixed: BTreeMap<String, f64> = first_scenario
        .iter()
        .flat_map(set_up_values)
        .filter(|(key, _)| !table.keys.iter().any(|k| two_task_key(k) == *key))
        .map(|(key, v)| (key.to_string(), v))
        .collect();
    let keys: Vec<String> = table.keys.iter().map(|k| two_task_key(k)).collect();
    let tasks = vec!["harvesting".to_string(), "storing".to_string()];
    let mut surface_opts = SurfaceOptions::default();
    surface_opts.monotone = opts.monotone;
    let surface =
        fit_surface(&tasks, &keys, &points, fixed, &surface_opts).map_err(|e| classify(e, "surface fit"))?;
    let rates_from = if from_folders {
        "point sub-folders (steady-state count estimates)"
    } else {
        "sweep.csv k_hs, k_sh columns"
    };
    Ok(SurfaceModel { surface, rates_from: rates_from.into(), source: dir.display().to_string() })
}

/// The surface's prediction at the `section.key` values of `set` (a key
/// not set takes the centre of its swept range). An unknown key or a bad
/// value is bad input.
pub fn predict(model: &SurfaceModel, set: &[(String, f64)]) -> Result<Prediction> {
    let set: Vec<(String, f64)> = set.iter().map(|(k, v)| (two_task_key(k), *v)).collect();
    model.surface.predict(&set).map_err(|e| match e {
        CalibrationError::UnknownParameter { .. } | CalibrationError::InvalidOption { .. } => {
            bad_input(format!("--set: {e}"))
        }
        other => Error::from(other).context("predicting from the surface"),
    })
}

/// What `forager predict` prints: the values used, the rates and K, the
/// equilibrium and n_storing, beside Appendix A's n_storing (Eq 24).
pub fn prediction_json(model: &SurfaceModel, p: &Prediction) -> Value {
    let rates: Vec<Value> =
        p.rates.iter().map(|&(from, to, value)| json!({"from": from, "to": to, "value": value})).collect();
    json!({
        "tasks": model.surface.tasks,
        "values": p.values,
        "defaulted": p.defaulted,
        "extrapolated": p.extrapolated,
        "rates": rates,
        "K": p.k,
        "equilibrium": p.equilibrium,
        "n_storing": p.n_storing,
        "appendix_a": {"n_storing": p.appendix_a_n_storing},
    })
}
