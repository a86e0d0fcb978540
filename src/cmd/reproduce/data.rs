//! One scenario's run in memory, the same whether it was just simulated
//! (`reproduce`) or read back from a `forager simulate` folder (`report`):
//! the per-repeat counts, the task changes and the resolved scenario.
//!
//! Figures and claims are built from this type only, so `report` on the
//! `runs/` folders of a `reproduce` output draws the same bytes.

use crate::error::bad_input;
use crate::error::{Context, Result};
use agent_sim::{CheckedScenario, EventAction, RepeatRecord, Scenario, Task};
use reports::trace::{AppendixARef, RepeatTrace, ScenarioTrace};
use std::path::Path;

/// One row of `transitions.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TransitionRow {
    /// Repeat index.
    pub repeat: u32,
    /// The step at whose end the change holds.
    pub step: u64,
    /// Robot index.
    pub robot: u32,
    /// Task left (0 harvesting, 1 storing).
    pub from: u8,
    /// Task taken.
    pub to: u8,
}

/// A scenario's run: every repeat's counts at steps 0..=steps.
#[derive(Debug, Clone, PartialEq)]
pub struct RunData {
    /// Scenario name (the preset name for `reproduce`).
    pub name: String,
    /// The resolved scenario.
    pub scenario: Scenario,
    /// Its TOML text, as written to `scenario.toml`.
    pub scenario_toml: String,
    /// Steps 0..=steps, as f64 for the figures.
    pub t: Vec<f64>,
    /// Per-repeat counts, in repeat order.
    pub repeats: Vec<RepeatTrace>,
    /// Every task change, in repeat then step order.
    pub transitions: Vec<TransitionRow>,
}

fn repeat_trace(r: &RepeatRecord) -> RepeatTrace {
    let s = &r.record.series;
    RepeatTrace {
        n_harvesting: s.iter().map(|x| f64::from(x.n_harvesting)).collect(),
        n_storing: s.iter().map(|x| f64::from(x.n_storing)).collect(),
        cache_objects: s.iter().map(|x| f64::from(x.cache_objects)).collect(),
        task_changes: s.iter().map(|x| x.task_changes as f64).collect(),
        nest_deliveries: s.iter().map(|x| x.nest_deliveries as f64).collect(),
    }
}

impl RunData {
    /// From freshly simulated records.
    pub fn from_records(params: &CheckedScenario, records: &[RepeatRecord]) -> Self {
        let scenario = params.scenario().clone();
        let t = records
            .first()
            .map(|r| r.record.series.iter().map(|s| s.step as f64).collect())
            .unwrap_or_default();
        let transitions = records
            .iter()
            .flat_map(|r| {
                r.record.transitions.iter().map(move |c| TransitionRow {
                    repeat: r.repeat,
                    step: c.step,
                    robot: c.robot,
                    from: c.from.0,
                    to: c.to.0,
                })
            })
            .collect();
        RunData {
            name: scenario.name.clone(),
            scenario_toml: scenario.to_toml_string(),
            scenario,
            t,
            repeats: records.iter().map(repeat_trace).collect(),
            transitions,
        }
    }

    /// From a `forager simulate` folder (`scenario.toml`, `runs.csv`,
    /// `transitions.csv`, `summary.json` for the name).
    pub fn from_folder(dir: &Path) -> Result<Self> {
        let read = |name: &str| {
            std::fs::read_to_string(dir.join(name)).map_err(|e| {
                bad_input(format!("{}: cannot read {name}: {e} (not a simulate folder?)", dir.display()))
            })
        };
        let scenario_toml = read("scenario.toml")?;
        let scenario = Scenario::from_toml_str(&scenario_toml)
            .map_err(|e| bad_input(format!("{}: {e}", dir.join("scenario.toml").display())))?;
        let summary: serde_json::Value = serde_json::from_str(&read("summary.json")?)
            .map_err(|e| bad_input(format!("{}: {e}", dir.join("summary.json").display())))?;
        let name = summary
            .get("scenario")
            .and_then(|v| v.as_str())
            .map(str::to_string)
            .unwrap_or_else(|| scenario.name.clone());
        let (t, repeats) = read_runs(&dir.join("runs.csv"))?;
        let last = t.len() as u64 - 1;
        if last != scenario.run.steps {
            return Err(bad_input(format!(
                "{}: has steps 0..={last} but scenario.toml has run.steps = {}; the file is truncated or from another run",
                dir.join("runs.csv").display(),
                scenario.run.steps
            )));
        }
        let transitions = read_transitions(&dir.join("transitions.csv"))?;
        let timeseries = dir.join("timeseries.csv");
        if timeseries.exists() {
            check_timeseries(&timeseries, t.len())?;
        }
        Ok(RunData { name, scenario, scenario_toml, t, repeats, transitions })
    }

