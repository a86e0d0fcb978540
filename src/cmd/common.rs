//! Options shared by several subcommands: the scenario flags
//! `(--preset NAME | --scenario FILE) [--set section.key=value]...`.

use forager::scenario::ScenarioSource;
use forager::Result;
use std::path::PathBuf;

/// Where the scenario comes from, and overrides.
#[derive(Debug, Clone, clap::Args)]
pub struct ScenarioArgs {
    /// A built-in preset (see `forager presets`).
    #[arg(long, value_name = "NAME", conflicts_with = "scenario", required_unless_present = "scenario")]
    pub preset: Option<String>,
    /// A scenario TOML file ([arena], [swarm], [policy], [run], [[events]]).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Override one field, e.g. `--set arena.harvest_outer_radius=15` (repeatable).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Number of repeats (overrides run.repeats).
    #[arg(long)]
    pub repeats: Option<u32>,
    /// Number of steps (overrides run.steps).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Scenario seed (overrides run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
}

impl ScenarioArgs {
    /// What the flags say, for the library.
    pub fn source(&self) -> ScenarioSource {
        ScenarioSource {
            preset: self.preset.clone(),
            file: self.scenario.clone(),
            set: self.set.clone(),
            repeats: self.repeats,
            steps: self.steps,
            seed: self.seed,
        }
    }

    /// The resolved, unchecked scenario.
    pub fn resolve(&self) -> Result<agent_sim::Scenario> {
        self.source().resolve()
    }

    /// The resolved and validated scenario.
    pub fn checked(&self) -> Result<agent_sim::CheckedScenario> {
        self.source().checked()
    }
}

/// A progress bar with elapsed time and ETA on a terminal; hidden when
/// stderr is not one (piped, CI), so logs stay clean.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    let template = format!("{what} {{elapsed_precise}} [{{bar:30}}] {{pos}}/{{len}} (ETA {{eta}}) {{msg}}");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// `--time-model` values (`calibrate`, `macro --rates-timeseries`): how one
/// micro step maps onto dx/dt = Kx.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TimeArg {
    /// x(t+1) - x(t) = K x(t).
    Euler,
    /// x(t+1) = exp(K) x(t).
    Exact,
}

impl From<TimeArg> for calibration::TimeModel {
    fn from(t: TimeArg) -> Self {
        match t {
            TimeArg::Euler => calibration::TimeModel::Euler,
            TimeArg::Exact => calibration::TimeModel::Exact,
        }
    }
}

/// Parses "a,b,c" into finite numbers; `flag` names the option in messages.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(n, s)| {
            let s = s.trim();
            s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                forager::bad_input(format!(
                    "{flag}: entry {} is {s:?}, not a finite number; expected a,b,... (comma-separated)",
                    n + 1
                ))
            })
        })
        .collect()
}

/// A subcommand's `Args` as a whole command line, for the table tests that
/// push valid and invalid lines through `try_parse_from`.
#[cfg(test)]
#[derive(Debug, clap::Parser)]
pub struct TestCli<A: clap::Args> {
    /// The subcommand's options.
    #[command(flatten)]
    pub args: A,
}

/// The table test of a subcommand: every line of `ok` parses, no line of
/// `bad` does (lines without the program name). Returns the `ok` parses.
#[cfg(test)]
pub fn assert_command_lines<A: clap::Args + std::fmt::Debug>(ok: &[&[&str]], bad: &[&[&str]]) -> Vec<A> {
    use clap::Parser;
    let parse =
        |line: &[&str]| TestCli::<A>::try_parse_from(std::iter::once("forager").chain(line.iter().copied()));
    for line in bad {
        assert!(parse(line).is_err(), "{line:?} parsed");
    }
    ok.iter().map(|line| parse(line).unwrap_or_else(|e| panic!("{line:?}: {e}")).args).collect()
}
