//! `forager sweep` and `forager merge`.

use crate::common::*;
use std::path::Path;

fn files(dir: &Path, prefix: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, prefix, out);
        } else {
            let mut text = std::fs::read_to_string(&p).unwrap();
            if p.file_name().unwrap() == "summary.json" {
                // Wall time is the one part allowed to differ.
                let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
                v.as_object_mut().unwrap().remove("performance");
                text = v.to_string();
            }
            out.push((p.strip_prefix(prefix).unwrap().display().to_string(), text));
        }
    }
}

fn tree(dir: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    files(Path::new(dir), Path::new(dir), &mut out);
    out
}

const GRID: [&str; 8] = [
    "--preset",
    "baseline",
    "--vary",
    "arena.harvest_outer_radius=5,7,10",
    "--vary",
    "swarm.storing_speed_factor=1,2",
    "--repeats",
    "2",
];

/// Points run in parallel with their repeats: two threads give the very
/// files of one (wall time aside), one repeat per point included.
#[test]
fn a_sweep_is_the_same_on_one_thread_and_on_two() {
    let dir = TempDir::new("sweep-jobs");
    let out = |jobs: &str| {
        let o_dir = dir.join(&format!("jobs{jobs}"));
        let mut a = vec!["sweep"];
        a.extend_from_slice(&GRID[..6]);
        a.extend_from_slice(&["--repeats", "1", "--steps", "150", "--jobs", jobs, "--out", &o_dir]);
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        tree(&o_dir)
    };
    let (one, two) = (out("1"), out("2"));
    assert_eq!(one.len(), two.len());
    assert!(one.iter().any(|(name, _)| name.ends_with("timeseries.csv")));
    assert_eq!(one, two);
}

#[test]
fn merged_shards_equal_the_whole_sweep() {
    let dir = TempDir::new("sweep");
    let whole = dir.join("whole");
    let mut a = vec!["sweep"];
    a.extend_from_slice(&GRID);
    a.extend_from_slice(&["--steps", "200", "--out", &whole]);
    let o = run(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("whole/sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6);
    assert!(
        csv.starts_with("point,dir,arena.harvest_outer_radius,swarm.storing_speed_factor,n_storing_mean,")
    );
    let mut shards = Vec::new();
    for k in 1..=4 {
        let out = dir.join(&format!("shard{k}"));
        let shard = format!("{k}/4");
        let mut a = vec!["sweep"];
        a.extend_from_slice(&GRID);
        a.extend_from_slice(&["--steps", "200", "--shard", &shard, "--jobs", "1", "--out", &out]);
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        shards.push(out);
    }
    let merged = dir.join("merged");
    let mut a = vec!["merge"];
    // Any order.
    a.extend(shards.iter().rev().map(|s| s.as_str()));
    a.extend_from_slice(&["--out", &merged]);
    let o = run(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(tree(&whole), tree(&merged));
}

static ROBOTS_1_TO_3000: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    format!("swarm.robots={}", (1..=3000).map(|i| i.to_string()).collect::<Vec<_>>().join(","))
});
static OBJECTS_1_TO_3000: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    format!("swarm.objects={}", (1..=3000).map(|i| i.to_string()).collect::<Vec<_>>().join(","))
});

#[test]
fn sweep_and_merge_reject_bad_input() {
    let dir = TempDir::new("sweep-bad");
    let out = dir.join("out");
    let cases: &[(&[&str], &str)] = &[
        (
            &["sweep", "--preset", "baseline", "--vary", "arena.harvest_outer_radius=5,x"],
            "arena.harvest_outer_radius",
        ),
        (&["sweep", "--preset", "baseline", "--vary", "arena.harvest_outer_radius=5,,7"], "empty value"),
        (
            &["sweep", "--preset", "baseline", "--vary", "arena.harvest_radius=5"],
            "arena.harvest_outer_radius",
        ),
        (&["sweep", "--preset", "baseline", "--vary", "arena.harvest_outer_radius=2"], "p000"),
        (
            &["sweep", "--preset", "baseline", "--vary", "arena.harvest_outer_radius=5", "--shard", "3/2"],
            "--shard",
        ),
        (
            &["sweep", "--preset", "baseline", "--vary", "arena.harvest_outer_radius=5", "--shard", "0/2"],
            "--shard",
        ),
        (&["merge", "/no/such/sweep"], "not a sweep output folder"),
        // A repeated value would run one point twice.
        (&["sweep", "--preset", "baseline", "--vary", "swarm.robots=10,20,10"], "value `10` is given twice"),
        // Nine million points are refused before the grid is built.
        (
            &[
                "sweep",
                "--preset",
                "baseline",
                "--vary",
                ROBOTS_1_TO_3000.as_str(),
                "--vary",
                OBJECTS_1_TO_3000.as_str(),
            ],
            "3000 x 3000 = 9000000 points",
        ),
        // Within the point budget, the runs together are not.
        (
            &[
                "sweep",
                "--preset",
                "baseline",
                "--vary",
                "run.repeats=1000,1001,1002,1003,1004,1005,1006,1007,1008,1009,1010",
            ],
            "recorded steps",
        ),
        (
            &["sweep", "--preset", "baseline", "--vary", "swarm.robots=10", "--shard", "slurm"],
            "SLURM_ARRAY_TASK_ID",
        ),
        // One entry of a list: out of range, or of a key that is no list.
        (
            &["sweep", "--preset", "chain-3", "--vary", "arena.ring_radii.4=9,11"],
            "arena.ring_radii.4: entry 4 is out of range: arena.ring_radii has 4 entries here, 0..=3",
        ),
        (
            &["sweep", "--preset", "baseline", "--vary", "swarm.robots.1=3,4"],
            "swarm.robots.1: swarm.robots is not a list",
        ),
        (
            &["sweep", "--preset", "chain-3", "--vary", "swarm.task_speed_factors.3=2"],
            "swarm.task_speed_factors.3",
        ),
        (&["simulate", "--preset", "chain-3", "--set", "arena.ring_radii.9=9"], "arena.ring_radii.9"),
        (&["simulate", "--preset", "chain-3", "--set", "arena.ring_radii.2=8"], "arena.ring_radii.2"),
    ];
    for (args, needle) in cases {
        let mut a = args.to_vec();
        a.extend_from_slice(&["--out", &out]);
        assert_bad_input(&run(&a), needle);
        assert!(!Path::new(&out).exists(), "output left behind for {args:?}");
    }
}

