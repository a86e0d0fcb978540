//! `forager reproduce`, `forager report` and `forager snapshot`.

use crate::common::*;
use forager::claims::ids;
use std::collections::BTreeMap;
use std::path::Path;

const PAPER_FIGURES: [&str; 9] = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10"];
/// What `forager report` draws for every run folder: `run-<name>-<kind>.svg`.
const RUN_FIGURES: [&str; 5] = ["tasks", "activity", "micro-vs-macro", "lyapunov", "arena"];

fn quick(out: &str, jobs: &str) {
    let o = run(&["reproduce", "--quick", "--jobs", jobs, "--out", out]);
    assert!(o.status.success(), "reproduce failed: {}", stderr(&o));
}

fn svgs(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    v.sort();
    v
}

/// Every file under `dir`, by relative path, with `summary.json`'s
/// `performance` block (wall time) removed.
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
                continue;
            }
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(&p).unwrap();
            if rel.ends_with("summary.json") {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                assert!(v.as_object_mut().unwrap().remove("performance").is_some(), "{rel}");
                bytes = serde_json::to_vec(&v).unwrap();
            }
            out.insert(rel, bytes);
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

#[test]
fn reproduce_quick_page_shows_every_figure_and_every_claim_has_a_verdict() {
    let tmp = TempDir::new("reproduce-quick");
    let out = tmp.join("report");
    quick(&out, "0");
    let dir = Path::new(&out);
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let figures = svgs(dir);
    for id in PAPER_FIGURES.iter().chain(&["micro-vs-macro", "lyapunov", "rates-sweep"]) {
        assert!(figures.contains(&format!("{id}.svg")), "{id}.svg missing: {figures:?}");
    }
    for f in &figures {
        assert!(html.contains(&format!("src=\"{f}\"")), "index.html does not show {f}");
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        let body = svg.trim_start_matches(|c| c != '<');
        assert!(body.starts_with("<svg") || body.starts_with("<?xml"), "{f}");
        assert!(svg.trim_end().ends_with("</svg>"), "{f} is cut short");
        assert!(svg.contains("<text"), "{f} has no text elements");
    }
    // The scenario of every run is on the page, and every run folder is complete.
    for p in PRESETS.iter().chain(&STRATEGIES) {
        assert!(html.contains(&format!("<h3>{p}</h3>")), "scenario {p} missing from the page");
        for f in [
            "scenario.toml",
            "timeseries.csv",
            "runs.csv",
            "transitions.csv",
            "summary.json",
            "thresholds.csv",
        ] {
            assert!(dir.join("runs").join(p).join(f).is_file(), "runs/{p}/{f} missing");
        }
    }
    assert!(!html.contains("wall"), "the page must not carry the wall time");
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("claims.json")).unwrap()).unwrap();
    let rows = claims["claims"].as_array().unwrap();
    // The rows are the library's table, in order (issue 16: 70 rows, then 7 read off
    // the thresholds, activity and no-partition), then
    // each chain's six (issue 12), with their figures and scenarios.
    let in_file: Vec<&str> = rows.iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert_eq!(in_file[..77], ids());
    assert_eq!(ids().len(), 77);
    let chain_rows: Vec<String> = ["chain-3", "chain-4"]
        .iter()
        .flat_map(|c| forager::chains::CHAIN_CLAIMS.iter().map(move |id| format!("{c}-{id}")))
        .collect();
    assert_eq!(in_file[77..], chain_rows);
    for c in ["chain-3", "chain-4"] {
        for kind in forager::chains::CHAIN_FIGURES {
            assert!(figures.contains(&format!("run-{c}-{kind}.svg")), "run-{c}-{kind}.svg missing");
        }
        assert!(html.contains(&format!("<h3>{c}</h3>")), "scenario {c} missing from the page");
        assert!(dir.join("runs").join(c).join("runs.csv").is_file(), "runs/{c} missing");
    }
    assert!(html.contains("(of 89 claims)"), "the chains' rows are not in the page's table");
    for r in rows {
        let v = r["verdict"].as_str().unwrap();
        assert!(["holds", "does_not_hold", "not_measured"].contains(&v), "verdict {v} in {r}");
        for key in ["claim", "source", "paper_value", "test", "tolerance", "unit"] {
            assert!(!r[key].as_str().unwrap().is_empty(), "{key} empty in {r}");
        }
        if v != "not_measured" {
            assert!(r["measured"].is_number(), "{r}");
        }
        // Every row says what decides it; a named dependency is a value.
        let evidence = r["evidence"].as_str().unwrap_or_default();
        assert!(["swarm", "macro", "theorem"].contains(&evidence), "evidence {evidence:?} in {r}");
        assert!(r.get("depends_on").is_none_or(|d| d.as_str().is_some_and(|d| !d.is_empty())), "{r}");
    }
    // Every claim is measured when every preset ran.
    for r in rows {
        assert_ne!(r["verdict"], "not_measured", "{r}");
    }
    let md = std::fs::read_to_string(dir.join("claims.md")).unwrap();
    for id in ids().iter().map(|id| id.to_string()).chain(chain_rows) {
        assert!(md.contains(&format!("| {id} |")), "{id} missing from claims.md");
    }
}

