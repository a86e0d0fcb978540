//! `forager reproduce` (being built).

use anyhow::Result;

/// Options of `forager reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager reproduce`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager reproduce is not built yet")
}
