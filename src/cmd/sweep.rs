//! `forager sweep` (being built).

use anyhow::Result;

/// Options of `forager sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager sweep`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager sweep is not built yet")
}
