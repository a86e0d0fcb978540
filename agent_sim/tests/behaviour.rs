//! Each behaviour of Section IV-B on hand-built states, noise off, so that
//! the expected outcome can be computed by hand.

use agent_sim::state::{Items, Robots, NONE};
use agent_sim::{
    CheckedScenario, Decision, Event, EventAction, PolicyKind, Recorder, Scenario, Stepper, SwarmState, Task,
};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

fn quiet(edit: impl FnOnce(&mut Scenario)) -> CheckedScenario {
    let mut s = Scenario::default();
    s.swarm.noise = 0.0;
    s.swarm.wander_turn = 0.0;
    // The hand tests set each harvester's drop radius: the uniform-path rule
    // (on-entry tests say so).
    s.swarm.drop_rule = agent_sim::DropRule::UniformPath;
    edit(&mut s);
    s.check().unwrap()
}

struct R {
    x: f64,
    y: f64,
    heading: f64,
    task: Task,
    carrying: u32,
}

fn robot(x: f64, y: f64, heading: f64, task: Task) -> R {
    R { x, y, heading, task, carrying: NONE }
}

/// A state with the given robots and items; `objects`/`robots` of the
/// scenario must match.
fn state(p: &CheckedScenario, robots: &[R], items: &[(f64, f64, u32)]) -> SwarmState {
    let s = p.scenario();
    assert_eq!(robots.len() as u64, s.swarm.robots);
    assert_eq!(items.len() as u64, s.swarm.objects);
    let n = robots.len();
    let rs = Robots {
        x: robots.iter().map(|r| r.x).collect(),
        y: robots.iter().map(|r| r.y).collect(),
        dir_x: robots.iter().map(|r| r.heading.cos()).collect(),
        dir_y: robots.iter().map(|r| r.heading.sin()).collect(),
        task: robots.iter().map(|r| r.task).collect(),
        carrying: robots.iter().map(|r| r.carrying).collect(),
        theta: vec![s.policy.theta_min; n * (s.arena.tasks() - 1)],
        drop_radius: vec![s.arena.cache_outer_radius; n],
        pause: vec![0; n],
        timer: vec![0; n],
        alive: vec![true; n],
        order: Vec::new(),
        slot_of: Vec::new(),
    };
    let it = Items {
        x: items.iter().map(|i| i.0).collect(),
        y: items.iter().map(|i| i.1).collect(),
        carrier: items.iter().map(|i| i.2).collect(),
    };
    let st = SwarmState {
        step: 0,
        robots: rs,
        items: it,
        task_changes: 0,
        nest_deliveries: 0,
        removed: 0,
        wandering_steps: 0,
        avoidance_turns: 0,
    };
    st.check_invariants(p).unwrap();
    st
}

fn step(p: &CheckedScenario, s: &mut SwarmState, rec: &mut Recorder) {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    Stepper::new(p).step(p, s, &mut rng, rec);
    s.check_invariants(p).unwrap();
}

#[test]
fn laden_harvester_heads_for_the_light_at_full_speed() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 1;
    });
    let mut r = robot(4.0, 0.0, 1.0, Task::HARVESTING);
    r.carrying = 0;
    let mut s = state(&p, &[r], &[(0.0, 0.0, 0)]);
    step(&p, &mut s, &mut Recorder::default());
    assert!((s.robots.x[0] - 3.9).abs() < 1e-12, "x = {}", s.robots.x[0]);
    assert!(s.robots.y[0].abs() < 1e-12);
    assert_eq!(s.robots.carrying[0], 0);
}

#[test]
fn harvester_stops_at_its_drop_radius_and_drops_and_decides_in_that_step() {
    let p = quiet(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 2;
        s.policy.decision = Decision::Argmax;
    });
    let mut h = robot(2.03, 0.0, 0.0, Task::HARVESTING);
    h.carrying = 0;
    // One item already lies in the cache 1 m away: d = 1, n = 0.
    let mut s = state(&p, &[h, robot(-4.0, 0.0, 0.0, Task::HARVESTING)], &[(0.0, 0.0, 0), (2.0, 1.0, NONE)]);
    s.robots.drop_radius[0] = 2.0;
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    // The step ends where the path meets the drop radius, and the item is
    // dropped there in the same step.
    assert!((s.robots.x[0] - 2.0).abs() < 1e-12, "x = {}", s.robots.x[0]);
    assert_eq!(s.robots.carrying[0], NONE);
    assert_eq!(s.items.carrier[0], NONE);
    assert!((s.items.x[0] - 2.0).abs() < 1e-12 && s.items.y[0].abs() < 1e-12);
    // Eq 6: theta = clamp(1 - (1 - 0)) = 1; Eq 4: P_s = 0.5, not larger than
    // P_h = 0.5, so with argmax the robot stays a harvester.
    assert_eq!(s.robots.theta[0], 1.0);
    assert_eq!(s.robots.task[0], Task::HARVESTING);
    let st = s.stats(&p);
    assert_eq!((st.cache_objects(), st.harvest_objects, st.carried), (2, 0, 0));
}

