//! Sweeps: every combination of varied values, one simulate folder per
//! point, `sweep.csv` with one row per point; shards and their merge.
//!
//! Layout of a sweep folder: `sweep.json` (the base scenario, the varied
//! keys and values, the points), `sweep.csv`, `points/pNNN/` (simulate
//! folders). With a shard `K/N` only points p with p mod N = K-1 run;
//! [`merge`] joins shards into the same bytes as the whole sweep (but for
//! each point's `summary.json` `performance` block, which is wall time).
//!
//! Without `resume` the whole folder is staged and swapped in at the end
//! (an interrupted sweep leaves the previous output or none). With `resume`
//! each point is its own unit: a point folder is staged and renamed in as
//! soon as it is complete, a point whose folder is already complete (its
//! five files present, its `scenario.toml` the one it would run, its CSV
//! files exactly what its rows rebuild) is reused, and `sweep.csv` then
//! `sweep.json` are written last, so a folder without `sweep.json` is a
//! sweep in progress that `resume` continues.

use crate::error::{bad_input, Context, Result};
use crate::output::{resumable_folder, Staged};
use crate::records::run::{self, RunTables, Summary, Timeseries};
use crate::records::sweep::{
    write_sweep, ChainStats, Point, PointStats, SweepMeta, SweepRow, SweepTable, TwoTaskStats, Vary,
};
use crate::scenario::check;
use agent_sim::{CheckedScenario, Scenario};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Parses `section.key=v1,v2,...`.
pub fn parse_vary(text: &str) -> Result<Vary> {
    let (key, values) = text
        .split_once('=')
        .ok_or_else(|| bad_input(format!("--vary {text}: expected section.key=v1,v2,...")))?;
    let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
    if values.iter().any(|v| v.is_empty()) {
        return Err(bad_input(format!("--vary {text}: empty value in the list")));
    }
    // A repeated value would run the same point twice under two names.
    if let Some((i, v)) = values.iter().enumerate().find(|(i, v)| values[..*i].contains(v)) {
        let first = values.iter().position(|x| x == v).map_or(0, |p| p + 1);
        return Err(bad_input(format!(
            "--vary {text}: value `{v}` is given twice (places {first} and {}); give each value once",
            i + 1
        )));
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

/// Every point of the grid (first varied key slowest).
pub fn grid(vary: &[Vary]) -> Vec<Point> {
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
    check(s).map_err(|e| {
        bad_input(format!(
            "sweep point {} ({}): {}",
            point.dir,
            describe(vary, point),
            crate::error::chain(&e)
        ))
    })
}

fn describe(vary: &[Vary], point: &Point) -> String {
    vary.iter().zip(&point.values).map(|(v, x)| format!("{}={x}", v.key)).collect::<Vec<_>>().join(", ")
}

/// A sweep, planned: its `sweep.json`, every point's checked scenario and
/// the points this shard runs.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// `sweep.json`.
    pub meta: SweepMeta,
    /// Every point's scenario, in point order.
    pub scenarios: Vec<CheckedScenario>,
    /// The indices of the points this run does.
    pub mine: Vec<usize>,
}

/// Most points of one sweep: the grid is refused before it is built.
pub const MAX_POINTS: u64 = 100_000;

/// Most recorded steps of one sweep, over all its points (each point's
/// repeats x (steps + 1), the budget a single simulate has).
pub const MAX_RECORDED_STEPS: u64 = agent_sim::params::MAX_RECORDED_STEPS;

/// Most robot-steps of one sweep, over all its points.
pub const MAX_ROBOT_STEPS: u64 = agent_sim::params::MAX_ROBOT_STEPS;

/// Refuses a grid of more than [`MAX_POINTS`] points before building it,
/// and one whose runs together exceed a single simulate's budgets.
fn check_budget(vary: &[Vary], scenarios: Option<&[CheckedScenario]>) -> Result<()> {
    let shape = || vary.iter().map(|v| v.values.len().to_string()).collect::<Vec<_>>().join(" x ");
    let points = vary.iter().fold(1u64, |n, v| n.saturating_mul(v.values.len() as u64));
    if points > MAX_POINTS {
        return Err(bad_input(format!(
            "--vary: {} = {points} points is more than a sweep's {MAX_POINTS}; vary fewer values",
            shape()
        )));
    }
    let Some(scenarios) = scenarios else { return Ok(()) };
    let (mut recorded, mut work) = (0u64, 0u64);
    for p in scenarios {
        let s = p.scenario();
        let repeats = u64::from(s.run.repeats);
        recorded = recorded.saturating_add(repeats.saturating_mul(s.run.steps + 1));
        work = work.saturating_add(s.swarm.robots.saturating_mul(s.run.steps).saturating_mul(repeats));
    }
    if recorded > MAX_RECORDED_STEPS {
        return Err(bad_input(format!(
            "--vary: {points} points x run.repeats x (run.steps + 1) = {recorded} recorded steps is more \
             than {MAX_RECORDED_STEPS}; vary fewer values or run fewer steps or repeats"
        )));
    }
    if work > MAX_ROBOT_STEPS {
        return Err(bad_input(format!(
            "--vary: the {points} points need {work} robot-steps, more than {MAX_ROBOT_STEPS}; \
             vary fewer values or run smaller swarms, fewer steps or repeats"
        )));
    }
    Ok(())
}

impl SweepPlan {
    /// Plans the grid over `base`; every point is checked, and the sweep's
    /// budget ([`MAX_POINTS`], [`MAX_RECORDED_STEPS`], [`MAX_ROBOT_STEPS`]),
    /// before any runs.
    pub fn new(base: &Scenario, vary: Vec<Vary>, shard: Option<&str>) -> Result<Self> {
        let share = shard.map(parse_shard).transpose()?;
        check_budget(&vary, None)?;
        let points = grid(&vary);
        let scenarios: Vec<CheckedScenario> =
            points.iter().map(|p| point_scenario(base, &vary, p)).collect::<Result<_>>()?;
        check_budget(&vary, Some(&scenarios))?;
        // One sweep.csv has one set of columns, so one number of tasks.
        // (A single entry of a list cannot change its length, so no --vary
        // changes M today; a refusal keeps the file whole if one ever does.)
        let m = scenarios.first().map_or(2, CheckedScenario::tasks);
        if let Some((p, s)) = points.iter().zip(&scenarios).find(|(_, s)| s.tasks() != m) {
            return Err(bad_input(format!(
                "sweep point {} ({}): {} tasks where {} has {m}; one sweep runs one number of tasks, \
                 sweep each arena on its own",
                p.dir,
                describe(&vary, p),
                s.tasks(),
                points[0].dir
            )));
        }
        let mine = points
            .iter()
            .filter(|p| share.is_none_or(|(k, n)| p.index % n == k - 1))
            .map(|p| p.index)
            .collect();
        let meta = SweepMeta {
            forager_version: env!("CARGO_PKG_VERSION").into(),
            base_scenario: base.to_toml_string(),
            vary,
            points,
            shard: shard.map(str::to_string),
        };
        Ok(SweepPlan { meta, scenarios, mine })
    }
}

/// Called once per point done (run or reused), from any thread.
pub type OnPoint = std::sync::Arc<dyn Fn() + Send + Sync>;

/// How a sweep runs.
#[derive(Clone, Default)]
pub struct SweepOptions {
    /// Check the model's invariants after every step of every run.
    pub check_invariants: bool,
    /// Continue the sweep in the output folder (see the module docs).
    pub resume: bool,
    /// Told of every point done (a progress bar).
    pub on_point: Option<OnPoint>,
}

impl std::fmt::Debug for SweepOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SweepOptions")
            .field("check_invariants", &self.check_invariants)
            .field("resume", &self.resume)
            .field("on_point", &self.on_point.as_ref().map(|_| "callback"))
            .finish()
    }
}

