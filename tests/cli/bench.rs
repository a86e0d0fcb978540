//! `forager bench`: the JSON contract of issue 6 (speed is measured, never
//! asserted).

use crate::common::{num, run, stderr, stdout};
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
    // The pool's threads are kept busy before the timed steps.
    assert_eq!(v["warm_up_seconds"].as_f64(), Some(forager::bench::WARM_UP.as_secs_f64()), "{v}");
    assert!(v.get("presets").is_none());
    // The phases of a step, each a share of the whole.
    let phases = v["ns_per_robot_step_by_phase"].as_object().expect("a phase split");
    let mut keys: Vec<&str> = phases.keys().map(String::as_str).collect();
    keys.sort_unstable();
    let all = [
        "apply",
        "avoid",
        "grid_rebuild",
        "grids",
        "observe",
        "pair_lists",
        "pairs",
        "plan",
        "recording",
        "spatial_order",
        "step",
    ];
    assert_eq!(keys, all, "{v}");
    let ns = |k: &str| phases[k].as_f64().unwrap();
    assert!(keys.iter().all(|&k| ns(k) >= 0.0) && ns("step") > 0.0, "{v}");
    // The plan phase is its three parts (plan is what the sampled avoid and
    // observe leave of it, floored at 0).
    let parts = ns("plan") + ns("avoid") + ns("observe");
    assert!(parts >= ns("step") * (1.0 - 1e-9), "{v}");
    assert!(ns("plan") == 0.0 || (parts - ns("step")).abs() <= 1e-6 * ns("step"), "{v}");
    let sum: f64 = ["apply", "grids", "recording", "step"].iter().map(|&k| ns(k)).sum();
    assert!(sum <= v["ns_per_robot_step"].as_f64().unwrap(), "{v}");
    // The grids phase's parts: the rebuild and the pairs from a sample of
    // the steps (5 of these 20), the spatial order only from 4096 robots.
    assert!(ns("grid_rebuild") > 0.0 && ns("spatial_order") == 0.0, "{v}");
}

#[test]
fn the_paper_set_reports_every_preset() {
    let v = bench(&["--paper", "--jobs", "2"]);
    let presets = v["presets"].as_array().unwrap();
    assert!(v.get("ns_per_robot_step_by_phase").is_none(), "{v}");
    // The set is timed as a run of it takes, from cold threads.
    assert_eq!(v["warm_up_seconds"].as_f64(), Some(0.0), "{v}");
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

#[test]
fn rounds_report_the_median_round_and_every_round() {
    let v = bench(&["--robots", "60", "--steps", "10", "--rounds", "3"]);
    let rounds: Vec<f64> =
        v["rounds_ns_per_robot_step"].as_array().expect("every round").iter().map(num).collect();
    assert_eq!(rounds.len(), 3, "{v}");
    let mut sorted = rounds.clone();
    sorted.sort_by(f64::total_cmp);
    // The report is the median round's, so its own figure is that one.
    assert_eq!(num(&v["ns_per_robot_step"]), sorted[1], "{v}");
    // One round (the default) adds no key.
    assert!(bench(&["--robots", "60", "--steps", "10"]).get("rounds_ns_per_robot_step").is_none());
}

#[test]
fn the_ceiling_runs_copies_alone_and_at_once() {
    let v = bench(&["--ceiling", "--robots", "60", "--steps", "10", "--jobs", "2", "--rounds", "2"]);
    let c = &v["ceiling"];
    assert_eq!(c["copies"], 2, "{v}");
    let rounds = c["rounds"].as_array().unwrap();
    assert_eq!(rounds.len(), 2, "{v}");
    for r in rounds {
        let alone = num(&r["alone_ns_per_robot_step"]);
        let together: Vec<f64> =
            r["together_ns_per_robot_step"].as_array().unwrap().iter().map(num).collect();
        assert_eq!(together.len(), 2, "{v}");
        let mean = together.iter().sum::<f64>() / 2.0;
        assert!(alone > 0.0 && (num(&r["speedup"]) - 2.0 * alone / mean).abs() < 1e-9, "{v}");
        // The stepper's own threads, against the same copy alone.
        let stepper = num(&r["stepper_ns_per_robot_step"]);
        assert!(stepper > 0.0 && (num(&r["stepper_speedup"]) - alone / stepper).abs() < 1e-9, "{v}");
    }
    // The median of two is the lower one.
    let speedups: Vec<f64> = rounds.iter().map(|r| num(&r["speedup"])).collect();
    assert_eq!(num(&c["speedup"]), speedups[0].min(speedups[1]), "{v}");
    let stepper: Vec<f64> = rounds.iter().map(|r| num(&r["stepper_speedup"])).collect();
    assert_eq!(num(&c["stepper_speedup"]), stepper[0].min(stepper[1]), "{v}");
    // The headline rate is all the copies' robot-steps over the wall time.
    let rate = num(&v["robot_steps_per_second"]);
    assert!((rate * num(&v["wall_seconds"]) - 2.0 * 600.0).abs() < 1e-6 * 1200.0, "{v}");
    assert!(v.get("ns_per_robot_step_by_phase").is_none());
    // A preset as it is.
    let p = bench(&["--ceiling", "--preset", "chain-3", "--steps", "5", "--jobs", "1"]);
    assert_eq!((p["robots"].as_u64(), p["ceiling"]["copies"].as_u64()), (Some(100), Some(1)), "{p}");
}

#[test]
fn the_ceiling_and_rounds_refuse_what_they_cannot_do() {
    let o = run(&["bench", "--ceiling", "--paper"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = run(&["bench", "--rounds", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