    /// The last step.
    pub fn steps(&self) -> u64 {
        self.t.last().copied().unwrap_or(0.0) as u64
    }

    /// N at the start.
    pub fn robots(&self) -> f64 {
        self.scenario.swarm.robots as f64
    }

    /// The step of the first kidnapping of storers, if any (Fig. 10).
    pub fn kidnap_step(&self) -> Option<u64> {
        self.scenario
            .events
            .iter()
            .filter(|e| e.action == EventAction::Kidnap && e.task == Task::STORING)
            .map(|e| e.step)
            .min()
    }

    /// The figures' trace, labelled `label`, with the Appendix A lines.
    ///
    /// Eq. (24) is drawn for N at the start; after a kidnapping it is drawn
    /// again, from the event on, for N = the mean number of robots left
    /// (the fraction r_s / (r_s + r_h) does not change; see
    /// MODEL.md §6).
    pub fn trace(&self, label: &str) -> Result<ScenarioTrace> {
        let a = &self.scenario.arena;
        let (r_s, r_h) = (a.cache_outer_radius, a.harvest_outer_radius);
        let objects = self.scenario.swarm.objects as f64;
        let tr = ScenarioTrace::from_repeats(label, self.t.clone(), &self.repeats)
            .with_context(|| format!("scenario {}", self.name))?;
        let whole = AppendixARef::eq24(r_s, r_h, self.robots(), objects);
        let end = self.steps() as f64;
        Ok(match self.kidnap_step() {
            None => tr.with_appendix_a(whole),
            Some(ev) => {
                let left = tr.n_harvesting.mean.last().copied().unwrap_or(0.0)
                    + tr.n_storing.mean.last().copied().unwrap_or(0.0);
                let before = AppendixARef { t_range: Some((0.0, ev as f64)), ..whole };
                let after = AppendixARef {
                    t_range: Some((ev as f64, end)),
                    ..AppendixARef::eq24(r_s, r_h, left, objects)
                };
                tr.with_appendix_a(before).with_appendix_a(after)
            }
        })
    }
}

fn csv_reader(path: &Path) -> Result<csv::Reader<std::fs::File>> {
    csv::Reader::from_path(path).map_err(|e| bad_input(format!("{}: {e}", path.display())))
}

fn column_indices(path: &Path, rdr: &mut csv::Reader<std::fs::File>, wanted: &[&str]) -> Result<Vec<usize>> {
    let headers = rdr.headers().map_err(|e| bad_input(format!("{}: {e}", path.display())))?.clone();
    wanted
        .iter()
        .map(|w| {
            headers
                .iter()
                .position(|h| h.trim() == *w)
                .ok_or_else(|| bad_input(format!("{}: no column `{w}`", path.display())))
        })
        .collect()
}

/// The line of `rec` in its file (the header is line 1).
fn line_of(rec: &csv::StringRecord, row: usize) -> u64 {
    rec.position().map_or(row as u64 + 2, |p| p.line())
}

/// The cells `idx` of `rec` as counts: whole numbers >= 0 (every column of
/// runs.csv and transitions.csv is one; NaN, inf and fractions are refused).
fn counts(
    path: &Path,
    row: usize,
    rec: &csv::StringRecord,
    idx: &[usize],
    names: &[&str],
) -> Result<Vec<f64>> {
    idx.iter()
        .zip(names)
        .map(|(&i, name)| {
            let cell = rec.get(i).unwrap_or("").trim();
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 && v.fract() == 0.0 => Ok(v),
                _ => Err(bad_input(format!(
                    "{} line {}: `{name}` = `{cell}` is not a count; expected a whole number >= 0",
                    path.display(),
                    line_of(rec, row)
                ))),
            }
        })
        .collect()
}

/// Checks that `timeseries.csv` is whole: every row has the header's fields,
/// every cell is a finite number and the steps are 0..=steps, one row each
/// (`samples` = steps + 1, from runs.csv). A truncated file is refused
/// rather than drawn beside runs.csv.
fn check_timeseries(path: &Path, samples: usize) -> Result<()> {
    let mut rdr = csv_reader(path)?;
    let idx = column_indices(path, &mut rdr, &["step"])?;
    let fields = rdr.headers().map_err(|e| bad_input(format!("{}: {e}", path.display())))?.len();
    let mut rows = 0usize;
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        let line = line_of(&rec, row);
        if rec.len() != fields {
            return Err(bad_input(format!(
                "{} line {line}: has {} fields, the header {fields}; the file is truncated or ragged",
                path.display(),
                rec.len()
            )));
        }
        if let Some(cell) = rec.iter().find(|c| !c.trim().parse::<f64>().is_ok_and(f64::is_finite)) {
            return Err(bad_input(format!(
                "{} line {line}: `{cell}` is not a finite number",
                path.display()
            )));
        }
        let step = counts(path, row, &rec, &idx, &["step"])?[0];
        if step != rows as f64 {
            return Err(bad_input(format!(
                "{} line {line}: step {step}, expected {rows}; the steps must run 0, 1, 2, ... without gaps",
                path.display()
            )));
        }
        rows += 1;
    }
    if rows != samples {
        return Err(bad_input(format!(
            "{}: has steps 0..={} but runs.csv has steps 0..={}; the file is truncated",
            path.display(),
            rows as i64 - 1,
            samples as i64 - 1
        )));
    }
    Ok(())
}

