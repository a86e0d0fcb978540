//! The state that evolves: robots and food items, as structs of arrays.

use crate::geometry::{norm, ring_of, uniform_in_ring};
use crate::params::CheckedScenario;
use crate::task::{Task, MAX_TASKS};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Marks "no item" in [`Robots::carrying`] and "lying" in [`Items::carrier`].
pub const NONE: u32 = u32::MAX;

/// Per-robot state, one entry per robot ever in the run (indices are stable:
/// a removed robot keeps its slot with `alive = false`).
///
/// The arrays hold the robots in slots. Robot i is in slot i unless the
/// stepper has put a large swarm in spatial order ([`Robots::order`]); a
/// robot's index (its id: its random stream, its rows in `transitions.csv`
/// and `thresholds.csv`, its place in a snapshot) never changes. Equality
/// and snapshots see the robots by index, whatever their slots.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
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
    /// The robots' response thresholds (Eq 6), one per cache ring and robot,
    /// robot-major: robot i's threshold for the task that picks up in
    /// cache k (k = 1..M-1, numbered from the outside in) is
    /// `theta[i * (M - 1) + k - 1]`. With two tasks, one per robot: the
    /// threshold for the storing task.
    pub theta: Vec<f64>,
    /// Radius at which a laden harvester (or relay) drops its item.
    pub drop_radius: Vec<f64>,
    /// Steps left to pause after a task change.
    pub pause: Vec<u32>,
    /// Active steps since the robot took up a task other than harvesting
    /// (for the update period).
    pub timer: Vec<u32>,
    /// False once an event removed the robot.
    pub alive: Vec<bool>,
    /// The robot in each slot: slot s holds robot `order[s]`. Empty while
    /// every robot is in its own slot, as in every state built here and
    /// every state read from a snapshot; the stepper fills it when it puts
    /// a large swarm in spatial order (`Stepper`). Never serialised: a
    /// snapshot is taken of [`SwarmState::by_index`].
    #[serde(skip)]
    pub order: Vec<u32>,
    /// Each robot's slot (the inverse of `order`; empty with it).
    #[serde(skip)]
    pub slot_of: Vec<u32>,
}

impl PartialEq for Robots {
    /// The same robots, each with the same state, whatever their slots.
    fn eq(&self, other: &Self) -> bool {
        if !self.order.is_empty() || !other.order.is_empty() {
            return self.by_index() == other.by_index();
        }
        let Robots { x, y, dir_x, dir_y, task, carrying, theta, drop_radius, pause, timer, alive, .. } = self;
        *x == other.x
            && *y == other.y
            && *dir_x == other.dir_x
            && *dir_y == other.dir_y
            && *task == other.task
            && *carrying == other.carrying
            && *theta == other.theta
            && *drop_radius == other.drop_radius
            && *pause == other.pause
            && *timer == other.timer
            && *alive == other.alive
    }
}

