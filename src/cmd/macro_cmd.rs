//! `forager macro`: the reaction-rate model dx/dt = Kx (Eq 1-2) and the
//! Lyapunov monitor of Section III, on a given K or on a micro run.
//!
//! `--rates FILE.json | --k ROWS` solves the model exactly from `--x0` to
//! `--t-end` (cross-checked by RK4) and monitors V (Eq 8) against
//! `--target` or K's equilibrium; `--from SIMDIR` monitors V of a
//! `forager simulate` run's task fractions against Appendix A (Eq 24) or
//! `--target`; `--rates-timeseries FILE.csv` solves it with the K(t) a micro
//! run showed (`forager calibrate`'s rates_timeseries.csv) beside that run;
//! `--feedback rates.json` runs the fitted feedback model. Every way DIR
//! gets `trajectory.csv` and `summary.json`. The four modes are
//! [`forager::macro_runs`].

use crate::cmd::common::{parse_list, TimeArg};
use crate::error::{bad_input, Result};
use forager::macro_runs::constant::KSource;
use forager::macro_runs::micro::MicroRunOptions;
use forager::macro_runs::{constant, feedback, micro, timeseries, MacroOptions};
use forager::records::rates_timeseries::RateKind;
use std::path::PathBuf;

/// Which rates of rates_timeseries.csv drive K(t).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RateColumn {
    /// The Eq 5 estimate over the centred moving window (`k_ij_window`).
    Window,
    /// The Eq 5 estimate of each single step (`k_ij`).
    Step,
    /// The fitted constant K (`k_ij_fitted`): the constant-rate model.
    Fitted,
    /// The feedback model's rates at the micro observations (`k_ij_feedback`).
    Feedback,
}

impl From<RateColumn> for RateKind {
    fn from(c: RateColumn) -> Self {
        match c {
            RateColumn::Window => RateKind::Window,
            RateColumn::Step => RateKind::Step,
            RateColumn::Fitted => RateKind::Fitted,
            RateColumn::Feedback => RateKind::Feedback,
        }
    }
}

