//! Whole runs of every preset: invariants on every step, determinism, and
//! threading that does not change results.

use agent_sim::{presets, run_repeat, InvariantChecker, Recorder, Stepper, SwarmState};

#[test]
fn every_preset_keeps_its_invariants_on_every_step() {
    for p in presets::every() {
        let mut s = p.scenario.clone();
        s.run.steps = s.run.steps.min(1200);
        let params = s.check().unwrap();
        for repeat in 0..2 {
            let mut obs = (InvariantChecker::default(), Recorder::default());
            let state = run_repeat(&params, repeat, &mut obs);
            obs.0.result().unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert_eq!(obs.0.checked, params.scenario().run.steps + 1);
            let rec = &obs.1;
            assert_eq!(rec.series.len() as u64, params.scenario().run.steps + 1);
            // Robots leave only by an event.
            let alive: Vec<u32> = rec.series.iter().map(|s| s.robots()).collect();
            let events: Vec<u64> = params.scenario().events.iter().map(|e| e.step).collect();
            for (t, w) in alive.windows(2).enumerate() {
                if w[1] != w[0] {
                    assert!(events.contains(&(t as u64 + 1)), "{}: robots changed at step {}", p.name, t + 1);
                }
            }
            assert_eq!(state.task_changes as usize, rec.transitions.len());
            // Activity: cumulative, at most one wandering step and one
            // avoidance turn per robot that took the step.
            for w in rec.series.windows(2) {
                let (dw, da) = (
                    w[1].wandering_steps.checked_sub(w[0].wandering_steps),
                    w[1].avoidance_turns.checked_sub(w[0].avoidance_turns),
                );
                let robots = u64::from(w[0].robots());
                assert!(dw.is_some_and(|d| d <= robots) && da.is_some_and(|d| d <= robots), "{}", p.name);
            }
            assert!(state.wandering_steps > 0 && state.avoidance_turns > 0, "{}", p.name);
        }
    }
}

#[test]
fn the_paper_dynamics_appear_in_the_baseline() {
    let mut s = presets::get("baseline").unwrap().scenario;
    s.run.steps = 1000;
    let params = s.check().unwrap();
    let mut rec = Recorder::default();
    run_repeat(&params, 0, &mut rec);
    let last = rec.series.last().unwrap();
    // Storers appear, items reach the nest, and the harvest ring is worked.
    assert!(last.n_storing() > 0 && last.n_harvesting() > 0, "{last:?}");
    assert!(last.nest_deliveries > 100, "{last:?}");
    assert!(rec.series[0].n_storing() == 0 && rec.series[0].cache_objects() == 0);
}

#[test]
fn same_seed_same_run_different_seed_different_run() {
    let mut s = presets::get("baseline").unwrap().scenario;
    s.run.steps = 300;
    let p = s.clone().check().unwrap();
    let (mut a, mut b) = (Recorder::default(), Recorder::default());
    let sa = run_repeat(&p, 3, &mut a);
    let sb = run_repeat(&p, 3, &mut b);
    assert_eq!(a, b);
    assert_eq!(sa, sb);
    let mut c = Recorder::default();
    run_repeat(&p, 4, &mut c);
    assert_ne!(a, c);
    s.run.seed = 2;
    let mut d = Recorder::default();
    run_repeat(&s.check().unwrap(), 3, &mut d);
    assert_ne!(a, d);
}

/// The parallel path plans on two threads and applies the plans in two
/// passes (split here into parts of 7 robots): it must give the very run of
/// the sequential path, also after a kidnap leaves dead robots out of the
/// grid.
#[test]
fn parallel_plan_phase_gives_the_same_run_as_sequential() {
    for (name, steps) in [("double-both", 200), ("kidnap-1000", 1100), ("chain-4", 300)] {
        let mut s = presets::get(name).unwrap().scenario;
        s.run.steps = steps;
        let p = s.check().unwrap();
        let run = |parallel_min: usize| -> SwarmState {
            let mut rng = agent_sim::repeat_rng(p.scenario().run.seed, 0);
            let mut state = SwarmState::new(&p, &mut rng);
            let mut stepper = Stepper::new(&p).with_parallel_min(parallel_min).with_apply_part(7);
            for _ in 0..steps {
                stepper.step(&p, &mut state, &mut rng, &mut ());
            }
            state
        };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let parallel = pool.install(|| run(0));
        let sequential = run(usize::MAX);
        if name == "kidnap-1000" {
            assert!(sequential.removed > 0, "the kidnap happened");
        }
        assert_eq!(parallel, sequential, "{name}");
    }
}

