//! The bad-input table: every command is fed malformed TOML, unknown keys,
//! wrong types, NaN and inf, negative and zero sizes, values that would
//! exhaust memory, missing, unreadable and truncated input files and --out
//! paths that cannot be written. Each case must exit with status 2, print a
//! short message that names what is wrong, never panic, and leave no output
//! behind (no --out, no `.NAME.partial-*` staging folder, and an --out that
//! existed is untouched).
//!
//! Rows the command's owner has not fixed yet are listed in [`KNOWN`]: they
//! must still fail (so a fix is noticed and the row moved back), and the
//! report prints them.

use crate::common::*;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Rows known to be mishandled, for their owners to fix: (command, a piece
/// of the command line that picks the row out, what goes wrong).
const KNOWN: &[(&str, &str, &str)] = &[];

/// One row: a whole command line and a word the message must contain.
struct Case {
    args: Vec<String>,
    needle: String,
}

fn case(args: &[&str], needle: &str) -> Case {
    Case { args: args.iter().map(|a| a.to_string()).collect(), needle: needle.to_string() }
}

/// A snapshot of a path (missing, a file's bytes, or a folder's listing
/// with bytes) to show it was left alone.
fn snapshot(p: &Path) -> Option<BTreeMap<PathBuf, Vec<u8>>> {
    if !p.exists() {
        return None;
    }
    let mut out = BTreeMap::new();
    let mut stack = vec![p.to_path_buf()];
    while let Some(q) = stack.pop() {
        if q.is_dir() {
            out.insert(q.clone(), Vec::new());
            stack.extend(fs::read_dir(&q).unwrap().map(|e| e.unwrap().path()));
        } else {
            out.insert(q.clone(), fs::read(&q).unwrap_or_default());
        }
    }
    Some(out)
}

fn staging_leftovers(out: &Path) -> Vec<String> {
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let parent = out.parent().unwrap_or(Path::new("."));
    let prefix = format!(".{name}.partial-");
    fs::read_dir(parent)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with(&prefix))
                .collect()
        })
        .unwrap_or_default()
}

/// What is wrong with the reaction to a bad input, if anything: the exit
/// status must be 2, there must be no panic, and the message must mention
/// `needle` in at most three lines (clap's `Usage:`, `tip:` and `For more
/// information` lines aside).
fn verdict(o: &std::process::Output, needle: &str) -> Option<String> {
    let err = stderr(o);
    if err.contains("panicked") || o.status.code().is_none() {
        return Some("crashed".into());
    }
    if o.status.code() != Some(2) {
        return Some("not exit status 2".into());
    }
    if !err.contains(needle) {
        return Some(format!("message does not mention `{needle}`"));
    }
    let clap = ["Usage:", "tip:", "For more information"];
    let lines = err
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("warning:") && !clap.iter().any(|c| l.starts_with(c)))
        .count();
    (lines > 3).then(|| format!("message of {lines} lines"))
}

fn first_lines(text: &str) -> String {
    text.lines().take(3).collect::<Vec<_>>().join(" | ")
}

/// Runs every case; returns a line per failure.
fn check(cases: &[Case]) -> Vec<String> {
    let mut failures = Vec::new();
    for c in cases {
        let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
        let out = args.iter().position(|a| *a == "--out").and_then(|i| args.get(i + 1)).map(PathBuf::from);
        let before = out.as_deref().map(snapshot);
        let o = run(&args);
        let mut why = verdict(&o, &c.needle)
            .map(|w| format!("{w}; exit {:?}, stderr: {}", o.status.code(), first_lines(&stderr(&o))));
        if let (Some(out), Some(before)) = (&out, before) {
            if snapshot(out) != before {
                why.get_or_insert_with(|| format!("--out {} changed", out.display()));
            }
            let left = staging_leftovers(out);
            if !left.is_empty() {
                why.get_or_insert_with(|| format!("staging left behind: {left:?}"));
            }
        }
        let line = c.args.join(" ");
        let known = KNOWN.iter().any(|(cmd, piece, _)| args.first() == Some(cmd) && line.contains(piece));
        match (why, known) {
            (Some(why), false) => failures.push(format!("{:?} (needle `{}`): {why}", c.args, c.needle)),
            (None, true) => {
                failures.push(format!("{:?} now passes: remove it from KNOWN", c.args));
            }
            _ => {}
        }
    }
    failures
}