/// The robot (its index) in slot `slot`, by [`Robots::order`] (`order`;
/// empty while every robot is in its own slot).
#[inline]
pub(crate) fn id_of(order: &[u32], slot: usize) -> usize {
    if order.is_empty() {
        slot
    } else {
        order[slot] as usize
    }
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

    /// The robot (its index) in slot `slot`.
    #[inline]
    pub fn id(&self, slot: usize) -> usize {
        id_of(&self.order, slot)
    }

    /// The slot of robot `id`.
    #[inline]
    pub fn slot(&self, id: usize) -> usize {
        if self.slot_of.is_empty() {
            id
        } else {
            self.slot_of[id] as usize
        }
    }

    /// True while every robot is in its own slot.
    pub fn in_index_order(&self) -> bool {
        self.order.is_empty()
    }

    /// The robots with robot i in slot i.
    pub fn by_index(&self) -> std::borrow::Cow<'_, Robots> {
        if self.order.is_empty() {
            return std::borrow::Cow::Borrowed(self);
        }
        let mut r = self.clone();
        let slot_of = std::mem::take(&mut r.slot_of);
        r.order.clear();
        r.gather(&slot_of, self.theta.len() / self.len().max(1), &mut Robots::default());
        std::borrow::Cow::Owned(r)
    }

    /// Puts the robot now in slot `from[s]` into slot s, for every s
    /// (`from`: a permutation of the slots), `per` thresholds a robot; the
    /// robots' indices go with them ([`Robots::order`]). `spare`'s arrays
    /// are the scratch (they end holding the old order's).
    pub fn reorder(&mut self, from: &[u32], per: usize, spare: &mut Robots) {
        debug_assert_eq!(from.len(), self.len());
        spare.order.clear();
        spare.order.extend(from.iter().map(|&s| self.id(s as usize) as u32));
        std::mem::swap(&mut self.order, &mut spare.order);
        self.gather(from, per, spare);
        if self.order.iter().enumerate().all(|(s, &id)| s == id as usize) {
            self.order.clear();
            self.slot_of.clear();
            return;
        }
        self.slot_of.resize(self.order.len(), 0);
        for (s, &id) in self.order.iter().enumerate() {
            self.slot_of[id as usize] = s as u32;
        }
    }

    /// Moves the robot in slot `from[s]` to slot s, for every s, by way of
    /// `spare`'s arrays; leaves `order` and `slot_of` as they are.
    fn gather(&mut self, from: &[u32], per: usize, spare: &mut Robots) {
        fn take<T: Copy>(v: &mut Vec<T>, spare: &mut Vec<T>, from: &[u32]) {
            spare.clear();
            spare.extend(from.iter().map(|&s| v[s as usize]));
            std::mem::swap(v, spare);
        }
        take(&mut self.x, &mut spare.x, from);
        take(&mut self.y, &mut spare.y, from);
        take(&mut self.dir_x, &mut spare.dir_x, from);
        take(&mut self.dir_y, &mut spare.dir_y, from);
        take(&mut self.task, &mut spare.task, from);
        take(&mut self.carrying, &mut spare.carrying, from);
        take(&mut self.drop_radius, &mut spare.drop_radius, from);
        take(&mut self.pause, &mut spare.pause, from);
        take(&mut self.timer, &mut spare.timer, from);
        take(&mut self.alive, &mut spare.alive, from);
        if per == 1 {
            take(&mut self.theta, &mut spare.theta, from);
        } else {
            spare.theta.clear();
            for &s in from {
                let s = s as usize;
                spare.theta.extend_from_slice(&self.theta[s * per..(s + 1) * per]);
            }
            std::mem::swap(&mut self.theta, &mut spare.theta);
        }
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
    /// Cumulative wandering robot-steps: steps in which a robot, active and
    /// unladen in its pick-up ring, saw no item and explored (Section IV-B;
    /// MODEL.md, "Activity"). Observed only: nothing reads it back.
    #[serde(default)]
    pub wandering_steps: u64,
    /// Cumulative IR-avoidance turns: robot-steps in which the IR scan saw
    /// a robot or the wall and turned the robot away (Section IV-B).
    #[serde(default)]
    pub avoidance_turns: u64,
}

/// Swarm-level counts at one step.
///
/// Per-task and per-cache counts are kept in arrays of the largest chain
/// ([`MAX_TASKS`]), so a record never allocates; [`StepStats::n`] and
/// [`StepStats::caches`] give the `tasks` entries that hold counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(try_from = "StepStatsForm", into = "StepStatsForm")]
pub struct StepStats {
    /// The step.
    pub step: u64,
    tasks: u8,
    n: [u32; MAX_TASKS],
    caches: [u32; MAX_TASKS - 1],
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
    /// Cumulative wandering robot-steps ([`SwarmState::wandering_steps`]).
    pub wandering_steps: u64,
    /// Cumulative IR-avoidance turns ([`SwarmState::avoidance_turns`]).
    pub avoidance_turns: u64,
}

impl StepStats {
    /// Empty counts for a chain of `tasks` tasks (2..=[`MAX_TASKS`]).
    pub fn new(step: u64, tasks: usize) -> Self {
        assert!((2..=MAX_TASKS).contains(&tasks), "{tasks} tasks");
        Self { step, tasks: tasks as u8, ..Self::default() }
    }

    /// The number of tasks M.
    pub fn tasks(&self) -> usize {
        usize::from(self.tasks)
    }

    /// Robots per task, by stage (outer to inner: harvesting first).
    pub fn n(&self) -> &[u32] {
        &self.n[..self.tasks()]
    }

    /// Items lying in each cache ring, `cache_1` (the outermost) first.
    pub fn caches(&self) -> &[u32] {
        &self.caches[..self.tasks() - 1]
    }

    /// Robots harvesting.
    pub fn n_harvesting(&self) -> u32 {
        self.n[0]
    }

