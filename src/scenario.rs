//! Where a scenario comes from: a preset or a TOML file, then `--set`
//! overrides and the run fields; validated once ([`check`]).

use crate::error::{bad_input, failed, Result};
use agent_sim::{presets, CheckedScenario, Scenario};
use std::path::{Path, PathBuf};

/// A scenario's source and overrides (what `--preset | --scenario`,
/// `--set`, `--repeats`, `--steps` and `--seed` say).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ScenarioSource {
    /// A built-in preset.
    pub preset: Option<String>,
    /// A scenario TOML file.
    pub file: Option<PathBuf>,
    /// `section.key=value` overrides, applied in order.
    pub set: Vec<String>,
    /// Overrides `run.repeats`.
    pub repeats: Option<u32>,
    /// Overrides `run.steps`.
    pub steps: Option<u64>,
    /// Overrides `run.seed`.
    pub seed: Option<u64>,
}

/// Reads a scenario file, with errors naming the file; a file without a
/// `name` takes its file stem as the name.
pub fn read_scenario_file(path: &Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("--scenario {}: cannot read: {e}", path.display())))?;
    let mut s = Scenario::from_toml_str(&text).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    if !text.lines().any(|l| l.trim_start().starts_with("name")) {
        s.name = path.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    }
    Ok(s)
}

impl ScenarioSource {
    /// The base scenario, before overrides.
    pub fn base(&self) -> Result<Scenario> {
        match (&self.preset, &self.file) {
            (Some(name), None) => presets::get(name).map(|p| p.scenario).ok_or_else(|| {
                bad_input(format!("--preset {name}: unknown preset; known: {}", presets::names()))
            }),
            (None, Some(path)) => read_scenario_file(path),
            _ => Err(bad_input("give exactly one of --preset NAME or --scenario FILE")),
        }
    }

    /// The resolved, unchecked scenario: base, then `--set`s, then the run fields.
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

/// Validates a scenario (errors are bad input); its warnings go to stderr.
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
        .map_err(|e| failed(format!("cannot start {jobs} worker threads: {e}")))
}
