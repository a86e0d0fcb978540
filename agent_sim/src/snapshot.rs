//! Snapshots: a repeat saved part way and resumed exactly (a checkpoint).
//!
//! A [`Snapshot`] holds everything a repeat needs to continue: the
//! [`SwarmState`], the repeat's random stream (the PCG generator's state)
//! and, optionally, the [`Recorder`] so far. The [`Stepper`](crate::Stepper) is not in it: it
//! holds only scratch, rebuilt from the state at every step (its doc comment
//! goes through it field by field). So a repeat run to step S, saved, loaded
//! and finished ends in the bytes of the uninterrupted run, as rapier's
//! snapshot round trip does for its physics state.
//!
//! The snapshot also keeps the scenario it was taken from, and
//! [`Repeat::resume`] refuses a scenario that differs in name, seed, arena,
//! swarm, policy or events ([`Error::SnapshotMismatch`]). `run.steps` and
//! `run.repeats` may differ: a checkpoint of a run can be continued into a
//! longer one.
//!
//! The format is JSON (serde_json with `float_roundtrip`): every f64 is
//! written as the shortest decimal that reads back to the same bits and is
//! read back exactly, so state -> bytes -> state -> bytes is the identity.
//! The random stream's state is a 128-bit JSON integer: a reader whose
//! numbers are f64 (JavaScript's) cannot hold it; read snapshots with this
//! crate.
//! (Not the pictures of `forager snapshot`, which draws the arena at a step.)
//!
//! ```
//! use agent_sim::{presets, run_repeat, Recorder, Repeat, Snapshot};
//! let mut scenario = presets::get("baseline").unwrap().scenario;
//! scenario.run.steps = 40;
//! let params = scenario.check().unwrap();
//!
//! let mut rec = Recorder::default();
//! let mut repeat = Repeat::new(&params, 0, &mut rec);
//! repeat.run_until(20, &mut rec);
//! let bytes = repeat.snapshot_with_record(&rec).to_json();
//!
//! let (resumed, rec) = Repeat::resume(&params, Snapshot::from_json(&bytes).unwrap()).unwrap();
//! let mut rec = rec.unwrap();
//! let state = resumed.finish(&mut rec);
//!
//! let mut whole = Recorder::default();
//! assert_eq!(run_repeat(&params, 0, &mut whole), state);
//! assert_eq!(whole, rec);
//! ```

use crate::error::Error;
use crate::params::{CheckedScenario, Scenario};
use crate::run::{Recorder, Repeat};
use crate::state::SwarmState;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;

/// The version of the snapshot format this build writes and reads.
pub const FORMAT_VERSION: u32 = 1;

/// One repeat at one step, with what it needs to continue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Snapshot {
    /// The snapshot format ([`FORMAT_VERSION`] when written by this build).
    pub format: u32,
    /// The scenario the repeat belongs to.
    pub scenario: Scenario,
    /// The repeat index.
    pub repeat: u32,
    /// The repeat's random stream, where the next step draws from.
    pub rng: Pcg64Mcg,
    /// The state, at step `state.step`.
    pub state: SwarmState,
    /// What a [`Recorder`] saw up to and including `state.step`, if it was
    /// saved.
    pub record: Option<Recorder>,
}

/// The header alone, to report a snapshot of another format version as such
/// rather than as whatever field it no longer parses.
#[derive(Deserialize)]
struct Header {
    format: u32,
}

impl Snapshot {
    /// The snapshot as JSON bytes.
    pub fn to_json(&self) -> Vec<u8> {
        // Serialising fails only for maps with non-string keys or a
        // `Serialize` that errs; a snapshot has neither.
        serde_json::to_vec(self).expect("a snapshot always serialises to JSON")
    }

    /// Reads a snapshot written by [`Snapshot::to_json`]. Only the format is
    /// checked here; [`Repeat::resume`] checks it against its scenario.
    pub fn from_json(bytes: &[u8]) -> Result<Self, Error> {
        let version = |found| Error::SnapshotVersion { found, expected: FORMAT_VERSION };
        match serde_json::from_slice::<Snapshot>(bytes) {
            Ok(snap) if snap.format != FORMAT_VERSION => Err(version(snap.format)),
            Ok(snap) => Ok(snap),
            Err(e) => match serde_json::from_slice::<Header>(bytes) {
                Ok(Header { format }) if format != FORMAT_VERSION => Err(version(format)),
                _ => Err(Error::SnapshotFormat(e)),
            },
        }
    }

