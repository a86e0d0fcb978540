//! Scenario parameters: plain serde structs whose defaults cite the paper,
//! validated once into a [`CheckedScenario`].
//!
//! Every field is checked for finiteness and range, and the cross-field
//! rules (nest < cache < harvest radius, theta_min <= theta_max, event steps
//! inside the run) are checked together; an error names the field as
//! `section.key` and says what is allowed.

use crate::error::ConfigError;
use crate::task::Task;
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
/// recorded step is a row in memory (48 bytes) and in `runs.csv` (about 30
/// bytes), so the bound keeps a whole run's records near 1.5 GiB.
pub const MAX_RECORDED_STEPS: u64 = 20_000_000;
/// Largest amount of work accepted, `swarm.robots x run.steps x
/// run.repeats` robot-steps: at the paper's size a robot-step takes tens of
/// nanoseconds, so 10^12 is most of a day on one core. The bound turns a
/// typo (an extra zero or three) into a message instead of a run that never
/// ends.
pub const MAX_ROBOT_STEPS: u64 = 1_000_000_000_000;
/// Largest spatial grid accepted, in cells (the simulation keeps three grids
/// over the arena's bounding square, 8 bytes per cell each; see
/// [`CheckedScenario::grid_cells`]). 25 million cells is about 600 MiB.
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

/// The circular arena: a nest disc, the cache (transfer) ring and the
/// harvest ring, all centred on the light (Section IV-A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Arena {
    /// Radius of the central nest in m (paper: 1 m).
    pub nest_radius: f64,
    /// Outer radius of the cache ring in m (paper: 3 m; r_s of Appendix A).
    pub cache_outer_radius: f64,
    /// Outer radius of the harvest ring, where the wall stands, in m
    /// (paper: 5 m, and 15 m in Fig. 7; r_h of Appendix A).
    pub harvest_outer_radius: f64,
}

impl Default for Arena {
    fn default() -> Self {
        Self { nest_radius: 1.0, cache_outer_radius: 3.0, harvest_outer_radius: 5.0 }
    }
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
    /// Range of the omnidirectional camera in m (paper: about 3 m).
    pub camera_range: f64,
    /// Range of the infrared obstacle sensors in m (paper: 20 cm).
    pub ir_range: f64,
    /// Largest relative noise on sensing and motor control (paper: 10%).
    pub noise: f64,
    /// Where harvesters drop their item in the cache ring (ambiguous in the
    /// paper; see MODEL.md).
    pub drop_rule: DropRule,
    /// Largest random turn per step of a wandering robot, in rad (not given
    /// by the paper; see MODEL.md).
    pub wander_turn: f64,
}

impl Default for Swarm {
    fn default() -> Self {
        Self {
            robots: 50,
            objects: 50,
            robot_diameter: 0.12,
            speed: 0.1,
            storing_speed_factor: 1.0,
            camera_range: 3.0,
            ir_range: 0.2,
            noise: 0.1,
            drop_rule: DropRule::OnEntry,
            wander_turn: 0.5,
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

    /// Appendix A, Eq 24: n_s = r_s / (r_s + r_h) N with r_s the cache's and
    /// r_h the harvest ring's outer radius.
    ///
    /// The one Eq 24 is macro_model's; a checked scenario's radii are
    /// positive and finite, so it cannot refuse them.
    pub fn appendix_a_n_storing(&self) -> f64 {
        let a = &self.scenario.arena;
        macro_model::appendix_a::eq24_n_storing(
            a.cache_outer_radius,
            a.harvest_outer_radius,
            self.scenario.swarm.robots as f64,
        )
        .expect("a checked scenario has positive finite radii")
    }

    /// The target count of storers used by `known-target` (Eq 19).
    pub fn known_target(&self) -> f64 {
        self.scenario.policy.known_target.unwrap_or_else(|| self.appendix_a_n_storing())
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
/// the whole swarm and one of the storers at step 0 removes nobody; kidnaps
/// of both tasks at one step remove every robot then alive.
fn kidnap_warnings(events: &[Event]) -> Vec<String> {
    let mut warnings = Vec::new();
    let kidnaps = || events.iter().enumerate().filter(|(_, e)| e.action == EventAction::Kidnap);
    for (i, e) in kidnaps() {
        if e.step == 0 && e.task == Task::HARVESTING {
            warnings
                .push(format!("events[{i}]: kidnapping every harvester at step 0 removes the whole swarm"));
        } else if e.step == 0 && e.task == Task::STORING {
            warnings.push(format!(
                "events[{i}]: kidnapping the storers at step 0 removes nobody (every robot starts harvesting)"
            ));
        } else if let Some((j, _)) = kidnaps().find(|(j, o)| *j > i && o.step == e.step && o.task != e.task) {
            warnings.push(format!(
                "events[{i}] and events[{j}]: kidnapping both tasks at step {} removes the whole swarm",
                e.step
            ));
        }
    }
    warnings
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
        if a.harvest_outer_radius > 1.0e5 {
            return Err(ConfigError::new(
                "arena.harvest_outer_radius",
                format!("must be at most 1e5 m, got {}", a.harvest_outer_radius),
            ));
        }
        let s = &self.swarm;
        count("swarm.robots", s.robots, 1, MAX_ENTITIES)?;
        count("swarm.objects", s.objects, 1, MAX_ENTITIES)?;
        positive("swarm.robot_diameter", s.robot_diameter)?;
        if s.robot_diameter >= a.harvest_outer_radius - a.cache_outer_radius {
            return Err(ConfigError::new(
                "swarm.robot_diameter",
                format!(
                    "must be smaller than the harvest ring's width ({} m), got {}",
                    a.harvest_outer_radius - a.cache_outer_radius,
                    s.robot_diameter
                ),
            ));
        }
        positive("swarm.speed", s.speed)?;
        positive("swarm.storing_speed_factor", s.storing_speed_factor)?;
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
        positive("swarm.camera_range", s.camera_range)?;
        non_negative("swarm.ir_range", s.ir_range)?;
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
                "arena.harvest_outer_radius",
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
        }
        warnings.extend(kidnap_warnings(&self.events));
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