fn assert_all(cases: Vec<Case>, at_least: usize) {
    assert!(cases.len() >= at_least, "only {} cases", cases.len());
    let failures = check(&cases);
    assert!(
        failures.is_empty(),
        "{} of {} bad inputs mishandled:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// Scenario files that must be refused, with the word the message needs.
const BAD_SCENARIOS: &[(&str, &str, &str)] = &[
    ("malformed", "[swarm\nrobots = ", "malformed.toml"),
    ("unknown-key", "[swarm]\nspeeed = 0.1\n", "swarm.speed"),
    ("unknown-table", "[swarmm]\nrobots = 3\n", "did you mean `swarm`"),
    ("wrong-type", "[swarm]\nrobots = \"many\"\n", "swarm.robots"),
    ("float-count", "[swarm]\nrobots = 1e12\n", "swarm.robots"),
    ("nan", "[swarm]\nnoise = nan\n", "swarm.noise"),
    ("inf", "[swarm]\nspeed = inf\n", "swarm.speed"),
    ("negative", "[arena]\nnest_radius = -1.0\n", "arena.nest_radius"),
    ("zero-robots", "[swarm]\nrobots = 0\n", "swarm.robots"),
    ("zero-objects", "[swarm]\nobjects = 0\n", "swarm.objects"),
    ("huge-robots", "[swarm]\nrobots = 1000000000000\n", "swarm.robots"),
    ("huge-steps", "[run]\nsteps = 1000000000000\n", "run.steps"),
    ("zero-repeats", "[run]\nrepeats = 0\n", "run.repeats"),
    ("huge-arena", "[arena]\nharvest_outer_radius = 99999.0\n", "arena.harvest_outer_radius"),
    ("nest-outside-cache", "[arena]\nnest_radius = 3.5\n", "arena.cache_outer_radius"),
    ("cache-outside-harvest", "[arena]\ncache_outer_radius = 6.0\n", "arena.cache_outer_radius"),
    ("theta-order", "[policy]\ntheta_min = 60.0\n", "policy.theta_min"),
    ("tau-zero", "[policy]\ntau = 0.0\n", "policy.tau"),
    ("noise-one", "[swarm]\nnoise = 1.0\n", "swarm.noise"),
    ("event-late", "[[events]]\nstep = 999999\naction = \"kidnap\"\ntask = \"storing\"\n", "events[0].step"),
    ("event-task", "[[events]]\nstep = 5\naction = \"kidnap\"\ntask = \"storign\"\n", "events[0].task"),
    ("event-action", "[[events]]\nstep = 5\naction = \"kidnapp\"\ntask = \"storing\"\n", "events[0].action"),
    ("duplicate-key", "[swarm]\nrobots = 5\nrobots = 6\n", "duplicate key"),
    ("duplicate-table", "[run]\nsteps = 5\n[run]\nseed = 2\n", "duplicate"),
    ("control-name", "name = \"bell\\u0007\"\n", "name"),
    ("ring-radii-order", "[arena]\nring_radii = [1.0, 5.0, 3.0, 7.0]\n", "arena.ring_radii"),
    ("ring-radii-short", "[arena]\nring_radii = [1.0, 3.0]\n", "arena.ring_radii"),
    ("ring-radii-many", "[arena]\nring_radii = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n", "arena.ring_radii"),
    (
        "arena-two-forms",
        "[arena]\nring_radii = [1.0, 3.0, 5.0, 7.0]\ncache_outer_radius = 3.0\n",
        "arena.ring_radii and arena.cache_outer_radius",
    ),
    (
        "speed-factors-length",
        "[arena]\nring_radii = [1.0, 3.0, 5.0, 7.0]\n[swarm]\ntask_speed_factors = [1.0, 1.0]\n",
        "swarm.task_speed_factors",
    ),
];

/// The scenario rows for a command that takes (--preset | --scenario),
/// --set and the run flags; `tail` completes the command line.
fn scenario_cases(dir: &TempDir, cmd: &[&str], tail: &[&str]) -> Vec<Case> {
    let mut cases = Vec::new();
    let line = |extra: &[&str]| -> Vec<String> {
        cmd.iter().chain(extra).chain(tail).map(|a| a.to_string()).collect()
    };
    for (name, text, needle) in BAD_SCENARIOS {
        let path = dir.join(&format!("{name}.toml"));
        fs::write(&path, text).unwrap();
        cases.push(Case { args: line(&["--scenario", &path]), needle: needle.to_string() });
    }
    let bytes = dir.join("latin1.toml");
    fs::write(&bytes, b"name = \"caf\xe9\"\n").unwrap();
    let folder = dir.join("a-folder.toml");
    fs::create_dir_all(&folder).unwrap();
    let dangling = dir.join("dangling.toml");
    #[cfg(unix)]
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).ok();
    let rows: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--scenario", &bytes], "latin1.toml"),
        (vec!["--scenario", "/no/such/scenario.toml"], "/no/such/scenario.toml"),
        (vec!["--scenario", &folder], "a-folder.toml"),
        #[cfg(unix)]
        (vec!["--scenario", &dangling], "dangling.toml"),
        (vec!["--preset", "nope"], "nope"),
        (vec!["--preset", "baseline", "--scenario", &bytes], "--scenario"),
        (vec!["--preset", "baseline", "--set", "swarm.robtos=3"], "swarm.robots"),
        (vec!["--preset", "baseline", "--set", "swarm.robots"], "--set"),
        (vec!["--preset", "baseline", "--set", "robots=3"], "section.key"),
        (vec!["--preset", "baseline", "--set", "policy.kind=thresold"], "policy.kind"),
        (vec!["--preset", "baseline", "--set", "swarm.robots=nan"], "swarm.robots"),
        (vec!["--preset", "baseline", "--set", "swarm.noise=inf"], "swarm.noise"),
        (vec!["--preset", "baseline", "--set", "swarm.robots=1000000000000"], "swarm.robots"),
        (vec!["--preset", "baseline", "--set", "swarm.robots=5\n6"], "swarm.robots"),
        (
            vec!["--preset", "baseline", "--set", "arena.harvest_outer_radius=1e5"],
            "arena.harvest_outer_radius",
        ),
        (
            vec!["--preset", "chain-3", "--set", "arena.nest_radius=0.5"],
            "arena.ring_radii and arena.nest_radius",
        ),
        (vec!["--preset", "chain-3", "--set", "arena.ring_radii=[1, 3, 3, 7]"], "arena.ring_radii"),
        (
            vec!["--preset", "chain-4", "--set", "swarm.task_speed_factors=[1, 2, 1]"],
            "swarm.task_speed_factors",
        ),
        (vec!["--preset", "baseline", "--steps", "0"], "run.steps"),
        (vec!["--preset", "baseline", "--repeats", "0"], "run.repeats"),
        (vec!["--preset", "baseline", "--steps", "1000000000"], "run.steps"),
        (vec!["--preset", "baseline", "--seed", "-1"], "'-1'"),
        (vec!["--preset", "baseline", "--repeats", "many"], "--repeats"),
    ];
    for (extra, needle) in rows {
        cases.push(Case { args: line(&extra), needle: needle.to_string() });
    }
    cases
}

