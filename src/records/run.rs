//! The `forager simulate` folder, file by file: one typed model each, one
//! writer and one reader.
//!
//! | file | model | writer | reader |
//! |---|---|---|---|
//! | `scenario.toml` | [`agent_sim::Scenario`] | [`Scenario::to_toml_string`](agent_sim::Scenario::to_toml_string) | [`read_scenario`] |
//! | `runs.csv` | [`RunTables`] (counts) | [`RunTables::runs_csv`] | [`RunTables::read`] |
//! | `transitions.csv` | [`RunTables`] (changes) | [`RunTables::transitions_csv`] | [`RunTables::read`] |
//! | `timeseries.csv` | [`Timeseries`] | [`Timeseries::to_csv`] | [`Timeseries::read`] |
//! | `summary.json` | [`Summary`] | [`Summary::to_json`] | [`Summary::read`] |
//!
//! Columns are named by task (`n_<task>`) and cache (`cache_objects` for the
//! two-task arena, `cache_<k>_objects` for chains), so the same code reads
//! and writes M tasks; the two-task files keep their bytes.
//! [`RunFolder`] reads the whole folder; a command that needs only some of
//! the files calls those readers alone.

use super::{push_count_row, push_f64, push_int};
use crate::error::{bad_input, Context, Result};
use agent_sim::{CheckedScenario, RepeatRecord, Scenario};
use macro_model::stats::{across, settling, steady_window, MeanSd, Stat, SETTLING_RULE};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `scenario.toml`: the fully resolved scenario.
pub const SCENARIO: &str = "scenario.toml";
/// `runs.csv`: the counts of every repeat at every step.
pub const RUNS: &str = "runs.csv";
/// `transitions.csv`: every task change.
pub const TRANSITIONS: &str = "transitions.csv";
/// `timeseries.csv`: mean and sd across repeats per step.
pub const TIMESERIES: &str = "timeseries.csv";
/// `summary.json`: the steady state, totals and Appendix A.
pub const SUMMARY: &str = "summary.json";
/// Every file of a simulate folder, in the order they are written.
pub const FILES: [&str; 5] = [SCENARIO, TIMESERIES, RUNS, TRANSITIONS, SUMMARY];

/// The names of the cache columns for `tasks` tasks: `cache_objects` for
/// the two-task arena, else `cache_<k>_objects`, k = 1..tasks-1 from the
/// outside in.
pub fn cache_names(tasks: usize) -> Vec<String> {
    match tasks {
        2 => vec!["cache_objects".to_string()],
        m => (1..m).map(|k| format!("cache_{k}_objects")).collect(),
    }
}

/// The counts of one repeat at one step (a row of `runs.csv`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Counts {
    /// The step (0 = the initial state).
    pub step: u64,
    /// Robots per task, in task order.
    pub n: Vec<u32>,
    /// Items lying in each cache ring, outside in.
    pub caches: Vec<u32>,
    /// Cumulative task changes.
    pub task_changes: u64,
    /// Cumulative nest deliveries.
    pub nest_deliveries: u64,
    /// Cumulative wandering steps and avoidance turns (the last two columns
    /// of `runs.csv`; `None` in a `runs.csv` written before they existed).
    pub activity: Option<Activity>,
}

/// The per-robot activity of a swarm up to a step, summed over robots
/// (MODEL.md, "Activity"): the columns `wandering_steps,avoidance_turns`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Activity {
    /// Cumulative robot-steps of wandering (active, unladen, in the task's
    /// pick-up ring, no item in sight).
    pub wandering_steps: u64,
    /// Cumulative robot-steps in which the IR scan turned the robot away
    /// from a robot or the wall.
    pub avoidance_turns: u64,
}

/// The two activity columns of `runs.csv`, after the existing ones.
pub const ACTIVITY_COLUMNS: [&str; 2] = ["wandering_steps", "avoidance_turns"];

/// One task change (a row of `transitions.csv` without its repeat): robot
/// `robot` left task `from` for task `to` during the update from `step - 1`
/// to `step`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Change {
    /// The step at whose end the change holds.
    pub step: u64,
    /// The robot's index.
    pub robot: u32,
    /// Task left (index, outer to inner).
    pub from: usize,
    /// Task taken.
    pub to: usize,
}

/// What one repeat showed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RepeatRun {
    /// The repeat index.
    pub repeat: u32,
    /// The counts at steps 0..=steps, in step order.
    pub counts: Vec<Counts>,
    /// Every task change, in step then robot order.
    pub changes: Vec<Change>,
}

/// `runs.csv` and `transitions.csv`: every repeat's counts and changes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunTables {
    /// Task names, outer to inner (`n_<task>` columns).
    pub tasks: Vec<String>,
    /// The repeats, in repeat order.
    pub repeats: Vec<RepeatRun>,
}

impl RunTables {
    /// From freshly simulated repeats: as many tasks as the recorder
    /// counted (every step of every repeat of one scenario has the same),
    /// two if there is nothing recorded. Task indices are stages, outer to
    /// inner.
    pub fn from_records(records: &[RepeatRecord]) -> Self {
        let m = records.iter().find_map(|r| r.record.series.first()).map_or(2, |s| s.tasks());
        let repeats = records
            .iter()
            .map(|r| RepeatRun {
                repeat: r.repeat,
                counts: r
                    .record
                    .series
                    .iter()
                    .map(|s| Counts {
                        step: s.step,
                        n: s.n().to_vec(),
                        caches: s.caches().to_vec(),
                        task_changes: s.task_changes,
                        nest_deliveries: s.nest_deliveries,
                        activity: Some(Activity {
                            wandering_steps: s.wandering_steps,
                            avoidance_turns: s.avoidance_turns,
                        }),
                    })
                    .collect(),
                changes: r
                    .record
                    .transitions
                    .iter()
                    .map(|c| Change {
                        step: c.step,
                        robot: c.robot,
                        from: c.from.stage(m),
                        to: c.to.stage(m),
                    })
                    .collect(),
            })
            .collect();
        RunTables { tasks: agent_sim::task::task_names(m), repeats }
    }

    /// The number of cache rings (tasks - 1).
    pub fn caches(&self) -> usize {
        self.tasks.len().saturating_sub(1)
    }

    /// The last step (every repeat holds steps 0..=steps).
    pub fn steps(&self) -> u64 {
        self.repeats.first().and_then(|r| r.counts.last()).map_or(0, |c| c.step)
    }

    /// True when the counts carry the activity columns (every row does, or
    /// none: the first row tells).
    pub fn has_activity(&self) -> bool {
        self.repeats.first().and_then(|r| r.counts.first()).is_some_and(|c| c.activity.is_some())
    }

    /// The header of `runs.csv`.
    pub fn runs_header(&self) -> String {
        Self::header_of(&self.tasks, self.has_activity())
    }

    fn header_of(tasks: &[String], activity: bool) -> String {
        let mut head = vec!["repeat".to_string(), "step".to_string()];
        head.extend(tasks.iter().map(|t| format!("n_{t}")));
        head.extend(cache_names(tasks.len()));
        head.extend(["task_changes".to_string(), "nest_deliveries".to_string()]);
        if activity {
            head.extend(ACTIVITY_COLUMNS.map(str::to_string));
        }
        head.join(",")
    }

    /// `runs.csv`: one row per repeat and step.
    pub fn runs_csv(&self) -> String {
        let mut out = self.runs_header() + "\n";
        for r in &self.repeats {
            for c in &r.counts {
                let counts = c.n.iter().chain(&c.caches).map(|&v| u64::from(v));
                let tail = [c.task_changes, c.nest_deliveries];
                let activity =
                    c.activity.map(|a| [a.wandering_steps, a.avoidance_turns]).into_iter().flatten();
                push_count_row(
                    &mut out,
                    [u64::from(r.repeat), c.step].into_iter().chain(counts).chain(tail).chain(activity),
                );
            }
        }
        out
    }

