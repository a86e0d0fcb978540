//! `forager report`: the figures, the claims table and `index.html` of
//! `forager reproduce`, drawn from existing `forager simulate` folders.
//!
//! Each folder is named by the `scenario` of its `summary.json`; a figure
//! is drawn when the scenarios it needs are present (the preset names:
//! baseline, double-both, ...) and skipped, with a line on stderr,
//! otherwise. Claims whose runs are missing are "not measured".

use super::reproduce::data::RunData;
use super::reproduce::figures::Runs;
use super::reproduce::{build_report, intro, write_report};
use crate::error::bad_input;
use crate::error::Result;
use crate::output::Staged;
use indicatif::ProgressBar;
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
    let mut runs = Runs::new();
    for dir in &args.from {
        let run = RunData::from_folder(dir)?;
        if let Some(other) = runs.get(&run.name) {
            return Err(bad_input(format!(
                "--from {}: scenario `{}` is already given ({} repeats); give each scenario once",
                dir.display(),
                run.name,
                other.repeats.len()
            )));
        }
        runs.insert(run.name.clone(), run);
    }
    let staged = Staged::new(&args.out)?;
    let report = build_report(&runs, &ProgressBar::hidden())?;
    write_report(staged.path(), &report, &runs, intro(&runs, false, &report.drawn.skipped))?;
    let out = staged.commit()?;
    for s in &report.drawn.skipped {
        eprintln!("skipped {s}");
    }
    let (h, d, n) = report.claims.counts();
    eprintln!(
        "{} runs, {} figures, claims: {h} hold, {d} do not hold, {n} not measured -> {}",
        runs.len(),
        report.drawn.figures.len(),
        out.display()
    );
    Ok(())
}
