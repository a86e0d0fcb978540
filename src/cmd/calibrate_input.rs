//! Turning in-memory repeat records into the calibration crate's tables.

use agent_sim::RepeatRecord;
use calibration::{RunRow, Transition};

/// The rows of `runs.csv` and `transitions.csv`, as calibration tables.
pub fn from_records(records: &[RepeatRecord]) -> (Vec<RunRow>, Vec<Transition>) {
    let mut runs = Vec::new();
    let mut transitions = Vec::new();
    for r in records {
        let repeat = u64::from(r.repeat);
        for s in &r.record.series {
            runs.push(RunRow {
                repeat,
                step: s.step,
                n_per_task: vec![s.n_harvesting, s.n_storing],
                cache_objects: Some(s.cache_objects),
            });
        }
        for c in &r.record.transitions {
            transitions.push(Transition {
                repeat,
                step: c.step,
                robot: u64::from(c.robot),
                from: c.from.index(),
                to: c.to.index(),
            });
        }
    }
    (runs, transitions)
}
