//! One explicit step: `Stepper::step(&params, &mut state, &mut rng, &mut observer)`.
//!
//! A step has two phases. In the *plan* phase every robot reads the state at
//! the start of the step (positions, items, tasks) and decides what to do:
//! where to move, what to grip or drop, whether to change task. Plans depend
//! only on that previous state and on the robot's own random stream (derived
//! from a per-step key and the robot index), so they can be computed in
//! parallel and come out the same for any number of threads. In the *apply*
//! phase the plans are applied in robot-index order: two robots reaching for
//! the same item resolve to the lower index, and respawned items draw from
//! the run's stream in that fixed order.
//!
//! The stepper owns only scratch (spatial grids and plan buffers).
//!
//! Every task behaves the same way on its own pair of rings (Section IV-B
//! for harvesting and storing, forager's generalisation for the relay tasks
//! of a chain): unladen, it picks up only in its pick-up ring (the closest
//! lying item it sees, else it wanders in the ring) and heads for that ring
//! from elsewhere; laden, it heads for the light and drops in its drop ring
//! under `swarm.drop_rule`, or, storing, delivers in the nest. A robot
//! decides about a cache ring with Eq 4 and Eq 6 after dropping in it (to
//! take up the task that picks up there) and, every
//! `policy.storing_update_period` active steps, about its own pick-up ring
//! (to go back to the task that drops there).

use crate::geometry::{
    bearing, dir_from, larger, norm, ring_of, ring_of_square, root_exceeds, root_reaches, rotate, rotate_by,
    sin_cos, smaller, uniform_in_ring, Dir,
};
use crate::grid::{running_sums, Grid};
use crate::params::{CheckedScenario, DropRule, Eq19Count, PolicyKind, SpeedReading};
use crate::policy::{respond, switches, Observation};
use crate::state::{id_of, Robots, SwarmState, NONE};
use crate::task::{Task, MAX_TASKS};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use std::num::NonZeroU8;
use std::sync::atomic::{
    AtomicBool, AtomicU64, AtomicUsize,
    Ordering::{Acquire, Relaxed, Release},
};
use std::sync::{Mutex, OnceLock, PoisonError};
use std::time::{Duration, Instant};

/// A task change, as written to `transitions.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskChange {
    /// The step at whose end the change holds (it happened during the update
    /// from `step - 1` to `step`).
    pub step: u64,
    /// The robot's index.
    pub robot: u32,
    /// The task left.
    pub from: Task,
    /// The task taken.
    pub to: Task,
}

/// Reads the state after each step. Observers never change the state
/// (hooks would); every method has a no-op default.
pub trait Observer {
    /// Called once with the initial state.
    fn on_start(&mut self, _params: &CheckedScenario, _state: &SwarmState) {}
    /// Called after each step (and its events) with the task changes of the step.
    fn on_step(&mut self, _params: &CheckedScenario, _state: &SwarmState, _changes: &[TaskChange]) {}
}

/// The observer that observes nothing.
impl Observer for () {}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_start(&mut self, p: &CheckedScenario, s: &SwarmState) {
        (**self).on_start(p, s);
    }
    fn on_step(&mut self, p: &CheckedScenario, s: &SwarmState, c: &[TaskChange]) {
        (**self).on_step(p, s, c);
    }
}

/// An optional observer: observes when it is there.
impl<O: Observer> Observer for Option<O> {
    fn on_start(&mut self, p: &CheckedScenario, s: &SwarmState) {
        if let Some(o) = self {
            o.on_start(p, s);
        }
    }
    fn on_step(&mut self, p: &CheckedScenario, s: &SwarmState, c: &[TaskChange]) {
        if let Some(o) = self {
            o.on_step(p, s, c);
        }
    }
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn on_start(&mut self, p: &CheckedScenario, s: &SwarmState) {
        self.0.on_start(p, s);
        self.1.on_start(p, s);
    }
    fn on_step(&mut self, p: &CheckedScenario, s: &SwarmState, c: &[TaskChange]) {
        self.0.on_step(p, s, c);
        self.1.on_step(p, s, c);
    }
}

/// Wall time spent in each phase of [`Stepper::step`], summed over the steps
/// since [`Stepper::with_phase_clock`]: for benchmarks (`forager bench`),
/// read by the clock at the existing phase boundaries, once per phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PhaseTimes {
    /// Rebuilding the robot and item grids and the known-target counts,
    /// and finding every robot's neighbours within IR reach (each pair
    /// once, from the robot grid).
    pub grids: Duration,
    /// Of `grids`, rebuilding the grids (the robot grid beside the item
    /// grids on a parallel step), estimated from one step in
    /// [`GRID_SAMPLE_EVERY`] and scaled to all.
    pub grid_rebuild: Duration,
    /// Of `grids`, moving the robots into spatial order (every 16th step of
    /// a large swarm), every time.
    pub spatial_order: Duration,
    /// Of `grids`, finding the pairs of robots within IR reach (in bands of
    /// rows on a parallel step), estimated as `grid_rebuild` is. On more
    /// than one thread the robot grid's side starts its band while the item
    /// grids are still being built, so this is from the later grid built to
    /// the later band's end.
    pub pairs: Duration,
    /// Of `grids`, listing the pairs under both their robots (a counting
    /// sort, on one thread), estimated as `grid_rebuild` is.
    pub pair_lists: Duration,
    /// The plan phase: every robot's decisions, obstacle avoidance and
    /// camera observations, and what each plan does to its own robot's
    /// fields (its move, pause, timer and thresholds).
    pub step: Duration,
    /// Of `step`, the IR scans (obstacle avoidance: the sensors' reading of
    /// the neighbours found in `grids`, and of the wall), estimated from a
    /// sample of robots ([`SAMPLE_EVERY`]), less the clock's own cost.
    pub avoid: Duration,
    /// Of `step`, the camera's queries (the nearest item; d and n at a
    /// decision), estimated as `avoid` is.
    pub observe: Duration,
    /// Applying what the plans do beyond their own robots (grips, drops,
    /// deliveries, task changes) in robot order, then the step's events.
    pub apply: Duration,
    /// The observer (recording the step).
    pub recording: Duration,
}

impl PhaseTimes {
    /// Adds one step's phases, from the clock read at each boundary.
    fn add(&mut self, [t0, t1, t2, t3, t4]: [Instant; 5]) {
        self.grids += t1 - t0;
        self.step += t2 - t1;
        self.apply += t3 - t2;
        self.recording += t4 - t3;
    }

    /// Adds one step's sampled sensing times, scaled to every robot and,
    /// when the plan phase ran on `threads` threads, to wall time (the
    /// samples are each thread's own time: their sum over threads, shared
    /// out evenly).
    fn add_sensing(&mut self, sampler: &Sampler, threads: usize) {
        let scale = SAMPLE_EVERY as f64 / threads.max(1) as f64;
        let part = |part: Sensing| Duration::from_nanos((sampler.total(part) as f64 * scale) as u64);
        self.avoid += part(Sensing::Avoid);
        self.observe += part(Sensing::Observe);
    }
}

/// With the phase clock, the grids phase of one step in this many is split
/// into its parts ([`PhaseTimes::grid_rebuild`], [`PhaseTimes::pairs`],
/// [`PhaseTimes::pair_lists`]): the steps 2, 6, 10, ..., never one that
/// moves the robots into spatial order (a multiple of 16). Two clock reads
/// more a step would add about 1 % to a 50-robot step.
pub const GRID_SAMPLE_EVERY: u64 = 4;

// A step that moves the robots into spatial order is a multiple of
// RESORT_EVERY, so of GRID_SAMPLE_EVERY, never 2 more than one.
const _: () = assert!(RESORT_EVERY.is_multiple_of(GRID_SAMPLE_EVERY));

/// With the phase clock, the sensing of one robot in this many is timed
/// (offset by the step, so every robot takes its turn): three clock reads
/// cost more than a short query, so timing every one would distort the
/// phase it measures; one in 64 adds about 1 % to it.
pub const SAMPLE_EVERY: usize = 64;

/// The two sensing parts of the plan phase that benchmarks time apart.
#[derive(Debug, Clone, Copy)]
enum Sensing {
    Avoid = 0,
    Observe = 1,
}

/// Reads the clock around the sensing parts of a plan, for benchmarks;
/// `()` reads nothing and compiles away, so the plan phase without a phase
/// clock is the one it always was.
trait Probe: Sync {
    fn time<T>(&self, i: usize, part: Sensing, f: impl FnOnce() -> T) -> T;
}

impl Probe for () {
    #[inline(always)]
    fn time<T>(&self, _: usize, _: Sensing, f: impl FnOnce() -> T) -> T {
        f()
    }
}

/// Times the sensing of every [`SAMPLE_EVERY`]-th robot of one step.
struct Sampler {
    offset: usize,
    /// Each thread's sums, by its pool index (modulo [`SAMPLER_SUMS`]).
    nanos: [Sums; SAMPLER_SUMS],
}

/// One thread's sums of [`Sensing`] times, on cache lines of its own: with
/// one sum for all threads, its line moved between the cores at every
/// sampled robot.
#[derive(Default)]
#[repr(align(128))]
struct Sums([AtomicU64; 2]);

/// Threads with sums of their own in a [`Sampler`] (more share them).
const SAMPLER_SUMS: usize = 8;

impl Sampler {
    fn new(step: u64) -> Self {
        Self { offset: step as usize, nanos: Default::default() }
    }

    /// The sum of `part`'s times over the threads.
    fn total(&self, part: Sensing) -> u64 {
        self.nanos.iter().map(|sums| sums.0[part as usize].load(Relaxed)).sum()
    }

    /// Whether robot `i` is in this step's sample.
    #[inline]
    fn picks(&self, i: usize) -> bool {
        // SAMPLE_EVERY is a power of two: the mask is the remainder.
        (i + self.offset) & (SAMPLE_EVERY - 1) == 0
    }
}

impl Probe for Sampler {
    #[inline]
    fn time<T>(&self, _: usize, part: Sensing, f: impl FnOnce() -> T) -> T {
        // Three reads: the first interval is one read's own cost in this
        // very context, taken off the second's.
        let sum = &self.nanos[rayon::current_thread_index().unwrap_or(0) % SAMPLER_SUMS].0[part as usize];
        let t0 = Instant::now();
        let t1 = Instant::now();
        let v = f();
        let t2 = Instant::now();
        let d = (t2 - t1).saturating_sub(t1 - t0).as_nanos() as u64;
        sum.fetch_add(d, Relaxed);
        v
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Action {
    None,
    Grip {
        item: u32,
        drop_radius: f64,
    },
    /// Drop the carried item where the robot stands.
    Drop,
    /// Deliver the carried item to the nest.
    Deliver,
}

/// Where a laden harvester's move ends its trip (drops its item).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Arrive {
    /// Not a laden harvester.
    Never,
    /// The step stops where the path crosses the circle of this radius.
    OnCircle(f64),
    /// The step drops where it lands, if that is inside this radius.
    Inside(f64),
}

/// The distance along the unit direction `d` from (x, y), outside the
/// circle of radius `r` about the origin, to where the ray first meets it;
/// `None` when the ray misses it. Solves |p + f d|^2 = r^2 for the smaller
/// root f >= 0: f = -(p.d) - sqrt((p.d)^2 - (|p|^2 - r^2)).
fn crossing(x: f64, y: f64, d: Dir, r: f64) -> Option<f64> {
    let b = x * d.0 + y * d.1;
    let c = x * x + y * y - r * r;
    let disc = b * b - c;
    if disc < 0.0 || b >= 0.0 {
        return None;
    }
    Some(larger(-b - disc.sqrt(), 0.0))
}

/// One decision about cache ring `ring` (k = 1..M-1, from the outside in).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Choice {
    /// The cache ring decided about (never 0, so `Option<Choice>` costs no
    /// tag: plans are copied for every robot at every step).
    ring: NonZeroU8,
    /// The robot's new threshold for it.
    theta: f64,
    /// The task taken, if the robot changes task.
    to: Option<Task>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    /// A move's heading (after any wander turn and avoidance), its length
    /// and half its turn: the differential drive's noisy wheel speeds, the
    /// move still to be made ([`finish_move`]). Unused unless `moved`: a
    /// robot that does not move keeps its position and heading.
    heading: Dir,
    forward: f64,
    half_turn: f64,
    action: Action,
    /// Whether the robot moves ([`View::drive_to`]).
    moved: bool,
    /// The robot's decisions this step, in the order they are applied: the
    /// periodic one about its pick-up ring, then one about the ring it
    /// dropped in (only a relay robot can make both in one step).
    decisions: [Option<Choice>; 2],
    /// Whether the robot was active (not pausing) this step.
    active: bool,
    /// Counted, never read by the model: the robot wandered (unladen in its
    /// pick-up ring, no item in sight) and the IR scan turned it away.
    wandering: bool,
    avoided: bool,
}

impl Default for Plan {
    fn default() -> Self {
        Self {
            heading: (1.0, 0.0),
            forward: 0.0,
            half_turn: 0.0,
            action: Action::None,
            moved: false,
            decisions: [None; 2],
            active: false,
            wandering: false,
            avoided: false,
        }
    }
}

impl Plan {
    fn decided(mut self, first: Option<Choice>, then: Option<Choice>) -> Self {
        self.decisions = [first, then];
        self
    }
}

/// The robots' fields that no plan changes, as the plan phase reads them
/// (their own fields are the parts' [`OwnFields`]).
#[derive(Clone, Copy)]
struct Shared<'a> {
    alive: &'a [bool],
    task: &'a [Task],
    carrying: &'a [u32],
    drop_radius: &'a [f64],
    /// [`Robots::order`].
    order: &'a [u32],
}

