//! End-to-end tests of `forager macro`: hand-computed two-task checks, a
//! rates.json in calibrate's format, bad input, and the Lyapunov monitor on
//! a hand-written and on a real `forager simulate` folder.

use crate::common::{assert_bad_input, num, run, stderr, TempDir};
use serde_json::Value;
use std::path::Path;

fn summary(dir: &str) -> Value {
    let text = std::fs::read_to_string(Path::new(dir).join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// trajectory.csv as a header and rows of numbers.
fn trajectory(dir: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(Path::new(dir).join("trajectory.csv")).expect("trajectory.csv");
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    (header, rows)
}

/// A short baseline run (4 x 400 steps) and `forager calibrate` on it, in
/// `tmp`; returns the calibrate folder.
fn calibrated_baseline(tmp: &TempDir) -> String {
    let sim = tmp.join("sim");
    let o = run(&["simulate", "--preset", "baseline", "--steps", "400", "--repeats", "4", "--out", &sim]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cal = tmp.join("cal");
    let o = run(&["calibrate", "--from", &sim, "--bootstrap", "20", "--out", &cal]);
    assert!(o.status.success(), "{}", stderr(&o));
    cal
}

/// Each `macro` call of `cases` (with `--out out`) exits 2 with a short
/// message holding its needle and writes nothing.
fn assert_refused(cases: &[(Vec<&str>, &str)], out: &str) {
    for (args, needle) in cases {
        let mut line = vec!["macro"];
        line.extend(args);
        line.extend(["--out", out]);
        assert_bad_input(&run(&line), needle);
        assert!(!Path::new(out).exists(), "{args:?} left output behind");
    }
}

/// Writes `text` to the file `name` in `tmp`; returns its path.
fn write_in(tmp: &TempDir, name: &str, text: &str) -> String {
    let p = tmp.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// k_01 = 0.3, k_10 = 0.2 from x0 = (1, 0): x_1(t) = 0.6 (1 - e^{-t/2}),
/// equilibrium (0.4, 0.6), gap 0.5, V(t) = 0.75 e^{-t}.
#[test]
fn two_task_k_matches_the_hand_computed_solution() {
    let tmp = TempDir::new("macro-2");
    let out = tmp.join("out");
    let o = run(&[
        "macro",
        "--k",
        "-0.3,0.2;0.3,-0.2",
        "--x0",
        "1,0",
        "--t-end",
        "10",
        "--dt",
        "0.5",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = trajectory(&out);
    assert_eq!(header, ["t", "x_0", "x_1", "V", "dVdt"]);
    assert_eq!(rows.len(), 21);
    for row in &rows {
        let t = row[0];
        let x1 = 0.6 * (1.0 - (-t / 2.0).exp());
        assert!((row[2] - x1).abs() < 1e-13, "t = {t}: {} vs {x1}", row[2]);
        assert!((row[1] + row[2] - 1.0).abs() < 1e-12);
        assert!((row[3] - 0.75 * (-t).exp()).abs() < 1e-13, "V at t = {t}");
        assert!((row[4] + 0.75 * (-t).exp()).abs() < 1e-13, "dV/dt at t = {t}");
    }
    let s = summary(&out);
    let eq: Vec<f64> = s["equilibrium"].as_array().unwrap().iter().map(num).collect();
    assert!((eq[0] - 0.4).abs() < 1e-14 && (eq[1] - 0.6).abs() < 1e-14, "{eq:?}");
    assert!((num(&s["spectral_gap"]) - 0.5).abs() < 1e-13);
    assert_eq!(s["detailed_balance"], Value::Bool(true));
    let l = &s["lyapunov"];
    assert_eq!(l["monotone"], Value::Bool(true));
    assert_eq!(num(&l["max_increase"]), 0.0);
    // V < 1e-3 once e^{-t} < 1/750, t > 6.62: the first grid point is 7.
    assert_eq!(num(&l["time_below_epsilon"]), 7.0);
    assert!((num(&l["final"]) - 0.75 * (-10.0f64).exp()).abs() < 1e-14);
    assert!(num(&s["mass_error_max"]) < 1e-12);
    assert!(num(&s["cross_check"]["max_abs_diff"]) < 1e-9);
}

/// A target that is not K's equilibrium: the trajectory passes (0.5, 0.5)
/// at t = 2 ln 6, where V = 0, and V climbs back to V(0.4, 0.6) = 0.02.
#[test]
fn a_target_that_is_not_the_equilibrium_makes_v_rise_and_the_summary_says_so() {
    let tmp = TempDir::new("macro-target");
    let out = tmp.join("out");
    let o = run(&[
        "macro",
        "--k",
        "-0.3,0.2;0.3,-0.2",
        "--x0",
        "1,0",
        "--target",
        "0.5,0.5",
        "--t-end",
        "40",
        "--dt",
        "0.1",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    assert_eq!(s["target_source"], "--target");
    let l = &s["lyapunov"];
    assert_eq!(l["monotone"], Value::Bool(false));
    assert!((num(&l["max_increase"]) - 0.02).abs() < 1e-5, "{l}");
    assert!((num(&l["max_increase_from"]) - 2.0 * 6f64.ln()).abs() < 0.06, "{l}");
    assert_eq!(l["time_below_epsilon"], Value::Null);
}

/// rates.json as `forager calibrate` writes it (K row-major, macro
/// convention): the one-way 3-cycle at rate 1 has a uniform equilibrium,
/// eigenvalues -3/2 +- i sqrt(3)/2 (gap 1.5) and breaks Eq 7, yet V falls.
#[test]
fn a_rates_file_in_calibrates_format_is_read() {
    let tmp = TempDir::new("macro-rates");
    let rates = tmp.join("rates.json");
    std::fs::write(
        &rates,
        r#"{"tasks": ["a", "b", "c"], "K": [[-1, 0, 1], [1, -1, 0], [0, 1, -1]],
            "rates": [{"from": 0, "to": 1, "value": 1, "ci95": [0.9, 1.1]}],
            "equilibrium": {"fitted": [0.33, 0.33, 0.34]}, "fit": {"residual": 0}, "solver": {"status": "Solved", "iterations": 3}}"#,
    )
    .unwrap();
    let out = tmp.join("out");
    let o = run(&["macro", "--rates", &rates, "--x0", "1,0,0", "--t-end", "8", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    for x in s["equilibrium"].as_array().unwrap() {
        assert!((num(x) - 1.0 / 3.0).abs() < 1e-14);
    }
    assert!((num(&s["spectral_gap"]) - 1.5).abs() < 1e-12);
    assert_eq!(s["detailed_balance"], Value::Bool(false));
    assert_eq!(s["lyapunov"]["monotone"], Value::Bool(true));
    assert_eq!(num(&s["dt"]), 0.008);
    let (header, rows) = trajectory(&out);
    assert_eq!(header, ["t", "x_0", "x_1", "x_2", "V", "dVdt"]);
    assert_eq!(rows.len(), 1001);
}

#[test]
fn bad_input_names_the_flag_exits_2_and_writes_nothing() {
    let tmp = TempDir::new("macro-bad");
    let out = tmp.join("out");
    let no_k = tmp.join("no-k.json");
    std::fs::write(&no_k, r#"{"tasks": ["harvesting", "storing"]}"#).unwrap();
    let k = "-0.3,0.2;0.3,-0.2";
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--k", "-0.3,-0.2;0.3,0.2", "--x0", "1,0", "--t-end", "1"], "--k: rate k_10 = -0.2"),
        (vec!["--k", "-0.3,0.2;0.2,-0.2", "--x0", "1,0", "--t-end", "1"], "column 0 of K sums to"),
        (vec!["--k", "-0.3,0.2;0.3", "--x0", "1,0", "--t-end", "1"], "--k: row 2 has 1 entries"),
        (vec!["--k", k, "--x0", "0.5,0.3,0.2", "--t-end", "1"], "--x0: has 3 entries but K (--k) is 2 x 2"),
        (vec!["--k", k, "--x0", "0.5,0.4", "--t-end", "1"], "--x0: x0 sums to 0.9"),
        (vec!["--k", k, "--x0", "1.5,-0.5", "--t-end", "1"], "--x0: x0[1] = -0.5"),
        (vec!["--k", k, "--x0", "1,0", "--target", "1,0", "--t-end", "1"], "--target: target x_bar[1] = 0"),
        (vec!["--k", k, "--x0", "1,0", "--target", "0.2,0.3,0.5", "--t-end", "1"], "--target: has 3 entries"),
        (vec!["--k", "-1,0;1,0", "--x0", "1,0", "--t-end", "1"], "not strongly connected"),
        (vec!["--k", k, "--x0", "1,0", "--t-end", "-1"], "--t-end -1"),
        (vec!["--k", k, "--x0", "1,0", "--t-end", "1", "--dt", "2"], "--dt 2"),
        (vec!["--k", k, "--x0", "1,0", "--t-end", "1", "--epsilon", "0"], "--epsilon 0"),
        (vec!["--k", k, "--x0", "1,0", "--t-end", "1", "--tolerance", "-1"], "--tolerance -1"),
        (vec!["--rates", "/nonexistent/rates.json", "--x0", "1,0", "--t-end", "1"], "cannot read"),
        (vec!["--rates", &no_k, "--x0", "1,0", "--t-end", "1"], "no field \"K\""),
        (vec!["--from", "/nonexistent/sim"], "--from /nonexistent/sim: not a folder"),
        (vec!["--from", tmp.path().to_str().unwrap()], "cannot read timeseries.csv"),
    ];
    assert_refused(&cases, &out);
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty(), "staging folders left: {leftovers:?}");
}

/// A hand-written simulate folder: 3 steps, 10 robots, Appendix A
/// x_s = 0.375. V(x_s) = (x_s - 0.375)^2 (1/0.75 + 1/1.25) = 2.1333 (x_s - 0.375)^2.
#[test]
fn from_a_hand_written_simdir_v_is_computed_against_appendix_a() {
    let tmp = TempDir::new("macro-from-hand");
    let sim = tmp.path().join("sim");
    std::fs::create_dir_all(&sim).unwrap();
    std::fs::write(
        sim.join("timeseries.csv"),
        "step,n_harvesting_mean,n_harvesting_sd,n_storing_mean,n_storing_sd,cache_objects_mean,cache_objects_sd,task_changes_mean,nest_deliveries_mean\n\
         0,10,0,0,0,0,0,0,0\n1,8,0.5,2,0.5,1,0,2,0\n2,6,0.5,4,0.5,2,0,4,1\n3,6,0.5,4,0.5,2,0,4,2\n",
    )
    .unwrap();
    std::fs::write(
        sim.join("summary.json"),
        r#"{"scenario": "hand", "forager_version": "0.1.0", "repeats": 4, "steps": 3, "seed": 1,
            "robots": 10, "objects": 10,
            "steady_state": {"from_step": 2, "to_step": 3, "n_storing": {"mean": 4, "sd": 0},
                "n_harvesting": {"mean": 6, "sd": 0}, "storing_fraction": {"mean": 0.4, "sd": 0},
                "cache_objects": {"mean": 2, "sd": 0}},
            "task_changes_total": {"mean": 4, "sd": 0}, "nest_deliveries_total": {"mean": 2, "sd": 0},
            "appendix_a": {"n_storing": 3.75, "storing_fraction": 0.375},
            "performance": {"wall_seconds": 0, "robot_steps_per_second": 0}}"#,
    )
    .unwrap();
    std::fs::write(
        sim.join("scenario.toml"),
        "[arena]\nnest_radius = 1.0\ncache_outer_radius = 3.0\nharvest_outer_radius = 5.0\n\n\
         [swarm]\nrobots = 10\nspeed = 0.1\nstoring_speed_factor = 4.0\n",
    )
    .unwrap();
    let out = tmp.join("out");
    let o = run(&["macro", "--from", sim.to_str().unwrap(), "--window", "1", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = trajectory(&out);
    assert_eq!(header, ["t", "x_0", "x_1", "V", "dVdt", "V_smoothed", "V_low", "V_high"]);
    let c = 1.0 / 0.75 + 1.0 / 1.25;
    for (row, x_s) in rows.iter().zip([0.0, 0.2, 0.4, 0.4]) {
        assert!((row[2] - x_s).abs() < 1e-15);
        let v = c * (x_s - 0.375) * (x_s - 0.375);
        assert!((row[3] - v).abs() < 1e-14, "V at t = {}: {} vs {v}", row[0], row[3]);
        assert_eq!(row[3], row[5], "window 1 leaves V as it is");
    }
    // dV/dt at t = 1 by central differences: dx_s/dt = (0.4 - 0) / 2 = 0.2,
    // dV/dt = 2 c (0.2 - 0.375) 0.2 (Eq 9 for two tasks).
    assert!((rows[1][4] - 2.0 * c * (0.2 - 0.375) * 0.2).abs() < 1e-14);
    let s = summary(&out);
    assert_eq!(s["target"], serde_json::json!([0.625, 0.375]));
    assert_eq!(s["target_source"], "summary.json appendix_a (Eq 24)");
    assert_eq!(s["equilibrium"], serde_json::json!([0.6, 0.4]));
    assert_eq!(s["spectral_gap"], Value::Null);
    // se = 0.5 / 10 / sqrt(4) = 0.025, band +- 0.075 around 0.4 holds 0.375,
    // so V's floor is 0 from t = 2 on: no significant rise although V itself
    // went 0.0013 (t = 2) after 0.065 (t = 1), i.e. it fell.
    let l = &s["lyapunov"];
    assert_eq!(l["monotone"], Value::Bool(true), "{l}");
    assert_eq!(num(&l["significant_increase"]), 0.0);
    // V < 1e-3 never holds: V = 2.1333 * 0.025^2 = 0.00133 at the end.
    assert_eq!(l["time_below_epsilon"], Value::Null);
    // Predictions: Eq 24 = 0.375; travel-time balance with storers 4x faster
    // = (3/0.4) / (3/0.4 + 5/0.1) = 0.1304; the micro 0.4 is nearer Eq 24.
    let p = &s["predictions"];
    assert_eq!(num(&p["eq24_storing_fraction"]), 0.375);
    assert!((num(&p["travel_time_storing_fraction"]) - 7.5 / 57.5).abs() < 1e-12);
    assert_eq!(p["nearest"], "eq24");
}

/// `forager macro --from` on a real (short) baseline run: V(0) = 0.3 since
/// all robots start harvesting, x_s = 0 against x_bar_s = 0.375.
#[test]
fn from_a_real_baseline_run_writes_the_v_series_and_a_verdict() {
    let tmp = TempDir::new("macro-from-sim");
    let sim = tmp.join("sim");
    let o = run(&["simulate", "--preset", "baseline", "--steps", "400", "--repeats", "4", "--out", &sim]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = tmp.join("out");
    let o = run(&["macro", "--from", &sim, "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = trajectory(&out);
    assert_eq!(&header[..5], ["t", "x_0", "x_1", "V", "dVdt"]);
    assert_eq!(rows.len(), 401);
    assert!((rows[0][3] - 0.3).abs() < 1e-15, "V(0) = {}", rows[0][3]);
    for row in &rows {
        assert!((row[1] + row[2] - 1.0).abs() < 1e-12);
        assert!(row[3] >= 0.0 && row[6] <= row[3] + 1e-15 && row[3] <= row[7] + 1e-15, "band {row:?}");
    }
    let s = summary(&out);
    assert_eq!(s["target"], serde_json::json!([0.625, 0.375]));
    let l = &s["lyapunov"];
    assert!(l["monotone"].is_boolean() && l["max_increase"].is_number() && l["final"].is_number());
    assert!((num(&l["initial"]) - 0.3).abs() < 1e-15 && num(&l["final"]) < 0.3, "{l}");
    assert!(s["predictions"]["micro_storing_fraction"].is_number());
}

/// A hand-written rates_timeseries.csv: tasks a, b; 2 steps. Step 1's k_ba
/// is empty (nobody in b at step 0) and counts as 0; the fitted constant
/// K (k_ab = 0.1, k_ba = 0.2) has the equilibrium (2/3, 1/3), so
/// V(0) = (2/3)/2 (1 - 3/2)^2 + (1/3)/2 = 1/4.
const HAND_TIMESERIES: &str = "\
step,x_a_micro,x_b_micro,k_ab,k_ab_window,k_ab_fitted,k_ba,k_ba_window,k_ba_fitted
0,1,0,,,0.1,,,0.2
1,0.9,0.1,0.1,0.1,0.1,,,0.2
2,0.83,0.17,0.1,0.1,0.1,0.2,0.2,0.2
";

#[test]
fn rates_timeseries_by_hand_euler_and_exact() {
    let tmp = TempDir::new("macro-ts-hand");
    let csv = tmp.join("rates_timeseries.csv");
    std::fs::write(&csv, HAND_TIMESERIES).unwrap();
    // Euler: x(1) = (0.9, 0.1), x(2) = x(1) + K x(1) = (0.83, 0.17): the micro means.
    let out = tmp.join("euler");
    let o = run(&["macro", "--rates-timeseries", &csv, "--rate-column", "step", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = trajectory(&out);
    assert_eq!(header, ["t", "x_0", "x_1", "V", "dVdt", "x_0_micro", "x_1_micro"]);
    let want = [[1.0, 0.0], [0.9, 0.1], [0.83, 0.17]];
    for (row, w) in rows.iter().zip(want) {
        assert!((row[1] - w[0]).abs() < 1e-15 && (row[2] - w[1]).abs() < 1e-15, "{row:?}");
        assert_eq!([row[5], row[6]], w);
    }
    assert!((rows[0][3] - 0.25).abs() < 1e-15, "V(0) = {}", rows[0][3]);
    // dV/dt(0) = sum (x - xbar)/xbar (K_1 x): K_1 x(0) = (-0.1, 0.1), so
    // (1/3)/(2/3) (-0.1) + (-1/3)/(1/3) (0.1) = -0.15.
    assert!((rows[0][4] + 0.15).abs() < 1e-15, "dV/dt(0) = {}", rows[0][4]);
    let s = summary(&out);
    assert_eq!(s["mode"], "rates-timeseries");
    assert_eq!(s["task_names"], serde_json::json!(["a", "b"]));
    assert_eq!(s["undefined_rates"], 1);
    assert_eq!(s["x0_source"], "micro fractions at step 0");
    assert!(num(&s["agreement"]["max_abs"]) < 1e-15);
    let t = s["target"].as_array().unwrap();
    assert!((num(&t[0]) - 2.0 / 3.0).abs() < 1e-12 && (num(&t[1]) - 1.0 / 3.0).abs() < 1e-12);
    // Exact: x_a(1) = e^{-0.1}; then e^{K_2} with k_ab + k_ba = 0.3 and
    // equilibrium 2/3: x_a(2) = 2/3 + (e^{-0.1} - 2/3) e^{-0.3}.
    let out = tmp.join("exact");
    let o = run(&[
        "macro",
        "--rates-timeseries",
        &csv,
        "--rate-column",
        "step",
        "--time-model",
        "exact",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = trajectory(&out);
    let x1 = (-0.1f64).exp();
    let x2 = 2.0 / 3.0 + (x1 - 2.0 / 3.0) * (-0.3f64).exp();
    assert!((rows[1][1] - x1).abs() < 1e-14 && (rows[2][1] - x2).abs() < 1e-14, "{rows:?}");
    assert!((rows[2][1] + rows[2][2] - 1.0).abs() < 1e-15);
    // --x0, --t-end and --target are honoured.
    let out = tmp.join("short");
    let o = run(&[
        "macro",
        "--rates-timeseries",
        &csv,
        "--x0",
        "0.5,0.5",
        "--t-end",
        "1",
        "--target",
        "0.5,0.5",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = trajectory(&out);
    assert_eq!(rows.len(), 2);
    assert!((rows[1][1] - 0.45).abs() < 1e-15 && rows[0][3] == 0.0, "{rows:?}");
    assert_eq!(summary(&out)["target_source"], "--target");
}

/// On a real run: the per-step Eq 5 rates under the Euler reading give back
/// the micro mean fractions to rounding (the estimate and the model are one
/// bookkeeping), and the fitted column reproduces calibrate's own RMS.
#[test]
fn rates_timeseries_of_a_real_run_closes_on_the_micro_means() {
    let tmp = TempDir::new("macro-ts-real");
    let cal = calibrated_baseline(&tmp);
    let csv = Path::new(&cal).join("rates_timeseries.csv").to_string_lossy().into_owned();
    let out = tmp.join("step");
    let o = run(&["macro", "--rates-timeseries", &csv, "--rate-column", "step", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    assert_eq!(s["steps"], 400);
    assert!(num(&s["agreement"]["max_abs"]) < 1e-12, "{}", s["agreement"]);
    assert!(num(&s["mass_error_max"]) < 1e-12);
    let out = tmp.join("fitted");
    let o = run(&["macro", "--rates-timeseries", &csv, "--rate-column", "fitted", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    let rates: Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&cal).join("rates.json")).unwrap()).unwrap();
    let rms = num(&rates["fit"]["rms_fraction_error"]);
    assert!((num(&s["agreement"]["rms"]) - rms).abs() < 1e-12, "{} vs {rms}", s["agreement"]["rms"]);
    // A constant K monitored against its own equilibrium: V never rises.
    assert_eq!(s["lyapunov"]["monotone"], true);
}

#[test]
fn rates_timeseries_bad_input_names_the_flag_and_writes_nothing() {
    let tmp = TempDir::new("macro-ts-bad");
    let out = tmp.join("out");
    let write = |name: &str, text: &str| write_in(&tmp, name, text);
    let good = write("good.csv", HAND_TIMESERIES);
    let no_step = write("no-step.csv", &HAND_TIMESERIES.replacen("step,", "t,", 1));
    let text = write("text.csv", &HAND_TIMESERIES.replace("2,0.83,0.17,0.1,", "2,0.83,0.17,abc,"));
    let negative = write("negative.csv", &HAND_TIMESERIES.replace("2,0.83,0.17,0.1,", "2,0.83,0.17,-0.1,"));
    let gap = write("gap.csv", &HAND_TIMESERIES.replace("\n2,", "\n3,"));
    let one_task = write("one-task.csv", "step,x_a_micro,k_aa\n0,1,\n1,1,0\n");
    let only_start =
        write("only-start.csv", &(HAND_TIMESERIES.lines().take(2).collect::<Vec<_>>().join("\n") + "\n"));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--rates-timeseries", "/nonexistent/r.csv"], "cannot read"),
        (vec!["--rates-timeseries", &no_step], "the first column must be \"step\""),
        (
            vec!["--rates-timeseries", &text, "--rate-column", "step"],
            "column k_ab: \"abc\" is not a finite number",
        ),
        (vec!["--rates-timeseries", &negative, "--rate-column", "step"], "rate -0.1 is negative"),
        (vec!["--rates-timeseries", &gap], "step 3 where 2 was expected"),
        (vec!["--rates-timeseries", &one_task], "at least 2 tasks"),
        (vec!["--rates-timeseries", &only_start], "no steps after step 0"),
        (
            vec!["--rates-timeseries", &good, "--rate-column", "feedback"],
            "no rate columns k_<from><to>_feedback",
        ),
        (vec!["--rates-timeseries", &good, "--t-end", "3"], "--t-end 3: with --rates-timeseries"),
        (vec!["--rates-timeseries", &good, "--t-end", "1.5"], "--t-end 1.5"),
        (vec!["--rates-timeseries", &good, "--dt", "0.5"], "--dt: not with --rates-timeseries"),
        (vec!["--rates-timeseries", &good, "--x0", "0.5,0.2"], "--x0: x0 sums to 0.7"),
        (vec!["--rates-timeseries", &good, "--x0", "1,0,0"], "--x0: has 3 entries"),
        (vec!["--rates-timeseries", &good, "--target", "1,0"], "--target: target x_bar[1] = 0"),
        (
            vec!["--k", "-0.3,0.2;0.3,-0.2", "--x0", "1,0", "--t-end", "1", "--rate-column", "step"],
            "--rates-timeseries",
        ),
    ];
    assert_refused(&cases, &out);
}

/// A feedback block with constant rates (k_hs = 0.1, k_sh = 0.2) and no
/// cache dynamics: x(1) = (0.9, 0.1), x(2) = (0.83, 0.17) by hand.
const HAND_FEEDBACK: &str = r#"{"steps": 2, "feedback": {
    "k_hs": [0.1, 0, 0, 0], "k_sh": [0.2, 0, 0, 0], "memory_steps": 1, "alpha": 0, "beta": 0,
    "delivery_lag": 0, "objects": 10, "robots": 10}}"#;

#[test]
fn feedback_model_by_hand() {
    let tmp = TempDir::new("macro-fb-hand");
    let file = tmp.join("rates.json");
    std::fs::write(&file, HAND_FEEDBACK).unwrap();
    let out = tmp.join("out");
    let o = run(&["macro", "--feedback", &file, "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = trajectory(&out);
    assert_eq!(header, ["t", "x_0", "x_1", "V", "dVdt", "cache_objects", "k_hs", "k_sh"]);
    let want = [[1.0, 0.0], [0.9, 0.1], [0.83, 0.17]];
    for (row, w) in rows.iter().zip(want) {
        assert!((row[1] - w[0]).abs() < 1e-15 && (row[2] - w[1]).abs() < 1e-15, "{row:?}");
        assert_eq!([row[5], row[6], row[7]], [0.0, 0.1, 0.2]);
    }
    // Target = the end state (0.83, 0.17): V(0) = 0.17^2 / 1.66 + 0.17^2 / 0.34.
    assert!((rows[0][3] - (0.0289 / 1.66 + 0.085)).abs() < 1e-12, "V(0) = {}", rows[0][3]);
    assert!(rows[2][3].abs() < 1e-20);
    let s = summary(&out);
    assert_eq!(s["mode"], "feedback");
    assert_eq!(s["steps"], 2);
    assert_eq!(s["target_source"], "the model's state at --t-end");
    assert_eq!(s["lyapunov"]["monotone"], true);
}

/// On a real run the closed-loop model is calibrate's own: the same
/// trajectory as its x_storing_feedback and cache_objects_feedback columns.
#[test]
fn feedback_model_of_a_real_run_is_calibrates() {
    let tmp = TempDir::new("macro-fb-real");
    let cal = calibrated_baseline(&tmp);
    let out = tmp.join("fb");
    let rates = Path::new(&cal).join("rates.json").to_string_lossy().into_owned();
    let o = run(&["macro", "--feedback", &rates, "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = trajectory(&out);
    assert_eq!(rows.len(), 401);
    let text = std::fs::read_to_string(Path::new(&cal).join("rates_timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (xs, cache) = (col("x_storing_feedback"), col("cache_objects_feedback"));
    for (row, line) in rows.iter().zip(lines) {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
        assert_eq!((row[2], row[5]), (cells[xs], cells[cache]), "step {}", row[0]);
    }
}

#[test]
fn feedback_bad_input_names_the_field_and_writes_nothing() {
    let tmp = TempDir::new("macro-fb-bad");
    let out = tmp.join("out");
    let write = |name: &str, text: &str| write_in(&tmp, name, text);
    let good = write("good.json", HAND_FEEDBACK);
    let none = write("none.json", r#"{"K": [[-1, 1], [1, -1]]}"#);
    let memory = write("memory.json", &HAND_FEEDBACK.replace(r#""memory_steps": 1"#, r#""memory_steps": 0"#));
    let robots = write("robots.json", &HAND_FEEDBACK.replace(r#""robots": 10"#, r#""robots": 0"#));
    let alpha = write("alpha.json", &HAND_FEEDBACK.replace(r#""alpha": 0"#, r#""alpha": -1"#));
    let missing = write("missing.json", &HAND_FEEDBACK.replace(r#""beta": 0,"#, ""));
    let no_steps = write("no-steps.json", &HAND_FEEDBACK.replace(r#""steps": 2, "#, ""));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--feedback", "/nonexistent/rates.json"], "cannot read"),
        (vec!["--feedback", &none], "no \"feedback\" object"),
        (vec!["--feedback", &memory], "memory_steps = 0 must be a number >= 1"),
        (vec!["--feedback", &robots], "robots = 0 must be > 0"),
        (vec!["--feedback", &alpha], "alpha = -1 must be >= 0"),
        (vec!["--feedback", &missing], "missing field `beta`"),
        (vec!["--feedback", &no_steps], "give --t-end"),
        (vec!["--feedback", &good, "--t-end", "2.5"], "--t-end 2.5"),
        (vec!["--feedback", &good, "--dt", "1"], "--dt: not with --feedback"),
        (vec!["--feedback", &good, "--x0", "0.5,0.2,0.3"], "--x0: has 3 entries"),
        (vec!["--feedback", &good, "--target", "0,1"], "--target: target x_bar[0] = 0"),
    ];
    assert_refused(&cases, &out);
}

/// Issue 11, item 8: a huge --t-end without --dt made the RK4 cross-check
/// allocate for ~1e21 sub-steps (`capacity overflow`, exit 101). With or
/// without --dt, the work budget refuses it: exit 2, nothing written.
#[test]
fn a_huge_t_end_is_refused_by_the_sample_budget_not_a_capacity_overflow() {
    let tmp = TempDir::new("macro-budget");
    let out = tmp.join("out");
    let k = "-0.1,0.2;0.1,-0.2";
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--k", k, "--x0", "1,0", "--t-end", "1e20"], "at most 10000000 are allowed"),
        (vec!["--k", k, "--x0", "1,0", "--t-end", "1e20", "--dt", "1e17"], "at most 10000000 are allowed"),
        (vec!["--k", k, "--x0", "1,0", "--t-end", "1e20", "--dt", "1"], "at most 10000000 are allowed"),
    ];
    assert_refused(&cases, &out);
}