#[test]
fn reproduce_is_byte_identical_for_any_jobs() {
    let tmp = TempDir::new("reproduce-determinism");
    let (a, b) = (tmp.join("a"), tmp.join("b"));
    quick(&a, "1");
    quick(&b, "2");
    let (ta, tb) = (tree(Path::new(&a)), tree(Path::new(&b)));
    assert_eq!(ta.keys().collect::<Vec<_>>(), tb.keys().collect::<Vec<_>>());
    for (name, bytes) in &ta {
        assert!(bytes == &tb[name], "{name} differs between --jobs 1 and --jobs 2");
    }
}

/// `--resume` reuses complete run folders, reruns missing ones, redraws
/// the report, and ends with the files of a fresh run; it refuses a folder
/// that is not a reproduce output.
#[test]
fn reproduce_resume_reuses_runs_and_ends_as_a_fresh_run() {
    let tmp = TempDir::new("reproduce-resume");
    let (fresh, resumed) = (tmp.join("fresh"), tmp.join("resumed"));
    quick(&fresh, "2");
    let resume = || {
        let o = run(&["reproduce", "--quick", "--resume", "--out", &resumed]);
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    assert!(resume().contains("0 runs reused, 13 run"));
    // Lose a run, a chain and figures, spoil a table: only the runs are redone.
    std::fs::remove_dir_all(Path::new(&resumed).join("runs/baseline")).unwrap();
    std::fs::remove_dir_all(Path::new(&resumed).join("runs/chain-3")).unwrap();
    std::fs::remove_file(Path::new(&resumed).join("fig3.svg")).unwrap();
    std::fs::remove_file(Path::new(&resumed).join("run-chain-4-counts.svg")).unwrap();
    std::fs::write(Path::new(&resumed).join("claims.md"), "spoilt").unwrap();
    assert!(resume().contains("11 runs reused, 2 run"));
    let (a, b) = (tree(Path::new(&fresh)), tree(Path::new(&resumed)));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs between a fresh and a resumed reproduce");
    }
    // A run of another plan (--repeats 2) is not reused.
    let o = run(&["reproduce", "--quick", "--repeats", "2", "--resume", "--out", &resumed]);
    assert!(o.status.success() && stderr(&o).contains("0 runs reused, 13 run"), "{}", stderr(&o));
    // Not a reproduce folder: refused, untouched.
    let sim = tmp.join("sim");
    assert!(run(&["simulate", "--preset", "baseline", "--steps", "5", "--repeats", "1", "--out", &sim])
        .status
        .success());
    let o = run(&["reproduce", "--quick", "--resume", "--out", &sim]);
    assert_bad_input(&o, "not a reproduce output folder");
    assert!(!Path::new(&sim).join("runs").exists());
}