impl<'a> Shared<'a> {
    /// The index of the robot in `slot` ([`Robots::id`]).
    #[inline]
    fn id(self, slot: usize) -> usize {
        id_of(self.order, slot)
    }
}

/// Robot `i`'s own state as the plan reads it: its position, heading and
/// distance from the centre read once, the rest field by field from the
/// state's arrays as it is needed. (Read from a record of all of each
/// robot's fields built first, the paper's 50 robots were 10-15 % slower:
/// bench, interleaved runs.)
#[derive(Clone, Copy)]
struct Arrays<'a> {
    r: &'a Shared<'a>,
    /// The robot's part (in which it is robot `i - own.first`).
    own: &'a OwnRead<'a>,
    i: usize,
    /// The position, its distance from the centre and the heading, which a
    /// plan reads in several places: read (and the distance computed) once,
    /// where each read of the arrays checked its index (-24 instructions a
    /// robot-step in the paper's arena, callgrind).
    x: f64,
    y: f64,
    rad: f64,
    dir: Dir,
}

impl<'a> Arrays<'a> {
    /// Robot `j` of the part `own` (slot `own.first + j`).
    #[inline(always)]
    fn new(r: &'a Shared<'a>, own: &'a OwnRead<'a>, j: usize) -> Self {
        let (x, y) = (own.x[j], own.y[j]);
        Self { r, own, i: own.first + j, x, y, rad: norm(x, y), dir: (own.dir_x[j], own.dir_y[j]) }
    }
    #[inline(always)]
    fn x(self) -> f64 {
        self.x
    }
    #[inline(always)]
    fn y(self) -> f64 {
        self.y
    }
    #[inline(always)]
    fn rad(self) -> f64 {
        self.rad
    }
    #[inline(always)]
    fn dir(self) -> Dir {
        self.dir
    }
    #[inline(always)]
    fn drop_radius(self) -> f64 {
        self.r.drop_radius[self.i]
    }
    #[inline(always)]
    fn carrying(self) -> u32 {
        self.r.carrying[self.i]
    }
    #[inline(always)]
    fn timer(self) -> u32 {
        self.own.timer[self.i - self.own.first]
    }
    #[inline(always)]
    fn task(self) -> Task {
        self.r.task[self.i]
    }
    /// The threshold about cache ring `k` (from 1).
    #[inline(always)]
    fn theta(self, k: usize) -> f64 {
        self.own.theta[(self.i - self.own.first) * self.own.per + k - 1]
    }
}

/// Constants derived once from the scenario.
#[derive(Debug, Clone)]
struct Consts {
    /// The number of tasks M.
    m: usize,
    /// Ring radii r0..rM (`arena.ring_radii`); entries past M unused.
    radii: [f64; MAX_TASKS + 1],
    /// The least squared distance from the centre in each ring past the
    /// nest, 1..=M (index ring - 1, [`root_reaches`]): a square's ring
    /// without its root ([`Consts::ring_of_square`]); entries past M - 1
    /// unused.
    reach: [f64; MAX_TASKS],
    cache: f64,
    wall: f64,
    /// The least squared distance from the centre beyond the wall
    /// ([`root_exceeds`]).
    wall_sq: f64,
    radius: f64,
    diameter: f64,
    /// Each stage's speed, outer to inner.
    speeds: [f64; MAX_TASKS],
    /// Eq 19's target for the inner task of each cache ring k (index k).
    known_targets: [f64; MAX_TASKS],
    camera: f64,
    ir_range: f64,
    ir_reach: f64,
    noise: f64,
    /// The largest bearing error, rad (`noise` x the bearing noise scale).
    bearing_noise: f64,
    wander: f64,
    drop_rule: DropRule,
    /// `swarm.partition`: false, every robot delivers its own item.
    partition: bool,
    /// `policy.storing_update_period`.
    period: Divisor,
}

impl Consts {
    fn new(p: &CheckedScenario) -> Self {
        let s = p.scenario();
        let m = p.tasks();
        let radius = 0.5 * s.swarm.robot_diameter;
        let mut radii = [0.0; MAX_TASKS + 1];
        radii[..=m].copy_from_slice(&s.arena.ring_radii());
        let mut speeds = [0.0; MAX_TASKS];
        // `swarm.speed_reading`: the wheels' mean speed, or their top one.
        let speed = match s.swarm.speed_reading {
            SpeedReading::Mean => s.swarm.speed,
            SpeedReading::Max => s.swarm.speed / (1.0 + s.swarm.noise),
        };
        for (v, f) in speeds.iter_mut().zip(p.speed_factors()) {
            *v = speed * f;
        }
        let mut known_targets = [0.0; MAX_TASKS];
        if s.policy.kind == PolicyKind::KnownTarget {
            for (k, t) in known_targets.iter_mut().enumerate().take(m).skip(1) {
                *t = p.known_target_of(k);
            }
        }
        let wall = s.arena.harvest_outer_radius - radius;
        let mut reach = [0.0; MAX_TASKS];
        for (t, &r) in reach.iter_mut().zip(&radii[..m]) {
            *t = root_reaches(r);
        }
        Self {
            m,
            radii,
            reach,
            cache: s.arena.cache_outer_radius,
            wall,
            wall_sq: root_exceeds(wall),
            radius,
            diameter: s.swarm.robot_diameter,
            speeds,
            known_targets,
            camera: s.swarm.camera_range,
            ir_range: s.swarm.ir_range,
            ir_reach: s.swarm.ir_range + s.swarm.robot_diameter,
            noise: s.swarm.noise,
            // 90 deg / 90 = 1 exactly, so the default is noise x pi/2 to the bit.
            bearing_noise: s.swarm.noise * (FRAC_PI_2 * (s.swarm.bearing_noise_scale_deg / 90.0)),
            wander: s.swarm.wander_turn,
            drop_rule: s.swarm.drop_rule,
            partition: s.swarm.partition,
            period: Divisor::new(s.policy.storing_update_period),
        }
    }

    /// The ring at distance `r` from the centre (0 nest .. M harvest):
    /// `geometry::ring_of`, with the paper's arena (two comparisons, summed
    /// without a branch: the robots meet the rings in no order, and the
    /// chained comparisons mispredicted) as its own case.
    #[inline]
    fn ring(&self, r: f64) -> usize {
        if self.m == 2 {
            usize::from(r >= self.radii[0]) + usize::from(r >= self.radii[1])
        } else {
            ring_of(&self.radii[..=self.m], r)
        }
    }

    /// [`Consts::ring`] of the root of `s` (a squared distance from the
    /// centre), without taking it ([`ring_of_square`]; the paper's arena
    /// as its own case, as there).
    #[inline]
    fn ring_of_square(&self, s: f64) -> usize {
        if self.m == 2 {
            usize::from(s >= self.reach[0]) + usize::from(s >= self.reach[1])
        } else {
            ring_of_square(&self.reach[..self.m], s)
        }
    }

    /// The ring where the task at `stage` picks up: M - stage (the harvest
    /// ring for harvesting, cache `stage` for the others).
    #[inline]
    fn pick_ring(&self, stage: usize) -> usize {
        self.m - stage
    }
}

/// A divisor fixed for a run, whose test "d divides n" takes one
/// multiplication instead of a division (Lemire, Kaser and Kurz, "Faster
/// remainder by direct computation", 2019): with c = ceil(2^64 / d), for n
/// and d below 2^32, d divides n exactly when n c mod 2^64 < c. Every
/// robot outside harvesting tests its timer against the update period
/// every step, and a 64-bit division takes tens of cycles.
#[derive(Debug, Clone, Copy)]
struct Divisor {
    d: u64,
    /// ceil(2^64 / d), or 0 where the test does not apply (d = 1, whose c
    /// is 2^64, or d from 2^32 up): then `%`.
    c: u64,
}

impl Divisor {
    fn new(d: u64) -> Self {
        let c = if (2..=u64::from(u32::MAX)).contains(&d) { u64::MAX / d + 1 } else { 0 };
        Self { d, c }
    }

    /// Whether `n` is a multiple of the divisor.
    #[inline]
    fn divides(self, n: u64) -> bool {
        if self.c != 0 && n <= u64::from(u32::MAX) {
            n.wrapping_mul(self.c) < self.c
        } else {
            n.is_multiple_of(self.d)
        }
    }
}

/// Sensor k of 8 looks at bearing -90 + k * 180/7 deg; `SENSOR_COS[k]` is
/// the cosine of that bearing and `SENSOR_BOUNDARY_SINES[k]` the sine of the
/// bearing half-way between sensors k and k+1.
// cos(-90 + k * 180/7 deg) = sin(k pi/7), tabulated (const fn has no sin).
const SENSOR_COS: [f64; 8] = [
    0.0,
    0.433_883_739_117_558_1,
    0.781_831_482_468_029_8,
    0.974_927_912_181_823_6,
    0.974_927_912_181_823_6,
    0.781_831_482_468_029_8,
    0.433_883_739_117_558_1,
    0.0,
];
/// sin(-90 + (k + 1/2) * 180/7 deg) = -cos((k + 1/2) pi/7) for k = 0..7.
const SENSOR_BOUNDARY_SINES: [f64; 7] = [
    -0.974_927_912_181_823_6,
    -0.781_831_482_468_029_8,
    -0.433_883_739_117_558_1,
    0.0,
    0.433_883_739_117_558_1,
    0.781_831_482_468_029_8,
    0.974_927_912_181_823_6,
];

/// Below this many robots the plan phase runs on one thread (rayon's
/// overhead would dominate). From this many on it runs in parallel. A plan
/// depends only on the previous state and the robot, so the results are
/// the same either way.
const PARALLEL_MIN_ROBOTS: usize = 4096;

/// From this many robots on, every [`RESORT_EVERY`] steps the robots are
/// moved into the robot grid's order ([`Robots::order`] keeps who is
/// where), so that the robots planned one after the other (and those of
/// one thread) are neighbours and share what they read. A robot's stream,
/// its claims, the order in which its IR scan meets its neighbours and its
/// rows in the outputs go by its index: results are the same in any slots
/// (`tests/runs.rs`). Measured against robots in index order
/// (2026-12-20, `bench --density-preserving`, min of interleaved runs):
/// 10^4 robots on 2 threads 87.1 -> 79.0 ns, on 1 thread 151.7 -> 137.8
/// (8 and 6 runs); 10^6 robots on 1 thread 293.2 -> 243.7 (2 runs, 20
/// steps).
///
/// It replaced the plan phase in cell order from 2^14 robots on, which
/// visited the robots in the robot grid's order through a copy of their
/// own state gathered into it, and gathered the plans back. In spatial
/// order the robots are planned where they are stored, so both gathers
/// went: 10^5 robots 204.9 -> 183.1 ns on 1 thread and 111.1 -> 99.3 on
/// 2 (4 runs), 10^6 robots 269.4 -> 261.1 on 1 and 171.3 -> 125.4 on 2 (2
/// runs, 20 steps).
const SPATIAL_MIN_ROBOTS: usize = PARALLEL_MIN_ROBOTS;

/// Steps between two moves into spatial order. A robot moves about
/// `speed` (10 cm in the paper) a step, a tenth of a robot grid cell, so
/// the order mostly holds in between. Every 4 steps was slower (10^4
/// robots on 2 threads: min 86.9 against 78.1 ns, 8 interleaved runs),
/// every 8 the same (79.2 against 79.6; 10^5 robots on 1 thread over 64
/// steps 165.9 against 167.3), every 32 slower (82.5; 191.9).
const RESORT_EVERY: u64 = 16;

