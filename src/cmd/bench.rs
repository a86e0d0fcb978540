//! `forager bench` (being built).

use anyhow::Result;

/// Options of `forager bench`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager bench`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager bench is not built yet")
}