/// Options of `forager macro`.
///
/// Tasks are 0-based indices; for the foraging model 0 = harvesting,
/// 1 = storing.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("model").required(true).args(["rates", "k", "from", "rates_timeseries", "feedback"])))]
pub struct Args {
    /// Rate matrix K from `forager calibrate` (its rates.json; the "K" field,
    /// row-major, macro convention as for --k).
    #[arg(long, value_name = "FILE.json")]
    pub rates: Option<PathBuf>,
    /// Rate matrix K itself, rows separated by ';' and entries by ',', e.g.
    /// "-0.3,0.2;0.3,-0.2". Macro convention, dx/dt = Kx: the off-diagonal
    /// K[j][i] = k_ij >= 0 is the rate from task i to task j and every column
    /// sums to 0 (K_ii = -sum of column i's other entries). This is the
    /// transpose of the paper's Eq 3.
    #[arg(long, value_name = "ROWS", allow_hyphen_values = true)]
    pub k: Option<String>,
    /// A `forager simulate` output folder: monitor V(t) of its task fractions
    /// (timeseries.csv, t = step) against Appendix A (summary.json, else Eq 24
    /// from scenario.toml's radii) or --target.
    #[arg(long, value_name = "SIMDIR")]
    pub from: Option<PathBuf>,
    /// A `forager calibrate` rates_timeseries.csv: solve dx/dt = K(t) x with
    /// K(t) constant over each step [s-1, s) at that step's rates
    /// (--rate-column), from the micro fractions at step 0 (or --x0) to the
    /// last step (or --t-end), beside the micro fractions; V against
    /// --target or the fitted constant K's equilibrium.
    #[arg(long, value_name = "FILE.csv")]
    pub rates_timeseries: Option<PathBuf>,
    /// A `forager calibrate` rates.json with a "feedback" block: run that
    /// closed-loop feedback model (rates from the cache, the storing
    /// fraction and the demand memory) from its start state (or --x0) for
    /// --t-end steps [default: the file's steps]; V against --target or the
    /// model's end state.
    #[arg(long, value_name = "FILE.json")]
    pub feedback: Option<PathBuf>,
    /// Which rates drive K(t) with --rates-timeseries: `window` (Eq 5 over
    /// the moving window), `step` (Eq 5 per step), `fitted` (the constant
    /// fit) or `feedback` (the feedback model at the micro observations)
    /// [default: window].
    #[arg(long, value_enum)]
    pub rate_column: Option<RateColumn>,
    /// How one step maps onto dx/dt = K x with --rates-timeseries, as in
    /// `forager calibrate`: `euler` (x(s) = (I + K_s) x(s-1)) or `exact`
    /// (x(s) = exp(K_s) x(s-1)) [default: euler].
    #[arg(long, value_enum)]
    pub time_model: Option<TimeArg>,
    /// Initial task fractions x(0), one per task, summing to 1 (required
    /// with --rates/--k; with --rates-timeseries [default: the micro
    /// fractions at step 0]).
    #[arg(
        long,
        value_name = "a,b,...",
        allow_hyphen_values = true,
        conflicts_with = "from",
        required_unless_present_any = ["from", "rates_timeseries", "feedback"]
    )]
    pub x0: Option<String>,
    /// Lyapunov target x_bar, one fraction per task, each > 0 (V divides by
    /// it), summing to 1 [default: the equilibrium of K; with --from:
    /// Appendix A].
    #[arg(long, value_name = "a,b,...", allow_hyphen_values = true)]
    pub target: Option<String>,
    /// End time T of the solution (required with --rates/--k; with
    /// --rates-timeseries a whole number of steps [default: the last]).
    #[arg(
        long,
        value_name = "T",
        allow_hyphen_values = true,
        conflicts_with = "from",
        required_unless_present_any = ["from", "rates_timeseries", "feedback"]
    )]
    pub t_end: Option<f64>,
    /// Output time step [default: T / 1000].
    #[arg(long, value_name = "D", allow_hyphen_values = true, conflicts_with = "from")]
    pub dt: Option<f64>,
    /// Level for lyapunov.time_below_epsilon: the first time after which V
    /// stays below it (on the smoothed V with --from).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub epsilon: f64,
    /// Allowed rise of V above its running minimum before it counts as not
    /// monotone: a number >= 0, or "auto" (macro: 1e-12 x max(1, V(0)),
    /// rounding; --from: the noise band of --noise-z when timeseries.csv has
    /// sd columns and summary.json the repeats, else six robust standard
    /// errors of the smoothed V). A number applies to the smoothed V.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    pub tolerance: String,
    /// Moving-average window (samples = steps) applied to V of a micro run
    /// before the monotonicity test (--from only; 1 = none).
    #[arg(long, default_value_t = 51)]
    pub window: usize,
    /// Half-width, in standard errors of the across-repeat mean, of the
    /// pointwise noise band of a micro V (--from only): V counts as rising
    /// only when its band at a later step lies wholly above the band at an
    /// earlier one.
    #[arg(long, default_value_t = 3.0)]
    pub noise_z: f64,
    /// Output folder: trajectory.csv and summary.json (replaced whole on
    /// success).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `forager macro`.
pub fn exec(args: Args) -> Result<()> {
    let list = |flag: &str, text: &Option<String>| text.as_deref().map(|t| parse_list(flag, t)).transpose();
    let opts = MacroOptions {
        x0: list("--x0", &args.x0)?,
        target: list("--target", &args.target)?,
        t_end: args.t_end,
        dt: args.dt,
        epsilon: args.epsilon,
        tolerance: parse_tolerance(&args.tolerance)?,
    };
    let run = if let Some(path) = &args.rates_timeseries {
        let column = args.rate_column.unwrap_or(RateColumn::Window).into();
        timeseries::run(path, column, args.time_model.unwrap_or(TimeArg::Euler).into(), &opts)?
    } else if args.rate_column.is_some() || args.time_model.is_some() {
        return Err(bad_input("--rate-column and --time-model: only with --rates-timeseries"));
    } else if let Some(path) = &args.feedback {
        feedback::run(path, &opts)?
    } else if let Some(dir) = &args.from {
        micro::run(dir, &MicroRunOptions { window: args.window, noise_z: args.noise_z }, &opts)?
    } else {
        let k = match (&args.k, &args.rates) {
            (Some(text), _) => KSource::Rows(parse_k(text)?),
            (None, Some(path)) => KSource::File(path.clone()),
            (None, None) => {
                unreachable!("clap requires --rates, --k, --from, --rates-timeseries or --feedback")
            }
        };
        constant::run(&k, &opts)?
    };
    let out = run.write(&args.out)?;
    eprintln!("{} -> {}", run.headline, out.display());
    Ok(())
}

