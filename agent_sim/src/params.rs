//! Scenario parameters: plain serde structs whose defaults cite the paper,
//! validated once into a [`CheckedScenario`].
//!
//! Every field is checked for finiteness and range, and the cross-field
//! rules (nest < cache < harvest radius, theta_min <= theta_max, event steps
//! inside the run) are checked together; an error names the field as
//! `section.key` and says what is allowed.

use crate::error::ConfigError;
use crate::task::{task_names, Task, MAX_TASKS};
use serde::{Deserialize, Serialize};

/// Largest swarm or item count accepted. Ten million robots need about
/// 1.5 GiB of state; the bound stops a typo (`robots = 1e12`) from
/// exhausting memory before the run starts.
pub const MAX_ENTITIES: u64 = 10_000_000;
/// Largest number of steps accepted in one run.
pub const MAX_STEPS: u64 = 100_000_000;
/// Largest number of repeats accepted in one run.
pub const MAX_REPEATS: u32 = 100_000;
/// Largest number of recorded steps, `run.repeats x (run.steps + 1)`. Every
/// recorded step is a row in memory (a `StepStats`, 120 bytes: counts for
/// up to `MAX_TASKS` tasks) and in `runs.csv` (about 30 bytes), so the bound
/// keeps a whole run's records near 2.8 GiB.
pub const MAX_RECORDED_STEPS: u64 = 20_000_000;
/// Largest amount of work accepted, `swarm.robots x run.steps x
/// run.repeats` robot-steps: at the paper's size a robot-step takes tens of
/// nanoseconds, so 10^12 is most of a day on one core. The bound turns a
/// typo (an extra zero or three) into a message instead of a run that never
/// ends.
pub const MAX_ROBOT_STEPS: u64 = 1_000_000_000_000;
/// Largest spatial grid accepted, in cells (the simulation keeps a robot
/// grid and one item grid per ring, M + 1 grids over the arena's bounding
/// square, 8 bytes per cell each, the item grids no finer than the robot
/// grid; see [`CheckedScenario::grid_cells`]). 25 million cells is about
/// 600 MiB for the paper's three grids.
pub const MAX_GRID_CELLS: u64 = 25_000_000;
/// Longest scenario name accepted, in bytes.
pub const MAX_NAME_LEN: usize = 128;

/// A whole experiment: the arena, the swarm, the task-allocation policy, the
/// run length and timed events.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name written to `summary.json` (a preset's name, or the file stem).
    pub name: String,
    /// Arena geometry (Section IV-A).
    pub arena: Arena,
    /// Robots and food items (Section IV-B).
    pub swarm: Swarm,
    /// Task selection and threshold regulation (Section II-B, Eq 4, 6, 18, 19).
    pub policy: Policy,
    /// Run length, repeats and seed (Section V).
    pub run: Run,
    /// Timed events such as the kidnapping of Fig. 10.
    pub events: Vec<Event>,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "baseline".into(),
            arena: Arena::default(),
            swarm: Swarm::default(),
            policy: Policy::default(),
            run: Run::default(),
            events: Vec::new(),
        }
    }
}

/// The circular arena: a nest disc and concentric rings, all centred on the
/// light (Section IV-A).
///
/// The paper's arena has one cache (transfer) ring between the nest and the
/// harvest ring. A chain of M tasks (forager's generalisation, issue 12) has
/// M - 1 cache rings. In TOML an arena is written in one of two forms:
/// - the paper's three keys `nest_radius`, `cache_outer_radius`,
///   `harvest_outer_radius` (two tasks);
/// - `ring_radii = [r0, r1, ..., rM]`: the nest radius, the outer radius of
///   each cache ring from the inside out, and the outer radius of the
///   harvest ring (the wall); M = len - 1 tasks. `[1, 3, 5]` is the paper's
///   arena and is written back in the three-key form.
///
/// Giving both forms at once is an error naming both keys. Whichever form
/// is read, `nest_radius` is r0, `cache_outer_radius` r1 (the innermost
/// cache, where storing picks up: r_s of Appendix A) and
/// `harvest_outer_radius` rM (the wall: r_h); `relay_radii` holds the radii
/// in between.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ArenaForm", into = "ArenaForm")]
pub struct Arena {
    /// Radius of the central nest in m (paper: 1 m).
    pub nest_radius: f64,
    /// Outer radius of the innermost cache ring in m (paper: 3 m, the one
    /// cache ring; r_s of Appendix A).
    pub cache_outer_radius: f64,
    /// Chains only: the outer radii of the other cache rings, inside out
    /// (r2..r_{M-1} of `ring_radii`); the ring inside radius `relay_radii[j]`
    /// is where relay task `relay_{M-2-j}` picks up. Empty for the paper's
    /// arena.
    pub relay_radii: Vec<f64>,
    /// Outer radius of the harvest ring, where the wall stands, in m
    /// (paper: 5 m, and 15 m in Fig. 7; r_h of Appendix A).
    pub harvest_outer_radius: f64,
}

impl Default for Arena {
    fn default() -> Self {
        Self { nest_radius: 1.0, cache_outer_radius: 3.0, relay_radii: Vec::new(), harvest_outer_radius: 5.0 }
    }
}

impl Arena {
    /// The arena with ring radii `[r0, ..., rM]` (at least three entries;
    /// not otherwise checked: [`Scenario::check`] does that).
    pub fn from_ring_radii(radii: &[f64]) -> Option<Arena> {
        match radii {
            [nest, cache, relays @ .., harvest] => Some(Arena {
                nest_radius: *nest,
                cache_outer_radius: *cache,
                relay_radii: relays.to_vec(),
                harvest_outer_radius: *harvest,
            }),
            _ => None,
        }
    }

    /// `[r0, r1, ..., rM]`: the nest radius, each cache ring's outer radius
    /// from the inside out, the wall.
    pub fn ring_radii(&self) -> Vec<f64> {
        self.ring_radii_iter().collect()
    }

