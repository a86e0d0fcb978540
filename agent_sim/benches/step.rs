//! One step of the simulation at N = 50, 10^3, 10^4, 10^5 robots (and as
//! many items), density-preserving (radii grow with sqrt(N/50)); one step
//! of the baseline and of the chains (per robot: a chain should cost no
//! more than the baseline); every preset once on one thread; and the
//! paper's whole set (every preset, 20 repeats, 2000 steps) on all cores, as
//! `forager bench --paper` runs it.

use agent_sim::{CheckedScenario, Scenario, Stepper, SwarmState};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn scenario(n: u64) -> CheckedScenario {
    Scenario::default().density_preserving(n).check().unwrap()
}

/// Benchmarks one step of `p`, as `id` in `g`, after `warm` steps into
/// the working regime (every task staffed, items in the caches), with
/// robots as the throughput's elements.
fn bench_step(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    p: &CheckedScenario,
    warm: u64,
) {
    let n = p.scenario().swarm.robots;
    let mut rng = agent_sim::repeat_rng(1, 0);
    let mut state = SwarmState::new(p, &mut rng);
    let mut stepper = Stepper::new(p);
    for _ in 0..warm {
        stepper.step(p, &mut state, &mut rng, &mut ());
    }
    g.throughput(Throughput::Elements(n));
    g.bench_with_input(id, &n, |b, _| b.iter(|| stepper.step(p, &mut state, &mut rng, &mut ())));
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    g.sample_size(10);
    for n in [50u64, 1_000, 10_000, 100_000] {
        bench_step(&mut g, BenchmarkId::from_parameter(n), &scenario(n), 300);
    }
    g.finish();
}

fn chains(c: &mut Criterion) {
    let mut g = c.benchmark_group("chain_step");
    g.sample_size(10);
    for name in ["baseline", "chain-3", "chain-4"] {
        let p = agent_sim::presets::get(name).unwrap().scenario.check().unwrap();
        bench_step(&mut g, BenchmarkId::from_parameter(name), &p, 1000);
    }
    g.finish();
}

fn paper_set(c: &mut Criterion) {
    // The reproduce preset set, one repeat each (x20 for the paper's set),
    // on one thread.
    let all: Vec<CheckedScenario> =
        agent_sim::presets::all().into_iter().map(|p| p.scenario.check().unwrap()).collect();
    let mut g = c.benchmark_group("presets");
    g.sample_size(10);
    g.bench_function("every_preset_one_repeat", |b| {
        b.iter(|| {
            for p in &all {
                let mut rec = agent_sim::Recorder::default();
                agent_sim::run_repeat(p, 0, &mut rec);
            }
        })
    });
    // The paper's whole set as `forager bench --paper` runs it: every
    // (preset, repeat) pair one rayon task, on the global pool (all cores).
    let jobs: Vec<(usize, u32)> = all
        .iter()
        .enumerate()
        .flat_map(|(k, p)| (0..p.scenario().run.repeats).map(move |r| (k, r)))
        .collect();
    g.bench_function("paper_set_all_repeats", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            jobs.par_iter().with_max_len(1).for_each(|&(k, r)| {
                let mut rec = agent_sim::Recorder::default();
                agent_sim::run_repeat(&all[k], r, &mut rec);
            })
        })
    });
    g.finish();
}

criterion_group!(benches, step, chains, paper_set);
criterion_main!(benches);