impl SweepOptions {
    fn point_done(&self) {
        if let Some(f) = &self.on_point {
            f();
        }
    }
}

/// What a sweep did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepDone {
    /// Points reused from an earlier run (`resume`).
    pub reused: usize,
    /// Points run.
    pub ran: usize,
}

/// The steady-state rate of each edge of the chain graph of a point (for
/// two tasks k_hs, k_sh): transitions over the second half divided by the
/// robot-steps spent in the task.
fn steady_rates(params: &CheckedScenario, tables: &RunTables) -> Result<Vec<Option<f64>>> {
    let obs = tables.observations()?;
    let (from, to) = macro_model::stats::steady_window(params.scenario().run.steps);
    let window = calibration::StepWindow::between_states(from as usize, to as usize);
    let graph = calibration::TaskGraph::chain(params.tasks());
    let boot = calibration::Bootstrap { replicates: 0, seed: 1 };
    let est = calibration::window_rates(&obs, &graph, window, &boot)?;
    let get = |&(i, j): &(usize, usize)| est.iter().find(|e| e.from == i && e.to == j).and_then(|e| e.value);
    Ok(graph.edges().iter().map(get).collect())
}

/// The row of `sweep.csv` for a point.
fn row(vary: &[Vary], point: &Point, params: &CheckedScenario, tables: &RunTables) -> Result<SweepRow> {
    let summary = Summary::of(params, tables, 0.0)?;
    let rates = steady_rates(params, tables)?;
    let ss = &summary.steady_state;
    eprintln!(
        "sweep {} ({}): n_storing {:.2}, cache objects {:.2}",
        point.dir,
        describe(vary, point),
        ss.n_storing.mean,
        ss.cache_objects.mean
    );
    let stats = match &ss.chain {
        None => PointStats::TwoTask(TwoTaskStats {
            n_storing_mean: ss.n_storing.mean,
            n_storing_sd: ss.n_storing.sd,
            cache_objects_mean: ss.cache_objects.mean,
            storing_fraction_mean: ss.storing_fraction.mean,
            k_hs: rates[0],
            k_sh: rates[1],
        }),
        Some(c) => PointStats::Chain(ChainStats {
            n_mean: c.n.iter().map(|v| v.mean).collect(),
            n_sd: c.n.iter().map(|v| v.sd).collect(),
            cache_objects_mean: c.caches.iter().map(|v| v.mean).collect(),
            fraction_mean: c.fractions.iter().map(|v| v.mean).collect(),
            rates,
        }),
    };
    Ok(SweepRow { point: point.index, dir: point.dir.clone(), values: point.values.clone(), stats })
}