    /// Robots storing (the innermost task).
    pub fn n_storing(&self) -> u32 {
        self.n[self.tasks() - 1]
    }

    /// Items lying in the innermost cache ring, where storing picks up (the
    /// paper's one cache ring).
    pub fn cache_objects(&self) -> u32 {
        self.caches[self.tasks() - 2]
    }

    /// Robots alive, all tasks.
    pub fn robots(&self) -> u32 {
        self.n().iter().sum()
    }
}

/// [`StepStats`] as serialised (in snapshots): the two-task fields as
/// before chains existed, or the per-task and per-cache lists of a chain.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StepStatsForm {
    step: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    n_harvesting: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    n_storing: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cache_objects: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    n: Option<Vec<u32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    caches: Option<Vec<u32>>,
    harvest_objects: u32,
    nest_objects: u32,
    carried: u32,
    task_changes: u64,
    nest_deliveries: u64,
    #[serde(default)]
    wandering_steps: u64,
    #[serde(default)]
    avoidance_turns: u64,
}

impl From<StepStats> for StepStatsForm {
    fn from(s: StepStats) -> Self {
        let two = s.tasks() == 2;
        StepStatsForm {
            step: s.step,
            n_harvesting: two.then(|| s.n_harvesting()),
            n_storing: two.then(|| s.n_storing()),
            cache_objects: two.then(|| s.cache_objects()),
            n: (!two).then(|| s.n().to_vec()),
            caches: (!two).then(|| s.caches().to_vec()),
            harvest_objects: s.harvest_objects,
            nest_objects: s.nest_objects,
            carried: s.carried,
            task_changes: s.task_changes,
            nest_deliveries: s.nest_deliveries,
            wandering_steps: s.wandering_steps,
            avoidance_turns: s.avoidance_turns,
        }
    }
}

impl TryFrom<StepStatsForm> for StepStats {
    type Error = String;

    fn try_from(f: StepStatsForm) -> Result<Self, String> {
        let (n, caches) = match (f.n_harvesting, f.n_storing, f.cache_objects, f.n, f.caches) {
            (Some(h), Some(s), Some(c), None, None) => (vec![h, s], vec![c]),
            (None, None, None, Some(n), Some(c))
                if (3..=MAX_TASKS).contains(&n.len()) && c.len() + 1 == n.len() =>
            {
                (n, c)
            }
            _ => {
                return Err("step counts need n_harvesting, n_storing and cache_objects (two tasks) or \
                            n and caches with one cache fewer than tasks (a chain of 3 to 8 tasks)"
                    .into())
            }
        };
        let mut s = StepStats::new(f.step, n.len());
        s.n[..n.len()].copy_from_slice(&n);
        s.caches[..caches.len()].copy_from_slice(&caches);
        s.harvest_objects = f.harvest_objects;
        s.nest_objects = f.nest_objects;
        s.carried = f.carried;
        s.task_changes = f.task_changes;
        s.nest_deliveries = f.nest_deliveries;
        s.wandering_steps = f.wandering_steps;
        s.avoidance_turns = f.avoidance_turns;
        Ok(s)
    }
}

impl SwarmState {
    /// The initial state (Section IV-B): every robot a harvester at a random
    /// position in the harvest ring with every theta = theta_min; every item
    /// at a random position in the harvest ring.
    pub fn new<R: Rng + ?Sized>(params: &CheckedScenario, rng: &mut R) -> Self {
        let s = params.scenario();
        let a = &s.arena;
        let harvest_inner = a.ring_radii()[a.tasks() - 1];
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
            theta: vec![s.policy.theta_min; n * (a.tasks() - 1)],
            drop_radius: vec![a.cache_outer_radius; n],
            pause: vec![0; n],
            timer: vec![0; n],
            alive: vec![true; n],
            order: Vec::new(),
            slot_of: Vec::new(),
        };
        for _ in 0..n {
            let (x, y) = uniform_in_ring(
                harvest_inner + radius,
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
            let (x, y) = uniform_in_ring(harvest_inner, a.harvest_outer_radius, rng.random(), rng.random());
            items.x.push(x);
            items.y.push(y);
        }
        Self {
            step: 0,
            robots,
            items,
            task_changes: 0,
            nest_deliveries: 0,
            removed: 0,
            wandering_steps: 0,
            avoidance_turns: 0,
        }
    }