#[test]
fn report_from_the_run_folders_draws_the_same_figures() {
    let tmp = TempDir::new("report-from-runs");
    let out = tmp.join("repro");
    quick(&out, "0");
    let runs = Path::new(&out).join("runs");
    let mut args = vec!["report".to_string()];
    for p in PRESETS.iter().chain(&STRATEGIES).chain(&["chain-3", "chain-4"]) {
        args.push("--from".into());
        args.push(runs.join(p).to_string_lossy().into_owned());
    }
    let rep = tmp.join("report");
    args.extend(["--out".into(), rep.clone()]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (Path::new(&out), Path::new(&rep));
    // report draws reproduce's figures (the chains' too), byte for byte, and
    // the figures of each two-task run folder besides (run-<name>-*.svg;
    // reproduce draws none).
    let (paper, each_run): (Vec<String>, Vec<String>) =
        svgs(b).into_iter().partition(|f| !f.starts_with("run-") || f.starts_with("run-chain-"));
    assert_eq!(svgs(a), paper);
    for f in svgs(a) {
        assert!(std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(), "{f} differs");
    }
    for p in PRESETS.iter().chain(&STRATEGIES) {
        // A run without task changes has no rates to fit: no macro model drawn over it.
        let fitted = |kind: &&&str| !(STRATEGIES.contains(p) && **kind == "micro-vs-macro");
        for kind in RUN_FIGURES.iter().filter(fitted) {
            assert!(
                each_run.contains(&format!("run-{p}-{kind}.svg")),
                "run-{p}-{kind}.svg missing: {each_run:?}"
            );
        }
    }
    assert_eq!(each_run.len(), (PRESETS.len() + STRATEGIES.len()) * RUN_FIGURES.len() - STRATEGIES.len());
    // The baseline's own V(t) and micro-vs-macro are the macro part's figures of it.
    assert_eq!(
        std::fs::read(b.join("run-baseline-lyapunov.svg")).unwrap(),
        std::fs::read(b.join("lyapunov.svg")).unwrap()
    );
    assert_eq!(std::fs::read(a.join("claims.json")).unwrap(), std::fs::read(b.join("claims.json")).unwrap());
    assert!(b.join("index.html").is_file());
}

#[test]
fn report_skips_figures_whose_runs_are_missing() {
    let tmp = TempDir::new("report-subset");
    let (base, wide) = (tmp.join("base"), tmp.join("wide"));
    for (preset, out) in [("baseline", &base), ("arena-15", &wide)] {
        let o = run(&["simulate", "--preset", preset, "--repeats", "2", "--steps", "300", "--out", out]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let rep = tmp.join("report");
    let o = run(&["report", "--from", &base, "--from", &wide, "--out", &rep]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("skipped fig3: needs runs double-both, double-robots"), "{err}");
    assert!(err.contains("skipped fig10: needs runs kidnap-1000"), "{err}");
    let drawn = svgs(Path::new(&rep));
    for f in ["fig2.svg", "fig7.svg", "micro-vs-macro.svg", "lyapunov.svg", "rates-sweep.svg"] {
        assert!(drawn.contains(&f.to_string()), "{f} not drawn: {drawn:?}");
    }
    assert!(!drawn.contains(&"fig3.svg".to_string()));
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&rep).join("claims.json")).unwrap()).unwrap();
    let row = |id: &str| claims["claims"].as_array().unwrap().iter().find(|r| r["id"] == id).unwrap().clone();
    assert_eq!(row("fig5b-no-threshold-fewer-storers")["verdict"], "not_measured");
    assert_ne!(row("fig7b-arena-15-under-10")["verdict"], "not_measured");
    // The same scenario twice is refused.
    assert_bad_input(&run(&["report", "--from", &base, "--from", &base, "--out", &rep]), "baseline");
}

/// The claims rows of `claims.json` in `dir`.
fn claim_rows(dir: &Path) -> Vec<serde_json::Value> {
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("claims.json")).unwrap()).unwrap();
    claims["claims"].as_array().unwrap().clone()
}

