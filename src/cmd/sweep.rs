//! `forager sweep`: every combination of `--vary` values, one simulate
//! output per point, and `sweep.csv` with one row per point (the layout and
//! `--resume` are described in [`forager::sweep`]).

use crate::cmd::common::{progress_bar, ScenarioArgs};
use forager::scenario::pool;
use forager::slurm::{emit, shard_from_env, ArrayJob};
use forager::sweep::{parse_vary, SweepOptions, SweepPlan};
use forager::{bad_input, Context, Result};
use std::path::PathBuf;
use std::sync::Arc;

/// Options of `forager sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A varied key and its values, e.g. `--vary arena.harvest_outer_radius=5,7,10,15`
    /// (repeatable; the grid is every combination, the first --vary slowest).
    #[arg(long, value_name = "SECTION.KEY=V1,V2,...", required = true)]
    pub vary: Vec<String>,
    /// Run only the K-th of N shares of the points (K in 1..=N); `slurm`
    /// takes K and N from the array job's SLURM_ARRAY_TASK_ID, _MIN and
    /// _COUNT (or _MAX).
    #[arg(long, value_name = "K/N|slurm")]
    pub shard: Option<String>,
    /// Instead of running: write DIR/sweep.sbatch (an array job of --shards
    /// tasks, each running its shard with --resume into DIR/shards/K) and
    /// DIR/merge.sbatch (merging them into --out), and print how to submit them.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["shard", "resume"], requires = "shards")]
    pub emit_slurm: Option<PathBuf>,
    /// Array tasks of --emit-slurm.
    #[arg(long, value_name = "N", requires = "emit_slurm")]
    pub shards: Option<usize>,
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

/// Runs `forager sweep`.
pub fn exec(args: Args) -> Result<()> {
    let base = args.scenario.resolve()?;
    let vary = args.vary.iter().map(|v| parse_vary(v)).collect::<Result<_>>()?;
    let shard = match args.shard.as_deref() {
        Some("slurm") => Some(shard_from_env(|k| std::env::var(k).ok())?),
        other => other.map(str::to_string),
    };
    let plan = SweepPlan::new(&base, vary, shard.as_deref())?;
    if let Some(dir) = &args.emit_slurm {
        return emit_slurm(&args, dir);
    }
    let bar = progress_bar(plan.mine.len() as u64, "sweep");
    let tick = bar.clone();
    let opts = SweepOptions {
        check_invariants: args.check_invariants,
        resume: args.resume,
        on_point: Some(Arc::new(move || tick.inc(1))),
    };
    let done = forager::sweep::run(&plan, &args.out, &pool(args.jobs)?, &opts)?;
    bar.finish_and_clear();
    if args.resume {
        eprintln!(
            "sweep --resume: {} points reused, {} run -> {}",
            done.reused,
            done.ran,
            args.out.display()
        );
    }
    Ok(())
}

/// `--emit-slurm DIR --shards N`: the batch scripts, with this sweep's own
/// flags replayed for every task.
fn emit_slurm(args: &Args, dir: &std::path::Path) -> Result<()> {
    let s = &args.scenario;
    let mut sweep_args = Vec::new();
    if let Some(p) = &s.preset {
        sweep_args.extend(["--preset".to_string(), p.clone()]);
    }
    if let Some(f) = &s.scenario {
        let f =
            std::fs::canonicalize(f).map_err(|e| bad_input(format!("--scenario {}: {e}", f.display())))?;
        sweep_args.extend(["--scenario".to_string(), f.display().to_string()]);
    }
    for a in &s.set {
        sweep_args.extend(["--set".to_string(), a.clone()]);
    }
    for (flag, v) in [("--repeats", s.repeats.map(u64::from)), ("--steps", s.steps), ("--seed", s.seed)] {
        if let Some(v) = v {
            sweep_args.extend([flag.to_string(), v.to_string()]);
        }
    }
    for v in &args.vary {
        sweep_args.extend(["--vary".to_string(), v.clone()]);
    }
    if args.check_invariants {
        sweep_args.push("--check-invariants".into());
    }
    let job = ArrayJob {
        forager: std::env::current_exe().context("locating the forager binary")?,
        sweep_args,
        shards: args.shards.unwrap_or(0),
        cpus_per_task: if args.jobs == 0 { 1 } else { args.jobs },
        out: args.out.clone(),
    };
    let e = emit(dir, &job)?;
    eprintln!("wrote {} and {}; submit with:", e.sweep.display(), e.merge.display());
    println!(
        "{}
{}",
        e.submit[0], e.submit[1]
    );
    Ok(())
}
