//! Running repeats: seeding, the time-series recorder and the invariant
//! checker (both observers).

use crate::error::Error;
use crate::params::CheckedScenario;
use crate::state::{StepStats, SwarmState};
use crate::step::{Observer, Stepper, TaskChange};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;

/// The random stream of repeat `repeat` of a scenario with seed `seed`:
/// a function of (seed, repeat) alone.
pub fn repeat_rng(seed: u64, repeat: u32) -> Pcg64Mcg {
    let mix =
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ u64::from(repeat).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    Pcg64Mcg::seed_from_u64(mix ^ (mix >> 29))
}

/// Records the swarm counts of every step and every task change.
#[derive(Debug, Clone, Default, PartialEq)]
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
    fn on_step(&mut self, params: &CheckedScenario, state: &SwarmState, changes: &[TaskChange]) {
        self.check(params, state);
        for c in changes {
            if c.from == c.to || state.robots.task[c.robot as usize] != c.to {
                self.failure.get_or_insert((state.step, format!("bad task change {c:?}")));
            }
        }
    }
}

/// Runs repeat `repeat` for `run.steps` steps, reporting to `observer`;
/// returns the final state.
pub fn run_repeat<O: Observer + ?Sized>(
    params: &CheckedScenario,
    repeat: u32,
    observer: &mut O,
) -> SwarmState {
    let s = params.scenario();
    let mut rng = repeat_rng(s.run.seed, repeat);
    let mut state = SwarmState::new(params, &mut rng);
    crate::step::apply_events(params, &mut state);
    let mut stepper = Stepper::new(params);
    observer.on_start(params, &state);
    for _ in 0..s.run.steps {
        stepper.step(params, &mut state, &mut rng, observer);
    }
    state
}

/// The record of one repeat.
#[derive(Debug, Clone, PartialEq)]
pub struct RepeatRecord {
    /// The repeat index.
    pub repeat: u32,
    /// What the recorder saw.
    pub record: Recorder,
}

/// Runs every repeat (in parallel on the current rayon pool), recording each;
/// with `check_invariants`, fails on the first violated invariant.
pub fn run_all(params: &CheckedScenario, check_invariants: bool) -> Result<Vec<RepeatRecord>, Error> {
    let repeats = params.scenario().run.repeats;
    // One repeat per rayon task, so an idle thread can always steal the next.
    (0..repeats)
        .into_par_iter()
        .with_max_len(1)
        .map(|repeat| {
            let mut obs = (Recorder::default(), InvariantChecker::default());
            if check_invariants {
                run_repeat(params, repeat, &mut obs);
                obs.1.result()?;
            } else {
                run_repeat(params, repeat, &mut obs.0);
            }
            Ok(RepeatRecord { repeat, record: obs.0 })
        })
        .collect()
}
