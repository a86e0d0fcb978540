//! `forager reproduce`: every preset of the paper, the macro model and the
//! rate fits; every figure, the claims table and one `index.html`
//! ([`forager::reproduce`] describes the folder and `--resume`).

use forager::reproduce::{self, plan, Options, Progress};
use forager::scenario::pool;
use forager::Result;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `forager reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (created; replaced whole on success).
    #[arg(long)]
    pub out: PathBuf,
    /// Repeats per preset [default: 20, the paper's; 3 with --quick].
    #[arg(long)]
    pub repeats: Option<u32>,
    /// A smoke run for tests: 3 repeats of 600 steps, event steps scaled by
    /// 600 / 2000. Its numbers are not the paper's experiment.
    #[arg(long)]
    pub quick: bool,
    /// Worker threads (0 = one per core). Outputs are the same for any value.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Continue an interrupted or partial reproduce in --out: reuse every
    /// complete `runs/<preset>/` whose scenario.toml is the one planned, run
    /// the others (each staged on its own), then redraw the figures, claims
    /// and page. The result is the same files as a fresh run.
    #[arg(long)]
    pub resume: bool,
    /// Also judge every claim under each alternative reading of the paper,
    /// one at a time (`all`, or options such as `drop_rule,decision`; see
    /// MODEL.md "Readings registry"): writes readings.json and readings.md.
    #[arg(long, value_name = "all|OPTION,...")]
    pub readings: Option<String>,
}

/// The reproduce's progress, on the shared bar (elapsed and ETA on a
/// terminal; piped, nothing).
struct Bar(indicatif::ProgressBar);

impl Bar {
    fn new(len: u64) -> Self {
        Bar(crate::cmd::common::progress_bar(len, "reproduce"))
    }
}

impl Progress for Bar {
    fn stage(&self, what: &str) {
        self.0.set_message(what.to_string());
    }
    fn step(&self) {
        self.0.inc(1);
    }
}

/// Runs `forager reproduce`.
pub fn exec(args: Args) -> Result<()> {
    let plan = plan(args.repeats, args.quick)?;
    let readings = args.readings.as_deref().map(forager::readings::select).transpose()?;
    let pool = pool(args.jobs)?;
    let start = Instant::now();
    let bar = Bar::new(plan.len() as u64 + 1);
    let opts = Options { quick: args.quick, resume: args.resume };
    let done = reproduce::run(&plan, &args.out, &pool, &opts, &bar);
    bar.0.finish_and_clear();
    let done = done?;
    for s in &done.report.drawn.skipped {
        eprintln!("skipped {s}");
    }
    let (tally, secs, out) = (done.tally(), start.elapsed().as_secs_f64(), done.out.display());
    if args.resume {
        let (reused, ran) = (done.reused, done.runs - done.reused);
        eprintln!("reproduce --resume: {reused} runs reused, {ran} run; {tally}; {secs:.1} s -> {out}");
    } else {
        eprintln!("{} runs, {tally}; {secs:.1} s -> {out}", done.runs);
    }
    if let Some(readings) = readings {
        let start = Instant::now();
        let bar = crate::cmd::common::progress_bar(readings.len() as u64, "readings");
        // The registry compares the paper's rows on the paper's presets.
        let paper: Vec<_> = plan.iter().filter(|p| p.tasks() == 2).cloned().collect();
        let claims = done.report.paper_claims();
        let runs_dir = done.out.join("runs");
        let reproduced = forager::readings::Reproduced { claims: &claims, runs_dir: &runs_dir };
        let readings_run = forager::readings::run(&paper, &readings, &pool, Some(reproduced), &|r| {
            bar.set_message(r.name.clone());
            bar.inc(1);
        });
        bar.finish_and_clear();
        let readings_run = readings_run?;
        forager::readings::write(&done.out, &readings_run, done.report.page.as_ref())?;
        let table = &readings_run.table;
        let robust = table.claims.iter().filter(|c| c.robust).count();
        eprintln!(
            "readings: {robust} of {} claims robust under {} readings; {:.1} s -> {}",
            table.claims.len(),
            table.readings.len(),
            start.elapsed().as_secs_f64(),
            done.out.join(forager::readings::READINGS_MD).display()
        );
        for (id, differ) in table.fragile() {
            eprintln!("  {id}: depends on {}", differ.join(", "));
        }
        for f in &readings_run.figures {
            let ends: Vec<String> = f
                .ends
                .iter()
                .map(|e| format!("{}, {} {}", e.panel, e.reading, reports::number::sig4(e.value)))
                .collect();
            eprintln!("  {} at the last step: {}", f.figure.file(), ends.join("; "));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    /// The three commands of this module, as `main.rs` wires them.
    #[derive(Debug, clap::Parser)]
    struct Cli {
        #[command(subcommand)]
        command: Command,
    }

    #[derive(Debug, clap::Subcommand)]
    enum Command {
        Reproduce(Args),
        Report(crate::cmd::report::Args),
        Snapshot(crate::cmd::snapshot::Args),
    }

    #[test]
    fn command_lines_parse_or_are_refused() {
        let ok: &[&[&str]] = &[
            &["reproduce", "--out", "r"],
            &["reproduce", "--out", "r", "--quick", "--repeats", "5", "--jobs", "2"],
            &["report", "--from", "a", "--from", "b", "--out", "r"],
            &["report", "--from", "a", "b", "--out", "r"],
            &["snapshot", "--preset", "baseline", "--out", "x.svg"],
            &[
                "snapshot",
                "--scenario",
                "s.toml",
                "--step",
                "5",
                "--every",
                "2",
                "--animate",
                "--out",
                "x.svg",
            ],
            &[
                "snapshot",
                "--preset",
                "baseline",
                "--repeat",
                "3",
                "--size",
                "400",
                "--frame-seconds",
                "0.5",
                "--out",
                "x",
            ],
        ];
        for line in ok {
            let r = Cli::try_parse_from(std::iter::once("forager").chain(line.iter().copied()));
            assert!(r.is_ok(), "{line:?}: {r:?}");
        }
        let bad: &[&[&str]] = &[
            &["reproduce"],
            &["reproduce", "--out"],
            &["reproduce", "--out", "r", "--repeats", "-1"],
            &["reproduce", "--out", "r", "--jobs", "many"],
            &["report", "--out", "r"],
            &["report", "--from", "a"],
            &["snapshot", "--out", "x.svg"],
            &["snapshot", "--preset", "a", "--scenario", "b", "--out", "x"],
            &["snapshot", "--preset", "a", "--step", "x", "--out", "x"],
        ];
        for line in bad {
            let r = Cli::try_parse_from(std::iter::once("forager").chain(line.iter().copied()));
            assert!(r.is_err(), "{line:?} parsed: {r:?}");
        }
        let Ok(Cli { command: Command::Reproduce(a) }) =
            Cli::try_parse_from(["forager", "reproduce", "--out", "r"])
        else {
            panic!("reproduce did not parse")
        };
        assert_eq!((a.repeats, a.quick, a.jobs), (None, false, 0));
    }
}