/// Runs one point, writing its simulate folder into `dir`.
fn run_point(
    opts: &SweepOptions,
    pool: &rayon::ThreadPool,
    params: &CheckedScenario,
    dir: &Path,
) -> Result<RunTables> {
    let start = Instant::now();
    let records = pool.install(|| agent_sim::run_all(params, opts.check_invariants))?;
    let tables = RunTables::from_records(&records);
    run::write_folder(dir, params, &tables, start.elapsed().as_secs_f64())?;
    Ok(tables)
}

/// Runs the sweep `plan` into `out` on `pool`.
///
/// Points run in parallel as well as their repeats (one rayon task each,
/// nested): with few repeats per point, or more cores than repeats, no core
/// idles while points wait. Each point's output depends only on its
/// scenario, and the rows keep the points' order.
pub fn run(plan: &SweepPlan, out: &Path, pool: &rayon::ThreadPool, opts: &SweepOptions) -> Result<SweepDone> {
    if opts.resume {
        return resume(plan, out, pool, opts);
    }
    let meta = &plan.meta;
    let staged = Staged::new(out)?;
    staged.subdir("points")?;
    let rows: Vec<SweepRow> = pool.install(|| {
        use rayon::prelude::*;
        plan.mine
            .par_iter()
            .with_max_len(1)
            .map(|&i| {
                let point = &meta.points[i];
                let dir = staged.subdir(&format!("points/{}", point.dir))?;
                let tables = run_point(opts, pool, &plan.scenarios[i], &dir)?;
                let row = row(&meta.vary, point, &plan.scenarios[i], &tables);
                opts.point_done();
                row
            })
            .collect::<Result<_>>()
    })?;
    write_sweep(staged.path(), meta, &table(plan, rows))?;
    staged.commit()?;
    Ok(SweepDone { reused: 0, ran: plan.mine.len() })
}