    /// [`Arena::ring_radii`] without a `Vec` (read at every recorded step).
    pub fn ring_radii_iter(&self) -> impl Iterator<Item = f64> + '_ {
        [self.nest_radius, self.cache_outer_radius]
            .into_iter()
            .chain(self.relay_radii.iter().copied())
            .chain(std::iter::once(self.harvest_outer_radius))
    }

    /// The number of tasks M (= cache rings + 1): 2 for the paper's arena.
    pub fn tasks(&self) -> usize {
        self.relay_radii.len() + 2
    }

    /// True for a chain of three or more tasks (written as `ring_radii`).
    pub fn is_chain(&self) -> bool {
        !self.relay_radii.is_empty()
    }

    /// The key that holds the wall's radius in this arena's form (for
    /// messages).
    fn wall_key(&self) -> &'static str {
        if self.is_chain() {
            "arena.ring_radii"
        } else {
            "arena.harvest_outer_radius"
        }
    }
}

/// The arena as TOML has it: either form (see [`Arena`]).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct ArenaForm {
    #[serde(skip_serializing_if = "Option::is_none")]
    nest_radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    cache_outer_radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    harvest_outer_radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ring_radii: Option<Vec<f64>>,
}

impl From<Arena> for ArenaForm {
    fn from(a: Arena) -> Self {
        if a.is_chain() {
            ArenaForm { ring_radii: Some(a.ring_radii()), ..ArenaForm::default() }
        } else {
            ArenaForm {
                nest_radius: Some(a.nest_radius),
                cache_outer_radius: Some(a.cache_outer_radius),
                harvest_outer_radius: Some(a.harvest_outer_radius),
                ring_radii: None,
            }
        }
    }
}

impl TryFrom<ArenaForm> for Arena {
    type Error = String;

    /// The three-key form takes the paper's value for a key left out; the
    /// `ring_radii` form is checked here, so its errors name it: at least 3
    /// and at most `MAX_TASKS + 1` entries, each finite and > 0, strictly
    /// increasing.
    fn try_from(f: ArenaForm) -> Result<Self, String> {
        let Some(radii) = f.ring_radii else {
            let d = Arena::default();
            return Ok(Arena {
                nest_radius: f.nest_radius.unwrap_or(d.nest_radius),
                cache_outer_radius: f.cache_outer_radius.unwrap_or(d.cache_outer_radius),
                relay_radii: Vec::new(),
                harvest_outer_radius: f.harvest_outer_radius.unwrap_or(d.harvest_outer_radius),
            });
        };
        let old: Vec<&str> = [
            ("arena.nest_radius", f.nest_radius),
            ("arena.cache_outer_radius", f.cache_outer_radius),
            ("arena.harvest_outer_radius", f.harvest_outer_radius),
        ]
        .iter()
        .filter(|(_, v)| v.is_some())
        .map(|(k, _)| *k)
        .collect();
        if !old.is_empty() {
            return Err(format!(
                "arena.ring_radii and {} are two forms of the arena; give either ring_radii = [r0, ..., rM] \
                 or nest_radius, cache_outer_radius and harvest_outer_radius",
                old.join(", ")
            ));
        }
        check_ring_radii(&radii).map_err(|m| format!("arena.ring_radii: {m}"))?;
        Ok(Arena::from_ring_radii(&radii).expect("checked: at least three radii"))
    }
}

/// The rules of `arena.ring_radii` (see [`Arena`]); the message leaves out
/// the key.
fn check_ring_radii(radii: &[f64]) -> Result<(), String> {
    if radii.len() < 3 {
        return Err(format!(
            "needs at least 3 entries (the nest radius, one cache ring, the wall), got {}",
            radii.len()
        ));
    }
    if radii.len() > MAX_TASKS + 1 {
        return Err(format!("at most {} entries ({MAX_TASKS} tasks), got {}", MAX_TASKS + 1, radii.len()));
    }
    if let Some((j, r)) = radii.iter().enumerate().find(|(_, r)| !(r.is_finite() && **r > 0.0)) {
        return Err(format!("entry {j} must be a finite number > 0, got {r}"));
    }
    if let Some(j) = (1..radii.len()).find(|&j| radii[j] <= radii[j - 1]) {
        return Err(format!(
            "must be strictly increasing (the nest, each cache ring inside out, the wall), \
             got {} after {}",
            radii[j],
            radii[j - 1]
        ));
    }
    Ok(())
}

/// Where a laden harvester drops its item on the way to the light.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DropRule {
    /// At a radius drawn uniformly between the nest edge and the cache's
    /// outer edge, i.e. uniformly along the radial path through the cache
    /// ring ("at random locations along the path to the light source").
    UniformPath,
    /// As soon as the robot has entered the cache ring.
    OnEntry,
}

/// What `swarm.speed` is, given the wheel noise (a reading, issue 13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedReading {
    /// The mean forward speed (the top is `speed` x (1 + noise)).
    #[default]
    Mean,
    /// The top forward speed (the mean is `speed` / (1 + noise)).
    Max,
}

impl SpeedReading {
    fn is_default(&self) -> bool {
        *self == SpeedReading::default()
    }
}

/// `swarm.bearing_noise_scale_deg`'s default: a quarter turn (MODEL.md).
pub const DEFAULT_BEARING_NOISE_SCALE_DEG: f64 = 90.0;

fn is_default_bearing_scale(deg: &f64) -> bool {
    *deg == DEFAULT_BEARING_NOISE_SCALE_DEG
}

