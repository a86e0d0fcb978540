//! Interrupted runs and `sweep --resume`: Ctrl-C (SIGINT) in the middle of
//! a run leaves the previous complete output or none, never a mix and never
//! a `.NAME.partial-*` staging folder; a resumed sweep reuses the points
//! already complete and ends with the same bytes as an uninterrupted one;
//! so does `reproduce --resume` with its finished runs.

use crate::common::*;
use std::path::Path;
use std::process::{Child, Output, Stdio};
use std::time::{Duration, Instant};

/// Entries of `dir` whose name starts with `prefix`.
fn entries_with_prefix(dir: &Path, prefix: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with(prefix))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

fn spawn(args: &[&str]) -> Child {
    forager().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("forager starts")
}

/// Waits until `ready()` holds (at most 60 s), then a little longer so the
/// run is inside its simulation, then sends SIGINT and collects the output.
fn interrupt_when(mut child: Child, ready: impl Fn() -> bool) -> Output {
    let deadline = Instant::now() + Duration::from_secs(60);
    while !ready() {
        if Instant::now() > deadline || child.try_wait().unwrap().is_some() {
            child.kill().ok();
            let o = child.wait_with_output().unwrap();
            panic!("the run never reached the point to interrupt; stderr: {}", stderr(&o));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(300));
    let sent = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    // An ignored signal would let the run go on for minutes: give it 30 s.
    let deadline = Instant::now() + Duration::from_secs(30);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().ok();
            panic!("the run ignored SIGINT");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

/// Every file under `dir` with its bytes, `summary.json` without its wall
/// time when `strip_time`.
fn tree(dir: &Path, strip_time: bool) -> Vec<(String, String)> {
    fn walk(dir: &Path, root: &Path, strip: bool, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, root, strip, out);
                continue;
            }
            let mut text = std::fs::read_to_string(&p).unwrap();
            if strip && p.file_name().unwrap() == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
                v.as_object_mut().unwrap().remove("performance");
                text = v.to_string();
            }
            out.push((p.strip_prefix(root).unwrap().display().to_string(), text));
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, strip_time, &mut out);
    out
}

const LONG: [&str; 8] =
    ["simulate", "--preset", "baseline", "--steps", "2000000", "--repeats", "2", "--jobs"];