    /// This state with robot i in slot i (itself when it is so already):
    /// what snapshots are taken of.
    pub fn by_index(&self) -> std::borrow::Cow<'_, SwarmState> {
        match self.robots.by_index() {
            std::borrow::Cow::Borrowed(_) => std::borrow::Cow::Borrowed(self),
            std::borrow::Cow::Owned(robots) => {
                std::borrow::Cow::Owned(SwarmState { robots, items: self.items.clone(), ..*self })
            }
        }
    }

    /// Counts at this step.
    pub fn stats(&self, params: &CheckedScenario) -> StepStats {
        // The radii on the stack: a Vec here was an allocation a step.
        let mut all = [0.0; MAX_TASKS + 1];
        let mut m = 0;
        for (slot, r) in all.iter_mut().zip(params.scenario().arena.ring_radii_iter()) {
            *slot = r;
            m += 1;
        }
        let radii = &all[..m];
        let m = m - 1;
        let mut st = StepStats::new(self.step, m);
        st.task_changes = self.task_changes;
        st.nest_deliveries = self.nest_deliveries;
        st.wandering_steps = self.wandering_steps;
        st.avoidance_turns = self.avoidance_turns;
        for i in 0..self.robots.len() {
            if self.robots.alive[i] {
                st.n[self.robots.task[i].stage(m).min(m - 1)] += 1;
            }
        }
        // Items by ring (0 nest .. m harvest) and carried (m + 1), counted
        // without a branch per item: recording runs at every step (its
        // branches mispredicted about once a robot-step in the paper's
        // arena; callgrind --branch-sim).
        let mut bins = [0u32; MAX_TASKS + 2];
        let it = &self.items;
        for ((&x, &y), &carrier) in it.x.iter().zip(&it.y).zip(&it.carrier) {
            let ring = ring_of(radii, norm(x, y));
            bins[if carrier != NONE { m + 1 } else { ring }] += 1;
        }
        st.nest_objects = bins[0];
        st.harvest_objects = bins[m];
        st.carried = bins[m + 1];
        // Ring j holds cache_{M - j}: cache_1 is ring M - 1.
        for (cache, &count) in st.caches[..m - 1].iter_mut().zip(bins[1..m].iter().rev()) {
            *cache = count;
        }
        st
    }

    /// Checks the model's invariants; the message says what broke.
    ///
    /// - items: lying in the harvest ring + carried + lying in the cache
    ///   rings = the number of items, none lying in the nest, carrier and
    ///   carried agree one to one (so each item lies in exactly one ring or
    ///   is carried by exactly one robot);
    /// - robots: alive + removed = N, each alive robot in exactly one task of
    ///   the chain, one threshold per cache ring and robot, each inside
    ///   [theta_min, theta_max], positions inside the wall and finite,
    ///   heading vectors of unit length.
    pub fn check_invariants(&self, params: &CheckedScenario) -> Result<(), String> {
        let s = params.scenario();
        let m = s.swarm.objects as usize;
        let tasks = s.arena.tasks();
        let st = self.stats(params);
        if self.items.x.len() != m || self.items.carrier.len() != m {
            return Err(format!("{} item slots for {m} items", self.items.x.len()));
        }
        let cached: u32 = st.caches().iter().sum();
        let total = st.harvest_objects + st.carried + cached;
        if total as usize != m || st.nest_objects != 0 {
            let cache = if tasks == 2 { "cache".to_string() } else { format!("in {} caches", tasks - 1) };
            return Err(format!(
                "items: {} harvest + {} carried + {cached} {cache} + {} nest != {m}",
                st.harvest_objects, st.carried, st.nest_objects
            ));
        }
        if self.robots.theta.len() != self.robots.len() * (tasks - 1) {
            return Err(format!(
                "{} thresholds for {} robots and {} cache rings",
                self.robots.theta.len(),
                self.robots.len(),
                tasks - 1
            ));
        }
        for (k, &c) in self.items.carrier.iter().enumerate() {
            if c != NONE {
                let c = c as usize;
                let at = (c < self.robots.len()).then(|| self.robots.slot(c));
                if at.is_none_or(|at| !self.robots.alive[at] || self.robots.carrying[at] != k as u32) {
                    return Err(format!("item {k} claims carrier {c} which does not carry it"));
                }
            }
        }
        let alive = self.robots.alive.iter().filter(|a| **a).count() as u64;
        if alive + self.removed != s.swarm.robots || self.robots.len() as u64 != s.swarm.robots {
            return Err(format!("robots: {alive} alive + {} removed != {}", self.removed, s.swarm.robots));
        }
        let wall = s.arena.harvest_outer_radius;
        let r = &self.robots;
        if !r.order.is_empty() && (r.order.len() != r.len() || r.slot_of.len() != r.len()) {
            return Err(format!("{} slots in the order of {} robots", r.order.len(), r.len()));
        }
        for at in 0..r.len() {
            // Robot i, in slot `at`: the messages name the robot.
            let i = r.id(at);
            if i >= r.len() || r.slot(i) != at {
                return Err(format!("slot {at} holds robot {i}, which is not there by the robots' order"));
            }
            if !r.alive[at] {
                if r.carrying[at] != NONE {
                    return Err(format!("removed robot {i} still carries an item"));
                }
                continue;
            }
            if !r.task[at].exists_in(tasks) {
                return Err(format!("robot {i} has task {} outside the {tasks}-task chain", r.task[at].0));
            }
            let c = r.carrying[at];
            if c != NONE && self.items.carrier.get(c as usize) != Some(&(i as u32)) {
                return Err(format!("robot {i} carries item {c} whose carrier is someone else"));
            }
            let per = tasks - 1;
            for &th in &r.theta[at * per..(at + 1) * per] {
                if !(s.policy.theta_min..=s.policy.theta_max).contains(&th) {
                    return Err(format!("robot {i} threshold {th} outside [theta_min, theta_max]"));
                }
            }
            let rad = norm(r.x[at], r.y[at]);
            if !rad.is_finite() || rad > wall + 1e-9 {
                return Err(format!("robot {i} at radius {rad} outside the wall at {wall}"));
            }
            let len = norm(r.dir_x[at], r.dir_y[at]);
            if !((1.0 - 1e-9)..=(1.0 + 1e-9)).contains(&len) {
                return Err(format!("robot {i} heading vector has length {len}, not 1"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Robots moved to other slots are the same robots: equal to the
    /// unmoved ones, the same by index, the same snapshot bytes, their
    /// invariants whole; moved back, in index order again. A broken order
    /// is caught.
    #[test]
    fn robots_in_other_slots_are_the_same_robots() {
        let mut s = crate::presets::get("chain-3").unwrap().scenario;
        s.swarm.robots = 9;
        s.swarm.objects = 9;
        let params = s.check().unwrap();
        let mut rng = crate::run::repeat_rng(7, 0);
        let mut state = SwarmState::new(&params, &mut rng);
        // Distinct thresholds (two a robot), a carrier, a removed robot.
        for (k, th) in state.robots.theta.iter_mut().enumerate() {
            *th = 1.0 + k as f64;
        }
        state.robots.carrying[4] = 2;
        state.items.carrier[2] = 4;
        state.robots.alive[6] = false;
        state.removed = 1;
        let before = state.clone();
        let from = [3u32, 8, 0, 6, 1, 7, 2, 5, 4];
        let mut spare = Robots::default();
        state.robots.reorder(&from, 2, &mut spare);
        let r = &state.robots;
        assert!(!r.in_index_order());
        for (s, &f) in from.iter().enumerate() {
            assert_eq!((r.id(s), r.slot(f as usize)), (f as usize, s));
            assert_eq!(r.x[s], before.robots.x[f as usize]);
            assert_eq!(r.theta[2 * s..2 * s + 2], before.robots.theta[2 * f as usize..2 * f as usize + 2]);
        }
        assert_eq!(state, before);
        assert_eq!(*state.by_index(), before);
        assert_eq!(
            serde_json::to_string(&*state.by_index()).unwrap(),
            serde_json::to_string(&before).unwrap()
        );
        state.check_invariants(&params).unwrap();
        // Robot 4 carries item 2 from slot 8.
        assert_eq!((r.carrying[8], state.items.carrier[2]), (2, 4));
        // Moved again, back into index order: the order is dropped.
        let back: Vec<u32> = (0..9).map(|i| state.robots.slot(i) as u32).collect();
        state.robots.reorder(&back, 2, &mut spare);
        assert!(state.robots.in_index_order());
        assert_eq!(state.robots.x, before.robots.x);
        // A slot that does not hold the robot its order says.
        let mut broken = state.clone();
        broken.robots.reorder(&from, 2, &mut spare);
        broken.robots.slot_of.swap(0, 1);
        let err = broken.check_invariants(&params).unwrap_err();
        assert!(err.contains("not there by the robots' order"), "{err}");
    }
}
