//! Speed and memory of the simulation (`forager bench`): one repeat of N
//! robots, or the paper's whole experiment set. Speed is shown by these
//! benchmarks and criterion's, never by timed tests.

use crate::error::{bad_input, Result};
use crate::scenario::{check, pool};
use agent_sim::{presets, CheckedScenario, PhaseTimes, Scenario, Stepper, SwarmState};
use serde::Serialize;
use std::time::{Duration, Instant};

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
    /// How long the pool's threads were kept busy right before the timed
    /// steps ([`WARM_UP`]; 0 with --paper, which times the set as a run
    /// of it takes).
    pub warm_up_seconds: f64,
    /// One repeat (and --preset): `ns_per_robot_step` split by the phases
    /// of a step, from the clock read at each phase boundary.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ns_per_robot_step_by_phase: Option<PhaseNs>,
    /// With --paper: each preset's size and the thread time its repeats took.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub presets: Option<Vec<PresetTime>>,
    /// With --rounds R > 1: every round's `ns_per_robot_step`, in the
    /// order run; the report is the round with the median time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rounds_ns_per_robot_step: Option<Vec<f64>>,
    /// With --ceiling: the speed-up this machine gives --jobs copies of the
    /// one-thread benchmark that share nothing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ceiling: Option<Ceiling>,
}

/// `forager bench --ceiling`: how much faster --jobs one-thread copies of
/// the same repeat, sharing nothing (each its own state, stepper and
/// one-thread pool), get through their work at once than one copy alone.
/// No parallel plan phase can beat this on the same machine: it is the
/// yardstick for `--jobs`' scaling. On a dedicated multi-core machine it
/// is close to the number of copies; on a shared VM it need not be.
#[derive(Debug, Clone, Serialize)]
pub struct Ceiling {
    /// Copies run at once (--jobs).
    pub copies: usize,
    /// The median of the rounds' speed-ups.
    pub speedup: f64,
    /// The median of the rounds' `stepper_speedup`: what the stepper's own
    /// threads get out of the machine, to read against `speedup`.
    pub stepper_speedup: f64,
    /// Each round: one copy alone, then every copy at once, then the
    /// repeat on one pool of as many threads.
    pub rounds: Vec<CeilingRound>,
}

/// One round of [`Ceiling`].
#[derive(Debug, Clone, Serialize)]
pub struct CeilingRound {
    /// One copy on its own: wall nanoseconds per robot-step.
    pub alone_ns_per_robot_step: f64,
    /// Each copy's wall nanoseconds per robot-step while all ran at once.
    pub together_ns_per_robot_step: Vec<f64>,
    /// copies x alone / the mean of together: the work of all the copies
    /// per unit of time, over that of one alone.
    pub speedup: f64,
    /// The same repeat stepped on one pool of `copies` threads (in
    /// parallel from 4096 robots; below, a step runs on one thread).
    pub stepper_ns_per_robot_step: f64,
    /// alone / stepper: the stepper's own speed-up on `copies` threads.
    pub stepper_speedup: f64,
}

/// Wall nanoseconds per robot-step in each phase of a step
/// ([`agent_sim::PhaseTimes`]); they sum to about `ns_per_robot_step` (the
/// rest is the benchmark loop and the clock itself).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PhaseNs {
    /// Rebuilding the grids and finding the neighbours within IR reach:
    /// `grid_rebuild + spatial_order + pairs + pair_lists`, up to the
    /// sampling of those parts.
    pub grids: f64,
    /// Of `grids`, rebuilding the robot and item grids (side by side on a
    /// parallel step). Estimated from one step in
    /// `agent_sim::step::GRID_SAMPLE_EVERY`, as are `pairs` and `pair_lists`.
    pub grid_rebuild: f64,
    /// Of `grids`, moving the robots into spatial order (every 16th step,
    /// from 4096 robots), timed every time.
    pub spatial_order: f64,
    /// Of `grids`, finding the pairs of robots within IR reach (on all
    /// threads of a parallel step).
    pub pairs: f64,
    /// Of `grids`, listing each pair under both its robots (one thread).
    pub pair_lists: f64,
    /// The plan phase as a whole: `plan + avoid + observe`.
    pub step: f64,
    /// Of the plan phase, what is neither `avoid` nor `observe`: the
    /// decisions' arithmetic, the moves (with, since 2026-12-21, applying
    /// each to its robot), the random streams.
    pub plan: f64,
    /// Of the plan phase, the IR scans (obstacle avoidance). Estimated from
    /// one robot in `agent_sim::step::SAMPLE_EVERY`, less the clock's cost.
    pub avoid: f64,
    /// Of the plan phase, the camera's queries (the nearest item; d and n
    /// at a decision), estimated as `avoid` is.
    pub observe: f64,
    /// Applying what the plans do beyond their own robots (grips, drops,
    /// deliveries, task changes) and events.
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
            grid_rebuild: ns(t.grid_rebuild),
            spatial_order: ns(t.spatial_order),
            pairs: ns(t.pairs),
            pair_lists: ns(t.pair_lists),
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
    let params = preset_params(name, args)?;
    time_one_repeat(&params, args, format!("one repeat of preset {name}"))
}

