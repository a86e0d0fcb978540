//! `forager calibrate` (being built).

use anyhow::Result;

/// Options of `forager calibrate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager calibrate`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager calibrate is not built yet")
}
