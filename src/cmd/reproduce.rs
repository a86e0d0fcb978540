//! `forager reproduce`: every preset of the paper, the macro model and the
//! rate fits; every figure, the claims table and one `index.html`.
//!
//! Layout of the output folder (written whole through a staging folder, so
//! a failed run leaves nothing half-written):
//!
//! ```text
//! DIR/runs/<preset>/   the `forager simulate` output of each preset
//! DIR/fig2.svg ... DIR/fig10.svg, DIR/micro-vs-macro.svg, DIR/lyapunov.svg, DIR/rates-sweep.svg
//! DIR/claims.json, DIR/claims.md, DIR/index.html
//! ```
//!
//! Every file but the `performance` block of each `summary.json` is a
//! function of the presets, `--repeats` and `--quick` alone. `--resume`
//! works in place instead: each missing run is staged on its own, complete
//! ones are read back, and the report files are renamed in one by one, so
//! it ends with the same files as a fresh run.

mod claims;
pub(crate) mod data;
pub(crate) mod figures;
mod macro_part;
mod stats;

use crate::error::{Context, Result};
use crate::output::Staged;
use crate::simout;
use data::RunData;
use figures::{Drawn, FigureOut, Runs};
use forager::scenario::{check, pool};
use indicatif::{ProgressBar, ProgressStyle};
use reports::page::{Embed, PageFigure, ReportPage, ScenarioText};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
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
}

/// Steps of a `--quick` run.
pub const QUICK_STEPS: u64 = 600;
/// Repeats of a `--quick` run.
pub const QUICK_REPEATS: u32 = 3;

/// The scenarios to run: every preset, with `--quick` and `--repeats` applied.
pub fn plan(repeats: Option<u32>, quick: bool) -> Result<Vec<agent_sim::CheckedScenario>> {
    agent_sim::presets::all()
        .into_iter()
        .map(|p| {
            let mut s = p.scenario;
            if quick {
                let full = s.run.steps;
                s.run.steps = QUICK_STEPS;
                s.run.repeats = QUICK_REPEATS;
                for e in &mut s.events {
                    e.step = e.step * QUICK_STEPS / full;
                }
            }
            if let Some(r) = repeats {
                s.run.repeats = r;
            }
            check(s)
        })
        .collect()
}

/// One preset: simulate, write `runs/<name>/`, keep the run in memory.
/// (One function per run, so that a later `--resume` can skip finished ones.)
fn run_one(params: &agent_sim::CheckedScenario, staged: &Staged) -> Result<RunData> {
    let name = &params.scenario().name;
    let start = Instant::now();
    let records = agent_sim::run_all(params, false).with_context(|| format!("running {name}"))?;
    let wall = start.elapsed().as_secs_f64();
    // Under the staging lock, so that Ctrl-C cannot race the folder's creation.
    let dir = staged.subdir(&format!("runs/{name}"))?;
    simout::write_all(&dir, params, &records, wall)?;
    Ok(RunData::from_records(params, &records))
}

fn progress(len: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Everything `reproduce` and `report` write beside the runs: the figures,
/// the claims table and the page.
pub(crate) struct Report {
    /// The figures, in page order.
    pub drawn: Drawn,
    /// The claims table.
    pub claims: reports::claims::ClaimsTable,
}

/// Figures, macro part and claims from the runs at hand.
pub(crate) fn build_report(runs: &Runs, bar: &ProgressBar) -> Result<Report> {
    bar.set_message("figures");
    let mut drawn = figures::paper_figures(runs)?;
    bar.set_message("macro model and fits");
    let macro_out = macro_part::run(runs)?;
    drawn.figures.extend(macro_out.figures);
    drawn.skipped.extend(macro_out.skipped);
    let claims = claims::table(runs, &macro_out.findings);
    Ok(Report { drawn, claims })
}

/// Writes the figures, `claims.json`, `claims.md` and `index.html` into `dir`.
pub(crate) fn write_report(dir: &Path, report: &Report, runs: &Runs, intro: Vec<String>) -> Result<()> {
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))
    };
    for f in &report.drawn.figures {
        write(&f.file(), &f.svg)?;
    }
    write("claims.json", &(report.claims.to_json()? + "\n"))?;
    write("claims.md", &report.claims.to_markdown())?;
    let page = ReportPage {
        title: "forager: Lee, Vaughan & Kim, task allocation into a foraging task, reproduced".into(),
        intro,
        claims: Some(report.claims.clone()),
        figures: report.drawn.figures.iter().map(page_figure).collect(),
        scenarios: runs
            .values()
            .map(|r| ScenarioText { name: r.name.clone(), text: r.scenario_toml.clone() })
            .collect(),
    };
    write("index.html", &page.to_html()?)
}