/// Preset `name` as it is, for `args.steps` steps of one repeat.
fn preset_params(name: &str, args: &BenchOptions) -> Result<CheckedScenario> {
    let mut s = presets::get(name)
        .ok_or_else(|| bad_input(format!("--preset {name}: unknown preset; known: {}", presets::names())))?
        .scenario;
    s.run.steps = args.steps;
    s.run.repeats = 1;
    check(s)
}

/// How long every thread of the pool spins right before a benchmark's
/// timed steps. On this project's 2-core VM a core that has been idle runs
/// slow for the first tenth of a second or so: the first of four rounds of
/// 10^4 robots on two threads in one process took 85 ns a robot-step, the
/// other three 63-66, and runs with the threads first kept busy for 200 ms
/// took 57-61 ns where runs without took 72-80, in the same minutes
/// (2026-12-21). A sweep's threads are busy for minutes, so the warm
/// figure is the one that counts.
pub const WARM_UP: Duration = Duration::from_millis(200);

/// Keeps every thread of the current pool busy for `time`.
fn warm_up(time: Duration) {
    let until = Instant::now() + time;
    rayon::broadcast(|_| {
        while Instant::now() < until {
            std::hint::spin_loop();
        }
    });
}

/// The wall seconds of `steps` steps of repeat 0 after one warm-up step,
/// on the current thread pool with its threads warmed up ([`WARM_UP`])
/// first, and the phase times if `clock`.
fn timed_steps(
    params: &CheckedScenario,
    steps: u64,
    clock: bool,
    ready: impl FnOnce(),
) -> (f64, Option<PhaseTimes>) {
    let mut rng = agent_sim::repeat_rng(params.scenario().run.seed, 0);
    let mut state = SwarmState::new(params, &mut rng);
    let mut stepper = Stepper::new(params);
    stepper.step(params, &mut state, &mut rng, &mut ());
    if clock {
        stepper = stepper.with_phase_clock();
    }
    warm_up(WARM_UP);
    ready();
    let start = Instant::now();
    for _ in 0..steps {
        stepper.step(params, &mut state, &mut rng, &mut ());
    }
    (start.elapsed().as_secs_f64(), stepper.phase_times())
}

fn time_one_repeat(params: &CheckedScenario, args: &BenchOptions, what: String) -> Result<Report> {
    let s = params.scenario();
    let robots = s.swarm.robots;
    let (wall, phases) = pool(args.jobs)?.install(|| timed_steps(params, args.steps, true, || {}));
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
        warm_up_seconds: WARM_UP.as_secs_f64(),
        ns_per_robot_step_by_phase: phases.map(|t| PhaseNs::of(t, rs)),
        presets: None,
        rounds_ns_per_robot_step: None,
        ceiling: None,
    })
}