/// Scratch for stepping: spatial grids and plan buffers. Never serialised.
///
/// Robots are named by slot inside a step (`i`: the state's arrays, the
/// robot grid's ids, `plans[i]`); by index ([`Robots::id`]) wherever a
/// result depends on who a robot is: its stream, its claims, the order in
/// which the IR scan meets its neighbours, the task changes listed.
///
/// Nothing in a stepper carries information from one step to the next, so
/// a fresh `Stepper::new(params)` continues any state exactly as the one
/// that produced it (which is why a [`Snapshot`](crate::snapshot::Snapshot)
/// holds no stepper). Field by field:
/// - `consts` and `parallel_min` are fixed at construction (from the
///   parameters; the threshold only picks the thread layout, not results);
/// - `band_row` carries from step to step where two threads cut the robot
///   grid's rows for the pairs, which are the same for any row;
/// - the grids (robots, and the items of each ring) and the counts
///   `lying` and `in_ring` are cleared and refilled from the state at the
///   start of every step (`rebuild_grids`; `Grid::finish` rewrites every
///   cell start and every slot it reads);
/// - `plans[i]` is rewritten for every robot in the plan phase before it
///   is read (removed robots get the default plan, which does nothing);
/// - `reaching`, `spare` and `moved_from` are scratch, rewritten whole
///   where used;
/// - `near_start` and `neighbours` are rebuilt at the start of every step
///   from that step's robot grid (`find_neighbours`), and `pairs` is
///   scratch read only up to where that step's pairs end;
/// - `changes` and `claimed` are reset at the start of `apply`, and
///   `beyond` is rewritten for every robot in the plan phase
///   (`OwnFields::plan_and_apply`).
///
/// The snapshot tests (`tests/snapshot.rs`) check it: a resumed repeat, on
/// a fresh stepper, ends in the bytes of an uninterrupted one.
#[derive(Debug, Clone)]
pub struct Stepper {
    consts: Consts,
    robots_grid: Grid,
    /// The items lying in ring j (1..=M) are in `items[j - 1]`.
    items: Vec<Grid>,
    /// Items lying in each ring (index = ring), for known-target.
    lying: [u32; MAX_TASKS + 1],
    /// Robots of each stage inside their pick-up ring, for known-target.
    in_ring: [u32; MAX_TASKS],
    /// Robots of each stage anywhere, for known-target's `all-storers`.
    of_stage: [u32; MAX_TASKS],
    /// Plans in slot order, as `apply` reads them.
    plans: Vec<Plan>,
    changes: Vec<TaskChange>,
    claimed: Vec<bool>,
    parallel_min: usize,
    /// Per robot, whether this step's plan reaches beyond the robot's own
    /// fields (`apply`'s second pass).
    beyond: Vec<bool>,
    /// Robots a part of the plan phase ([`PART`]; tests lower it).
    part: usize,
    /// The slots of the robots whose plans reach beyond them, in index
    /// order (`apply`'s second pass).
    reaching: Vec<u32>,
    /// From this many robots on, the robots are kept in spatial order
    /// ([`SPATIAL_MIN_ROBOTS`]; tests lower it).
    spatial_min: usize,
    /// The arrays that robots are moved through into spatial order, and
    /// the slot each new slot's robot comes from.
    spare: Robots,
    moved_from: Vec<u32>,
    /// The pairs of robots within IR reach of each other this step (robot
    /// grid slots, [`Grid::close_pairs`]), found in two bands of rows.
    pairs: [Vec<(u32, u32)>; 2],
    /// Each robot's neighbours within IR reach (robot grid slots, in the
    /// order in which its IR scan meets them): robot i's are
    /// `neighbours[near_start[i]..near_start[i + 1]]` (i its slot).
    near_start: Vec<u32>,
    neighbours: Vec<u32>,
    /// The phase times, when a benchmark asked for them.
    clock: Option<PhaseTimes>,
    /// Whether `in_ring` and `of_stage` are counted (known-target only;
    /// otherwise they stay 0 and are never read).
    count_workers: bool,
    /// On two threads, the first row of the robot grid's lower band of
    /// pairs (0: not yet set, half the rows), moved each step towards the
    /// row at which the two sides of the grids' fork end together
    /// ([`Stepper::grids_and_neighbours`]); any row finds the same pairs.
    band_row: usize,
}

/// What the plan phase reads: the previous state, the grids, the constants.
#[derive(Clone, Copy)]
struct View<'a, P> {
    /// Times the sensing parts for benchmarks (`()`: not timed).
    probe: &'a P,
    p: &'a CheckedScenario,
    c: &'a Consts,
    r: Shared<'a>,
    robots: &'a Grid,
    items: &'a [Grid],
    /// Items lying in each ring and each stage's robots inside their
    /// pick-up ring (for known-target).
    lying: &'a [u32; MAX_TASKS + 1],
    in_ring: &'a [u32; MAX_TASKS],
    of_stage: &'a [u32; MAX_TASKS],
    /// Each robot's neighbours within IR reach ([`Stepper`]'s
    /// `near_start` and `neighbours`).
    near: (&'a [u32], &'a [u32]),
    key: u64,
}

#[inline]
fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What a robot's draw in a step is for: each has its own place in the
/// robot's stream ([`Stream`]), whatever else the robot draws that step.
#[derive(Clone, Copy, Debug)]
#[repr(u64)]
enum Draw {
    /// The periodic decision about the pick-up ring ([`View::decide`]).
    Periodic,
    /// The decision after a drop.
    Dropped,
    /// Where in its drop ring a gripped item is to be dropped.
    DropRadius,
    /// The bearing's noise ([`View::sense_bearing`]).
    Bearing,
    /// The wander turn.
    Wander,
    /// The turn back into the task's ring.
    Back,
    /// The left wheel's noise.
    LeftWheel,
    /// The right wheel's noise.
    RightWheel,
    /// The IR reading of the wall.
    Wall,
    /// The coin of an even push ([`View::avoid`]).
    Coin,
    /// The IR reading of the k-th robot the scan meets: `Neighbour + k`.
    Neighbour,
}

/// A robot's random numbers within one step, counter-based: the draw for
/// `slot` is `mix(s0 + (slot + 1) C)`, wyrand's step and mix (Wang Yi's
/// wyhash), where s0 is the robot's seed for the step, `splitmix(key ^ id
/// K)`. Each draw has its own slot ([`Draw`]), so any draw can be made from
/// (key, id, slot) alone, in any order, by any pass over the robots. One
/// splitmix a robot-step and four instructions a draw, where the 128-bit
/// PCG it replaced took two splitmixes to seed and about nine a draw, in
/// sequence (MODEL.md).
#[derive(Clone, Copy, Debug)]
struct Stream(u64);

impl Stream {
    /// Robot `id`'s numbers in the step with key `key`.
    #[inline]
    fn of(key: u64, id: usize) -> Self {
        Stream(splitmix(key ^ (id as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93)))
    }

    /// The 64 random bits of `slot`.
    #[inline]
    fn bits(self, slot: u64) -> u64 {
        let s = self.0.wrapping_add((slot + 1).wrapping_mul(0xA076_1D64_78BD_642F));
        let t = u128::from(s) * u128::from(s ^ 0xE703_7ED1_A0B4_28DB);
        (t >> 64) as u64 ^ t as u64
    }

