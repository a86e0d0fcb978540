//! `forager predict`: rates, equilibrium and n_storing for a set-up nobody
//! has simulated, from a surface written by `forager calibrate --surface`.

use crate::error::{bad_input, Context, Result};
use forager::calibrate::{predict, prediction_json};
use forager::records::surface::SurfaceModel;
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

/// Runs `forager predict`.
pub fn exec(args: Args) -> Result<()> {
    let model = SurfaceModel::read(&args.model).context("--model")?;
    let set: Vec<(String, f64)> = args.set.iter().map(|s| parse_set(s)).collect::<Result<_>>()?;
    let p = predict(&model, &set)?;
    println!("{}", serde_json::to_string_pretty(&prediction_json(&model, &p))?);
    if !p.extrapolated.is_empty() {
        eprintln!("warning: outside the swept range: {}", p.extrapolated.join(", "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_lines_parse_or_fail_as_documented() {
        let ok: &[&[&str]] = &[
            &["--model", "m.json"],
            &["--model", "m.json", "--set", "arena.harvest_outer_radius=11", "--set", "swarm.speed=0.2"],
        ];
        let bad: &[&[&str]] = &[&[], &["--set", "a.b=1"], &["--model"], &["--model", "m", "--out", "o"]];
        crate::cmd::common::assert_command_lines::<Args>(ok, bad);
    }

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
