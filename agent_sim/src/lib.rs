//! # agent_sim: the microscopic model of Lee, Vaughan & Kim
//!
//! A swarm of robots forages in a circular arena: a nest disc, a cache
//! (transfer) ring and a harvest ring around a light. Harvesters carry food
//! from the harvest ring to the cache ring, storers from the cache ring to the
//! nest, and every robot switches task with the response threshold rule
//! (Eq 4, Eq 6), counting the demand d and the storers n with its own camera.
//! A chain of M >= 3 tasks (forager's generalisation, `arena.ring_radii`) has
//! M - 1 cache rings one inside the other and relay tasks between them, each
//! task working its own pair of rings ([`task`], [`step`]).
//!
//! Main types:
//! - [`Scenario`] (serde, defaults from the paper) validated into
//!   [`CheckedScenario`]; [`presets`] holds one per experiment of the paper;
//! - [`SwarmState`] (what evolves), [`Stepper`] (scratch) and
//!   [`Stepper::step`], the one step function;
//! - [`Observer`]s: [`Recorder`] (time series and task changes) and
//!   [`InvariantChecker`];
//! - [`Repeat`], one repeat stepped on demand ([`run_repeat`] runs it
//!   through), and [`Snapshot`], a repeat saved part way with its random
//!   stream (JSON, floats bit-exact) that [`Repeat::resume`] continues to
//!   the bytes of the uninterrupted run: a checkpoint of a long run.
//!
//! ```
//! use agent_sim::{presets, run_repeat, Recorder};
//! let mut scenario = presets::get("baseline").unwrap().scenario;
//! scenario.run.steps = 50;
//! let params = scenario.check().unwrap();
//! let mut rec = Recorder::default();
//! let state = run_repeat(&params, 0, &mut rec);
//! assert_eq!(rec.series.len(), 51);
//! let last = rec.series.last().unwrap();
//! assert_eq!(last.n_harvesting() + last.n_storing(), 50);
//! assert_eq!(state.step, 50);
//! ```
#![deny(missing_docs)]

pub mod error;
pub mod geometry;
pub mod grid;
pub mod params;
pub mod policy;
pub mod presets;
pub mod run;
mod scenario_text;
pub mod snapshot;
pub mod state;
pub mod step;
pub mod task;

pub use error::{ConfigError, Error};
pub use params::{
    Arena, CheckedScenario, Decision, DropRule, Eq19Count, Event, EventAction, Policy, PolicyKind, Run,
    Scenario, SpeedReading, Swarm,
};
pub use run::{
    repeat_rng, run_all, run_all_recording, run_repeat, InvariantChecker, Recorder, Repeat, RepeatRecord,
    ThetaSample, ThresholdRecorder,
};
pub use scenario_text::{closest_key, known_keys};
pub use snapshot::Snapshot;
pub use state::{StepStats, SwarmState};
pub use step::{Observer, PhaseTimes, Stepper, TaskChange};
pub use task::{task_names, Task, MAX_TASKS};
