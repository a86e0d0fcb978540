//! `forager presets`: list the built-in presets (the paper's experiments,
//! then the chains, then `no-partition`), or print one as TOML.

use crate::error::bad_input;
use crate::error::Result;
use agent_sim::presets;

/// Options of `forager presets`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print this preset's scenario as TOML instead of the list.
    #[arg(long, value_name = "NAME")]
    pub show: Option<String>,
}

/// Runs `forager presets`.
pub fn exec(args: Args) -> Result<()> {
    match args.show {
        Some(name) => {
            let p = presets::get(&name).ok_or_else(|| {
                bad_input(format!("--show {name}: unknown preset; known: {}", presets::names()))
            })?;
            print!("{}", p.scenario.to_toml_string());
        }
        None => {
            // The paper's experiments, then forager's chains, then Section
            // VI's strategy without partitioning.
            for p in presets::every() {
                println!("{:<14} {}", p.name, p.description);
            }
        }
    }
    Ok(())
}