/// The robots and the food items (Section IV-B, Section V).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Swarm {
    /// Number of robots N (paper: 50).
    pub robots: u64,
    /// Number of food items, constant over the run (paper: 50).
    pub objects: u64,
    /// Robot diameter in m (Khepera-like, paper: 12 cm).
    pub robot_diameter: f64,
    /// Maximum speed in m per step (paper: 10 cm per step).
    pub speed: f64,
    /// Speed of storing robots relative to `speed` (paper Fig. 8: 0.5, 1, 4).
    pub storing_speed_factor: f64,
    /// Speed of each task's robots relative to `speed`, outer to inner, one
    /// per task (forager's, for chains; when absent every task moves at
    /// `speed` but storing, which moves at `speed x storing_speed_factor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task_speed_factors: Option<Vec<f64>>,
    /// Range of the omnidirectional camera in m (paper: about 3 m).
    pub camera_range: f64,
    /// Range of the infrared obstacle sensors in m (paper: 20 cm).
    pub ir_range: f64,
    /// Largest relative noise on sensing and motor control (paper: 10%).
    pub noise: f64,
    /// What `speed` is (a reading, issue 13; MODEL.md "Robots"): `mean`,
    /// each wheel at `speed` x (1 + U(-noise, noise)), so the top speed is
    /// `speed` x (1 + noise); or `max`, the wheels at `speed` / (1 + noise)
    /// x (1 + U(-noise, noise)), so `speed` is the top ("the maximum moving
    /// speed of robots is 10 cm per time step", Sec. IV-B). Written only
    /// off its default.
    #[serde(skip_serializing_if = "SpeedReading::is_default")]
    pub speed_reading: SpeedReading,
    /// The largest bearing error per unit of `noise`, in degrees (a
    /// reading, issue 13): a measured bearing is off by up to `noise` x
    /// this (default 90: 10 % of a quarter turn, 9 deg; 180 and 360 read
    /// "10 % noise" against a half or a whole turn). Written only off its
    /// default.
    #[serde(skip_serializing_if = "is_default_bearing_scale")]
    pub bearing_noise_scale_deg: f64,
    /// Where harvesters drop their item in the cache ring (ambiguous in the
    /// paper; see MODEL.md).
    pub drop_rule: DropRule,
    /// Largest random turn per step of a wandering robot, in rad (not given
    /// by the paper; see MODEL.md).
    pub wander_turn: f64,
    /// Task partitioning (the paper's method, default true). False is the
    /// first strategy of Section VI: every robot carries its item from the
    /// harvest ring straight to the nest, "carrying food by itself", with no
    /// cache and no task changes (the `no-partition` preset). Written to
    /// scenario.toml only when false.
    #[serde(skip_serializing_if = "is_true")]
    pub partition: bool,
}

fn is_true(b: &bool) -> bool {
    *b
}

impl Default for Swarm {
    fn default() -> Self {
        Self {
            robots: 50,
            objects: 50,
            robot_diameter: 0.12,
            speed: 0.1,
            storing_speed_factor: 1.0,
            task_speed_factors: None,
            camera_range: 3.0,
            ir_range: 0.2,
            noise: 0.1,
            speed_reading: SpeedReading::Mean,
            bearing_noise_scale_deg: DEFAULT_BEARING_NOISE_SCALE_DEG,
            drop_rule: DropRule::OnEntry,
            wander_turn: 0.5,
            partition: true,
        }
    }
}

/// Which task-selection rule the robots follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PolicyKind {
    /// The paper's method: Eq 4 with the threshold regulated by Eq 6.
    Threshold,
    /// Eq 18: the threshold in Eq 4 replaced by the observed storers n.
    NoThreshold,
    /// Eq 19: unlimited camera over the cache ring and a known target count
    /// of storers.
    KnownTarget,
}

/// How a robot turns the probability of Eq 4 into a task change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Decision {
    /// Switch with probability P of the other task (a Bernoulli draw).
    Probabilistic,
    /// Switch when P of the other task is the largest (deterministic given
    /// the observation).
    Argmax,
}

/// What `known-target`'s n counts in Eq 19 (a reading, issue 13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Eq19Count {
    /// The storers inside the transfer (cache) ring: "the current number of
    /// robots in the transfer area" (Sec. V-A), as the text says.
    InRing,
    /// Every storer, wherever it is: like for like with n_bar, which Eq 24
    /// gives for all storers.
    AllStorers,
}

/// Task selection and threshold regulation (Section II-B).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Policy {
    /// The rule (paper: `threshold`; Fig. 5 `no-threshold`; Fig. 6 `known-target`).
    pub kind: PolicyKind,
    /// How P becomes a switch (see MODEL.md for the default).
    pub decision: Decision,
    /// Lower bound of the threshold (paper: 1), also its initial value.
    pub theta_min: f64,
    /// Upper bound of the threshold (paper: 50).
    pub theta_max: f64,
    /// Learning rate of Eq 6 (paper: 1).
    pub eta: f64,
    /// Slope of the sigmoid of Eq 4 (paper: 1).
    pub tau: f64,
    /// Steps between a storer's threshold updates (paper: 20).
    pub storing_update_period: u64,
    /// Steps a robot pauses after a task change (paper: 0; Fig. 9: 50).
    pub task_change_delay: u64,
    /// Target number of storers for `known-target` (Eq 19); when absent,
    /// Appendix A's n_s = r_s/(r_s+r_h) N (Eq 24).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub known_target: Option<f64>,
    /// What `known-target`'s n counts (Eq 19; see MODEL.md): the storers
    /// in the cache ring (the text) or every storer (like for like with
    /// Eq 24's n_bar).
    pub known_target_count: Eq19Count,
}

impl Default for Policy {
    fn default() -> Self {
        Self {
            kind: PolicyKind::Threshold,
            decision: Decision::Probabilistic,
            theta_min: 1.0,
            theta_max: 50.0,
            eta: 1.0,
            tau: 1.0,
            storing_update_period: 20,
            task_change_delay: 0,
            known_target: None,
            known_target_count: Eq19Count::InRing,
        }
    }
}