    /// `transitions.csv`: every task change, tasks as indices.
    pub fn transitions_csv(&self) -> String {
        let mut out = String::from("repeat,step,robot,from,to\n");
        for r in &self.repeats {
            for c in &r.changes {
                let row = [u64::from(r.repeat), c.step, u64::from(c.robot), c.from as u64, c.to as u64];
                push_count_row(&mut out, row);
            }
        }
        out
    }

    /// Reads `runs.csv` and `transitions.csv` of `dir`.
    ///
    /// Every cell must be a count; each repeat must hold the steps 0, 1, 2,
    /// ... without gaps, all repeats the same steps; a change must name a
    /// repeat of `runs.csv` and tasks in range. Whether the changes agree
    /// with the counts is checked by [`calibration::Observations::new`].
    pub fn read(dir: &Path) -> Result<Self> {
        let (tasks, mut repeats) = read_runs(&dir.join(RUNS))?;
        let path = dir.join(TRANSITIONS);
        let index: BTreeMap<u32, usize> = repeats.iter().enumerate().map(|(i, r)| (r.repeat, i)).collect();
        let text = super::read_whole_csv(&path)?;
        let mut rdr = super::csv_over(&text);
        let header = super::header_of(&mut rdr, &path)?;
        if header != ["repeat", "step", "robot", "from", "to"] {
            return Err(bad_input(format!("{}: header is not repeat,step,robot,from,to", path.display())));
        }
        for (row, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
            let v = counts_of(&path, row, &rec, &header)?;
            let line = line_of(&rec, row);
            let repeat = narrow::<u32>(&path, line, "repeat", v[0])?;
            let (from, to) = (v[3] as usize, v[4] as usize);
            if let Some(bad) = [from, to].into_iter().find(|&t| t >= tasks.len()) {
                return Err(bad_input(format!(
                    "{} line {line}: task {bad}, but runs.csv has {} tasks (0..={})",
                    path.display(),
                    tasks.len(),
                    tasks.len() - 1
                )));
            }
            let at = *index.get(&repeat).ok_or_else(|| {
                bad_input(format!("{} line {line}: repeat {repeat} is not in runs.csv", path.display()))
            })?;
            repeats[at].changes.push(Change {
                step: v[1],
                robot: narrow::<u32>(&path, line, "robot", v[2])?,
                from,
                to,
            });
        }
        Ok(RunTables { tasks, repeats })
    }

    /// The calibration crate's tables of these runs (the one conversion of a
    /// run record into rate observations).
    pub fn observations(&self) -> Result<calibration::Observations> {
        let mut runs = Vec::new();
        let mut transitions = Vec::new();
        let has_cache = self.caches() == 1;
        for r in &self.repeats {
            let repeat = u64::from(r.repeat);
            for c in &r.counts {
                runs.push(calibration::RunRow {
                    repeat,
                    step: c.step,
                    n_per_task: c.n.clone(),
                    cache_objects: has_cache.then(|| c.caches[0]),
                });
            }
            transitions.extend(r.changes.iter().map(|c| calibration::Transition {
                repeat,
                step: c.step,
                robot: u64::from(c.robot),
                from: c.from,
                to: c.to,
            }));
        }
        Ok(calibration::Observations::new(self.tasks.len(), &runs, &transitions)?)
    }

    /// One quantity of every repeat at every step, as f64: `f(counts)`.
    pub fn columns(&self, f: impl Fn(&Counts) -> f64) -> Vec<Vec<f64>> {
        self.repeats.iter().map(|r| r.counts.iter().map(&f).collect()).collect()
    }
}

/// The line of `rec` in its file (the header is line 1).
fn line_of(rec: &csv::StringRecord, row: usize) -> u64 {
    rec.position().map_or(row as u64 + 2, |p| p.line())
}

/// Every cell of `rec` as a count: a whole number >= 0 (NaN, inf, negative
/// numbers and fractions are refused, naming the column).
fn counts_of(path: &Path, row: usize, rec: &csv::StringRecord, names: &[String]) -> Result<Vec<u64>> {
    let line = super::whole_row(path, row, rec, names.len())?;
    rec.iter()
        .zip(names)
        .map(|(cell, name)| {
            let cell = cell.trim();
            cell.parse::<u64>().map_err(|_| {
                bad_input(format!(
                    "{} line {line}: `{name}` = `{cell}` is not a count; expected a whole number >= 0",
                    path.display()
                ))
            })
        })
        .collect()
}

fn narrow<T: TryFrom<u64>>(path: &Path, line: u64, name: &str, v: u64) -> Result<T> {
    T::try_from(v)
        .map_err(|_| bad_input(format!("{} line {line}: `{name}` = {v} is too large", path.display())))
}

/// `runs.csv` into task names and per-repeat counts (repeats ascending).
fn read_runs(path: &Path) -> Result<(Vec<String>, Vec<RepeatRun>)> {
    let text = super::read_whole_csv(path)?;
    let mut rdr = super::csv_over(&text);
    let header = super::header_of(&mut rdr, path)?;
    let tasks: Vec<String> =
        header.iter().skip(2).map_while(|c| c.strip_prefix("n_")).map(str::to_string).collect();
    let activity = header.ends_with(&ACTIVITY_COLUMNS.map(str::to_string));
    let expected = RunTables::header_of(&tasks, activity);
    if tasks.len() < 2 || header.join(",") != expected {
        return Err(bad_input(format!(
            "{}: header is not repeat,step,n_<task>... (two or more tasks),<cache columns>,task_changes,nest_deliveries[,wandering_steps,avoidance_turns]{}",
            path.display(),
            if tasks.len() >= 2 { format!(" (expected {expected})") } else { String::new() }
        )));
    }
    let m = tasks.len();
    let mut by_repeat: BTreeMap<u64, Vec<Counts>> = BTreeMap::new();
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        let v = counts_of(path, row, &rec, &header)?;
        let line = line_of(&rec, row);
        let n = v[2..2 + m].iter().map(|&x| narrow::<u32>(path, line, "n", x)).collect::<Result<_>>()?;
        let (v, activity) = if activity {
            let (v, a) = v.split_at(v.len() - 2);
            (v, Some(Activity { wandering_steps: a[0], avoidance_turns: a[1] }))
        } else {
            (&v[..], None)
        };
        let caches = v[2 + m..v.len() - 2]
            .iter()
            .map(|&x| narrow::<u32>(path, line, "cache", x))
            .collect::<Result<_>>()?;
        by_repeat.entry(v[0]).or_default().push(Counts {
            step: v[1],
            n,
            caches,
            task_changes: v[v.len() - 2],
            nest_deliveries: v[v.len() - 1],
            activity,
        });
    }
    if by_repeat.is_empty() {
        return Err(bad_input(format!("{}: no rows", path.display())));
    }
    let mut repeats = Vec::with_capacity(by_repeat.len());
    let mut first_steps: Option<usize> = None;
    for (repeat, mut counts) in by_repeat {
        counts.sort_by_key(|c| c.step);
        if let Some(i) = (0..counts.len()).find(|&i| counts[i].step != i as u64) {
            return Err(bad_input(format!(
                "{}: repeat {repeat}: step {} where {i} was expected; each repeat must have the steps 0, 1, 2, ... without gaps",
                path.display(),
                counts[i].step
            )));
        }
        match first_steps {
            None => first_steps = Some(counts.len()),
            Some(n) if n != counts.len() => {
                return Err(bad_input(format!(
                    "{}: repeat {repeat} has steps 0..={} but the first repeat 0..={}",
                    path.display(),
                    counts.len() - 1,
                    n - 1
                )))
            }
            Some(_) => {}
        }
        let repeat = u32::try_from(repeat)
            .map_err(|_| bad_input(format!("{}: repeat {repeat} is too large", path.display())))?;
        repeats.push(RepeatRun { repeat, counts, changes: Vec::new() });
    }
    Ok((tasks, repeats))
}

