//! `forager calibrate`: transition rates from `forager simulate` output.
//!
//! One set-up (`--from SIMDIR`, repeatable to pool runs of the same
//! scenario) gives `DIR/rates.json` and `DIR/rates_timeseries.csv`; a sweep
//! (`--from SWEEPDIR --surface`) gives a rate surface `model.json` for
//! `forager predict`. The pipeline is [`forager::calibrate`].

use crate::cmd::common::TimeArg;
use crate::error::{bad_input, Result};
use crate::output::write_file_atomic;
use calibration::Bootstrap;
use forager::calibrate::{calibrate_folders, calibrate_surface, CalibrateOptions, Calibration};
use forager::records::rates::edge_label;
use std::path::PathBuf;

/// Options of `forager calibrate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A `forager simulate` output folder (repeatable: the repeats of runs of
    /// the same scenario are pooled); with --surface, one `forager sweep` folder.
    #[arg(long = "from", value_name = "DIR", required = true)]
    pub from: Vec<PathBuf>,
    /// Fit each rate as a function of the swept parameters (log-rate linear
    /// in log value; one per chain edge for a chain) and write the surface
    /// to --out as JSON.
    #[arg(long)]
    pub surface: bool,
    /// Constrain K to detailed balance towards --xbar (Eq. 7: k_ij xbar_i = k_ji xbar_j).
    #[arg(long)]
    pub detailed_balance: bool,
    /// Target distribution of --detailed-balance: `appendix-a` (Eq. 24),
    /// `micro` (the micro steady state) or fractions such as `0.6,0.4`.
    #[arg(long, default_value = "appendix-a", value_name = "XBAR")]
    pub xbar: String,
    /// How one micro step maps onto dx/dt = Kx: `euler` (x(t+1) - x(t) = K x(t),
    /// k_ij a per-step probability as in Eq. 5) or `exact` (x(t+1) = exp(K) x(t)).
    #[arg(long, value_enum, default_value_t = TimeArg::Euler)]
    pub time_model: TimeArg,
    /// Half-width, in steps, of the moving window of rates_timeseries.csv.
    #[arg(long, default_value_t = 25, value_name = "STEPS")]
    pub window: usize,
    /// First state of the steady-state window [default: summary.json's
    /// steady_state.from_step, else half the run].
    #[arg(long, value_name = "STEP")]
    pub steady_from: Option<usize>,
    /// Bootstrap replicates (resampling repeats) for the 95% intervals.
    #[arg(long, default_value_t = 400, value_name = "B")]
    pub bootstrap: usize,
    /// Seed of the bootstrap resampling.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Drop the sign constraints: Eq. (16)-(17) in the feedback fit, the
    /// trends of Fig. 7-8 / Eq. (24) in the surface fit (per pair of
    /// neighbouring tasks on a chain).
    #[arg(long)]
    pub no_monotone: bool,
    /// Output folder (rates.json, rates_timeseries.csv); with --surface, the model JSON file.
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
}

/// Runs `forager calibrate`.
pub fn exec(args: Args) -> Result<()> {
    let opts = CalibrateOptions {
        time_model: args.time_model.into(),
        window: args.window,
        steady_from: args.steady_from,
        bootstrap: Bootstrap { replicates: args.bootstrap, seed: args.seed },
        monotone: !args.no_monotone,
        detailed_balance: args.detailed_balance.then(|| args.xbar.clone()),
    };
    if !args.surface {
        let c = calibrate_folders(&args.from, &opts)?;
        let out = c.write(&args.out)?;
        eprintln!("{} -> {}", headline(&c), out.display());
        return Ok(());
    }
    opts.check()?;
    if args.from.len() != 1 {
        return Err(bad_input("--surface: give exactly one --from SWEEPDIR"));
    }
    let model = calibrate_surface(&args.from[0], &opts)?;
    write_file_atomic(&args.out, model.to_json()?.as_bytes())?;
    eprintln!("{} -> {}", surface_headline(&model.surface), args.out.display());
    Ok(())
}

/// The closing line of a surface fit: the storing fraction's errors for
/// two tasks, every task's for a chain.
fn surface_headline(s: &calibration::RateSurface) -> String {
    let keys: Vec<&str> = s.parameters.iter().map(|p| p.key.as_str()).collect();
    let fmt = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.4}"));
    let errors = match (&s.fit.rms_fraction_error, &s.fit.loo_rms_fraction_error) {
        (Some(rms), loo) => {
            let per_task = |e: &[f64]| {
                s.tasks.iter().zip(e).map(|(t, e)| format!("{t} {e:.4}")).collect::<Vec<_>>().join(", ")
            };
            let loo = loo.as_ref().map_or("-".into(), |l| per_task(l));
            format!("fraction rms {} (leave-one-out {loo})", per_task(rms))
        }
        (None, _) => format!(
            "storing fraction rms {} (leave-one-out {})",
            fmt(s.fit.rms_storing_fraction_error),
            fmt(s.fit.loo_rms_storing_fraction_error)
        ),
    };
    format!(
        "calibrate --surface: {} points, {} parameters ({}); clarabel {} in {} iterations; rms log-rate error {:.3}, {errors}",
        s.fit.points,
        keys.len(),
        keys.join(", "),
        s.solver.status,
        s.solver.iterations,
        s.fit.rms_log_rate_error,
    )
}

/// The closing line of a calibration.
fn headline(c: &Calibration) -> String {
    let (fit, tasks, m) = (&c.fit, &c.tasks, c.tasks.len());
    let rates: Vec<String> = c
        .graph
        .edges()
        .iter()
        .map(|&(i, j)| format!("{} = {:.5}", edge_label(tasks, i, j), fit.k[(j, i)]))
        .collect();
    format!(
        "calibrate: {} repeats x {} steps; K ({}, {} iterations): {}; equilibrium {} fitted {:.3}, micro {:.3}{}; rms fraction error {:.4}{}",
        c.obs.repeats(),
        c.obs.steps(),
        fit.solver.status,
        fit.solver.iterations,
        rates.join(", "),
        tasks[m - 1],
        c.fitted_eq[m - 1],
        c.micro_eq[m - 1],
        c.appendix_a.as_ref().map(|a| format!(", Appendix A {:.3}", a[m - 1])).unwrap_or_default(),
        c.rms,
        c.feedback.as_ref().map(|f| format!(" (feedback model {:.4})", f.rms_fraction_error)).unwrap_or_default(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_lines_parse_or_fail_as_documented() {
        let ok: &[&[&str]] = &[
            &["--from", "a", "--out", "o"],
            &["--from", "a", "--from", "b", "--detailed-balance", "--xbar", "micro", "--out", "o"],
            &["--from", "s", "--surface", "--out", "m.json", "--no-monotone"],
            &["--from", "a", "--time-model", "exact", "--window", "10", "--steady-from", "500", "--out", "o"],
        ];
        let bad: &[&[&str]] = &[
            &["--out", "o"],
            &["--from", "a"],
            &["--from", "a", "--out", "o", "--time-model", "rk4"],
            &["--from", "a", "--out", "o", "--bootstrap", "-1"],
        ];
        crate::cmd::common::assert_command_lines::<Args>(ok, bad);
    }
}