#[test]
fn an_interrupted_simulate_leaves_no_output() {
    let dir = TempDir::new("int-none");
    let out = dir.join("X");
    let child = spawn(&[&LONG[..], &["1", "--out", &out]].concat());
    let o = interrupt_when(child, || !entries_with_prefix(dir.path(), ".X.partial-").is_empty());
    assert_eq!(o.status.code(), Some(130), "stderr: {}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    assert!(!Path::new(&out).exists(), "output left behind");
    assert_eq!(entries_with_prefix(dir.path(), ".X."), Vec::<String>::new());
}

#[test]
fn an_interrupted_simulate_keeps_the_previous_complete_output() {
    let dir = TempDir::new("int-prev");
    let out = dir.join("X");
    let o = run(&["simulate", "--preset", "baseline", "--steps", "50", "--repeats", "2", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = tree(Path::new(&out), false);
    let child = spawn(&[&LONG[..], &["2", "--out", &out]].concat());
    let o = interrupt_when(child, || !entries_with_prefix(dir.path(), ".X.partial-").is_empty());
    assert_eq!(o.status.code(), Some(130), "stderr: {}", stderr(&o));
    assert_eq!(tree(Path::new(&out), false), before, "the previous output changed");
    assert_eq!(entries_with_prefix(dir.path(), ".X."), Vec::<String>::new());
}

const SWEEP: [&str; 7] = ["sweep", "--preset", "baseline", "--repeats", "2", "--jobs", "1"];

#[test]
fn an_interrupted_sweep_leaves_no_output_and_a_resumed_one_keeps_its_finished_points() {
    let dir = TempDir::new("int-sweep");
    // Whole mode: nothing at all is left.
    let whole = dir.join("W");
    let child = spawn(&[&SWEEP[..], &["--vary", "run.steps=40,2000000", "--out", &whole]].concat());
    let o = interrupt_when(child, || !entries_with_prefix(dir.path(), ".W.partial-").is_empty());
    assert_eq!(o.status.code(), Some(130), "stderr: {}", stderr(&o));
    assert!(!Path::new(&whole).exists());
    assert_eq!(entries_with_prefix(dir.path(), ".W."), Vec::<String>::new());

    // Resume mode: p000 is finished and kept, p001 (interrupted) is not
    // there at all, and there is no sweep.json: a sweep in progress.
    let out = dir.join("X");
    let points = Path::new(&out).join("points");
    let child = spawn(&[&SWEEP[..], &["--vary", "run.steps=40,2000000", "--resume", "--out", &out]].concat());
    let o = interrupt_when(child, || !entries_with_prefix(&points, ".p001.partial-").is_empty());
    assert_eq!(o.status.code(), Some(130), "stderr: {}", stderr(&o));
    assert_eq!(entries_with_prefix(&points, ""), vec!["p000".to_string()]);
    assert!(!Path::new(&out).join("sweep.json").exists());
    let merge = run(&["merge", &out, "--out", &dir.join("M")]);
    assert_bad_input(&merge, "not a sweep output folder");

    // Resumed with a second point that is quick to run, the sweep ends with
    // the bytes of an uninterrupted sweep of the same grid, p000 reused.
    let grid = ["--vary", "run.steps=40,60"];
    let o = run(&[&SWEEP[..], &grid[..], &["--resume", "--out", &out]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 points reused, 1 run"), "{}", stderr(&o));
    // The reference runs on two threads: the bytes do not depend on --jobs.
    let reference = dir.join("R");
    let o = run(&[&SWEEP[..5], &["--jobs", "2"], &grid[..], &["--out", &reference]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(tree(Path::new(&out), true), tree(Path::new(&reference), true));
}

#[test]
fn resume_reuses_complete_points_and_reruns_broken_ones() {
    let dir = TempDir::new("resume");
    let out = dir.join("S");
    let sweep = |steps: &str, values: &str, resume: bool| -> Output {
        let vary = format!("swarm.storing_speed_factor={values}");
        let mut a: Vec<&str> = SWEEP.to_vec();
        a.extend(["--steps", steps, "--vary", &vary, "--out", &out]);
        if resume {
            a.push("--resume");
        }
        run(&a)
    };
    let o = sweep("60", "1,2,4", false);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = tree(Path::new(&out), false);
    let first_stripped = tree(Path::new(&out), true);
    // Everything complete: nothing runs, not a byte changes (wall times included).
    let o = sweep("60", "1,2,4", true);
    assert!(stderr(&o).contains("3 points reused, 0 run"), "{}", stderr(&o));
    assert_eq!(tree(Path::new(&out), false), first);
    // A truncated runs.csv and a missing transitions.csv make those points
    // incomplete: they run again, and the folder ends as it was.
    let p = Path::new(&out).join("points");
    let runs = std::fs::read_to_string(p.join("p001/runs.csv")).unwrap();
    std::fs::write(p.join("p001/runs.csv"), &runs[..runs.len() - 10]).unwrap();
    std::fs::remove_file(p.join("p002/transitions.csv")).unwrap();
    let o = sweep("60", "1,2,4", true);
    assert!(stderr(&o).contains("1 points reused, 2 run"), "{}", stderr(&o));
    assert_eq!(tree(Path::new(&out), true), first_stripped);
    // Another run length: no point is the one it would run, and the third
    // point of the old grid is removed, so the folder is one sweep.
    let o = sweep("61", "1,2", true);
    assert!(stderr(&o).contains("0 points reused, 2 run"), "{}", stderr(&o));
    assert_eq!(entries_with_prefix(&p, ""), vec!["p000".to_string(), "p001".to_string()]);
    let reference = dir.join("R");
    let o = run(&[
        &SWEEP[..],
        &["--steps", "61", "--vary", "swarm.storing_speed_factor=1,2", "--out", &reference],
    ]
    .concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(tree(Path::new(&out), true), tree(Path::new(&reference), true));
}

/// `reproduce --resume` interrupted after its first finished run: exit 130,
/// no staging folder left, only complete runs; resumed, it reuses them and
/// ends with the bytes of an uninterrupted reproduce.
#[test]
fn an_interrupted_reproduce_resume_keeps_its_finished_runs() {
    let dir = TempDir::new("int-reproduce");
    let out = dir.join("R");
    let runs = Path::new(&out).join("runs");
    let args = ["reproduce", "--quick", "--repeats", "20", "--jobs", "2", "--resume", "--out", &out];
    let child = spawn(&args);
    let o = interrupt_when(child, || entries_with_prefix(&runs, "").iter().any(|n| !n.starts_with('.')));
    assert_eq!(o.status.code(), Some(130), "stderr: {}", stderr(&o));
    let left = entries_with_prefix(&runs, "");
    assert!(left.iter().all(|n| !n.starts_with('.')), "staging left behind: {left:?}");
    assert!(!left.is_empty() && left.len() < 12, "{left:?}");
    assert!(!Path::new(&out).join("index.html").exists());
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("{} runs reused", left.len())), "{}", stderr(&o));
    let fresh = dir.join("F");
    let o = run(&["reproduce", "--quick", "--repeats", "20", "--out", &fresh]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(tree(Path::new(&out), true), tree(Path::new(&fresh), true));
}
