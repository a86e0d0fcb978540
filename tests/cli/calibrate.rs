//! `forager calibrate` and `forager predict`.

use crate::common::*;
use serde_json::Value;
use std::path::Path;

fn json(path: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn simulate(out: &str, extra: &[&str]) {
    let mut args =
        vec!["simulate", "--preset", "baseline", "--repeats", "4", "--steps", "1000", "--out", out];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "simulate failed: {}", stderr(&o));
}

/// A hand-made simulate folder: 2 repeats x 3 steps, 4 robots, with the
/// moves of `calibration`'s unit test, so every count is known.
fn write_fixture(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(
        dir.join("scenario.toml"),
        "name = \"fixture\"\n[arena]\nnest_radius = 1.0\ncache_outer_radius = 3.0\nharvest_outer_radius = 5.0\n\
         [swarm]\nrobots = 4\nobjects = 4\n[run]\nsteps = 3\nrepeats = 2\nseed = 1\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("runs.csv"),
        "repeat,step,n_harvesting,n_storing,cache_objects,task_changes,nest_deliveries\n\
         0,0,4,0,0,0,0\n0,1,3,1,1,1,0\n0,2,2,2,1,2,0\n0,3,2,2,0,2,1\n\
         1,0,4,0,0,0,0\n1,1,4,0,1,0,0\n1,2,4,0,2,0,0\n1,3,3,1,2,1,0\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("transitions.csv"),
        "repeat,step,robot,from,to\n0,1,2,0,1\n0,2,0,0,1\n1,3,1,0,1\n",
    )
    .unwrap();
}

