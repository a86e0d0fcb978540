//! `forager merge` (being built).

use anyhow::Result;

/// Options of `forager merge`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager merge`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager merge is not built yet")
}
