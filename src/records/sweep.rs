//! The `forager sweep` folder's own files: `sweep.json` ([`SweepMeta`]) and
//! `sweep.csv` ([`SweepTable`]), each with one writer and one reader. The
//! points' folders are simulate folders ([`super::run`]).

use crate::error::{bad_input, Context, Result};
use crate::output::write_file_atomic;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// `sweep.json`.
pub const META: &str = "sweep.json";
/// `sweep.csv`.
pub const TABLE: &str = "sweep.csv";

/// One varied key and its values, as given.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Vary {
    /// `section.key`.
    pub key: String,
    /// The values, as written on the command line.
    pub values: Vec<String>,
}

/// One point of the grid.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Point {
    /// Index in the whole grid.
    pub index: usize,
    /// Sub-folder under `points/`.
    pub dir: String,
    /// The value of each varied key, in --vary order.
    pub values: Vec<String>,
}

/// `sweep.json`: everything needed to re-run or merge the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// forager version that wrote it.
    pub forager_version: String,
    /// The resolved base scenario as TOML.
    pub base_scenario: String,
    /// The varied keys.
    pub vary: Vec<Vary>,
    /// Every point of the grid.
    pub points: Vec<Point>,
    /// `K/N` for a shard, absent for a whole (or merged) sweep.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub shard: Option<String>,
}

impl SweepMeta {
    /// `sweep.json`'s text.
    pub fn to_json(&self) -> Result<String> {
        super::json_text(self)
    }

    /// Reads `dir/sweep.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(META);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            bad_input(format!("{}: not a sweep output folder (no sweep.json: {e})", dir.display()))
        })?;
        serde_json::from_str(&text).map_err(|e| bad_input(format!("{}: malformed: {e}", path.display())))
    }
}

/// The columns of `sweep.csv` after the varied keys (two tasks).
pub const TAIL: [&str; 6] =
    ["n_storing_mean", "n_storing_sd", "cache_objects_mean", "storing_fraction_mean", "k_hs", "k_sh"];

/// The columns of a chain's `sweep.csv` after the varied keys, for the tasks
/// `tasks` (outer to inner): `n_<task>_mean,n_<task>_sd` for each task,
/// `cache_<k>_objects_mean` for k = 1..M-1, `<task>_fraction_mean` for each
/// task, then the steady-state rate of each edge of the chain graph (in
/// `TaskGraph::chain` order, named as in `rates.json`).
pub fn chain_tail(tasks: &[String]) -> Vec<String> {
    let mut tail: Vec<String> =
        tasks.iter().flat_map(|t| [format!("n_{t}_mean"), format!("n_{t}_sd")]).collect();
    tail.extend((1..tasks.len()).map(|k| format!("cache_{k}_objects_mean")));
    tail.extend(tasks.iter().map(|t| format!("{t}_fraction_mean")));
    let graph = calibration::TaskGraph::chain(tasks.len());
    tail.extend(graph.edges().iter().map(|&(i, j)| super::rates::edge_label(tasks, i, j)));
    tail
}

/// The columns after the varied keys for `tasks`: [`TAIL`] for two tasks,
/// else [`chain_tail`].
pub fn tail(tasks: &[String]) -> Vec<String> {
    if tasks.len() == 2 {
        TAIL.iter().map(|c| c.to_string()).collect()
    } else {
        chain_tail(tasks)
    }
}

/// A two-task point's steady state and steady-state rates.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoTaskStats {
    /// Steady n_storing, mean across repeats.
    pub n_storing_mean: f64,
    /// Its sd across repeats.
    pub n_storing_sd: f64,
    /// Steady cache objects, mean.
    pub cache_objects_mean: f64,
    /// Steady storing fraction, mean.
    pub storing_fraction_mean: f64,
    /// Steady-state k_hs (none without exposure).
    pub k_hs: Option<f64>,
    /// Steady-state k_sh.
    pub k_sh: Option<f64>,
}

/// A chain point's steady state and steady-state rates (see [`chain_tail`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainStats {
    /// Steady robots per task, mean across repeats, outer to inner.
    pub n_mean: Vec<f64>,
    /// Their sd across repeats.
    pub n_sd: Vec<f64>,
    /// Steady items lying in each cache ring, mean, `cache_1` first.
    pub cache_objects_mean: Vec<f64>,
    /// Steady fraction of the robots in each task, mean.
    pub fraction_mean: Vec<f64>,
    /// Steady-state rate of each chain edge (none without exposure).
    pub rates: Vec<Option<f64>>,
}

