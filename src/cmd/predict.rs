//! `forager predict`: rates, equilibrium and n_storing for a set-up nobody
//! has simulated, from a surface written by `forager calibrate --surface`.

use crate::error::bad_input;
use crate::error::Result;
use calibration::{CalibrationError, RateSurface};
use serde_json::json;
use std::path::PathBuf;

/// Options of `forager predict`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A rate surface written by `forager calibrate --surface --out FILE`.
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// Set a parameter the surface was fitted on, e.g. `--set
    /// arena.harvest_outer_radius=11` (repeatable; a parameter not set takes
    /// the centre of its swept range, listed under `defaulted`).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

fn parse_set(text: &str) -> Result<(String, f64)> {
    let (key, value) =
        text.split_once('=').ok_or_else(|| bad_input(format!("--set {text}: expected SECTION.KEY=VALUE")))?;
    let v = value
        .trim()
        .parse::<f64>()
        .map_err(|_| bad_input(format!("--set {text}: {} = `{value}` is not a number", key.trim())))?;
    Ok((key.trim().to_string(), v))
}

/// Reads and checks a surface file.
pub fn read_model(path: &std::path::Path) -> Result<RateSurface> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("--model {}: cannot read: {e}", path.display())))?;
    let surface: RateSurface = serde_json::from_str(&text).map_err(|e| {
        bad_input(format!(
            "--model {}: not a rate surface from `forager calibrate --surface` ({e})",
            path.display()
        ))
    })?;
    if surface.kind != "forager-rate-surface" {
        return Err(bad_input(format!(
            "--model {}: kind is `{}`, expected forager-rate-surface",
            path.display(),
            surface.kind
        )));
    }
    Ok(surface)
}

/// Runs `forager predict`.
pub fn exec(args: Args) -> Result<()> {
    let surface = read_model(&args.model)?;
    let set: Vec<(String, f64)> = args.set.iter().map(|s| parse_set(s)).collect::<Result<_>>()?;
    let p = surface.predict(&set).map_err(|e| match e {
        CalibrationError::UnknownParameter { .. } | CalibrationError::InvalidOption { .. } => {
            bad_input(format!("--set: {e}"))
        }
        other => crate::error::Error::from(other).context("predicting from the surface"),
    })?;
    let rates: Vec<_> =
        p.rates.iter().map(|&(from, to, value)| json!({"from": from, "to": to, "value": value})).collect();
    let out = json!({
        "tasks": surface.tasks,
        "values": p.values,
        "defaulted": p.defaulted,
        "extrapolated": p.extrapolated,
        "rates": rates,
        "K": p.k,
        "equilibrium": p.equilibrium,
        "n_storing": p.n_storing,
        "appendix_a": {"n_storing": p.appendix_a_n_storing},
    });
    println!("{}", serde_json::to_string_pretty(&out)?);
    if !p.extrapolated.is_empty() {
        eprintln!("warning: outside the swept range: {}", p.extrapolated.join(", "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_values_parse_or_name_the_key() {
        assert_eq!(
            parse_set("arena.harvest_outer_radius=11").unwrap(),
            ("arena.harvest_outer_radius".into(), 11.0)
        );
        let err = parse_set("swarm.storing_speed_factor=fast").unwrap_err().to_string();
        assert!(err.contains("swarm.storing_speed_factor"), "{err}");
        assert!(parse_set("no-equals").is_err());
    }
}
