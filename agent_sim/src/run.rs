//! Running repeats: seeding, a repeat stepped on demand ([`Repeat`]), the
//! time-series recorder and the invariant checker (both observers).

use crate::error::Error;
use crate::params::CheckedScenario;
use crate::state::{StepStats, SwarmState};
use crate::step::{Observer, Stepper, TaskChange};
use crate::task::Task;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The random stream of repeat `repeat` of a scenario with seed `seed`:
/// a function of (seed, repeat) alone.
pub fn repeat_rng(seed: u64, repeat: u32) -> Pcg64Mcg {
    let mix =
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ u64::from(repeat).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    Pcg64Mcg::seed_from_u64(mix ^ (mix >> 29))
}

/// Records the swarm counts of every step and every task change.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recorder {
    /// Counts at steps 0..=steps.
    pub series: Vec<StepStats>,
    /// Every task change, in step then robot order.
    pub transitions: Vec<TaskChange>,
}

impl Observer for Recorder {
    fn on_start(&mut self, params: &CheckedScenario, state: &SwarmState) {
        self.series.push(state.stats(params));
    }
    fn on_step(&mut self, params: &CheckedScenario, state: &SwarmState, changes: &[TaskChange]) {
        self.series.push(state.stats(params));
        self.transitions.extend_from_slice(changes);
    }
}

/// One robot's threshold for one cache ring at a recorded step (a row of
/// `thresholds.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThetaSample {
    /// The step.
    pub step: u64,
    /// The robot's index.
    pub robot: u32,
    /// The robot's task at that step.
    pub task: Task,
    /// The cache ring the threshold is for (k = 1..M-1, from the outside
    /// in; 1 for the paper's one cache).
    pub cache: u8,
    /// theta (Eq 6).
    pub theta: f64,
}

/// Records every alive robot's thresholds every `every` steps (from step 0)
/// and at the last step: an observer, so the run is the same with or
/// without it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThresholdRecorder {
    /// The recording period in steps (>= 1).
    pub every: u64,
    /// The samples, in step, robot, cache order.
    pub samples: Vec<ThetaSample>,
}

impl ThresholdRecorder {
    /// A recorder of every `every` steps (0 is taken as 1).
    pub fn new(every: u64) -> Self {
        Self { every: every.max(1), samples: Vec::new() }
    }

    fn record(&mut self, params: &CheckedScenario, state: &SwarmState) {
        let last = params.scenario().run.steps;
        if !state.step.is_multiple_of(self.every) && state.step != last {
            return;
        }
        let per = params.tasks() - 1;
        let r = &state.robots;
        // By robot index, whatever the robots' slots.
        for (id, i) in (0..r.len()).map(|id| (id, r.slot(id))).filter(|&(_, i)| r.alive[i]) {
            for k in 0..per {
                self.samples.push(ThetaSample {
                    step: state.step,
                    robot: id as u32,
                    task: r.task[i],
                    cache: (k + 1) as u8,
                    theta: r.theta[i * per + k],
                });
            }
        }
    }
}

impl Observer for ThresholdRecorder {
    fn on_start(&mut self, params: &CheckedScenario, state: &SwarmState) {
        self.record(params, state);
    }
    fn on_step(&mut self, params: &CheckedScenario, state: &SwarmState, _changes: &[TaskChange]) {
        self.record(params, state);
    }
}

/// Checks the model's invariants after every step; keeps the first failure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InvariantChecker {
    /// The first violation, with its step.
    pub failure: Option<(u64, String)>,
    /// Steps checked.
    pub checked: u64,
}

impl InvariantChecker {
    fn check(&mut self, params: &CheckedScenario, state: &SwarmState) {
        self.checked += 1;
        if self.failure.is_none() {
            if let Err(what) = state.check_invariants(params) {
                self.failure = Some((state.step, what));
            }
        }
    }

    /// The first violation as an error.
    pub fn result(&self) -> Result<(), Error> {
        match &self.failure {
            None => Ok(()),
            Some((step, what)) => Err(Error::Invariant { step: *step, what: what.clone() }),
        }
    }
}

impl Observer for InvariantChecker {
    fn on_start(&mut self, params: &CheckedScenario, state: &SwarmState) {
        self.check(params, state);
    }
    /// Also checks each task change of the step: the robot now does the
    /// task taken, and the two tasks are neighbours in the chain (a robot
    /// changes only between the two tasks of a cache ring).
    fn on_step(&mut self, params: &CheckedScenario, state: &SwarmState, changes: &[TaskChange]) {
        self.check(params, state);
        let m = params.tasks();
        for c in changes {
            let neighbours = c.from.stage(m).abs_diff(c.to.stage(m)) == 1;
            if !neighbours || state.robots.task[state.robots.slot(c.robot as usize)] != c.to {
                self.failure.get_or_insert((state.step, format!("bad task change {c:?}")));
            }
        }
    }
}

