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

fn json(dir: &TempDir, sub: &str, file: &str) -> serde_json::Value {
    serde_json::from_str(&read(dir, sub, file)).unwrap()
}

#[test]
fn calibrate_on_a_chain_fits_a_tridiagonal_k_and_macro_runs_on_it() {
    let dir = TempDir::new("chain-calibrate");
    simulate(&dir, "c", &[]);
    let (sim, cal) = (dir.join("c"), dir.join("cal"));
    let o = run(&["calibrate", "--from", &sim, "--bootstrap", "50", "--out", &cal]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = json(&dir, "cal", "rates.json");
    assert_eq!(r["tasks"], serde_json::json!(["harvesting", "relay_1", "storing"]));
    let k: Vec<Vec<f64>> = serde_json::from_value(r["K"].clone()).unwrap();
    // Zeros off the chain, exactly; every column sums to zero.
    assert_eq!((k[2][0], k[0][2]), (0.0, 0.0), "{k:?}");
    for i in 0..3 {
        assert!(k.iter().map(|row| row[i]).sum::<f64>().abs() < 1e-12, "{k:?}");
    }
    let names: Vec<&str> =
        r["rates"].as_array().unwrap().iter().map(|e| e["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["k_hr", "k_rh", "k_rs", "k_sr"]);
    for e in r["rates"].as_array().unwrap() {
        let (v, ci) = (e["value"].as_f64().unwrap(), e["ci95"].as_array().unwrap());
        assert!(v > 0.0, "{e}");
        assert!(ci[0].as_f64().unwrap() <= v && v <= ci[1].as_f64().unwrap(), "{e}");
        assert_eq!(k[e["to"].as_u64().unwrap() as usize][e["from"].as_u64().unwrap() as usize], v);
    }
    // The chained Appendix A (x_i = r_i / sum r_j with r = 7, 5, 3).
    let a: Vec<f64> = serde_json::from_value(r["equilibrium"]["appendix_a"].clone()).unwrap();
    for (x, want) in a.iter().zip([7.0 / 15.0, 5.0 / 15.0, 3.0 / 15.0]) {
        assert!((x - want).abs() < 1e-12, "{a:?}");
    }
    assert!(r["feedback"].is_null());
    let ts = read(&dir, "cal", "rates_timeseries.csv");
    let header = ts.lines().next().unwrap();
    assert!(
        header.contains(",k_hr,") && header.contains(",k_sr_fitted") && !header.contains("k_hs"),
        "{header}"
    );

    // macro on every chain input.
    let rates = format!("{cal}/rates.json");
    let series = format!("{cal}/rates_timeseries.csv");
    for (sub, args) in [
        ("m-rates", vec!["--rates", &rates, "--x0", "1,0,0", "--t-end", "300"]),
        ("m-series", vec!["--rates-timeseries", &series]),
        ("m-from", vec!["--from", &sim]),
    ] {
        let out = dir.join(sub);
        let mut line = vec!["macro", "--out", &out];
        line.extend(args);
        let o = run(&line);
        assert!(o.status.success(), "{line:?}: {}", stderr(&o));
        let s = json(&dir, sub, "summary.json");
        assert_eq!(s["tasks"], 3, "{sub}: {s}");
        let head = read(&dir, sub, "trajectory.csv");
        assert!(head.starts_with("t,x_0,x_1,x_2,V,dVdt"), "{sub}: {head:.80}");
    }
    let from = json(&dir, "m-from", "summary.json");
    assert_eq!(from["task_names"], serde_json::json!(["harvesting", "relay_1", "storing"]));
    assert_eq!(from["target"].as_array().unwrap().len(), 3);
    // The feedback model is the two-task one: a clear refusal, nothing written.
    let out = dir.join("m-feedback");
    let o = run(&["macro", "--feedback", &rates, "--out", &out]);
    assert_bad_input(&o, "a chain of 3 tasks has none");
    assert!(!std::path::Path::new(&out).exists());
}

#[test]
fn calibrate_refuses_a_chain_run_with_a_change_off_the_chain() {
    let dir = TempDir::new("chain-off");
    let sim = dir.path().join("sim");
    std::fs::create_dir_all(&sim).unwrap();
    std::fs::write(
        sim.join("scenario.toml"),
        "name = \"fixture\"\n[arena]\nring_radii = [1.0, 3.0, 5.0, 7.0]\n[swarm]\nrobots = 4\nobjects = 4\n\
         [run]\nsteps = 2\nrepeats = 1\nseed = 1\n",
    )
    .unwrap();
    std::fs::write(
        sim.join("runs.csv"),
        "repeat,step,n_harvesting,n_relay_1,n_storing,cache_1_objects,cache_2_objects,task_changes,nest_deliveries\n\
         0,0,4,0,0,0,0,0,0\n0,1,3,0,1,0,0,1,0\n0,2,3,0,1,0,0,1,0\n",
    )
    .unwrap();
    std::fs::write(sim.join("transitions.csv"), "repeat,step,robot,from,to\n0,1,2,0,2\n").unwrap();
    let out = dir.join("cal");
    let o = run(&["calibrate", "--from", sim.to_str().unwrap(), "--out", &out]);
    assert_bad_input(&o, "a change from task 0 to task 2");
    assert!(!std::path::Path::new(&out).exists());
}

#[test]
fn report_on_a_chain_draws_its_figures_and_judges_its_claims() {
    let dir = TempDir::new("chain-report");
    simulate(&dir, "c", &[]);
    let out = dir.join("rep");
    let o = run(&["report", "--from", &dir.join("c"), "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["run-chain-3-counts.svg", "run-chain-3-lyapunov.svg", "run-chain-3-arena.svg", "index.html"] {
        let text = read(&dir, "rep", f);
        assert!(text.contains("chain-3"), "{f}");
    }
    let counts = read(&dir, "rep", "run-chain-3-counts.svg");
    for label in ["relay_1", "cache_2", "Appendix A chained"] {
        assert!(counts.contains(label), "no {label} in the counts figure");
    }
    let claims = json(&dir, "rep", "claims.json");
    let rows: Vec<&serde_json::Value> = claims["claims"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["id"].as_str().unwrap().starts_with("chain-3-"))
        .collect();
    assert_eq!(rows.len(), 6, "{rows:?}");
    for c in &rows {
        assert!(c["measured"].is_number(), "{c}");
        assert!(c["verdict"] == "holds" || c["verdict"] == "does_not_hold", "{c}");
        assert_eq!(c["scenarios"], serde_json::json!(["chain-3"]));
    }
}

/// `forager sweep` over a chain's geometry and per-task speeds, one list
/// entry at a time: sweep.csv has every task, cache and chain edge, each row
/// the point's own summary; `--set` of an entry is `--set` of the whole list.
#[test]
fn a_chain_sweep_over_the_wall_and_a_relay_speed_names_every_task_cache_and_edge() {
    let dir = TempDir::new("chain-sweep");
    let out = dir.join("sweep");
    let o = run(&[
        "sweep",
        "--preset",
        "chain-3",
        "--vary",
        "arena.ring_radii.3=7,9",
        "--vary",
        "swarm.task_speed_factors.1=1,2",
        "--repeats",
        "2",
        "--steps",
        "200",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = read(&dir, "sweep", "sweep.csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "point,dir,arena.ring_radii.3,swarm.task_speed_factors.1,n_harvesting_mean,n_harvesting_sd,\
         n_relay_1_mean,n_relay_1_sd,n_storing_mean,n_storing_sd,cache_1_objects_mean,cache_2_objects_mean,\
         harvesting_fraction_mean,relay_1_fraction_mean,storing_fraction_mean,k_hr,k_rh,k_rs,k_sr"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    for (row, (wall, speed)) in rows.iter().zip([("7", "1"), ("7", "2"), ("9", "1"), ("9", "2")]) {
        assert_eq!((row[2], row[3]), (wall, speed));
        let sub = format!("sweep/points/{}", row[1]);
        let scenario = read(&dir, &sub, "scenario.toml");
        assert!(scenario.contains(&format!("ring_radii = [1.0, 3.0, 5.0, {wall}.0]")), "{scenario}");
        assert!(scenario.contains(&format!("task_speed_factors = [1.0, {speed}.0, 1.0]")), "{scenario}");
        let summary: serde_json::Value = serde_json::from_str(&read(&dir, &sub, "summary.json")).unwrap();
        let ss = &summary["steady_state"];
        for (col, key) in [(4, "n_harvesting"), (6, "n_relay_1"), (8, "n_storing"), (10, "cache_1_objects")] {
            assert_eq!(row[col].parse::<f64>().unwrap(), ss[key]["mean"].as_f64().unwrap(), "{key}");
        }
        let fractions: f64 = row[12..15].iter().map(|f| f.parse::<f64>().unwrap()).sum();
        assert!((fractions - 1.0).abs() < 1e-9, "{row:?}");
        assert!(row[15..].iter().all(|k| k.parse::<f64>().unwrap() > 0.0), "{row:?}");
    }
    // --set of one entry is --set of the list it makes.
    simulate(&dir, "entry", &["--set", "arena.ring_radii.3=9", "--set", "swarm.task_speed_factors.1=2"]);
    simulate(
        &dir,
        "list",
        &["--set", "arena.ring_radii=[1, 3, 5, 9]", "--set", "swarm.task_speed_factors=[1, 2, 1]"],
    );
    for f in ["scenario.toml", "runs.csv", "transitions.csv"] {
        assert_eq!(read(&dir, "entry", f), read(&dir, "list", f), "{f}");
    }
}

/// `calibrate --surface` on a chain sweep fits one surface per chain edge
/// (trends per pair of neighbours) and `predict` gives K tridiagonal, its
/// equilibrium, each task's count and the chained Appendix A; bad input is
/// exit 2 with nothing written.
#[test]
fn a_chain_sweep_gives_a_surface_per_edge_and_predicts_every_task() {
    let dir = TempDir::new("chain-surface");
    let sweep = dir.join("sweep");
    let o = run(&[
        "sweep",
        "--preset",
        "chain-3",
        "--vary",
        "arena.ring_radii.3=6,7,9",
        "--vary",
        "swarm.task_speed_factors.1=1,2",
        "--repeats",
        "2",
        "--steps",
        "300",
        "--out",
        &sweep,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let model = dir.join("model.json");
    let o = run(&["calibrate", "--surface", "--from", &sweep, "--out", &model]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("fraction rms harvesting"), "{}", stderr(&o));
    let text = std::fs::read_to_string(&model).unwrap();
    let read = forager::records::surface::SurfaceModel::read(std::path::Path::new(&model)).unwrap();
    assert_eq!(read.to_json().unwrap(), text, "model.json round trip");
    let m: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(m["solver"]["status"], "Solved");
    assert_eq!(m["fit"]["points"], 6);
    assert_eq!(m["tasks"], serde_json::json!(["harvesting", "relay_1", "storing"]));
    assert_eq!(m["rates_from"], "point sub-folders (steady-state count estimates)");
    let edges: Vec<(u64, u64)> = m["rates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["from"].as_u64().unwrap(), r["to"].as_u64().unwrap()))
        .collect();
    assert_eq!(edges, [(0, 1), (1, 0), (1, 2), (2, 1)]);
    for e in ["rms_fraction_error", "loo_rms_fraction_error"] {
        assert_eq!(m["fit"][e].as_array().unwrap().len(), 3, "{e}");
    }
    // The wall (harvesting's work radius) and the relay's speed may only
    // lower the relay's share against harvesting: beta_hr - beta_rh <= 0.
    for p in 0..2 {
        let trends = &m["parameters"][p]["neighbour_trends"];
        assert_eq!(trends, &serde_json::json!([{"outer": 0, "inner": 1, "trend": "decreasing"}]), "{p}");
        let d = num(&m["rates"][0]["coefficients"][p]) - num(&m["rates"][1]["coefficients"][p]);
        assert!(d <= 1e-7, "trend of parameter {p} violated: {d}");
    }

    let o = run(&["predict", "--model", &model, "--set", "arena.ring_radii.3=8"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let k: Vec<Vec<f64>> =
        p["K"].as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(num).collect()).collect();
    assert_eq!((k.len(), k[0].len()), (3, 3));
    assert_eq!((k[0][2], k[2][0]), (0.0, 0.0), "K is tridiagonal: {k:?}");
    for i in 0..3 {
        assert!((0..3).map(|j| k[j][i]).sum::<f64>().abs() < 1e-12, "column {i} sums to 0: {k:?}");
    }
    assert!([k[1][0], k[0][1], k[2][1], k[1][2]].iter().all(|&v| v > 0.0), "{k:?}");
    let x: Vec<f64> = p["equilibrium"].as_array().unwrap().iter().map(num).collect();
    assert!((x.iter().sum::<f64>() - 1.0).abs() < 1e-9 && x.iter().all(|&v| v > 0.0), "{x:?}");
    let n: Vec<f64> = ["harvesting", "relay_1", "storing"].iter().map(|t| num(&p["n"][t])).collect();
    assert!((n.iter().sum::<f64>() - 100.0).abs() < 1e-9, "n per task sums to the robots: {n:?}");
    assert!(n.iter().zip(&x).all(|(n, x)| (n - 100.0 * x).abs() < 1e-9));
    assert_eq!(p["n_storing"], p["n"]["storing"]);
    // The chained Eq 24 on [1, 3, 5, 8]: work radii (8, 5, 3) / 16 of 100.
    assert_eq!(
        p["appendix_a"]["n"],
        serde_json::json!({"harvesting": 50.0, "relay_1": 31.25, "storing": 18.75})
    );
    assert_eq!(p["appendix_a"]["n_storing"], 18.75);
    assert_eq!(p["defaulted"], serde_json::json!(["swarm.task_speed_factors.1"]));
    assert_eq!(p["rates"].as_array().unwrap().len(), 4);

    for (set, needle) in [
        ("arena.harvest_outer_radius=8", "arena.harvest_outer_radius"),
        ("arena.ring_radii.2=4", "arena.ring_radii.2"),
        ("arena.ring_radii.3=4.5", "invalid arena.ring_radii.3 = 4.5: must be above arena.ring_radii.2 = 5"),
        ("arena.ring_radii.3=wide", "arena.ring_radii.3"),
        ("swarm.task_speed_factors.1=0", "swarm.task_speed_factors.1"),
    ] {
        assert_bad_input(&run(&["predict", "--model", &model, "--set", set]), needle);
    }

    // Without the points' folders the rates are sweep.csv's, one column per
    // edge; an empty one is refused, naming it, and nothing is written.
    let bare = dir.path().join("bare");
    std::fs::create_dir_all(&bare).unwrap();
    for f in ["sweep.csv", "sweep.json"] {
        std::fs::copy(dir.path().join("sweep").join(f), bare.join(f)).unwrap();
    }
    let bare = bare.to_str().unwrap().to_string();
    let csv_model = dir.join("csv-model.json");
    let o = run(&["calibrate", "--surface", "--from", &bare, "--out", &csv_model]);
    assert!(o.status.success(), "{}", stderr(&o));
    let c: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&csv_model).unwrap()).unwrap();
    assert_eq!(c["rates_from"], "sweep.csv k_hr, k_rh, k_rs, k_sr columns");
    let csv_path = std::path::Path::new(&bare).join("sweep.csv");
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    let k_rs = lines[0].split(',').position(|c| c == "k_rs").unwrap();
    cells[k_rs].clear();
    lines[2] = cells.join(",");
    std::fs::write(&csv_path, lines.join("\n") + "\n").unwrap();
    let refused = dir.join("refused.json");
    assert_bad_input(&run(&["calibrate", "--surface", "--from", &bare, "--out", &refused]), "point 1: k_rs");
    assert!(!std::path::Path::new(&refused).exists());

    // A point whose transitions.csv holds a change off the chain.
    let transitions = dir.path().join("sweep/points/p000/transitions.csv");
    let t = std::fs::read_to_string(&transitions).unwrap();
    let mut rows: Vec<String> = t.lines().map(str::to_string).collect();
    let mut first: Vec<String> = rows[1].split(',').map(str::to_string).collect();
    (first[3], first[4]) = ("0".into(), "2".into());
    rows[1] = first.join(",");
    std::fs::write(&transitions, rows.join("\n") + "\n").unwrap();
    assert_bad_input(
        &run(&["calibrate", "--surface", "--from", &sweep, "--out", &refused]),
        "a change from task 0 to task 2",
    );
    assert!(!std::path::Path::new(&refused).exists());
}
