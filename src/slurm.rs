//! Sweeps on a Slurm cluster: a shard from the array job's environment, and
//! the two batch scripts that run a sweep as an array job and merge it.
//!
//! `forager sweep ... --emit-slurm DIR --shards N` writes
//! - `DIR/sweep.sbatch`: an array job of N tasks (`--array=1-N`), each
//!   running `forager sweep ... --shard slurm --resume --out DIR/shards/K`
//!   (K = the task's place in the array), requeueable: a requeued or
//!   restarted task resumes its shard;
//! - `DIR/merge.sbatch`: `forager merge DIR/shards/1 ... DIR/shards/N --out OUT`,
//!   submitted with `--dependency=afterok:<array job id>`.
//!
//! Logs go to `DIR/logs/` (one file per task).

use crate::error::{bad_input, Context, Result};
use crate::sweep::parse_shard;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The environment variables `--shard slurm` reads.
pub const ARRAY_VARIABLES: [&str; 4] =
    ["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MAX"];

/// The shard `K/N` of this array task: K = `SLURM_ARRAY_TASK_ID` -
/// `SLURM_ARRAY_TASK_MIN` + 1, N = `SLURM_ARRAY_TASK_COUNT` (or `_MAX` -
/// `_MIN` + 1). `var` reads a variable (the process environment in the CLI).
pub fn shard_from_env(var: impl Fn(&str) -> Option<String>) -> Result<String> {
    let outside = || {
        bad_input(format!(
            "--shard slurm: not inside a Slurm array job ({} and {} or {} must be set)",
            ARRAY_VARIABLES[0], ARRAY_VARIABLES[2], ARRAY_VARIABLES[3]
        ))
    };
    let number = |name: &str| -> Result<Option<u64>> {
        match var(name) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<u64>()
                .map(Some)
                .map_err(|_| bad_input(format!("--shard slurm: {name} = `{v}` is not a whole number"))),
        }
    };
    let id = number(ARRAY_VARIABLES[0])?.ok_or_else(outside)?;
    let min = number(ARRAY_VARIABLES[1])?.unwrap_or(1);
    let count = match (number(ARRAY_VARIABLES[2])?, number(ARRAY_VARIABLES[3])?) {
        (Some(c), _) => c,
        (None, Some(max)) if max >= min => max - min + 1,
        _ => return Err(outside()),
    };
    if id < min {
        return Err(bad_input(format!(
            "--shard slurm: {} = {id} is below {} = {min}",
            ARRAY_VARIABLES[0], ARRAY_VARIABLES[1]
        )));
    }
    let shard = format!("{}/{count}", id - min + 1);
    parse_shard(&shard).map_err(|_| {
        bad_input(format!(
            "--shard slurm: task {id} of an array of {count} from {min} is not a shard K/N with 1 <= K <= N"
        ))
    })?;
    Ok(shard)
}

/// An array job to emit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArrayJob {
    /// The `forager` binary the tasks run (an absolute path).
    pub forager: PathBuf,
    /// The sweep's own arguments (scenario, `--vary`, ...), without
    /// `--shard`, `--resume`, `--jobs` and `--out`.
    pub sweep_args: Vec<String>,
    /// Shards (array tasks).
    pub shards: usize,
    /// CPUs per task (and the sweep's `--jobs`).
    pub cpus_per_task: usize,
    /// Where the merged sweep goes.
    pub out: PathBuf,
}

/// What [`emit`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Emitted {
    /// `DIR/sweep.sbatch`.
    pub sweep: PathBuf,
    /// `DIR/merge.sbatch`.
    pub merge: PathBuf,
    /// The two lines that submit them (the second waits for the first).
    pub submit: [String; 2],
}

/// Most shards of one array job (Slurm's own default `MaxArraySize` is 1001).
pub const MAX_SHARDS: usize = 1000;

/// A word for `sh`, single-quoted unless it is plainly safe.
pub fn shell_word(w: &str) -> String {
    let safe = !w.is_empty() && w.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=,:@%+".contains(c));
    if safe {
        w.to_string()
    } else {
        format!("'{}'", w.replace('\'', "'\\''"))
    }
}

fn absolute(p: &Path) -> Result<PathBuf> {
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    Ok(std::env::current_dir().context("reading the current folder")?.join(p))
}

