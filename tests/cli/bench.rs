//! `forager bench`: the JSON contract of issue 6 (speed is measured, never
//! asserted).

use crate::common::{run, stderr, stdout};
use serde_json::Value;

fn bench(args: &[&str]) -> Value {
    let mut line = vec!["bench"];
    line.extend(args);
    let o = run(&line);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("bench prints JSON on stdout")
}

#[test]
fn one_run_reports_the_contract_keys() {
    let v = bench(&["--robots", "200", "--steps", "20", "--density-preserving", "--jobs", "2"]);
    assert_eq!(v["robots"], 200);
    assert_eq!(v["steps"], 20);
    assert_eq!(v["jobs"], 2);
    assert_eq!(v["density_preserving"], true);
    // 200 robots = 4 x 50: the radii double.
    assert_eq!(v["arena_radius"], 10.0);
    let wall = v["wall_seconds"].as_f64().unwrap();
    let rate = v["robot_steps_per_second"].as_f64().unwrap();
    assert!(wall > 0.0 && (rate * wall - 4000.0).abs() < 1e-6 * 4000.0, "{v}");
    assert!((v["ns_per_robot_step"].as_f64().unwrap() - wall * 1e9 / 4000.0).abs() < 1e-6 * wall * 1e9);
    assert!(v["peak_rss_bytes"].is_null() || v["peak_rss_bytes"].as_u64().unwrap() > 0);
    assert!(v.get("presets").is_none());
    // The phases of a step, each a share of the whole.
    let phases = v["ns_per_robot_step_by_phase"].as_object().expect("a phase split");
    let mut keys: Vec<&str> = phases.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["apply", "avoid", "grids", "observe", "plan", "recording", "step"], "{v}");
    let ns = |k: &str| phases[k].as_f64().unwrap();
    assert!(keys.iter().all(|&k| ns(k) >= 0.0) && ns("step") > 0.0, "{v}");
    // The plan phase is its three parts (plan is what the sampled avoid and
    // observe leave of it, floored at 0).
    let parts = ns("plan") + ns("avoid") + ns("observe");
    assert!(parts >= ns("step") * (1.0 - 1e-9), "{v}");
    assert!(ns("plan") == 0.0 || (parts - ns("step")).abs() <= 1e-6 * ns("step"), "{v}");
    let sum: f64 = ["apply", "grids", "recording", "step"].iter().map(|&k| ns(k)).sum();
    assert!(sum <= v["ns_per_robot_step"].as_f64().unwrap(), "{v}");
}

#[test]
fn the_paper_set_reports_every_preset() {
    let v = bench(&["--paper", "--jobs", "2"]);
    let presets = v["presets"].as_array().unwrap();
    assert!(v.get("ns_per_robot_step_by_phase").is_none(), "{v}");
    let names: Vec<&str> = presets.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names.len(), 10);
    assert!(names.contains(&"baseline") && names.contains(&"kidnap-1000"));
    let robots: u64 = presets.iter().map(|p| p["robots"].as_u64().unwrap()).sum();
    assert_eq!(v["robots"].as_u64().unwrap(), robots);
    for p in presets {
        assert_eq!((p["repeats"].as_u64(), p["steps"].as_u64()), (Some(20), Some(2000)), "{p}");
        assert!(p["thread_seconds"].as_f64().unwrap() > 0.0);
    }
    // 20 repeats x 2000 steps of every preset's robots.
    let rs = robots as f64 * 20.0 * 2000.0;
    let rate = v["robot_steps_per_second"].as_f64().unwrap();
    assert!((rate * v["wall_seconds"].as_f64().unwrap() - rs).abs() < 1e-6 * rs, "{v}");
}

#[test]
fn a_preset_is_timed_as_it_is() {
    let v = bench(&["--preset", "chain-3", "--steps", "20"]);
    assert_eq!((v["robots"].as_u64(), v["steps"].as_u64()), (Some(100), Some(20)));
    assert_eq!(v["arena_radius"], 7.0);
    assert_eq!(v["what"], "one repeat of preset chain-3");
    let wall = v["wall_seconds"].as_f64().unwrap();
    assert!((v["ns_per_robot_step"].as_f64().unwrap() - wall * 1e9 / 2000.0).abs() < 1e-6 * wall * 1e9);
}
