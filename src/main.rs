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

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::Parser;

    /// Every subcommand's command lines through clap alone: the valid ones
    /// parse, the invalid ones are refused before any work (nextest's
    /// `dispatch` tests). Checks of values (ranges, files) are the
    /// libraries' and are tested there and in tests/cli.
    #[test]
    fn every_subcommand_parses_its_valid_lines_and_refuses_the_invalid() {
        let ok: &[&str] = &[
            "simulate --preset baseline --out o",
            "simulate --preset baseline --record-thresholds 50 --out o",
            "simulate --scenario s.toml --set swarm.robots=10 --set arena.harvest_outer_radius=7 --repeats 2 --steps 10 --seed 3 --jobs 2 --check-invariants --out o",
            "presets",
            "presets --show baseline",
            "macro --k -0.1,0.2;0.1,-0.2 --x0 1,0 --t-end 10 --out o",
            "macro --rates r.json --x0 1,0 --t-end 10 --dt 0.5 --target 0.6,0.4 --epsilon 1e-3 --tolerance auto --out o",
            "macro --from sim --window 5 --noise-z 2 --out o",
            "macro --rates-timeseries t.csv --rate-column step --time-model exact --out o",
            "macro --feedback r.json --out o",
            "calibrate --from a --out o",
            "calibrate --from a --from b --detailed-balance --xbar micro --bootstrap 10 --seed 2 --out o",
            "calibrate --from s --surface --no-monotone --out m.json",
            "predict --model m.json --set arena.harvest_outer_radius=12",
            "sweep --preset baseline --vary swarm.robots=10,20 --out o",
            "sweep --preset baseline --vary swarm.robots=10,20 --vary arena.harvest_outer_radius=5,7 --shard 1/2 --jobs 1 --check-invariants --resume --out o",
            "sweep --preset baseline --vary swarm.robots=10,20 --shard slurm --resume --out o",
            "sweep --preset baseline --vary swarm.robots=10,20 --emit-slurm job --shards 4 --out o",
            "merge a b",
            "merge a b --out m --allow-partial",
            "snapshot --preset baseline --out run.svg",
            "snapshot --preset baseline --step 100 --every 10 --animate --repeat 1 --frame-seconds 0.2 --size 400 --out run.svg",
            "reproduce --out r",
            "reproduce --quick --repeats 2 --jobs 1 --resume --out r",
            "report --from a b --out r",
            "bench",
            "bench --robots 1000 --steps 20 --density-preserving --jobs 2",
            "bench --paper --jobs 2",
            "bench --preset chain-3 --steps 20",
        ];
        for line in ok {
            let args = std::iter::once("forager").chain(line.split(' '));
            if let Err(e) = Cli::try_parse_from(args) {
                panic!("`{line}` should parse: {e}");
            }
        }
        let bad: &[&str] = &[
            "",
            "fly",
            "simulate --out o",
            "simulate --preset baseline",
            "simulate --preset baseline --scenario s.toml --out o",
            "simulate --preset baseline --repeats -1 --out o",
            "simulate --preset baseline --record-thresholds -5 --out o",
            "simulate --preset baseline --jobs x --out o",
            "presets --show",
            "macro --out o --x0 1,0 --t-end 10",
            "macro --k -0.1,0.2;0.1,-0.2 --rates r.json --x0 1,0 --t-end 10 --out o",
            "macro --rates-timeseries t.csv --rate-column median --out o",
            "macro --rates-timeseries t.csv --time-model rk4 --out o",
            "calibrate --out o",
            "calibrate --from a",
            "calibrate --from a --time-model rk4 --out o",
            "calibrate --from a --bootstrap -1 --out o",
            "predict --set arena.harvest_outer_radius=12",
            "sweep --preset baseline --out o",
            "sweep --preset baseline --vary swarm.robots=10 --emit-slurm job --out o",
            "sweep --preset baseline --vary swarm.robots=10 --shards 4 --out o",
            "sweep --preset baseline --vary swarm.robots=10 --emit-slurm job --shards 4 --shard 1/2 --out o",
            "merge",
            "snapshot --out run.svg",
            "snapshot --preset baseline --size x --out run.svg",
            "reproduce",
            "reproduce --out r --repeats many",
            "report --out r",
            "report --from a",
            "bench --robots -5",
            "bench --steps x",
            "bench --preset chain-3 --paper",
            "bench --preset chain-3 --robots 10",
        ];
        for line in bad {
            let args = std::iter::once("forager").chain(line.split(' ').filter(|w| !w.is_empty()));
            assert!(Cli::try_parse_from(args).is_err(), "`{line}` should be refused");
        }
    }
}