fn parse_tolerance(text: &str) -> Result<Option<f64>> {
    if text.trim() == "auto" {
        return Ok(None);
    }
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(Some(v)),
        _ => Err(bad_input(format!("--tolerance {text}: expected \"auto\" or a finite number >= 0"))),
    }
}

/// Parses --k "r11,r12;r21,r22" into rows.
fn parse_k(text: &str) -> Result<Vec<Vec<f64>>> {
    let rows: Vec<Vec<f64>> = text
        .split(';')
        .enumerate()
        .map(|(r, row)| parse_list(&format!("--k row {}", r + 1), row))
        .collect::<Result<_>>()?;
    let m = rows.len();
    if let Some((r, row)) = rows.iter().enumerate().find(|(_, row)| row.len() != m) {
        return Err(bad_input(format!(
            "--k: row {} has {} entries but K has {m} rows; K must be square, rows separated by ';', entries by ','",
            r + 1,
            row.len()
        )));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_lines_valid_and_invalid() {
        let ok: &[&[&str]] = &[
            &["--k", "-0.3,0.2;0.3,-0.2", "--x0", "1,0", "--t-end", "10", "--out", "o"],
            &[
                "--rates", "r.json", "--x0", "0.5,0.5", "--t-end", "5", "--dt", "0.1", "--target", "0.4,0.6",
                "--out", "o",
            ],
            &["--from", "sim", "--out", "o"],
            &["--from", "sim", "--window", "11", "--tolerance", "0.001", "--epsilon", "1e-4", "--out", "o"],
        ];
        let bad: &[&[&str]] = &[
            &["--x0", "1,0", "--t-end", "10", "--out", "o"],
            &["--k", "-1,1;1,-1", "--rates", "r.json", "--x0", "1,0", "--t-end", "1", "--out", "o"],
            &["--k", "-1,1;1,-1", "--t-end", "1", "--out", "o"],
            &["--k", "-1,1;1,-1", "--x0", "1,0", "--out", "o"],
            &["--from", "sim", "--x0", "1,0", "--out", "o"],
            &["--from", "sim", "--t-end", "3", "--out", "o"],
            &["--k", "-1,1;1,-1", "--x0", "1,0", "--t-end", "1"],
            &["--k", "-1,1;1,-1", "--x0", "1,0", "--t-end", "x", "--out", "o"],
        ];
        let a = &crate::cmd::common::assert_command_lines::<Args>(ok, bad)[0];
        assert_eq!((a.epsilon, a.tolerance.as_str(), a.window), (1e-3, "auto", 51));
    }

    #[test]
    fn k_rows_parse_and_ragged_or_non_numeric_k_is_bad_input() {
        assert_eq!(parse_k("-0.3, 0.2; 0.3, -0.2").unwrap(), vec![vec![-0.3, 0.2], vec![0.3, -0.2]]);
        let err = parse_k("-0.3,0.2;0.3").unwrap_err().to_string();
        assert!(err.contains("row 2 has 1 entries"), "{err}");
        let err = parse_k("-0.3,a;0.3,-0.2").unwrap_err().to_string();
        assert!(err.contains("--k row 1: entry 2"), "{err}");
        assert!(parse_list("--x0", "0.5,,0.5").is_err());
    }

    #[test]
    fn tolerance_is_auto_or_a_non_negative_number() {
        assert_eq!(parse_tolerance("auto").unwrap(), None);
        assert_eq!(parse_tolerance("0.01").unwrap(), Some(0.01));
        assert!(parse_tolerance("-1").is_err());
        assert!(parse_tolerance("lots").is_err());
    }
}