#[test]
fn harvester_switches_to_storing_when_demand_exceeds_threshold() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 4;
        s.policy.decision = Decision::Argmax;
    });
    let mut h = robot(2.0, 0.0, 0.0, Task::HARVESTING);
    h.carrying = 0;
    let items = [(0.0, 0.0, 0), (2.0, 0.5, NONE), (2.0, -0.5, NONE), (1.5, 0.0, NONE)];
    let mut s = state(&p, &[h], &items);
    s.robots.drop_radius[0] = 2.0;
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    // d = 3 items seen, n = 0: theta = clamp(1 - 3) = 1, P_s = sigma(2) > 0.5.
    assert_eq!(s.robots.task[0], Task::STORING);
    assert_eq!(s.task_changes, 1);
    assert_eq!(rec.transitions.len(), 1);
    assert_eq!(
        (rec.transitions[0].from, rec.transitions[0].to, rec.transitions[0].step),
        (Task::HARVESTING, Task::STORING, 1)
    );
}

#[test]
fn unladen_harvester_goes_to_the_closest_item_and_grips_it() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 2;
    });
    let mut s = state(&p, &[robot(4.0, 0.0, 2.0, Task::HARVESTING)], &[(4.0, 0.5, NONE), (4.0, -0.8, NONE)]);
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    assert!((s.robots.y[0] - 0.1).abs() < 1e-12 && (s.robots.x[0] - 4.0).abs() < 1e-12);
    for _ in 0..4 {
        step(&p, &mut s, &mut rec);
    }
    assert!((s.robots.y[0] - 0.5).abs() < 1e-12, "y = {}", s.robots.y[0]);
    step(&p, &mut s, &mut rec);
    assert_eq!(s.robots.carrying[0], 0);
    assert_eq!(s.items.carrier[0], 0);
}

#[test]
fn two_robots_on_one_item_the_lower_index_gets_it() {
    let p = quiet(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 1;
        s.swarm.ir_range = 0.0;
    });
    let mut s = state(
        &p,
        &[robot(4.0, 0.03, 0.0, Task::HARVESTING), robot(4.0, -0.03, 0.0, Task::HARVESTING)],
        &[(4.0, 0.0, NONE)],
    );
    step(&p, &mut s, &mut Recorder::default());
    assert_eq!(s.items.carrier[0], 0);
    assert_eq!((s.robots.carrying[0], s.robots.carrying[1]), (0, NONE));
}

#[test]
fn storer_delivers_in_the_nest_and_the_item_reappears_in_the_harvest_ring() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 1;
    });
    let mut r = robot(0.95, 0.0, 0.0, Task::STORING);
    r.carrying = 0;
    let mut s = state(&p, &[r], &[(0.0, 0.0, 0)]);
    step(&p, &mut s, &mut Recorder::default());
    assert_eq!(s.nest_deliveries, 1);
    assert_eq!(s.robots.carrying[0], NONE);
    let rad = s.items.x[0].hypot(s.items.y[0]);
    assert!((3.0..=5.0).contains(&rad), "respawned at {rad}");
}

#[test]
fn storer_collects_only_in_the_cache_ring() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 2;
    });
    // A harvest-ring item 0.5 m away is ignored; the cache item 1 m away is taken.
    let mut s = state(&p, &[robot(2.9, 0.0, 0.0, Task::STORING)], &[(3.4, 0.0, NONE), (1.9, 0.0, NONE)]);
    step(&p, &mut s, &mut Recorder::default());
    assert!((s.robots.x[0] - 2.8).abs() < 1e-12, "x = {}", s.robots.x[0]);
}