fn page_figure(f: &FigureOut) -> PageFigure {
    PageFigure { id: f.id.clone(), caption: f.caption.clone(), embed: Embed::File(f.file()) }
}

/// The page's opening paragraphs: what was run (no wall time: the page is
/// the same bytes for the same inputs).
pub(crate) fn intro(runs: &Runs, quick: bool, skipped: &[String]) -> Vec<String> {
    let mut p = vec!["Every figure of the paper regenerated from forager's agent-based simulation, the \
         macroscopic model dx/dt = K x with rates fitted to the micro runs, and a table of the \
         paper's claims with forager's measured values. Tests and tolerances are fixed in code \
         before the data is read (src/cmd/reproduce/claims.rs); a claim that does not hold is a result."
        .to_string()];
    let runs_text: Vec<String> = runs
        .values()
        .map(|r| {
            format!(
                "{} ({} repeats x {} steps, seed {})",
                r.name,
                r.repeats.len(),
                r.steps(),
                r.scenario.run.seed
            )
        })
        .collect();
    p.push(format!("Runs: {}.", runs_text.join(", ")));
    if quick {
        p.push(
            "This is a --quick smoke run (3 repeats of 600 steps, event steps scaled): its numbers \
             and verdicts are not the paper's experiment."
                .into(),
        );
    }
    if !skipped.is_empty() {
        p.push(format!("Not drawn: {}.", skipped.join("; ")));
    }
    p
}