    /// A uniform number in [0, 1), on the grid of 2^-53.
    #[inline]
    fn unit(self, d: Draw) -> f64 {
        (self.bits(d as u64) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in [-1, 1), on the grid of 2^-52: `slot`'s.
    #[inline]
    fn sym_at(self, slot: u64) -> f64 {
        ((self.bits(slot) as i64) >> 11) as f64 * (1.0 / (1u64 << 52) as f64)
    }

    /// A uniform number in [-1, 1).
    #[inline]
    fn sym(self, d: Draw) -> f64 {
        self.sym_at(d as u64)
    }

    /// A fair coin.
    #[inline]
    fn coin(self, d: Draw) -> bool {
        (self.bits(d as u64) as i64) < 0
    }
}

impl Stepper {
    /// Scratch sized for the scenario.
    pub fn new(params: &CheckedScenario) -> Self {
        let s = params.scenario();
        let c = Consts::new(params);
        let (half, cell) = params.grid_layout();
        // Items are only ever asked for within the camera's range (closest
        // item, demand d), never within IR range: half the camera range
        // makes those queries read 5 rows of cells instead of 7, and the
        // 3x3 block of `Grid::nearest` catch more hits (bench --paper: -5 %).
        // Never finer than the robot grid, so validation's cell budget holds.
        let item_cell = cell.max(0.5 * s.swarm.camera_range);
        // Ring j's items lie inside radius r_j, so its grid need cover only
        // that square (a query from outside it clamps to its edge cells and
        // finds the same items: `Grid` answers do not depend on the layout).
        // A chain's inner rings then cost cells in proportion to their area.
        let items = (1..=c.m)
            .map(|j| {
                Grid::new(if j == c.m { half } else { c.radii[j] + s.swarm.robot_diameter }, item_cell)
                    .unordered()
                    .scattered()
            })
            .collect();
        Self {
            consts: c,
            robots_grid: Grid::new(half, cell),
            items,
            lying: [0; MAX_TASKS + 1],
            in_ring: [0; MAX_TASKS],
            of_stage: [0; MAX_TASKS],
            plans: Vec::new(),
            // At most one change per robot per step: never grows.
            changes: Vec::with_capacity(s.swarm.robots as usize),
            claimed: vec![false; s.swarm.objects as usize],
            parallel_min: PARALLEL_MIN_ROBOTS,
            count_workers: s.policy.kind == PolicyKind::KnownTarget,
            beyond: Vec::new(),
            part: PART,
            reaching: Vec::new(),
            spatial_min: SPATIAL_MIN_ROBOTS,
            spare: Robots::default(),
            moved_from: Vec::new(),
            // Reserved so that warm steps do not allocate: a step's
            // neighbours are fewer than its robots but in crowds (`pairs`
            // grow as needed and keep their length).
            pairs: [Vec::new(), Vec::new()],
            near_start: Vec::with_capacity(s.swarm.robots as usize + 2),
            neighbours: Vec::with_capacity(2 * s.swarm.robots as usize),
            clock: None,
            band_row: 0,
        }
    }

    /// Times each phase of every step from now on (benchmarks; a few clock
    /// reads per step, no effect on results): see [`Stepper::phase_times`].
    pub fn with_phase_clock(mut self) -> Self {
        self.clock = Some(PhaseTimes::default());
        self
    }

    /// The phase times summed since [`Stepper::with_phase_clock`] (None
    /// without it).
    pub fn phase_times(&self) -> Option<PhaseTimes> {
        self.clock
    }

    /// Forces the plan phase to run in parallel from `n` robots on (tests
    /// use it to show that threading does not change results).
    pub fn with_parallel_min(mut self, n: usize) -> Self {
        self.parallel_min = n;
        self
    }

    /// Keeps the robots in spatial order from `n` robots on (tests use it
    /// to show that the robots' slots do not change results).
    pub fn with_spatial_min(mut self, n: usize) -> Self {
        self.spatial_min = n;
        self
    }

    /// Makes the plan phase, which also applies each plan to its robot's
    /// own fields, take its robots in parts of `n` (at least 1; tests use
    /// it to show that the split does not change results).
    pub fn with_apply_part(mut self, n: usize) -> Self {
        self.part = n.max(1);
        self
    }

    fn rebuild_grids(&mut self, state: &SwarmState, parallel: bool) {
        let Self { consts: c, robots_grid, items, lying, in_ring, of_stage, count_workers, .. } = self;
        let (c, count_workers) = (&*c, *count_workers);
        // The robot grid and the item grids read disjoint state and write
        // disjoint scratch: for large swarms they are rebuilt side by side
        // (on two cores the serial part of a step nearly halves; the same
        // work either way, so one thread loses nothing).
        if parallel {
            fork(
                || rebuild_robot_grid(c, state, robots_grid, in_ring, of_stage, count_workers),
                || rebuild_item_grids(c, state, items, lying),
            );
        } else {
            rebuild_robot_grid(c, state, robots_grid, in_ring, of_stage, count_workers);
            rebuild_item_grids(c, state, items, lying);
        }
    }

    /// Advances `state` by one step and reports it to `observer`. Events of
    /// the new step are applied before the observer sees it.
    pub fn step<R: Rng + ?Sized, O: Observer + ?Sized>(
        &mut self,
        params: &CheckedScenario,
        state: &mut SwarmState,
        rng: &mut R,
        observer: &mut O,
    ) {
        if state.robots.len() < self.parallel_min || rayon::current_num_threads() == 1 {
            return self.step_on(params, state, rng, observer);
        }
        let stop = AtomicBool::new(false);
        let caller = rayon::current_thread_index();
        rayon::in_place_scope(|s| {
            s.spawn(|_| keep_warm(&stop, caller));
            // Set even if the step panics, so that the scope's wait for the
            // helper ends and the panic is passed on.
            let _stop = Raised(&stop);
            self.step_on(params, state, rng, observer);
        });
    }

    /// [`Stepper::step`], in the pool's threads as they come.
    fn step_on<R: Rng + ?Sized, O: Observer + ?Sized>(
        &mut self,
        params: &CheckedScenario,
        state: &mut SwarmState,
        rng: &mut R,
        observer: &mut O,
    ) {
        let timed = self.clock.is_some();
        let tick = || timed.then(Instant::now);
        let t0 = tick();
        // Robot slots never change in number (a removed robot keeps its
        // slot), so this holds for every phase of the step.
        let robots = state.robots.len();
        let parallel = robots >= self.parallel_min;
        // This step's grids phase split into its parts (the phase clock's
        // sample of steps).
        let split = timed && state.step % GRID_SAMPLE_EVERY == 2;
        let resort = robots >= self.spatial_min && state.step.is_multiple_of(RESORT_EVERY);
        let (rebuilt, paired) =
            if parallel && !resort && self.consts.ir_range > 0.0 && rayon::current_num_threads() > 1 {
                self.grids_and_neighbours(state, robots, split)
            } else {
                self.rebuild_grids(state, parallel);
                let rebuilt = split.then(Instant::now);
                if resort {
                    let from = tick();
                    self.put_in_spatial_order(&mut state.robots);
                    if let (Some(times), Some(from)) = (&mut self.clock, from) {
                        times.spatial_order += from.elapsed();
                    }
                }
                (rebuilt, self.find_neighbours(robots, parallel, split))
            };
        let t1 = tick();
        if let (Some(times), Some(t0), Some(rebuilt), Some(paired), Some(t1)) =
            (&mut self.clock, t0, rebuilt, paired, t1)
        {
            let scaled = |d: Duration| d * GRID_SAMPLE_EVERY as u32;
            times.grid_rebuild += scaled(rebuilt - t0);
            times.pairs += scaled(paired - rebuilt);
            times.pair_lists += scaled(t1 - paired);
        }
        let key: u64 = rng.random();
        let sampler = timed.then(|| Sampler::new(state.step));
        self.plans.resize(robots, Plan::default());
        self.beyond.resize(robots, false);
        {
            let c = &self.consts;
            let SwarmState { robots: r, wandering_steps, avoidance_turns, .. } = &mut *state;
            let Robots {
                x,
                y,
                dir_x,
                dir_y,
                pause,
                timer,
                theta,
                alive,
                task,
                carrying,
                drop_radius,
                order,
                ..
            } = r;
            let shared = Shared { alive, task, carrying, drop_radius, order };
            let own = OwnFields {
                first: 0,
                x,
                y,
                dir_x,
                dir_y,
                pause,
                timer,
                theta,
                beyond: &mut self.beyond,
                plans: &mut self.plans,
            };
            let view = View {
                probe: &(),
                p: params,
                c,
                r: shared,
                robots: &self.robots_grid,
                items: &self.items,
                lying: &self.lying,
                in_ring: &self.in_ring,
                of_stage: &self.of_stage,
                near: (&self.near_start, &self.neighbours),
                key,
            };
            let (per, wall) = (c.m - 1, (c.wall, c.wall_sq));
            // Only the sample's plans go through the timed view, so every
            // other robot runs the very code of a step without the clock:
            // with the clock's test inside every plan, `bench` at 10^4
            // robots measured the step 11-13 % slower than without it
            // (min 155.1 against 137.6 ns on 1 thread, 117.4 against 96.6
            // on 2; 6 and 10 interleaved runs).
            let (wandering, avoided) = match &sampler {
                Some(sampler) => {
                    let timed = view.with_probe(sampler);
                    let plan = |me: Arrays, out: &mut Plan| {
                        if sampler.picks(me.i) {
                            timed.plan(me, out)
                        } else {
                            view.plan(me, out)
                        }
                    };
                    plan_in_parts(own, (self.part, per), parallel, |own| {
                        own.plan_and_apply(&shared, &plan, (per, wall))
                    })
                }
                None => {
                    let plan = |me: Arrays, out: &mut Plan| view.plan(me, out);
                    plan_in_parts(own, (self.part, per), parallel, |own| {
                        own.plan_and_apply(&shared, &plan, (per, wall))
                    })
                }
            };
            *wandering_steps += wandering;
            *avoidance_turns += avoided;
        }
        let t2 = tick();
        self.apply(params, state, rng);
        state.step += 1;
        apply_events(params, state);
        let t3 = tick();
        observer.on_step(params, state, &self.changes);
        if let (Some(times), Some(t0), Some(t1), Some(t2), Some(t3)) = (&mut self.clock, t0, t1, t2, t3) {
            times.add([t0, t1, t2, t3, Instant::now()]);
            if let Some(sampler) = &sampler {
                let threads = if parallel { rayon::current_num_threads() } else { 1 };
                times.add_sensing(sampler, threads);
            }
        }
    }

    /// Finds every robot's neighbours within IR reach for this step's IR
    /// scans, from the robot grid (whose ids are the robots' slots, after
    /// any move into spatial order): each pair once ([`Grid::close_pairs`],
    /// in two bands of rows on two threads when the step is `parallel`),
    /// then listed under both of its robots by a counting sort in the order
    /// the pairs were found. So a robot's list is in the grid's slot order:
    /// the order in which a query of its own, row by row, each row's cells
    /// left to right, met them. With `split`, the time at which the pairs
    /// were found and their listing began (the phase clock).
    fn find_neighbours(&mut self, robots: usize, parallel: bool, split: bool) -> Option<Instant> {
        let Self { consts: c, robots_grid: grid, pairs, near_start: start, neighbours, band_row, .. } = self;
        let [upper, lower] = pairs;
        let (mut ends, dim) = ([0, 0], grid.dim());
        if c.ir_range > 0.0 {
            let reach = c.ir_reach;
            if parallel {
                // Cut where `grids_and_neighbours` cuts (any row finds the
                // same pairs).
                let row = band_row_of(*band_row, dim);
                let [u, l] = &mut ends;
                fork(
                    || *u = grid.close_pairs(reach, 0..row, upper, 0),
                    || *l = grid.close_pairs(reach, row..dim, lower, 0),
                );
            } else {
                ends = [grid.close_pairs(reach, 0..dim, upper, 0), 0];
            }
        }
        let paired = split.then(Instant::now);
        let found = [&upper[..ends[0]], &lower[..ends[1]]];
        list_neighbours(found, grid.ids(), robots, parallel, start, neighbours);
        paired
    }

    /// [`Stepper::rebuild_grids`] and [`Stepper::find_neighbours`] of a
    /// parallel step on more than one thread that does not move the robots
    /// into spatial order, with one fork for the grids and the pairs: the
    /// robot grid and then the upper band's pairs on one side, the item
    /// grids and then, once the robot grid is built, the lower band's on
    /// the other, the bands cut at `band_row`, which follows the two sides'
    /// times ([`balanced_row`]; at 10^4 robots it stays at rows 72-84 of
    /// 142). Forked apart, the robot grid's side waited for the item grids'
    /// at every step: at 10^4 robots on 2 threads the step went from 59.0 to
    /// 57.1 ns (min; median 63.1 to 61.6, 20 interleaved runs), and `bench
    /// --ceiling`'s stepper from 56.4-59.6 to 55.4-56.3 (4 rounds); at 10^5
    /// and 10^6 equal within the noise. With `split`, the times at which the
    /// later of the grids was built and the pairs were found.
    fn grids_and_neighbours(
        &mut self,
        state: &SwarmState,
        robots: usize,
        split: bool,
    ) -> (Option<Instant>, Option<Instant>) {
        let Self {
            consts: c,
            robots_grid,
            items,
            lying,
            in_ring,
            of_stage,
            count_workers,
            pairs,
            near_start: start,
            neighbours,
            band_row,
            ..
        } = self;
        let (c, count_workers, reach) = (&*c, *count_workers, c.ir_reach);
        // The grid's size does not change with its points.
        let row = band_row_of(*band_row, robots_grid.dim());
        let from = Instant::now();
        let (mut upper_end, mut lower_end) = (from, from);
        let [upper, lower] = pairs;
        // The robot grid once built, and whether its side has ended (so
        // that the other does not wait for a side that panicked).
        let (built, over) = (OnceLock::new(), AtomicBool::new(false));
        let ((mut robots_built, mut items_built), mut ends) = ((None, None), [0, 0]);
        let [u, l] = &mut ends;
        fork(
            || {
                let _over = Raised(&over);
                rebuild_robot_grid(c, state, robots_grid, in_ring, of_stage, count_workers);
                robots_built = split.then(Instant::now);
                let grid: &Grid = robots_grid;
                built.get_or_init(|| grid);
                *u = grid.close_pairs(reach, 0..row, upper, 0);
                upper_end = Instant::now();
            },
            || {
                rebuild_item_grids(c, state, items, lying);
                items_built = split.then(Instant::now);
                let grid = loop {
                    if let Some(&grid) = built.get() {
                        break grid;
                    }
                    if over.load(Acquire) {
                        // Ended, having built the grid (seen now) or not
                        // (it panicked, and the fork passes that on).
                        match built.get() {
                            Some(&grid) => break grid,
                            None => return,
                        }
                    }
                    std::hint::spin_loop();
                };
                *l = grid.close_pairs(reach, row..grid.dim(), lower, 0);
                lower_end = Instant::now();
            },
        );
        *band_row = balanced_row(row, robots_grid.dim(), (upper_end - from, lower_end - from));
        let paired = split.then(Instant::now);
        let found = [&upper[..ends[0]], &lower[..ends[1]]];
        list_neighbours(found, robots_grid.ids(), robots, true, start, neighbours);
        (robots_built.max(items_built), paired)
    }

    /// Moves the robots into the robot grid's order (the removed ones after
    /// them, as they were) and renames the grid's points by their new slots.
    fn put_in_spatial_order(&mut self, r: &mut Robots) {
        let from = &mut self.moved_from;
        from.clear();
        from.extend_from_slice(self.robots_grid.ids());
        from.extend((0..r.len() as u32).filter(|&i| !r.alive[i as usize]));
        r.reorder(from, self.consts.m - 1, &mut self.spare);
        self.robots_grid.rename_by_slot();
    }

    /// Applies what this step's plans (`plans`, slot order) do beyond their
    /// own robots, the second of two passes that give the state of applying
    /// them robot by robot in index order. The first, what each robot's
    /// plan does to its own fields alone (its move, pause, timer and
    /// thresholds), was done with the plans, part by part
    /// ([`OwnFields::plan_and_apply`]); this one, on this thread in index
    /// order, applies what reaches beyond a robot (grips, drops, deliveries
    /// and task changes, which draw on the step's stream and claim items
    /// first come, first served), for the few robots whose plans have any
    /// (`beyond`). Within one robot the order is the serial one's: its timer
    /// counts before a task change resets it, no part of the second pass
    /// reads what the first wrote but the position a drop leaves its item
    /// at, and thresholds are read only by their own robot's next plan.
    /// (One pass robot by robot, acting as it went, took 4 more
    /// instructions a robot-step in the paper's arena and 11 more at 10^3
    /// robots, callgrind: its indexing into the state was checked at every
    /// robot, the first pass's slices are checked once.)
    fn apply<R: Rng + ?Sized>(&mut self, params: &CheckedScenario, state: &mut SwarmState, rng: &mut R) {
        let delay = params.scenario().policy.task_change_delay as u32;
        self.changes.clear();
        self.claimed.iter_mut().for_each(|x| *x = false);
        let c = &self.consts;
        let step = state.step + 1;
        let SwarmState { robots: r, items, task_changes, nest_deliveries, .. } = state;
        // In index order (first come, first served), whatever the robots'
        // slots.
        let mut reaching = std::mem::take(&mut self.reaching);
        reaching.clear();
        marked(&self.beyond, &mut reaching);
        if !r.in_index_order() {
            reaching.iter_mut().for_each(|slot| *slot = r.order[*slot as usize]);
            reaching.sort_unstable();
            reaching.iter_mut().for_each(|id| *id = r.slot_of[*id as usize]);
        }
        for &i in &reaching {
            let i = i as usize;
            let plan = &self.plans[i];
            act(c, r, items, &mut self.claimed, nest_deliveries, rng, i, plan.action);
            for to in plan.decisions.iter().flatten().filter_map(|choice| choice.to) {
                switch(r, items, i, to, delay, (step, task_changes, &mut self.changes));
            }
        }
        self.reaching = reaching;
    }
}

/// The row that starts the lower band of pairs, from the stepper's
/// `band_row` (0: not yet set, half the rows) on a grid of `dim` rows.
fn band_row_of(band_row: usize, dim: usize) -> usize {
    if band_row == 0 {
        dim / 2
    } else {
        band_row.min(dim)
    }
}

/// The next step's `band_row`, from this step's `row` and the times at
/// which the upper and the lower side of the grids' fork ended: the side
/// that ended first takes more rows, about a quarter of its lead's share
/// of the rows (at least one), so that the row settles where they end
/// together and follows the swarm's moves.
fn balanced_row(row: usize, dim: usize, (upper, lower): (Duration, Duration)) -> usize {
    let total = (upper + lower).as_secs_f64();
    if total <= 0.0 || dim < 2 {
        return row.max(1);
    }
    let lead = (lower.as_secs_f64() - upper.as_secs_f64()) / total;
    if lead == 0.0 {
        return row.clamp(1, dim - 1);
    }
    let shift = ((lead.abs() * dim as f64 / 4.0) as usize).max(1);
    let row = if lead > 0.0 { row + shift } else { row.saturating_sub(shift) };
    row.clamp(1, dim - 1)
}

/// Lists the robots of the `pairs` (robot grid slots; the grid's `ids`
/// name their robots' slots) under both of their robots, in the order the
/// pairs come: robot i's neighbours are `neighbours[start[i]..start[i +
/// 1]]`. A counting sort: robot i's count goes to start[i + 2], the prefix
/// sum makes start[i + 1] the first place of robot i, and placing its
/// neighbours advances it to robot i + 1's (as `Grid::finish`).
///
/// When `parallel` and from [`LIST_SPLIT_MIN`] robots up, the robots'
/// slots are cut in two halves, each counted and placed on its own thread;
/// both read every pair, in the same order, for the ends in their half: the
/// same lists.
fn list_neighbours(
    pairs: [&[(u32, u32)]; 2],
    ids: &[u32],
    robots: usize,
    parallel: bool,
    start: &mut Vec<u32>,
    neighbours: &mut Vec<u32>,
) {
    start.clear();
    start.resize(robots + 2, 0);
    if !parallel || robots < LIST_SPLIT_MIN {
        // `count_ends` and `place_ends` over all the robots would do the
        // same, but their test of each end's half cost the phase about
        // 15 % (10^4 robots, 1 thread: min 1.42 against 1.22 ns a
        // robot-step, p25 1.50 against 1.34; 10 interleaved runs), so the
        // one pass keeps its own loops.
        let found = || pairs[0].iter().chain(pairs[1]);
        for &(a, b) in found() {
            start[ids[a as usize] as usize + 2] += 1;
            start[ids[b as usize] as usize + 2] += 1;
        }
        let total = running_sums(&mut start[2..], 0);
        neighbours.resize(total as usize, 0);
        for &(a, b) in found() {
            for (me, other) in [(a, b), (b, a)] {
                let cursor = &mut start[ids[me as usize] as usize + 1];
                neighbours[*cursor as usize] = other;
                *cursor += 1;
            }
        }
        return;
    }
    let half = robots / 2;
    let (mut front, mut back) = (0, 0);
    {
        let (a, b) = start[2..].split_at_mut(half);
        fork(
            || front = count_ends(pairs, ids, a, (0, half)),
            || back = count_ends(pairs, ids, b, (half, robots)),
        );
    }
    neighbours.resize((front + back) as usize, 0);
    // Robot `half`'s cursor, start[half + 1], is the back half's first (the
    // front's total).
    let (a, b) = start[1..].split_at_mut(half);
    let (out_a, out_b) = neighbours.split_at_mut(front as usize);
    fork(
        || place_ends(pairs, ids, a, out_a, (0, half), 0),
        || place_ends(pairs, ids, b, out_b, (half, robots), front),
    );
}

/// From this many robots on, [`list_neighbours`] counts and places the two
/// halves of the robots on two threads: at 10^6 robots its time went from
/// 5.2-5.6 to 3.0-3.2 ns a robot-step (2 threads, 4 interleaved runs); at
/// 10^4, where reading every pair twice costs more than the half saves, a
/// first version went from 1.3 to 1.9. (Not measured in between: 10^5
/// robots stay on one thread.)
const LIST_SPLIT_MIN: usize = 1 << 17;

/// [`list_neighbours`]' count of the robots `lo..hi` among the pairs' ends,
/// robot i's into `part[i - lo]`, then summed from 0; returns the total.
fn count_ends(pairs: [&[(u32, u32)]; 2], ids: &[u32], part: &mut [u32], (lo, hi): (usize, usize)) -> u32 {
    for &(a, b) in pairs.into_iter().flatten() {
        for me in [ids[a as usize] as usize, ids[b as usize] as usize] {
            // One compare: below `lo`, the difference wraps past `hi - lo`.
            if me.wrapping_sub(lo) < hi - lo {
                part[me - lo] += 1;
            }
        }
    }
    running_sums(part, 0)
}

/// [`list_neighbours`]' placing of the robots `lo..hi`: robot i's cursor
/// in `part[i - lo]` (all but the first, which the half before summed,
/// raised by `base` first), its places from `base` in `out`.
fn place_ends(
    pairs: [&[(u32, u32)]; 2],
    ids: &[u32],
    part: &mut [u32],
    out: &mut [u32],
    (lo, hi): (usize, usize),
    base: u32,
) {
    part.iter_mut().skip(1).for_each(|v| *v += base);
    for &(a, b) in pairs.into_iter().flatten() {
        for (me, other) in [(ids[a as usize] as usize, b), (ids[b as usize] as usize, a)] {
            if me.wrapping_sub(lo) < hi - lo {
                let cursor = &mut part[me - lo];
                out[(*cursor - base) as usize] = other;
                *cursor += 1;
            }
        }
    }
}

/// Appends to `out` the indices of the `marks` that are set, in order. The
/// marks are read eight at a time, as one word, and only a word with a mark
/// is looked into: about one robot in a hundred has a plan that reaches
/// beyond it, and the serial pass of the apply read every robot's mark one by
/// one (10-14 µs a step at 10^4 robots, most of that pass).
fn marked(marks: &[bool], out: &mut Vec<u32>) {
    let mut chunks = marks.chunks_exact(8);
    for (k, chunk) in chunks.by_ref().enumerate() {
        let word = u64::from_ne_bytes(std::array::from_fn(|b| u8::from(chunk[b])));
        if word != 0 {
            let base = (8 * k) as u32;
            out.extend((0..8).filter(|&b| chunk[b]).map(|b| base + b as u32));
        }
    }
    let base = (marks.len() - chunks.remainder().len()) as u32;
    out.extend(chunks.remainder().iter().enumerate().filter(|&(_, &m)| m).map(|(b, _)| base + b as u32));
}

/// The fields of robots `first..` that only their own plans change, their
/// plans and where the plans reaching beyond them are marked: a part of
/// the plan phase ([`OwnFields::plan_and_apply`]).
#[derive(Default)]
struct OwnFields<'a> {
    first: usize,
    x: &'a mut [f64],
    y: &'a mut [f64],
    dir_x: &'a mut [f64],
    dir_y: &'a mut [f64],
    pause: &'a mut [u32],
    timer: &'a mut [u32],
    /// `per` thresholds a robot.
    theta: &'a mut [f64],
    beyond: &'a mut [bool],
    plans: &'a mut [Plan],
}

/// A part's own fields as its plans read them ([`Arrays::new`]).
#[derive(Clone, Copy)]
struct OwnRead<'a> {
    first: usize,
    per: usize,
    x: &'a [f64],
    y: &'a [f64],
    dir_x: &'a [f64],
    dir_y: &'a [f64],
    timer: &'a [u32],
    theta: &'a [f64],
}

