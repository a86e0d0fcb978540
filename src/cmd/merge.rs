//! `forager merge DIR... [--out OUT]`: joins the outputs of sharded sweeps.

use forager::Result;
use std::path::PathBuf;

/// Options of `forager merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Sweep output folders (shards of one sweep, in any order).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output folder of the merged sweep.
    #[arg(long, default_value = "merged")]
    pub out: PathBuf,
    /// Merge even when some points of the sweep are in none of the folders
    /// (without it, that is an error naming them).
    #[arg(long)]
    pub allow_partial: bool,
}

/// Runs `forager merge`.
pub fn exec(args: Args) -> Result<()> {
    let done = forager::sweep::merge(&args.dirs, &args.out, args.allow_partial)?;
    let total = done.points + done.missing.len();
    if let Some(first) = done.missing.first() {
        eprintln!(
            "warning: {} of {total} points missing (e.g. point {first}); the merge is partial",
            done.missing.len()
        );
    }
    eprintln!("merged {} points from {} folders -> {}", done.points, args.dirs.len(), done.out.display());
    Ok(())
}
