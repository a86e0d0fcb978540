//! `forager predict` (being built).

use anyhow::Result;

/// Options of `forager predict`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager predict`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager predict is not built yet")
}