#[test]
fn storer_decides_every_update_period_only() {
    let p = quiet(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 1;
        s.policy.decision = Decision::Argmax;
        s.policy.storing_update_period = 20;
    });
    // No demand in view and one storer seen: theta rises by 1 at each decision.
    let mut s = state(
        &p,
        &[robot(2.0, 0.0, 0.0, Task::STORING), robot(-2.0, 0.0, 0.0, Task::STORING)],
        &[(4.0, 0.0, NONE)],
    );
    let mut rec = Recorder::default();
    for _ in 0..19 {
        step(&p, &mut s, &mut rec);
    }
    assert_eq!(s.robots.theta[0], 1.0);
    assert_eq!(s.task_changes, 0);
    step(&p, &mut s, &mut rec);
    // d = 0 < theta: P_s = sigma(-theta) < 0.5, so with argmax both leave.
    assert_eq!(s.task_changes, 2);
    assert_eq!(s.robots.task[0], Task::HARVESTING);
    assert_eq!(rec.transitions.iter().map(|t| t.step).collect::<Vec<_>>(), vec![20, 20]);
}

#[test]
fn a_task_change_pauses_the_robot_for_the_delay() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 4;
        s.policy.decision = Decision::Argmax;
        s.policy.task_change_delay = 5;
    });
    let mut h = robot(2.0, 0.0, 0.0, Task::HARVESTING);
    h.carrying = 0;
    let mut s = state(&p, &[h], &[(0.0, 0.0, 0), (2.0, 0.5, NONE), (2.0, -0.5, NONE), (1.5, 0.0, NONE)]);
    s.robots.drop_radius[0] = 2.0;
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    assert_eq!(s.robots.task[0], Task::STORING);
    let (x, y) = (s.robots.x[0], s.robots.y[0]);
    for _ in 0..5 {
        step(&p, &mut s, &mut rec);
        assert_eq!((s.robots.x[0], s.robots.y[0]), (x, y));
        assert_eq!(s.robots.carrying[0], NONE);
    }
    // Active again: it grips the item it dropped at its feet.
    step(&p, &mut s, &mut rec);
    assert_eq!(s.robots.carrying[0], 0);
}

#[test]
fn kidnap_removes_every_storer_and_keeps_their_items() {
    let mut p = Scenario::default();
    p.swarm.robots = 3;
    p.swarm.objects = 2;
    p.events.push(Event { step: 1, action: EventAction::Kidnap, task: Task::STORING });
    let p = p.check().unwrap();
    let mut s1 = robot(2.0, 0.0, 0.0, Task::STORING);
    s1.carrying = 0;
    let mut s = state(
        &p,
        &[s1, robot(-2.0, 0.0, 0.0, Task::STORING), robot(4.0, 0.0, 0.0, Task::HARVESTING)],
        &[(0.0, 0.0, 0), (4.5, 0.0, NONE)],
    );
    step(&p, &mut s, &mut Recorder::default());
    assert_eq!(s.robots.alive, vec![false, false, true]);
    assert_eq!(s.removed, 2);
    assert_eq!(s.items.carrier[0], NONE);
    let st = s.stats(&p);
    assert_eq!((st.n_storing(), st.n_harvesting()), (0, 1));
}

#[test]
fn ir_sensors_turn_a_robot_away_from_one_ahead() {
    let p = quiet(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 1;
    });
    // Robot 0 wanders east; robot 1 sits 0.2 m ahead, slightly to its right.
    let mut s = state(
        &p,
        &[robot(3.8, 0.0, 0.0, Task::HARVESTING), robot(0.0, -3.6, 0.0, Task::HARVESTING)],
        &[(-4.5, 0.0, NONE)],
    );
    s.robots.x = vec![0.0, 0.2];
    s.robots.y = vec![3.5, 3.47];
    step(&p, &mut s, &mut Recorder::default());
    assert!(s.robots.heading(0) > 0.3, "turned left: heading {}", s.robots.heading(0));
}