impl OwnFields<'_> {
    /// Plans these robots (`plan`, for the alive, active ones), then
    /// applies each plan to its robot's own fields: its move, pause, timer
    /// and thresholds, marking in `beyond` the robots whose plans reach
    /// beyond them (grips, drops, deliveries, task changes: the step's
    /// serial second pass). Returns the wandering steps and avoidance turns
    /// counted.
    ///
    /// A plan reads of the other robots only what no plan changes (their
    /// positions through the robot grid, which keeps its own copy; their
    /// tasks), so a part's plans are applied as soon as they are made, in
    /// a loop of their own: the moves' chains of dependent arithmetic
    /// ([`finish_move`]) overlap there, and the plans are read while they
    /// are in the cache. (Applied in a pass over all the plans after them,
    /// the plans of 10^4 robots and more were read back from memory, and
    /// on two threads partly from the other core's cache.)
    fn plan_and_apply(
        self,
        r: &Shared,
        plan: &impl Fn(Arrays, &mut Plan),
        (per, wall): (usize, (f64, f64)),
    ) -> (u64, u64) {
        let n = self.x.len();
        let first = self.first;
        {
            let read = OwnRead {
                first,
                per,
                x: self.x,
                y: self.y,
                dir_x: self.dir_x,
                dir_y: self.dir_y,
                timer: self.timer,
                theta: self.theta,
            };
            let (alive, pause) = (&r.alive[first..][..n], &self.pause[..n]);
            for (j, p) in self.plans[..n].iter_mut().enumerate() {
                if !alive[j] || pause[j] > 0 {
                    *p = Plan::default();
                } else {
                    plan(Arrays::new(r, &read, j), p);
                }
            }
        }
        let (mut wandering, mut avoided) = (0, 0);
        // The lengths checked once, so that the loop's indexing needs no
        // bounds checks.
        let (plans, alive, task) = (&self.plans[..n], &r.alive[first..][..n], &r.task[first..][..n]);
        let (x, y) = (&mut self.x[..n], &mut self.y[..n]);
        let (dir_x, dir_y) = (&mut self.dir_x[..n], &mut self.dir_y[..n]);
        let (pause, timer, beyond) = (&mut self.pause[..n], &mut self.timer[..n], &mut self.beyond[..n]);
        let theta = &mut self.theta[..n * per];
        for j in 0..n {
            beyond[j] = false;
            if !alive[j] {
                continue;
            }
            let plan = &plans[j];
            if !plan.active {
                pause[j] = pause[j].saturating_sub(1);
                continue;
            }
            wandering += u64::from(plan.wandering);
            avoided += u64::from(plan.avoided);
            if plan.moved {
                let (nx, ny, nd) = finish_move(x[j], y[j], plan, wall);
                (x[j], y[j], dir_x[j], dir_y[j]) = (nx, ny, nd.0, nd.1);
            }
            // Without a branch (the tasks come in no order).
            timer[j] += u32::from(task[j] != Task::HARVESTING);
            for choice in plan.decisions.iter().flatten() {
                theta[j * per + usize::from(choice.ring.get()) - 1] = choice.theta;
            }
            beyond[j] = plan.action != Action::None
                || plan.decisions.iter().flatten().any(|choice| choice.to.is_some());
        }
        (wandering, avoided)
    }

    /// These robots' fields as those of `first..first + at` and the rest.
    fn split_at(self, at: usize, per: usize) -> (Self, Self) {
        let (x, x2) = self.x.split_at_mut(at);
        let (y, y2) = self.y.split_at_mut(at);
        let (dir_x, dir_x2) = self.dir_x.split_at_mut(at);
        let (dir_y, dir_y2) = self.dir_y.split_at_mut(at);
        let (pause, pause2) = self.pause.split_at_mut(at);
        let (timer, timer2) = self.timer.split_at_mut(at);
        let (theta, theta2) = self.theta.split_at_mut(at * per);
        let (beyond, beyond2) = self.beyond.split_at_mut(at);
        let (plans, plans2) = self.plans.split_at_mut(at);
        (
            OwnFields { first: self.first, x, y, dir_x, dir_y, pause, timer, theta, beyond, plans },
            OwnFields {
                first: self.first + at,
                x: x2,
                y: y2,
                dir_x: dir_x2,
                dir_y: dir_y2,
                pause: pause2,
                timer: timer2,
                theta: theta2,
                beyond: beyond2,
                plans: plans2,
            },
        )
    }
}

/// [`OwnFields`] cut into parts of `size` robots from the front (the last
/// one shorter), taken from either end ([`in_parts`]) in runs of whole
/// parts: each run 1 / `share` of the parts left, at least one
/// ([`Parts::one_by_one`]: `share` usize::MAX).
struct Parts<'a> {
    rest: OwnFields<'a>,
    size: usize,
    per: usize,
    share: usize,
}

impl<'a> Parts<'a> {
    /// `own` a part at a time.
    fn one_by_one(own: OwnFields<'a>, size: usize, per: usize) -> Self {
        Self { rest: own, size, per, share: usize::MAX }
    }

    /// The parts of the next run, from the number of parts left.
    fn run_of(&self, parts: usize) -> usize {
        (parts / self.share).max(1)
    }
}

impl<'a> Iterator for Parts<'a> {
    type Item = OwnFields<'a>;

    fn next(&mut self) -> Option<OwnFields<'a>> {
        let n = self.rest.x.len();
        if n == 0 {
            return None;
        }
        let take = (self.run_of(n.div_ceil(self.size)) * self.size).min(n);
        let (run, rest) = std::mem::take(&mut self.rest).split_at(take, self.per);
        self.rest = rest;
        Some(run)
    }
}

impl DoubleEndedIterator for Parts<'_> {
    fn next_back(&mut self) -> Option<Self::Item> {
        let n = self.rest.x.len();
        if n == 0 {
            return None;
        }
        // Whole parts of the front's grid of parts, the last one shorter.
        let parts = n.div_ceil(self.size);
        let at = (parts - self.run_of(parts)) * self.size;
        let (rest, run) = std::mem::take(&mut self.rest).split_at(at, self.per);
        self.rest = rest;
        Some(run)
    }
}

/// Plans and applies `own` a part of `size` robots at a time (`run`,
/// [`OwnFields::plan_and_apply`]): on this thread, or in `parallel` on the
/// pool's; returns the sums of the parts' counts.
fn plan_in_parts(
    own: OwnFields,
    (size, per): (usize, usize),
    parallel: bool,
    run: impl Fn(OwnFields) -> (u64, u64) + Sync,
) -> (u64, u64) {
    let sum = |a: (u64, u64), b: (u64, u64)| (a.0 + b.0, a.1 + b.1);
    if !parallel {
        return Parts::one_by_one(own, size, per).map(run).fold((0, 0), sum);
    }
    let (wandering, avoided) = (AtomicU64::new(0), AtomicU64::new(0));
    // Runs of 1 / (2 threads) of the parts left: the threads meet at
    // `in_parts`' lock about 20 times a step at 10^4 robots, not once a part
    // (157), and still end within a part of each other. Each meeting moved
    // the lock's line from one core to the other: with a part at a time,
    // on 2 threads the plan phase took 54.4 ns a robot-step at 10^5 robots,
    // with runs 51.8 (min; p25 54.6, 52.4; 6 interleaved runs), and 50.0
    // against 49.4 at 10^4 (p25 52.5, 50.6; 12), in a slow hour of the
    // machine.
    let runs = Parts { rest: own, size, per, share: 2 * rayon::current_num_threads() };
    in_parts(runs, |run_of_parts| {
        let (w, a) = Parts::one_by_one(run_of_parts, size, per).map(&run).fold((0, 0), sum);
        wandering.fetch_add(w, Relaxed);
        avoided.fetch_add(a, Relaxed);
    });
    (wandering.into_inner(), avoided.into_inner())
}

/// A robot's move from (`x`, `y`) by its plan: along its heading turned by
/// half the step's turn (the midpoint rule) to the new position, kept
/// inside the `wall`, ending turned by all of it, the new heading
/// renormalised (so that rounding cannot drift its length over a run)
/// and mirrored at the wall. Done in [`OwnFields::plan_and_apply`]'s
/// apply loop rather than in the plan: this is one chain of dependent
/// arithmetic (a rotation's polynomial, two rotations, square roots, a
/// division) that at the end of a plan held up the next robot's plan
/// (perf); in the apply's short loop the chains of successive robots
/// overlap.
#[inline(always)]
fn finish_move(x: f64, y: f64, plan: &Plan, (wall, wall_sq): (f64, f64)) -> (f64, f64, Dir) {
    let (s, co) = sin_cos(plan.half_turn);
    let mid = rotate_by(plan.heading, s, co);
    let (mut nx, mut ny) = (x + plan.forward * mid.0, y + plan.forward * mid.1);
    let end = rotate_by(mid, s, co);
    let len = norm(end.0, end.1);
    let mut nd = (end.0 / len, end.1 / len);
    // Beyond the wall when the distance from the centre is: by its square,
    // the root taken only then.
    let nr2 = nx * nx + ny * ny;
    if nr2 >= wall_sq {
        let nr = nr2.sqrt();
        nx *= wall / nr;
        ny *= wall / nr;
        // Mirror at the wall: the angle 2 phi + pi - h, with phi the
        // bearing of the contact point, i.e. minus the reflection of the
        // heading in the radial line: (cos 2phi, sin 2phi) from (ux, uy).
        let (ux, uy) = (nx / wall, ny / wall);
        let (c2, s2) = (ux * ux - uy * uy, 2.0 * ux * uy);
        nd = (-(c2 * nd.0 + s2 * nd.1), -(s2 * nd.0 - c2 * nd.1));
    }
    (nx, ny, nd)
}