/// The --out rows: a file where a folder is wanted, a folder below a file,
/// and somebody's folder that is not a forager output.
fn out_cases(dir: &TempDir, head: &[&str], folder_out: bool) -> Vec<Case> {
    let file = dir.join("a-file");
    fs::write(&file, "not a folder").unwrap();
    let foreign = dir.join("someones-folder");
    fs::create_dir_all(&foreign).unwrap();
    fs::write(Path::new(&foreign).join("thesis.tex"), "keep me").unwrap();
    let below = format!("{file}/out");
    let line =
        |out: &str| -> Vec<String> { head.iter().chain(&["--out", out]).map(|a| a.to_string()).collect() };
    let mut cases = vec![Case { args: line(&below), needle: "a-file".into() }];
    if folder_out {
        cases.push(Case { args: line(&file), needle: "is a file".into() });
        cases.push(Case { args: line(&foreign), needle: "not a forager output".into() });
    } else {
        cases.push(Case { args: line(&foreign), needle: "is a folder".into() });
    }
    cases
}

/// A small but complete simulate output, and broken copies of it.
struct SimFixture {
    good: String,
    broken: Vec<(String, &'static str)>,
}

fn sim_fixture(dir: &TempDir) -> SimFixture {
    let good = dir.join("sim");
    let o = run(&["simulate", "--preset", "baseline", "--steps", "40", "--repeats", "2", "--out", &good]);
    assert!(o.status.success(), "{}", stderr(&o));
    let copy = |name: &str, edit: &dyn Fn(&Path)| -> String {
        let to = dir.join(name);
        fs::create_dir_all(&to).unwrap();
        for e in fs::read_dir(&good).unwrap() {
            let e = e.unwrap();
            fs::copy(e.path(), Path::new(&to).join(e.file_name())).unwrap();
        }
        edit(Path::new(&to));
        to
    };
    let truncate = |file: &'static str| {
        move |d: &Path| {
            let p = d.join(file);
            let text = fs::read_to_string(&p).unwrap();
            fs::write(&p, &text[..text.len() * 2 / 3]).unwrap();
        }
    };
    let replace =
        |file: &'static str, text: &'static str| move |d: &Path| fs::write(d.join(file), text).unwrap();
    let broken = vec![
        (copy("sim-truncated-runs", &truncate("runs.csv")), "runs.csv"),
        (copy("sim-truncated-timeseries", &truncate("timeseries.csv")), "timeseries.csv"),
        (copy("sim-truncated-transitions", &truncate("transitions.csv")), "transitions.csv"),
        (copy("sim-truncated-summary", &truncate("summary.json")), "summary.json"),
        (copy("sim-garbage-runs", &replace("runs.csv", "\u{0}\u{1}garbage\n,,,\n")), "runs.csv"),
        (
            copy(
                "sim-nan-runs",
                &replace(
                    "runs.csv",
                    "repeat,step,n_harvesting,n_storing,cache_objects,task_changes,nest_deliveries\n0,0,nan,0,0,0,0\n",
                ),
            ),
            "runs.csv",
        ),
        (copy("sim-no-transitions", &|d: &Path| fs::remove_file(d.join("transitions.csv")).unwrap()), "transitions.csv"),
        (copy("sim-bad-scenario", &replace("scenario.toml", "[swarm\n")), "scenario.toml"),
        (copy("sim-empty", &|d: &Path| {
            for e in fs::read_dir(d).unwrap() {
                fs::remove_file(e.unwrap().path()).unwrap();
            }
        }), "sim-empty"),
    ];
    SimFixture { good, broken }
}

