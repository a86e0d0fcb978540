//! The `forager simulate` output folder: writing it from repeat records.
//!
//! Files: `scenario.toml`, `timeseries.csv`, `runs.csv`, `transitions.csv`,
//! `summary.json`. Everything but `summary.json`'s `performance` block is a
//! function of the scenario alone (same bytes for any `--jobs`).

use crate::error::{Context, Result};
use agent_sim::{CheckedScenario, RepeatRecord, StepStats};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Mean and sample standard deviation (n - 1; 0 for a single value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
}

/// Mean and sample sd of `v`.
pub fn mean_sd(v: &[f64]) -> MeanSd {
    let n = v.len() as f64;
    if v.is_empty() {
        return MeanSd { mean: f64::NAN, sd: f64::NAN };
    }
    let mean = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    MeanSd { mean, sd }
}

/// Steady-state block of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SteadyState {
    /// First step of the averaging window.
    pub from_step: u64,
    /// Last step of the averaging window (inclusive).
    pub to_step: u64,
    /// Storers.
    pub n_storing: MeanSd,
    /// Harvesters.
    pub n_harvesting: MeanSd,
    /// n_storing / (n_storing + n_harvesting).
    pub storing_fraction: MeanSd,
    /// Items lying in the cache ring.
    pub cache_objects: MeanSd,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// forager version that wrote the folder.
    pub forager_version: String,
    /// Repeats.
    pub repeats: u32,
    /// Steps.
    pub steps: u64,
    /// Seed.
    pub seed: u64,
    /// Robots at the start.
    pub robots: u64,
    /// Food items.
    pub objects: u64,
    /// Steady state (time average per repeat, then mean/sd across repeats).
    pub steady_state: SteadyState,
    /// Cumulative task changes at the end.
    pub task_changes_total: MeanSd,
    /// Cumulative nest deliveries at the end.
    pub nest_deliveries_total: MeanSd,
    /// Appendix A (Eq 24).
    pub appendix_a: AppendixA,
    /// Wall time (the only part that differs between two runs).
    pub performance: Performance,
}

/// Appendix A block.
#[derive(Debug, Clone, Serialize)]
pub struct AppendixA {
    /// n_s = r_s/(r_s+r_h) N.
    pub n_storing: f64,
    /// n_s / N.
    pub storing_fraction: f64,
}

/// Performance block.
#[derive(Debug, Clone, Serialize)]
pub struct Performance {
    /// Seconds spent simulating.
    pub wall_seconds: f64,
    /// Robot-steps simulated per wall second.
    pub robot_steps_per_second: f64,
}

fn time_average(series: &[StepStats], from: u64, to: u64, f: impl Fn(&StepStats) -> f64) -> f64 {
    let w: Vec<f64> = series.iter().filter(|s| s.step >= from && s.step <= to).map(f).collect();
    w.iter().sum::<f64>() / w.len().max(1) as f64
}

fn storing_fraction(s: &StepStats) -> f64 {
    let n = f64::from(s.n_storing + s.n_harvesting);
    if n > 0.0 {
        f64::from(s.n_storing) / n
    } else {
        0.0
    }
}

