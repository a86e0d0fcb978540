//! The runs of one `forager simulate` folder, as calibration reads them:
//! through [`crate::records::run`] (`scenario.toml`, `runs.csv`,
//! `transitions.csv`; `summary.json` when present, for its steady window).

use super::classify;
use crate::error::{bad_input, Error, Result};
use crate::records::run::{read_scenario, RunTables, Summary, RUNS, SCENARIO, SUMMARY, TRANSITIONS};
use agent_sim::Scenario;
use calibration::{CalibrationError, Observations};
use std::path::Path;

/// One simulate run's observations and set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    /// Where the runs came from (the folder), for messages and `rates.json`.
    pub name: String,
    /// The scenario that made them.
    pub scenario: Scenario,
    /// Task names, from `runs.csv`'s `n_<task>` columns.
    pub tasks: Vec<String>,
    /// The runs, validated.
    pub obs: Observations,
    /// `summary.json`'s `steady_state.from_step`, if the folder has one.
    pub steady_from: Option<usize>,
}

fn not_simulate_output(dir: &Path, why: &str) -> Error {
    bad_input(format!("--from {}: not `forager simulate` output ({why})", dir.display()))
}

impl Source {
    /// Reads a simulate folder: `scenario.toml`, `runs.csv` and
    /// `transitions.csv` must be there; `summary.json` may be missing.
    pub fn read(dir: &Path) -> Result<Self> {
        if !dir.is_dir() {
            return Err(bad_input(format!("--from {}: not a folder", dir.display())));
        }
        for f in [SCENARIO, RUNS, TRANSITIONS] {
            if !dir.join(f).is_file() {
                return Err(not_simulate_output(dir, &format!("no {f}")));
            }
        }
        let (scenario, _) = read_scenario(dir)?;
        let tables = RunTables::read(dir)?;
        let mut source = Self::from_tables(&dir.display().to_string(), scenario, &tables, None)?;
        let summary = dir.join(SUMMARY);
        if summary.exists() {
            source.steady_from = Some(Summary::read(&summary)?.steady_state.from_step as usize);
        }
        Ok(source)
    }

    /// From runs in memory (`name` labels them in messages).
    pub fn from_tables(
        name: &str,
        scenario: Scenario,
        tables: &RunTables,
        steady_from: Option<usize>,
    ) -> Result<Self> {
        let obs = tables.observations().map_err(|e| match e {
            Error::Calibration(e) => {
                // Name the file the inconsistency is in.
                let file = match e {
                    CalibrationError::RaggedRuns { .. } | CalibrationError::NoData { .. } => RUNS.to_string(),
                    _ => format!("{TRANSITIONS} (against {RUNS})"),
                };
                classify(e, &format!("--from {name}: {file}"))
            }
            other => other,
        })?;
        Ok(Source { name: name.to_string(), scenario, tasks: tables.tasks.clone(), obs, steady_from })
    }
}