/// Folders given to --from that are not simulate outputs at all.
fn missing_inputs(dir: &TempDir) -> Vec<(String, &'static str)> {
    let file = dir.join("plain-file");
    fs::write(&file, "x").unwrap();
    let mut v = vec![("/no/such/folder".to_string(), "/no/such/folder"), (file, "plain-file")];
    #[cfg(unix)]
    {
        let dangling = dir.join("dangling-folder");
        std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).ok();
        v.push((dangling, "dangling-folder"));
    }
    v
}

#[test]
fn simulate_refuses_bad_input() {
    let dir = TempDir::new("bad-simulate");
    let out = dir.join("out");
    let mut cases = scenario_cases(&dir, &["simulate"], &["--out", &out]);
    cases.extend(out_cases(
        &dir,
        &["simulate", "--preset", "baseline", "--steps", "5", "--repeats", "1"],
        true,
    ));
    cases.push(case(&["simulate", "--preset", "baseline", "--jobs", "x", "--out", &out], "--jobs"));
    cases.push(case(&["simulate", "--preset", "baseline"], "--out"));
    assert_all(cases, 30);
}

#[test]
fn sweep_and_merge_refuse_bad_input() {
    let dir = TempDir::new("bad-sweep");
    let out = dir.join("out");
    let vary = ["--vary", "swarm.storing_speed_factor=1,2"];
    let mut cases = scenario_cases(&dir, &["sweep"], &[&vary[..], &["--out", &out]].concat());
    let base = ["sweep", "--preset", "baseline", "--steps", "30", "--repeats", "1"];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).chain(&["--out", &out]).map(|a| a.to_string()).collect()
    };
    let rows: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--vary", "swarm.storing_speed_factor"], "--vary"),
        (vec!["--vary", "swarm.storing_speed_factor=1,,2"], "empty value"),
        (vec!["--vary", "swarm.storing_speed_factr=1,2"], "swarm.storing_speed_factor"),
        (vec!["--vary", "swarm.storing_speed_factor=1,fast"], "swarm.storing_speed_factor"),
        (vec!["--vary", "swarm.noise=0.1,nan"], "swarm.noise"),
        (vec!["--vary", "arena.harvest_outer_radius=5,2"], "p001"),
        (vec!["--vary", "swarm.robots=50,1000000000000"], "swarm.robots"),
        (vec!["--vary", "swarm.noise=0.1", "--shard", "0/2"], "--shard"),
        (vec!["--vary", "swarm.noise=0.1", "--shard", "3/2"], "--shard"),
        (vec!["--vary", "swarm.noise=0.1", "--shard", "1/0"], "--shard"),
        (vec!["--vary", "swarm.noise=0.1", "--shard", "a/b"], "--shard"),
    ];
    for (extra, needle) in rows {
        cases.push(Case { args: with(&extra), needle: needle.into() });
    }
    cases.extend(out_cases(&dir, &[&base[..], &vary[..]].concat(), true));
    // --resume continues a sweep, never another command's output.
    let sim = dir.join("a-simulate-output");
    assert!(run(&["simulate", "--preset", "baseline", "--steps", "5", "--repeats", "1", "--out", &sim])
        .status
        .success());
    let resume: Vec<&str> = [&base[..], &vary[..], &["--resume", "--out", &sim]].concat();
    cases.push(case(&resume, "not a sweep output folder"));

    // merge: folders that are not (complete, matching) sweep outputs.
    let sweep = dir.join("sweep");
    let o = run(&[&base[..], &vary[..], &["--out", &sweep]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let other = dir.join("other-sweep");
    let o = run(&[&base[..], &["--vary", "swarm.noise=0.1", "--out", &other]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let broken = |name: &str, file: &str, text: &str| -> String {
        let to = dir.join(name);
        copy_tree(Path::new(&sweep), Path::new(&to));
        fs::write(Path::new(&to).join(file), text).unwrap();
        to
    };
    let csv = fs::read_to_string(Path::new(&sweep).join("sweep.csv")).unwrap();
    let truncated_csv = broken("sweep-truncated-csv", "sweep.csv", &csv[..csv.len() - 20]);
    let mut lines: Vec<&str> = csv.lines().collect();
    let far = lines[1].replacen("0,p000", "999,p999", 1);
    lines[1] = &far;
    let bad_index = broken("sweep-bad-index", "sweep.csv", &(lines.join("\n") + "\n"));
    let json = fs::read_to_string(Path::new(&sweep).join("sweep.json")).unwrap();
    let truncated_json = broken("sweep-truncated-json", "sweep.json", &json[..json.len() / 2]);
    let merged = dir.join("merged");
    for (dirs, needle) in [
        (vec!["/no/such/sweep".to_string()], "/no/such/sweep"),
        (vec![sim.clone()], "not a sweep output folder"),
        (vec![truncated_json], "sweep.json"),
        (vec![truncated_csv], "sweep.csv"),
        (vec![bad_index], "999"),
        (vec![sweep.clone(), other], "different sweep"),
        (vec![sweep.clone(), sweep.clone()], "more than one"),
    ] {
        let mut args = vec!["merge".to_string()];
        args.extend(dirs);
        args.extend(["--out".to_string(), merged.clone()]);
        cases.push(Case { args, needle: needle.into() });
    }
    cases.extend(out_cases(&dir, &["merge", &sweep], true));
    assert_all(cases, 30);
}

fn copy_tree(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &target);
        } else {
            fs::copy(e.path(), target).unwrap();
        }
    }
}

