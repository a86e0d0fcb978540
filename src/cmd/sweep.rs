//! `forager sweep`: every combination of `--vary` values, one simulate
//! output per point, and `sweep.csv` with one row per point (the layout and
//! `--resume` are described in [`forager::sweep`]).

use crate::cmd::common::ScenarioArgs;
use forager::scenario::pool;
use forager::sweep::{parse_vary, SweepOptions, SweepPlan};
use forager::Result;
use std::path::PathBuf;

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

/// Runs `forager sweep`.
pub fn exec(args: Args) -> Result<()> {
    let base = args.scenario.resolve()?;
    let vary = args.vary.iter().map(|v| parse_vary(v)).collect::<Result<_>>()?;
    let plan = SweepPlan::new(&base, vary, args.shard.as_deref())?;
    let opts = SweepOptions { check_invariants: args.check_invariants, resume: args.resume };
    let done = forager::sweep::run(&plan, &args.out, &pool(args.jobs)?, &opts)?;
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
