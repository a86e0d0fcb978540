//! The rate surface of a sweep (`forager calibrate --surface`) and its
//! predictions (`forager predict`), for two tasks and for chains.

use super::{classify, require_moves_on, CalibrateOptions, Source};
use crate::error::{bad_input, Error, Result};
use crate::records::rates::edge_label;
use crate::records::run::RUNS;
use crate::records::surface::SurfaceModel;
use crate::records::sweep::{SweepRow, SweepTable, TABLE};
use agent_sim::Scenario;
use calibration::surface::{
    CACHE_RADIUS_KEY, HARVEST_RADIUS_KEY, RING_RADII_KEY, ROBOTS_KEY, TASK_SPEED_FACTORS_KEY,
};
use calibration::{
    fit_surface, window_rates, Bootstrap, CalibrationError, PointRate, Prediction, SurfaceOptions,
    SweepPoint, TaskGraph,
};
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The set-up values of `scenario` that predictions need beside the swept
/// ones (robots, objects, radii, speeds), by `section.key`: the paper's
/// keys for two tasks, every entry of `ring_radii` and
/// `task_speed_factors` for a chain.
fn set_up_values(scenario: &Scenario) -> Vec<(String, f64)> {
    let (a, s) = (&scenario.arena, &scenario.swarm);
    let counts =
        [(ROBOTS_KEY, s.robots as f64), ("swarm.objects", s.objects as f64), ("swarm.speed", s.speed)];
    let mut out: Vec<(String, f64)> = counts.iter().map(|&(k, v)| (k.to_string(), v)).collect();
    if a.is_chain() {
        let entries = |key: &str, v: Vec<f64>| -> Vec<(String, f64)> {
            v.into_iter().enumerate().map(|(j, v)| (format!("{key}.{j}"), v)).collect()
        };
        out.extend(entries(RING_RADII_KEY, a.ring_radii()));
        out.extend(entries(TASK_SPEED_FACTORS_KEY, scenario.task_speed_factors()));
    } else {
        out.extend([
            (CACHE_RADIUS_KEY.to_string(), a.cache_outer_radius),
            (HARVEST_RADIUS_KEY.to_string(), a.harvest_outer_radius),
            ("swarm.storing_speed_factor".to_string(), s.storing_speed_factor),
        ]);
    }
    out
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

/// The surface's name for a swept or set `key` with `tasks` tasks: the
/// paper key of a two-task list entry ([`two_task_key`]); a chain's keys as
/// they are (`arena.ring_radii.3`), since a chain has no paper key.
fn surface_key(tasks: usize, key: &str) -> String {
    if tasks == 2 {
        two_task_key(key)
    } else {
        key.to_string()
    }
}

/// A point's own simulate folder, if it is there (`DIR/<dir>` or
/// `DIR/points/<dir>`).
fn point_folder(dir: &Path, row: &SweepRow) -> Option<PathBuf> {
    [dir.join(&row.dir), dir.join("points").join(&row.dir)].into_iter().find(|p| p.join(RUNS).is_file())
}

/// A point's steady-state rates on the chain graph of `tasks` (two tasks:
/// the complete graph) from its own transitions. (T + 1/2) / E keeps a
/// point with no transition finite; the weight is the Poisson precision of
/// log k, about T + 1/2.
fn folder_rates(
    folder: &Path,
    tasks: &[String],
    opts: &CalibrateOptions,
) -> Result<(Vec<PointRate>, Scenario)> {
    let sd = Source::read(folder)?;
    if sd.tasks != tasks {
        return Err(bad_input(format!("{}: tasks {:?}, expected {}", sd.name, sd.tasks, tasks.join(","))));
    }
    let graph = TaskGraph::chain(tasks.len());
    require_moves_on(&sd.obs, &graph, &sd.name)?;
    let w = opts.steady_window(&sd, sd.obs.steps())?;
    let est = window_rates(&sd.obs, &graph, w, &Bootstrap { replicates: 0, seed: 0 })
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

/// Fits each rate of the sweep in `dir`, one per edge of the chain graph
/// (two tasks: k_hs, k_sh), as a log-linear function of the swept
/// parameters (`calibration::surface`), with the trends of Fig. 7-8 /
/// Eq 24 (chained per pair of neighbours for a chain) as constraints when
/// `opts.monotone`. The points' rates come from their own folders
/// (steady-state count estimates) when every one is there, else from
/// `sweep.csv`'s rate columns; the micro fractions for the fit report from
/// `sweep.csv`.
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
    if table.rows.is_empty() {
        return Err(bad_input(format!("{at}: no point")));
    }
    let (tasks, m) = (&table.tasks, table.tasks.len());
    let number = |row: &SweepRow, column: &str, text: &str| -> Result<f64> {
        text.trim().parse::<f64>().map_err(|_| {
            bad_input(format!("{at}: point {}: {column} = `{text}` is not a valid number", row.point))
        })
    };
    let graph = TaskGraph::chain(m);
    let labels: Vec<String> = graph.edges().iter().map(|&(i, j)| edge_label(tasks, i, j)).collect();
    let from_folders = table.rows.iter().all(|r| point_folder(dir, r).is_some());
    let mut points = Vec::new();
    let mut first_scenario: Option<Scenario> = None;
    for row in &table.rows {
        let values: Vec<f64> =
            table.keys.iter().zip(&row.values).map(|(k, v)| number(row, k, v)).collect::<Result<_>>()?;
        let rates = if from_folders {
            let folder = point_folder(dir, row).expect("checked above");
            let (rates, scenario) = folder_rates(&folder, tasks, opts)?;
            first_scenario.get_or_insert(scenario);
            rates
        } else {
            let column = |(e, v): (usize, Option<f64>)| -> Result<PointRate> {
                let (from, to) = graph.edges()[e];
                let value = match v {
                    Some(v) => v,
                    None => number(row, &labels[e], "")?,
                };
                Ok(PointRate { from, to, value, weight: 1.0 })
            };
            row.stats.steady_rates().into_iter().enumerate().map(column).collect::<Result<_>>()?
        };
        points.push(SweepPoint { values, rates, fractions: Some(row.stats.fractions()) });
    }
    let keys: Vec<String> = table.keys.iter().map(|k| surface_key(m, k)).collect();
    let fixed: BTreeMap<String, f64> =
        first_scenario.iter().flat_map(set_up_values).filter(|(key, _)| !keys.contains(key)).collect();
    let mut surface_opts = SurfaceOptions::default();
    surface_opts.monotone = opts.monotone;
    let surface =
        fit_surface(tasks, &keys, &points, fixed, &surface_opts).map_err(|e| classify(e, "surface fit"))?;
    let rates_from = if from_folders {
        "point sub-folders (steady-state count estimates)".to_string()
    } else {
        format!("sweep.csv {} columns", labels.join(", "))
    };
    Ok(SurfaceModel { surface, rates_from, source: dir.display().to_string() })
}

/// The surface's prediction at the `section.key` values of `set` (a key
/// not set takes the centre of its swept range). An unknown key or a bad
/// value is bad input.
pub fn predict(model: &SurfaceModel, set: &[(String, f64)]) -> Result<Prediction> {
    let m = model.surface.tasks.len();
    let set: Vec<(String, f64)> = set.iter().map(|(k, v)| (surface_key(m, k), *v)).collect();
    model.surface.predict(&set).map_err(|e| match e {
        CalibrationError::UnknownParameter { .. } | CalibrationError::InvalidOption { .. } => {
            bad_input(format!("--set: {e}"))
        }
        other => Error::from(other).context("predicting from the surface"),
    })
}

/// What `forager predict` prints: the values used, the rates and K, the
/// equilibrium and n_storing, beside Appendix A's n_storing (Eq 24). A
/// chain adds `n`, the robots per task, and `appendix_a.n`, the chained
/// Eq 24's (by task name); its `n_storing` is the innermost task's.
pub fn prediction_json(model: &SurfaceModel, p: &Prediction) -> Value {
    let rates: Vec<Value> =
        p.rates.iter().map(|&(from, to, value)| json!({"from": from, "to": to, "value": value})).collect();
    let mut out = json!({
        "tasks": model.surface.tasks,
        "values": p.values,
        "defaulted": p.defaulted,
        "extrapolated": p.extrapolated,
        "rates": rates,
        "K": p.k,
        "equilibrium": p.equilibrium,
        "n_storing": p.n_storing,
        "appendix_a": {"n_storing": p.appendix_a_n_storing},
    });
    if model.surface.tasks.len() > 2 {
        let tasks = &model.surface.tasks;
        let by_task = |n: &Option<Vec<f64>>| match n {
            Some(n) => tasks.iter().cloned().zip(n.iter().map(|&v| json!(v))).collect::<Map<_, _>>().into(),
            None => Value::Null,
        };
        out["n"] = by_task(&p.n);
        out["appendix_a"]["n"] = by_task(&p.appendix_a_n);
    }
    out
}