    /// Checks that this snapshot can resume a repeat of `params`: the same
    /// format, the same scenario (all but `run.steps` and `run.repeats`), a
    /// state of that scenario's shape that keeps the model's invariants, at
    /// most at `run.steps`, and a record (if any) that ends at that state.
    pub fn check(&self, params: &CheckedScenario) -> Result<(), Error> {
        if self.format != FORMAT_VERSION {
            return Err(Error::SnapshotVersion { found: self.format, expected: FORMAT_VERSION });
        }
        let (taken, now) = (&self.scenario, params.scenario());
        same("name", &taken.name, &now.name)?;
        same("run.seed", &taken.run.seed, &now.run.seed)?;
        same("arena", &taken.arena, &now.arena)?;
        same("swarm", &taken.swarm, &now.swarm)?;
        same("policy", &taken.policy, &now.policy)?;
        same("events", &taken.events, &now.events)?;
        self.check_state(params).map_err(|what| Error::SnapshotState { step: self.state.step, what })
    }

    fn check_state(&self, params: &CheckedScenario) -> Result<(), String> {
        let s = params.scenario();
        let (st, r, it) = (&self.state, &self.state.robots, &self.state.items);
        if st.step > s.run.steps {
            return Err(format!("past the end of the run at step {}", s.run.steps));
        }
        let n = s.swarm.robots as usize;
        let robot_columns = [
            ("x", r.x.len()),
            ("y", r.y.len()),
            ("dir_x", r.dir_x.len()),
            ("dir_y", r.dir_y.len()),
            ("task", r.task.len()),
            ("carrying", r.carrying.len()),
            ("drop_radius", r.drop_radius.len()),
            ("pause", r.pause.len()),
            ("timer", r.timer.len()),
            ("alive", r.alive.len()),
        ];
        for (name, len) in robot_columns {
            if len != n {
                return Err(format!("robots.{name} has {len} entries for {n} robots"));
            }
        }
        // One threshold per robot and cache ring.
        let rings = s.arena.tasks() - 1;
        if r.theta.len() != n * rings {
            return Err(format!(
                "robots.theta has {} entries for {n} robots and {rings} cache ring(s)",
                r.theta.len()
            ));
        }
        let m = s.swarm.objects as usize;
        for (name, len) in [("x", it.x.len()), ("y", it.y.len()), ("carrier", it.carrier.len())] {
            if len != m {
                return Err(format!("items.{name} has {len} entries for {m} items"));
            }
        }
        st.check_invariants(params)?;
        if let Some(rec) = &self.record {
            let last = rec.series.last().map(|x| x.step);
            if rec.series.len() as u64 != st.step + 1 || last != Some(st.step) {
                return Err(format!(
                    "the record has {} steps ending at {last:?}, not steps 0..={}",
                    rec.series.len(),
                    st.step
                ));
            }
            if let Some(x) = rec.series.iter().find(|x| x.tasks() != s.arena.tasks()) {
                return Err(format!(
                    "the record counts {} tasks at step {}, the arena has {}",
                    x.tasks(),
                    x.step,
                    s.arena.tasks()
                ));
            }
            if rec.transitions.len() as u64 != st.task_changes {
                return Err(format!(
                    "the record has {} task changes, the state {}",
                    rec.transitions.len(),
                    st.task_changes
                ));
            }
        }
        Ok(())
    }
}

fn same<T: PartialEq + Debug>(field: &'static str, taken: &T, now: &T) -> Result<(), Error> {
    if taken == now {
        return Ok(());
    }
    Err(Error::SnapshotMismatch { field, snapshot: format!("{taken:?}"), current: format!("{now:?}") })
}

impl<'a> Repeat<'a> {
    /// The repeat as it is now, without a record.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            format: FORMAT_VERSION,
            scenario: self.params().scenario().clone(),
            repeat: self.index(),
            rng: self.rng().clone(),
            // Robot i in slot i, whatever the stepper's slots.
            state: self.state().by_index().into_owned(),
            record: None,
        }
    }

    /// The repeat as it is now, with `record`, what a [`Recorder`] saw of
    /// this repeat so far.
    pub fn snapshot_with_record(&self, record: &Recorder) -> Snapshot {
        Snapshot { record: Some(record.clone()), ..self.snapshot() }
    }

    /// Continues the repeat saved in `snapshot` under `params`, after
    /// [`Snapshot::check`]; returns it and the snapshot's record, which the
    /// caller goes on feeding to get the record of the whole run. Nothing is
    /// reported to an observer here: the snapshot's step was reported before
    /// it was taken.
    pub fn resume(
        params: &'a CheckedScenario,
        snapshot: Snapshot,
    ) -> Result<(Self, Option<Recorder>), Error> {
        snapshot.check(params)?;
        let Snapshot { repeat, rng, state, record, .. } = snapshot;
        Ok((Repeat::from_parts(params, repeat, state, rng), record))
    }
}
