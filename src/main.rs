//! The `forager` command line: one options struct per subcommand, each with
//! its own `exec` in `src/cmd/`.

use clap::{Parser, Subcommand};

mod cmd;

use forager::{error, output};

/// forager: check self-organised task-allocation claims (Lee, Vaughan & Kim).
///
/// Exit status: 0 success, 1 failure while running, 2 bad input, 130 interrupted.
#[derive(Debug, Parser)]
#[command(name = "forager", version, about, long_about = None, after_help = "Exit status: 0 success, 1 failure while running, 2 bad input, 130 interrupted (no output written).")]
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
    /// Estimate and fit the transition rates k_ij from simulate output.
    Calibrate(cmd::calibrate::Args),
    /// Predict rates and the equilibrium for an unseen set-up from a fitted surface.
    Predict(cmd::predict::Args),
    /// Run a grid of scenarios (every combination of --vary values).
    Sweep(cmd::sweep::Args),
    /// Join the outputs of sharded sweeps.
    Merge(cmd::merge::Args),
    /// Draw the arena at a step (Fig. 2), a sequence of frames or an animation.
    Snapshot(cmd::snapshot::Args),
    /// Run every preset, the macro monitor and the fits; write figures, claims and index.html.
    Reproduce(cmd::reproduce::Args),
    /// Draw the report figures from existing simulate output.
    Report(cmd::report::Args),
    /// Measure simulation speed and memory.
    Bench(cmd::bench::Args),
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
        Command::Calibrate(a) => cmd::calibrate::exec(a),
        Command::Predict(a) => cmd::predict::exec(a),
        Command::Sweep(a) => cmd::sweep::exec(a),
        Command::Merge(a) => cmd::merge::exec(a),
        Command::Snapshot(a) => cmd::snapshot::exec(a),
        Command::Reproduce(a) => cmd::reproduce::exec(a),
        Command::Report(a) => cmd::report::exec(a),
        Command::Bench(a) => cmd::bench::exec(a),
    };
    if let Err(err) = result {
        eprintln!("error: {}", forager::error::chain(&err));
        std::process::exit(if err.is_bad_input() { 2 } else { 1 });
    }
}