/// `scenario.toml` of `dir`, parsed into a [`Scenario`], with its text.
pub fn read_scenario(dir: &Path) -> Result<(Scenario, String)> {
    let path = dir.join(SCENARIO);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e} (not a simulate folder?)", path.display())))?;
    let scenario =
        Scenario::from_toml_str(&text).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    Ok((scenario, text))
}

// ---------------------------------------------------------------- timeseries.csv

/// `timeseries.csv`: per step, the mean and sd across repeats of each
/// task's count and each cache's items, and the mean cumulative task
/// changes and deliveries.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeseries {
    /// Task names, outer to inner.
    pub tasks: Vec<String>,
    /// The rows, step 0 first.
    pub rows: Vec<TimeseriesRow>,
}

/// One row of `timeseries.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeseriesRow {
    /// The step.
    pub step: u64,
    /// Each task's count, mean and sd across repeats.
    pub n: Vec<MeanSd>,
    /// Each cache's lying items, mean and sd.
    pub caches: Vec<MeanSd>,
    /// Mean cumulative task changes.
    pub task_changes_mean: f64,
    /// Mean cumulative nest deliveries.
    pub nest_deliveries_mean: f64,
}

impl Timeseries {
    /// The across-repeat statistics of `tables` (steps of the shortest repeat).
    pub fn of(tables: &RunTables) -> Self {
        let steps = tables.repeats.iter().map(|r| r.counts.len()).min().unwrap_or(0);
        let stat = |f: &dyn Fn(&Counts) -> f64| -> Vec<MeanSd> {
            let cols = tables.columns(f);
            let cols: Vec<&[f64]> = cols.iter().map(|c| &c[..steps]).collect();
            let (mean, sd) = across(&cols);
            mean.into_iter().zip(sd).map(|(mean, sd)| MeanSd { mean, sd }).collect()
        };
        let n: Vec<Vec<MeanSd>> =
            (0..tables.tasks.len()).map(|i| stat(&|c: &Counts| f64::from(c.n[i]))).collect();
        let caches: Vec<Vec<MeanSd>> =
            (0..tables.caches()).map(|k| stat(&|c: &Counts| f64::from(c.caches[k]))).collect();
        let changes = stat(&|c: &Counts| c.task_changes as f64);
        let deliveries = stat(&|c: &Counts| c.nest_deliveries as f64);
        let rows = (0..steps)
            .map(|t| TimeseriesRow {
                step: tables.repeats[0].counts[t].step,
                n: n.iter().map(|v| v[t]).collect(),
                caches: caches.iter().map(|v| v[t]).collect(),
                task_changes_mean: changes[t].mean,
                nest_deliveries_mean: deliveries[t].mean,
            })
            .collect();
        Timeseries { tasks: tables.tasks.clone(), rows }
    }

    /// The header of `timeseries.csv`.
    pub fn header(tasks: &[String]) -> String {
        let mut head = vec!["step".to_string()];
        for t in tasks {
            head.push(format!("n_{t}_mean"));
            head.push(format!("n_{t}_sd"));
        }
        for c in cache_names(tasks.len()) {
            head.push(format!("{c}_mean"));
            head.push(format!("{c}_sd"));
        }
        head.push("task_changes_mean".into());
        head.push("nest_deliveries_mean".into());
        head.join(",")
    }

    /// `timeseries.csv`.
    pub fn to_csv(&self) -> String {
        let mut out = Self::header(&self.tasks) + "\n";
        for r in &self.rows {
            push_int(&mut out, r.step);
            for v in r.n.iter().chain(&r.caches) {
                out.push(',');
                push_f64(&mut out, v.mean);
                out.push(',');
                push_f64(&mut out, v.sd);
            }
            out.push(',');
            push_f64(&mut out, r.task_changes_mean);
            out.push(',');
            push_f64(&mut out, r.nest_deliveries_mean);
            out.push('\n');
        }
        out
    }

    /// Reads `timeseries.csv` at `path`: the header of [`Timeseries::header`]
    /// for its `n_<task>_mean` columns, finite numbers in every cell, the
    /// steps 0, 1, 2, ... one row each.
    pub fn read(path: &Path) -> Result<Self> {
        let text = super::read_whole_csv(path)?;
        let mut rdr = super::csv_over(&text);
        let header = super::header_of(&mut rdr, path)?;
        let tasks: Vec<String> = header
            .iter()
            .skip(1)
            .step_by(2)
            .map_while(|c| c.strip_prefix("n_").and_then(|c| c.strip_suffix("_mean")))
            .map(str::to_string)
            .collect();
        let expected = Self::header(&tasks);
        if tasks.len() < 2 || header.join(",") != expected {
            return Err(bad_input(format!(
                "{}: header is not step,n_<task>_mean,n_<task>_sd...,<cache>_mean,<cache>_sd...,task_changes_mean,nest_deliveries_mean{}",
                path.display(),
                if tasks.len() >= 2 { format!(" (expected {expected})") } else { String::new() }
            )));
        }
        let (m, caches) = (tasks.len(), cache_names(tasks.len()).len());
        let mut rows = Vec::new();
        for (row, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
            let line = line_of(&rec, row);
            if rec.len() != header.len() {
                return Err(bad_input(format!(
                    "{} line {line}: has {} fields, the header {}; the file is truncated or ragged",
                    path.display(),
                    rec.len(),
                    header.len()
                )));
            }
            let mut v = Vec::with_capacity(rec.len());
            for (cell, name) in rec.iter().zip(&header) {
                match cell.trim().parse::<f64>() {
                    Ok(x) if x.is_finite() => v.push(x),
                    _ => {
                        return Err(bad_input(format!(
                            "{} line {line}: `{name}` = `{cell}` is not a finite number",
                            path.display()
                        )))
                    }
                }
            }
            if v[0] != rows.len() as f64 {
                return Err(bad_input(format!(
                    "{} line {line}: step {}, expected {}; the steps must run 0, 1, 2, ... without gaps",
                    path.display(),
                    v[0],
                    rows.len()
                )));
            }
            let pair = |i: usize| MeanSd { mean: v[1 + 2 * i], sd: v[2 + 2 * i] };
            rows.push(TimeseriesRow {
                step: rows.len() as u64,
                n: (0..m).map(pair).collect(),
                caches: (m..m + caches).map(pair).collect(),
                task_changes_mean: v[v.len() - 2],
                nest_deliveries_mean: v[v.len() - 1],
            });
        }
        Ok(Timeseries { tasks, rows })
    }
}