#[test]
fn snapshot_refuses_bad_input() {
    let dir = TempDir::new("bad-snapshot");
    let out = dir.join("out.svg");
    let mut cases = scenario_cases(&dir, &["snapshot"], &["--out", &out]);
    let base = ["snapshot", "--preset", "baseline", "--steps", "20", "--repeats", "1"];
    let with = |extra: &[&str], out: &str| -> Vec<String> {
        base.iter().chain(extra).chain(&["--out", out]).map(|a| a.to_string()).collect()
    };
    let frames = dir.join("frames");
    for (extra, needle, o) in [
        (vec!["--step", "21"], "--step", &out),
        (vec!["--repeat", "1"], "--repeat", &out),
        (vec!["--every", "0"], "--every", &frames),
        (vec!["--animate", "--frame-seconds", "nan"], "--frame-seconds", &out),
        (vec!["--animate", "--frame-seconds", "-1"], "'-1'", &out),
        (vec!["--size", "0"], "--size", &out),
        (vec!["--size", "4000000000"], "--size", &out),
    ] {
        cases.push(Case { args: with(&extra, o), needle: needle.into() });
    }
    cases.extend(out_cases(&dir, &base, false));
    assert_all(cases, 30);
}

#[test]
fn calibrate_refuses_bad_input() {
    let dir = TempDir::new("bad-calibrate");
    let out = dir.join("out");
    let sim = sim_fixture(&dir);
    let mut cases = Vec::new();
    for (from, needle) in sim.broken.iter().map(|(d, n)| (d.clone(), *n)).chain(missing_inputs(&dir)) {
        if needle == "timeseries.csv" {
            continue; // calibrate reads scenario.toml, runs.csv, transitions.csv and summary.json
        }
        cases.push(case(&["calibrate", "--from", &from, "--out", &out], needle));
    }
    let good = sim.good.as_str();
    for (extra, needle) in [
        (vec!["--detailed-balance", "--xbar", "junk"], "--xbar"),
        (vec!["--detailed-balance", "--xbar", "nan,0.5"], "--xbar"),
        (vec!["--detailed-balance", "--xbar", "0.5,0.6"], "--xbar"),
        (vec!["--detailed-balance", "--xbar", "1.5,-0.5"], "--xbar"),
        (vec!["--detailed-balance", "--xbar", "0.2,0.3,0.5"], "--xbar"),
        (vec!["--window", "0"], "--window"),
        (vec!["--steady-from", "1000000"], "--steady-from"),
        (vec!["--bootstrap", "1000000000000"], "--bootstrap"),
        (vec!["--time-model", "implicit"], "--time-model"),
        (vec!["--surface"], "sweep"),
    ] {
        let mut args = vec!["calibrate", "--from", good];
        args.extend(extra);
        args.extend(["--out", &out]);
        cases.push(case(&args, needle));
    }
    cases.extend(out_cases(&dir, &["calibrate", "--from", good], true));
    assert_all(cases, 20);
}