#[test]
fn activity_counts_wandering_robots_and_avoidance_turns_only() {
    let p = quiet(|s| {
        s.swarm.robots = 3;
        s.swarm.objects = 2;
    });
    // Robots 0 and 1 see no item within 3 m: both wander. Only robot 0 has
    // a robot within IR range in front of it (robot 0 is behind robot 1),
    // so one avoidance turn. Robot 2 is laden: not wandering.
    let mut laden = robot(-4.0, 0.0, 0.0, Task::HARVESTING);
    laden.carrying = 1;
    let mut s = state(
        &p,
        &[robot(0.0, 3.5, 0.0, Task::HARVESTING), robot(0.2, 3.47, 0.0, Task::HARVESTING), laden],
        &[(-4.5, 0.0, NONE), (0.0, 0.0, 2)],
    );
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    assert_eq!((s.wandering_steps, s.avoidance_turns), (2, 1));
    let st = rec.series.last().unwrap();
    assert_eq!((st.wandering_steps, st.avoidance_turns), (2, 1));
    // Cumulative, at most one of each per robot and step.
    step(&p, &mut s, &mut rec);
    assert!((2..=4).contains(&s.wandering_steps), "{}", s.wandering_steps);
    assert!((1..=3).contains(&s.avoidance_turns), "{}", s.avoidance_turns);
}

#[test]
fn robots_never_cross_the_wall() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 1;
    });
    let mut s = state(&p, &[robot(4.9, 0.0, 0.0, Task::HARVESTING)], &[(-4.5, 0.0, NONE)]);
    for _ in 0..50 {
        step(&p, &mut s, &mut Recorder::default());
        assert!(s.robots.x[0].hypot(s.robots.y[0]) <= 5.0 - 0.06 + 1e-12);
    }
}

/// The wall reflects the heading as the angle rule h' = 2 phi + pi - h
/// (phi the bearing of the contact point), which the stepper computes on
/// unit vectors without angles. Noise, wander and IR off: a harvester at
/// (4.9, 0) heading 0.3 rad outwards hits the wall in one step.
#[test]
fn the_wall_reflects_the_heading() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 1;
        s.swarm.ir_range = 0.0;
    });
    let mut s = state(&p, &[robot(4.9, 0.0, 0.3, Task::HARVESTING)], &[(-4.5, 0.0, NONE)]);
    step(&p, &mut s, &mut Recorder::default());
    let (x, y) = (s.robots.x[0], s.robots.y[0]);
    // Moved 0.1 along 0.3 rad, then put back on the wall radius 5 - 0.06.
    let (fx, fy) = (4.9 + 0.1 * 0.3f64.cos(), 0.1 * 0.3f64.sin());
    assert!((x.hypot(y) - 4.94).abs() < 1e-12, "radius {}", x.hypot(y));
    assert!((y.atan2(x) - fy.atan2(fx)).abs() < 1e-12);
    let phi = y.atan2(x);
    let want = 2.0 * phi + std::f64::consts::PI - 0.3;
    assert!((s.robots.heading(0) - want).abs() < 1e-12, "heading {} vs {want}", s.robots.heading(0));
    let len = s.robots.dir_x[0].hypot(s.robots.dir_y[0]);
    assert!((len - 1.0).abs() < 1e-15);
}

#[test]
fn known_target_sees_the_whole_cache_ring() {
    let p = quiet(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 2;
        s.policy.kind = PolicyKind::KnownTarget;
        s.policy.known_target = Some(5.0);
        s.policy.decision = Decision::Argmax;
    });
    let mut h = robot(2.0, 0.0, 0.0, Task::HARVESTING);
    h.carrying = 0;
    // The other storer and the other item are on the far side, out of camera range.
    let mut s = state(&p, &[h, robot(-2.5, 0.0, 0.0, Task::STORING)], &[(0.0, 0.0, 0), (-2.0, 0.5, NONE)]);
    s.robots.drop_radius[0] = 2.0;
    s.robots.theta[0] = 10.0;
    step(&p, &mut s, &mut Recorder::default());
    // Eq 19: theta = 10 - (5 - 1) = 6, counting the storer 4.5 m away.
    assert_eq!(s.robots.theta[0], 6.0);
}

