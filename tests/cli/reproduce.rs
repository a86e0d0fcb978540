//! `forager reproduce`, `forager report` and `forager snapshot`.

use crate::common::*;
use forager::claims::ids;
use std::collections::BTreeMap;
use std::path::Path;

const PAPER_FIGURES: [&str; 9] = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10"];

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
    for p in PRESETS {
        assert!(html.contains(&format!("<h3>{p}</h3>")), "scenario {p} missing from the page");
        for f in ["scenario.toml", "timeseries.csv", "runs.csv", "transitions.csv", "summary.json"] {
            assert!(dir.join("runs").join(p).join(f).is_file(), "runs/{p}/{f} missing");
        }
    }
    assert!(!html.contains("wall"), "the page must not carry the wall time");
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("claims.json")).unwrap()).unwrap();
    let rows = claims["claims"].as_array().unwrap();
    // The rows are the library's table, in order (issue 16: 70 rows).
    let in_file: Vec<&str> = rows.iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert_eq!(in_file, ids());
    assert_eq!(ids().len(), 70);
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
    for id in ids() {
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
    assert!(resume().contains("0 runs reused, 10 run"));
    // Lose a run and a figure, spoil a table: only the run is redone.
    std::fs::remove_dir_all(Path::new(&resumed).join("runs/baseline")).unwrap();
    std::fs::remove_file(Path::new(&resumed).join("fig3.svg")).unwrap();
    std::fs::write(Path::new(&resumed).join("claims.md"), "spoilt").unwrap();
    assert!(resume().contains("9 runs reused, 1 run"));
    let (a, b) = (tree(Path::new(&fresh)), tree(Path::new(&resumed)));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs between a fresh and a resumed reproduce");
    }
    // A run of another plan (--repeats 2) is not reused.
    let o = run(&["reproduce", "--quick", "--repeats", "2", "--resume", "--out", &resumed]);
    assert!(o.status.success() && stderr(&o).contains("0 runs reused, 10 run"), "{}", stderr(&o));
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
    for p in PRESETS {
        args.push("--from".into());
        args.push(runs.join(p).to_string_lossy().into_owned());
    }
    let rep = tmp.join("report");
    args.extend(["--out".into(), rep.clone()]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (Path::new(&out), Path::new(&rep));
    assert_eq!(svgs(a), svgs(b));
    for f in svgs(a) {
        assert!(std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(), "{f} differs");
    }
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