// ---------------------------------------------------------------- summary.json

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// forager version that wrote the folder.
    pub forager_version: String,
    /// Repeats.
    pub repeats: u32,
    /// Steps.
    pub steps: u64,
    /// Seed.
    pub seed: u64,
    /// Robots at the start.
    pub robots: u64,
    /// Food items.
    pub objects: u64,
    /// The task names, outer to inner (`harvesting`, `relay_1`, ...,
    /// `storing`); a summary written before chains has none and is read as
    /// the paper's two.
    #[serde(default = "two_task_names")]
    pub tasks: Vec<String>,
    /// Steady state (time average per repeat, then mean/sd across repeats).
    pub steady_state: SteadyState,
    /// Whether each count settled before the averaging window (issue 13,
    /// item 5); a summary written before it has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settling: Option<SettlingBlock>,
    /// Cumulative task changes at the end.
    pub task_changes_total: MeanSd,
    /// Cumulative nest deliveries at the end.
    pub nest_deliveries_total: MeanSd,
    /// Wandering and IR-avoidance turns (absent from a summary of runs
    /// recorded without them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub activity: Option<ActivitySummary>,
    /// Appendix A (Eq 24; chained for M >= 3).
    pub appendix_a: AppendixA,
    /// Wall time (the only part that differs between two runs).
    pub performance: Performance,
}

fn two_task_names() -> Vec<String> {
    agent_sim::task::task_names(2)
}

/// Steady-state block of `summary.json`.
///
/// Two tasks: `from_step`, `to_step`, `n_storing`, `n_harvesting`,
/// `storing_fraction`, `cache_objects`. A chain of M >= 3 tasks:
/// `from_step`, `to_step`, then `n_<task>` for each task, `<task>_fraction`
/// for each task, `cache_<k>_objects` for each cache ring (outer to inner);
/// its every entry is in [`SteadyState::chain`], and the four two-task
/// fields hold the outermost and innermost task and the innermost cache.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyState {
    /// First step of the averaging window.
    pub from_step: u64,
    /// Last step of the averaging window (inclusive).
    pub to_step: u64,
    /// Storers (the innermost task).
    pub n_storing: MeanSd,
    /// Harvesters.
    pub n_harvesting: MeanSd,
    /// n_storing over all robots.
    pub storing_fraction: MeanSd,
    /// Items lying in the innermost cache ring (where storing picks up; the
    /// paper's one cache ring).
    pub cache_objects: MeanSd,
    /// A chain's every task and cache; `None` for two tasks.
    pub chain: Option<ChainSteady>,
}

/// The steady state of every task and cache of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainSteady {
    /// Task names, outer to inner.
    pub tasks: Vec<String>,
    /// Robots per task (`n_<task>`).
    pub n: Vec<MeanSd>,
    /// Each task's robots over all robots (`<task>_fraction`).
    pub fractions: Vec<MeanSd>,
    /// Items lying in each cache ring, `cache_1` first (`cache_<k>_objects`).
    pub caches: Vec<MeanSd>,
}

/// Appendix A block of `summary.json`: `n_storing` and `storing_fraction`
/// for two tasks; for a chain `n_<task>` for each task then
/// `<task>_fraction` for each task (forager's chained Appendix A), held in
/// [`AppendixA::chain`], with the storing entries also in the two fields.
#[derive(Debug, Clone, PartialEq)]
pub struct AppendixA {
    /// n_s = r_s/(r_s+r_h) N (a chain: the storing count).
    pub n_storing: f64,
    /// n_s / N.
    pub storing_fraction: f64,
    /// A chain's every task; `None` for two tasks.
    pub chain: Option<ChainAppendixA>,
}

/// The chained Appendix A of every task (forager's generalisation:
/// n_i / r_i equal across tasks).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainAppendixA {
    /// Task names, outer to inner.
    pub tasks: Vec<String>,
    /// Predicted robots per task (`n_<task>`).
    pub n: Vec<f64>,
    /// n_i / N (`<task>_fraction`).
    pub fractions: Vec<f64>,
}

/// The entries of a summary block, a JSON object whose keys name tasks and
/// caches: read key by key, in any order.
struct Entries(Vec<(String, serde_json::Value)>);

impl<'de> Deserialize<'de> for Entries {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Entries;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<Entries, A::Error> {
                let mut out = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    out.push(entry);
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V)
    }
}

impl Entries {
    /// Takes the value of `key` (which must be there) as a `T`.
    fn take<T: serde::de::DeserializeOwned, E: serde::de::Error>(
        &mut self,
        key: &str,
    ) -> std::result::Result<T, E> {
        let at = self
            .0
            .iter()
            .position(|(k, _)| k == key)
            .ok_or_else(|| E::custom(format!("missing field `{key}`")))?;
        let (_, v) = self.0.remove(at);
        serde_json::from_value(v).map_err(|e| E::custom(format!("{key}: {e}")))
    }

    /// Takes the value of each of `keys`, in order.
    fn take_each<T: serde::de::DeserializeOwned, E: serde::de::Error>(
        &mut self,
        keys: impl IntoIterator<Item = String>,
    ) -> std::result::Result<Vec<T>, E> {
        keys.into_iter().map(|k| self.take(&k)).collect()
    }

    /// The task names of the block's `n_<task>` keys, outer to inner
    /// whatever the keys' order in the file, if they are a whole chain
    /// (harvesting, relay_1, ..., storing); else every `n_` key, unsorted,
    /// for the caller to refuse.
    fn chain_tasks(&self) -> Vec<String> {
        let names: Vec<String> =
            self.0.iter().filter_map(|(k, _)| k.strip_prefix("n_")).map(str::to_string).collect();
        let chain = agent_sim::task::task_names(names.len());
        if chain.iter().all(|t| names.contains(t)) {
            chain
        } else {
            names
        }
    }

    /// Nothing left, or an error naming the first unknown key.
    fn done<E: serde::de::Error>(self, block: &str) -> std::result::Result<(), E> {
        match self.0.first() {
            None => Ok(()),
            Some((k, _)) => Err(E::custom(format!("{block}: unknown key `{k}`"))),
        }
    }
}

/// A chain block's per-task keys: `n_<task>` for each task, then
/// `<task>_fraction` for each task.
fn per_task_keys(tasks: &[String]) -> (Vec<String>, Vec<String>) {
    (
        tasks.iter().map(|t| format!("n_{t}")).collect(),
        tasks.iter().map(|t| format!("{t}_fraction")).collect(),
    )
}

/// Writes `keys[i]: values[i]` for each i.
fn serialize_entries<M: serde::ser::SerializeMap, T: Serialize>(
    map: &mut M,
    keys: &[String],
    values: &[T],
) -> std::result::Result<(), M::Error> {
    keys.iter().zip(values).try_for_each(|(k, v)| map.serialize_entry(k, v))
}