/// Keeps a thread of the pool at hand for the step's parallel phases until
/// `stop`: it runs the jobs the step hands out as they come (`yield_now`)
/// and spins between them, where rayon's idle threads soon sleep. On this
/// 2-core VM a sleeping thread joined each phase about 40 µs late (the
/// item grids' rebuild a median 39 µs after the robot grid's began, the
/// plan phase's helper 45 µs after the caller; 10^4 robots, 300 steps), a
/// tenth of a step spent on one thread; kept at hand, it joined within
/// 1 µs. Not on the `caller`'s own thread, which would spin inside its
/// own step (the idle limit below would still end that).
fn keep_warm(stop: &AtomicBool, caller: Option<usize>) {
    if caller.is_some() && rayon::current_thread_index() == caller {
        return;
    }
    // Idle for longer than this, it goes back to the pool: a step's serial
    // parts last less at the sizes where a late thread counts (10^4
    // robots: 50-100 µs), and a thread of a pool shared by several runs
    // is not kept from its own for long.
    const IDLE: Duration = Duration::from_micros(300);
    let mut idle_since = Instant::now();
    while !stop.load(Acquire) {
        if rayon::yield_now() == Some(rayon::Yield::Executed) {
            idle_since = Instant::now();
        } else if idle_since.elapsed() > IDLE {
            return;
        } else {
            std::hint::spin_loop();
        }
    }
}

/// Robots per part of the plan phase ([`plan_in_parts`]): about 10 µs of
/// work, so that the threads end within that of each other.
const PART: usize = 64;

/// Calls `f(part)` for every one of `parts`, on this thread and on every
/// other thread of the pool free to help, each taking the next part until
/// none is left; returns when all are done.
///
/// Not `par_iter`, whose waits sleep: on this 2-core VM, at 10^4 robots
/// (a plan phase of about 1.2 ms on one thread), the other thread joined a
/// median 12-35 µs late, in over a tenth of the steps not at all, and the
/// call returned a median 40 µs (p90 73 µs) after the last robot was
/// planned, the caller having slept while the other finished. Here the
/// caller works until the parts run out and then spins for the last one
/// (at most one part's work), and a helper that wakes late just finds
/// fewer parts. Both threads were then busy for the whole phase (2 threads,
/// 10^4 robots, 12 interleaved runs: plan phase -7 % by min and median).
/// The caller takes the parts from the front and the helpers from the
/// back, so each thread's parts are mostly one contiguous run (in cell
/// order, one region of the arena), rather than every other part: on 2
/// threads at 4 x 10^4 robots the step went from 138.4 and 161.7 to 118.8
/// and 130.9 ns per robot-step (min of two sets of 5 and 8 interleaved
/// runs); at 10^4 and 10^5 robots it was equal within noise.
/// Which thread plans which robot does not matter: a plan depends only on
/// the state and the robot.
fn in_parts<T: Send>(parts: impl DoubleEndedIterator<Item = T> + Send, f: impl Fn(T) + Sync) {
    let threads = rayon::current_num_threads();
    if threads == 1 {
        parts.for_each(f);
        return;
    }
    let parts = Mutex::new(parts);
    // Parts taken (counted as they are taken, under the lock) and done.
    let (taken, done) = (AtomicUsize::new(0), AtomicUsize::new(0));
    // The caller takes parts from the front, the helpers from the back,
    // so that each thread's parts are mostly contiguous.
    let work = |front: bool| loop {
        let next = {
            let mut parts = parts.lock().unwrap_or_else(PoisonError::into_inner);
            let next = if front { parts.next() } else { parts.next_back() };
            taken.fetch_add(usize::from(next.is_some()), Relaxed);
            next
        };
        let Some(part) = next else { break };
        // Counted even if `f` panics, so the caller's spin ends and the
        // scope passes the panic on.
        let _count = Counted(&done);
        f(part);
    };
    rayon::scope(|s| {
        for _ in 1..threads {
            s.spawn(|_| work(false));
        }
        work(true);
        // The caller found none left, so every part has been taken.
        let total = taken.load(Relaxed);
        while done.load(Acquire) < total {
            std::hint::spin_loop();
        }
    });
}

/// Runs `a` and `b`, side by side when another thread of the pool is free
/// to take `b`, and returns when both are done: [`in_parts`] with two
/// parts, whose caller spins for the other thread's part where
/// `rayon::join`'s waits sleep. (With `rayon::join` the step's two forks,
/// the grids' rebuild and the pairs' bands, returned a summed 20-25 µs
/// after their later half at 10^4 robots on two threads, about a
/// twentieth of a step.)
fn fork(a: impl FnOnce() + Send, b: impl FnOnce() + Send) {
    enum Half<A, B> {
        A(A),
        B(B),
    }
    in_parts([Half::A(a), Half::B(b)].into_iter(), |half| match half {
        Half::A(a) => a(),
        Half::B(b) => b(),
    });
}

/// Adds one to its counter when dropped ([`in_parts`]).
struct Counted<'a>(&'a AtomicUsize);

impl Drop for Counted<'_> {
    fn drop(&mut self) {
        self.0.fetch_add(1, Release);
    }
}

/// Raises its flag when dropped (the end of a step, or a panic in it).
struct Raised<'a>(&'a AtomicBool);

impl Drop for Raised<'_> {
    fn drop(&mut self) {
        self.0.store(true, Release);
    }
}

/// Refills the robot grid from the alive robots and, for known-target,
/// each stage's worker counts ([`Stepper`]'s `in_ring`, `of_stage`).
fn rebuild_robot_grid(
    c: &Consts,
    state: &SwarmState,
    grid: &mut Grid,
    in_ring: &mut [u32; MAX_TASKS],
    of_stage: &mut [u32; MAX_TASKS],
    count_workers: bool,
) {
    grid.clear();
    *in_ring = [0; MAX_TASKS];
    *of_stage = [0; MAX_TASKS];
    let r = &state.robots;
    if !count_workers {
        grid.push_alive(&r.x, &r.y, &r.alive);
        grid.finish((&r.x, &r.y));
        return;
    }
    for i in 0..r.len() {
        if r.alive[i] {
            grid.push(i as u32, r.x[i], r.y[i]);
            // Only known-target reads these counts (`observe`).
            if count_workers && r.task[i] != Task::HARVESTING {
                let stage = r.task[i].stage(c.m);
                of_stage[stage] += 1;
                if c.ring_of_square(r.x[i] * r.x[i] + r.y[i] * r.y[i]) == c.pick_ring(stage) {
                    in_ring[stage] += 1;
                }
            }
        }
    }
    grid.finish((&r.x, &r.y));
}

/// Refills each ring's item grid from the lying items, and the counts of
/// items lying in each ring.
fn rebuild_item_grids(c: &Consts, state: &SwarmState, grids: &mut [Grid], lying: &mut [u32; MAX_TASKS + 1]) {
    grids.iter_mut().for_each(Grid::clear);
    *lying = [0; MAX_TASKS + 1];
    let it = &state.items;
    for k in 0..it.x.len() {
        if it.carrier[k] != NONE {
            continue;
        }
        // The ring by the square, without the root: 50 robots 114.6 -> 111.4
        // ns a robot-step (mins of 10 interleaved runs).
        let ring = c.ring_of_square(it.x[k] * it.x[k] + it.y[k] * it.y[k]);
        if ring > 0 {
            grids[ring - 1].push(k as u32, it.x[k], it.y[k]);
            lying[ring] += 1;
        }
    }
    grids.iter_mut().for_each(|g| g.finish((&it.x, &it.y)));
}

/// What robot `i`'s plan `action` does beyond the robot's own move: a
/// grip claims its item, first come (in robot order) first served; a
/// delivery puts the item back in the harvest ring, drawn from the step's
/// stream `rng`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn act<R: Rng + ?Sized>(
    c: &Consts,
    r: &mut Robots,
    items: &mut crate::state::Items,
    claimed: &mut [bool],
    nest_deliveries: &mut u64,
    rng: &mut R,
    i: usize,
    action: Action,
) {
    match action {
        Action::None => {}
        Action::Grip { item, drop_radius } => {
            let k = item as usize;
            // The item lay at the start of the step (the plan found it in an
            // item grid, which holds only those), and since then only grips
            // of this pass, which claim it, have taken any lying item: so
            // `claimed` alone tells whether it is still there. Its carrier
            // is not read (at 10^6 robots that read was a line from memory
            // a grip, most of the serial pass's time).
            debug_assert!(claimed[k] || items.carrier[k] == NONE, "item {k} gripped while carried");
            if !claimed[k] {
                claimed[k] = true;
                items.carrier[k] = r.id(i) as u32;
                r.carrying[i] = item;
                r.drop_radius[i] = drop_radius;
            }
        }
        Action::Drop => drop_item(r, items, i),
        Action::Deliver => {
            let k = r.carrying[i] as usize;
            r.carrying[i] = NONE;
            items.carrier[k] = NONE;
            let harvest_inner = c.radii[c.m - 1];
            let (x, y) = uniform_in_ring(harvest_inner, c.wall + c.radius, rng.random(), rng.random());
            items.x[k] = x;
            items.y[k] = y;
            *nest_deliveries += 1;
        }
    }
}

/// Robot `i` takes up task `to` and pauses `delay` steps, its timer reset;
/// counted and listed for the observer (`log`: the step, the count and the
/// list of changes).
fn switch(
    r: &mut Robots,
    items: &mut crate::state::Items,
    i: usize,
    to: Task,
    delay: u32,
    (step, task_changes, changes): (u64, &mut u64, &mut Vec<TaskChange>),
) {
    let from = r.task[i];
    // Only a robot leaving an inner task can still be laden (one that
    // dropped has just done so): it drops its item where it stands.
    if r.carrying[i] != NONE {
        drop_item(r, items, i);
    }
    r.task[i] = to;
    r.timer[i] = 0;
    r.pause[i] = delay;
    *task_changes += 1;
    changes.push(TaskChange { step, robot: r.id(i) as u32, from, to });
}

fn drop_item(r: &mut Robots, items: &mut crate::state::Items, i: usize) {
    let k = r.carrying[i] as usize;
    r.carrying[i] = NONE;
    items.carrier[k] = NONE;
    items.x[k] = r.x[i];
    items.y[k] = r.y[i];
}

/// Applies the events scheduled for `state.step`.
pub fn apply_events(params: &CheckedScenario, state: &mut SwarmState) {
    for e in &params.scenario().events {
        if e.step != state.step {
            continue;
        }
        match e.action {
            crate::params::EventAction::Kidnap => {
                let nest = params.scenario().arena.nest_radius;
                let SwarmState { robots: r, items, removed, .. } = state;
                for i in 0..r.len() {
                    if r.alive[i] && r.task[i] == e.task {
                        if r.carrying[i] != NONE {
                            let k = r.carrying[i] as usize;
                            drop_item(r, items, i);
                            // A laden storer taken inside the nest has not
                            // delivered: its item is left on the nest's edge.
                            let rad = norm(items.x[k], items.y[k]);
                            if rad < nest {
                                let phi = bearing(items.x[k], items.y[k]);
                                let edge = nest * (1.0 + 1e-9);
                                items.x[k] = edge * phi.cos();
                                items.y[k] = edge * phi.sin();
                            }
                        }
                        r.alive[i] = false;
                        *removed += 1;
                    }
                }
            }
        }
    }
}

