//! The `forager sweep` folder's own files: `sweep.json` ([`SweepMeta`]) and
//! `sweep.csv` ([`SweepTable`]), each with one writer and one reader. The
//! points' folders are simulate folders ([`super::run`]).

use crate::error::{bad_input, Context, Result};
use crate::output::write_file_atomic;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// `sweep.json`.
pub const META: &str = "sweep.json";
/// `sweep.csv`.
pub const TABLE: &str = "sweep.csv";

/// One varied key and its values, as given.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Vary {
    /// `section.key`.
    pub key: String,
    /// The values, as written on the command line.
    pub values: Vec<String>,
}

/// One point of the grid.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Point {
    /// Index in the whole grid.
    pub index: usize,
    /// Sub-folder under `points/`.
    pub dir: String,
    /// The value of each varied key, in --vary order.
    pub values: Vec<String>,
}

/// `sweep.json`: everything needed to re-run or merge the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// forager version that wrote it.
    pub forager_version: String,
    /// The resolved base scenario as TOML.
    pub base_scenario: String,
    /// The varied keys.
    pub vary: Vec<Vary>,
    /// Every point of the grid.
    pub points: Vec<Point>,
    /// `K/N` for a shard, absent for a whole (or merged) sweep.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub shard: Option<String>,
}

impl SweepMeta {
    /// `sweep.json`'s text.
    pub fn to_json(&self) -> Result<String> {
        super::json_text(self)
    }

    /// Reads `dir/sweep.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(META);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            bad_input(format!("{}: not a sweep output folder (no sweep.json: {e})", dir.display()))
        })?;
        serde_json::from_str(&text).map_err(|e| bad_input(format!("{}: malformed: {e}", path.display())))
    }
}

/// The columns of `sweep.csv` after the varied keys.
pub const TAIL: [&str; 6] =
    ["n_storing_mean", "n_storing_sd", "cache_objects_mean", "storing_fraction_mean", "k_hs", "k_sh"];

/// One row of `sweep.csv`: a point's steady state and steady-state rates.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The point's index in the grid.
    pub point: usize,
    /// Its folder under `points/`.
    pub dir: String,
    /// The varied keys' values, as given.
    pub values: Vec<String>,
    /// Steady n_storing, mean across repeats.
    pub n_storing_mean: f64,
    /// Its sd across repeats.
    pub n_storing_sd: f64,
    /// Steady cache objects, mean.
    pub cache_objects_mean: f64,
    /// Steady storing fraction, mean.
    pub storing_fraction_mean: f64,
    /// Steady-state k_hs (none without exposure).
    pub k_hs: Option<f64>,
    /// Steady-state k_sh.
    pub k_sh: Option<f64>,
}

/// `sweep.csv`: `point,dir,<section.key>...,` then [`TAIL`].
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The varied keys, in --vary order.
    pub keys: Vec<String>,
    /// The rows, in point order.
    pub rows: Vec<SweepRow>,
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

impl SweepRow {
    /// The row's line of `sweep.csv` (with its newline).
    pub fn to_line(&self) -> String {
        let mut out = format!("{},{},", self.point, self.dir);
        out.push_str(&self.values.join(","));
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{}",
            self.n_storing_mean,
            self.n_storing_sd,
            self.cache_objects_mean,
            self.storing_fraction_mean,
            opt(self.k_hs),
            opt(self.k_sh)
        );
        out
    }
}

impl SweepTable {
    /// The header line of `sweep.csv` for `keys` (with its newline).
    pub fn header(keys: &[String]) -> String {
        format!("point,dir,{},{}\n", keys.join(","), TAIL.join(","))
    }

    /// `sweep.csv`'s text.
    pub fn to_csv(&self) -> String {
        let mut out = Self::header(&self.keys);
        self.rows.iter().for_each(|r| out.push_str(&r.to_line()));
        out
    }

