//! The state that evolves: robots and food items, as structs of arrays.

use crate::geometry::{norm, uniform_in_ring, zone_of, Zone};
use crate::params::CheckedScenario;
use crate::task::Task;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Marks "no item" in [`Robots::carrying`] and "lying" in [`Items::carrier`].
pub const NONE: u32 = u32::MAX;

/// Per-robot state, one entry per robot ever in the run (indices are stable:
/// a removed robot keeps its slot with `alive = false`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robots {
    /// x position in m.
    pub x: Vec<f64>,
    /// y position in m.
    pub y: Vec<f64>,
    /// Heading as a unit vector: its x component, cos(heading).
    pub dir_x: Vec<f64>,
    /// Heading as a unit vector: its y component, sin(heading).
    pub dir_y: Vec<f64>,
    /// The task the robot is doing.
    pub task: Vec<Task>,
    /// The item carried, or [`NONE`].
    pub carrying: Vec<u32>,
    /// The robot's response threshold for the storing task (Eq 6).
    pub theta: Vec<f64>,
    /// Radius at which a laden harvester drops its item.
    pub drop_radius: Vec<f64>,
    /// Steps left to pause after a task change.
    pub pause: Vec<u32>,
    /// Active steps since the robot became a storer (for the update period).
    pub timer: Vec<u32>,
    /// False once an event removed the robot.
    pub alive: Vec<bool>,
}

impl Robots {
    /// Number of robot slots (alive or not).
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Robot `i`'s heading in rad, in (-pi, pi].
    pub fn heading(&self, i: usize) -> f64 {
        crate::geometry::angle_of((self.dir_x[i], self.dir_y[i]))
    }

    /// True when there are no robot slots.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// Per-item state. There are always exactly `swarm.objects` items.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Items {
    /// x position in m (meaningful while lying).
    pub x: Vec<f64>,
    /// y position in m (meaningful while lying).
    pub y: Vec<f64>,
    /// The robot carrying the item, or [`NONE`] when it lies on the ground.
    pub carrier: Vec<u32>,
}

/// Everything that evolves in one repeat. With the repeat's random stream
/// it is all a run needs to continue (a [`Snapshot`](crate::snapshot::Snapshot)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwarmState {
    /// The step this state is at (0 = initial).
    pub step: u64,
    /// The robots.
    pub robots: Robots,
    /// The food items.
    pub items: Items,
    /// Cumulative task changes.
    pub task_changes: u64,
    /// Cumulative items delivered to the nest.
    pub nest_deliveries: u64,
    /// Robots removed by events so far.
    pub removed: u64,
}

/// Swarm-level counts at one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepStats {
    /// The step.
    pub step: u64,
    /// Robots harvesting.
    pub n_harvesting: u32,
    /// Robots storing.
    pub n_storing: u32,
    /// Items lying in the cache ring.
    pub cache_objects: u32,
    /// Items lying in the harvest ring.
    pub harvest_objects: u32,
    /// Items lying in the nest (always 0: delivered items are recycled).
    pub nest_objects: u32,
    /// Items carried by robots.
    pub carried: u32,
    /// Cumulative task changes.
    pub task_changes: u64,
    /// Cumulative nest deliveries.
    pub nest_deliveries: u64,
}

impl SwarmState {
    /// The initial state (Section IV-B): every robot a harvester at a random
    /// position in the harvest ring with theta = theta_min; every item at a
    /// random position in the harvest ring.
    pub fn new<R: Rng + ?Sized>(params: &CheckedScenario, rng: &mut R) -> Self {
        let s = params.scenario();
        let a = &s.arena;
        let n = s.swarm.robots as usize;
        let m = s.swarm.objects as usize;
        let radius = 0.5 * s.swarm.robot_diameter;
        let mut robots = Robots {
            x: Vec::with_capacity(n),
            y: Vec::with_capacity(n),
            dir_x: Vec::with_capacity(n),
            dir_y: Vec::with_capacity(n),
            task: vec![Task::HARVESTING; n],
            carrying: vec![NONE; n],
            theta: vec![s.policy.theta_min; n],
            drop_radius: vec![a.cache_outer_radius; n],
            pause: vec![0; n],
            timer: vec![0; n],
            alive: vec![true; n],
        };
        for _ in 0..n {
            let (x, y) = uniform_in_ring(
                a.cache_outer_radius + radius,
                a.harvest_outer_radius - radius,
                rng.random(),
                rng.random(),
            );
            robots.x.push(x);
            robots.y.push(y);
            let (s, c) = (std::f64::consts::TAU * rng.random::<f64>() - std::f64::consts::PI).sin_cos();
            robots.dir_x.push(c);
            robots.dir_y.push(s);
        }
        let mut items = Items { x: Vec::with_capacity(m), y: Vec::with_capacity(m), carrier: vec![NONE; m] };
        for _ in 0..m {
            let (x, y) =
                uniform_in_ring(a.cache_outer_radius, a.harvest_outer_radius, rng.random(), rng.random());
            items.x.push(x);
            items.y.push(y);
        }
        Self { step: 0, robots, items, task_changes: 0, nest_deliveries: 0, removed: 0 }
    }

