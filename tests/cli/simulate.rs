//! `forager simulate` and `forager presets`.

use crate::common::*;

#[test]
fn presets_lists_every_preset_and_shows_toml() {
    let o = run(&["presets"]);
    assert!(o.status.success());
    let out = stdout(&o);
    for name in PRESETS {
        assert!(out.lines().any(|l| l.starts_with(name)), "{name} missing from {out}");
    }
    let o = run(&["presets", "--show", "kidnap-1000"]);
    assert!(o.status.success());
    let toml = stdout(&o);
    assert!(toml.contains("[[events]]") && toml.contains("action = \"kidnap\""), "{toml}");
    assert_bad_input(&run(&["presets", "--show", "nope"]), "nope");
}

fn read(dir: &TempDir, sub: &str, file: &str) -> String {
    std::fs::read_to_string(dir.path().join(sub).join(file)).unwrap()
}

/// summary.json without its `performance` block (wall time differs).
fn summary_without_performance(text: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v.as_object_mut().unwrap().remove("performance");
    v
}

#[test]
fn same_seed_gives_the_same_bytes_for_any_jobs() {
    let dir = TempDir::new("sim-jobs");
    for (sub, jobs) in [("a", "1"), ("b", "2")] {
        let o = run(&[
            "simulate",
            "--preset",
            "kidnap-1000",
            "--repeats",
            "3",
            "--steps",
            "1100",
            "--jobs",
            jobs,
            "--check-invariants",
            "--out",
            &dir.join(sub),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for f in ["scenario.toml", "timeseries.csv", "runs.csv", "transitions.csv"] {
        assert_eq!(read(&dir, "a", f), read(&dir, "b", f), "{f} differs between --jobs 1 and 2");
    }
    assert_eq!(
        summary_without_performance(&read(&dir, "a", "summary.json")),
        summary_without_performance(&read(&dir, "b", "summary.json"))
    );
    // Re-running the resolved scenario gives the same bytes again.
    let o = run(&["simulate", "--scenario", &dir.join("a/scenario.toml"), "--out", &dir.join("c")]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["scenario.toml", "timeseries.csv", "runs.csv", "transitions.csv"] {
        assert_eq!(read(&dir, "a", f), read(&dir, "c", f), "{f} differs after re-running scenario.toml");
    }
}

#[test]
fn baseline_with_the_papers_twenty_repeats_writes_the_contract() {
    let dir = TempDir::new("sim-base");
    let out = dir.join("base");
    let o = run(&["simulate", "--preset", "baseline", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ts = read(&dir, "base", "timeseries.csv");
    let mut lines = ts.lines();
    assert_eq!(
        lines.next().unwrap(),
        "step,n_harvesting_mean,n_harvesting_sd,n_storing_mean,n_storing_sd,cache_objects_mean,cache_objects_sd,task_changes_mean,nest_deliveries_mean"
    );
    assert_eq!(lines.count(), 2001);
    let runs = read(&dir, "base", "runs.csv");
    assert!(
        runs.starts_with(
            "repeat,step,n_harvesting,n_storing,cache_objects,task_changes,nest_deliveries,wandering_steps,avoidance_turns\n"
        )
    );
    assert_eq!(runs.lines().count(), 1 + 20 * 2001);
    // Every row: robots conserved (no events in the baseline).
    for line in runs.lines().skip(1) {
        let f: Vec<u64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f[2] + f[3], 50, "{line}");
        assert!(f[4] <= 50, "{line}");
    }
    let tr = read(&dir, "base", "transitions.csv");
    assert!(tr.starts_with("repeat,step,robot,from,to\n"));
    let s: serde_json::Value = serde_json::from_str(&read(&dir, "base", "summary.json")).unwrap();
    assert_eq!(s["scenario"], "baseline");
    assert_eq!(s["repeats"], 20);
    assert_eq!(s["steps"], 2000);
    assert_eq!(s["appendix_a"]["n_storing"], 18.75);
    assert_eq!(s["steady_state"]["from_step"], 1000);
    for k in ["n_storing", "n_harvesting", "storing_fraction", "cache_objects"] {
        assert!(s["steady_state"][k]["mean"].is_number() && s["steady_state"][k]["sd"].is_number(), "{k}");
    }
    let ns = s["steady_state"]["n_storing"]["mean"].as_f64().unwrap();
    let nh = s["steady_state"]["n_harvesting"]["mean"].as_f64().unwrap();
    assert!((ns + nh - 50.0).abs() < 1e-9);
    // The number of transitions matches the task-change total.
    let total = s["task_changes_total"]["mean"].as_f64().unwrap() * 20.0;
    assert_eq!((tr.lines().count() - 1) as f64, total.round());
    assert!(s["performance"]["robot_steps_per_second"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_input_is_one_line_exit_2_and_writes_nothing() {
    let dir = TempDir::new("sim-bad");
    let out = dir.join("out");
    let bad_toml = dir.join("bad.toml");
    std::fs::write(&bad_toml, "[swarm]\nrobots = 50\nspeeed = 0.1\n").unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--preset", "baseline", "--set", "arena.cache_outer_radius=7"], "arena.cache_outer_radius"),
        (&["--preset", "baseline", "--set", "swarm.robots=0"], "swarm.robots"),
        (&["--preset", "baseline", "--set", "swarm.noise=nan"], "swarm.noise"),
        (&["--preset", "baseline", "--set", "arena.nest_radius=-1"], "arena.nest_radius"),
        (&["--preset", "baseline", "--set", "swarm.robtos=3"], "swarm.robots"),
        (&["--preset", "nope"], "nope"),
        (&["--scenario", "/no/such/file.toml"], "/no/such/file.toml"),
        (&["--scenario", &bad_toml], "swarm.speeed"),
        (&["--preset", "baseline", "--steps", "0"], "run.steps"),
        (&["--preset", "baseline", "--set", "swarm.robots=1000000000000"], "swarm.robots"),
    ];
    for (args, needle) in cases {
        let mut a = vec!["simulate"];
        a.extend_from_slice(args);
        a.extend_from_slice(&["--out", &out]);
        let o = run(&a);
        assert_bad_input(&o, needle);
        assert!(!std::path::Path::new(&out).exists(), "output left behind for {args:?}");
    }
    // An --out that is a file.
    let file = dir.join("file");
    std::fs::write(&file, "x").unwrap();
    assert_bad_input(
        &run(&["simulate", "--preset", "baseline", "--steps", "5", "--out", &file]),
        "is a file",
    );
}

/// Pins the output of a fixed seed, so that performance work cannot change
/// results unnoticed. A change of the model or of the random stream on
/// purpose re-pins with `UPDATE_GOLDEN=1` (and says so in the commit).
#[test]
fn fixed_seed_output_is_pinned() {
    let dir = TempDir::new("sim-golden");
    let out = dir.join("g");
    let o = run(&[
        "simulate",
        "--preset",
        "kidnap-1000",
        "--repeats",
        "2",
        "--steps",
        "1100",
        "--seed",
        "7",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let golden = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    for f in ["timeseries.csv", "transitions.csv"] {
        let got = read(&dir, "g", f);
        let path = golden.join(format!("kidnap-1000-seed7-{f}"));
        if std::env::var_os("UPDATE_GOLDEN").is_some() {
            std::fs::write(&path, &got).unwrap();
        }
        let want = std::fs::read_to_string(&path).expect("golden file (UPDATE_GOLDEN=1 writes it)");
        assert!(got == want, "{f} differs from {}", path.display());
    }
}

#[test]
fn record_thresholds_writes_the_same_bytes_for_any_jobs_and_changes_no_other_file() {
    let dir = TempDir::new("thresholds");
    for (sub, jobs, record) in [("a", "1", true), ("b", "2", true), ("c", "1", false)] {
        let mut args =
            vec!["simulate", "--preset", "baseline", "--repeats", "2", "--steps", "120", "--jobs", jobs];
        if record {
            args.extend(["--record-thresholds", "50"]);
        }
        let out = dir.join(sub);
        args.extend(["--out", &out]);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let t = read(&dir, "a", "thresholds.csv");
    assert_eq!(t, read(&dir, "b", "thresholds.csv"));
    assert!(t.starts_with("repeat,step,robot,task,theta\n0,0,0,harvesting,1\n"), "{}", &t[..80]);
    // Steps 0, 50, 100 and the last, 120; 50 robots; 2 repeats.
    assert_eq!(t.lines().count(), 1 + 2 * 4 * 50);
    assert!(!std::path::Path::new(&dir.join("c/thresholds.csv")).exists());
    for f in ["scenario.toml", "timeseries.csv", "runs.csv", "transitions.csv"] {
        assert_eq!(read(&dir, "a", f), read(&dir, "c", f), "{f} differs with --record-thresholds");
    }
    // A K that would record too much is refused before anything is written.
    let o = run(&[
        "simulate",
        "--preset",
        "baseline",
        "--record-thresholds",
        "1",
        "--steps",
        "100000",
        "--out",
        &dir.join("d"),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--record-thresholds 1"), "{}", stderr(&o));
    assert!(!std::path::Path::new(&dir.join("d")).exists());
}