    /// Reads `sweep.csv` at `path`: the header `point,dir,<section.key>...,`
    /// then [`TAIL`], a number in every numeric cell (k_hs, k_sh may be empty).
    pub fn read(path: &Path) -> Result<Self> {
        let text = super::read_whole_csv(path)?;
        let mut rd = csv::Reader::from_reader(text.as_bytes());
        let header: Vec<String> = rd
            .headers()
            .map_err(|e| bad_input(format!("{}: {e}", path.display())))?
            .iter()
            .map(str::to_string)
            .collect();
        let tail_at = header.iter().position(|c| c == TAIL[0]);
        let keys = match tail_at {
            Some(t) if header.len() >= 2 && header[0] == "point" && header[1] == "dir" && t > 2 => {
                header[2..t].to_vec()
            }
            _ => {
                return Err(bad_input(format!(
                    "{}: header must be point,dir,<section.key>...,{}",
                    path.display(),
                    TAIL.join(",")
                )))
            }
        };
        if header[2 + keys.len()..] != TAIL {
            return Err(bad_input(format!(
                "{}: columns after the keys must be {}",
                path.display(),
                TAIL.join(",")
            )));
        }
        if let Some(k) = keys.iter().find(|k| !k.contains('.')) {
            return Err(bad_input(format!("{}: varied column `{k}` is not section.key", path.display())));
        }
        let mut rows = Vec::new();
        for rec in rd.records() {
            let rec = rec.map_err(|e| bad_input(format!("{}: {e} (truncated file?)", path.display())))?;
            let line = rec.position().map_or(0, |p| p.line());
            let cell = |i: usize| rec.get(i).unwrap_or("").trim();
            let number = |i: usize| -> Result<f64> {
                cell(i).parse::<f64>().map_err(|_| {
                    bad_input(format!(
                        "{} line {line}: {} = `{}` is not a valid number",
                        path.display(),
                        header[i],
                        cell(i)
                    ))
                })
            };
            let maybe = |i: usize| -> Result<Option<f64>> {
                if cell(i).is_empty() {
                    Ok(None)
                } else {
                    number(i).map(Some)
                }
            };
            let t = 2 + keys.len();
            rows.push(SweepRow {
                point: cell(0).parse().map_err(|_| {
                    bad_input(format!(
                        "{} line {line}: point = `{}` is not a point index",
                        path.display(),
                        cell(0)
                    ))
                })?,
                dir: cell(1).to_string(),
                values: (2..t).map(|i| cell(i).to_string()).collect(),
                n_storing_mean: number(t)?,
                n_storing_sd: number(t + 1)?,
                cache_objects_mean: number(t + 2)?,
                storing_fraction_mean: number(t + 3)?,
                k_hs: maybe(t + 4)?,
                k_sh: maybe(t + 5)?,
            });
        }
        Ok(SweepTable { keys, rows })
    }
}

/// Writes `sweep.csv` then `sweep.json` into `dir`, each atomically;
/// `sweep.json` last, as it marks the folder complete.
pub fn write_sweep(dir: &Path, meta: &SweepMeta, table: &SweepTable) -> Result<()> {
    write_file_atomic(&dir.join(TABLE), table.to_csv().as_bytes()).context("writing sweep.csv")?;
    write_file_atomic(&dir.join(META), meta.to_json()?.as_bytes()).context("writing sweep.json")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        let dir = std::env::temp_dir().join(format!("forager-sweep-records-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let table = SweepTable {
            keys: vec!["arena.harvest_outer_radius".into(), "swarm.storing_speed_factor".into()],
            rows: vec![
                SweepRow {
                    point: 0,
                    dir: "p000".into(),
                    values: vec!["5".into(), "0.5".into()],
                    n_storing_mean: 13.771428571428572,
                    n_storing_sd: 0.1,
                    cache_objects_mean: 20.5,
                    storing_fraction_mean: 0.2754,
                    k_hs: Some(0.00123),
                    k_sh: None,
                },
                SweepRow {
                    point: 1,
                    dir: "p001".into(),
                    values: vec!["7".into(), "1".into()],
                    n_storing_mean: 1.0 / 3.0,
                    n_storing_sd: 0.0,
                    cache_objects_mean: 2.0,
                    storing_fraction_mean: 0.1,
                    k_hs: Some(1e-7),
                    k_sh: Some(0.25),
                },
            ],
        };
        let meta = SweepMeta {
            forager_version: "0.1.0".into(),
            base_scenario: "name = \"baseline\"\n".into(),
            vary: vec![Vary { key: table.keys[0].clone(), values: vec!["5".into(), "7".into()] }],
            points: vec![Point { index: 0, dir: "p000".into(), values: vec!["5".into()] }],
            shard: Some("1/2".into()),
        };
        write_sweep(&dir, &meta, &table).unwrap();
        let csv = std::fs::read_to_string(dir.join(TABLE)).unwrap();
        let read = SweepTable::read(&dir.join(TABLE)).unwrap();
        assert_eq!(read, table);
        assert_eq!(read.to_csv(), csv);
        assert_eq!(SweepMeta::read(&dir).unwrap(), meta);
        assert_eq!(
            SweepMeta::read(&dir).unwrap().to_json().unwrap(),
            std::fs::read_to_string(dir.join(META)).unwrap()
        );
        std::fs::write(dir.join(TABLE), csv.replace("0.25", "x")).unwrap();
        let e = SweepTable::read(&dir.join(TABLE)).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("k_sh"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
