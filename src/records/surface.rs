//! The rate surface of `forager calibrate --surface --out FILE` (read by
//! `forager predict --model FILE`): the fitted
//! [`calibration::RateSurface`] and where its rates came from, as one serde
//! type [`SurfaceModel`] with one writer and one reader.

use crate::error::{bad_input, Result};
use calibration::RateSurface;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What [`calibration::RateSurface::kind`] must say.
pub const KIND: &str = "forager-rate-surface";

/// A surface file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceModel {
    /// The fit (its fields are the file's top level).
    #[serde(flatten)]
    pub surface: RateSurface,
    /// Where the points' rates came from: their sub-folders' steady-state
    /// count estimates, or sweep.csv's rate columns (`k_hs`, `k_sh`; a
    /// chain's one per edge).
    #[serde(default)]
    pub rates_from: String,
    /// The sweep folder fitted.
    #[serde(default)]
    pub source: String,
}

impl SurfaceModel {
    /// The file's text: keys in alphabetical order at every level (as it
    /// has always been written, through `serde_json::Value`).
    pub fn to_json(&self) -> Result<String> {
        // Through a Value: its keys come out sorted, as the file always had them.
        super::json_text(&serde_json::to_value(self)?)
    }

    /// Reads a surface file; its `kind` must be [`KIND`].
    pub fn read(path: &Path) -> Result<Self> {
        let at = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| bad_input(format!("{at}: cannot read: {e}")))?;
        let model: SurfaceModel = serde_json::from_str(&text).map_err(|e| {
            bad_input(format!("{at}: not a rate surface from `forager calibrate --surface` ({e})"))
        })?;
        if model.surface.kind != KIND {
            return Err(bad_input(format!("{at}: kind is `{}`, expected {KIND}", model.surface.kind)));
        }
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use calibration::{fit_surface, PointRate, SurfaceOptions, SweepPoint};

    /// `text` written to a file of its own (under `tag`) and read back.
    fn read_back(tag: &str, text: &str) -> Result<SurfaceModel> {
        let dir = std::env::temp_dir().join(format!("forager-surface-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("model.json");
        std::fs::write(&path, text).unwrap();
        let model = SurfaceModel::read(&path);
        std::fs::remove_dir_all(&dir).ok();
        model
    }

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        let tasks = vec!["harvesting".to_string(), "storing".to_string()];
        let keys = vec!["arena.harvest_outer_radius".to_string()];
        let points: Vec<SweepPoint> = [5.0, 7.0, 10.0]
            .iter()
            .map(|&r: &f64| SweepPoint {
                values: vec![r],
                rates: vec![
                    PointRate { from: 0, to: 1, value: 0.01 / r, weight: 10.0 },
                    PointRate { from: 1, to: 0, value: 0.002 * r, weight: 10.0 },
                ],
                fractions: Some(vec![0.7, 0.3]),
            })
            .collect();
        let surface =
            fit_surface(&tasks, &keys, &points, Default::default(), &SurfaceOptions::default()).unwrap();
        let model = SurfaceModel { surface, rates_from: "sweep.csv".into(), source: "sweep".into() };
        let text = model.to_json().unwrap();
        let reference = {
            let mut doc = serde_json::to_value(&model.surface).unwrap();
            doc["rates_from"] = "sweep.csv".into();
            doc["source"] = "sweep".into();
            serde_json::to_string_pretty(&doc).unwrap() + "\n"
        };
        assert_eq!(text, reference, "the surface's keys and the two added ones, sorted together");
        let back = read_back("two-task", &text).unwrap();
        assert_eq!(back, model);
        assert_eq!(back.to_json().unwrap(), text);
        let e = read_back("other-kind", &text.replace(KIND, "something-else")).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("kind is `something-else`"), "{e}");
    }

    /// A chain's surface (one rate per chain edge, trends per pair of
    /// neighbours, every task's fraction errors) reads back to its bytes.
    #[test]
    fn a_chain_surface_round_trips() {
        let tasks: Vec<String> = ["harvesting", "relay_1", "storing"].map(String::from).to_vec();
        let keys = vec!["arena.ring_radii.3".to_string()];
        let points: Vec<SweepPoint> = [6.0, 7.0, 9.0]
            .iter()
            .map(|&r: &f64| SweepPoint {
                values: vec![r],
                rates: [(0, 1, 0.1 / r), (1, 0, 0.002 * r), (1, 2, 0.01), (2, 1, 0.012)]
                    .iter()
                    .map(|&(from, to, value)| PointRate { from, to, value, weight: 10.0 })
                    .collect(),
                fractions: Some(vec![0.5, 0.25, 0.25]),
            })
            .collect();
        let fixed = [("swarm.robots".to_string(), 100.0)].into_iter().collect();
        let surface = fit_surface(&tasks, &keys, &points, fixed, &SurfaceOptions::default()).unwrap();
        let model = SurfaceModel { surface, rates_from: "sweep.csv".into(), source: "sweep".into() };
        let text = model.to_json().unwrap();
        for key in ["\"neighbour_trends\"", "\"rms_fraction_error\"", "\"loo_rms_fraction_error\""] {
            assert!(text.contains(key), "{key} in {text}");
        }
        let back = read_back("chain", &text).unwrap();
        assert_eq!(back, model);
        assert_eq!(back.to_json().unwrap(), text);
    }

    /// A two-task model.json written before chains had surfaces (by
    /// `forager calibrate --surface` on a baseline sweep over r_h and the
    /// storing speed) reads and writes back to its very bytes: the chain
    /// fields are absent, not null.
    #[test]
    fn a_two_task_file_written_before_chain_surfaces_keeps_its_bytes() {
        let text = include_str!("../../tests/golden/surface-two-task-model.json");
        let model = read_back("written-before", text).unwrap();
        assert!(model.surface.parameters.iter().all(|p| p.neighbour_trends.is_empty()));
        assert_eq!(model.surface.fit.rms_fraction_error, None);
        assert_eq!(model.to_json().unwrap(), text);
    }
}