/// Robots kept in spatial order (moved into the robot grid's order every
/// few steps, [`Stepper::with_spatial_min`]) give the very run of robots
/// each in its own slot: the same counts, task changes (by robot index),
/// thresholds, invariants on every step and final state, and the same
/// snapshot bytes; on one thread and on two, through a kidnap (dead robots
/// keep slots), known-target's counts and crowds around an IR scan (more
/// neighbours, up to 18 here, than the IR scan sorts on the stack).
#[test]
fn robots_in_spatial_order_give_the_same_run() {
    use agent_sim::{Observer, ThresholdRecorder};
    let cases = [
        ("double-both", 200),
        ("kidnap-1000", 1100),
        ("chain-4", 300),
        ("known-target", 150),
        ("crowd", 300),
    ];
    for (name, steps) in cases {
        let mut s = presets::get(if name == "crowd" { "baseline" } else { name }).unwrap().scenario;
        if name == "crowd" {
            // Crowds of more than 16 robots within IR reach (the nest).
            s.swarm.robots = 600;
            s.swarm.objects = 600;
        }
        s.run.steps = steps;
        let p = s.check().unwrap();
        type Seen = ((Recorder, ThresholdRecorder), InvariantChecker);
        let run = |spatial_min: usize, parallel_min: usize| -> (SwarmState, Seen) {
            let mut rng = agent_sim::repeat_rng(p.scenario().run.seed, 0);
            let mut state = SwarmState::new(&p, &mut rng);
            let mut seen: Seen =
                ((Recorder::default(), ThresholdRecorder::new(7)), InvariantChecker::default());
            seen.on_start(&p, &state);
            let mut stepper = Stepper::new(&p)
                .with_spatial_min(spatial_min)
                .with_parallel_min(parallel_min)
                .with_apply_part(7);
            let mut moved = false;
            for _ in 0..steps {
                stepper.step(&p, &mut state, &mut rng, &mut seen);
                moved |= !state.robots.in_index_order();
            }
            assert_eq!(moved, spatial_min == 0, "{name}: the robots left their slots");
            (state, seen)
        };
        let (base, base_seen) = run(usize::MAX, usize::MAX);
        base_seen.1.result().unwrap();
        assert!(base_seen.0 .0.transitions.len() > 10 && base_seen.0 .1.samples.len() > 1000, "{name}");
        if name == "kidnap-1000" {
            assert!(base.removed > 0, "the kidnap happened");
        }
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        for (what, (state, seen)) in
            [("sequential", run(0, usize::MAX)), ("parallel", pool.install(|| run(0, 0)))]
        {
            seen.1.result().unwrap_or_else(|e| panic!("{name}, {what}: {e}"));
            assert_eq!(seen.0, base_seen.0, "{name}, {what}: records");
            assert_eq!(state, base, "{name}, {what}: final state");
            assert_eq!(
                serde_json::to_string(&*state.by_index()).unwrap(),
                serde_json::to_string(&base).unwrap(),
                "{name}, {what}: snapshot bytes"
            );
        }
    }
}

