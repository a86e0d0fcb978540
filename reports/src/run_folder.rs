//! Reading a `forager simulate` output folder into a [`ScenarioTrace`].
//!
//! Uses only the folder contract (file names and CSV/JSON/TOML keys), never
//! the simulator's types: `runs.csv` (per repeat, so fractions are exact
//! even when the swarm shrinks), or `timeseries.csv` when `runs.csv` is
//! absent; `summary.json` for the scenario name and the Appendix A n_s;
//! `scenario.toml` for N and the object count.

use crate::error::{ReportError, Result};
use crate::trace::{AppendixARef, MeanSd, RepeatTrace, ScenarioTrace};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A run folder, read.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFolder {
    /// Scenario name (`summary.json` `scenario`, else the folder name).
    pub name: String,
    /// The resolved `scenario.toml` text, for the page.
    pub scenario_toml: String,
    /// `summary.json` as read.
    pub summary: serde_json::Value,
    /// The time series, labelled with `name`, with the Appendix A line when
    /// `summary.json` has `appendix_a.n_storing`.
    pub trace: ScenarioTrace,
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| ReportError::Io { path: path.to_path_buf(), source })
}

fn parse_err(path: &Path, message: impl Into<String>) -> ReportError {
    ReportError::Parse { path: path.to_path_buf(), message: message.into() }
}

/// Reads the CSV at `path` into columns by header name.
fn read_columns(path: &Path, wanted: &[&str]) -> Result<Vec<Vec<f64>>> {
    let mut rdr = csv::Reader::from_path(path).map_err(|e| parse_err(path, e.to_string()))?;
    let headers = rdr.headers().map_err(|e| parse_err(path, e.to_string()))?.clone();
    let idx: Vec<usize> = wanted
        .iter()
        .map(|w| {
            headers
                .iter()
                .position(|h| h.trim() == *w)
                .ok_or_else(|| parse_err(path, format!("no column `{w}`")))
        })
        .collect::<Result<_>>()?;
    let mut cols = vec![Vec::new(); wanted.len()];
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| parse_err(path, e.to_string()))?;
        for (c, &i) in idx.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            let v: f64 = cell.trim().parse().map_err(|_| {
                parse_err(path, format!("row {}: `{}` = `{cell}` is not a number", row + 2, wanted[c]))
            })?;
            cols[c].push(v);
        }
    }
    Ok(cols)
}

const RUN_COLUMNS: [&str; 7] =
    ["repeat", "step", "n_harvesting", "n_storing", "cache_objects", "task_changes", "nest_deliveries"];

fn trace_from_runs(path: &Path, label: &str) -> Result<ScenarioTrace> {
    let cols = read_columns(path, &RUN_COLUMNS)?;
    let mut by_repeat: BTreeMap<i64, Vec<usize>> = BTreeMap::new();
    for (row, &r) in cols[0].iter().enumerate() {
        by_repeat.entry(r as i64).or_default().push(row);
    }
    let mut t: Option<Vec<f64>> = None;
    let mut repeats = Vec::new();
    for (r, mut rows) in by_repeat {
        rows.sort_by(|&a, &b| cols[1][a].total_cmp(&cols[1][b]));
        let steps: Vec<f64> = rows.iter().map(|&i| cols[1][i]).collect();
        match &t {
            None => t = Some(steps),
            Some(t0) if *t0 != steps => {
                return Err(parse_err(path, format!("repeat {r} has other steps than the first repeat")));
            }
            Some(_) => {}
        }
        let col = |c: usize| rows.iter().map(|&i| cols[c][i]).collect::<Vec<f64>>();
        repeats.push(RepeatTrace {
            n_harvesting: col(2),
            n_storing: col(3),
            cache_objects: col(4),
            task_changes: col(5),
            nest_deliveries: col(6),
        });
    }
    let t = t.ok_or_else(|| parse_err(path, "no rows"))?;
    ScenarioTrace::from_repeats(label, t, &repeats)
}

const TS_COLUMNS: [&str; 9] = [
    "step",
    "n_harvesting_mean",
    "n_harvesting_sd",
    "n_storing_mean",
    "n_storing_sd",
    "cache_objects_mean",
    "cache_objects_sd",
    "task_changes_mean",
    "nest_deliveries_mean",
];

/// From means only: x_s = mean n_s / (mean n_h + mean n_s), sd scaled by
/// the same total. Exact when every repeat has the same swarm size at each
/// step (all runs but a kidnapping).
fn trace_from_timeseries(path: &Path, label: &str) -> Result<ScenarioTrace> {
    let c = read_columns(path, &TS_COLUMNS)?;
    if c[0].is_empty() {
        return Err(parse_err(path, "no rows"));
    }
    let total: Vec<f64> = c[1].iter().zip(&c[3]).map(|(h, s)| h + s).collect();
    let ratio = |v: &[f64]| -> Vec<f64> {
        v.iter().zip(&total).map(|(x, n)| if *n > 0.0 { x / n } else { 0.0 }).collect()
    };
    let ms = |m: usize, s: Option<usize>| MeanSd { mean: c[m].clone(), sd: s.map(|s| c[s].clone()) };
    Ok(ScenarioTrace {
        label: label.into(),
        t: c[0].clone(),
        n_harvesting: ms(1, Some(2)),
        n_storing: ms(3, Some(4)),
        cache_objects: ms(5, Some(6)),
        fraction_harvesting: MeanSd { mean: ratio(&c[1]), sd: Some(ratio(&c[2])) },
        fraction_storing: MeanSd { mean: ratio(&c[3]), sd: Some(ratio(&c[4])) },
        task_changes: ms(7, None),
        nest_deliveries: ms(8, None),
        appendix_a: Vec::new(),
    })
}

fn toml_number(doc: &toml::Table, section: &str, key: &str) -> Option<f64> {
    let v = doc.get(section)?.get(key)?;
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Reads the run folder `dir`. `label` overrides the legend text (default:
/// the scenario name).
pub fn read_run_folder(dir: &Path, label: Option<&str>) -> Result<RunFolder> {
    let summary_path = dir.join("summary.json");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&summary_path)?).map_err(|e| parse_err(&summary_path, e.to_string()))?;
    let scenario_path = dir.join("scenario.toml");
    let scenario_toml = read(&scenario_path)?;
    let doc: toml::Table =
        scenario_toml.parse().map_err(|e: toml::de::Error| parse_err(&scenario_path, e.to_string()))?;
    let folder_name = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let name = summary.get("scenario").and_then(|s| s.as_str()).map(str::to_owned).unwrap_or(folder_name);
    let label = label.unwrap_or(&name);
    let runs: PathBuf = dir.join("runs.csv");
    let mut trace = if runs.is_file() {
        trace_from_runs(&runs, label)?
    } else {
        trace_from_timeseries(&dir.join("timeseries.csv"), label)?
    };
    let n_s = summary.get("appendix_a").and_then(|a| a.get("n_storing")).and_then(|v| v.as_f64());
    let robots = toml_number(&doc, "swarm", "robots");
    let objects = toml_number(&doc, "swarm", "objects");
    if let (Some(n_storing), Some(robots)) = (n_s, robots) {
        trace.appendix_a.push(AppendixARef {
            n_storing,
            robots,
            cache_objects: (Some(robots) == objects).then_some(n_storing),
            t_range: None,
        });
    }
    Ok(RunFolder { name, scenario_toml, summary, trace })
}