/// Asserts that `page` shows `run-<stem>-*.svg` for every kind, and that each is an SVG.
fn assert_run_figures(dir: &Path, stem: &str) {
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for kind in RUN_FIGURES {
        let f = format!("run-{stem}-{kind}.svg");
        let svg = std::fs::read_to_string(dir.join(&f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(svg.contains("<svg") && svg.trim_end().ends_with("</svg>"), "{f}");
        assert!(html.contains(&format!("<img src=\"{f}\" alt=\"")), "index.html does not show {f}");
    }
}

/// The issue's case: a baseline with another drop rule was judged as the
/// paper's baseline without a word, and drew 3 figures.
#[test]
fn report_of_a_run_that_is_not_its_preset_draws_its_figures_and_flags_its_claims() {
    let tmp = TempDir::new("report-not-preset");
    let (sim, rep) = (tmp.join("uniform-path"), tmp.join("report"));
    let o = run(&[
        "simulate",
        "--preset",
        "baseline",
        "--set",
        "swarm.drop_rule=uniform-path",
        "--steps",
        "300",
        "--repeats",
        "2",
        "--out",
        &sim,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["report", "--from", &sim, "--out", &rep]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = Path::new(&rep);
    assert_run_figures(dir, "baseline");
    // The paper's layouts of the baseline are still drawn.
    for f in ["fig2.svg", "micro-vs-macro.svg", "lyapunov.svg"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let rows = claim_rows(dir);
    let mut flagged = 0;
    for r in &rows {
        let names: Vec<&str> =
            r["scenarios"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
        if names == ["baseline"] && r["verdict"] != "not_measured" {
            assert_eq!(r["scenario_matches_preset"], false, "{r}");
            flagged += 1;
        }
        if names.is_empty() {
            assert!(r["scenario_matches_preset"].is_null(), "{r}");
        }
    }
    // The baseline's steady, time-course and macro rows (eq5, Sec. III).
    assert!(flagged >= 10, "{flagged} rows flagged");
    let row = |id: &str| rows.iter().find(|r| r["id"] == id).unwrap();
    assert_eq!(row("eq5-rates-decrease")["scenarios"], serde_json::json!(["baseline"]));
    assert_eq!(row("eq10-m3-v-can-rise")["scenarios"], serde_json::json!([]));
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("<div class=\"warning\">"), "no warning on the page");
    assert!(html.contains("differs from the preset baseline in swarm.drop_rule"), "the field is not named");
    assert!(html.contains("<td class=\"flagged\">baseline (not the preset)</td>"));
    // The page is for people, claims.json keeps every digit.
    assert!(!html.contains("8.333333333333334"), "unrounded number on the page");
    assert!(std::fs::read_to_string(dir.join("claims.json")).unwrap().contains("8.333333333333334"));
    // Counts first, then the figures, then the table.
    let at = |s: &str| html.find(s).unwrap_or_else(|| panic!("{s} missing"));
    assert!(at("class=\"tally\"") < at("<figure") && at("<figure") < at("<h2 id=\"claims\">"));
}

/// A scenario of one's own (no preset has its name) gets every figure of a
/// run, and no claim reads it.
#[test]
fn report_of_a_custom_scenario_draws_the_figures_of_the_run() {
    let tmp = TempDir::new("report-custom");
    let toml = tmp.join("mine.toml");
    std::fs::write(
        &toml,
        "name = \"my own run\"\n[swarm]\nrobots = 30\nobjects = 40\n[run]\nsteps = 250\nrepeats = 2\n",
    )
    .unwrap();
    let (sim, rep) = (tmp.join("sim"), tmp.join("report"));
    let o = run(&["simulate", "--scenario", &toml, "--out", &sim]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["report", "--from", &sim, "--out", &rep]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = Path::new(&rep);
    assert_run_figures(dir, "my-own-run");
    let drawn = svgs(dir);
    assert_eq!(drawn.len(), RUN_FIGURES.len(), "{drawn:?}");
    assert!(stderr(&o).contains("5 figures"), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("no preset is named my own run"), "no warning for the custom run");
    assert!(html.contains("<h3 id=\"group-1\">Run my own run</h3>"));
    for r in claim_rows(dir) {
        let names = r["scenarios"].as_array().unwrap();
        assert!(!names.iter().any(|n| n == "my own run"), "{r}");
        if !names.is_empty() {
            assert_eq!(r["verdict"], "not_measured", "{r}");
        }
    }
}

#[test]
fn report_and_reproduce_refuse_bad_input() {
    let tmp = TempDir::new("report-bad");
    assert_bad_input(&run(&["report", "--from", &tmp.join("nope"), "--out", &tmp.join("r")]), "nope");
    std::fs::write(tmp.join("file"), "x").unwrap();
    assert_bad_input(&run(&["reproduce", "--quick", "--out", &tmp.join("file")]), "is a file");
    assert_eq!(run(&["reproduce"]).status.code(), Some(2));
    assert_eq!(run(&["report", "--out", &tmp.join("r")]).status.code(), Some(2));
    assert!(!Path::new(&tmp.join("r")).exists(), "a failed report leaves no output");
}

#[test]
fn snapshot_draws_a_step_frames_and_an_animation() {
    let tmp = TempDir::new("snapshot");
    let one = tmp.join("one.svg");
    let o = run(&["snapshot", "--preset", "baseline", "--steps", "60", "--step", "40", "--out", &one]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&one).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("step 40"), "{}", &svg[..200.min(svg.len())]);
    let frames = tmp.join("frames");
    let o = run(&["snapshot", "--preset", "baseline", "--steps", "60", "--every", "25", "--out", &frames]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        svgs(Path::new(&frames)),
        vec!["step-000000.svg", "step-000025.svg", "step-000050.svg", "step-000060.svg"]
    );
    let anim = tmp.join("anim.svg");
    let o = run(&[
        "snapshot",
        "--preset",
        "baseline",
        "--steps",
        "60",
        "--animate",
        "--every",
        "20",
        "--out",
        &anim,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&anim).unwrap();
    assert_eq!(svg.matches("<g class=\"frame\"").count(), 4);
    assert!(svg.contains("<animate"));
    // The frame at step 40 is the state `simulate` recorded at step 40.
    let sim = tmp.join("sim");
    let o = run(&["simulate", "--preset", "baseline", "--steps", "60", "--repeats", "1", "--out", &sim]);
    assert!(o.status.success());
    let runs = std::fs::read_to_string(Path::new(&sim).join("runs.csv")).unwrap();
    let row: Vec<&str> = runs.lines().find(|l| l.starts_with("0,40,")).unwrap().split(',').collect();
    let one_svg = std::fs::read_to_string(&one).unwrap();
    assert!(
        one_svg.contains(&format!("storing {};", row[3])),
        "n_storing {} not in the picture's subtitle",
        row[3]
    );
    assert_bad_input(
        &run(&["snapshot", "--preset", "baseline", "--steps", "60", "--step", "61", "--out", &one]),
        "--step 61",
    );
    assert_bad_input(&run(&["snapshot", "--preset", "baseline", "--every", "0", "--out", &one]), "--every 0");
}