#[test]
fn macro_refuses_bad_input() {
    let dir = TempDir::new("bad-macro");
    let out = dir.join("out");
    let sim = sim_fixture(&dir);
    let mut cases = Vec::new();
    let k = ["--x0", "1,0", "--t-end", "10"];
    let with_k = |kk: &str, extra: &[&str]| -> Vec<String> {
        ["macro", "--k", kk].iter().chain(extra).chain(&["--out", &out]).map(|a| a.to_string()).collect()
    };
    for (kk, extra, needle) in [
        ("junk", &k[..], "--k"),
        ("1,2;3", &k[..], "--k"),
        ("nan,0;0,0", &k[..], "--k"),
        ("-0.3,inf;0.3,-0.2", &k[..], "--k"),
        ("0.3,0.2;-0.3,-0.2", &k[..], "--k"),
        ("-0.3,0.2;0.1,-0.2", &k[..], "--k"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "0.5", "--t-end", "10"][..], "--x0"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "0.7,0.7", "--t-end", "10"][..], "--x0"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "nan,1", "--t-end", "10"][..], "--x0"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1.5,-0.5", "--t-end", "10"][..], "--x0"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "0"][..], "--t-end"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "-1"][..], "--t-end"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "nan"][..], "--t-end"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "inf"][..], "--t-end"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "10", "--dt", "0"][..], "--dt"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "1e300", "--dt", "1e-300"][..], "--dt"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "10", "--target", "0,1"][..], "--target"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "10", "--epsilon", "nan"][..], "--epsilon"),
        ("-0.3,0.2;0.3,-0.2", &["--x0", "1,0", "--t-end", "10", "--tolerance", "junk"][..], "--tolerance"),
    ] {
        cases.push(Case { args: with_k(kk, extra), needle: needle.into() });
    }
    let write = |name: &str, text: &str| -> String {
        let p = dir.join(name);
        fs::write(&p, text).unwrap();
        p
    };
    for (path, needle) in [
        (write("empty.json", ""), "empty.json"),
        (
            write("truncated.json", "{\"tasks\": [\"harvesting\", \"storing\"], \"K\": [[-0.1, 0."),
            "truncated.json",
        ),
        (write("no-k.json", "{\"tasks\": [\"harvesting\", \"storing\"]}"), "no-k.json"),
        (
            write("ragged-k.json", "{\"tasks\": [\"harvesting\", \"storing\"], \"K\": [[-0.1, 0.2], [0.1]]}"),
            "ragged-k.json",
        ),
        (
            write(
                "null-k.json",
                "{\"tasks\": [\"harvesting\", \"storing\"], \"K\": [[null, 0.2], [0.1, -0.2]]}",
            ),
            "null-k.json",
        ),
        ("/no/such/rates.json".to_string(), "/no/such/rates.json"),
        (dir.join(""), "bad-macro"),
    ] {
        cases.push(case(&["macro", "--rates", &path, "--x0", "1,0", "--t-end", "10", "--out", &out], needle));
    }
    for (from, needle) in sim.broken.iter().map(|(d, n)| (d.clone(), *n)).chain(missing_inputs(&dir)) {
        if needle == "transitions.csv" || needle == "runs.csv" {
            continue; // --from reads timeseries.csv, summary.json and scenario.toml only
        }
        cases.push(case(&["macro", "--from", &from, "--out", &out], needle));
    }
    cases.push(case(&["macro", "--from", &sim.good, "--window", "0", "--out", &out], "--window"));
    cases.push(case(&["macro", "--from", &sim.good, "--x0", "1,0", "--out", &out], "--x0"));
    cases.extend(out_cases(
        &dir,
        &["macro", "--k", "-0.3,0.2;0.3,-0.2", "--x0", "1,0", "--t-end", "10"],
        true,
    ));
    assert_all(cases, 30);
}