/// Runs `forager reproduce`.
pub fn exec(args: Args) -> Result<()> {
    let plan = plan(args.repeats, args.quick)?;
    if args.resume {
        return resume(&args, &plan);
    }
    let staged = Staged::new(&args.out)?;
    staged.subdir("runs")?;
    let start = Instant::now();
    let bar = progress(plan.len() as u64 + 1);
    let pool = pool(args.jobs)?;
    // Presets run in parallel as well as their repeats (nested rayon tasks),
    // so a machine with more cores than repeats stays busy; each run depends
    // only on its scenario.
    bar.set_message("runs");
    let runs: Runs = pool.install(|| -> Result<Runs> {
        use rayon::prelude::*;
        let done: Vec<RunData> = plan
            .par_iter()
            .with_max_len(1)
            .map(|params| {
                let run = run_one(params, &staged)?;
                bar.inc(1);
                Ok(run)
            })
            .collect::<Result<_>>()?;
        Ok(done.into_iter().map(|run| (run.name.clone(), run)).collect())
    })?;
    let report = pool.install(|| build_report(&runs, &bar))?;
    bar.inc(1);
    write_report(staged.path(), &report, &runs, intro(&runs, args.quick, &report.drawn.skipped))?;
    bar.finish_and_clear();
    let out = staged.commit()?;
    for s in &report.drawn.skipped {
        eprintln!("skipped {s}");
    }
    let (h, d, n) = report.claims.counts();
    eprintln!(
        "{} runs, {} figures, claims: {h} hold, {d} do not hold, {n} not measured; {:.1} s -> {}",
        runs.len(),
        report.drawn.figures.len(),
        start.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

/// The top-level names a reproduce folder may hold (besides dot files).
fn reproduce_names() -> Vec<String> {
    let mut names: Vec<String> =
        ["runs", "claims.json", "claims.md", "index.html"].map(String::from).to_vec();
    let ids = figures::PAPER_FIGURES.iter().map(|f| f.0).chain(["micro-vs-macro", "lyapunov", "rates-sweep"]);
    names.extend(ids.map(|id| format!("{id}.svg")));
    names
}

/// A complete run folder of `params`, read back (None: run it again).
fn complete_run(dir: &Path, params: &agent_sim::CheckedScenario) -> Option<RunData> {
    let toml = std::fs::read_to_string(dir.join("scenario.toml")).ok()?;
    if toml != params.scenario().to_toml_string() {
        return None;
    }
    RunData::from_folder(dir).ok().filter(|r| r.repeats.len() == params.scenario().run.repeats as usize)
}

/// `forager reproduce --resume`.
fn resume(args: &Args, plan: &[agent_sim::CheckedScenario]) -> Result<()> {
    let out = &args.out;
    let allowed = reproduce_names();
    crate::output::resumable_folder(
        out,
        &allowed.iter().map(String::as_str).collect::<Vec<_>>(),
        "a reproduce",
    )?;
    let runs_dir = out.join("runs");
    std::fs::create_dir_all(&runs_dir).with_context(|| format!("creating {}", runs_dir.display()))?;
    let start = Instant::now();
    let bar = progress(plan.len() as u64 + 1);
    bar.set_message("runs");
    let pool = pool(args.jobs)?;
    let done: Vec<(RunData, bool)> = pool.install(|| {
        use rayon::prelude::*;
        plan.par_iter()
            .with_max_len(1)
            .map(|params| -> Result<(RunData, bool)> {
                let dir = runs_dir.join(&params.scenario().name);
                let found = complete_run(&dir, params);
                let result = match found {
                    Some(run) => (run, true),
                    None => {
                        let staged = Staged::nested(&dir)?;
                        let t = Instant::now();
                        let records = agent_sim::run_all(params, false)
                            .with_context(|| format!("running {}", params.scenario().name))?;
                        simout::write_all(staged.path(), params, &records, t.elapsed().as_secs_f64())?;
                        staged.commit()?;
                        (RunData::from_records(params, &records), false)
                    }
                };
                bar.inc(1);
                Ok(result)
            })
            .collect::<Result<_>>()
    })?;
    let reused = done.iter().filter(|d| d.1).count();
    let runs: Runs = done.into_iter().map(|(run, _)| (run.name.clone(), run)).collect();
    // Run folders of another plan would make the folder a mix.
    for entry in std::fs::read_dir(&runs_dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.starts_with('.') && !runs.contains_key(&name) {
            let p = entry.path();
            if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) }
                .with_context(|| format!("removing {}", p.display()))?;
        }
    }
    let report = pool.install(|| build_report(&runs, &bar))?;
    bar.inc(1);
    // The report is written whole beside the runs, then each file renamed
    // into place: an interrupt leaves every file old or new, never torn.
    let staged = Staged::nested(&out.join(".report"))?;
    write_report(staged.path(), &report, &runs, intro(&runs, args.quick, &report.drawn.skipped))?;
    let mut written = Vec::new();
    for entry in std::fs::read_dir(staged.path())? {
        let entry = entry?;
        let target = out.join(entry.file_name());
        std::fs::rename(entry.path(), &target).with_context(|| format!("writing {}", target.display()))?;
        written.push(entry.file_name().to_string_lossy().into_owned());
    }
    drop(staged);
    // A figure an earlier run drew and this one skipped would be stale.
    for name in allowed.iter().filter(|n| *n != "runs" && !written.contains(n)) {
        let p = out.join(name);
        if p.is_file() {
            std::fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        }
    }
    bar.finish_and_clear();
    for s in &report.drawn.skipped {
        eprintln!("skipped {s}");
    }
    let (h, d, n) = report.claims.counts();
    eprintln!(
        "reproduce --resume: {reused} runs reused, {} run; {} figures, claims: {h} hold, {d} do not hold, {n} not measured; {:.1} s -> {}",
        runs.len() - reused,
        report.drawn.figures.len(),
        start.elapsed().as_secs_f64(),
        out.display()
    );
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

    #[test]
    fn quick_plan_scales_events_and_keeps_every_preset() {
        let p = plan(None, true).unwrap();
        assert_eq!(p.len(), agent_sim::presets::all().len());
        for s in &p {
            assert_eq!(s.scenario().run.steps, QUICK_STEPS);
            assert_eq!(s.scenario().run.repeats, QUICK_REPEATS);
        }
        let k = p.iter().find(|s| s.scenario().name == "kidnap-1000").unwrap();
        assert_eq!(k.scenario().events[0].step, 300);
        let full = plan(Some(7), false).unwrap();
        assert!(full.iter().all(|s| s.scenario().run.steps == 2000 && s.scenario().run.repeats == 7));
        assert_eq!(
            full.iter().find(|s| s.scenario().name == "kidnap-1000").unwrap().scenario().events[0].step,
            1000
        );
    }
}
