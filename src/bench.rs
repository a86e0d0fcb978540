//! Speed and memory of the simulation (`forager bench`): one repeat of N
//! robots, or the paper's whole experiment set. Speed is shown by these
//! benchmarks and criterion's, never by timed tests.

use crate::error::{bad_input, Result};
use crate::scenario::{check, pool};
use agent_sim::{presets, CheckedScenario, PhaseTimes, Scenario, Stepper, SwarmState};
use serde::Serialize;
use std::time::Instant;

/// What to time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BenchOptions {
    /// Robots N (and as many food items).
    pub robots: u64,
    /// Steps to time (after one warm-up step).
    pub steps: u64,
    /// Grow every arena radius with sqrt(N/50).
    pub density_preserving: bool,
    /// Worker threads (0 = one per core).
    pub jobs: usize,
}

/// What `forager bench` prints (JSON): the contract of its keys.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// What was timed.
    pub what: String,
    /// Robots N (the sum over presets with --paper).
    pub robots: u64,
    /// Steps timed (the longest preset with --paper).
    pub steps: u64,
    /// Worker threads asked for.
    pub jobs: usize,
    /// Whether the arena grew with sqrt(N/50).
    pub density_preserving: bool,
    /// The harvest ring's outer radius (NaN with --paper).
    pub arena_radius: f64,
    /// Wall time of the timed steps.
    pub wall_seconds: f64,
    /// Robot-steps per wall second.
    pub robot_steps_per_second: f64,
    /// Wall nanoseconds per robot-step.
    pub ns_per_robot_step: f64,
    /// Peak resident set size (Linux VmHWM), if known.
    pub peak_rss_bytes: Option<u64>,
    /// One repeat (and --preset): `ns_per_robot_step` split by the phases
    /// of a step, from the clock read at each phase boundary.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ns_per_robot_step_by_phase: Option<PhaseNs>,
    /// With --paper: each preset's size and the thread time its repeats took.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub presets: Option<Vec<PresetTime>>,
}

/// Wall nanoseconds per robot-step in each phase of a step
/// ([`agent_sim::PhaseTimes`]); they sum to about `ns_per_robot_step` (the
/// rest is the benchmark loop and the clock itself).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PhaseNs {
    /// Rebuilding the grids.
    pub grids: f64,
    /// The plan phase as a whole: `plan + avoid + observe`.
    pub step: f64,
    /// Of the plan phase, what is neither `avoid` nor `observe`: the
    /// decisions' arithmetic, the moves, the random streams.
    pub plan: f64,
    /// Of the plan phase, the IR scans (obstacle avoidance). Estimated from
    /// one robot in `agent_sim::step::SAMPLE_EVERY`, less the clock's cost.
    pub avoid: f64,
    /// Of the plan phase, the camera's queries (the nearest item; d and n
    /// at a decision), estimated as `avoid` is.
    pub observe: f64,
    /// Applying the plans and events.
    pub apply: f64,
    /// The observer: the no-op one here (one repeat is not recorded), so
    /// this is the clock's own cost.
    pub recording: f64,
}

impl PhaseNs {
    fn of(t: PhaseTimes, robot_steps: f64) -> Self {
        let ns = |d: std::time::Duration| d.as_secs_f64() * 1e9 / robot_steps;
        Self {
            grids: ns(t.grids),
            step: ns(t.step),
            plan: ns(t.step.saturating_sub(t.avoid + t.observe)),
            avoid: ns(t.avoid),
            observe: ns(t.observe),
            apply: ns(t.apply),
            recording: ns(t.recording),
        }
    }
}

/// One preset of `bench --paper`.
#[derive(Debug, Clone, Serialize)]
pub struct PresetTime {
    /// Preset name.
    pub name: String,
    /// Its robots N.
    pub robots: u64,
    /// Its repeats.
    pub repeats: u32,
    /// Its steps.
    pub steps: u64,
    /// Sum over its repeats of each repeat's wall time on its thread.
    pub thread_seconds: f64,
    /// Thread nanoseconds per robot-step.
    pub ns_per_robot_step: f64,
}

/// Peak resident set size of this process (Linux `VmHWM`), if known.
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The benchmark scenario: the paper's defaults with N robots and N items.
pub fn scenario(args: &BenchOptions) -> Scenario {
    let mut s = Scenario { name: "bench".into(), ..Scenario::default() };
    if args.density_preserving {
        s = s.density_preserving(args.robots);
    }
    s.swarm.robots = args.robots;
    s.swarm.objects = args.robots;
    s.run.steps = args.steps;
    s.run.repeats = 1;
    s
}

/// Times `steps` steps of one repeat (after one warm-up step).
pub fn one_run(args: &BenchOptions) -> Result<Report> {
    let params = check(scenario(args))?;
    time_one_repeat(&params, args, "one repeat".into())
}