/// `runs.csv` into steps and per-repeat traces (repeats in ascending order).
fn read_runs(path: &Path) -> Result<(Vec<f64>, Vec<RepeatTrace>)> {
    const COLS: [&str; 7] =
        ["repeat", "step", "n_harvesting", "n_storing", "cache_objects", "task_changes", "nest_deliveries"];
    let mut rdr = csv_reader(path)?;
    let idx = column_indices(path, &mut rdr, &COLS)?;
    let mut by_repeat: std::collections::BTreeMap<u64, Vec<[f64; 6]>> = Default::default();
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        let v = counts(path, row, &rec, &idx, &COLS)?;
        by_repeat.entry(v[0] as u64).or_default().push([v[1], v[2], v[3], v[4], v[5], v[6]]);
    }
    let mut t: Option<Vec<f64>> = None;
    let mut repeats = Vec::new();
    for (r, mut rows) in by_repeat {
        rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let steps: Vec<f64> = rows.iter().map(|x| x[0]).collect();
        match &t {
            None => t = Some(steps),
            Some(t0) if *t0 != steps => {
                return Err(bad_input(format!(
                    "{}: repeat {r} has other steps than the first repeat",
                    path.display()
                )))
            }
            Some(_) => {}
        }
        let col = |c: usize| rows.iter().map(|x| x[c]).collect::<Vec<f64>>();
        repeats.push(RepeatTrace {
            n_harvesting: col(1),
            n_storing: col(2),
            cache_objects: col(3),
            task_changes: col(4),
            nest_deliveries: col(5),
        });
    }
    let t = t.ok_or_else(|| bad_input(format!("{}: no rows", path.display())))?;
    if let Some(i) = (0..t.len()).find(|&i| t[i] != i as f64) {
        return Err(bad_input(format!(
            "{}: step {} where {i} was expected; each repeat must have the steps 0, 1, 2, ... without gaps",
            path.display(),
            t[i]
        )));
    }
    Ok((t, repeats))
}

fn read_transitions(path: &Path) -> Result<Vec<TransitionRow>> {
    let mut rdr = csv_reader(path)?;
    const COLS: [&str; 5] = ["repeat", "step", "robot", "from", "to"];
    let idx = column_indices(path, &mut rdr, &COLS)?;
    let mut out = Vec::new();
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        let v = counts(path, row, &rec, &idx, &COLS)?;
        out.push(TransitionRow {
            repeat: v[0] as u32,
            step: v[1] as u64,
            robot: v[2] as u32,
            from: v[3] as u8,
            to: v[4] as u8,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(steps: u64, repeats: u32) -> CheckedScenario {
        let mut sc = agent_sim::presets::get("kidnap-1000").unwrap().scenario;
        sc.run.steps = steps;
        sc.run.repeats = repeats;
        sc.events[0].step = steps / 2;
        sc.check().unwrap()
    }

    #[test]
    fn a_folder_reads_back_to_the_same_run() {
        let p = params(80, 2);
        let records = agent_sim::run_all(&p, false).unwrap();
        let dir = std::env::temp_dir().join(format!("forager-repro-data-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        crate::simout::write_all(&dir, &p, &records, 0.0).unwrap();
        let fresh = RunData::from_records(&p, &records);
        let read = RunData::from_folder(&dir).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(read, fresh);
        assert_eq!(fresh.t.len(), 81);
        assert_eq!(fresh.kidnap_step(), Some(40));
    }

    #[test]
    fn kidnap_gets_appendix_a_before_and_after_the_event() {
        let p = params(60, 1);
        let run = RunData::from_records(&p, &agent_sim::run_all(&p, false).unwrap());
        let tr = run.trace("k").unwrap();
        assert_eq!(tr.appendix_a.len(), 2);
        assert_eq!(tr.appendix_a[0].t_range, Some((0.0, 30.0)));
        assert!((tr.appendix_a[0].n_storing - 18.75).abs() < 1e-12);
        // Same fraction 3/8 after the event, of the robots left.
        let after = &tr.appendix_a[1];
        assert!((after.n_storing / after.robots - 0.375).abs() < 1e-12);
        assert!(after.robots <= 50.0);
    }
}
