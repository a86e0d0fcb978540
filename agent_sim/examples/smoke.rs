//! Runs a preset and prints its steady state (a quick look, not a test).
use agent_sim::{presets, run_all};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "baseline".into());
    let repeats: u32 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(4);
    let mut s = presets::get(&name).expect("preset").scenario;
    s.run.repeats = repeats;
    let p = s.check().unwrap();
    let t = std::time::Instant::now();
    let recs = run_all(&p, true).unwrap();
    let dt = t.elapsed().as_secs_f64();
    let half = p.scenario().run.steps as usize / 2;
    let mut ns = 0.0;
    let mut co = 0.0;
    let mut tc = 0.0;
    let mut nd = 0.0;
    for r in &recs {
        let tail = &r.record.series[half..];
        ns += tail.iter().map(|s| s.n_storing() as f64).sum::<f64>() / tail.len() as f64;
        co += tail.iter().map(|s| s.cache_objects() as f64).sum::<f64>() / tail.len() as f64;
        let last = r.record.series.last().unwrap();
        tc += last.task_changes as f64;
        nd += last.nest_deliveries as f64;
    }
    let k = recs.len() as f64;
    println!(
        "{name}: n_storing {:.2} cache {:.2} changes {:.1} deliveries {:.1} appA {:.2} ({dt:.2}s)",
        ns / k,
        co / k,
        tc / k,
        nd / k,
        p.appendix_a_n_storing()
    );
}