fn table(plan: &SweepPlan, rows: Vec<SweepRow>) -> SweepTable {
    let tasks = agent_sim::task::task_names(plan.scenarios.first().map_or(2, CheckedScenario::tasks));
    SweepTable { keys: plan.meta.vary.iter().map(|v| v.key.clone()).collect(), tasks, rows }
}

/// `resume`: one staged unit per point, then the sweep files.
fn resume(plan: &SweepPlan, out: &Path, pool: &rayon::ThreadPool, opts: &SweepOptions) -> Result<SweepDone> {
    let meta = &plan.meta;
    resumable_folder(out, &["sweep.json", "sweep.csv", "points"], "a sweep")?;
    std::fs::create_dir_all(out.join("points"))
        .map_err(|e| bad_input(format!("--out {}: cannot create: {e}", out.display())))?;
    let target = |i: usize| out.join("points").join(&meta.points[i].dir);
    // The finished points, read back; the others run, in parallel as in a
    // fresh sweep, each staged and committed on its own.
    let found: Vec<Option<RunTables>> =
        plan.mine.iter().map(|&i| complete_point(&target(i), &plan.scenarios[i])).collect();
    let reused = found.iter().filter(|f| f.is_some()).count();
    let ran = found.len() - reused;
    if ran > 0 {
        // From here on the folder is a sweep in progress.
        for f in ["sweep.json", "sweep.csv"] {
            remove_if_present(&out.join(f))?;
        }
    }
    let rows: Vec<SweepRow> = pool.install(|| {
        use rayon::prelude::*;
        plan.mine
            .par_iter()
            .zip(found.into_par_iter())
            .with_max_len(1)
            .map(|(&i, found)| {
                let tables = match found {
                    Some(tables) => tables,
                    None => {
                        let staged = Staged::nested(&target(i))?;
                        let tables = run_point(opts, pool, &plan.scenarios[i], staged.path())?;
                        staged.commit()?;
                        tables
                    }
                };
                let row = row(&meta.vary, &meta.points[i], &plan.scenarios[i], &tables);
                opts.point_done();
                row
            })
            .collect::<Result<_>>()
    })?;
    // Points of another grid or shard would make the folder a mix.
    let wanted: Vec<&str> = plan.mine.iter().map(|&i| meta.points[i].dir.as_str()).collect();
    for entry in std::fs::read_dir(out.join("points"))? {
        let entry = entry?;
        if !wanted.contains(&entry.file_name().to_string_lossy().as_ref()) {
            let p = entry.path();
            if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) }
                .with_context(|| format!("removing {}", p.display()))?;
        }
    }
    write_sweep(out, meta, &table(plan, rows))?;
    Ok(SweepDone { reused, ran })
}

fn remove_if_present(p: &Path) -> Result<()> {
    match std::fs::remove_file(p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("removing {}", p.display()))
        }
        _ => Ok(()),
    }
}

/// The tables of a point whose folder `dir` is complete for `params`: every
/// simulate file present, `scenario.toml` the one it would run, and the CSV
/// files exactly what the rows they hold rebuild. `None` otherwise.
fn complete_point(dir: &Path, params: &CheckedScenario) -> Option<RunTables> {
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).ok();
    if read(run::SCENARIO)? != params.scenario().to_toml_string() {
        return None;
    }
    Summary::read(&dir.join(run::SUMMARY)).ok()?;
    let tables = RunTables::read(dir).ok()?;
    let r = &params.scenario().run;
    let whole = tables.repeats.len() == r.repeats as usize
        && tables.repeats.iter().enumerate().all(|(i, rep)| rep.repeat as usize == i)
        && tables.steps() == r.steps;
    let same = whole
        && tables.runs_csv() == read(run::RUNS)?
        && tables.transitions_csv() == read(run::TRANSITIONS)?
        && Timeseries::of(&tables).to_csv() == read(run::TIMESERIES)?;
    same.then_some(tables)
}

