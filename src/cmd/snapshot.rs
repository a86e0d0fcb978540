//! `forager snapshot` (being built).

use anyhow::Result;

/// Options of `forager snapshot`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager snapshot`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager snapshot is not built yet")
}