/// Eq 19's n under its two readings: a storer in the nest is not in the
/// transfer area (`in-ring`, the text) but is one of the storers Eq 24's
/// n_bar counts (`all-storers`, like for like).
#[test]
fn known_target_counts_the_storers_in_the_ring_or_all_of_them() {
    let theta_with = |count: agent_sim::Eq19Count| {
        let p = quiet(|s| {
            s.swarm.robots = 3;
            s.swarm.objects = 2;
            s.policy.kind = PolicyKind::KnownTarget;
            s.policy.known_target = Some(5.0);
            s.policy.decision = Decision::Argmax;
            s.policy.known_target_count = count;
        });
        let mut h = robot(2.0, 0.0, 0.0, Task::HARVESTING);
        h.carrying = 0;
        let robots = [h, robot(-2.5, 0.0, 0.0, Task::STORING), robot(0.3, 0.3, 0.0, Task::STORING)];
        let mut s = state(&p, &robots, &[(0.0, 0.0, 0), (-2.0, 0.5, NONE)]);
        s.robots.drop_radius[0] = 2.0;
        s.robots.theta[0] = 10.0;
        step(&p, &mut s, &mut Recorder::default());
        s.robots.theta[0]
    };
    // In the ring: one storer (the one in the nest is not), 10 - (5 - 1) = 6.
    assert_eq!(theta_with(agent_sim::Eq19Count::InRing), 6.0);
    // All storers: two, 10 - (5 - 2) = 7.
    assert_eq!(theta_with(agent_sim::Eq19Count::AllStorers), 7.0);
}

#[test]
fn on_entry_rule_drops_at_the_first_step_inside_the_cache() {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 1;
        s.swarm.drop_rule = agent_sim::DropRule::OnEntry;
    });
    let mut h = robot(3.05, 0.0, 0.0, Task::HARVESTING);
    h.carrying = 0;
    let mut s = state(&p, &[h], &[(0.0, 0.0, 0)]);
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    assert!((s.robots.x[0] - 2.95).abs() < 1e-12);
    assert_eq!(s.items.carrier[0], NONE);
    assert!((s.items.x[0] - 2.95).abs() < 1e-12);
}

/// Follows every laden harvester of a run with noise on: the steps each trip
/// spends inside the cache ring, and the steps a laden harvester ends within
/// 1 mm outside its drop radius without having dropped (a stall).
#[derive(Default)]
struct Trips {
    inside: Vec<u32>,
    finished: Vec<u32>,
    stalled: u64,
}

impl agent_sim::Observer for Trips {
    fn on_start(&mut self, p: &CheckedScenario, _: &SwarmState) {
        self.inside = vec![0; p.scenario().swarm.robots as usize];
    }
    fn on_step(&mut self, p: &CheckedScenario, s: &SwarmState, _: &[agent_sim::TaskChange]) {
        let cache = p.scenario().arena.cache_outer_radius;
        let r = &s.robots;
        for i in 0..r.len() {
            let laden = r.alive[i] && r.task[i] == Task::HARVESTING && r.carrying[i] != NONE;
            let rad = r.x[i].hypot(r.y[i]);
            if laden && rad < cache {
                self.inside[i] += 1;
                let gap = rad - r.drop_radius[i];
                if (0.0..1e-3).contains(&gap) {
                    self.stalled += 1;
                }
            } else if self.inside[i] > 0 {
                self.finished.push(self.inside[i]);
                self.inside[i] = 0;
            }
        }
    }
}

/// Issue 13, fix 1: with the step capped at the radial gap, a noisy heading
/// left a laden harvester creeping at its drop circle for several steps
/// (measured on this test's runs before the fix: 5546 stalled steps in 1162
/// trips, 15.4 steps inside the ring per trip on average, 40 at most). It
/// now drops in the step in which its path reaches the drop radius (after:
/// 14 stalled steps, where avoidance turned a robot off a path that would
/// have met the circle; 10.6 steps per trip, 26 at most).
#[test]
fn laden_harvesters_drop_in_the_step_they_reach_their_drop_radius_with_noise_on() {
    let mut sc = agent_sim::presets::get("baseline").unwrap().scenario;
    sc.run.steps = 600;
    // The stall was of the uniform-path rule (on entry the first step inside drops).
    sc.swarm.drop_rule = agent_sim::DropRule::UniformPath;
    let p = sc.check().unwrap();
    let mut trips = Trips::default();
    for repeat in 0..4 {
        agent_sim::run_repeat(&p, repeat, &mut trips);
    }
    let n = trips.finished.len();
    let mean = trips.finished.iter().map(|&t| f64::from(t)).sum::<f64>() / n as f64;
    let max = trips.finished.iter().copied().max().unwrap();
    eprintln!("trips {n}, stalled steps {}, steps inside the ring: mean {mean:.2}, max {max}", trips.stalled);
    assert!(n > 200, "{n} trips");
    assert!(trips.stalled * 50 < n as u64, "{} stalled steps in {n} trips", trips.stalled);
    // The drop radius is uniform in [1, 3): on average 1 m in at 0.1 m per
    // step, 10 steps; at most 2 m at 0.09 m per step (wheels 10 % slow) and
    // cos 9 deg of bearing noise, 23 steps, plus detours around robots.
    assert!((8.0..13.0).contains(&mean), "mean {mean}");
    assert!(max <= 30, "max {max}");
}