/// Run length, repeats and seed (Section V: 2000 steps, 20 repeats).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Run {
    /// Number of steps (paper: 2000).
    pub steps: u64,
    /// Independent repeats (paper: 20).
    pub repeats: u32,
    /// Scenario seed; repeat r is seeded from (seed, r) alone.
    pub seed: u64,
}

impl Default for Run {
    fn default() -> Self {
        Self { steps: 2000, repeats: 20, seed: 1 }
    }
}

/// What a timed event does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventAction {
    /// Remove every robot doing `task` (Fig. 10). A carried item is dropped
    /// where the robot stood, so no item leaves the world.
    Kidnap,
}

/// A timed event, applied to the state of step `step` before it is recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// The step at which the event acts (0..=run.steps).
    pub step: u64,
    /// What happens.
    pub action: EventAction,
    /// The task whose robots are affected.
    pub task: Task,
}

/// A scenario that passed [`Scenario::check`]: every field finite and in
/// range, the cross-field rules hold.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedScenario {
    scenario: Scenario,
    warnings: Vec<String>,
}

impl CheckedScenario {
    /// The validated scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Things that are allowed but worth telling the user (e.g. a kidnap of
    /// a whole swarm).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The number of tasks M (2 for the paper's arena).
    pub fn tasks(&self) -> usize {
        self.scenario.arena.tasks()
    }

    /// Each task's speed relative to `swarm.speed`, outer to inner:
    /// `swarm.task_speed_factors`, else 1 for every task but storing, which
    /// moves at `swarm.storing_speed_factor` (the paper's Fig. 8 knob).
    pub fn speed_factors(&self) -> Vec<f64> {
        speed_factors(&self.scenario)
    }

    /// Appendix A, Eq 24: n_s = r_s / (r_s + r_h) N with r_s the cache's and
    /// r_h the harvest ring's outer radius. For a chain, the storing entry of
    /// [`CheckedScenario::appendix_a_counts`].
    ///
    /// The one Eq 24 is macro_model's; a checked scenario's radii are
    /// positive and finite, so it cannot refuse them.
    pub fn appendix_a_n_storing(&self) -> f64 {
        let a = &self.scenario.arena;
        if a.is_chain() {
            return self.appendix_a_counts()[a.tasks() - 1];
        }
        macro_model::appendix_a::eq24_n_storing(
            a.cache_outer_radius,
            a.harvest_outer_radius,
            self.scenario.swarm.robots as f64,
        )
        .expect("a checked scenario has positive finite radii")
    }

    /// Appendix A chained (forager's generalisation, see
    /// `macro_model::appendix_a::chain_n`): each task's predicted count,
    /// outer to inner, n_i / r_i equal across tasks with r_i the outer radius
    /// of the ring task i picks up in. Two tasks: (N - n_s, n_s) of Eq 24.
    pub fn appendix_a_counts(&self) -> Vec<f64> {
        let r = macro_model::appendix_a::chain_work_radii(&self.scenario.arena.ring_radii());
        macro_model::appendix_a::chain_n(&r, self.scenario.swarm.robots as f64)
            .expect("a checked scenario has positive finite radii")
    }

    /// The target count of storers used by `known-target` (Eq 19).
    pub fn known_target(&self) -> f64 {
        self.scenario.policy.known_target.unwrap_or_else(|| self.appendix_a_n_storing())
    }

    /// The target count n_bar of Eq 19 for the robots of the task at stage
    /// `stage` (1..M): [`CheckedScenario::known_target`] for two tasks, the
    /// chained Appendix A count of that task for a chain.
    pub fn known_target_of(&self, stage: usize) -> f64 {
        if self.scenario.arena.is_chain() {
            self.appendix_a_counts()[stage]
        } else {
            self.known_target()
        }
    }

    /// The number of cells of each spatial grid the stepper builds: the
    /// arena's bounding square of half side `harvest_outer_radius +
    /// robot_diameter` cut into cells of side `max(camera_range / 3,
    /// ir_range + robot_diameter)` (the layout of `Stepper::new`).
    pub fn grid_cells(&self) -> u64 {
        grid_cells(&self.scenario)
    }

    /// The spatial grids' half-extent and cell side, in m: cells of a third
    /// of the camera range (1 m in the paper), so a camera query reads 7x7
    /// cells and an IR query 3x3, whatever the swarm size.
    pub fn grid_layout(&self) -> (f64, f64) {
        grid_layout(&self.scenario)
    }
}

fn grid_layout(s: &Scenario) -> (f64, f64) {
    let half = s.arena.harvest_outer_radius + s.swarm.robot_diameter;
    let cell = (s.swarm.camera_range / 3.0).max(s.swarm.ir_range + s.swarm.robot_diameter);
    (half, cell)
}

/// [`CheckedScenario::grid_cells`] for any scenario with finite, positive
/// sizes (saturating for absurd ones).
fn grid_cells(s: &Scenario) -> u64 {
    let (half, cell) = grid_layout(s);
    // `as` saturates, so an absurd arena gives u64::MAX, never a wrap.
    let dim = ((2.0 * half / cell).ceil() as u64).max(1);
    dim.saturating_mul(dim)
}