impl<'a> View<'a, ()> {
    /// The same view, its sensing timed by `probe`.
    fn with_probe<Q>(self, probe: &'a Q) -> View<'a, Q> {
        let View { probe: (), p, c, r, robots, items, lying, in_ring, of_stage, near, key } = self;
        View { probe, p, c, r, robots, items, lying, in_ring, of_stage, near, key }
    }
}

impl<P: Probe> View<'_, P> {
    /// What alive, active robot `me` does this step, from the state at the
    /// start of the step.
    ///
    /// The model's order holds: an inner-task robot's periodic decision
    /// first, then its move; a dropping robot's decision after its move.
    /// Each draw has its own slot of the robot's stream ([`Draw`]), so
    /// which numbers a robot gets does not depend on the path its plan
    /// takes to them.
    ///
    /// Written into `out`, the robot's slot of the plans: returned by value,
    /// every plan was built on the stack and copied into its slot (88
    /// bytes; 13 instructions a robot-step, callgrind).
    #[inline(always)]
    fn plan(&self, me: Arrays, out: &mut Plan) {
        let i = me.i;
        let c = self.c;
        let m = c.m;
        // Keyed by the robot, not its slot ([`Robots::order`]).
        let rng = Stream::of(self.key, self.r.id(i));
        let (x, y, h, rad) = (me.x(), me.y(), me.dir(), me.rad());
        let ring = c.ring(rad);
        let stage = me.task().stage(m);
        let pick = c.pick_ring(stage);
        let laden = me.carrying() != NONE;
        let stay = |action| Plan { action, active: true, ..Plan::default() };
        let speed = c.speeds[stage];
        let outward = || dir_from(x, y, rad);
        let inward = || {
            let (ux, uy) = dir_from(x, y, rad);
            (-ux, -uy)
        };
        // Every task but harvesting decides about its pick-up ring every
        // `storing_update_period` active steps: stay, or go back out.
        let periodic = if stage > 0 {
            let due = c.period.divides(u64::from(me.timer()) + 1);
            due.then(|| self.decide(i, me, stage, true, rng))
        } else {
            None
        };
        // Without partitioning every task's carrier is the last: it carries
        // straight to the nest, never drops in a cache nor decides.
        // Not short-circuited: the stage is a coin toss for the predictor.
        let delivers = (stage == m - 1) | !c.partition;
        if laden & delivers & (ring == 0) {
            *out = stay(Action::Deliver).decided(periodic, None);
            return;
        }
        if let Some(Choice { to: Some(_), .. }) = periodic {
            // A robot that goes back stops where it stands and, if laden,
            // drops its item there (outside the nest).
            *out = stay(Action::None).decided(periodic, None);
            return;
        }
        if laden && !delivers {
            // Carrying to the drop ring (cache stage + 1, ring pick - 1).
            if ring < pick && rad <= me.drop_radius() + 1e-12 {
                let dropped = self.decide(i, me, stage + 1, false, rng);
                *out = stay(Action::Drop).decided(periodic, Some(dropped));
                return;
            }
            // The item is dropped in the step in which the robot reaches
            // its drop radius: under the uniform-path rule the step ends
            // where the path crosses that circle (a point on the path to
            // the light), on entry where the first step inside the ring
            // lands. Capping the step length at the radial gap instead
            // let a noisy heading creep towards the circle for several
            // near-stationary steps (issue 13).
            let arrive = match c.drop_rule {
                DropRule::UniformPath => Arrive::OnCircle(me.drop_radius()),
                DropRule::OnEntry => Arrive::Inside(me.drop_radius()),
            };
            let heading = self.sense_bearing(inward(), rng);
            let goal = (heading, f64::INFINITY, false);
            self.drive_to(i, me, goal, arrive, speed, stage, rng, periodic, out);
            if out.action == Action::Drop {
                out.decisions[1] = Some(self.decide(i, me, stage + 1, false, rng));
            }
            return;
        }
        let goal = if laden {
            (self.sense_bearing(inward(), rng), f64::INFINITY, false)
        } else if ring < pick {
            (self.sense_bearing(outward(), rng), f64::INFINITY, false)
        } else if ring > pick {
            (self.sense_bearing(inward(), rng), f64::INFINITY, false)
        } else {
            match self.probe.time(i, Sensing::Observe, || self.items[pick - 1].nearest(x, y, c.camera)) {
                Some((item, dx, dy, d)) => {
                    if d <= c.radius {
                        let drop_radius = if stage + 1 == m {
                            // Storing delivers in the nest; the radius is unused.
                            c.cache
                        } else {
                            // The drop ring is ring pick - 1, between these radii.
                            let (lo, hi) = (c.radii[pick - 2], c.radii[pick - 1]);
                            match c.drop_rule {
                                DropRule::UniformPath => lo + (hi - lo) * rng.unit(Draw::DropRadius),
                                DropRule::OnEntry => hi,
                            }
                        };
                        *out = stay(Action::Grip { item, drop_radius }).decided(periodic, None);
                        return;
                    }
                    (self.sense_bearing((dx / d, dy / d), rng), d, false)
                }
                None => (h, f64::INFINITY, true),
            }
        };
        self.drive_to(i, me, goal, Arrive::Never, speed, stage, rng, periodic, out);
    }

    /// A bearing as the robot measures it: off by up to noise x
    /// `swarm.bearing_noise_scale_deg` (default 90 deg).
    #[inline(always)]
    fn sense_bearing(&self, b: Dir, rng: Stream) -> Dir {
        rotate(b, self.c.bearing_noise * rng.sym(Draw::Bearing))
    }

    /// Turns the goal into a move: wander turn, ring keeping, obstacle
    /// avoidance, then the noisy differential drive's length and turn (the
    /// move itself and the wall are [`finish_move`]'s, in the apply); ends
    /// the step with [`Action::Drop`] when the move reaches `arrive`. The
    /// plan's first decision is `decided` (the periodic one, made before
    /// the move), written with the rest of the plan rather than after it.
    #[allow(clippy::too_many_arguments)]
    fn drive_to(
        &self,
        i: usize,
        me: Arrays,
        goal: (Dir, f64, bool),
        arrive: Arrive,
        speed: f64,
        stage: usize,
        rng: Stream,
        decided: Option<Choice>,
        out: &mut Plan,
    ) {
        let c = self.c;
        let (x, y) = (me.x(), me.y());
        let (mut heading, max_step, wandering) = goal;
        if wandering {
            heading = rotate(heading, c.wander * rng.sym(Draw::Wander));
            // A wandering robot keeps to its task's ring, seen by the ground
            // sensor one step ahead: turn back when the next step leaves it
            // (harvesters are kept in by the wall).
            let (nx, ny) = (x + speed * heading.0, y + speed * heading.1);
            let nr = norm(nx, ny);
            let pick = c.pick_ring(stage);
            let beyond = stage > 0 && nr >= c.radii[pick];
            if beyond || nr < c.radii[pick - 1] {
                let (ux, uy) = dir_from(x, y, me.rad());
                let back = if beyond { (-ux, -uy) } else { (ux, uy) };
                heading = rotate(back, FRAC_PI_2 * rng.sym(Draw::Back));
            }
        }
        let (heading, avoided) = self.probe.time(i, Sensing::Avoid, || self.avoid(i, me, heading, rng));
        // Differential drive with wheel speeds off by up to noise (Section
        // IV-B); the wheel base is the robot's diameter. The robot moves
        // along its heading turned by half the step's turn (the midpoint
        // rule) and ends the step turned by all of it.
        let vl = speed * (1.0 + c.noise * rng.sym(Draw::LeftWheel));
        let vr = speed * (1.0 + c.noise * rng.sym(Draw::RightWheel));
        let mut forward = smaller(0.5 * (vl + vr), max_step);
        let half_turn = 0.5 * ((vr - vl) / c.diameter);
        let arrived = match arrive {
            Arrive::Never => false,
            Arrive::OnCircle(r_drop) => {
                let (s, co) = sin_cos(half_turn);
                match crossing(x, y, rotate_by(heading, s, co), r_drop) {
                    Some(f) if f <= forward => {
                        forward = f;
                        true
                    }
                    _ => false,
                }
            }
            Arrive::Inside(r_drop) => {
                let (s, co) = sin_cos(half_turn);
                let mid = rotate_by(heading, s, co);
                norm(x + forward * mid.0, y + forward * mid.1) < r_drop
            }
        };
        let action = if arrived { Action::Drop } else { Action::None };
        *out = Plan {
            heading,
            forward,
            half_turn,
            action,
            moved: true,
            decisions: [decided, None],
            active: true,
            wandering,
            avoided,
        };
    }

    /// Eight IR sensors over the front 180 deg see robots and the wall within
    /// `ir_range` of the robot's edge; the robot turns away from the side
    /// that sees more (Section IV-B). True when it turned (an avoidance turn).
    fn avoid(&self, i: usize, me: Arrays, heading: Dir, rng: Stream) -> (Dir, bool) {
        let c = self.c;
        if c.ir_range <= 0.0 {
            return (heading, false);
        }
        let (x, y) = (me.x(), me.y());
        let (cos_h, sin_h) = heading;
        let mut sensors = [0.0f64; 8];
        // An obstacle in direction (dx, dy) at distance `dist`, `gap` from
        // the robot's edge: in the robot's frame its bearing b has
        // cos b = ahead / dist, sin b = left / dist; the sensor is picked by
        // comparing sin b with the sines of the sensors' boundaries (no atan2).
        let mut sense = |dx: f64, dy: f64, dist: f64, gap: f64, noise: f64| {
            let ahead = dx * cos_h + dy * sin_h;
            let gap = larger(gap * (1.0 + c.noise * noise), 0.0);
            // Seen: ahead, not on top, within range. Masked rather than
            // returned early: whether a neighbour is ahead is a coin toss
            // for the branch predictor (callgrind --branch-sim), and an
            // unseen one adds 0 to a sensor that holds 0 or more.
            // (Positions are finite, so none of these is NaN.)
            let seen = (ahead >= 0.0) & (dist > 0.0) & (gap <= c.ir_range);
            let sin_b = (-dx * sin_h + dy * cos_h) / dist;
            // The boundaries ascend, so the sensor is the number of them
            // below sin b: counted without branches (the early-exit loop
            // mispredicted; perf), the same k.
            let k: usize = SENSOR_BOUNDARY_SINES.iter().map(|&s| usize::from(sin_b > s)).sum();
            let a = if seen { 1.0 - gap / c.ir_range } else { 0.0 };
            let slot = &mut sensors[k.min(7)];
            *slot = larger(*slot, a);
        };
        let mut any = false;
        // The k-th robot met within IR reach, at (dx, dy), d2 away squared.
        let mut met = Draw::Neighbour as u64;
        let mut robot = |dx: f64, dy: f64, d2: f64| {
            any = true;
            let dist = d2.sqrt();
            sense(dx, dy, dist, dist - c.diameter, rng.sym_at(met));
            met += 1;
        };
        // The neighbours within IR reach, found for the whole swarm before
        // the plan phase ([`Stepper`]'s `find_neighbours`), are met cell by
        // cell, each cell's in index order, so that which slot of the
        // stream ([`Draw::Neighbour`] + k) goes to which neighbour does not
        // depend on their slots:
        // kept in spatial order ([`Robots::order`]), a cell's robots are in
        // slot order, which two or more neighbours put back in index order.
        let order = self.r.order;
        // The neighbour in `slot`, as (dx, dy, d2) from this robot.
        let at = |slot: u32| {
            let (_, px, py) = self.robots.slot(slot);
            let (dx, dy) = (px - x, py - y);
            (dx, dy, dx * dx + dy * dy)
        };
        let (start, neighbours) = self.near;
        let hits = &neighbours[start[i] as usize..start[i + 1] as usize];
        // The flag first: it is the same for the whole step.
        if !order.is_empty() && hits.len() > 1 {
            // A few neighbours (robots do not overlap much) on the stack.
            const FEW: usize = 16;
            let (mut few, mut crowd) = ([0; FEW], Vec::new());
            let hits = if hits.len() <= FEW {
                few[..hits.len()].copy_from_slice(hits);
                &mut few[..hits.len()]
            } else {
                crowd.extend_from_slice(hits);
                &mut crowd[..]
            };
            self.robots.order_visits(hits, order);
            for &slot in hits.iter() {
                let (dx, dy, d2) = at(slot);
                robot(dx, dy, d2);
            }
        } else {
            // One loop for both (the ordered hits chosen as a slice) took 5
            // more instructions a robot-step in the paper's arena.
            for &slot in hits {
                let (dx, dy, d2) = at(slot);
                robot(dx, dy, d2);
            }
        }
        let rad = me.rad();
        let gap_wall = c.wall - rad;
        if gap_wall <= c.ir_range && rad > 0.0 {
            any = true;
            sense(x, y, rad, gap_wall, rng.sym(Draw::Wall));
        }
        if !any {
            return (heading, false);
        }
        // Sensors 0..3 look right (negative bearings), 4..7 left; front
        // sensors weigh more.
        let mut push = 0.0;
        let mut total = 0.0;
        for (k, a) in sensors.iter().enumerate() {
            push += a * SENSOR_COS[k] * if k < 4 { 1.0 } else { -1.0 };
            total += a;
        }
        if total == 0.0 {
            return (heading, false);
        }
        if push.abs() < 1e-9 {
            push = if rng.coin(Draw::Coin) { 1.0 } else { -1.0 };
        }
        (rotate(heading, FRAC_PI_2 * push.clamp(-1.0, 1.0)), true)
    }

    /// The camera's view of cache ring `k` (Section IV-B): d items lying in
    /// it, n robots of its inner task (the task at stage k: storers for two
    /// tasks); with `known-target` the whole ring is seen.
    fn observe(&self, i: usize, me: Arrays, k: usize) -> Observation {
        let c = self.c;
        let r = self.r;
        let ring = c.m - k;
        let inner = Task::at_stage(k, c.m);
        let policy = &self.p.scenario().policy;
        if policy.kind == PolicyKind::KnownTarget {
            let workers = match policy.known_target_count {
                Eq19Count::InRing => {
                    let mine = me.task() == inner && c.ring(me.rad()) == ring;
                    self.in_ring[k] - u32::from(mine)
                }
                Eq19Count::AllStorers => self.of_stage[k] - u32::from(me.task() == inner),
            };
            return Observation { demand: self.lying[ring], workers };
        }
        let (x, y) = (me.x(), me.y());
        let demand = self.items[ring - 1].count_within(x, y, c.camera, |_, _| true);
        let workers = self
            .robots
            .count_within(x, y, c.camera, |_, j| (j as usize != i) & (r.task[j as usize] == inner));
        Observation { demand, workers }
    }

