//! `forager sweep`: every combination of `--vary` values, one simulate
//! output per point, and `sweep.csv` with one row per point.
//!
//! Layout of DIR: `sweep.json` (the base scenario, the varied keys and
//! values, the points), `sweep.csv`, `points/pNNN/` (the usual simulate
//! output). With `--shard K/N` only points p with p mod N = K-1 run; `forager
//! merge` joins shards into the same bytes as the whole sweep (but for each
//! point's `summary.json` `performance` block, which is wall time).
//!
//! Without `--resume` the whole folder is staged and swapped in at the end
//! (an interrupted sweep leaves the previous output or none). With
//! `--resume` each point is its own unit: a point folder is staged and
//! renamed in as soon as it is complete, a point whose folder is already
//! complete (its five files present, its `scenario.toml` the one it would
//! run, its CSV files exactly what its rows rebuild) is reused, and
//! `sweep.csv` then `sweep.json` are written last, so a folder without
//! `sweep.json` is a sweep in progress that `--resume` continues.

use crate::error::bad_input;
use crate::output::{resumable_folder, write_file_atomic, Staged};
use crate::scenario_args::{check, pool, ScenarioArgs};
use crate::simout;
use agent_sim::{CheckedScenario, Recorder, RepeatRecord, Scenario, StepStats, Task, TaskChange};
use crate::error::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `forager sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A varied key and its values, e.g. `--vary arena.harvest_outer_radius=5,7,10,15`
    /// (repeatable; the grid is every combination, the first --vary slowest).
    #[arg(long, value_name = "SECTION.KEY=V1,V2,...", required = true)]
    pub vary: Vec<String>,
    /// Run only the K-th of N shares of the points (K in 1..=N), e.g. from
    /// a Slurm job array: `--shard $SLURM_ARRAY_TASK_ID/N`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Worker threads (0 = one per core), shared by the points and their
    /// repeats. Outputs are the same for any value.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Check the model's invariants after every step of every run (food and
    /// robots conserved, thresholds in range); a violation fails the sweep.
    #[arg(long)]
    pub check_invariants: bool,
    /// Continue the sweep in --out: reuse every point whose complete output
    /// is already there, run the others, each point written as soon as it
    /// is done (without it, the folder is replaced whole at the end).
    #[arg(long)]
    pub resume: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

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

fn parse_vary(text: &str) -> Result<Vary> {
    let (key, values) = text
        .split_once('=')
        .ok_or_else(|| bad_input(format!("--vary {text}: expected section.key=v1,v2,...")))?;
    let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
    if values.iter().any(|v| v.is_empty()) {
        return Err(bad_input(format!("--vary {text}: empty value in the list")));
    }
    Ok(Vary { key: key.trim().to_string(), values })
}

/// Parses `K/N` with 1 <= K <= N.
pub fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let bad = || bad_input(format!("--shard {text}: expected K/N with whole numbers 1 <= K <= N"));
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Every point of the grid (first --vary slowest).
fn grid(vary: &[Vary]) -> Vec<Point> {
    let mut points = vec![Vec::<String>::new()];
    for v in vary {
        points = points
            .iter()
            .flat_map(|p| v.values.iter().map(move |x| [p.clone(), vec![x.clone()]].concat()))
            .collect();
    }
    points
        .into_iter()
        .enumerate()
        .map(|(index, values)| Point { index, dir: format!("p{index:03}"), values })
        .collect()
}

fn point_scenario(base: &Scenario, vary: &[Vary], point: &Point) -> Result<CheckedScenario> {
    let mut s = base.clone();
    for (v, value) in vary.iter().zip(&point.values) {
        s = s
            .with_set(&format!("{}={value}", v.key))
            .map_err(|e| bad_input(format!("--vary {}: value `{value}`: {e}", v.key)))?;
    }
    s.name = format!("{}-{}", base.name, point.dir);
    check(s).map_err(|e| bad_input(format!("sweep point {} ({}): {e:#}", point.dir, describe(vary, point))))
}

fn describe(vary: &[Vary], point: &Point) -> String {
    vary.iter().zip(&point.values).map(|(v, x)| format!("{}={x}", v.key)).collect::<Vec<_>>().join(", ")
}

/// The steady-state rates k_hs and k_sh of a point (transitions over the
/// second half divided by the robot-steps spent in the task).
fn steady_rates(params: &CheckedScenario, records: &[RepeatRecord]) -> Result<(Option<f64>, Option<f64>)> {
    let (runs, transitions) = crate::cmd::calibrate_input::from_records(records);
    let obs = calibration::Observations::new(2, &runs, &transitions)?;
    let steps = params.scenario().run.steps as usize;
    let window = calibration::StepWindow::between_states(steps / 2, steps);
    let graph = calibration::TaskGraph::complete(2);
    let boot = calibration::Bootstrap { replicates: 0, seed: 1 };
    let est = calibration::window_rates(&obs, &graph, window, &boot)?;
    let get = |i, j| est.iter().find(|e| e.from == i && e.to == j).and_then(|e| e.value);
    Ok((get(0, 1), get(1, 0)))
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// The header of `sweep.csv`.
pub fn csv_header(vary: &[Vary]) -> String {
    let keys: Vec<&str> = vary.iter().map(|v| v.key.as_str()).collect();
    format!(
        "point,dir,{},n_storing_mean,n_storing_sd,cache_objects_mean,storing_fraction_mean,k_hs,k_sh\n",
        keys.join(",")
    )
}

/// The row of `sweep.csv` for a point.
fn csv_row(
    vary: &[Vary],
    point: &Point,
    params: &CheckedScenario,
    records: &[RepeatRecord],
) -> Result<String> {
    let summary = simout::summarise(params, records, 0.0);
    let (k_hs, k_sh) = steady_rates(params, records)?;
    let ss = &summary.steady_state;
    eprintln!(
        "sweep {} ({}): n_storing {:.2}, cache objects {:.2}",
        point.dir,
        describe(vary, point),
        ss.n_storing.mean,
        ss.cache_objects.mean
    );
    Ok(format!(
        "{},{},{},{},{},{},{},{},{}\n",
        point.index,
        point.dir,
        point.values.join(","),
        ss.n_storing.mean,
        ss.n_storing.sd,
        ss.cache_objects.mean,
        ss.storing_fraction.mean,
        opt(k_hs),
        opt(k_sh)
    ))
}

/// Runs one point, writing its simulate output into `dir`.
fn run_point(
    args: &Args,
    pool: &rayon::ThreadPool,
    params: &CheckedScenario,
    dir: &Path,
) -> Result<Vec<RepeatRecord>> {
    let start = Instant::now();
    let records = pool.install(|| agent_sim::run_all(params, args.check_invariants))?;
    simout::write_all(dir, params, &records, start.elapsed().as_secs_f64())?;
    Ok(records)
}

/// Runs `forager sweep`.
pub fn exec(args: Args) -> Result<()> {
    let base = args.scenario.resolve()?;
    let vary: Vec<Vary> = args.vary.iter().map(|v| parse_vary(v)).collect::<Result<_>>()?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let points = grid(&vary);
    // Check every point before running any.
    let all: Vec<CheckedScenario> =
        points.iter().map(|p| point_scenario(&base, &vary, p)).collect::<Result<_>>()?;
    let mine: Vec<usize> =
        points.iter().filter(|p| shard.is_none_or(|(k, n)| p.index % n == k - 1)).map(|p| p.index).collect();
    let pool = pool(args.jobs)?;
    let meta = SweepMeta {
        forager_version: env!("CARGO_PKG_VERSION").into(),
        base_scenario: base.to_toml_string(),
        vary,
        points,
        shard: args.shard.clone(),
    };
    if args.resume {
        return resume(&args, &pool, &meta, &all, &mine);
    }
    let staged = Staged::new(&args.out)?;
    staged.subdir("points")?;
    let mut csv = csv_header(&meta.vary);
    // Points run in parallel as well as their repeats (one rayon task each,
    // nested): with few repeats per point, or more cores than repeats, no
    // core idles while points wait. Each point's output depends only on its
    // scenario, and the rows keep the points' order.
    let rows: Vec<String> = pool.install(|| {
        use rayon::prelude::*;
        mine.par_iter()
            .with_max_len(1)
            .map(|&i| {
                let point = &meta.points[i];
                let dir = staged.subdir(&format!("points/{}", point.dir))?;
                let records = run_point(&args, &pool, &all[i], &dir)?;
                csv_row(&meta.vary, point, &all[i], &records)
            })
            .collect::<Result<_>>()
    })?;
    rows.iter().for_each(|row| csv.push_str(row));
    write_meta(staged.path(), &meta, &csv)?;
    staged.commit()?;
    Ok(())
}

/// `forager sweep --resume`: one staged unit per point, then the sweep files.
fn resume(
    args: &Args,
    pool: &rayon::ThreadPool,
    meta: &SweepMeta,
    all: &[CheckedScenario],
    mine: &[usize],
) -> Result<()> {
    let out = &args.out;
    resumable_folder(out, &["sweep.json", "sweep.csv", "points"], "a sweep")?;
    std::fs::create_dir_all(out.join("points"))
        .map_err(|e| bad_input(format!("--out {}: cannot create: {e}", out.display())))?;
    let target = |i: usize| out.join("points").join(&meta.points[i].dir);
    // The finished points, read back; the others run, in parallel as in a
    // fresh sweep, each staged and committed on its own.
    let found: Vec<Option<Vec<RepeatRecord>>> =
        mine.iter().map(|&i| complete_point(&target(i), &all[i])).collect();
    let reused = found.iter().filter(|f| f.is_some()).count();
    let ran = found.len() - reused;
    if ran > 0 {
        // From here on the folder is a sweep in progress.
        for f in ["sweep.json", "sweep.csv"] {
            remove_if_present(&out.join(f))?;
        }
    }
    let rows: Vec<String> = pool.install(|| {
        use rayon::prelude::*;
        mine.par_iter()
            .zip(found.into_par_iter())
            .with_max_len(1)
            .map(|(&i, found)| {
                let records = match found {
                    Some(records) => records,
                    None => {
                        let staged = Staged::nested(&target(i))?;
                        let records = run_point(args, pool, &all[i], staged.path())?;
                        staged.commit()?;
                        records
                    }
                };
                csv_row(&meta.vary, &meta.points[i], &all[i], &records)
            })
            .collect::<Result<_>>()
    })?;
    let mut csv = csv_header(&meta.vary);
    rows.iter().for_each(|row| csv.push_str(row));
    // Points of another grid or shard would make the folder a mix.
    let wanted: Vec<&str> = mine.iter().map(|&i| meta.points[i].dir.as_str()).collect();
    for entry in std::fs::read_dir(out.join("points"))? {
        let entry = entry?;
        if !wanted.contains(&entry.file_name().to_string_lossy().as_ref()) {
            let p = entry.path();
            if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) }
                .with_context(|| format!("removing {}", p.display()))?;
        }
    }
    write_meta(out, meta, &csv)?;
    eprintln!("sweep --resume: {reused} points reused, {ran} run -> {}", out.display());
    Ok(())
}

fn remove_if_present(p: &Path) -> Result<()> {
    match std::fs::remove_file(p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("removing {}", p.display()))
        }
        _ => Ok(()),
    }
}

/// The records of a point whose output in `dir` is complete for `params`:
/// every simulate file present, `scenario.toml` the one it would run, and
/// the CSV files exactly what the rows they hold rebuild. `None` otherwise.
fn complete_point(dir: &Path, params: &CheckedScenario) -> Option<Vec<RepeatRecord>> {
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).ok();
    if read("scenario.toml")? != params.scenario().to_toml_string() {
        return None;
    }
    serde_json::from_str::<serde_json::Value>(&read("summary.json")?).ok()?;
    let runs = read("runs.csv")?;
    let transitions = read("transitions.csv")?;
    let records = records_from_csv(params, &runs, &transitions)?;
    let same = simout::runs_csv(&records) == runs
        && simout::transitions_csv(&records) == transitions
        && simout::timeseries_csv(&records) == read("timeseries.csv")?;
    same.then_some(records)
}

/// Rebuilds the repeat records from `runs.csv` and `transitions.csv` (the
/// counts `summary.json`, `timeseries.csv` and the rates are made of).
fn records_from_csv(params: &CheckedScenario, runs: &str, transitions: &str) -> Option<Vec<RepeatRecord>> {
    let run = &params.scenario().run;
    let fields = |line: &str| -> Option<Vec<u64>> { line.split(',').map(|x| x.parse().ok()).collect() };
    let mut records: Vec<RepeatRecord> =
        (0..run.repeats).map(|repeat| RepeatRecord { repeat, record: Recorder::default() }).collect();
    for line in runs.lines().skip(1) {
        let f = fields(line)?;
        let [repeat, step, h, s, cache, changes, deliveries] = f[..] else { return None };
        let rec = &mut records.get_mut(usize::try_from(repeat).ok()?)?.record;
        rec.series.push(StepStats {
            step,
            n_harvesting: u32::try_from(h).ok()?,
            n_storing: u32::try_from(s).ok()?,
            cache_objects: u32::try_from(cache).ok()?,
            task_changes: changes,
            nest_deliveries: deliveries,
            ..StepStats::default()
        });
    }
    let task = |i: u64| Task::parse(&i.to_string());
    for line in transitions.lines().skip(1) {
        let f = fields(line)?;
        let [repeat, step, robot, from, to] = f[..] else { return None };
        let rec = &mut records.get_mut(usize::try_from(repeat).ok()?)?.record;
        rec.transitions.push(TaskChange {
            step,
            robot: u32::try_from(robot).ok()?,
            from: task(from)?,
            to: task(to)?,
        });
    }
    let full = records.iter().all(|r| r.record.series.len() as u64 == run.steps + 1);
    full.then_some(records)
}

/// Writes `sweep.csv` then `sweep.json` into `dir`, each atomically;
/// `sweep.json` last, as it marks the folder complete.
pub fn write_meta(dir: &Path, meta: &SweepMeta, csv: &str) -> Result<()> {
    write_file_atomic(&dir.join("sweep.csv"), csv.as_bytes()).context("writing sweep.csv")?;
    write_file_atomic(&dir.join("sweep.json"), (serde_json::to_string_pretty(meta)? + "\n").as_bytes())
        .context("writing sweep.json")?;
    Ok(())
}