/// Kidnaps that are allowed but probably not meant: every robot starts as a
/// harvester (Section V), so a kidnap of the harvesters at step 0 removes
/// the whole swarm and one of another task at step 0 removes nobody;
/// kidnaps of every one of the `m` tasks at one step remove every robot
/// then alive.
fn kidnap_warnings(events: &[Event], m: usize) -> Vec<String> {
    let mut warnings = Vec::new();
    let kidnaps = || events.iter().enumerate().filter(|(_, e)| e.action == EventAction::Kidnap);
    for (i, e) in kidnaps() {
        if e.step == 0 && e.task == Task::HARVESTING {
            warnings
                .push(format!("events[{i}]: kidnapping every harvester at step 0 removes the whole swarm"));
        } else if e.step == 0 {
            let whom = if m == 2 { "the storers".to_string() } else { format!("the {} robots", e.task) };
            warnings.push(format!(
                "events[{i}]: kidnapping {whom} at step 0 removes nobody (every robot starts harvesting)"
            ));
        } else if m == 2 {
            if let Some((j, _)) = kidnaps().find(|(j, o)| *j > i && o.step == e.step && o.task != e.task) {
                warnings.push(format!(
                    "events[{i}] and events[{j}]: kidnapping both tasks at step {} removes the whole swarm",
                    e.step
                ));
            }
        } else if kidnaps().all(|(j, o)| j >= i || o.step != e.step) {
            // The first kidnap of its step speaks for the step.
            let same: Vec<(usize, Task)> =
                kidnaps().filter(|(_, o)| o.step == e.step).map(|(j, o)| (j, o.task)).collect();
            let mut tasks: Vec<Task> = same.iter().map(|(_, t)| *t).collect();
            tasks.sort_unstable();
            tasks.dedup();
            if tasks.len() == m {
                let which: Vec<String> = same.iter().map(|(j, _)| format!("events[{j}]")).collect();
                warnings.push(format!(
                    "{}: kidnapping every task at step {} removes the whole swarm",
                    which.join(", "),
                    e.step
                ));
            }
        }
    }
    warnings
}

/// See [`CheckedScenario::speed_factors`].
fn speed_factors(s: &Scenario) -> Vec<f64> {
    match &s.swarm.task_speed_factors {
        Some(f) => f.clone(),
        None => {
            let mut f = vec![1.0; s.arena.tasks()];
            *f.last_mut().expect("at least two tasks") = s.swarm.storing_speed_factor;
            f
        }
    }
}

fn finite(field: &str, v: f64) -> Result<f64, ConfigError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ConfigError::new(field, format!("must be a finite number, got {v}")))
    }
}

fn positive(field: &str, v: f64) -> Result<f64, ConfigError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::new(field, format!("must be > 0, got {v}")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, ConfigError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::new(field, format!("must be >= 0, got {v}")))
    }
}

fn count(field: &str, v: u64, lo: u64, hi: u64) -> Result<u64, ConfigError> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(ConfigError::new(field, format!("must be an integer in [{lo}, {hi}], got {v}")))
    }
}

impl Scenario {
    /// Each task's speed factor, outer to inner, whichever form gives it
    /// (see [`CheckedScenario::speed_factors`]); unchecked.
    pub fn task_speed_factors(&self) -> Vec<f64> {
        speed_factors(self)
    }

    /// This scenario with `robots` robots and as many food items, every
    /// arena radius grown by sqrt(robots / 50), so that the area per robot,
    /// and with it what each robot's camera sees, stays the paper's (the
    /// density-preserving scaling of `forager bench`).
    pub fn density_preserving(mut self, robots: u64) -> Self {
        let k = (robots as f64 / 50.0).sqrt();
        self.swarm.robots = robots;
        self.swarm.objects = robots;
        self.arena.nest_radius *= k;
        self.arena.cache_outer_radius *= k;
        self.arena.relay_radii.iter_mut().for_each(|r| *r *= k);
        self.arena.harvest_outer_radius *= k;
        self
    }