/// Writes `dir/sweep.sbatch` and `dir/merge.sbatch` for `job` (see the module docs).
pub fn emit(dir: &Path, job: &ArrayJob) -> Result<Emitted> {
    if job.shards == 0 || job.shards > MAX_SHARDS {
        return Err(bad_input(format!("--shards {}: must be in 1..={MAX_SHARDS}", job.shards)));
    }
    if job.cpus_per_task == 0 {
        return Err(bad_input("--jobs 0 with --emit-slurm: give the CPUs per task, e.g. --jobs 2"));
    }
    let dir = absolute(dir)?;
    if dir.is_file() {
        return Err(bad_input(format!("--emit-slurm {}: is a file; expected a folder", dir.display())));
    }
    let out = absolute(&job.out)?;
    let shards = dir.join("shards");
    let logs = dir.join("logs");
    for d in [&dir, &logs, &shards] {
        std::fs::create_dir_all(d).map_err(|e| {
            bad_input(format!("--emit-slurm {}: cannot create {}: {e}", dir.display(), d.display()))
        })?;
    }
    let forager = shell_word(&job.forager.display().to_string());
    let w = |p: &Path| shell_word(&p.display().to_string());
    let mut sweep = String::from("#!/bin/sh\n");
    let _ = writeln!(sweep, "# forager sweep as a Slurm array job: task K runs shard K of {}.", job.shards);
    let _ = writeln!(sweep, "# A requeued or restarted task resumes its shard (--resume).");
    let _ = writeln!(sweep, "#SBATCH --job-name=forager-sweep");
    let _ = writeln!(sweep, "#SBATCH --array=1-{}", job.shards);
    let _ = writeln!(sweep, "#SBATCH --cpus-per-task={}", job.cpus_per_task);
    let _ = writeln!(sweep, "#SBATCH --output={}", w(&logs.join("sweep-%A_%a.out")));
    let _ = writeln!(sweep, "#SBATCH --error={}", w(&logs.join("sweep-%A_%a.err")));
    let _ = writeln!(sweep, "#SBATCH --requeue");
    let _ = writeln!(sweep, "set -e");
    let args: Vec<String> = job.sweep_args.iter().map(|a| shell_word(a)).collect();
    let _ = writeln!(
        sweep,
        "exec {forager} sweep {} --shard slurm --resume --jobs {} --out {}/\"$SLURM_ARRAY_TASK_ID\"",
        args.join(" "),
        job.cpus_per_task,
        w(&shards)
    );
    let mut merge = String::from("#!/bin/sh\n");
    let _ = writeln!(merge, "# Joins the {} shards of the array job into one sweep.", job.shards);
    let _ = writeln!(merge, "#SBATCH --job-name=forager-merge");
    let _ = writeln!(merge, "#SBATCH --cpus-per-task=1");
    let _ = writeln!(merge, "#SBATCH --output={}", w(&logs.join("merge-%j.out")));
    let _ = writeln!(merge, "#SBATCH --error={}", w(&logs.join("merge-%j.err")));
    let _ = writeln!(merge, "set -e");
    let folders: Vec<String> = (1..=job.shards).map(|k| w(&shards.join(k.to_string()))).collect();
    let _ = writeln!(merge, "exec {forager} merge {} --out {}", folders.join(" "), w(&out));
    let (sweep_path, merge_path) = (dir.join("sweep.sbatch"), dir.join("merge.sbatch"));
    crate::output::write_file_atomic(&sweep_path, sweep.as_bytes())?;
    crate::output::write_file_atomic(&merge_path, merge.as_bytes())?;
    let submit = [
        format!("jobid=$(sbatch --parsable {})", w(&sweep_path)),
        format!("sbatch --dependency=afterok:$jobid {}", w(&merge_path)),
    ];
    Ok(Emitted { sweep: sweep_path, merge: merge_path, submit })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn the_shard_comes_from_the_array_variables() {
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(shard_from_env(e).unwrap(), "3/4");
        // An array 0-3: task 0 is shard 1 of 4; _MAX stands in for _COUNT.
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
        ]);
        assert_eq!(shard_from_env(e).unwrap(), "1/4");
        for bad in [
            env(&[]),
            env(&[("SLURM_ARRAY_TASK_ID", "1")]),
            env(&[("SLURM_ARRAY_TASK_ID", "x"), ("SLURM_ARRAY_TASK_COUNT", "2")]),
            env(&[
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
        ] {
            let e = shard_from_env(bad).unwrap_err();
            assert!(e.is_bad_input() && e.to_string().contains("--shard slurm"), "{e}");
        }
        let e = shard_from_env(env(&[])).unwrap_err().to_string();
        assert!(e.contains("SLURM_ARRAY_TASK_ID") && e.contains("SLURM_ARRAY_TASK_COUNT"), "{e}");
    }

    #[test]
    fn shell_words_are_quoted_when_needed() {
        assert_eq!(shell_word("arena.harvest_outer_radius=5,7"), "arena.harvest_outer_radius=5,7");
        assert_eq!(shell_word("a b"), "'a b'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
        assert_eq!(shell_word(""), "''");
    }

    #[test]
    fn the_scripts_run_each_shard_and_merge_them_all() {
        let dir = std::env::temp_dir().join(format!("forager-slurm-emit-{}", std::process::id()));
        let job = ArrayJob {
            forager: "/opt/bin/forager".into(),
            sweep_args: vec![
                "--preset".into(),
                "baseline".into(),
                "--vary".into(),
                "swarm.robots=10,20".into(),
            ],
            shards: 4,
            cpus_per_task: 2,
            out: "/data/merged".into(),
        };
        let e = emit(&dir, &job).unwrap();
        let sweep = std::fs::read_to_string(&e.sweep).unwrap();
        assert!(sweep.contains("#SBATCH --array=1-4\n") && sweep.contains("#SBATCH --requeue\n"), "{sweep}");
        assert!(sweep.contains("#SBATCH --cpus-per-task=2\n"));
        assert!(sweep.contains(
            "exec /opt/bin/forager sweep --preset baseline --vary swarm.robots=10,20 --shard slurm --resume --jobs 2 --out "
        ));
        let merge = std::fs::read_to_string(&e.merge).unwrap();
        let shards = dir.join("shards");
        let want: Vec<String> = (1..=4).map(|k| shards.join(k.to_string()).display().to_string()).collect();
        assert!(merge.contains(&format!("merge {} --out /data/merged", want.join(" "))), "{merge}");
        assert!(e.submit[1].contains("--dependency=afterok:$jobid"));
        assert!(emit(&dir, &ArrayJob { shards: 0, ..job.clone() }).unwrap_err().is_bad_input());
        std::fs::remove_dir_all(&dir).ok();
    }
}
