//! The scenario options shared by every command that runs the simulation:
//! `(--preset NAME | --scenario FILE) [--set section.key=value]...`.

use crate::error::bad_input;
use agent_sim::{presets, CheckedScenario, Scenario};
use crate::error::Result;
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

/// Reads a scenario file, with errors naming the file.
pub fn read_scenario_file(path: &std::path::Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("--scenario {}: cannot read: {e}", path.display())))?;
    let mut s = Scenario::from_toml_str(&text).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    if !text.lines().any(|l| l.trim_start().starts_with("name")) {
        s.name = path.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    }
    Ok(s)
}

impl ScenarioArgs {
    /// The base scenario, before overrides.
    pub fn base(&self) -> Result<Scenario> {
        match (&self.preset, &self.scenario) {
            (Some(name), None) => presets::get(name).map(|p| p.scenario).ok_or_else(|| {
                bad_input(format!("--preset {name}: unknown preset; known: {}", presets::names()))
            }),
            (None, Some(path)) => read_scenario_file(path),
            _ => Err(bad_input("give exactly one of --preset NAME or --scenario FILE")),
        }
    }

    /// The resolved, unchecked scenario: base, then `--set`s, then the run flags.
    pub fn resolve(&self) -> Result<Scenario> {
        let mut s = self.base()?;
        for a in &self.set {
            s = s.with_set(a).map_err(|e| bad_input(format!("--set {a}: {e}")))?;
        }
        if let Some(r) = self.repeats {
            s.run.repeats = r;
        }
        if let Some(t) = self.steps {
            s.run.steps = t;
        }
        if let Some(seed) = self.seed {
            s.run.seed = seed;
        }
        Ok(s)
    }

    /// The resolved and validated scenario.
    pub fn checked(&self) -> Result<CheckedScenario> {
        check(self.resolve()?)
    }
}

/// Validates a scenario, mapping errors to bad input.
pub fn check(s: Scenario) -> Result<CheckedScenario> {
    let c = s.check().map_err(|e| bad_input(e.to_string()))?;
    for w in c.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(c)
}

/// A rayon pool with `jobs` threads (0 = one per core).
pub fn pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| crate::error::failed(format!("cannot start {jobs} worker threads: {e}")))
}
