//! `forager presets`: list the built-in presets (the paper's experiments,
//! then the chains), or print one as TOML.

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
            // The paper's experiments, then forager's chains.
            for p in presets::all().into_iter().chain(presets::chains()) {
                println!("{:<14} {}", p.name, p.description);
            }
        }
    }
    Ok(())
}
