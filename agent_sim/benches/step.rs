//! One step of the simulation at N = 50, 10^3, 10^4, 10^5 robots (and as
//! many items), density-preserving (radii grow with sqrt(N/50)); one step
//! of the baseline and of the chains (per robot: a chain should cost no
//! more than the baseline); every preset once on one thread; and the
//! paper's whole set (every preset, 20 repeats, 2000 steps) on all cores, as
//! `forager bench --paper` runs it. And the grid's queries one by one: the
//! nearest item in the paper's arena (a flat item grid) and in a 1000-item
//! one (sorted), and the IR scan.

use agent_sim::grid::Grid;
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

/// `n` points spread evenly over the disc of radius `r` (a fixed
/// sunflower pattern, so the bench needs no random numbers).
fn disc(n: usize, r: f64) -> Vec<(f64, f64)> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let rad = r * ((k as f64 + 0.5) / n as f64).sqrt();
            let phi = golden * k as f64;
            (rad * phi.cos(), rad * phi.sin())
        })
        .collect()
}

fn grid_queries(c: &mut Criterion) {
    let mut g = c.benchmark_group("grid");
    let queries = disc(256, 4.9);
    g.throughput(Throughput::Elements(queries.len() as u64));
    // The paper's harvest ring grid: 5 m arena, 1.5 m cells, 40 items.
    let build = |points: &[(f64, f64)], half: f64, cell: f64, unordered: bool| {
        let mut grid = Grid::new(half, cell);
        if unordered {
            grid = grid.unordered();
        }
        for (k, &(x, y)) in points.iter().enumerate() {
            grid.push(k as u32, x, y);
        }
        let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
        grid.finish((&x, &y));
        grid
    };
    let items = disc(40, 5.0);
    let flat = build(&items, 5.04, 1.5, true);
    g.bench_function("nearest_paper_items", |b| {
        b.iter(|| queries.iter().filter_map(|&(x, y)| flat.nearest(x, y, 3.0)).count())
    });
    // 1000 items over the density-preserving 1000-robot arena (22.4 m).
    let many = build(&disc(1000, 22.36), 22.4, 1.5, true);
    let far: Vec<_> = queries.iter().map(|&(x, y)| (4.5 * x, 4.5 * y)).collect();
    g.bench_function("nearest_1000_items", |b| {
        b.iter(|| far.iter().filter_map(|&(x, y)| many.nearest(x, y, 3.0)).count())
    });
    // The IR scans' neighbours in the paper's robot grid: 50 robots, 1 m
    // cells, every pair within IR reach once (as a step finds them).
    let robots = build(&disc(50, 5.0), 5.04, 1.0, false);
    g.bench_function("ir_pairs_paper_robots", |b| {
        let mut pairs = Vec::new();
        b.iter(|| robots.close_pairs(0.32, 0..robots.dim(), &mut pairs, 0))
    });
    g.finish();
}

criterion_group!(benches, step, chains, paper_set, grid_queries);
criterion_main!(benches);