    /// Validates every field and the cross-field rules.
    ///
    /// Besides each field's range, three budgets stop a typo from exhausting
    /// memory or time before the first step: [`MAX_GRID_CELLS`],
    /// [`MAX_RECORDED_STEPS`] and [`MAX_ROBOT_STEPS`]. A kidnap that removes
    /// every robot (or none) is allowed and reported in
    /// [`CheckedScenario::warnings`].
    pub fn check(self) -> Result<CheckedScenario, ConfigError> {
        if self.name.len() > MAX_NAME_LEN || self.name.chars().any(char::is_control) {
            return Err(ConfigError::new(
                "name",
                format!(
                    "must be at most {MAX_NAME_LEN} bytes of printable text, got {} bytes",
                    self.name.len()
                ),
            ));
        }
        let a = &self.arena;
        if a.is_chain() {
            check_ring_radii(&a.ring_radii()).map_err(|m| ConfigError::new("arena.ring_radii", m))?;
        } else {
            positive("arena.nest_radius", a.nest_radius)?;
            positive("arena.cache_outer_radius", a.cache_outer_radius)?;
            positive("arena.harvest_outer_radius", a.harvest_outer_radius)?;
            if a.cache_outer_radius <= a.nest_radius {
                return Err(ConfigError::new(
                    "arena.cache_outer_radius",
                    format!(
                        "must be greater than arena.nest_radius ({}), got {}",
                        a.nest_radius, a.cache_outer_radius
                    ),
                ));
            }
            if a.harvest_outer_radius <= a.cache_outer_radius {
                return Err(ConfigError::new(
                    "arena.cache_outer_radius",
                    format!(
                        "must be less than arena.harvest_outer_radius ({}), got {}",
                        a.harvest_outer_radius, a.cache_outer_radius
                    ),
                ));
            }
        }
        if a.harvest_outer_radius > 1.0e5 {
            let what = if a.is_chain() { "the wall (last entry) must" } else { "must" };
            return Err(ConfigError::new(
                a.wall_key(),
                format!("{what} be at most 1e5 m, got {}", a.harvest_outer_radius),
            ));
        }
        let radii = a.ring_radii();
        let m = a.tasks();
        let harvest_inner = radii[m - 1];
        let s = &self.swarm;
        count("swarm.robots", s.robots, 1, MAX_ENTITIES)?;
        count("swarm.objects", s.objects, 1, MAX_ENTITIES)?;
        positive("swarm.robot_diameter", s.robot_diameter)?;
        if s.robot_diameter >= a.harvest_outer_radius - harvest_inner {
            return Err(ConfigError::new(
                "swarm.robot_diameter",
                format!(
                    "must be smaller than the harvest ring's width ({} m), got {}",
                    a.harvest_outer_radius - harvest_inner,
                    s.robot_diameter
                ),
            ));
        }
        positive("swarm.speed", s.speed)?;
        positive("swarm.storing_speed_factor", s.storing_speed_factor)?;
        if let Some(f) = &s.task_speed_factors {
            let key = "swarm.task_speed_factors";
            if f.len() != m {
                return Err(ConfigError::new(
                    key,
                    format!(
                        "needs one factor per task, outer to inner ({m}: {}), got {}",
                        task_names(m).join(", "),
                        f.len()
                    ),
                ));
            }
            if let Some((i, v)) = f.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
                return Err(ConfigError::new(key, format!("entry {i} must be a finite number > 0, got {v}")));
            }
            if s.storing_speed_factor != 1.0 {
                return Err(ConfigError::new(
                    key,
                    format!(
                        "and swarm.storing_speed_factor ({}) both set the storing speed; give it as the last \
                         entry of task_speed_factors and leave storing_speed_factor at 1",
                        s.storing_speed_factor
                    ),
                ));
            }
        }
        if m == 2 && s.task_speed_factors.is_none() {
            if s.speed * s.storing_speed_factor.max(1.0) * 1.5 > a.cache_outer_radius - a.nest_radius {
                return Err(ConfigError::new(
                    "swarm.speed",
                    format!(
                        "a step must be well inside the cache ring's width ({} m); \
                         speed x storing_speed_factor is {}",
                        a.cache_outer_radius - a.nest_radius,
                        s.speed * s.storing_speed_factor.max(1.0)
                    ),
                ));
            }
        } else {
            let fastest = speed_factors(&self).into_iter().fold(1.0, f64::max);
            let narrowest = (1..m).map(|j| radii[j] - radii[j - 1]).fold(f64::INFINITY, f64::min);
            if s.speed * fastest * 1.5 > narrowest {
                return Err(ConfigError::new(
                    "swarm.speed",
                    format!(
                        "a step must be well inside the narrowest cache ring's width ({narrowest} m); \
                         speed x the largest task speed factor is {}",
                        s.speed * fastest
                    ),
                ));
            }
        }
        positive("swarm.camera_range", s.camera_range)?;
        non_negative("swarm.ir_range", s.ir_range)?;
        finite("swarm.bearing_noise_scale_deg", s.bearing_noise_scale_deg)?;
        if !(0.0..=360.0).contains(&s.bearing_noise_scale_deg) {
            return Err(ConfigError::new(
                "swarm.bearing_noise_scale_deg",
                format!("must be in [0, 360] degrees per unit of noise, got {}", s.bearing_noise_scale_deg),
            ));
        }
        finite("swarm.noise", s.noise)?;
        if !(0.0..1.0).contains(&s.noise) {
            return Err(ConfigError::new("swarm.noise", format!("must be in [0, 1), got {}", s.noise)));
        }
        non_negative("swarm.wander_turn", s.wander_turn)?;
        if s.wander_turn > std::f64::consts::PI {
            return Err(ConfigError::new(
                "swarm.wander_turn",
                format!("must be in [0, pi] rad, got {}", s.wander_turn),
            ));
        }
        let cells = grid_cells(&self);
        if cells > MAX_GRID_CELLS {
            return Err(ConfigError::new(
                a.wall_key(),
                format!(
                    "the arena is too large for its sensor ranges: the spatial grid would need {cells} \
                     cells (at most {MAX_GRID_CELLS}); shrink the arena or raise swarm.camera_range"
                ),
            ));
        }
        let p = &self.policy;
        non_negative("policy.theta_min", p.theta_min)?;
        finite("policy.theta_max", p.theta_max)?;
        if p.theta_min > p.theta_max {
            return Err(ConfigError::new(
                "policy.theta_min",
                format!("must be <= policy.theta_max ({}), got {}", p.theta_max, p.theta_min),
            ));
        }
        non_negative("policy.eta", p.eta)?;
        positive("policy.tau", p.tau)?;
        count("policy.storing_update_period", p.storing_update_period, 1, MAX_STEPS)?;
        count("policy.task_change_delay", p.task_change_delay, 0, MAX_STEPS)?;
        if let Some(t) = p.known_target {
            non_negative("policy.known_target", t)?;
            if a.is_chain() {
                return Err(ConfigError::new(
                    "policy.known_target",
                    "is the two-task model's target number of storers; in a chain, known-target \
                     aims each task at its chained Appendix A count (leave the key out)",
                ));
            }
        }
        let r = &self.run;
        count("run.steps", r.steps, 1, MAX_STEPS)?;
        count("run.repeats", u64::from(r.repeats), 1, u64::from(MAX_REPEATS))?;
        let recorded = u64::from(r.repeats).saturating_mul(r.steps + 1);
        if recorded > MAX_RECORDED_STEPS {
            return Err(ConfigError::new(
                "run.steps",
                format!(
                    "run.repeats x (run.steps + 1) = {recorded} recorded steps is more than \
                     {MAX_RECORDED_STEPS}; run fewer steps or repeats"
                ),
            ));
        }
        let work = s.robots.saturating_mul(r.steps).saturating_mul(u64::from(r.repeats));
        if work > MAX_ROBOT_STEPS {
            return Err(ConfigError::new(
                "swarm.robots",
                format!(
                    "swarm.robots x run.steps x run.repeats = {work} robot-steps is more than \
                     {MAX_ROBOT_STEPS}; run a smaller swarm, fewer steps or fewer repeats"
                ),
            ));
        }
        let mut warnings = Vec::new();
        if let Some(t) = p.known_target {
            if t > s.robots as f64 {
                warnings.push(format!(
                    "policy.known_target = {t} is more than the {} robots; every robot will lean to storing",
                    s.robots
                ));
            }
        }
        for (i, e) in self.events.iter().enumerate() {
            if e.step > r.steps {
                return Err(ConfigError::new(
                    &format!("events[{i}].step"),
                    format!("must be inside the run, 0..={}, got {}", r.steps, e.step),
                ));
            }
            if !e.task.exists_in(m) {
                return Err(ConfigError::new(
                    &format!("events[{i}].task"),
                    format!(
                        "{} is not a task of this arena; its tasks are {}",
                        e.task,
                        task_names(m).join(", ")
                    ),
                ));
            }
        }
        warnings.extend(kidnap_warnings(&self.events, a.tasks()));
        Ok(CheckedScenario { scenario: self, warnings })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(s: Scenario) -> String {
        s.check().expect_err("should be rejected").field
    }