impl Serialize for SteadyState {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("from_step", &self.from_step)?;
        map.serialize_entry("to_step", &self.to_step)?;
        match &self.chain {
            None => {
                map.serialize_entry("n_storing", &self.n_storing)?;
                map.serialize_entry("n_harvesting", &self.n_harvesting)?;
                map.serialize_entry("storing_fraction", &self.storing_fraction)?;
                map.serialize_entry("cache_objects", &self.cache_objects)?;
            }
            Some(c) => {
                let (counts, fractions) = per_task_keys(&c.tasks);
                serialize_entries(&mut map, &counts, &c.n)?;
                serialize_entries(&mut map, &fractions, &c.fractions)?;
                serialize_entries(&mut map, &cache_names(c.tasks.len()), &c.caches)?;
            }
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for SteadyState {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let mut o = Entries::deserialize(d)?;
        let from_step = o.take("from_step")?;
        let to_step = o.take("to_step")?;
        let tasks = o.chain_tasks();
        if tasks == ["harvesting", "storing"] {
            let ss = SteadyState {
                from_step,
                to_step,
                n_storing: o.take("n_storing")?,
                n_harvesting: o.take("n_harvesting")?,
                storing_fraction: o.take("storing_fraction")?,
                cache_objects: o.take("cache_objects")?,
                chain: None,
            };
            o.done("steady_state")?;
            return Ok(ss);
        }
        if tasks.len() < 3 {
            return Err(serde::de::Error::custom(
                "steady_state: expected n_storing, n_harvesting, storing_fraction, cache_objects (two tasks) \
                 or n_<task>, <task>_fraction, cache_<k>_objects for three or more tasks",
            ));
        }
        let (counts, fraction_keys) = per_task_keys(&tasks);
        let n: Vec<MeanSd> = o.take_each(counts)?;
        let fractions: Vec<MeanSd> = o.take_each(fraction_keys)?;
        let caches: Vec<MeanSd> = o.take_each(cache_names(tasks.len()))?;
        o.done("steady_state")?;
        let m = tasks.len();
        Ok(SteadyState {
            from_step,
            to_step,
            n_storing: n[m - 1],
            n_harvesting: n[0],
            storing_fraction: fractions[m - 1],
            cache_objects: caches[m - 2],
            chain: Some(ChainSteady { tasks, n, fractions, caches }),
        })
    }
}

impl Serialize for AppendixA {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(None)?;
        match &self.chain {
            None => {
                map.serialize_entry("n_storing", &self.n_storing)?;
                map.serialize_entry("storing_fraction", &self.storing_fraction)?;
            }
            Some(c) => {
                let (counts, fractions) = per_task_keys(&c.tasks);
                serialize_entries(&mut map, &counts, &c.n)?;
                serialize_entries(&mut map, &fractions, &c.fractions)?;
            }
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for AppendixA {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let mut o = Entries::deserialize(d)?;
        let tasks = o.chain_tasks();
        if tasks == ["storing"] {
            let a = AppendixA {
                n_storing: o.take("n_storing")?,
                storing_fraction: o.take("storing_fraction")?,
                chain: None,
            };
            o.done("appendix_a")?;
            return Ok(a);
        }
        if tasks.len() < 3 {
            return Err(serde::de::Error::custom(
                "appendix_a: expected n_storing, storing_fraction (two tasks) or n_<task>, <task>_fraction \
                 for three or more tasks",
            ));
        }
        let (counts, fraction_keys) = per_task_keys(&tasks);
        let n: Vec<f64> = o.take_each(counts)?;
        let fractions: Vec<f64> = o.take_each(fraction_keys)?;
        o.done("appendix_a")?;
        let m = tasks.len();
        Ok(AppendixA {
            n_storing: n[m - 1],
            storing_fraction: fractions[m - 1],
            chain: Some(ChainAppendixA { tasks, n, fractions }),
        })
    }
}

/// `settling` block of `summary.json`: for each count, `n_<task>` for
/// each task then the caches (`cache_objects`, or `cache_<k>_objects` for
/// a chain), whether its mean curve settled before the averaging window
/// ([`macro_model::stats::settling`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SettlingBlock(pub Vec<(String, CountSettling)>);

/// The settling diagnostic of one count in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CountSettling {
    /// The settling step (`null`: the curve ends outside its band).
    pub step: Option<u64>,
    /// The first step of the averaging window.
    pub window_start: u64,
    /// `step <= window_start`.
    pub settled: bool,
    /// The band's half-width (robots or items).
    pub band: f64,
    /// The rule, in words ([`SETTLING_RULE`]).
    pub rule: String,
}

impl SettlingBlock {
    /// The diagnostic of every count of `tables`, averaging window `window`.
    pub fn of(tables: &RunTables, window: (u64, u64)) -> Self {
        let steps = tables.repeats.iter().map(|r| r.counts.len()).min().unwrap_or(0);
        let one = |f: &dyn Fn(&Counts) -> f64| {
            let cols = tables.columns(f);
            let (mean, sd) = across(&cols.iter().map(|c| &c[..steps]).collect::<Vec<_>>());
            let s = settling(&mean, &sd, tables.repeats.len(), (window.0 as usize, window.1 as usize));
            CountSettling {
                step: s.step,
                window_start: s.window_start,
                settled: s.settled(),
                band: s.band,
                rule: SETTLING_RULE.into(),
            }
        };
        let m = tables.tasks.len();
        let entries = Self::keys(&tables.tasks).into_iter().enumerate().map(|(i, k)| {
            let s = if i < m { one(&|c| f64::from(c.n[i])) } else { one(&|c| f64::from(c.caches[i - m])) };
            (k, s)
        });
        SettlingBlock(entries.collect())
    }

    /// The keys of the counts of `tasks`, in the order the writer writes them.
    fn keys(tasks: &[String]) -> Vec<String> {
        per_task_keys(tasks).0.into_iter().chain(cache_names(tasks.len())).collect()
    }

    /// This block with its entries in the writer's order for `tasks` (a
    /// tool that sorts JSON keys does not break it); an error names a
    /// missing or unknown count.
    fn in_order_of(mut self, tasks: &[String]) -> std::result::Result<Self, String> {
        let keys = Self::keys(tasks);
        if let Some((k, _)) = self.0.iter().find(|(k, _)| !keys.contains(k)) {
            return Err(format!("unknown count `{k}`"));
        }
        let mut out = Vec::with_capacity(keys.len());
        for k in keys {
            let at = self.0.iter().position(|(e, _)| *e == k).ok_or(format!("missing count `{k}`"))?;
            out.push(self.0.swap_remove(at));
        }
        Ok(SettlingBlock(out))
    }

    /// Every count settled before the window.
    pub fn all_settled(&self) -> bool {
        self.0.iter().all(|(_, s)| s.settled)
    }

    /// The counts that did not settle before the window.
    pub fn unsettled(&self) -> Vec<&str> {
        self.0.iter().filter(|(_, s)| !s.settled).map(|(k, _)| k.as_str()).collect()
    }
}

impl Serialize for SettlingBlock {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        self.0.iter().try_for_each(|(k, v)| map.serialize_entry(k, v))?;
        map.end()
    }
}

impl<'de> Deserialize<'de> for SettlingBlock {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let Entries(entries) = Entries::deserialize(d)?;
        entries
            .into_iter()
            .map(|(k, v)| {
                let s = serde_json::from_value(v)
                    .map_err(|e| serde::de::Error::custom(format!("settling.{k}: {e}")))?;
                Ok((k, s))
            })
            .collect::<std::result::Result<_, D::Error>>()
            .map(SettlingBlock)
    }
}

/// Activity block of `summary.json` (MODEL.md, "Activity"): per
/// robot-step, a time average over the steady window (wandering steps and
/// avoidance turns of steps `from_step..=to_step` over the robot-steps
/// taken in them), then mean/sd across repeats; and the totals at the end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActivitySummary {
    /// Wandering steps per robot-step in the steady window.
    pub wandering_per_robot_step: MeanSd,
    /// Avoidance turns per robot-step in the steady window.
    pub avoidance_turns_per_robot_step: MeanSd,
    /// Wandering steps of the whole run, summed over robots.
    pub wandering_steps_total: MeanSd,
    /// Avoidance turns of the whole run, summed over robots.
    pub avoidance_turns_total: MeanSd,
}

impl ActivitySummary {
    /// The block for `tables` and the steady window `from..=to`, or `None`
    /// when the tables carry no activity.
    pub fn of(tables: &RunTables, from: u64, to: u64) -> Option<Self> {
        if !tables.has_activity() {
            return None;
        }
        let per_robot_step = |f: fn(&Activity) -> u64| -> MeanSd {
            let per: Vec<f64> = tables.repeats.iter().map(|r| window_rate(&r.counts, from, to, f)).collect();
            Stat::of(&per).mean_sd()
        };
        let total = |f: fn(&Activity) -> u64| -> MeanSd {
            let v: Vec<f64> = tables
                .repeats
                .iter()
                .map(|r| r.counts.last().and_then(|c| c.activity.as_ref()).map_or(0.0, |a| f(a) as f64))
                .collect();
            Stat::of(&v).mean_sd()
        };
        Some(ActivitySummary {
            wandering_per_robot_step: per_robot_step(|a| a.wandering_steps),
            avoidance_turns_per_robot_step: per_robot_step(|a| a.avoidance_turns),
            wandering_steps_total: total(|a| a.wandering_steps),
            avoidance_turns_total: total(|a| a.avoidance_turns),
        })
    }
}

