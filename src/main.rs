//! The `forager` command line: one options struct per subcommand, each with
//! its own `exec` in `src/cmd/`.

use clap::{Parser, Subcommand};

mod cmd;
mod error;
mod output;
mod scenario_args;
mod simout;

/// forager: check self-organised task-allocation claims (Lee, Vaughan & Kim).
///
/// Exit status: 0 success, 1 failure while running, 2 bad input.
#[derive(Debug, Parser)]
#[command(name = "forager", version, about, long_about = None, after_help = "Exit status: 0 success, 1 failure while running, 2 bad input.")]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the agent-based foraging simulation (repeats in parallel).
    Simulate(cmd::simulate::Args),
    /// List the built-in presets, or print one as TOML.
    Presets(cmd::presets::Args),
    /// Run the macroscopic model dx/dt = Kx and the Lyapunov monitor.
    Macro(cmd::macro_cmd::Args),
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            e.print().ok();
            std::process::exit(code);
        }
    };
    let result = match cli.command {
        Command::Simulate(a) => cmd::simulate::exec(a),
        Command::Presets(a) => cmd::presets::exec(a),
        Command::Macro(a) => cmd::macro_cmd::exec(a),
    };
    if let Err(err) = result {
        eprintln!("error: {err:#}");
        std::process::exit(error::exit_code(&err));
    }
}
