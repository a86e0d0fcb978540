//! `forager simulate`: the agent-based simulation, repeats in parallel.

use crate::cmd::common::ScenarioArgs;
use crate::error::Result;
use crate::output::Staged;
use forager::records::run::{write_folder, RunTables};
use forager::records::thresholds::Thresholds;
use forager::scenario::pool;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `forager simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Worker threads (0 = one per core). Outputs are the same for any value.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Check the model's invariants after every step (food and robots
    /// conserved, thresholds in range); a violation fails the run.
    #[arg(long)]
    pub check_invariants: bool,
    /// Also write thresholds.csv: every robot's threshold every K steps
    /// (and at the last step); 0 = do not record.
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub record_thresholds: u64,
    /// Output folder (created; replaced whole on success).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `forager simulate`.
pub fn exec(args: Args) -> Result<()> {
    let params = args.scenario.checked()?;
    let every = (args.record_thresholds > 0).then_some(args.record_thresholds);
    if let Some(k) = every {
        forager::records::thresholds::check_budget(&params, k)?;
    }
    let staged = Staged::new(&args.out)?;
    let start = Instant::now();
    let records =
        pool(args.jobs)?.install(|| agent_sim::run_all_recording(&params, args.check_invariants, every))?;
    let wall = start.elapsed().as_secs_f64();
    let summary = write_folder(staged.path(), &params, &RunTables::from_records(&records), wall)?;
    if let Some(t) = Thresholds::from_records(&records, params.tasks()) {
        t.write(staged.path())?;
    }
    let out = staged.commit()?;
    let ss = &summary.steady_state;
    let head = format!(
        "{}: {} repeats x {} steps in {:.2} s",
        summary.scenario, summary.repeats, summary.steps, wall
    );
    match (&ss.chain, &summary.appendix_a.chain) {
        (Some(c), Some(a)) => {
            let counts: Vec<String> = c
                .tasks
                .iter()
                .zip(&c.n)
                .zip(&a.n)
                .map(|((t, n), a)| format!("{t} {:.2} +- {:.2} ({a:.2})", n.mean, n.sd))
                .collect();
            eprintln!("{head}; steady n (chained Appendix A): {} -> {}", counts.join(", "), out.display());
        }
        _ => eprintln!(
            "{head}; steady n_storing {:.2} +- {:.2}, cache objects {:.2} +- {:.2} (Appendix A {:.2}) -> {}",
            ss.n_storing.mean,
            ss.n_storing.sd,
            ss.cache_objects.mean,
            ss.cache_objects.sd,
            summary.appendix_a.n_storing,
            out.display()
        ),
    }
    Ok(())
}
