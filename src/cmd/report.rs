//! `forager report` (being built).

use anyhow::Result;

/// Options of `forager report`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager report`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager report is not built yet")
}