/// Times `args.steps` steps of one repeat of preset `name` as it is (its
/// robots, arena and rules; `args.robots` and `args.density_preserving`
/// are not used), after one warm-up step: a chain's cost per robot-step
/// beside the baseline's.
pub fn preset_run(name: &str, args: &BenchOptions) -> Result<Report> {
    let mut s = presets::get(name)
        .ok_or_else(|| bad_input(format!("--preset {name}: unknown preset; known: {}", presets::names())))?
        .scenario;
    s.run.steps = args.steps;
    s.run.repeats = 1;
    let params = check(s)?;
    time_one_repeat(&params, args, format!("one repeat of preset {name}"))
}

fn time_one_repeat(params: &CheckedScenario, args: &BenchOptions, what: String) -> Result<Report> {
    let s = params.scenario();
    let robots = s.swarm.robots;
    pool(args.jobs)?.install(|| {
        let mut rng = agent_sim::repeat_rng(s.run.seed, 0);
        let mut state = SwarmState::new(params, &mut rng);
        let mut stepper = Stepper::new(params);
        stepper.step(params, &mut state, &mut rng, &mut ());
        let mut stepper = stepper.with_phase_clock();
        let start = Instant::now();
        for _ in 0..args.steps {
            stepper.step(params, &mut state, &mut rng, &mut ());
        }
        let wall = start.elapsed().as_secs_f64();
        let rs = (robots * args.steps) as f64;
        Ok(Report {
            what,
            robots,
            steps: args.steps,
            jobs: args.jobs,
            density_preserving: args.density_preserving,
            arena_radius: s.arena.harvest_outer_radius,
            wall_seconds: wall,
            robot_steps_per_second: rs / wall,
            ns_per_robot_step: wall * 1e9 / rs,
            peak_rss_bytes: peak_rss_bytes(),
            ns_per_robot_step_by_phase: stepper.phase_times().map(|t| PhaseNs::of(t, rs)),
            presets: None,
        })
    })
}

/// Times the paper's whole experiment set: every preset with its repeats
/// and steps, recorded, repeats in parallel on `args.jobs` threads.
pub fn paper_set(args: &BenchOptions) -> Result<Report> {
    let all: Vec<_> = presets::all().into_iter().map(|p| check(p.scenario)).collect::<Result<_>>()?;
    let rs: f64 = all
        .iter()
        .map(|p| {
            let s = p.scenario();
            (s.swarm.robots * s.run.steps) as f64 * f64::from(s.run.repeats)
        })
        .sum();
    let mut thread_seconds = vec![0.0; all.len()];
    let start = Instant::now();
    pool(args.jobs)?.install(|| -> Result<()> {
        use rayon::prelude::*;
        // Every (preset, repeat) pair is one job, so both cores stay busy.
        // One job per rayon task: with rayon's default splitting a thread
        // ran the last 25-50 jobs as one sequential chunk no other thread
        // could steal from, and the other sat idle for a third of the run.
        let jobs: Vec<(usize, u32)> = all
            .iter()
            .enumerate()
            .flat_map(|(k, p)| (0..p.scenario().run.repeats).map(move |r| (k, r)))
            .collect();
        let times: Vec<(usize, f64)> = jobs
            .par_iter()
            .with_max_len(1)
            .map(|&(k, r)| {
                let t = Instant::now();
                let mut rec = agent_sim::Recorder::default();
                agent_sim::run_repeat(&all[k], r, &mut rec);
                (k, t.elapsed().as_secs_f64())
            })
            .collect();
        for (k, t) in times {
            thread_seconds[k] += t;
        }
        Ok(())
    })?;
    let wall = start.elapsed().as_secs_f64();
    Ok(Report {
        what: format!("paper experiment set: {} presets, their repeats and steps, recorded", all.len()),
        robots: all.iter().map(|p| p.scenario().swarm.robots).sum(),
        steps: all.iter().map(|p| p.scenario().run.steps).max().unwrap_or(0),
        jobs: args.jobs,
        density_preserving: false,
        arena_radius: f64::NAN,
        wall_seconds: wall,
        robot_steps_per_second: rs / wall,
        ns_per_robot_step: wall * 1e9 / rs,
        peak_rss_bytes: peak_rss_bytes(),
        ns_per_robot_step_by_phase: None,
        presets: Some(
            all.iter()
                .zip(&thread_seconds)
                .map(|(p, &t)| {
                    let s = p.scenario();
                    let robot_steps = (s.swarm.robots * s.run.steps) as f64 * f64::from(s.run.repeats);
                    PresetTime {
                        name: s.name.clone(),
                        robots: s.swarm.robots,
                        repeats: s.run.repeats,
                        steps: s.run.steps,
                        thread_seconds: t,
                        ns_per_robot_step: t * 1e9 / robot_steps,
                    }
                })
                .collect(),
        ),
    })
}