    #[test]
    fn the_noise_readings_are_checked_and_written_only_off_their_default() {
        for bad in [-1.0, 361.0, f64::NAN] {
            let mut s = Scenario::default();
            s.swarm.bearing_noise_scale_deg = bad;
            assert_eq!(field_of(s), "swarm.bearing_noise_scale_deg", "{bad}");
        }
        let text = Scenario::default().to_toml_string();
        assert!(!text.contains("speed_reading") && !text.contains("bearing_noise_scale_deg"), "{text}");
        let mut s = Scenario::default();
        s.swarm.speed_reading = SpeedReading::Max;
        s.swarm.bearing_noise_scale_deg = 180.0;
        let text = s.to_toml_string();
        assert!(text.contains("speed_reading = \"max\"") && text.contains("bearing_noise_scale_deg = 180.0"));
        assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    }

    #[test]
    fn density_preserving_keeps_the_area_per_robot() {
        // 200 robots = 4 x 50: every radius doubles, so the area 4x.
        let s = Scenario::default().density_preserving(200);
        assert_eq!((s.swarm.robots, s.swarm.objects), (200, 200));
        let a = &s.arena;
        assert_eq!((a.nest_radius, a.cache_outer_radius, a.harvest_outer_radius), (2.0, 6.0, 10.0));
        assert_eq!(Scenario::default().density_preserving(50).arena, Scenario::default().arena);
    }

    #[test]
    fn the_papers_grid_is_tiny_and_a_huge_arena_is_refused() {
        let c = Scenario::default().check().unwrap();
        // Half side 5 + 0.12 m in cells of max(3/3, 0.2 + 0.12) = 1 m: 11 x 11.
        assert_eq!(c.grid_cells(), 121);
        let mut s = Scenario::default();
        s.arena.harvest_outer_radius = 1.0e5;
        // (2 x 100000.12 / 1).ceil() = 200001 cells a side.
        assert_eq!(grid_cells(&s), 200_001 * 200_001);
        assert_eq!(field_of(s.clone()), "arena.harvest_outer_radius");
        // A camera wide enough makes the same arena acceptable.
        s.swarm.camera_range = 300.0;
        assert_eq!(grid_cells(&s), 2001 * 2001);
        s.check().unwrap();
    }

    #[test]
    fn run_budgets_refuse_typos_but_keep_the_papers_runs() {
        let mut s = Scenario::default();
        s.run.steps = 2_000_000;
        s.run.repeats = 2;
        s.clone().check().unwrap();
        s.run.repeats = 10;
        // 10 x 2000001 recorded steps > 2e7.
        assert_eq!(field_of(s.clone()), "run.steps");
        let mut s = Scenario::default();
        s.swarm.robots = MAX_ENTITIES;
        s.run.steps = 200_000;
        s.run.repeats = 1;
        // 1e7 x 2e5 = 2e12 robot-steps > 1e12.
        assert_eq!(field_of(s), "swarm.robots");
    }

    #[test]
    fn negative_thresholds_and_unprintable_names_are_refused() {
        let mut s = Scenario::default();
        s.policy.theta_min = -1.0;
        assert_eq!(field_of(s), "policy.theta_min");
        let s = Scenario { name: "two\nlines".into(), ..Scenario::default() };
        assert_eq!(field_of(s), "name");
        let s = Scenario { name: "x".repeat(MAX_NAME_LEN + 1), ..Scenario::default() };
        assert_eq!(field_of(s), "name");
    }

    #[test]
    fn kidnaps_that_empty_the_swarm_are_allowed_but_reported() {
        let kidnap = |step, task| Event { step, action: EventAction::Kidnap, task };
        let warned = |events: Vec<Event>| {
            Scenario { events, ..Scenario::default() }.check().unwrap().warnings().to_vec()
        };
        assert!(warned(vec![kidnap(1000, Task::STORING)]).is_empty());
        let w = warned(vec![kidnap(0, Task::HARVESTING)]);
        assert!(w.len() == 1 && w[0].contains("whole swarm"), "{w:?}");
        let w = warned(vec![kidnap(0, Task::STORING)]);
        assert!(w.len() == 1 && w[0].contains("removes nobody"), "{w:?}");
        let w = warned(vec![
            kidnap(500, Task::STORING),
            kidnap(700, Task::HARVESTING),
            kidnap(500, Task::HARVESTING),
        ]);
        assert_eq!(
            w,
            vec!["events[0] and events[2]: kidnapping both tasks at step 500 removes the whole swarm"]
        );
    }

    fn chain3() -> Scenario {
        Scenario { arena: Arena::from_ring_radii(&[1.0, 3.0, 5.0, 7.0]).unwrap(), ..Scenario::default() }
    }

