//! Output folders and files that are never half-written.
//!
//! A command writes into a hidden staging folder beside the target,
//! `.NAME.partial-PID`, and [`Staged::commit`] swaps it in with renames. A
//! run that fails, is interrupted (Ctrl-C, SIGTERM, SIGHUP) or panics leaves
//! the previous complete output or none, never a mix:
//! - on an error or a panic, [`Staged`]'s `Drop` removes the staging folder;
//! - on a signal, the handler installed by the first [`Staged::new`] (or
//!   [`write_file_atomic`]) removes every live staging path and exits with
//!   status [`INTERRUPTED`]. The handler and [`Staged::commit`] take the same
//!   lock, so an interrupt never lands between the two renames of a commit;
//! - after a `kill -9` or a power cut, the next run on the same target
//!   removes the dead process's staging folder (and restores the previous
//!   output if the cut fell inside a commit).
//!
//! Every folder made by [`Staged::new`] holds a marker file [`MARKER`]
//! (`forager <version>`); an existing folder without it is never replaced,
//! so a mistyped `--out ~` is refused instead of deleting a home folder.

use crate::error::bad_input;
use crate::error::{Context, Result};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

/// Exit status of a run stopped by a signal (128 + SIGINT, the shell's
/// convention for Ctrl-C).
pub const INTERRUPTED: i32 = 130;

/// The marker file of a forager output folder.
pub const MARKER: &str = ".forager-output";

/// Staging paths (folders or files) to remove if a signal stops the run.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static HANDLER: Once = Once::new();

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves the list usable.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn remove_path(p: &Path) {
    // A worker may still be writing into the folder: try a few times.
    for _ in 0..5 {
        let gone = if p.is_dir() { fs::remove_dir_all(p).is_ok() } else { fs::remove_file(p).is_ok() };
        if gone || !p.exists() {
            return;
        }
    }
}

/// Installs the signal handler once per process. If another handler is
/// already installed, interrupted runs fall back to the stale-folder clean-up
/// of the next run.
fn install_handler() {
    HANDLER.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            // Held until exit: no commit can start or finish meanwhile, and
            // no new staging path can be registered.
            let live = live();
            for p in live.iter() {
                remove_path(p);
            }
            eprintln!("interrupted: no output written");
            std::process::exit(INTERRUPTED);
        });
    });
}

fn register(list: &mut Vec<PathBuf>, p: &Path) {
    list.push(p.to_path_buf());
}

fn unregister(list: &mut Vec<PathBuf>, p: &Path) {
    list.retain(|x| x != p);
}

fn parent_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn is_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    // Only Linux says cheaply whether a process exists; elsewhere a stale
    // folder is kept (it is hidden and harmless).
    !cfg!(target_os = "linux") || Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes `.NAME.partial-PID[.old]` left beside `target` by a dead
/// process; an `.old` (the previous output, moved aside by a commit that was
/// cut short) is renamed back when `target` is missing.
fn clean_stale(parent: &Path, name: &str, target: &Path) {
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&prefix) else { continue };
        let (pid, old) = match rest.strip_suffix(".old") {
            Some(pid) => (pid, true),
            None => (rest, false),
        };
        let Ok(pid) = pid.parse::<u32>() else { continue };
        if is_alive(pid) {
            continue;
        }
        if old && !target.exists() && fs::rename(entry.path(), target).is_ok() {
            continue;
        }
        remove_path(&entry.path());
    }
}

/// Whether an existing folder may be replaced by a new output: it is empty
/// or it holds [`MARKER`].
fn replaceable(target: &Path) -> bool {
    target.join(MARKER).is_file() || fs::read_dir(target).map(|mut d| d.next().is_none()).unwrap_or(false)
}