/// Several parallel runs side by side in one pool of two threads, each
/// step's spare thread kept busy for its own run ([`Stepper::step`]) but
/// free to run the others' work: every run ends, and each is the run it
/// gives alone on one thread.
#[test]
fn parallel_runs_side_by_side_share_the_pool() {
    use rayon::prelude::*;
    let mut s = presets::get("double-both").unwrap().scenario;
    s.run.steps = 150;
    let p = s.check().unwrap();
    let run = |repeat: u32, parallel_min: usize| -> SwarmState {
        let mut rng = agent_sim::repeat_rng(p.scenario().run.seed, repeat);
        let mut state = SwarmState::new(&p, &mut rng);
        let mut stepper = Stepper::new(&p).with_parallel_min(parallel_min).with_apply_part(7);
        for _ in 0..150 {
            stepper.step(&p, &mut state, &mut rng, &mut ());
        }
        state
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let side_by_side: Vec<SwarmState> = pool.install(|| (0..4).into_par_iter().map(|k| run(k, 0)).collect());
    for (k, state) in side_by_side.iter().enumerate() {
        assert_eq!(*state, run(k as u32, usize::MAX), "repeat {k}");
    }
}

/// A panic inside a parallel step (here the observer's) reaches the caller:
/// the thread kept at hand for the step's phases lets go, nothing hangs.
#[test]
fn a_panic_in_a_parallel_step_reaches_the_caller() {
    struct Fails;
    impl agent_sim::Observer for Fails {
        fn on_step(
            &mut self,
            _: &agent_sim::CheckedScenario,
            state: &SwarmState,
            _: &[agent_sim::TaskChange],
        ) {
            assert!(state.step < 3, "observer fails at step 3");
        }
    }
    let p = presets::get("double-both").unwrap().scenario.check().unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        pool.install(|| {
            let mut rng = agent_sim::repeat_rng(p.scenario().run.seed, 0);
            let mut state = SwarmState::new(&p, &mut rng);
            let mut stepper = Stepper::new(&p).with_parallel_min(0);
            for _ in 0..10 {
                stepper.step(&p, &mut state, &mut rng, &mut Fails);
            }
        })
    }));
    let message = caught.expect_err("the panic is passed on");
    let text = message
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| message.downcast_ref::<String>().map(String::as_str))
        .unwrap_or_default();
    assert!(text.contains("observer fails at step 3"), "{text}");
}

/// A chain works all its rings: by the end every task has robots, every
/// cache holds items, items reach the nest, and every task change is
/// between neighbouring tasks (the invariant checker's rule).
#[test]
fn a_chain_works_every_ring() {
    for name in ["chain-3", "chain-4"] {
        let mut s = presets::get(name).unwrap().scenario;
        s.run.steps = 800;
        let params = s.check().unwrap();
        let mut obs = (InvariantChecker::default(), Recorder::default());
        run_repeat(&params, 0, &mut obs);
        obs.0.result().unwrap();
        let last = obs.1.series.last().unwrap();
        assert_eq!(last.tasks(), params.tasks());
        assert!(last.n().iter().all(|&n| n > 0), "{name}: {:?}", last.n());
        assert!(last.caches().iter().all(|&c| c > 0), "{name}: {:?}", last.caches());
        assert!(last.nest_deliveries > 100, "{name}: {last:?}");
        let m = params.tasks();
        let forward = obs.1.transitions.iter().filter(|c| c.to.stage(m) > c.from.stage(m)).count();
        assert!(forward > 0 && forward < obs.1.transitions.len(), "{name}: changes both ways");
    }
}

#[test]
fn no_partition_delivers_without_a_cache_or_a_task_change() {
    let mut s = presets::get("no-partition").unwrap().scenario;
    s.run.steps = 600;
    let params = s.clone().check().unwrap();
    let base = presets::get("baseline").unwrap().scenario;
    // The baseline's arena, robots and objects.
    assert_eq!(
        (s.arena.clone(), s.swarm.robots, s.swarm.objects),
        (base.arena, base.swarm.robots, base.swarm.objects)
    );
    let mut rec = Recorder::default();
    let state = run_repeat(&params, 0, &mut rec);
    assert_eq!(state.task_changes, 0);
    assert!(rec.series.iter().all(|st| st.n_storing() == 0 && st.cache_objects() == 0));
    assert!(state.nest_deliveries > 10, "{}", state.nest_deliveries);
    assert!(state.robots.theta.iter().all(|&t| t == params.scenario().policy.theta_min));
    // A scenario with partitioning on writes no `partition` line.
    assert!(!presets::get("baseline").unwrap().scenario.to_toml_string().contains("partition"));
    assert!(s.to_toml_string().contains("partition = false"));
}
