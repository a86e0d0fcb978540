//! Helpers shared by the CLI tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU32, Ordering};

/// The `forager` binary under test.
pub fn forager() -> Command {
    Command::new(env!("CARGO_BIN_EXE_forager"))
}

/// Runs `forager` with `args`.
pub fn run(args: &[&str]) -> Output {
    forager().args(args).output().expect("forager runs")
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh folder, removed when dropped.
pub struct TempDir(PathBuf);

impl TempDir {
    /// A new empty folder named after `tag`.
    pub fn new(tag: &str) -> Self {
        static N: AtomicU32 = AtomicU32::new(0);
        let n = N.fetch_add(1, Ordering::SeqCst);
        let p = std::env::temp_dir().join(format!("forager-test-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Self(p)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }

    /// A path inside the folder, as a string.
    pub fn join(&self, name: &str) -> String {
        self.0.join(name).to_string_lossy().into_owned()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A JSON number as f64; panics naming the value otherwise.
pub fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Asserts exit status 2, a one-line error mentioning `needle`, no panic.
pub fn assert_bad_input(o: &Output, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "expected exit 2, stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(err.contains(needle), "stderr does not mention `{needle}`: {err}");
    let lines: Vec<&str> =
        err.lines().filter(|l| !l.trim().is_empty() && !l.starts_with("warning:")).collect();
    assert!(lines.len() <= 3, "error is not short: {err}");
}

/// The built-in presets, in `forager presets` order (one per experiment of
/// the paper).
pub const PRESETS: [&str; 10] = [
    "baseline",
    "double-both",
    "double-robots",
    "no-threshold",
    "known-target",
    "arena-15",
    "storing-slow",
    "storing-fast",
    "delay-50",
    "kidnap-1000",
];

/// Section VI's strategy without partitioning: listed after the chains and
/// run by `reproduce` after the paper's experiments.
pub const STRATEGIES: [&str; 1] = ["no-partition"];
