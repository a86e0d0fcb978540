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

#[test]
fn surface_predicts_unseen_arena_sizes_and_speeds() {
    let dir = TempDir::new("heldout");
    let sweep = dir.join("sweep");
    let o = run(&[
        "sweep",
        "--preset",
        "baseline",
        "--vary",
        "arena.harvest_outer_radius=5,7,10,15",
        "--vary",
        "swarm.storing_speed_factor=0.5,1,4",
        "--repeats",
        "6",
        "--out",
        &sweep,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let model = dir.join("model.json");
    let o = run(&["calibrate", "--from", &sweep, "--surface", "--out", &model]);
    assert!(o.status.success(), "{}", stderr(&o));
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
