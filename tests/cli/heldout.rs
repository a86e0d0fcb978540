//! The held-out check of the rate surface (issue 4): sweep the harvest
//! radius over 5, 7, 10, 15 m and the storing speed over x0.5, x1, x4, fit
//! the surface, predict two unseen set-ups, simulate them, compare n_storing.
//!
//! Tolerance, fixed before looking at the numbers: 20% relative. It covers
//! the surface's own leave-one-out error (storing fraction RMS ~0.02, i.e.
//! ~1 robot of 50) plus the sampling error of the fewer repeats used here.

use crate::common::*;

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `forager sweep --preset P --vary V.. --repeats R` in `dir/sweep`, then
/// `calibrate --surface`: the model's path.
fn fit_surface(dir: &TempDir, preset: &str, vary: &[&str], repeats: &str) -> String {
    let sweep = dir.join("sweep");
    let mut args = vec!["sweep", "--preset", preset];
    for v in vary {
        args.extend(["--vary", v]);
    }
    args.extend(["--repeats", repeats, "--out", &sweep]);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let model = dir.join("model.json");
    let o = run(&["calibrate", "--from", &sweep, "--surface", "--out", &model]);
    assert!(o.status.success(), "{}", stderr(&o));
    model
}

#[test]
fn surface_predicts_unseen_arena_sizes_and_speeds() {
    let dir = TempDir::new("heldout");
    let model = fit_surface(
        &dir,
        "baseline",
        &["arena.harvest_outer_radius=5,7,10,15", "swarm.storing_speed_factor=0.5,1,4"],
        "6",
    );
    for (radius, speed) in [("12", "1"), ("5", "2")] {
        let r = format!("arena.harvest_outer_radius={radius}");
        let s = format!("swarm.storing_speed_factor={speed}");
        let o = run(&["predict", "--model", &model, "--set", &r, "--set", &s]);
        assert!(o.status.success(), "{}", stderr(&o));
        let pred: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let predicted = pred["n_storing"].as_f64().unwrap();
        let out = dir.join(&format!("sim-{radius}-{speed}"));
        let o = run(&[
            "simulate",
            "--preset",
            "baseline",
            "--set",
            &r,
            "--set",
            &s,
            "--repeats",
            "10",
            "--out",
            &out,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let simulated = json(&dir.path().join(format!("sim-{radius}-{speed}/summary.json")))["steady_state"]
            ["n_storing"]["mean"]
            .as_f64()
            .unwrap();
        let rel = (predicted - simulated).abs() / simulated;
        assert!(
            rel <= 0.20,
            "r_h {radius}, speed {speed}: predicted {predicted:.2}, simulated {simulated:.2} ({rel:.3})"
        );
    }
}

/// The chain's held-out check (issue 12): sweep chain-3's outer wall over
/// 6, 7, 8, 9 m, fit the per-edge surface, predict the unseen wall 7.5 m,
/// simulate it, compare every task's count.
///
/// Tolerance, fixed before running this configuration: 10 % of each
/// simulated count. It covers the surface's leave-one-out fraction error
/// on this sweep (at most 0.0044 of 100 robots, from 20-repeat runs) plus
/// the sampling error of 6 repeats per point and 10 at the check (a count's
/// sd across repeats is 0.3-0.5 robots), about 1-2 robots of the smallest
/// count (about 23).
#[test]
fn chain_surface_predicts_an_unseen_outer_wall() {
    let dir = TempDir::new("heldout-chain");
    let model = fit_surface(&dir, "chain-3", &["arena.ring_radii.3=6,7,8,9"], "6");
    let wall = "arena.ring_radii.3=7.5";
    let o = run(&["predict", "--model", &model, "--set", wall]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pred: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let out = dir.join("sim");
    let o = run(&["simulate", "--preset", "chain-3", "--set", wall, "--repeats", "10", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = json(&dir.path().join("sim/summary.json"));
    let tasks = summary["tasks"].as_array().unwrap();
    assert_eq!(tasks.len(), 3);
    for task in tasks {
        let task = task.as_str().unwrap();
        let predicted = pred["n"][task].as_f64().unwrap_or_else(|| panic!("n.{task} in {pred}"));
        let simulated = summary["steady_state"][format!("n_{task}")]["mean"].as_f64().unwrap();
        let rel = (predicted - simulated).abs() / simulated;
        assert!(rel <= 0.10, "{task}: predicted {predicted:.2}, simulated {simulated:.2} ({rel:.3})");
    }
}
