//! Deterministic synthetic runs shaped like the paper's results, for
//! examples, tests and looking at figures before real runs exist.
//!
//! Not a model: the curves are closed-form shapes (n_s rising from 0 to its
//! equilibrium over about 300 steps with a small overshoot, cumulative
//! deliveries growing linearly) plus hash-based noise, so the output is the
//! same on every machine.

use crate::arena::{ArenaSnapshot, RobotTask, RobotView};
use crate::trace::{AppendixARef, RepeatTrace, ScenarioTrace};

/// Pseudo-random number in [-1, 1) from integers (splitmix64 finaliser).
fn noise(a: u64, b: u64, c: u64) -> f64 {
    let mut z = a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xBF58_476D_1CE4_E5B9) ^ c;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// One synthetic scenario: `robots` robots whose n_s settles near
/// `n_storing_eq` within about 300 of `steps` steps, `repeats` repeats,
/// `seed` varying the noise. The Appendix A line is set at `n_storing_eq`.
pub fn scenario(
    label: &str,
    robots: f64,
    n_storing_eq: f64,
    steps: usize,
    repeats: usize,
    seed: u64,
) -> ScenarioTrace {
    let t: Vec<f64> = (0..=steps).map(|s| s as f64).collect();
    let reps: Vec<RepeatTrace> = (0..repeats as u64)
        .map(|r| {
            let mut rep = RepeatTrace::default();
            let (mut changes, mut delivered) = (0.0, 0.0);
            for &s in &t {
                let rise = 1.0 - (-s / 90.0).exp();
                let overshoot = 0.25 * (s / 120.0) * (-s / 120.0).exp() * std::f64::consts::E;
                let wobble = 0.08 * n_storing_eq * noise(seed, r, (s / 25.0) as u64);
                let ns = (n_storing_eq * (rise + overshoot) + wobble * rise).clamp(0.0, robots).round();
                rep.n_storing.push(ns);
                rep.n_harvesting.push(robots - ns);
                let cache = (n_storing_eq * (1.15 * rise - 0.1 * overshoot)
                    + 0.12 * n_storing_eq * noise(seed + 7, r, (s / 15.0) as u64))
                .max(0.0)
                .round();
                rep.cache_objects.push(cache);
                changes += 0.4 * (-s / 80.0).exp() * robots / 50.0 + 0.02 * (1.0 + noise(seed, r, s as u64));
                rep.task_changes.push(changes.floor());
                delivered += 0.1 * robots / 50.0 * rise * (1.0 + 0.5 * noise(seed + 3, r, s as u64));
                rep.nest_deliveries.push(delivered.floor());
            }
            rep
        })
        .collect();
    let tr = ScenarioTrace::from_repeats(label, t, &reps).expect("synthetic repeats have equal lengths");
    tr.with_appendix_a(AppendixARef {
        n_storing: n_storing_eq,
        robots,
        cache_objects: Some(n_storing_eq),
        t_range: None,
    })
}

/// A point uniformly distributed in the ring `r0 < r < r1` from two noise draws.
fn in_ring(u: f64, v: f64, r0: f64, r1: f64) -> (f64, f64) {
    let r = (r0 * r0 + 0.5 * (u + 1.0) * (r1 * r1 - r0 * r0)).sqrt();
    let a = std::f64::consts::PI * (v + 1.0);
    (r * a.cos(), r * a.sin())
}

/// A synthetic arena of the paper's size (nest 1 m, cache 3 m, harvest
/// 5 m) at `step`: the storing share of `robots` grows with `step` like
/// [`scenario`], storers sit in the cache ring, harvesters in the harvest
/// ring, a third of the robots laden; `objects` food objects, those not
/// yet harvested in the harvest ring and the rest in the cache.
pub fn arena(step: u64, robots: usize, objects: usize, seed: u64) -> ArenaSnapshot {
    let share = 0.375 * (1.0 - (-(step as f64) / 90.0).exp());
    let n_storing = (share * robots as f64).round() as usize;
    let robot_views = (0..robots as u64)
        .map(|i| {
            let storing = (i as usize) < n_storing;
            let (u, v) = (noise(seed, i, step), noise(seed + 1, i, step));
            let (x, y) = if storing { in_ring(u, v, 1.1, 2.9) } else { in_ring(u, v, 3.1, 4.9) };
            RobotView {
                x,
                y,
                task: if storing { RobotTask::Storing } else { RobotTask::Harvesting },
                laden: noise(seed + 2, i, step) > 0.33,
            }
        })
        .collect();
    let in_cache = (share * objects as f64).round() as usize;
    let items = (0..objects as u64)
        .map(|j| {
            let (u, v) = (noise(seed + 3, j, step / 10), noise(seed + 4, j, step / 10));
            if (j as usize) < in_cache {
                in_ring(u, v, 1.1, 2.9)
            } else {
                in_ring(u, v, 3.1, 4.9)
            }
        })
        .collect();
    ArenaSnapshot {
        step,
        nest_radius: 1.0,
        cache_outer_radius: 3.0,
        relay_radii: Vec::new(),
        harvest_outer_radius: 5.0,
        robots: robot_views,
        items,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaped_like_fig3a() {
        let tr = scenario("baseline", 50.0, 18.75, 2000, 5, 1);
        assert_eq!(tr.t.len(), 2001);
        assert_eq!(tr.n_storing.mean[0], 0.0);
        let late = &tr.n_storing.mean[1000..];
        let m = late.iter().sum::<f64>() / late.len() as f64;
        assert!((m - 18.75).abs() < 2.0, "late mean {m}");
        assert!(tr.nest_deliveries.mean[2000] > tr.nest_deliveries.mean[1000]);
        // same inputs, same output
        assert_eq!(tr, scenario("baseline", 50.0, 18.75, 2000, 5, 1));
    }
}