// ---------------------------------------------------------------- chains

/// `quiet` on the chain-3 arena: ring radii 1, 3, 5, 7 m, so cache_2 (where
/// relay_1 drops and storing picks up) is 1..3 m, cache_1 (where harvesting
/// drops and relay_1 picks up) 3..5 m, the harvest ring 5..7 m.
fn quiet_chain(edit: impl FnOnce(&mut Scenario)) -> CheckedScenario {
    quiet(|s| {
        s.arena = agent_sim::Arena::from_ring_radii(&[1.0, 3.0, 5.0, 7.0]).unwrap();
        edit(s);
    })
}

const RELAY_1: Task = Task(2);

#[test]
fn a_relay_goes_for_the_closest_item_of_its_own_ring_only() {
    let p = quiet_chain(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 4;
    });
    // From (3.2, 0): an item of cache_2 0.3 m away and one of the harvest
    // ring 1.9 m away are ignored; of cache_1's two, the one 0.5 m away
    // (item 1) is taken, not the one 0.8 m away.
    let items = [(2.9, 0.0, NONE), (3.2, 0.5, NONE), (5.1, 0.0, NONE), (3.2, -0.8, NONE)];
    let mut s = state(&p, &[robot(3.2, 0.0, 2.0, RELAY_1)], &items);
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    assert!((s.robots.y[0] - 0.1).abs() < 1e-12 && (s.robots.x[0] - 3.2).abs() < 1e-12);
    for _ in 0..5 {
        step(&p, &mut s, &mut rec);
    }
    assert_eq!(s.robots.carrying[0], 1);
    assert_eq!(s.items.carrier[1], 0);
    // The drop radius is drawn in its drop ring, cache_2: [1, 3).
    assert!((1.0..3.0).contains(&s.robots.drop_radius[0]), "{}", s.robots.drop_radius[0]);
}

#[test]
fn a_laden_relay_heads_in_drops_in_the_next_ring_in_and_decides_about_it() {
    let p = quiet_chain(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 1;
        s.policy.decision = Decision::Argmax;
    });
    let mut relay = robot(4.0, 0.0, 0.0, RELAY_1);
    relay.carrying = 0;
    // A storer 2.5 m from the drop point, in view: n = 1.
    let storer = robot(0.0, 2.0, 0.0, Task::STORING);
    let mut s = state(&p, &[relay, storer], &[(0.0, 0.0, 0)]);
    s.robots.drop_radius[0] = 2.5;
    let mut rec = Recorder::default();
    for t in 1..=15 {
        step(&p, &mut s, &mut rec);
        assert_eq!(s.robots.carrying[0] == NONE, t == 15, "step {t}");
    }
    // 15 steps of 0.1 m in, to the drop circle, and the item lies there, in cache_2.
    assert!((s.robots.x[0] - 2.5).abs() < 1e-9, "x = {}", s.robots.x[0]);
    assert!((s.items.x[0] - 2.5).abs() < 1e-9 && s.items.carrier[0] == NONE);
    assert_eq!(s.stats(&p).caches(), [0, 1]);
    // Its threshold for cache_2 (the second of its two): Eq 6 with d = 0
    // (its own item is not yet counted) and n = 1 storer: 1 - (0 - 1) = 2;
    // Eq 4: P_s = sigma(-2) < 0.5, so it stays a relay. Cache_1's is untouched.
    assert_eq!((s.robots.theta[0], s.robots.theta[1]), (1.0, 2.0));
    assert_eq!(s.robots.task[0], RELAY_1);
    // Unladen inside its pick-up ring's inner edge, it heads back out.
    step(&p, &mut s, &mut rec);
    assert!(s.robots.x[0] > 2.5);
}