#[test]
fn hand_made_runs_give_the_hand_counted_rates() {
    let tmp = TempDir::new("cal-fixture");
    let sim = tmp.path().join("sim");
    write_fixture(&sim);
    let out = tmp.join("rates");
    let o = run(&["calibrate", "--from", sim.to_str().unwrap(), "--steady-from", "0", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d = json(&format!("{out}/rates.json"));
    let hs = &d["rates"][0];
    assert_eq!((hs["from"].as_u64(), hs["to"].as_u64()), (Some(0), Some(1)));
    // 3 moves over n_h at steps 0..2: (4 + 3 + 2) + (4 + 4 + 4) = 21 robot-steps.
    assert_eq!(hs["count_whole_run"]["transitions"], 3);
    assert_eq!(hs["count_whole_run"]["robot_steps"], 21);
    assert!((hs["count_whole_run"]["value"].as_f64().unwrap() - 3.0 / 21.0).abs() < 1e-12);
    assert_eq!(d["rates"][1]["count_whole_run"]["transitions"], 0);
    // Appendix A, Eq. (24): r_s / (r_s + r_h) = 3 / 8.
    assert_eq!(d["equilibrium"]["appendix_a"], serde_json::json!([0.625, 0.375]));
    assert_eq!(d["repeats"], 2);
    let csv = std::fs::read_to_string(format!("{out}/rates_timeseries.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 4, "header + steps 0..=3");
    let head: Vec<&str> = lines[0].split(',').collect();
    let k_hs = head.iter().position(|c| *c == "k_hs").unwrap();
    // Step 2: one move out of n_h(1) = 3 + 4.
    let row2: Vec<&str> = lines[3].split(',').collect();
    assert!((row2[k_hs].parse::<f64>().unwrap() - 1.0 / 7.0).abs() < 1e-12, "{}", lines[3]);
}

#[test]
fn baseline_fit_matches_the_micro_steady_state_and_feeds_the_macro_model() {
    let tmp = TempDir::new("cal-baseline");
    let sim = tmp.join("sim");
    simulate(&sim, &[]);
    let out = tmp.join("rates");
    let o = run(&["calibrate", "--from", &sim, "--bootstrap", "100", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d = json(&format!("{out}/rates.json"));
    for key in ["tasks", "K", "rates", "equilibrium", "fit", "solver"] {
        assert!(d.get(key).is_some(), "rates.json lacks {key}");
    }
    assert_eq!(d["tasks"], serde_json::json!(["harvesting", "storing"]));
    assert_eq!(d["solver"]["status"], "Solved");
    assert!(d["solver"]["iterations"].as_u64().unwrap() > 0);
    let k: Vec<Vec<f64>> = serde_json::from_value(d["K"].clone()).unwrap();
    for i in 0..2 {
        assert!((k[0][i] + k[1][i]).abs() < 1e-12, "column {i} of K does not sum to zero: {k:?}");
    }
    for r in d["rates"].as_array().unwrap() {
        let v = r["value"].as_f64().unwrap();
        let ci = r["ci95"].as_array().unwrap();
        assert!(v > 0.0 && ci[0].as_f64().unwrap() <= v && v <= ci[1].as_f64().unwrap(), "{r}");
    }
    let fitted = d["equilibrium"]["fitted"][1].as_f64().unwrap();
    let micro = d["equilibrium"]["micro"][1].as_f64().unwrap();
    assert!((fitted - micro).abs() < 0.03, "fitted {fitted} vs micro {micro}");
    assert!(d["fit"]["rms_fraction_error"].as_f64().unwrap() < 0.1);
    assert!(d["feedback"]["rms_fraction_error"].as_f64().is_some());
    // What `forager macro --rates` reads: K in the macro convention.
    macro_model::RateMatrix::from_k_rows(&k).expect("the macro model accepts the fitted K");
    // Both files read back through their models and write the same bytes.
    let (rates, series) = (Path::new(&out).join("rates.json"), Path::new(&out).join("rates_timeseries.csv"));
    let text = std::fs::read_to_string(&rates).unwrap();
    assert_eq!(forager::records::rates::Rates::read(&rates).unwrap().to_json().unwrap(), text);
    let text = std::fs::read_to_string(&series).unwrap();
    assert_eq!(forager::records::rates_timeseries::RatesTimeseries::read(&series).unwrap().to_csv(), text);
}

#[test]
fn detailed_balance_pins_the_fitted_equilibrium_to_appendix_a() {
    let tmp = TempDir::new("cal-db");
    let sim = tmp.join("sim");
    simulate(&sim, &[]);
    let out = tmp.join("rates");
    let o = run(&["calibrate", "--from", &sim, "--detailed-balance", "--bootstrap", "20", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d = json(&format!("{out}/rates.json"));
    let fitted = d["equilibrium"]["fitted"][1].as_f64().unwrap();
    assert!((fitted - 0.375).abs() < 1e-6, "{fitted}");
    assert_eq!(d["fit"]["detailed_balance"]["target"], "appendix-a");
}

#[test]
fn runs_of_one_set_up_pool_and_different_set_ups_do_not() {
    let tmp = TempDir::new("cal-pool");
    let (a, b, c) = (tmp.join("a"), tmp.join("b"), tmp.join("c"));
    simulate(&a, &["--seed", "1"]);
    simulate(&b, &["--seed", "2"]);
    simulate(&c, &["--set", "arena.harvest_outer_radius=7"]);
    let out = tmp.join("rates");
    let o = run(&["calibrate", "--from", &a, "--from", &b, "--bootstrap", "20", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&format!("{out}/rates.json"))["repeats"], 8);
    let o = run(&["calibrate", "--from", &a, "--from", &c, "--out", &out]);
    assert_bad_input(&o, "differs");
}

#[test]
fn bad_input_is_exit_2_with_a_clear_message() {
    let tmp = TempDir::new("cal-bad");
    let empty = tmp.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = tmp.join("out");
    assert_bad_input(
        &run(&["calibrate", "--from", empty.to_str().unwrap(), "--out", &out]),
        "not `forager simulate` output",
    );
    assert_bad_input(&run(&["calibrate", "--from", &tmp.join("missing"), "--out", &out]), "not a folder");
    // A runs.csv whose counts do not parse.
    let broken = tmp.path().join("broken");
    write_fixture(&broken);
    let runs = std::fs::read_to_string(broken.join("runs.csv")).unwrap().replace("0,2,2,2,1", "0,2,two,2,1");
    std::fs::write(broken.join("runs.csv"), runs).unwrap();
    assert_bad_input(&run(&["calibrate", "--from", broken.to_str().unwrap(), "--out", &out]), "n_harvesting");
    // More robots leave a task than were in it.
    let impossible = tmp.path().join("impossible");
    write_fixture(&impossible);
    std::fs::write(impossible.join("transitions.csv"), "repeat,step,robot,from,to\n0,1,0,1,0\n").unwrap();
    assert_bad_input(
        &run(&["calibrate", "--from", impossible.to_str().unwrap(), "--out", &out]),
        "leave task 1",
    );
    // A simulate folder is not a sweep.
    let ok = tmp.path().join("ok");
    write_fixture(&ok);
    assert_bad_input(
        &run(&["calibrate", "--from", ok.to_str().unwrap(), "--surface", "--out", &tmp.join("m.json")]),
        "sweep.csv",
    );
    assert!(!Path::new(&out).exists(), "no output on bad input");
}

#[test]
fn a_surface_from_a_sweep_predicts_unseen_set_ups() {
    let tmp = TempDir::new("cal-surface");
    let sweep = tmp.join("sweep");
    let o = run(&[
        "sweep",
        "--preset",
        "baseline",
        "--vary",
        "arena.harvest_outer_radius=5,8,12",
        "--vary",
        "swarm.storing_speed_factor=1,2",
        "--repeats",
        "2",
        "--steps",
        "1200",
        "--out",
        &sweep,
    ]);
    assert!(o.status.success(), "sweep failed: {}", stderr(&o));
    let model = tmp.join("model.json");
    let o = run(&["calibrate", "--from", &sweep, "--surface", "--out", &model]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = json(&model);
    let read = forager::records::surface::SurfaceModel::read(Path::new(&model)).unwrap();
    assert_eq!(read.to_json().unwrap(), std::fs::read_to_string(&model).unwrap(), "model.json round trip");
    assert_eq!(m["solver"]["status"], "Solved");
    assert_eq!(m["fit"]["points"], 6);
    // Fig. 7-8 / Eq. 24: the storing fraction may only fall with r_h and with
    // the storing speed, i.e. beta_hs - beta_sh <= 0 for both.
    for p in 0..2 {
        let d = m["rates"][0]["coefficients"][p].as_f64().unwrap()
            - m["rates"][1]["coefficients"][p].as_f64().unwrap();
        assert!(d <= 1e-7, "trend of parameter {p} violated: {d}");
    }
    let o = run(&[
        "predict",
        "--model",
        &model,
        "--set",
        "arena.harvest_outer_radius=11",
        "--set",
        "swarm.storing_speed_factor=1.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let x = p["equilibrium"].as_array().unwrap();
    assert!((x[0].as_f64().unwrap() + x[1].as_f64().unwrap() - 1.0).abs() < 1e-9);
    let n_s = p["n_storing"].as_f64().unwrap();
    assert!(n_s > 0.0 && n_s < 50.0, "{p}");
    // Appendix A for r_s = 3, r_h = 11: 3 / 14 * 50.
    assert!((p["appendix_a"]["n_storing"].as_f64().unwrap() - 150.0 / 14.0).abs() < 1e-9);
    assert_eq!(p["rates"].as_array().unwrap().len(), 2);

    assert_bad_input(&run(&["predict", "--model", &model, "--set", "swarm.noise=0.2"]), "swarm.noise");
    assert_bad_input(
        &run(&["predict", "--model", &model, "--set", "arena.harvest_outer_radius=big"]),
        "arena.harvest_outer_radius",
    );
    assert_bad_input(&run(&["predict", "--model", &tmp.join("nope.json")]), "nope.json");

    // A sweep whose values do not parse.
    let csv_path = Path::new(&sweep).join("sweep.csv");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    cells[2] = "five".into();
    lines[1] = cells.join(",");
    std::fs::write(&csv_path, lines.join("\n") + "\n").unwrap();
    assert_bad_input(
        &run(&["calibrate", "--from", &sweep, "--surface", "--out", &tmp.join("m2.json")]),
        "arena.harvest_outer_radius",
    );
}