/// The count `f` of steps `from..=to` (the updates into those steps) over
/// the robot-steps taken in them: robots alive at step t - 1 take step t.
/// 0 when no robot stepped.
pub fn window_rate(counts: &[Counts], from: u64, to: u64, f: fn(&Activity) -> u64) -> f64 {
    let at = |step: u64| counts.iter().find(|c| c.step == step);
    let value = |step: u64| at(step).and_then(|c| c.activity.as_ref()).map_or(0, f);
    let from = from.max(1);
    if to < from {
        return 0.0;
    }
    let events = value(to).saturating_sub(value(from - 1));
    let robot_steps: u64 = counts
        .iter()
        .filter(|c| c.step + 1 >= from && c.step < to)
        .map(|c| u64::from(c.n.iter().sum::<u32>()))
        .sum();
    if robot_steps == 0 {
        0.0
    } else {
        events as f64 / robot_steps as f64
    }
}

/// Performance block of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Performance {
    /// Seconds spent simulating.
    pub wall_seconds: f64,
    /// Robot-steps simulated per wall second.
    pub robot_steps_per_second: f64,
}

impl Summary {
    /// The summary of `tables`, runs of `params`, simulated in `wall_seconds`.
    pub fn of(params: &CheckedScenario, tables: &RunTables, wall_seconds: f64) -> Result<Self> {
        let s = params.scenario();
        let (from, to) = steady_window(s.run.steps);
        let time_average = |f: &dyn Fn(&Counts) -> f64| -> MeanSd {
            let per: Vec<f64> = tables
                .repeats
                .iter()
                .map(|r| {
                    let w: Vec<f64> =
                        r.counts.iter().filter(|c| c.step >= from && c.step <= to).map(f).collect();
                    w.iter().sum::<f64>() / w.len().max(1) as f64
                })
                .collect();
            Stat::of(&per).mean_sd()
        };
        let last = |f: &dyn Fn(&Counts) -> f64| -> MeanSd {
            let v: Vec<f64> = tables.repeats.iter().map(|r| r.counts.last().map(f).unwrap_or(0.0)).collect();
            Stat::of(&v).mean_sd()
        };
        // Task i's robots over all robots (0 once none are left).
        let fraction = |i: usize| {
            move |c: &Counts| {
                let n = f64::from(c.n.iter().sum::<u32>());
                if n > 0.0 {
                    f64::from(c.n[i]) / n
                } else {
                    0.0
                }
            }
        };
        let a = &s.arena;
        let robots = s.swarm.robots as f64;
        let m = tables.tasks.len();
        let (steady_state, appendix_a) = if m == 2 {
            let n_storing = macro_model::appendix_a::eq24_n_storing(
                a.cache_outer_radius,
                a.harvest_outer_radius,
                robots,
            )?;
            (
                SteadyState {
                    from_step: from,
                    to_step: to,
                    n_storing: time_average(&|c| f64::from(c.n[1])),
                    n_harvesting: time_average(&|c| f64::from(c.n[0])),
                    storing_fraction: time_average(&fraction(1)),
                    cache_objects: time_average(&|c| f64::from(c.caches[0])),
                    chain: None,
                },
                AppendixA { n_storing, storing_fraction: n_storing / robots, chain: None },
            )
        } else {
            let n: Vec<MeanSd> = (0..m).map(|i| time_average(&|c| f64::from(c.n[i]))).collect();
            let fractions: Vec<MeanSd> = (0..m).map(|i| time_average(&fraction(i))).collect();
            let caches: Vec<MeanSd> = (0..m - 1).map(|k| time_average(&|c| f64::from(c.caches[k]))).collect();
            let counts = params.appendix_a_counts();
            let shares: Vec<f64> = counts.iter().map(|c| c / robots).collect();
            (
                SteadyState {
                    from_step: from,
                    to_step: to,
                    n_storing: n[m - 1],
                    n_harvesting: n[0],
                    storing_fraction: fractions[m - 1],
                    cache_objects: caches[m - 2],
                    chain: Some(ChainSteady { tasks: tables.tasks.clone(), n, fractions, caches }),
                },
                AppendixA {
                    n_storing: counts[m - 1],
                    storing_fraction: shares[m - 1],
                    chain: Some(ChainAppendixA { tasks: tables.tasks.clone(), n: counts, fractions: shares }),
                },
            )
        };
        let robot_steps = robots * s.run.steps as f64 * tables.repeats.len() as f64;
        Ok(Summary {
            scenario: s.name.clone(),
            forager_version: env!("CARGO_PKG_VERSION").into(),
            repeats: s.run.repeats,
            steps: s.run.steps,
            seed: s.run.seed,
            robots: s.swarm.robots,
            objects: s.swarm.objects,
            tasks: tables.tasks.clone(),
            steady_state,
            settling: Some(SettlingBlock::of(tables, (from, to))),
            task_changes_total: last(&|c| c.task_changes as f64),
            nest_deliveries_total: last(&|c| c.nest_deliveries as f64),
            activity: ActivitySummary::of(tables, from, to),
            appendix_a,
            performance: Performance {
                wall_seconds,
                robot_steps_per_second: if wall_seconds > 0.0 { robot_steps / wall_seconds } else { 0.0 },
            },
        })
    }

    /// `summary.json`'s text.
    pub fn to_json(&self) -> Result<String> {
        super::json_text(self)
    }

    /// Reads `summary.json` at `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let mut summary: Summary =
            super::read_json(path, "the summary.json of forager simulate", "; remove it or rerun simulate")?;
        let blocks = [
            summary.steady_state.chain.as_ref().map(|c| &c.tasks),
            summary.appendix_a.chain.as_ref().map(|c| &c.tasks),
        ];
        for names in blocks {
            let agrees = names.map_or(summary.tasks.len() == 2, |n| *n == summary.tasks);
            if !agrees {
                return Err(bad_input(format!(
                    "{}: not the summary.json of forager simulate (its blocks do not name the tasks {:?}); \
                     remove it or rerun simulate",
                    path.display(),
                    summary.tasks
                )));
            }
        }
        if let Some(block) = summary.settling.take() {
            summary.settling = Some(block.in_order_of(&summary.tasks).map_err(|e| {
                bad_input(format!(
                    "{}: not the summary.json of forager simulate (settling: {e}); remove it or rerun simulate",
                    path.display()
                ))
            })?);
        }
        Ok(summary)
    }
}

// ---------------------------------------------------------------- the folder

/// A whole `forager simulate` folder, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFolder {
    /// The folder.
    pub path: PathBuf,
    /// `scenario.toml`, parsed.
    pub scenario: Scenario,
    /// `scenario.toml`'s text.
    pub scenario_toml: String,
    /// `runs.csv` and `transitions.csv`.
    pub tables: RunTables,
    /// `summary.json`.
    pub summary: Summary,
}