/// Builds `summary.json`'s content.
pub fn summarise(params: &CheckedScenario, records: &[RepeatRecord], wall_seconds: f64) -> Summary {
    let s = params.scenario();
    let (from, to) = (s.run.steps / 2, s.run.steps);
    let per = |f: &dyn Fn(&StepStats) -> f64| -> MeanSd {
        mean_sd(&records.iter().map(|r| time_average(&r.record.series, from, to, f)).collect::<Vec<_>>())
    };
    let last = |f: &dyn Fn(&StepStats) -> f64| -> MeanSd {
        mean_sd(&records.iter().map(|r| r.record.series.last().map(f).unwrap_or(0.0)).collect::<Vec<_>>())
    };
    let robot_steps = s.swarm.robots as f64 * s.run.steps as f64 * records.len() as f64;
    Summary {
        scenario: s.name.clone(),
        forager_version: env!("CARGO_PKG_VERSION").into(),
        repeats: s.run.repeats,
        steps: s.run.steps,
        seed: s.run.seed,
        robots: s.swarm.robots,
        objects: s.swarm.objects,
        steady_state: SteadyState {
            from_step: from,
            to_step: to,
            n_storing: per(&|x| f64::from(x.n_storing)),
            n_harvesting: per(&|x| f64::from(x.n_harvesting)),
            storing_fraction: per(&storing_fraction),
            cache_objects: per(&|x| f64::from(x.cache_objects)),
        },
        task_changes_total: last(&|x| x.task_changes as f64),
        nest_deliveries_total: last(&|x| x.nest_deliveries as f64),
        appendix_a: AppendixA {
            n_storing: params.appendix_a_n_storing(),
            storing_fraction: params.appendix_a_n_storing() / s.swarm.robots as f64,
        },
        performance: Performance {
            wall_seconds,
            robot_steps_per_second: if wall_seconds > 0.0 { robot_steps / wall_seconds } else { 0.0 },
        },
    }
}

/// `timeseries.csv`: mean and sd across repeats per step.
pub fn timeseries_csv(records: &[RepeatRecord]) -> String {
    let mut out = String::from(
        "step,n_harvesting_mean,n_harvesting_sd,n_storing_mean,n_storing_sd,cache_objects_mean,cache_objects_sd,task_changes_mean,nest_deliveries_mean\n",
    );
    let steps = records.iter().map(|r| r.record.series.len()).min().unwrap_or(0);
    let mut col = Vec::with_capacity(records.len());
    for t in 0..steps {
        let mut stat = |f: &dyn Fn(&StepStats) -> f64| {
            col.clear();
            col.extend(records.iter().map(|r| f(&r.record.series[t])));
            mean_sd(&col)
        };
        let h = stat(&|s| f64::from(s.n_harvesting));
        let st = stat(&|s| f64::from(s.n_storing));
        let c = stat(&|s| f64::from(s.cache_objects));
        let tc = stat(&|s| s.task_changes as f64);
        let nd = stat(&|s| s.nest_deliveries as f64);
        let step = records[0].record.series[t].step;
        writeln!(
            out,
            "{step},{},{},{},{},{},{},{},{}",
            h.mean, h.sd, st.mean, st.sd, c.mean, c.sd, tc.mean, nd.mean
        )
        .unwrap();
    }
    out
}

/// `runs.csv`: the same quantities per repeat.
pub fn runs_csv(records: &[RepeatRecord]) -> String {
    let mut out =
        String::from("repeat,step,n_harvesting,n_storing,cache_objects,task_changes,nest_deliveries\n");
    for r in records {
        for s in &r.record.series {
            writeln!(
                out,
                "{},{},{},{},{},{},{}",
                r.repeat,
                s.step,
                s.n_harvesting,
                s.n_storing,
                s.cache_objects,
                s.task_changes,
                s.nest_deliveries
            )
            .unwrap();
        }
    }
    out
}

/// `transitions.csv`: every task change (tasks as indices: 0 harvesting, 1 storing).
pub fn transitions_csv(records: &[RepeatRecord]) -> String {
    let mut out = String::from("repeat,step,robot,from,to\n");
    for r in records {
        for c in &r.record.transitions {
            writeln!(out, "{},{},{},{},{}", r.repeat, c.step, c.robot, c.from.0, c.to.0).unwrap();
        }
    }
    out
}

/// Writes the whole simulate output into `dir` (a staging folder).
pub fn write_all(
    dir: &Path,
    params: &CheckedScenario,
    records: &[RepeatRecord],
    wall_seconds: f64,
) -> Result<Summary> {
    let summary = summarise(params, records, wall_seconds);
    let files = [
        ("scenario.toml", params.scenario().to_toml_string()),
        ("timeseries.csv", timeseries_csv(records)),
        ("runs.csv", runs_csv(records)),
        ("transitions.csv", transitions_csv(records)),
        ("summary.json", serde_json::to_string_pretty(&summary)? + "\n"),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))?;
    }
    Ok(summary)
}
