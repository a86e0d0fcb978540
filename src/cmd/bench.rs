//! `forager bench`: simulation speed and memory, as JSON on stdout.

use forager::bench::{ceiling, median_round, one_run, paper_set, preset_run, BenchOptions};
use forager::{bad_input, Result};

/// Options of `forager bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Robots N (and as many food items).
    #[arg(long, default_value_t = 50)]
    pub robots: u64,
    /// Steps to simulate (after one warm-up step).
    #[arg(long, default_value_t = 2000)]
    pub steps: u64,
    /// Grow every arena radius with sqrt(N/50), so each robot sees about as
    /// much as in the paper (the scaling experiment).
    #[arg(long)]
    pub density_preserving: bool,
    /// Worker threads for the step's plan phase (0 = one per core).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Instead: time the paper's whole experiment set (every preset, its
    /// repeats and steps), repeats in parallel on --jobs threads.
    #[arg(long)]
    pub paper: bool,
    /// Instead: time one repeat of this preset as it is (its robots and
    /// arena; --robots and --density-preserving do not apply), --steps steps.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["paper", "robots", "density_preserving"])]
    pub preset: Option<String>,
    /// Instead: run --jobs one-thread copies of the repeat chosen (--robots
    /// or --preset) that share nothing, one alone and then all at once; the
    /// speed-up of all at once over one alone is the most that --jobs
    /// threads can give on this machine ("ceiling" in the JSON); then the
    /// repeat on one pool of --jobs threads, the stepper's own speed-up
    /// ("stepper_speedup").
    #[arg(long, conflicts_with = "paper")]
    pub ceiling: bool,
    /// Measure this many times and report the round with the median time,
    /// every round's figure beside it (a shared machine is noisy).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub rounds: u32,
}

/// Runs `forager bench`.
pub fn exec(args: Args) -> Result<()> {
    if args.steps == 0 {
        return Err(bad_input("--steps: must be at least 1"));
    }
    let opts = BenchOptions {
        robots: args.robots,
        steps: args.steps,
        density_preserving: args.density_preserving,
        jobs: args.jobs,
    };
    let report = match (&args.preset, args.paper) {
        _ if args.ceiling => ceiling(args.preset.as_deref(), &opts, args.rounds)?,
        (Some(name), _) => median_round(args.rounds, || preset_run(name, &opts))?,
        (None, true) => median_round(args.rounds, || paper_set(&opts))?,
        (None, false) => median_round(args.rounds, || one_run(&opts))?,
    };
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