/// What a merge did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeDone {
    /// Points merged.
    pub points: usize,
    /// Points of the sweep that no folder held.
    pub missing: Vec<usize>,
    /// Where the merged sweep is.
    pub out: PathBuf,
}

fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)
                .with_context(|| format!("copying {}", entry.path().display()))?;
        }
    }
    Ok(())
}

/// Joins the shards in `dirs` (one sweep, any order) into `out`. Points of
/// the sweep that no folder holds are an error naming them, unless
/// `allow_partial` (then [`MergeDone::missing`] lists them).
pub fn merge(dirs: &[PathBuf], out: &Path, allow_partial: bool) -> Result<MergeDone> {
    let metas: Vec<SweepMeta> = dirs.iter().map(|d| SweepMeta::read(d)).collect::<Result<_>>()?;
    let first = &metas[0];
    for (m, d) in metas.iter().zip(dirs).skip(1) {
        if m.base_scenario != first.base_scenario || m.vary != first.vary || m.points != first.points {
            return Err(bad_input(format!(
                "{}: a different sweep from {} (base scenario or --vary differ)",
                d.display(),
                dirs[0].display()
            )));
        }
    }
    let keys: Vec<String> = first.vary.iter().map(|v| v.key.clone()).collect();
    let mut tasks: Option<Vec<String>> = None;
    // point index -> (row, source folder)
    let mut rows: BTreeMap<usize, (SweepRow, &PathBuf)> = BTreeMap::new();
    for d in dirs {
        let path = d.join(crate::records::sweep::TABLE);
        if !path.is_file() {
            return Err(bad_input(format!("{}: no sweep.csv", d.display())));
        }
        let t = SweepTable::read(&path)?;
        if t.keys != keys || tasks.as_ref().is_some_and(|m| *m != t.tasks) {
            return Err(bad_input(format!("{}: unexpected header", path.display())));
        }
        tasks.get_or_insert(t.tasks.clone());
        for r in t.rows {
            let index = r.point;
            if index >= first.points.len() {
                return Err(bad_input(format!(
                    "{}: point {index} is outside the sweep's {} points",
                    path.display(),
                    first.points.len()
                )));
            }
            if rows.insert(index, (r, d)).is_some() {
                return Err(bad_input(format!("point {index} appears in more than one folder")));
            }
        }
    }
    let missing: Vec<usize> =
        first.points.iter().map(|p| p.index).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() && !allow_partial {
        let names: Vec<&str> = missing.iter().take(10).map(|&i| first.points[i].dir.as_str()).collect();
        return Err(bad_input(format!(
            "merge: {} of {} points are in none of the folders ({}{}); merge every shard, or pass --allow-partial",
            missing.len(),
            first.points.len(),
            names.join(", "),
            if missing.len() > names.len() { ", ..." } else { "" }
        )));
    }
    let staged = Staged::new(out)?;
    let mut merged = Vec::with_capacity(rows.len());
    for (index, (row, src)) in rows {
        let point = &first.points[index];
        copy_dir(&src.join("points").join(&point.dir), &staged.path().join("points").join(&point.dir))?;
        merged.push(row);
    }
    let points = merged.len();
    let meta = SweepMeta { shard: None, ..first.clone() };
    let tasks = tasks.unwrap_or_else(|| agent_sim::task::task_names(2));
    write_sweep(staged.path(), &meta, &SweepTable { keys, tasks, rows: merged })?;
    let out = staged.commit()?;
    Ok(MergeDone { points, missing, out })
}