    /// Counts at this step.
    pub fn stats(&self, params: &CheckedScenario) -> StepStats {
        let arena = &params.scenario().arena;
        let mut st = StepStats {
            step: self.step,
            task_changes: self.task_changes,
            nest_deliveries: self.nest_deliveries,
            ..StepStats::default()
        };
        for i in 0..self.robots.len() {
            if self.robots.alive[i] {
                match self.robots.task[i] {
                    Task::HARVESTING => st.n_harvesting += 1,
                    _ => st.n_storing += 1,
                }
            }
        }
        for k in 0..self.items.x.len() {
            if self.items.carrier[k] != NONE {
                st.carried += 1;
                continue;
            }
            match zone_of(arena, norm(self.items.x[k], self.items.y[k])) {
                Zone::Nest => st.nest_objects += 1,
                Zone::Cache => st.cache_objects += 1,
                Zone::Harvest => st.harvest_objects += 1,
            }
        }
        st
    }

    /// Checks the model's invariants; the message says what broke.
    ///
    /// - items: lying in the harvest ring + carried + lying in the cache ring
    ///   = M, none lying in the nest, carrier and carried agree one to one;
    /// - robots: alive + removed = N, each alive robot in exactly one known
    ///   task, thresholds inside [theta_min, theta_max], positions inside the
    ///   wall and finite, heading vectors of unit length.
    pub fn check_invariants(&self, params: &CheckedScenario) -> Result<(), String> {
        let s = params.scenario();
        let m = s.swarm.objects as usize;
        let st = self.stats(params);
        if self.items.x.len() != m || self.items.carrier.len() != m {
            return Err(format!("{} item slots for {m} items", self.items.x.len()));
        }
        let total = st.harvest_objects + st.carried + st.cache_objects;
        if total as usize != m || st.nest_objects != 0 {
            return Err(format!(
                "items: {} harvest + {} carried + {} cache + {} nest != {m}",
                st.harvest_objects, st.carried, st.cache_objects, st.nest_objects
            ));
        }
        for (k, &c) in self.items.carrier.iter().enumerate() {
            if c != NONE {
                let c = c as usize;
                if c >= self.robots.len() || !self.robots.alive[c] || self.robots.carrying[c] != k as u32 {
                    return Err(format!("item {k} claims carrier {c} which does not carry it"));
                }
            }
        }
        let alive = self.robots.alive.iter().filter(|a| **a).count() as u64;
        if alive + self.removed != s.swarm.robots || self.robots.len() as u64 != s.swarm.robots {
            return Err(format!("robots: {alive} alive + {} removed != {}", self.removed, s.swarm.robots));
        }
        let wall = s.arena.harvest_outer_radius;
        for i in 0..self.robots.len() {
            if !self.robots.alive[i] {
                if self.robots.carrying[i] != NONE {
                    return Err(format!("removed robot {i} still carries an item"));
                }
                continue;
            }
            if self.robots.task[i].index() >= Task::COUNT {
                return Err(format!("robot {i} has unknown task {}", self.robots.task[i].0));
            }
            let c = self.robots.carrying[i];
            if c != NONE && self.items.carrier.get(c as usize) != Some(&(i as u32)) {
                return Err(format!("robot {i} carries item {c} whose carrier is someone else"));
            }
            let th = self.robots.theta[i];
            if !(s.policy.theta_min..=s.policy.theta_max).contains(&th) {
                return Err(format!("robot {i} threshold {th} outside [theta_min, theta_max]"));
            }
            let r = norm(self.robots.x[i], self.robots.y[i]);
            if !r.is_finite() || r > wall + 1e-9 {
                return Err(format!("robot {i} at radius {r} outside the wall at {wall}"));
            }
            let len = norm(self.robots.dir_x[i], self.robots.dir_y[i]);
            if !((1.0 - 1e-9)..=(1.0 + 1e-9)).contains(&len) {
                return Err(format!("robot {i} heading vector has length {len}, not 1"));
            }
        }
        Ok(())
    }
}
