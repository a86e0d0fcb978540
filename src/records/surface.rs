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
    /// count estimates, or sweep.csv's `k_hs`, `k_sh` columns.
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
                storing_fraction: Some(0.3),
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
        let dir = std::env::temp_dir().join(format!("forager-surface-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("model.json");
        std::fs::write(&path, &text).unwrap();
        let back = SurfaceModel::read(&path).unwrap();
        assert_eq!(back, model);
        assert_eq!(back.to_json().unwrap(), text);
        std::fs::write(&path, text.replace(KIND, "something-else")).unwrap();
        let e = SurfaceModel::read(&path).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("kind is `something-else`"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
