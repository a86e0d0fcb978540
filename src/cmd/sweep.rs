//! `forager sweep`: every combination of `--vary` values, one simulate
//! output per point, and `sweep.csv` with one row per point.
//!
//! Layout of DIR: `sweep.json` (the base scenario, the varied keys and
//! values, the points), `sweep.csv`, `points/pNNN/` (the usual simulate
//! output). With `--shard K/N` only points p with p mod N = K-1 run; `forager
//! merge` joins shards into the same bytes as the whole sweep (but for each
//! point's `summary.json` `performance` block, which is wall time).

use crate::error::bad_input;
use crate::output::Staged;
use crate::scenario_args::{check, pool, ScenarioArgs};
use crate::simout;
use agent_sim::{CheckedScenario, RepeatRecord, Scenario};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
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
    /// Worker threads (0 = one per core). Outputs are the same for any value.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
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

/// Runs `forager sweep`.
pub fn exec(args: Args) -> Result<()> {
    let base = args.scenario.resolve()?;
    let vary: Vec<Vary> = args.vary.iter().map(|v| parse_vary(v)).collect::<Result<_>>()?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let points = grid(&vary);
    // Check every point before running any.
    let all: Vec<CheckedScenario> =
        points.iter().map(|p| point_scenario(&base, &vary, p)).collect::<Result<_>>()?;
    let staged = Staged::new(&args.out)?;
    std::fs::create_dir_all(staged.path().join("points"))?;
    let pool = pool(args.jobs)?;
    let mut csv = csv_header(&vary);
    for (point, params) in points.iter().zip(&all) {
        if let Some((k, n)) = shard {
            if point.index % n != k - 1 {
                continue;
            }
        }
        let start = Instant::now();
        let records = pool.install(|| agent_sim::run_all(params, false))?;
        let wall = start.elapsed().as_secs_f64();
        let dir = staged.path().join("points").join(&point.dir);
        std::fs::create_dir_all(&dir)?;
        let summary = simout::write_all(&dir, params, &records, wall)?;
        let (k_hs, k_sh) = steady_rates(params, &records)?;
        let ss = &summary.steady_state;
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{}",
            point.index,
            point.dir,
            point.values.join(","),
            ss.n_storing.mean,
            ss.n_storing.sd,
            ss.cache_objects.mean,
            ss.storing_fraction.mean,
            opt(k_hs),
            opt(k_sh)
        )?;
        eprintln!(
            "sweep {} ({}): n_storing {:.2}, cache objects {:.2}",
            point.dir,
            describe(&vary, point),
            ss.n_storing.mean,
            ss.cache_objects.mean
        );
    }
    let meta = SweepMeta {
        forager_version: env!("CARGO_PKG_VERSION").into(),
        base_scenario: base.to_toml_string(),
        vary,
        points,
        shard: args.shard.clone(),
    };
    write_meta(staged.path(), &meta, &csv)?;
    staged.commit()?;
    Ok(())
}

/// Writes `sweep.json` and `sweep.csv` into `dir`.
pub fn write_meta(dir: &Path, meta: &SweepMeta, csv: &str) -> Result<()> {
    std::fs::write(dir.join("sweep.json"), serde_json::to_string_pretty(meta)? + "\n")?;
    std::fs::write(dir.join("sweep.csv"), csv).context("writing sweep.csv")?;
    Ok(())
}