/// `forager bench --ceiling` ([`Ceiling`]) of one repeat (`preset`: of
/// that preset as it is), `rounds` rounds. The report's wall time and rate
/// are those of all the copies at once in the median round.
pub fn ceiling(preset: Option<&str>, args: &BenchOptions, rounds: u32) -> Result<Report> {
    let (params, what) = match preset {
        Some(name) => (preset_params(name, args)?, format!("preset {name}")),
        None => (check(scenario(args))?, "one repeat".to_string()),
    };
    let copies = match args.jobs {
        0 => std::thread::available_parallelism().map_or(1, usize::from),
        n => n,
    };
    let pools: Vec<_> = (0..copies).map(|_| pool(1)).collect::<Result<_>>()?;
    let shared = pool(copies)?;
    let s = params.scenario();
    let rs = (s.swarm.robots * args.steps) as f64;
    let ns = |wall: f64| wall * 1e9 / rs;
    let mut all = Vec::new();
    for _ in 0..rounds.max(1) {
        let alone = pools[0].install(|| timed_steps(&params, args.steps, false, || {})).0;
        // Every copy sets up, then all start their timed steps together.
        let start = std::sync::Barrier::new(copies);
        let walls: Vec<f64> = std::thread::scope(|scope| {
            let running: Vec<_> = pools
                .iter()
                .map(|p| {
                    scope.spawn(|| {
                        p.install(|| {
                            timed_steps(&params, args.steps, false, || {
                                start.wait();
                            })
                        })
                        .0
                    })
                })
                .collect();
            running.into_iter().map(|t| t.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
        });
        let together: Vec<f64> = walls.iter().map(|&w| ns(w)).collect();
        let mean = together.iter().sum::<f64>() / copies as f64;
        let wall = walls.iter().copied().fold(0.0, f64::max);
        let stepper = shared.install(|| timed_steps(&params, args.steps, false, || {})).0;
        all.push((
            wall,
            CeilingRound {
                alone_ns_per_robot_step: ns(alone),
                together_ns_per_robot_step: together,
                speedup: copies as f64 * ns(alone) / mean,
                stepper_ns_per_robot_step: ns(stepper),
                stepper_speedup: alone / stepper,
            },
        ));
    }
    let speedups: Vec<f64> = all.iter().map(|(_, r)| r.speedup).collect();
    let m = median_index(&speedups);
    let (wall, median) = (all[m].0, all[m].1.speedup);
    let stepper: Vec<f64> = all.iter().map(|(_, r)| r.stepper_speedup).collect();
    let stepper_speedup = stepper[median_index(&stepper)];
    let total = rs * copies as f64;
    Ok(Report {
        what: format!("{copies} independent one-thread copies of {what}, alone and at once"),
        robots: s.swarm.robots,
        steps: args.steps,
        jobs: args.jobs,
        density_preserving: args.density_preserving && preset.is_none(),
        arena_radius: s.arena.harvest_outer_radius,
        wall_seconds: wall,
        robot_steps_per_second: total / wall,
        ns_per_robot_step: wall * 1e9 / total,
        peak_rss_bytes: peak_rss_bytes(),
        warm_up_seconds: WARM_UP.as_secs_f64(),
        ns_per_robot_step_by_phase: None,
        presets: None,
        rounds_ns_per_robot_step: None,
        ceiling: Some(Ceiling {
            copies,
            speedup: median,
            stepper_speedup,
            rounds: all.into_iter().map(|(_, r)| r).collect(),
        }),
    })
}

/// The index of the median of `values` (not empty; the lower middle one
/// for an even count).
fn median_index(values: &[f64]) -> usize {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    order[(values.len() - 1) / 2]
}

/// Runs `measure` `rounds` times (at least once) and returns the round
/// with the median `ns_per_robot_step` (the lower middle one for an even
/// count), with every round's figure attached when there are several.
pub fn median_round(rounds: u32, mut measure: impl FnMut() -> Result<Report>) -> Result<Report> {
    let all: Vec<Report> = (0..rounds.max(1)).map(|_| measure()).collect::<Result<_>>()?;
    let ns: Vec<f64> = all.iter().map(|r| r.ns_per_robot_step).collect();
    let mut median = all[median_index(&ns)].clone();
    if all.len() > 1 {
        median.rounds_ns_per_robot_step = Some(ns);
    }
    Ok(median)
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
        warm_up_seconds: 0.0,
        ns_per_robot_step_by_phase: None,
        rounds_ns_per_robot_step: None,
        ceiling: None,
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