#[test]
fn a_laden_relay_takes_up_storing_when_the_inner_cache_is_in_demand() {
    let p = quiet_chain(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 4;
        s.policy.decision = Decision::Argmax;
    });
    let mut relay = robot(2.0, 0.0, 0.0, RELAY_1);
    relay.carrying = 0;
    let items = [(0.0, 0.0, 0), (2.0, 0.5, NONE), (2.0, -0.5, NONE), (1.5, 0.0, NONE)];
    let mut s = state(&p, &[relay], &items);
    s.robots.drop_radius[0] = 2.0;
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    // d = 3 in cache_2, n = 0: theta = 1, P_s = sigma(2) > 0.5.
    assert_eq!(s.robots.task[0], Task::STORING);
    assert_eq!((rec.transitions[0].from, rec.transitions[0].to), (RELAY_1, Task::STORING));
}

#[test]
fn a_relay_decides_every_update_period_whether_to_go_back_to_harvesting() {
    let p = quiet_chain(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 1;
        s.policy.decision = Decision::Argmax;
        s.policy.storing_update_period = 20;
    });
    // Two relays in cache_1 1 m apart, no item in view: d = 0, n = 1.
    let mut s =
        state(&p, &[robot(4.0, 0.0, 1.6, RELAY_1), robot(4.0, 1.0, 1.6, RELAY_1)], &[(-6.0, 0.0, NONE)]);
    let mut rec = Recorder::default();
    for _ in 0..19 {
        step(&p, &mut s, &mut rec);
        for i in 0..2 {
            let r = s.robots.x[i].hypot(s.robots.y[i]);
            assert!((3.0..5.0).contains(&r), "a wandering relay keeps to cache_1: {r}");
        }
    }
    assert_eq!((s.task_changes, s.robots.theta[0]), (0, 1.0));
    step(&p, &mut s, &mut rec);
    // Eq 6 on cache_1's threshold (they wander side by side, 1 m apart, and
    // see each other), theta = 1 - (0 - 1) = 2; Eq 4: P = sigma(-2) < 0.5,
    // so with argmax both go back out.
    assert_eq!(s.robots.theta[0], 2.0);
    assert_eq!(s.robots.theta[1], 1.0, "cache_2's threshold is not touched");
    assert_eq!(s.task_changes, 2);
    assert_eq!(s.robots.task[0], Task::HARVESTING);
    assert!(rec.transitions.iter().all(|t| (t.from, t.to, t.step) == (RELAY_1, Task::HARVESTING, 20)));
}

#[test]
fn in_a_chain_harvesters_drop_in_the_outermost_cache_and_storers_work_the_innermost() {
    let p = quiet_chain(|s| {
        s.swarm.robots = 2;
        s.swarm.objects = 3;
        s.swarm.drop_rule = agent_sim::DropRule::OnEntry;
    });
    let mut h = robot(6.0, 0.0, 0.0, Task::HARVESTING);
    h.carrying = 0;
    // The storer at (-2.9, 0): an item of cache_1 0.3 m away is ignored,
    // the cache_2 item 1 m away is taken.
    let storer = robot(-2.9, 0.0, 0.0, Task::STORING);
    let mut s = state(&p, &[h, storer], &[(0.0, 0.0, 0), (-3.2, 0.0, NONE), (-1.9, 0.0, NONE)]);
    s.robots.drop_radius[0] = 5.0;
    let mut rec = Recorder::default();
    step(&p, &mut s, &mut rec);
    assert!((s.robots.x[1] + 2.8).abs() < 1e-12, "storer x = {}", s.robots.x[1]);
    for _ in 0..10 {
        step(&p, &mut s, &mut rec);
    }
    // 6.0 -> 5.0 is still the harvest ring (a boundary belongs outside);
    // the 11th step lands at 4.9, inside cache_1, and drops there.
    assert_eq!(s.items.carrier[0], NONE);
    assert!((s.items.x[0] - 4.9).abs() < 1e-9, "dropped at {}", s.items.x[0]);
    let st = s.stats(&p);
    assert_eq!((st.caches(), st.harvest_objects), (&[2, 0][..], 0));
    assert_eq!(st.carried, 1, "the storer holds the cache_2 item");
}