/// Merging shards that miss points of the sweep is an error naming them
/// (`--allow-partial` merges what is there).
#[test]
fn merging_incomplete_shards_names_the_missing_points() {
    let dir = TempDir::new("sweep-partial");
    let mut shards = Vec::new();
    for k in 1..=2 {
        let out = dir.join(&format!("s{k}"));
        let shard = format!("{k}/3");
        let mut a = vec!["sweep"];
        a.extend_from_slice(&GRID[..6]);
        a.extend_from_slice(&["--repeats", "1", "--steps", "20", "--shard", &shard, "--out", &out]);
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        shards.push(out);
    }
    let merged = dir.join("merged");
    let o = run(&["merge", &shards[0], &shards[1], "--out", &merged]);
    assert_bad_input(&o, "p002, p005");
    assert!(!Path::new(&merged).exists());
    let o = run(&["merge", &shards[0], &shards[1], "--allow-partial", "--out", &merged]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(Path::new(&merged).join("sweep.csv")).unwrap().lines().count(), 1 + 4);
}

/// `--emit-slurm` writes the array job and the merge job and prints how to
/// submit them; nothing runs (the real cluster test is tests/slurm/run.sh).
#[test]
fn emit_slurm_writes_the_two_batch_scripts() {
    let dir = TempDir::new("sweep-emit");
    let job = dir.join("job");
    let mut a = vec!["sweep"];
    a.extend_from_slice(&GRID);
    a.extend_from_slice(&[
        "--steps",
        "50",
        "--jobs",
        "2",
        "--emit-slurm",
        &job,
        "--shards",
        "3",
        "--out",
        "merged",
    ]);
    let o = run(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.contains("sbatch --parsable") && printed.contains("--dependency=afterok:"), "{printed}");
    let sweep = std::fs::read_to_string(Path::new(&job).join("sweep.sbatch")).unwrap();
    assert!(
        sweep.contains("#SBATCH --array=1-3") && sweep.contains("--shard slurm --resume --jobs 2"),
        "{sweep}"
    );
    assert!(sweep.contains("--vary arena.harvest_outer_radius=5,7,10 --vary swarm.storing_speed_factor=1,2"));
    let merge = std::fs::read_to_string(Path::new(&job).join("merge.sbatch")).unwrap();
    assert!(merge.contains("shards/1") && merge.contains("shards/3") && merge.contains("merged"), "{merge}");
    assert!(!Path::new(&job).join("shards/1/sweep.json").exists());
}

/// An entry of a two-task list is the paper key it names: a sweep over
/// `arena.ring_radii.2` runs the points of one over
/// `arena.harvest_outer_radius`, and its surface predicts the same at
/// `--set arena.ring_radii.2=6` as the other's at the paper key.
#[test]
fn a_list_entry_of_the_paper_arena_sweeps_and_predicts_as_its_paper_key() {
    let dir = TempDir::new("sweep-entry");
    let sweep_and_predict = |name: &str, key: &str| {
        let out = dir.join(name);
        let vary = format!("{key}=5,7");
        let o = run(&[
            "sweep",
            "--preset",
            "baseline",
            "--vary",
            &vary,
            "--repeats",
            "2",
            "--steps",
            "200",
            "--out",
            &out,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let model = dir.join(&format!("{name}.json"));
        let o = run(&["calibrate", "--surface", "--from", &out, "--out", &model]);
        assert!(o.status.success(), "{}", stderr(&o));
        let set = format!("{key}=6");
        let o = run(&["predict", "--model", &model, "--set", &set]);
        assert!(o.status.success(), "{}", stderr(&o));
        let points: Vec<_> = tree(&out).into_iter().filter(|(f, _)| f.starts_with("points/")).collect();
        (points, std::fs::read_to_string(Path::new(&out).join("sweep.csv")).unwrap(), stdout(&o))
    };
    let (paper, paper_csv, paper_predict) = sweep_and_predict("paper", "arena.harvest_outer_radius");
    let (entry, entry_csv, entry_predict) = sweep_and_predict("entry", "arena.ring_radii.2");
    assert!(paper.iter().any(|(f, _)| f.ends_with("p001/timeseries.csv")));
    let unnamed = |t: Vec<(String, String)>| -> Vec<(String, String)> {
        t.into_iter().map(|(f, text)| (f, text.replace("baseline-p00", "point-"))).collect()
    };
    assert_eq!(unnamed(paper), unnamed(entry));
    assert_eq!(paper_csv.replace("arena.harvest_outer_radius", "arena.ring_radii.2"), entry_csv);
    assert_eq!(paper_predict, entry_predict);
}