/// A staging folder that becomes `target` on [`Staged::commit`].
#[derive(Debug)]
pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl Staged {
    /// Prepares a staging folder for the output folder `target` (an
    /// `--out`). `target` must not be a file, and an existing folder must be
    /// empty or a forager output.
    pub fn new(target: &Path) -> Result<Self> {
        if target.is_dir() && !replaceable(target) {
            return Err(bad_input(format!(
                "--out {}: an existing folder that is not a forager output (no {MARKER}); \
                 refusing to replace it: remove it or pick a new folder",
                target.display()
            )));
        }
        let staged = Self::nested(target)?;
        fs::write(staged.file(MARKER), format!("forager {}\n", env!("CARGO_PKG_VERSION")))
            .with_context(|| format!("writing {}", staged.file(MARKER).display()))?;
        Ok(staged)
    }

    /// Like [`Staged::new`] for a folder inside an output folder (e.g. one
    /// point of a sweep): no marker is written and an existing `target` is
    /// replaced whatever it holds.
    pub fn nested(target: &Path) -> Result<Self> {
        install_handler();
        if target.is_file() {
            return Err(bad_input(format!(
                "--out {}: is a file; expected a folder (existing or new)",
                target.display()
            )));
        }
        let name = target
            .file_name()
            .ok_or_else(|| bad_input(format!("--out {}: not a folder name", target.display())))?
            .to_string_lossy()
            .into_owned();
        let parent = parent_of(target);
        if parent.exists() && !parent.is_dir() {
            return Err(bad_input(format!(
                "--out {}: {} is a file, not a folder",
                target.display(),
                parent.display()
            )));
        }
        fs::create_dir_all(&parent).map_err(|e| {
            bad_input(format!("--out {}: cannot create parent folder: {e}", target.display()))
        })?;
        clean_stale(&parent, &name, target);
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        let mut list = live();
        register(&mut list, &staging);
        if staging.exists() {
            remove_path(&staging);
        }
        if let Err(e) = fs::create_dir_all(&staging) {
            unregister(&mut list, &staging);
            return Err(bad_input(format!("--out {}: cannot write here: {e}", target.display())));
        }
        Ok(Self { target: target.to_path_buf(), staging, committed: false })
    }

    /// Where files are written before the commit.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The path of `file` inside the staging folder.
    pub fn file(&self, file: &str) -> PathBuf {
        self.staging.join(file)
    }

    /// Creates the folder `rel` (and its parents) inside the staging folder.
    /// Use it rather than `create_dir_all` on [`Staged::path`]: it cannot
    /// recreate a staging folder that an interrupt has just removed.
    pub fn subdir(&self, rel: &str) -> Result<PathBuf> {
        let _list = live();
        if !self.staging.is_dir() {
            return Err(crate::error::failed(format!("staging folder {} is gone", self.staging.display())));
        }
        let dir = self.staging.join(rel);
        fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        Ok(dir)
    }

    /// Swaps the staged folder in place of the target: the previous output
    /// is moved aside, the new one renamed in, the previous one removed.
    pub fn commit(mut self) -> Result<PathBuf> {
        let mut list = live();
        let old = PathBuf::from(format!("{}.old", self.staging.display()));
        let had_old = self.target.exists();
        if had_old {
            register(&mut list, &old);
            if let Err(e) = fs::rename(&self.target, &old) {
                unregister(&mut list, &old);
                return Err(e).with_context(|| format!("moving old {} aside", self.target.display()));
            }
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            if had_old {
                fs::rename(&old, &self.target).ok();
                unregister(&mut list, &old);
            }
            return Err(e).with_context(|| format!("renaming into {}", self.target.display()));
        }
        unregister(&mut list, &self.staging);
        self.committed = true;
        drop(list);
        if had_old {
            remove_path(&old);
            unregister(&mut live(), &old);
        }
        Ok(self.target.clone())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let mut list = live();
            remove_path(&self.staging);
            unregister(&mut list, &self.staging);
        }
    }
}

/// Checks that `out` can be resumed as `what` output (e.g. "a sweep"): absent,
/// empty, or a forager output holding only `allowed` names (and dot files),
/// then creates it with its marker.
pub fn resumable_folder(out: &Path, allowed: &[&str], what: &str) -> Result<()> {
    let shown = out.display();
    if out.is_file() {
        return Err(bad_input(format!("--out {shown}: is a file; expected a folder")));
    }
    if out.is_dir() {
        let mut names = Vec::new();
        for entry in fs::read_dir(out).with_context(|| format!("reading {shown}"))? {
            names.push(entry?.file_name().to_string_lossy().into_owned());
        }
        if !names.is_empty() && !names.iter().any(|n| n == MARKER) {
            return Err(bad_input(format!(
                "--out {shown}: an existing folder that is not a forager output (no {MARKER}); \
                 refusing to write into it"
            )));
        }
        if let Some(other) = names.iter().find(|n| !n.starts_with('.') && !allowed.contains(&n.as_str())) {
            return Err(bad_input(format!(
                "--out {shown}: not {what} output folder (it holds `{other}`); --resume continues {what} only"
            )));
        }
    }
    fs::create_dir_all(out).map_err(|e| bad_input(format!("--out {shown}: cannot create: {e}")))?;
    if !out.join(MARKER).is_file() {
        write_file_atomic(&out.join(MARKER), format!("forager {}\n", env!("CARGO_PKG_VERSION")).as_bytes())?;
    }
    Ok(())
}

