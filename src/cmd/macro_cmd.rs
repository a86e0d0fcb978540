//! `forager macro`: the reaction-rate model and the Lyapunov monitor.

use anyhow::Result;

/// Options of `forager macro`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `forager macro`.
pub fn exec(_args: Args) -> Result<()> {
    anyhow::bail!("forager macro is not built yet")
}