#[test]
fn a_kidnap_of_a_relay_task_removes_only_its_robots() {
    let mut sc = Scenario {
        arena: agent_sim::Arena::from_ring_radii(&[1.0, 3.0, 5.0, 7.0]).unwrap(),
        ..Scenario::default()
    };
    sc.swarm.robots = 3;
    sc.swarm.objects = 1;
    sc.events.push(Event { step: 1, action: EventAction::Kidnap, task: RELAY_1 });
    let p = sc.check().unwrap();
    let mut relay = robot(4.0, 0.0, 0.0, RELAY_1);
    relay.carrying = 0;
    let robots = [relay, robot(2.0, 0.0, 0.0, Task::STORING), robot(6.0, 0.0, 0.0, Task::HARVESTING)];
    let mut s = state(&p, &robots, &[(0.0, 0.0, 0)]);
    step(&p, &mut s, &mut Recorder::default());
    assert_eq!(s.robots.alive, vec![false, true, true]);
    assert_eq!(s.items.carrier[0], NONE, "its item is left where it stood");
    assert_eq!(s.stats(&p).n(), [1, 0, 1]);
}

// ------------------------------------------------ readings of the noise (issue 13)

/// One laden harvester at (4, 0) heading for the light, noise 0.1 on and
/// `edit` applied: its move in one step from each of `seeds` seeds, as
/// (length, angle off the inward direction in degrees).
fn noisy_moves_to_the_light(edit: impl Fn(&mut Scenario), seeds: u64) -> Vec<(f64, f64)> {
    let p = quiet(|s| {
        s.swarm.robots = 1;
        s.swarm.objects = 1;
        s.swarm.noise = 0.1;
        edit(s);
    });
    (0..seeds)
        .map(|seed| {
            let mut r = robot(4.0, 0.0, std::f64::consts::PI, Task::HARVESTING);
            r.carrying = 0;
            let mut s = state(&p, &[r], &[(0.0, 0.0, 0)]);
            let mut rng = Pcg64Mcg::seed_from_u64(seed);
            Stepper::new(&p).step(&p, &mut s, &mut rng, &mut Recorder::default());
            let (dx, dy) = (s.robots.x[0] - 4.0, s.robots.y[0]);
            (dx.hypot(dy), dy.atan2(-dx).to_degrees().abs())
        })
        .collect()
}

#[test]
fn speed_reading_max_makes_swarm_speed_the_top_speed() {
    let stat = |v: &[(f64, f64)]| {
        let top = v.iter().map(|m| m.0).fold(0.0, f64::max);
        (top, v.iter().map(|m| m.0).sum::<f64>() / v.len() as f64)
    };
    // mean (the default): wheels at 0.1 x (1 + U(-0.1, 0.1)), top 0.11.
    let (top, mean) = stat(&noisy_moves_to_the_light(|_| {}, 400));
    assert!(top <= 0.11 + 1e-12 && top > 0.108, "top {top}");
    assert!((mean - 0.1).abs() < 0.002, "mean {mean}");
    // max: wheels at 0.1 / 1.1 x (1 + U(-0.1, 0.1)), top 0.1, mean 0.0909.
    let (top, mean) =
        stat(&noisy_moves_to_the_light(|s| s.swarm.speed_reading = agent_sim::SpeedReading::Max, 400));
    assert!(top <= 0.1 + 1e-12 && top > 0.098, "top {top}");
    assert!((mean - 0.1 / 1.1).abs() < 0.002, "mean {mean}");
}

#[test]
fn the_bearing_noise_scale_sets_the_largest_bearing_error() {
    // The move's direction is the measured bearing turned by half the
    // step's wheel turn, at most (0.02 / 0.12) / 2 rad = 4.8 deg (wheels
    // 0.1 x (1 +- 0.1) apart by up to 0.02 m per step, wheel base 0.12 m).
    let turn = (0.2 * 0.1 / 0.12 / 2.0f64).to_degrees();
    let worst = |deg: f64| {
        let moves = noisy_moves_to_the_light(|s| s.swarm.bearing_noise_scale_deg = deg, 400);
        moves.iter().map(|m| m.1).fold(0.0, f64::max)
    };
    let none = worst(0.0);
    assert!(none <= turn + 1e-9, "{none}");
    let quarter = worst(90.0);
    assert!(quarter <= 9.0 + turn + 1e-9 && quarter > 8.0, "{quarter}");
    let whole = worst(360.0);
    assert!(whole <= 36.0 + turn + 1e-9 && whole > 30.0, "{whole}");
}