/// One repeat of a scenario, stepped on demand: its state, its random
/// stream and the stepper's scratch.
///
/// [`run_repeat`] is [`Repeat::new`] then [`Repeat::finish`]; stopping in
/// between with [`Repeat::run_until`] changes nothing, and a
/// [`Snapshot`](crate::snapshot::Snapshot) taken there resumes the repeat
/// exactly ([`Repeat::snapshot`], [`Repeat::resume`]).
///
/// ```
/// use agent_sim::{presets, run_repeat, Recorder, Repeat};
/// let mut scenario = presets::get("baseline").unwrap().scenario;
/// scenario.run.steps = 40;
/// let params = scenario.check().unwrap();
/// let mut rec = Recorder::default();
/// let mut repeat = Repeat::new(&params, 2, &mut rec);
/// repeat.run_until(15, &mut rec);
/// assert_eq!(repeat.state().step, 15);
/// let state = repeat.finish(&mut rec);
///
/// let mut whole = Recorder::default();
/// assert_eq!(run_repeat(&params, 2, &mut whole), state);
/// assert_eq!(whole, rec);
/// ```
#[derive(Debug, Clone)]
pub struct Repeat<'a> {
    params: &'a CheckedScenario,
    index: u32,
    state: SwarmState,
    rng: Pcg64Mcg,
    stepper: Stepper,
}

impl<'a> Repeat<'a> {
    /// Repeat `repeat` at step 0: the initial state drawn from
    /// [`repeat_rng`], with the events of step 0 applied, reported to
    /// `observer` (`on_start`).
    pub fn new<O: Observer + ?Sized>(params: &'a CheckedScenario, repeat: u32, observer: &mut O) -> Self {
        let mut rng = repeat_rng(params.scenario().run.seed, repeat);
        let mut state = SwarmState::new(params, &mut rng);
        crate::step::apply_events(params, &mut state);
        observer.on_start(params, &state);
        Self::from_parts(params, repeat, state, rng)
    }

    /// A repeat continuing from `state` with the stream `rng`; the stepper
    /// is fresh (it holds only scratch, see [`Stepper`]).
    pub(crate) fn from_parts(
        params: &'a CheckedScenario,
        index: u32,
        state: SwarmState,
        rng: Pcg64Mcg,
    ) -> Self {
        Self { params, index, state, rng, stepper: Stepper::new(params) }
    }

    /// The scenario this repeat runs.
    pub fn params(&self) -> &'a CheckedScenario {
        self.params
    }

    /// The repeat index.
    pub fn index(&self) -> u32 {
        self.index
    }

    /// The state now (at step `state().step`). A large swarm's robots may
    /// be in other slots than their indices ([`crate::state::Robots::order`]).
    pub fn state(&self) -> &SwarmState {
        &self.state
    }

    /// The repeat's random stream, where the next step will draw from.
    pub(crate) fn rng(&self) -> &Pcg64Mcg {
        &self.rng
    }

    /// True once the state is at `run.steps`.
    pub fn is_finished(&self) -> bool {
        self.state.step >= self.params.scenario().run.steps
    }

    /// Steps until the state is at `step` (at most `run.steps`), reporting
    /// each step to `observer`; does nothing if it is there already.
    pub fn run_until<O: Observer + ?Sized>(&mut self, step: u64, observer: &mut O) {
        let end = step.min(self.params.scenario().run.steps);
        while self.state.step < end {
            self.stepper.step(self.params, &mut self.state, &mut self.rng, observer);
        }
    }

    /// Runs to `run.steps`, reporting to `observer`; returns the final
    /// state, robot i in slot i.
    pub fn finish<O: Observer + ?Sized>(mut self, observer: &mut O) -> SwarmState {
        self.run_until(self.params.scenario().run.steps, observer);
        if self.state.robots.in_index_order() {
            return self.state;
        }
        self.state.by_index().into_owned()
    }
}

/// Runs repeat `repeat` for `run.steps` steps, reporting to `observer`;
/// returns the final state.
pub fn run_repeat<O: Observer + ?Sized>(
    params: &CheckedScenario,
    repeat: u32,
    observer: &mut O,
) -> SwarmState {
    Repeat::new(params, repeat, observer).finish(observer)
}

/// The record of one repeat.
#[derive(Debug, Clone, PartialEq)]
pub struct RepeatRecord {
    /// The repeat index.
    pub repeat: u32,
    /// What the recorder saw.
    pub record: Recorder,
    /// The thresholds, when they were recorded ([`run_all_recording`]).
    pub thresholds: Option<ThresholdRecorder>,
}

/// Runs every repeat (in parallel on the current rayon pool), recording each;
/// with `check_invariants`, fails on the first violated invariant.
pub fn run_all(params: &CheckedScenario, check_invariants: bool) -> Result<Vec<RepeatRecord>, Error> {
    run_all_recording(params, check_invariants, None)
}

/// [`run_all`], also recording the thresholds every `thresholds_every`
/// steps when it is `Some` ([`ThresholdRecorder`]; the counts and changes
/// are the same either way).
pub fn run_all_recording(
    params: &CheckedScenario,
    check_invariants: bool,
    thresholds_every: Option<u64>,
) -> Result<Vec<RepeatRecord>, Error> {
    let repeats = params.scenario().run.repeats;
    // One repeat per rayon task, so an idle thread can always steal the next.
    (0..repeats)
        .into_par_iter()
        .with_max_len(1)
        .map(|repeat| {
            let mut record = Recorder::default();
            let mut thresholds = thresholds_every.map(ThresholdRecorder::new);
            let mut checker = check_invariants.then(InvariantChecker::default);
            let mut obs = (&mut record, (thresholds.as_mut(), checker.as_mut()));
            run_repeat(params, repeat, &mut obs);
            if let Some(c) = &checker {
                c.result()?;
            }
            Ok(RepeatRecord { repeat, record, thresholds })
        })
        .collect()
}