/// A point's numbers, as the sweep's number of tasks has them.
#[derive(Debug, Clone, PartialEq)]
pub enum PointStats {
    /// Two tasks: [`TAIL`].
    TwoTask(TwoTaskStats),
    /// A chain of M >= 3 tasks: [`chain_tail`].
    Chain(ChainStats),
}

/// One row of `sweep.csv`: a point's steady state and steady-state rates.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The point's index in the grid.
    pub point: usize,
    /// Its folder under `points/`.
    pub dir: String,
    /// The varied keys' values, as given.
    pub values: Vec<String>,
    /// Its numbers.
    pub stats: PointStats,
}

/// `sweep.csv`: `point,dir,<section.key>...,` then [`tail`] of its tasks.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The varied keys, in --vary order.
    pub keys: Vec<String>,
    /// The tasks of every point, outer to inner (one sweep has one M).
    pub tasks: Vec<String>,
    /// The rows, in point order.
    pub rows: Vec<SweepRow>,
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

impl PointStats {
    /// The cells after the varied keys, as text.
    fn cells(&self) -> Vec<String> {
        match self {
            PointStats::TwoTask(t) => vec![
                t.n_storing_mean.to_string(),
                t.n_storing_sd.to_string(),
                t.cache_objects_mean.to_string(),
                t.storing_fraction_mean.to_string(),
                opt(t.k_hs),
                opt(t.k_sh),
            ],
            PointStats::Chain(c) => {
                let mut out: Vec<String> =
                    c.n_mean.iter().zip(&c.n_sd).flat_map(|(m, s)| [m.to_string(), s.to_string()]).collect();
                out.extend(c.cache_objects_mean.iter().chain(&c.fraction_mean).map(f64::to_string));
                out.extend(c.rates.iter().map(|&r| opt(r)));
                out
            }
        }
    }

    /// The steady-state rate of each chain edge, in `TaskGraph::chain`
    /// order (two tasks: `k_hs`, `k_sh`); none without exposure.
    pub fn steady_rates(&self) -> Vec<Option<f64>> {
        match self {
            PointStats::TwoTask(t) => vec![t.k_hs, t.k_sh],
            PointStats::Chain(c) => c.rates.clone(),
        }
    }

    /// The steady fraction of each task, outer to inner (two tasks:
    /// `1 - storing_fraction_mean`, `storing_fraction_mean`).
    pub fn fractions(&self) -> Vec<f64> {
        match self {
            PointStats::TwoTask(t) => vec![1.0 - t.storing_fraction_mean, t.storing_fraction_mean],
            PointStats::Chain(c) => c.fraction_mean.clone(),
        }
    }

    /// The number of tasks these numbers are for.
    pub fn tasks(&self) -> usize {
        match self {
            PointStats::TwoTask(_) => 2,
            PointStats::Chain(c) => c.n_mean.len(),
        }
    }
}

impl SweepRow {
    /// The row's line of `sweep.csv` (with its newline).
    pub fn to_line(&self) -> String {
        let mut out = format!("{},{},", self.point, self.dir);
        out.push_str(&self.values.join(","));
        let _ = writeln!(out, ",{}", self.stats.cells().join(","));
        out
    }
}

impl SweepTable {
    /// The header line of `sweep.csv` for `keys` and `tasks` (with its newline).
    pub fn header(keys: &[String], tasks: &[String]) -> String {
        format!("point,dir,{},{}\n", keys.join(","), tail(tasks).join(","))
    }

    /// `sweep.csv`'s text.
    pub fn to_csv(&self) -> String {
        let mut out = Self::header(&self.keys, &self.tasks);
        self.rows.iter().for_each(|r| out.push_str(&r.to_line()));
        out
    }

