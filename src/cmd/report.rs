//! `forager report`: the figures, the claims table and `index.html` drawn
//! from existing `forager simulate` folders, preset or not
//! ([`forager::reproduce::report`]).
//!
//! Every folder gets the figures of one run (`run-<name>-*.svg`: tasks,
//! activity, micro vs macro, V(t), the arena). Each folder is named by the
//! `scenario` of its `summary.json`; a figure of the paper is drawn when
//! the scenarios it needs are present (the preset names: baseline,
//! double-both, ...) and skipped, with a line on stderr, otherwise. Claims
//! whose runs are missing are "not measured"; claims measured on a run
//! that is not the preset of its name are flagged.

use forager::Result;
use std::path::PathBuf;

/// Options of `forager report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// `forager simulate` output folders (one per scenario).
    #[arg(long = "from", value_name = "DIR", num_args = 1.., required = true)]
    pub from: Vec<PathBuf>,
    /// Output folder (created; replaced whole on success).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `forager report`.
pub fn exec(args: Args) -> Result<()> {
    let done = forager::reproduce::report(&args.from, &args.out)?;
    for s in &done.report.drawn.skipped {
        eprintln!("skipped {s}");
    }
    eprintln!("{} runs, {} -> {}", done.runs, done.tally(), done.out.display());
    Ok(())
}
