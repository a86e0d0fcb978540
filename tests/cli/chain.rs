//! Chains of M >= 3 tasks (issue 12) through `forager simulate`: the output
//! contract (columns and keys by task and cache), the same bytes for any
//! --jobs and from the written scenario.toml, and `forager snapshot` drawing
//! every ring. Bad chain input is in the bad-input table.

use crate::common::*;

fn read(dir: &TempDir, sub: &str, file: &str) -> String {
    std::fs::read_to_string(dir.path().join(sub).join(file)).unwrap()
}

fn simulate(dir: &TempDir, sub: &str, extra: &[&str]) {
    let out = dir.join(sub);
    let mut args = vec!["simulate", "--preset", "chain-3", "--repeats", "3", "--steps", "300", "--out", &out];
    args.extend(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_chain_run_writes_the_contract_by_task_and_cache() {
    let dir = TempDir::new("chain-contract");
    simulate(&dir, "c", &["--check-invariants"]);
    let ts = read(&dir, "c", "timeseries.csv");
    assert_eq!(
        ts.lines().next().unwrap(),
        "step,n_harvesting_mean,n_harvesting_sd,n_relay_1_mean,n_relay_1_sd,n_storing_mean,n_storing_sd,\
         cache_1_objects_mean,cache_1_objects_sd,cache_2_objects_mean,cache_2_objects_sd,task_changes_mean,nest_deliveries_mean"
    );
    assert_eq!(ts.lines().count(), 302);
    let runs = read(&dir, "c", "runs.csv");
    assert_eq!(
        runs.lines().next().unwrap(),
        "repeat,step,n_harvesting,n_relay_1,n_storing,cache_1_objects,cache_2_objects,task_changes,nest_deliveries,\
         wandering_steps,avoidance_turns"
    );
    assert!(runs.lines().nth(1).unwrap().starts_with("0,0,100,0,0,0,0,0,0"), "{runs:.200}");
    // Task indices 0..M-1, outer to inner; every change between neighbours.
    let tr = read(&dir, "c", "transitions.csv");
    let pairs: Vec<(u32, u32)> = tr
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<u32> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[3], v[4])
        })
        .collect();
    assert!(!pairs.is_empty());
    assert!(pairs.iter().all(|&(f, t)| f < 3 && t < 3 && f.abs_diff(t) == 1), "{pairs:?}");
    for pair in [(0, 1), (1, 2), (2, 1), (1, 0)] {
        assert!(pairs.contains(&pair), "no change {pair:?}");
    }
    let summary: serde_json::Value = serde_json::from_str(&read(&dir, "c", "summary.json")).unwrap();
    assert_eq!(summary["tasks"], serde_json::json!(["harvesting", "relay_1", "storing"]));
    let ss = &summary["steady_state"];
    for key in ["n_relay_1", "relay_1_fraction", "cache_1_objects", "cache_2_objects", "storing_fraction"] {
        assert!(ss[key]["mean"].is_number(), "steady_state.{key}: {ss}");
    }
    assert!(ss.get("cache_objects").is_none());
    let a = &summary["appendix_a"];
    let counts: Vec<f64> =
        ["n_harvesting", "n_relay_1", "n_storing"].iter().map(|k| a[k].as_f64().unwrap()).collect();
    assert!((counts.iter().sum::<f64>() - 100.0).abs() < 1e-9, "{a}");
    assert_eq!(a["n_storing"], 20.0);
    let toml = read(&dir, "c", "scenario.toml");
    assert!(toml.contains("ring_radii = [1.0, 3.0, 5.0, 7.0]") && !toml.contains("nest_radius"), "{toml}");
}

#[test]
fn a_chain_gives_the_same_bytes_for_any_jobs_and_from_its_scenario_file() {
    let dir = TempDir::new("chain-jobs");
    simulate(&dir, "a", &["--jobs", "1"]);
    simulate(&dir, "b", &["--jobs", "2"]);
    let o = run(&["simulate", "--scenario", &dir.join("a/scenario.toml"), "--out", &dir.join("c")]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["scenario.toml", "timeseries.csv", "runs.csv", "transitions.csv"] {
        assert_eq!(read(&dir, "a", f), read(&dir, "b", f), "{f}: --jobs 1 and 2 differ");
        assert_eq!(read(&dir, "a", f), read(&dir, "c", f), "{f}: the re-run scenario.toml differs");
    }
    let without_performance = |sub: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&read(&dir, sub, "summary.json")).unwrap();
        v.as_object_mut().unwrap().remove("performance");
        v
    };
    assert_eq!(without_performance("a"), without_performance("b"));
}

#[test]
fn the_chain_presets_are_listed_with_their_arena() {
    let o = run(&["presets"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = stdout(&o).lines().map(|l| l.split(' ').next().unwrap().to_string()).collect();
    assert_eq!(names.len(), PRESETS.len() + 2 + STRATEGIES.len());
    assert_eq!(
        names[PRESETS.len()..PRESETS.len() + 2],
        ["chain-3", "chain-4"],
        "the chains after the paper's experiments"
    );
    assert_eq!(names[PRESETS.len() + 2..], STRATEGIES, "the strategies after the chains");
    let o = run(&["presets", "--show", "chain-4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let toml = stdout(&o);
    assert!(
        toml.contains("ring_radii = [1.0, 3.0, 5.0, 7.0, 9.0]") && toml.contains("robots = 160"),
        "{toml}"
    );
}

#[test]
fn a_chain_snapshot_draws_every_ring_and_task() {
    let dir = TempDir::new("chain-snapshot");
    let out = dir.join("c4.svg");
    let o = run(&["snapshot", "--preset", "chain-4", "--steps", "200", "--repeats", "1", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    // The wall, three cache rings and the nest: five discs centred on the light.
    let discs =
        svg.lines().filter(|l| l.starts_with("<circle") && l.contains("stroke-width=\"1.5\"")).count();
    assert_eq!(discs, 5, "{svg:.2000}");
    for text in ["relay_1", "relay_2", "robots harvesting"] {
        assert!(svg.contains(text), "no `{text}` in the picture");
    }
}