    /// Reads `sweep.csv` at `path`: the header `point,dir,<section.key>...,`
    /// then [`tail`] of two tasks or of a chain, a number in every numeric
    /// cell (the rates may be empty).
    pub fn read(path: &Path) -> Result<Self> {
        let text = super::read_whole_csv(path)?;
        let mut rd = csv::Reader::from_reader(text.as_bytes());
        let header: Vec<String> = rd
            .headers()
            .map_err(|e| bad_input(format!("{}: {e}", path.display())))?
            .iter()
            .map(str::to_string)
            .collect();
        // The varied keys are section.key (a dot), the columns after them are not.
        let tail_at = header.iter().skip(2).position(|c| !c.contains('.')).map(|p| p + 2);
        let expected = || format!("{} (two tasks) or a chain's columns", TAIL.join(","));
        let (keys, tasks) = match tail_at {
            Some(t) if header.len() >= 2 && header[0] == "point" && header[1] == "dir" && t > 2 => {
                let rest = &header[t..];
                let tasks = (2..=agent_sim::task::MAX_TASKS)
                    .map(agent_sim::task::task_names)
                    .find(|tasks| tail(tasks) == rest);
                match tasks {
                    Some(tasks) => (header[2..t].to_vec(), tasks),
                    None => {
                        return Err(bad_input(format!(
                            "{}: columns after the keys must be {}",
                            path.display(),
                            expected()
                        )))
                    }
                }
            }
            _ => {
                return Err(bad_input(format!(
                    "{}: header must be point,dir,<section.key>...,{}",
                    path.display(),
                    expected()
                )))
            }
        };
        let m = tasks.len();
        let mut rows = Vec::new();
        for rec in rd.records() {
            let rec = rec.map_err(|e| bad_input(format!("{}: {e} (truncated file?)", path.display())))?;
            let line = rec.position().map_or(0, |p| p.line());
            let cell = |i: usize| rec.get(i).unwrap_or("").trim();
            let number = |i: usize| -> Result<f64> {
                cell(i).parse::<f64>().map_err(|_| {
                    bad_input(format!(
                        "{} line {line}: {} = `{}` is not a valid number",
                        path.display(),
                        header[i],
                        cell(i)
                    ))
                })
            };
            let maybe = |i: usize| -> Result<Option<f64>> {
                if cell(i).is_empty() {
                    Ok(None)
                } else {
                    number(i).map(Some)
                }
            };
            let t = 2 + keys.len();
            let numbers = |from: usize, n: usize| (from..from + n).map(number).collect::<Result<Vec<f64>>>();
            let stats = if m == 2 {
                PointStats::TwoTask(TwoTaskStats {
                    n_storing_mean: number(t)?,
                    n_storing_sd: number(t + 1)?,
                    cache_objects_mean: number(t + 2)?,
                    storing_fraction_mean: number(t + 3)?,
                    k_hs: maybe(t + 4)?,
                    k_sh: maybe(t + 5)?,
                })
            } else {
                let n = numbers(t, 2 * m)?;
                let at = t + 2 * m;
                PointStats::Chain(ChainStats {
                    n_mean: n.iter().step_by(2).copied().collect(),
                    n_sd: n.iter().skip(1).step_by(2).copied().collect(),
                    cache_objects_mean: numbers(at, m - 1)?,
                    fraction_mean: numbers(at + m - 1, m)?,
                    rates: (at + 2 * m - 1..at + 4 * m - 3).map(maybe).collect::<Result<_>>()?,
                })
            };
            rows.push(SweepRow {
                point: cell(0).parse().map_err(|_| {
                    bad_input(format!(
                        "{} line {line}: point = `{}` is not a point index",
                        path.display(),
                        cell(0)
                    ))
                })?,
                dir: cell(1).to_string(),
                values: (2..t).map(|i| cell(i).to_string()).collect(),
                stats,
            });
        }
        Ok(SweepTable { keys, tasks, rows })
    }
}

