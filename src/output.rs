//! Output folders that are never half-written.
//!
//! A command writes into a hidden staging folder beside the target and
//! [`Staged::commit`] swaps it in with a rename. A run that fails or is
//! interrupted leaves the previous complete output (or none) and at worst a
//! stale `.NAME.partial-PID` folder, never a mix.

use crate::error::bad_input;
use anyhow::{Context, Result};
use std::fs;
use std::path::{Path, PathBuf};

/// A staging folder that becomes `target` on [`Staged::commit`].
#[derive(Debug)]
pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl Staged {
    /// Prepares a staging folder for `target`. `target` must not be a file.
    pub fn new(target: &Path) -> Result<Self> {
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
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !parent.is_dir() {
            fs::create_dir_all(&parent).map_err(|e| {
                bad_input(format!("--out {}: cannot create parent folder: {e}", target.display()))
            })?;
        }
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).ok();
        }
        fs::create_dir_all(&staging)
            .with_context(|| format!("creating staging folder {}", staging.display()))?;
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

    /// Swaps the staged folder in place of the target.
    pub fn commit(mut self) -> Result<PathBuf> {
        if self.target.exists() {
            let old = self.staging.with_extension("old");
            fs::rename(&self.target, &old)
                .with_context(|| format!("moving old {} aside", self.target.display()))?;
            fs::rename(&self.staging, &self.target)
                .with_context(|| format!("renaming into {}", self.target.display()))?;
            fs::remove_dir_all(&old).ok();
        } else {
            fs::rename(&self.staging, &self.target)
                .with_context(|| format!("renaming into {}", self.target.display()))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            fs::remove_dir_all(&self.staging).ok();
        }
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename, for the
/// few outputs that are single files (e.g. `calibrate --surface --out model.json`).
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if path.is_dir() {
        return Err(bad_input(format!("--out {}: is a folder; expected a file", path.display())));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent).with_context(|| format!("creating {}", parent.display()))?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = parent.join(format!(".{name}.partial-{}", std::process::id()));
    fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display()))?;
    Ok(())
}