    /// A decision about cache ring `k` by a robot of its inner task
    /// (`inner`, the periodic decision) or of its outer task (after a
    /// drop): the threshold update (Eq 6 / Eq 19), P of the inner task (Eq 4
    /// / Eq 18) and whether the robot switches to the ring's other task.
    fn decide(&self, i: usize, me: Arrays, k: usize, inner: bool, rng: Stream) -> Choice {
        let (p, m) = (self.p, self.c.m);
        let policy = &p.scenario().policy;
        let theta = me.theta(k);
        let obs = self.probe.time(i, Sensing::Observe, || self.observe(i, me, k));
        let resp = respond(policy, theta, obs, self.c.known_targets[k]);
        let u = rng.unit(if inner { Draw::Periodic } else { Draw::Dropped });
        let to = switches(policy.decision, inner, resp.p_inner, u)
            .then(|| Task::at_stage(if inner { k - 1 } else { k }, m));
        Choice { ring: NonZeroU8::new(k as u8).expect("cache rings count from 1"), theta: resp.theta, to }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The stream's numbers against values worked out by hand (Python's
    /// integers, from the formulas in [`Stream`]'s doc).
    #[test]
    fn stream_draws_match_hand_computed_values() {
        let r = Stream::of(42, 7);
        assert_eq!(r.0, 0x9ef5_9e3e_8922_4570);
        assert_eq!(r.bits(Draw::Periodic as u64), 0x22af_8a35_097f_f12e);
        assert_eq!(r.bits(Draw::Bearing as u64), 0x0040_c938_84e7_6862);
        assert_eq!(r.unit(Draw::Periodic), 0.1354910258755806);
        assert_eq!(r.sym(Draw::Bearing), 0.001977112385982638);
    }

    /// Over many robots and keys, each slot's numbers are uniform (16 bins,
    /// chi-square), unit in [0, 1) and sym in [-1, 1), the coin fair, and
    /// neighbouring slots uncorrelated.
    #[test]
    fn stream_slots_are_uniform_and_uncorrelated() {
        const N: usize = 1 << 16;
        for slot in [Draw::Periodic, Draw::Bearing, Draw::RightWheel, Draw::Neighbour] {
            let mut bins = [0u32; 16];
            let (mut heads, mut sum_xy, mut sum_x, mut sum_y) = (0, 0.0, 0.0, 0.0);
            for n in 0..N {
                let r = Stream::of(n as u64 / 64, n % 64);
                let u = r.unit(slot);
                let v = r.sym_at(slot as u64 + 1);
                assert!((0.0..1.0).contains(&u) && (-1.0..1.0).contains(&v));
                bins[(u * 16.0) as usize] += 1;
                heads += u32::from(r.coin(slot));
                let w = 2.0 * u - 1.0;
                (sum_xy, sum_x, sum_y) = (sum_xy + w * v, sum_x + w, sum_y + v);
            }
            let e = N as f64 / 16.0;
            let chi2: f64 = bins.iter().map(|&b| (f64::from(b) - e).powi(2) / e).sum();
            // 15 degrees of freedom: P(chi2 > 37.7) = 0.001.
            assert!(chi2 < 37.7, "{slot:?}: chi2 {chi2}");
            // Fair within 4 standard deviations (128 for 2^16 tosses).
            assert!((f64::from(heads) - N as f64 / 2.0).abs() < 512.0, "{slot:?}: {heads} heads");
            // Correlation of two uniforms on [-1, 1): sd 1/sqrt(N) ~ 0.004.
            let corr = (sum_xy / N as f64 - sum_x * sum_y / (N * N) as f64) / (1.0 / 3.0);
            assert!(corr.abs() < 0.016, "{slot:?}: correlation {corr}");
        }
    }

    #[test]
    fn divisor_agrees_with_the_remainder() {
        let ns: Vec<u64> = (0..2000u64)
            .chain([u64::from(u32::MAX) - 1, u64::from(u32::MAX), 1 << 32, (1 << 32) + 20, u64::MAX])
            .collect();
        for d in
            (1..=70u64).chain([97, 1000, 65_536, 100_000_000, u64::from(u32::MAX), 1 << 32, (1 << 32) + 1])
        {
            let div = Divisor::new(d);
            for n in ns.iter().copied().chain((0..50u64).map(|k| k.wrapping_mul(d))) {
                assert_eq!(div.divides(n), n.is_multiple_of(d), "d {d}, n {n}");
            }
        }
    }

    #[test]
    fn crossing_by_hand() {
        // From (3, 0) straight in, the circle of radius 2 is 1 away.
        assert!((crossing(3.0, 0.0, (-1.0, 0.0), 2.0).unwrap() - 1.0).abs() < 1e-15);
        // From (2, 0) at angle a off the radial line, the line passes the
        // centre at 2 sin a: 60 deg (1.73 > 1) misses the unit circle, 20 deg
        // (0.68) meets it at f = 2 cos a - sqrt(1 - (2 sin a)^2).
        let towards = |deg: f64| (-(deg.to_radians().cos()), deg.to_radians().sin());
        assert_eq!(crossing(2.0, 0.0, towards(60.0), 1.0), None);
        let d20 = towards(20.0);
        let a = 20f64.to_radians();
        let f = crossing(2.0, 0.0, d20, 1.0).unwrap();
        assert!((f - (2.0 * a.cos() - (1.0 - (2.0 * a.sin()).powi(2)).sqrt())).abs() < 1e-12, "{f}");
        let (px, py) = (2.0 + f * d20.0, f * d20.1);
        assert!((norm(px, py) - 1.0).abs() < 1e-12);
        // Heading outward never meets the inner circle.
        assert_eq!(crossing(3.0, 0.0, (1.0, 0.0), 2.0), None);
    }

    /// Every part is done once, by index, whatever the pool; a panic in
    /// one part reaches the caller instead of leaving it spinning.
    #[test]
    fn in_parts_does_every_part_once() {
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            for n in [0, 1, PART - 1, PART, PART + 1, 10 * PART + 7] {
                let mut items = vec![(usize::MAX, 0u32); n];
                pool.install(|| {
                    in_parts(items.chunks_mut(PART).enumerate(), |(k, part)| {
                        for (j, it) in part.iter_mut().enumerate() {
                            *it = (k * PART + j, it.1 + 1);
                        }
                    })
                });
                assert!(
                    items.iter().enumerate().all(|(i, &(at, calls))| at == i && calls == 1),
                    "{threads} threads, {n}"
                );
            }
            let mut items = vec![0u8; 5 * PART];
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                pool.install(|| {
                    in_parts(items.chunks_mut(PART).enumerate(), |(k, _)| assert!(k != 3, "part 3"))
                })
            }));
            assert!(caught.is_err(), "{threads} threads: the panic is passed on");
        }
    }

    #[test]
    fn marked_lists_the_set_marks_in_order() {
        for n in [0, 1, 7, 8, 9, 63, 64, 65, 200] {
            for every in [1, 2, 3, 8, 13, 1000] {
                let marks: Vec<bool> = (0..n).map(|i| i % every == every / 2).collect();
                let mut out = vec![u32::MAX];
                marked(&marks, &mut out);
                let expected: Vec<u32> =
                    std::iter::once(u32::MAX).chain((0..n as u32).filter(|&i| marks[i as usize])).collect();
                assert_eq!(out, expected, "{n} marks, every {every}");
            }
        }
    }

    #[test]
    fn fork_runs_both_halves_once() {
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            for _ in 0..100 {
                let (mut a, mut b) = (0, 0);
                pool.install(|| fork(|| a += 1, || b += 2));
                assert_eq!((a, b), (1, 2), "{threads} threads");
            }
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                pool.install(|| fork(|| (), || panic!("b")))
            }));
            assert!(caught.is_err(), "{threads} threads: the panic is passed on");
        }
    }

    /// The neighbour lists, on one thread and in two halves on two, are
    /// each robot's neighbours in the order the pairs come: for robots met
    /// many times, once or never, either side of the halves' cut, with the
    /// grid's slots naming robots in no order.
    #[test]
    fn neighbour_lists_list_each_robots_pairs_in_order() {
        let robots = LIST_SPLIT_MIN + 3;
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = |m: usize| {
            z = splitmix(z);
            (z % m as u64) as u32
        };
        // The grid's slot s holds robot ids[s]: a shuffle.
        let mut ids: Vec<u32> = (0..robots as u32).collect();
        for i in (1..robots).rev() {
            ids.swap(i, next(i + 1) as usize);
        }
        let half = (robots / 2) as u32;
        let mut pairs: Vec<(u32, u32)> = (0..40_000).map(|_| (next(robots), next(robots))).collect();
        // A crowd around slot 7, and pairs of the robots either side of
        // the cut (their slots are where the shuffle put them).
        let at = |id: u32| ids.iter().position(|&i| i == id).unwrap() as u32;
        let cut = [at(half - 1), at(half), at(half + 1)];
        pairs.extend((0..300).map(|k| (7, k)));
        pairs.extend((0..300).map(|k| (cut[k % 3], cut[(k + 1) % 3])));
        let (upper, lower) = pairs.split_at(25_000);
        let mut by_hand = vec![Vec::new(); robots];
        for &(a, b) in &pairs {
            by_hand[ids[a as usize] as usize].push(b);
            by_hand[ids[b as usize] as usize].push(a);
        }
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        for parallel in [false, true] {
            let (mut start, mut neighbours) = (Vec::new(), Vec::new());
            pool.install(|| {
                list_neighbours([upper, lower], &ids, robots, parallel, &mut start, &mut neighbours)
            });
            assert_eq!(neighbours.len(), 2 * pairs.len());
            for (i, hand) in by_hand.iter().enumerate() {
                let list = &neighbours[start[i] as usize..start[i + 1] as usize];
                assert_eq!(list, &hand[..], "robot {i}, parallel {parallel}");
            }
        }
    }

    /// The pairs' lower band starts a row further towards the side that
    /// ended last, by a quarter of its lead's share of the rows and at least
    /// one, and stays within the grid's inner rows.
    #[test]
    fn the_band_row_moves_towards_the_later_side() {
        let ms = Duration::from_millis;
        // Lead (3 - 1) / 4 = 0.5 of the time: 0.5 x 100 / 4 = 12 rows.
        assert_eq!(balanced_row(50, 100, (ms(1), ms(3))), 62);
        assert_eq!(balanced_row(50, 100, (ms(3), ms(1))), 38);
        // A small lead moves one row; none, none.
        assert_eq!(balanced_row(50, 100, (ms(100), ms(101))), 51);
        assert_eq!(balanced_row(50, 100, (ms(101), ms(100))), 49);
        assert_eq!(balanced_row(50, 100, (ms(2), ms(2))), 50);
        // Kept within rows 1..dim - 1.
        assert_eq!(balanced_row(98, 100, (ms(1), ms(3))), 99);
        assert_eq!(balanced_row(3, 100, (ms(3), ms(1))), 1);
        assert_eq!(balanced_row(0, 100, (Duration::ZERO, Duration::ZERO)), 1);
        // Not yet set: half the rows.
        assert_eq!((band_row_of(0, 141), band_row_of(70, 141), band_row_of(500, 141)), (70, 70, 141));
    }

    /// The plan phase's parts, taken from either end in any order, are the
    /// robots' slots cut into runs of the part size from the front (one
    /// part, or 1 / `share` of those left), each with its own fields,
    /// thresholds and plans.
    #[test]
    fn parts_cut_the_robots_the_same_from_either_end() {
        let per = 2;
        for n in [0, 1, 6, 7, 8, 20] {
            for size in [1, 3, 7, 64] {
                for (pattern, share) in [0u32, 0b0101, 0b1111_1111, 0b0110_1001]
                    .into_iter()
                    .flat_map(|p| [usize::MAX, 1, 2, 4].map(|share| (p, share)))
                {
                    let mut f = (0..n).map(|i| i as f64).collect::<Vec<_>>();
                    let (mut y, mut dx, mut dy) = (f.clone(), f.clone(), f.clone());
                    let (mut pause, mut timer) = (vec![0; n], (0..n as u32).collect::<Vec<_>>());
                    let mut theta = (0..n * per).map(|k| (k / per) as f64).collect::<Vec<_>>();
                    let (mut beyond, mut plans) = (vec![false; n], vec![Plan::default(); n]);
                    let own = OwnFields {
                        first: 0,
                        x: &mut f,
                        y: &mut y,
                        dir_x: &mut dx,
                        dir_y: &mut dy,
                        pause: &mut pause,
                        timer: &mut timer,
                        theta: &mut theta,
                        beyond: &mut beyond,
                        plans: &mut plans,
                    };
                    let mut parts = Parts { rest: own, size, per, share };
                    let (mut seen, mut taken) = (Vec::new(), 0);
                    for k in 0.. {
                        let part =
                            if pattern >> (k % 32) & 1 == 1 { parts.next_back() } else { parts.next() };
                        let Some(part) = part else { break };
                        let (len, left) = (part.x.len(), n - seen.len());
                        // Whole parts of the front's grid, the last one shorter:
                        // one (one by one), or 1 / share of those left.
                        let whole = (left.div_ceil(size) / share).max(1) * size;
                        assert!(
                            part.first % size == 0 && (len == whole || part.first + len == n && len <= whole),
                            "{n} {size} {share}"
                        );
                        taken += 1;
                        assert_eq!(
                            (part.plans.len(), part.beyond.len(), part.theta.len()),
                            (len, len, len * per)
                        );
                        for j in 0..len {
                            let i = part.first + j;
                            assert_eq!(
                                (part.x[j], part.timer[j], part.theta[j * per + 1]),
                                (i as f64, i as u32, i as f64)
                            );
                        }
                        seen.extend(part.first..part.first + len);
                    }
                    seen.sort_unstable();
                    assert_eq!(seen, (0..n).collect::<Vec<_>>(), "{n} robots, parts of {size}");
                    if share == usize::MAX {
                        assert_eq!(taken, n.div_ceil(size));
                    }
                }
            }
        }
    }

    #[test]
    fn sensor_tables_match_their_angles() {
        for (k, c) in SENSOR_COS.iter().enumerate() {
            let b = -FRAC_PI_2 + k as f64 * PI / 7.0;
            assert!((c - b.cos()).abs() < 1e-15, "cos {k}");
        }
        for (k, s) in SENSOR_BOUNDARY_SINES.iter().enumerate() {
            let b = -FRAC_PI_2 + (k as f64 + 0.5) * PI / 7.0;
            assert!((s - b.sin()).abs() < 1e-15, "sin {k}");
        }
    }
}