#[test]
fn predict_report_reproduce_bench_and_presets_refuse_bad_input() {
    let dir = TempDir::new("bad-others");
    let out = dir.join("out");
    let sim = sim_fixture(&dir);
    let write = |name: &str, text: &str| -> String {
        let p = dir.join(name);
        fs::write(&p, text).unwrap();
        p
    };
    let mut cases = Vec::new();
    for (model, needle) in [
        ("/no/such/model.json".to_string(), "/no/such/model.json"),
        (write("empty-model.json", ""), "empty-model.json"),
        (write("truncated-model.json", "{\"kind\": \"forager-rate-sur"), "truncated-model.json"),
        (write("other-kind.json", "{\"kind\": \"something-else\"}"), "other-kind.json"),
        (dir.join(""), "bad-others"),
    ] {
        cases.push(case(&["predict", "--model", &model], needle));
    }
    for (from, needle) in sim.broken.iter().map(|(d, n)| (d.clone(), *n)).chain(missing_inputs(&dir)) {
        cases.push(case(&["report", "--from", &from, "--out", &out], needle));
    }
    cases.push(case(&["report", "--from", &sim.good, "--from", &sim.good, "--out", &out], "already given"));
    cases.extend(out_cases(&dir, &["report", "--from", &sim.good], true));
    for (extra, needle) in [
        (vec!["--repeats", "0"], "run.repeats"),
        (vec!["--repeats", "1000000000"], "run.repeats"),
        (vec!["--jobs", "-1"], "'-1'"),
    ] {
        let mut args = vec!["reproduce", "--quick"];
        args.extend(extra);
        args.extend(["--out", &out]);
        cases.push(case(&args, needle));
    }
    cases.extend(out_cases(&dir, &["reproduce", "--quick"], true));
    for (args, needle) in [
        (vec!["bench", "--robots", "0"], "robots"),
        (vec!["bench", "--robots", "1000000000000"], "robots"),
        (vec!["bench", "--steps", "0"], "--steps"),
        (vec!["bench", "--preset", "nope"], "nope"),
        (vec!["bench", "--preset", "chain-3", "--steps", "1000000000000"], "steps"),
        (vec!["bench", "--steps", "1000000000000"], "steps"),
        (vec!["presets", "--show", "nope"], "nope"),
        (vec!["simulat"], "simulate"),
        (vec!["simulate", "--preset", "baseline", "--out", &out, "--frobnicate"], "--frobnicate"),
    ] {
        cases.push(case(&args, needle));
    }
    assert_all(cases, 30);
}
