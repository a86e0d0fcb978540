//! `thresholds.csv` of `forager simulate --record-thresholds K`: every
//! alive robot's response threshold (Eq 6) every K steps, from step 0, and
//! at the last step.
//!
//! The header is `repeat,step,robot,task,theta` for the paper's two tasks
//! (task = the robot's task name, theta its one threshold, for the storing
//! task). A chain of M >= 3 tasks keeps one threshold per cache ring and
//! robot: one row per robot and cache ring, the ring in an extra column
//! after the five, `repeat,step,robot,task,theta,cache` (cache k = 1..M-1
//! from the outside in; theta is the threshold for the task that picks up
//! in cache k). Rows are in repeat, step, robot, cache order.

use super::{push_f64, push_int};
use crate::error::{bad_input, Context, Result};
use agent_sim::RepeatRecord;
use std::path::Path;

/// `thresholds.csv`.
pub const THRESHOLDS: &str = "thresholds.csv";

/// Most rows `--record-thresholds` may ask for (each about 30 bytes on
/// disk and 40 in memory): 2 x 10^7, as for the recorded steps.
pub const MAX_ROWS: u64 = 20_000_000;

/// The rows recording every `every` steps of `params` would give, refused
/// (bad input naming the flag) beyond [`MAX_ROWS`].
pub fn check_budget(params: &agent_sim::CheckedScenario, every: u64) -> Result<u64> {
    let s = params.scenario();
    let per_repeat = (s.run.steps / every.max(1) + 2) * s.swarm.robots * (params.tasks() as u64 - 1);
    let rows = per_repeat.saturating_mul(u64::from(s.run.repeats));
    if rows > MAX_ROWS {
        return Err(bad_input(format!(
            "--record-thresholds {every}: would record {rows} thresholds, more than {MAX_ROWS}; use a larger K"
        )));
    }
    Ok(rows)
}

/// One row of `thresholds.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThresholdRow {
    /// The repeat.
    pub repeat: u32,
    /// The step.
    pub step: u64,
    /// The robot's index.
    pub robot: u32,
    /// The robot's task at that step, as a stage (0 harvesting .. M-1 storing).
    pub task: usize,
    /// The cache ring the threshold is for (1 for two tasks).
    pub cache: usize,
    /// theta.
    pub theta: f64,
}

/// The whole file: the task names (outer to inner) and the rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Thresholds {
    /// Task names, outer to inner.
    pub tasks: Vec<String>,
    /// The rows, in repeat, step, robot, cache order.
    pub rows: Vec<ThresholdRow>,
}

impl Thresholds {
    /// From freshly simulated repeats of a scenario of `tasks` tasks;
    /// `None` when no repeat recorded its thresholds.
    pub fn from_records(records: &[RepeatRecord], tasks: usize) -> Option<Self> {
        let mut rows = Vec::new();
        let mut any = false;
        for r in records {
            let Some(rec) = &r.thresholds else { continue };
            any = true;
            rows.extend(rec.samples.iter().map(|s| ThresholdRow {
                repeat: r.repeat,
                step: s.step,
                robot: s.robot,
                task: s.task.stage(tasks),
                cache: usize::from(s.cache),
                theta: s.theta,
            }));
        }
        any.then(|| Thresholds { tasks: agent_sim::task::task_names(tasks), rows })
    }