/// Writes `bytes` to `path` through a temporary file in the same folder and
/// a rename, for outputs that are single files (e.g. `calibrate --surface
/// --out model.json`) and for the last files of a resumable folder.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    install_handler();
    if path.is_dir() {
        return Err(bad_input(format!("--out {}: is a folder; expected a file", path.display())));
    }
    let parent = parent_of(path);
    if parent.exists() && !parent.is_dir() {
        return Err(bad_input(format!(
            "--out {}: {} is a file, not a folder",
            path.display(),
            parent.display()
        )));
    }
    fs::create_dir_all(&parent)
        .map_err(|e| bad_input(format!("--out {}: cannot create parent folder: {e}", path.display())))?;
    let name = path
        .file_name()
        .ok_or_else(|| bad_input(format!("--out {}: not a file name", path.display())))?
        .to_string_lossy()
        .into_owned();
    clean_stale(&parent, &name, path);
    let tmp = parent.join(format!(".{name}.partial-{}", std::process::id()));
    register(&mut live(), &tmp);
    let written = fs::write(&tmp, bytes)
        .with_context(|| format!("writing {}", tmp.display()))
        .and_then(|()| fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display())));
    let mut list = live();
    if written.is_err() {
        remove_path(&tmp);
    }
    unregister(&mut list, &tmp);
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Tmp(PathBuf);
    impl Tmp {
        fn new(tag: &str) -> Self {
            let p = std::env::temp_dir().join(format!("forager-output-{tag}-{}", std::process::id()));
            fs::remove_dir_all(&p).ok();
            fs::create_dir_all(&p).unwrap();
            Self(p)
        }
    }
    impl Drop for Tmp {
        fn drop(&mut self) {
            fs::remove_dir_all(&self.0).ok();
        }
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_commit_replaces_the_whole_folder_and_a_drop_leaves_the_old_one() {
        let tmp = Tmp::new("commit");
        let out = tmp.0.join("out");
        let s = Staged::new(&out).unwrap();
        fs::write(s.file("a.txt"), "first").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&out), vec![MARKER, "a.txt"]);
        // A failed second run (dropped without commit) keeps the first output.
        let s = Staged::new(&out).unwrap();
        fs::write(s.file("b.txt"), "second").unwrap();
        drop(s);
        assert_eq!(names(&out), vec![MARKER, "a.txt"]);
        assert_eq!(names(&tmp.0), vec!["out"]);
        // A successful one replaces it whole: no a.txt left beside b.txt.
        let s = Staged::new(&out).unwrap();
        fs::write(s.file("b.txt"), "second").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&out), vec![MARKER, "b.txt"]);
        assert_eq!(names(&tmp.0), vec!["out"]);
        assert!(!live().iter().any(|p| p.starts_with(&tmp.0)), "{:?}", live());
    }

    #[test]
    fn a_folder_that_is_not_a_forager_output_is_never_replaced() {
        let tmp = Tmp::new("foreign");
        let home = tmp.0.join("home");
        fs::create_dir_all(&home).unwrap();
        // An empty folder is fine ...
        Staged::new(&home).unwrap();
        // ... one with somebody's files is not.
        fs::write(home.join("thesis.tex"), "x").unwrap();
        let err = Staged::new(&home).unwrap_err();
        assert!(err.is_bad_input());
        assert!(err.to_string().contains("not a forager output"), "{err}");
        assert_eq!(names(&home), vec!["thesis.tex"]);
        let file = tmp.0.join("file");
        fs::write(&file, "x").unwrap();
        assert!(Staged::new(&file).unwrap_err().to_string().contains("is a file"));
        assert!(Staged::new(&file.join("below")).unwrap_err().to_string().contains("is a file"));
    }

    #[test]
    fn a_dead_process_leftovers_are_cleaned_and_a_cut_commit_is_restored() {
        let tmp = Tmp::new("stale");
        let out = tmp.0.join("out");
        // PIDs above the kernel's maximum (2^22) are never alive.
        let dead = 4_194_305 + 7;
        fs::create_dir_all(tmp.0.join(format!(".out.partial-{dead}"))).unwrap();
        let old = tmp.0.join(format!(".out.partial-{dead}.old"));
        fs::create_dir_all(&old).unwrap();
        fs::write(old.join("a.txt"), "previous").unwrap();
        let s = Staged::new(&out).unwrap();
        // The previous output is back in place, the dead staging is gone.
        assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "previous");
        assert_eq!(names(&tmp.0), vec![format!(".out.partial-{}", std::process::id()), "out".into()]);
        drop(s);
        assert_eq!(names(&tmp.0), vec!["out"]);
    }

    #[test]
    fn atomic_files_leave_no_temporary_behind() {
        let tmp = Tmp::new("file");
        let f = tmp.0.join("sub/model.json");
        write_file_atomic(&f, b"{}").unwrap();
        write_file_atomic(&f, b"[1]").unwrap();
        assert_eq!(fs::read_to_string(&f).unwrap(), "[1]");
        assert_eq!(names(&tmp.0.join("sub")), vec!["model.json"]);
        assert!(write_file_atomic(&tmp.0, b"x").unwrap_err().to_string().contains("is a folder"));
    }

    #[test]
    fn subdir_cannot_recreate_a_removed_staging_folder() {
        let tmp = Tmp::new("subdir");
        let s = Staged::new(&tmp.0.join("out")).unwrap();
        assert!(s.subdir("points/p000").unwrap().is_dir());
        fs::remove_dir_all(s.path()).unwrap();
        assert!(s.subdir("points/p001").is_err());
        assert!(!s.path().exists());
    }
}