    #[test]
    fn a_chain_arena_is_checked_naming_ring_radii() {
        let c = chain3().check().unwrap();
        assert_eq!((c.tasks(), c.speed_factors()), (3, vec![1.0, 1.0, 1.0]));
        // Built in code (not parsed), the same rules hold.
        for radii in [&[1.0, 3.0, 3.0, 7.0][..], &[1.0, -3.0, 5.0, 7.0], &[1.0, 3.0, f64::NAN, 7.0]] {
            let s = Scenario { arena: Arena::from_ring_radii(radii).unwrap(), ..Scenario::default() };
            assert_eq!(field_of(s), "arena.ring_radii", "{radii:?}");
        }
        let too_many: Vec<f64> = (1..=MAX_TASKS + 2).map(|r| r as f64 * 2.0).collect();
        let s = Scenario { arena: Arena::from_ring_radii(&too_many).unwrap(), ..Scenario::default() };
        assert!(s.check().unwrap_err().message.contains("at most 9 entries"));
        let mut s = chain3();
        s.arena.harvest_outer_radius = 2.0e5;
        assert_eq!(field_of(s), "arena.ring_radii");
        // The harvest ring of a chain is its outermost ring.
        let mut s = chain3();
        s.swarm.robot_diameter = 2.5;
        assert!(s.check().unwrap_err().message.contains("harvest ring's width (2 m)"));
        assert_eq!(Arena::from_ring_radii(&[1.0, 3.0]), None);
    }

    #[test]
    fn task_speed_factors_need_one_per_task_and_no_second_storing_factor() {
        let mut s = chain3();
        s.swarm.task_speed_factors = Some(vec![1.0, 0.5]);
        assert_eq!(field_of(s.clone()), "swarm.task_speed_factors");
        s.swarm.task_speed_factors = Some(vec![1.0, 0.0, 2.0]);
        assert_eq!(field_of(s.clone()), "swarm.task_speed_factors");
        s.swarm.task_speed_factors = Some(vec![1.0, 0.5, 2.0]);
        assert_eq!(s.clone().check().unwrap().speed_factors(), [1.0, 0.5, 2.0]);
        s.swarm.storing_speed_factor = 2.0;
        let e = s.check().unwrap_err();
        assert!(
            e.field == "swarm.task_speed_factors" && e.message.contains("swarm.storing_speed_factor"),
            "{e}"
        );
        // Without the list, storing_speed_factor is the innermost task's.
        let mut s = chain3();
        s.swarm.storing_speed_factor = 0.5;
        assert_eq!(s.clone().check().unwrap().speed_factors(), [1.0, 1.0, 0.5]);
        // A step must stay well inside the narrowest cache ring (2 m here).
        s.swarm.task_speed_factors = Some(vec![1.0, 14.0, 1.0]);
        s.swarm.storing_speed_factor = 1.0;
        assert_eq!(field_of(s), "swarm.speed");
        // Two tasks may give the list too.
        let mut s = Scenario::default();
        s.swarm.task_speed_factors = Some(vec![1.0, 4.0]);
        assert_eq!(s.check().unwrap().speed_factors(), [1.0, 4.0]);
    }

    #[test]
    fn chains_refuse_a_single_known_target_and_tasks_they_lack() {
        let mut s = chain3();
        s.policy.known_target = Some(10.0);
        assert_eq!(field_of(s), "policy.known_target");
        let kidnap = |task| Event { step: 5, action: EventAction::Kidnap, task };
        let s = Scenario { events: vec![kidnap(Task::relay(1))], ..Scenario::default() };
        assert_eq!(field_of(s), "events[0].task");
        let s = Scenario { events: vec![kidnap(Task::relay(2))], ..chain3() };
        assert_eq!(field_of(s), "events[0].task");
        let s = Scenario { events: vec![kidnap(Task::relay(1))], ..chain3() };
        assert!(s.check().unwrap().warnings().is_empty());
    }

    #[test]
    fn chain_kidnaps_that_empty_the_swarm_are_reported() {
        let kidnap = |step, task| Event { step, action: EventAction::Kidnap, task };
        let warned =
            |events: Vec<Event>| Scenario { events, ..chain3() }.check().unwrap().warnings().to_vec();
        let w = warned(vec![kidnap(0, Task::relay(1))]);
        assert_eq!(w, ["events[0]: kidnapping the relay_1 robots at step 0 removes nobody (every robot starts harvesting)"]);
        // Two of the three tasks at one step leave the third.
        assert!(warned(vec![kidnap(9, Task::STORING), kidnap(9, Task::HARVESTING)]).is_empty());
        let w =
            warned(vec![kidnap(9, Task::STORING), kidnap(9, Task::relay(1)), kidnap(9, Task::HARVESTING)]);
        assert_eq!(
            w,
            ["events[0], events[1], events[2]: kidnapping every task at step 9 removes the whole swarm"]
        );
    }

    #[test]
    fn the_chained_appendix_a_gives_each_task_its_count() {
        let c = chain3().check().unwrap();
        let n = c.appendix_a_counts();
        // 50 robots, work radii (7, 5, 3): 50 x (7, 5, 3) / 15.
        for (got, want) in n.iter().zip([70.0 / 3.0, 50.0 / 3.0, 10.0]) {
            assert!((got - want).abs() < 1e-12, "{n:?}");
        }
        assert_eq!(c.appendix_a_n_storing(), n[2]);
        assert_eq!(c.known_target_of(1), n[1]);
        let two = Scenario::default().check().unwrap();
        assert_eq!(two.appendix_a_counts(), [31.25, 18.75]);
        assert_eq!((two.appendix_a_n_storing(), two.known_target_of(1)), (18.75, 18.75));
    }

    #[test]
    fn density_preserving_grows_every_ring() {
        let s = chain3().density_preserving(200);
        assert_eq!(s.arena.ring_radii(), [2.0, 6.0, 10.0, 14.0]);
    }

    #[test]
    fn a_known_target_beyond_the_swarm_is_reported() {
        let mut s = Scenario::default();
        s.policy.known_target = Some(51.0);
        let c = s.clone().check().unwrap();
        assert!(c.warnings()[0].contains("policy.known_target"), "{:?}", c.warnings());
        s.policy.known_target = Some(50.0);
        assert!(s.check().unwrap().warnings().is_empty());
    }
}