impl RunFolder {
    /// Reads `dir`: `scenario.toml`, `runs.csv`, `transitions.csv` and
    /// `summary.json`, and `timeseries.csv` when present (checked to be
    /// whole and to hold the steps of `runs.csv`). The runs must hold the
    /// scenario's `run.steps`.
    pub fn read(dir: &Path) -> Result<Self> {
        if !dir.is_dir() {
            return Err(bad_input(format!(
                "{}: not a folder (expected forager simulate output)",
                dir.display()
            )));
        }
        let (scenario, scenario_toml) = read_scenario(dir)?;
        let summary = Summary::read(&dir.join(SUMMARY))?;
        let tables = RunTables::read(dir)?;
        let last = tables.steps();
        if last != scenario.run.steps {
            return Err(bad_input(format!(
                "{}: has steps 0..={last} but scenario.toml has run.steps = {}; the file is truncated or from another run",
                dir.join(RUNS).display(),
                scenario.run.steps
            )));
        }
        let timeseries = dir.join(TIMESERIES);
        if timeseries.exists() {
            let ts = Timeseries::read(&timeseries)?;
            if ts.rows.len() as u64 != last + 1 {
                return Err(bad_input(format!(
                    "{}: has steps 0..={} but runs.csv has steps 0..={last}; the file is truncated",
                    timeseries.display(),
                    ts.rows.len() as i64 - 1
                )));
            }
        }
        Ok(RunFolder { path: dir.to_path_buf(), scenario, scenario_toml, tables, summary })
    }
}

