//! `forager merge DIR... [--out OUT]`: joins the outputs of sharded sweeps.

use crate::cmd::sweep::{csv_header, write_meta, SweepMeta};
use crate::error::bad_input;
use crate::output::Staged;
use crate::error::{Context, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options of `forager merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Sweep output folders (shards of one sweep, in any order).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output folder of the merged sweep.
    #[arg(long, default_value = "merged")]
    pub out: PathBuf,
}

fn read_meta(dir: &Path) -> Result<SweepMeta> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        bad_input(format!("{}: not a sweep output folder (no sweep.json: {e})", dir.display()))
    })?;
    serde_json::from_str(&text).map_err(|e| bad_input(format!("{}: malformed: {e}", path.display())))
}

fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)
                .with_context(|| format!("copying {}", entry.path().display()))?;
        }
    }
    Ok(())
}

/// Runs `forager merge`.
pub fn exec(args: Args) -> Result<()> {
    let metas: Vec<SweepMeta> = args.dirs.iter().map(|d| read_meta(d)).collect::<Result<_>>()?;
    let first = &metas[0];
    for (m, d) in metas.iter().zip(&args.dirs).skip(1) {
        if m.base_scenario != first.base_scenario || m.vary != first.vary || m.points != first.points {
            return Err(bad_input(format!(
                "{}: a different sweep from {} (base scenario or --vary differ)",
                d.display(),
                args.dirs[0].display()
            )));
        }
    }
    let header = csv_header(&first.vary);
    // point index -> (csv row, source folder)
    let mut rows: BTreeMap<usize, (String, PathBuf)> = BTreeMap::new();
    for d in &args.dirs {
        let csv = std::fs::read_to_string(d.join("sweep.csv"))
            .map_err(|e| bad_input(format!("{}: no sweep.csv: {e}", d.display())))?;
        let mut lines = csv.lines();
        if lines.next().map(|h| format!("{h}\n")) != Some(header.clone()) {
            return Err(bad_input(format!("{}/sweep.csv: unexpected header", d.display())));
        }
        let columns = header.trim_end().split(',').count();
        for line in lines {
            if line.split(',').count() != columns {
                return Err(bad_input(format!(
                    "{}/sweep.csv: row `{line}` has {} columns, the header {columns} (truncated file?)",
                    d.display(),
                    line.split(',').count()
                )));
            }
            let index: usize = line
                .split(',')
                .next()
                .and_then(|x| x.parse().ok())
                .ok_or_else(|| bad_input(format!("{}/sweep.csv: bad row `{line}`", d.display())))?;
            if index >= first.points.len() {
                return Err(bad_input(format!(
                    "{}/sweep.csv: point {index} is outside the sweep's {} points",
                    d.display(),
                    first.points.len()
                )));
            }
            if rows.insert(index, (line.to_string(), d.clone())).is_some() {
                return Err(bad_input(format!("point {index} appears in more than one folder")));
            }
        }
    }
    let missing: Vec<usize> =
        first.points.iter().map(|p| p.index).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        eprintln!(
            "warning: {} of {} points missing (e.g. point {}); the merge is partial",
            missing.len(),
            first.points.len(),
            missing[0]
        );
    }
    let staged = Staged::new(&args.out)?;
    let mut csv = header;
    for (index, (line, src)) in &rows {
        csv.push_str(line);
        csv.push('\n');
        let point = &first.points[*index];
        copy_dir(&src.join("points").join(&point.dir), &staged.path().join("points").join(&point.dir))?;
    }
    let meta = SweepMeta { shard: None, ..first.clone() };
    write_meta(staged.path(), &meta, &csv)?;
    let out = staged.commit()?;
    eprintln!("merged {} points from {} folders -> {}", rows.len(), args.dirs.len(), out.display());
    Ok(())
}