    /// The header for this many tasks.
    pub fn header(tasks: usize) -> &'static str {
        if tasks == 2 {
            "repeat,step,robot,task,theta"
        } else {
            "repeat,step,robot,task,theta,cache"
        }
    }

    /// `thresholds.csv`'s text (theta in Rust's shortest round-trip form).
    pub fn to_csv(&self) -> String {
        let chain = self.tasks.len() > 2;
        let mut out = String::with_capacity(32 * self.rows.len() + 64);
        out.push_str(Self::header(self.tasks.len()));
        out.push('\n');
        for r in &self.rows {
            push_int(&mut out, r.repeat);
            out.push(',');
            push_int(&mut out, r.step);
            out.push(',');
            push_int(&mut out, r.robot);
            out.push(',');
            out.push_str(&self.tasks[r.task]);
            out.push(',');
            push_f64(&mut out, r.theta);
            if chain {
                out.push(',');
                push_int(&mut out, r.cache);
            }
            out.push('\n');
        }
        out
    }

    /// Reads `thresholds.csv` at `path`. The task names tell the number of
    /// tasks with the header: two tasks without a `cache` column, a chain
    /// (every cache 1..M-1) with it; every theta finite.
    pub fn read(path: &Path) -> Result<Self> {
        let text = super::read_whole_csv(path)?;
        let mut rdr = super::csv_over(&text);
        let header = super::header_of(&mut rdr, path)?;
        let chain = match header.join(",").as_str() {
            "repeat,step,robot,task,theta" => false,
            "repeat,step,robot,task,theta,cache" => true,
            _ => {
                return Err(bad_input(format!(
                    "{}: header is not repeat,step,robot,task,theta (two tasks) or \
                     repeat,step,robot,task,theta,cache (a chain)",
                    path.display()
                )))
            }
        };
        let mut raw = Vec::new();
        for (row, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
            let line = super::whole_row(path, row, &rec, header.len())?;
            let count = |i: usize| -> Result<u64> {
                rec[i].trim().parse::<u64>().map_err(|_| {
                    bad_input(format!(
                        "{} line {line}: `{}` = `{}` is not a count; expected a whole number >= 0",
                        path.display(),
                        header[i],
                        &rec[i]
                    ))
                })
            };
            let theta = rec[4].trim().parse::<f64>().ok().filter(|t| t.is_finite()).ok_or_else(|| {
                bad_input(format!(
                    "{} line {line}: `theta` = `{}` is not a finite number",
                    path.display(),
                    &rec[4]
                ))
            })?;
            let repeat = u32::try_from(count(0)?)
                .map_err(|_| bad_input(format!("{} line {line}: `repeat` is too large", path.display())))?;
            let robot = u32::try_from(count(2)?)
                .map_err(|_| bad_input(format!("{} line {line}: `robot` is too large", path.display())))?;
            let cache = if chain { count(5)? as usize } else { 1 };
            raw.push((line, repeat, count(1)?, robot, rec[3].trim().to_string(), cache, theta));
        }
        let caches = raw.iter().map(|r| r.5).max().unwrap_or(1);
        let tasks = agent_sim::task::task_names(if chain { (caches + 1).max(3) } else { 2 });
        let mut rows = Vec::with_capacity(raw.len());
        for (line, repeat, step, robot, task, cache, theta) in raw {
            let Some(task) = tasks.iter().position(|t| *t == task) else {
                return Err(bad_input(format!(
                    "{} line {line}: `task` = `{task}` is not one of {}",
                    path.display(),
                    tasks.join(", ")
                )));
            };
            if !(1..tasks.len()).contains(&cache) {
                return Err(bad_input(format!(
                    "{} line {line}: `cache` = {cache}, expected 1..={}",
                    path.display(),
                    tasks.len() - 1
                )));
            }
            rows.push(ThresholdRow { repeat, step, robot, task, cache, theta });
        }
        Ok(Thresholds { tasks, rows })
    }

    /// Writes `thresholds.csv` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        std::fs::write(dir.join(THRESHOLDS), self.to_csv()).with_context(|| format!("writing {THRESHOLDS}"))
    }

    /// The steps recorded, ascending.
    pub fn steps(&self) -> Vec<u64> {
        let mut s: Vec<u64> = self.rows.iter().map(|r| r.step).collect();
        s.sort_unstable();
        s.dedup();
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(preset: &str, steps: u64, every: u64) -> (agent_sim::CheckedScenario, Vec<RepeatRecord>) {
        let mut sc = agent_sim::presets::get(preset).unwrap().scenario;
        sc.run.steps = steps;
        sc.run.repeats = 2;
        let p = sc.check().unwrap();
        let records = agent_sim::run_all_recording(&p, false, Some(every)).unwrap();
        (p, records)
    }

    #[test]
    fn write_read_write_gives_the_same_bytes_for_two_tasks_and_a_chain() {
        let dir = std::env::temp_dir().join(format!("forager-thresholds-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (preset, tasks, head) in [
            ("baseline", 2, "repeat,step,robot,task,theta\n"),
            ("chain-3", 3, "repeat,step,robot,task,theta,cache\n"),
        ] {
            let (p, records) = run(preset, 45, 20);
            let t = Thresholds::from_records(&records, tasks).unwrap();
            // Steps 0, 20, 40 and the last, 45; every robot, every cache.
            assert_eq!(t.steps(), [0, 20, 40, 45]);
            let robots = p.scenario().swarm.robots as usize;
            assert_eq!(t.rows.len(), 2 * 4 * robots * (tasks - 1));
            let text = t.to_csv();
            assert!(text.starts_with(head), "{preset}");
            let path = dir.join(format!("{preset}.csv"));
            std::fs::write(&path, &text).unwrap();
            let back = Thresholds::read(&path).unwrap();
            assert_eq!(back, t);
            assert_eq!(back.to_csv(), text);
            // Step 0: every robot at theta_min (Section IV-B).
            let theta_min = p.scenario().policy.theta_min;
            assert!(t.rows.iter().filter(|r| r.step == 0).all(|r| r.theta == theta_min && r.task == 0));
        }
        let path = dir.join("bad.csv");
        for (text, needle) in [
            ("repeat,step,robot,task\n0,0,0,harvesting\n", "header"),
            ("repeat,step,robot,task,theta\n0,0,0,digging,0.1\n", "`task` = `digging`"),
            ("repeat,step,robot,task,theta\n0,0,0,storing,NaN\n", "`theta`"),
            ("repeat,step,robot,task,theta\n0,x,0,storing,0.5\n", "`step` = `x`"),
        ] {
            std::fs::write(&path, text).unwrap();
            let e = Thresholds::read(&path).unwrap_err();
            assert!(e.is_bad_input() && e.to_string().contains(needle), "{e} ({needle})");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn recording_thresholds_does_not_change_the_run() {
        let (p, with) = run("baseline", 60, 7);
        let without = agent_sim::run_all(&p, false).unwrap();
        for (a, b) in with.iter().zip(&without) {
            assert_eq!(a.record, b.record);
        }
    }
}