/// Writes `sweep.csv` then `sweep.json` into `dir`, each atomically;
/// `sweep.json` last, as it marks the folder complete.
pub fn write_sweep(dir: &Path, meta: &SweepMeta, table: &SweepTable) -> Result<()> {
    write_file_atomic(&dir.join(TABLE), table.to_csv().as_bytes()).context("writing sweep.csv")?;
    write_file_atomic(&dir.join(META), meta.to_json()?.as_bytes()).context("writing sweep.json")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(clippy::too_many_arguments)]
    fn two_task_row(
        point: usize,
        values: Vec<String>,
        n_storing_mean: f64,
        n_storing_sd: f64,
        cache_objects_mean: f64,
        storing_fraction_mean: f64,
        k_hs: Option<f64>,
        k_sh: Option<f64>,
    ) -> SweepRow {
        let stats = TwoTaskStats {
            n_storing_mean,
            n_storing_sd,
            cache_objects_mean,
            storing_fraction_mean,
            k_hs,
            k_sh,
        };
        SweepRow { point, dir: format!("p{point:03}"), values, stats: PointStats::TwoTask(stats) }
    }

    #[test]
    fn a_chain_table_round_trips_and_names_every_task_cache_and_edge() {
        let dir = std::env::temp_dir().join(format!("forager-sweep-chain-records-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let tasks = agent_sim::task::task_names(3);
        let stats = ChainStats {
            n_mean: vec![53.25, 23.5, 1.0 / 3.0],
            n_sd: vec![0.4, 0.25, 0.0],
            cache_objects_mean: vec![30.5, 28.0],
            fraction_mean: vec![0.5325, 0.235, 0.2325],
            rates: vec![Some(0.01), None, Some(0.0125), Some(1e-9)],
        };
        let row = SweepRow {
            point: 0,
            dir: "p000".into(),
            values: vec!["9".into()],
            stats: PointStats::Chain(stats),
        };
        let table = SweepTable { keys: vec!["arena.ring_radii.3".into()], tasks, rows: vec![row] };
        let path = dir.join(TABLE);
        std::fs::write(&path, table.to_csv()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text.lines().next().unwrap(),
            "point,dir,arena.ring_radii.3,n_harvesting_mean,n_harvesting_sd,n_relay_1_mean,n_relay_1_sd,\
             n_storing_mean,n_storing_sd,cache_1_objects_mean,cache_2_objects_mean,harvesting_fraction_mean,\
             relay_1_fraction_mean,storing_fraction_mean,k_hr,k_rh,k_rs,k_sr"
        );
        assert_eq!(text.lines().nth(1).unwrap(), "0,p000,9,53.25,0.4,23.5,0.25,0.3333333333333333,0,30.5,28,0.5325,0.235,0.2325,0.01,,0.0125,0.000000001");
        let read = SweepTable::read(&path).unwrap();
        assert_eq!(read, table);
        assert_eq!(read.to_csv(), text);
        // A chain's columns for the wrong M are refused.
        std::fs::write(&path, text.replace(",k_sr", ",k_xx")).unwrap();
        let e = SweepTable::read(&path).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("columns after the keys"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        let dir = std::env::temp_dir().join(format!("forager-sweep-records-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let table = SweepTable {
            keys: vec!["arena.harvest_outer_radius".into(), "swarm.storing_speed_factor".into()],
            tasks: vec!["harvesting".into(), "storing".into()],
            rows: vec![
                two_task_row(
                    0,
                    vec!["5".into(), "0.5".into()],
                    13.771428571428572,
                    0.1,
                    20.5,
                    0.2754,
                    Some(0.00123),
                    None,
                ),
                two_task_row(
                    1,
                    vec!["7".into(), "1".into()],
                    1.0 / 3.0,
                    0.0,
                    2.0,
                    0.1,
                    Some(1e-7),
                    Some(0.25),
                ),
            ],
        };
        let meta = SweepMeta {
            forager_version: "0.1.0".into(),
            base_scenario: "name = \"baseline\"\n".into(),
            vary: vec![Vary { key: table.keys[0].clone(), values: vec!["5".into(), "7".into()] }],
            points: vec![Point { index: 0, dir: "p000".into(), values: vec!["5".into()] }],
            shard: Some("1/2".into()),
        };
        write_sweep(&dir, &meta, &table).unwrap();
        let csv = std::fs::read_to_string(dir.join(TABLE)).unwrap();
        let read = SweepTable::read(&dir.join(TABLE)).unwrap();
        assert_eq!(read, table);
        assert_eq!(read.to_csv(), csv);
        assert_eq!(SweepMeta::read(&dir).unwrap(), meta);
        assert_eq!(
            SweepMeta::read(&dir).unwrap().to_json().unwrap(),
            std::fs::read_to_string(dir.join(META)).unwrap()
        );
        std::fs::write(dir.join(TABLE), csv.replace("0.25", "x")).unwrap();
        let e = SweepTable::read(&dir.join(TABLE)).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("k_sh"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