/// Writes a whole simulate folder into `dir` (a staging folder): every file
/// of [`FILES`] from `tables`, runs of `params`. Returns the summary.
pub fn write_folder(
    dir: &Path,
    params: &CheckedScenario,
    tables: &RunTables,
    wall_seconds: f64,
) -> Result<Summary> {
    let summary = Summary::of(params, tables, wall_seconds)?;
    let files = [
        (SCENARIO, params.scenario().to_toml_string()),
        (TIMESERIES, Timeseries::of(tables).to_csv()),
        (RUNS, tables.runs_csv()),
        (TRANSITIONS, tables.transitions_csv()),
        (SUMMARY, summary.to_json()?),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))?;
    }
    Ok(summary)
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

    struct Tmp(PathBuf);
    impl Tmp {
        fn new(tag: &str) -> Self {
            let p = std::env::temp_dir().join(format!("forager-records-{tag}-{}", std::process::id()));
            std::fs::create_dir_all(&p).unwrap();
            Tmp(p)
        }
    }
    impl Drop for Tmp {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        let p = params(80, 3);
        let tables = RunTables::from_records(&agent_sim::run_all(&p, false).unwrap());
        let tmp = Tmp::new("round-trip");
        write_folder(&tmp.0, &p, &tables, 0.5).unwrap();
        let folder = RunFolder::read(&tmp.0).unwrap();
        assert_eq!(folder.tables, tables);
        assert_eq!(folder.scenario, *p.scenario());
        for name in FILES {
            let bytes = std::fs::read_to_string(tmp.0.join(name)).unwrap();
            let again = match name {
                SCENARIO => folder.scenario.to_toml_string(),
                RUNS => folder.tables.runs_csv(),
                TRANSITIONS => folder.tables.transitions_csv(),
                TIMESERIES => Timeseries::read(&tmp.0.join(name)).unwrap().to_csv(),
                _ => folder.summary.to_json().unwrap(),
            };
            assert_eq!(again, bytes, "{name}");
        }
        assert_eq!(Timeseries::read(&tmp.0.join(TIMESERIES)).unwrap(), Timeseries::of(&tables));
        assert_eq!(folder.summary, Summary::of(&p, &tables, 0.5).unwrap());
    }

    #[test]
    fn a_chain_folder_reads_back_to_its_bytes_and_names_every_task() {
        let mut sc = agent_sim::presets::get("chain-3").unwrap().scenario;
        sc.run.steps = 60;
        sc.run.repeats = 2;
        let p = sc.check().unwrap();
        let tables = RunTables::from_records(&agent_sim::run_all(&p, false).unwrap());
        assert_eq!(tables.tasks, ["harvesting", "relay_1", "storing"]);
        assert!(tables.repeats.iter().flat_map(|r| &r.changes).all(|c| c.from.abs_diff(c.to) == 1));
        let tmp = Tmp::new("chain-folder");
        let summary = write_folder(&tmp.0, &p, &tables, 0.5).unwrap();
        let folder = RunFolder::read(&tmp.0).unwrap();
        assert_eq!((folder.tables.clone(), folder.summary.clone()), (tables, summary.clone()));
        assert_eq!(folder.summary.to_json().unwrap(), std::fs::read_to_string(tmp.0.join(SUMMARY)).unwrap());
        let v: serde_json::Value = serde_json::from_str(&summary.to_json().unwrap()).unwrap();
        assert_eq!(v["tasks"], serde_json::json!(["harvesting", "relay_1", "storing"]));
        let keys =
            |o: &serde_json::Value| -> Vec<String> { o.as_object().unwrap().keys().cloned().collect() };
        let mut want: Vec<String> = [
            "from_step",
            "to_step",
            "n_harvesting",
            "n_relay_1",
            "n_storing",
            "harvesting_fraction",
            "relay_1_fraction",
            "storing_fraction",
            "cache_1_objects",
            "cache_2_objects",
        ]
        .iter()
        .map(|k| k.to_string())
        .collect();
        want.sort();
        assert_eq!(keys(&v["steady_state"]), want);
        let a = &v["appendix_a"];
        assert_eq!(a["n_storing"], 20.0);
        assert!((a["n_harvesting"].as_f64().unwrap() - 140.0 / 3.0).abs() < 1e-12);
        let chain = summary.steady_state.chain.as_ref().unwrap();
        assert_eq!(summary.steady_state.n_storing, chain.n[2]);
        assert_eq!(summary.steady_state.cache_objects, chain.caches[1]);
        // The blocks must agree with `tasks`.
        let mut edited = v.clone();
        edited["tasks"] = serde_json::json!(["harvesting", "relay_9", "storing"]);
        std::fs::write(tmp.0.join(SUMMARY), edited.to_string()).unwrap();
        let e = Summary::read(&tmp.0.join(SUMMARY)).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("do not name the tasks"), "{e}");
        let mut edited = v;
        edited["steady_state"]["cache_3_objects"] = serde_json::json!({"mean": 1.0, "sd": 0.0});
        std::fs::write(tmp.0.join(SUMMARY), edited.to_string()).unwrap();
        let e = Summary::read(&tmp.0.join(SUMMARY)).unwrap_err();
        assert!(e.to_string().contains("unknown key `cache_3_objects`"), "{e}");
    }

    #[test]
    fn every_summary_names_its_tasks_and_one_written_without_them_reads_as_two() {
        let p = params(40, 2);
        let tables = RunTables::from_records(&agent_sim::run_all(&p, false).unwrap());
        let summary = Summary::of(&p, &tables, 0.5).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&summary.to_json().unwrap()).unwrap();
        assert_eq!(v["tasks"], serde_json::json!(["harvesting", "storing"]));
        v.as_object_mut().unwrap().remove("tasks");
        let tmp = Tmp::new("no-tasks");
        std::fs::write(tmp.0.join(SUMMARY), v.to_string()).unwrap();
        assert_eq!(Summary::read(&tmp.0.join(SUMMARY)).unwrap(), summary);
    }

    #[test]
    fn the_settling_block_reads_back_in_any_key_order_and_refuses_unknown_counts() {
        let p = params(120, 2);
        let tables = RunTables::from_records(&agent_sim::run_all(&p, false).unwrap());
        let summary = Summary::of(&p, &tables, 0.5).unwrap();
        let block = summary.settling.as_ref().unwrap();
        let keys: Vec<&str> = block.0.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["n_harvesting", "n_storing", "cache_objects"]);
        for (_, s) in &block.0 {
            assert_eq!(s.window_start, 60);
            assert_eq!(s.settled, s.step.is_some_and(|t| t <= 60));
            assert!(s.band > 0.0 && s.rule == SETTLING_RULE);
        }
        // serde_json::Value sorts the keys: the reader puts them back.
        let v: serde_json::Value = serde_json::from_str(&summary.to_json().unwrap()).unwrap();
        let tmp = Tmp::new("settling");
        std::fs::write(tmp.0.join(SUMMARY), v.to_string()).unwrap();
        let back = Summary::read(&tmp.0.join(SUMMARY)).unwrap();
        assert_eq!(back, summary);
        assert_eq!(back.to_json().unwrap(), summary.to_json().unwrap());
        let mut edited = v.clone();
        edited["settling"]["n_relay_1"] = edited["settling"]["n_storing"].clone();
        std::fs::write(tmp.0.join(SUMMARY), edited.to_string()).unwrap();
        let e = Summary::read(&tmp.0.join(SUMMARY)).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("unknown count `n_relay_1`"), "{e}");
        // A summary written before the diagnostic reads without it.
        let mut old = v;
        old.as_object_mut().unwrap().remove("settling");
        std::fs::write(tmp.0.join(SUMMARY), old.to_string()).unwrap();
        assert_eq!(Summary::read(&tmp.0.join(SUMMARY)).unwrap().settling, None);
    }

    #[test]
    fn chain_columns_are_named_by_task_and_cache() {
        let tasks: Vec<String> = ["harvesting", "relay_1", "storing"].iter().map(|s| s.to_string()).collect();
        let tables = RunTables {
            tasks: tasks.clone(),
            repeats: vec![RepeatRun {
                repeat: 0,
                counts: (0..3)
                    .map(|s| Counts {
                        step: s,
                        n: vec![5, 3, 2],
                        caches: vec![1, 4],
                        task_changes: s,
                        nest_deliveries: 0,
                        activity: None,
                    })
                    .collect(),
                changes: vec![Change { step: 1, robot: 4, from: 0, to: 1 }],
            }],
        };
        assert_eq!(
            tables.runs_header(),
            "repeat,step,n_harvesting,n_relay_1,n_storing,cache_1_objects,cache_2_objects,task_changes,nest_deliveries"
        );
        assert_eq!(
            Timeseries::header(&tasks),
            "step,n_harvesting_mean,n_harvesting_sd,n_relay_1_mean,n_relay_1_sd,n_storing_mean,n_storing_sd,\
             cache_1_objects_mean,cache_1_objects_sd,cache_2_objects_mean,cache_2_objects_sd,task_changes_mean,nest_deliveries_mean"
        );
        let tmp = Tmp::new("chain");
        std::fs::write(tmp.0.join(RUNS), tables.runs_csv()).unwrap();
        std::fs::write(tmp.0.join(TRANSITIONS), tables.transitions_csv()).unwrap();
        std::fs::write(tmp.0.join(TIMESERIES), Timeseries::of(&tables).to_csv()).unwrap();
        assert_eq!(RunTables::read(&tmp.0).unwrap(), tables);
        let ts = Timeseries::read(&tmp.0.join(TIMESERIES)).unwrap();
        assert_eq!(ts.rows[2].caches[1], MeanSd { mean: 4.0, sd: 0.0 });
        assert_eq!(ts.to_csv(), Timeseries::of(&tables).to_csv());
    }

    #[test]
    fn activity_per_robot_step_is_the_window_count_over_the_robot_steps_taken() {
        // 4 robots at steps 0 and 1, 2 from step 2 on (a kidnapping after
        // step 1); wandering 0, 2, 5, 6, 8 cumulative.
        let counts: Vec<Counts> = [(4, 0), (4, 2), (2, 5), (2, 6), (2, 8)]
            .iter()
            .enumerate()
            .map(|(t, &(n, w))| Counts {
                step: t as u64,
                n: vec![n, 0],
                caches: vec![0],
                task_changes: 0,
                nest_deliveries: 0,
                activity: Some(Activity { wandering_steps: w, avoidance_turns: 2 * w }),
            })
            .collect();
        // Steps 2..=4: 8 - 2 = 6 events over 4 + 2 + 2 robot-steps.
        assert_eq!(window_rate(&counts, 2, 4, |a| a.wandering_steps), 6.0 / 8.0);
        // From step 0 means from step 1 (step 0 is the initial state).
        assert_eq!(window_rate(&counts, 0, 1, |a| a.avoidance_turns), 4.0 / 4.0);
        let tables = RunTables {
            tasks: vec!["harvesting".into(), "storing".into()],
            repeats: vec![RepeatRun { repeat: 0, counts, changes: vec![] }],
        };
        let a = ActivitySummary::of(&tables, 2, 4).unwrap();
        assert_eq!(a.wandering_per_robot_step.mean, 0.75);
        assert_eq!(a.avoidance_turns_total.mean, 16.0);
        assert!(tables.runs_csv().starts_with(
            "repeat,step,n_harvesting,n_storing,cache_objects,task_changes,nest_deliveries,wandering_steps,avoidance_turns\n0,0,4,0,0,0,0,0,0\n"
        ));
        let tmp = Tmp::new("activity");
        std::fs::write(tmp.0.join(RUNS), tables.runs_csv()).unwrap();
        std::fs::write(tmp.0.join(TRANSITIONS), tables.transitions_csv()).unwrap();
        assert_eq!(RunTables::read(&tmp.0).unwrap(), tables);
    }

    #[test]
    fn bad_cells_and_gaps_are_refused_naming_the_file() {
        let tmp = Tmp::new("bad");
        let head = "repeat,step,n_harvesting,n_storing,cache_objects,task_changes,nest_deliveries\n";
        std::fs::write(tmp.0.join(TRANSITIONS), "repeat,step,robot,from,to\n").unwrap();
        for (runs, needle) in [
            (format!("{head}0,0,5,0,0,0,0\n0,1,4.5,1,0,1,0\n"), "`n_harvesting` = `4.5`"),
            (format!("{head}0,0,5,0,0,0,0\n0,2,4,1,0,1,0\n"), "without gaps"),
            (format!("{head}0,0,5,0,0,0\n"), "truncated or ragged"),
            ("repeat,step,n_harvesting\n0,0,5\n".to_string(), "header"),
            (head.to_string(), "no rows"),
            // Cut inside the last number: it still parses, but the line has no newline.
            (format!("{head}0,0,5,0,0,0,0\n0,1,4,1,0,1,1"), "truncated"),
        ] {
            std::fs::write(tmp.0.join(RUNS), runs).unwrap();
            let e = RunTables::read(&tmp.0).unwrap_err();
            assert!(e.is_bad_input(), "{e}");
            assert!(e.to_string().contains(needle) && e.to_string().contains(RUNS), "{e} ({needle})");
        }
        std::fs::write(tmp.0.join(RUNS), format!("{head}0,0,5,0,0,0,0\n0,1,4,1,0,1,0\n")).unwrap();
        for (tr, needle) in
            [("0,1,3,0,2\n", "task 2"), ("1,1,3,0,1\n", "repeat 1"), ("0,1,3,-1,1\n", "`from`")]
        {
            std::fs::write(tmp.0.join(TRANSITIONS), format!("repeat,step,robot,from,to\n{tr}")).unwrap();
            let e = RunTables::read(&tmp.0).unwrap_err();
            assert!(e.to_string().contains(needle), "{e} ({needle})");
        }
    }
}
