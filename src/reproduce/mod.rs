//! `forager reproduce` and `forager report` as library calls: every preset
//! of the paper, the macro model and the rate fits; every figure, the
//! claims table and one `index.html`.
//!
//! Layout of a reproduce folder (written whole through a staging folder by
//! [`run`], so a failed run leaves nothing half-written):
//!
//! ```text
//! DIR/runs/<preset>/   the `forager simulate` output of each preset
//! DIR/fig2.svg ... DIR/fig10.svg, DIR/micro-vs-macro.svg, DIR/lyapunov.svg, DIR/rates-sweep.svg
//! DIR/run-chain-3-{counts,lyapunov,arena}.svg, DIR/run-chain-4-*.svg   the chains' figures
//! DIR/claims.json, DIR/claims.md, DIR/index.html
//! ```
//!
//! Every file but the `performance` block of each `summary.json` is a
//! function of the plan ([`plan`]: the presets, `repeats` and `quick`)
//! alone. With [`Options::resume`], [`run`] works in place instead: each
//! missing run is staged on its own, complete ones are read back through
//! [`crate::records::run::RunFolder`], and the report files are renamed in
//! one by one, so it ends with the same files as a fresh run. [`report`]
//! draws the same report from existing simulate folders, preset or not,
//! and the figures of each run besides ([`Figures::PaperAndEachRun`],
//! `DIR/run-<name>-*.svg`).
//!
//! The steps: [`run_one`] per preset (a [`RunData`] in memory), then
//! [`build_report`] ([`crate::figures`], [`macro_part`], [`run_figures`],
//! [`crate::claims`]) and [`write_report`].

pub mod macro_part;

use crate::chains::{chain_report, figure_stem, ChainRun, CHAIN_FIGURES};
use crate::claims::{self, MacroFindings};
use crate::error::{bad_input, Context, Result};
use crate::figures::{self, Drawn, FigureOut, MACRO_FIGURES, PAPER_FIGURES};
use crate::output::{resumable_folder, Staged};
use crate::records::claims::{self as claims_json, CLAIMS};
use crate::records::run::{write_folder, RunFolder, RunTables};
use crate::records::thresholds::Thresholds;
use crate::runs::{with_steps, RunData, Runs};
use crate::scenario::check;
use agent_sim::CheckedScenario;
use reports::claims::ClaimsTable;
use reports::page::{Embed, PageFigure, ReportPage, ScenarioText};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Steps of a `--quick` run.
pub const QUICK_STEPS: u64 = 600;
/// Repeats of a `--quick` run.
pub const QUICK_REPEATS: u32 = 3;

/// The scenarios to run: every preset of the paper, then the chains
/// (`chain-3`, `chain-4`: issue 12), with `quick` (a smoke run: 3 repeats
/// of 600 steps, event steps scaled by 600 / 2000; the chains shortened
/// alike) and `repeats` applied.
pub fn plan(repeats: Option<u32>, quick: bool) -> Result<Vec<CheckedScenario>> {
    // The paper's experiments and Section VI's strategy without
    // partitioning (its conclusion's comparison); not the chains.
    agent_sim::presets::all()
        .into_iter()
        .chain(agent_sim::presets::strategies())
        .chain(agent_sim::presets::chains())
        .map(|p| {
            let mut s = p.scenario;
            if quick {
                s = with_steps(s, QUICK_STEPS);
                s.run.repeats = QUICK_REPEATS;
            }
            if let Some(r) = repeats {
                s.run.repeats = r;
            }
            check(s)
        })
        .collect()
}

/// What a reproduce tells its caller while it runs (the CLI shows a
/// progress bar on a terminal): one step per run of the plan, then one for
/// the report. Every method does nothing by default; `()` is the silent
/// observer.
pub trait Progress: Sync {
    /// What is being done now ("runs", "figures", ...).
    fn stage(&self, _what: &str) {}
    /// One more step done.
    fn step(&self) {}
}

impl Progress for () {}

/// Everything `reproduce` and `report` write beside the runs: the figures,
/// the claims table and the page.
#[derive(Debug)]
pub struct Report {
    /// The figures, in page order, and those skipped with the reason.
    pub drawn: Drawn,
    /// The macro part's findings the claims read.
    pub findings: MacroFindings,
    /// The claims table: the paper's rows, then each chain's
    /// ([`crate::chains::CHAIN_CLAIMS`]).
    pub claims: ClaimsTable,
    /// The page as written (`None` until [`write_report`]); a later
    /// section (the readings) is added to it and the page written again.
    pub page: Option<ReportPage>,
    /// How many rows at the end of `claims` are the chains'.
    pub chain_rows: usize,
}

impl Report {
    /// The claims table without the chains' rows: the paper's rows, which
    /// the readings registry compares.
    pub fn paper_claims(&self) -> ClaimsTable {
        let n = self.claims.claims.len() - self.chain_rows;
        ClaimsTable { claims: self.claims.claims[..n].to_vec() }
    }

    /// Adds the figures and claims rows of each of `chains`, in order.
    pub fn add_chains(&mut self, chains: &[ChainRun]) -> Result<()> {
        use rayon::prelude::*;
        let each: Vec<_> =
            chains.par_iter().map(|c| chain_report(c, &figure_stem(&c.name))).collect::<Result<_>>()?;
        for c in each {
            self.chain_rows += c.claims.len();
            self.drawn.figures.extend(c.figures);
            self.claims.claims.extend(c.claims);
        }
        Ok(())
    }
}

/// The page's sentence naming the chains run, if any.
fn chains_intro(chains: &[ChainRun]) -> Option<String> {
    let text: Vec<String> = chains
        .iter()
        .map(|c| {
            format!(
                "{} ({} tasks, {} repeats x {} steps, seed {})",
                c.name,
                c.tasks().len(),
                c.repeats(),
                c.steps(),
                c.scenario.run.seed
            )
        })
        .collect();
    (!chains.is_empty()).then(|| format!("Chains: {}.", text.join(", ")))
}

/// What [`run`] or [`report`] did.
#[derive(Debug)]
pub struct Outcome {
    /// The output folder.
    pub out: PathBuf,
    /// The runs the report was drawn from.
    pub runs: usize,
    /// Of those, the complete folders a resumed [`run`] reused (0 otherwise).
    pub reused: usize,
    /// The report written.
    pub report: Report,
}

impl Outcome {
    /// "F figures, claims: H hold, D do not hold, N not measured": the
    /// tally the CLI prints.
    pub fn tally(&self) -> String {
        format!("{} figures, claims: {}", self.report.drawn.figures.len(), self.report.claims.tally_text())
    }
}

/// A run of the plan in memory: two tasks (the paper's figures and claims
/// read it) or a chain ([`crate::chains`]).
#[derive(Debug)]
pub enum PlanRun {
    /// A two-task run.
    Two(RunData),
    /// A chain of M >= 3 tasks.
    Chain(ChainRun),
}

impl PlanRun {
    /// A two-task run with its recorded thresholds (the threshold figures
    /// read them); a chain's are in its folder only.
    fn with_thresholds(self, thresholds: Option<Thresholds>) -> Self {
        match self {
            PlanRun::Two(run) => PlanRun::Two(run.with_thresholds(thresholds)),
            chain => chain,
        }
    }
}

/// One preset: simulate it and write `runs/<name>/` of `staged` (created
/// under the staging lock, so that Ctrl-C cannot race the folder's
/// creation); the run in memory. (One function per run, so that a resumed
/// [`run`] can skip finished ones.)
pub fn run_one(params: &CheckedScenario, staged: &Staged) -> Result<PlanRun> {
    let name = &params.scenario().name;
    let (tables, thresholds, wall) = simulate(params)?;
    let dir = staged.subdir(&format!("runs/{name}"))?;
    write_folder(&dir, params, &tables, wall)?;
    if let Some(t) = &thresholds {
        t.write(&dir)?;
    }
    Ok(fresh_run(params, tables)?.with_thresholds(thresholds))
}

/// The period of `thresholds.csv` in every run of a reproduce: 20 rows
/// per robot and repeat for 2000 steps plus the start, about 0.3 MB for the
/// baseline's 50 robots and 20 repeats (`forager simulate
/// --record-thresholds 100`), fine enough for the thresholds' spread over
/// time and the final threshold of each robot.
pub const THRESHOLD_EVERY: u64 = 100;

/// All repeats of `params` with their thresholds, and the wall time they took.
pub(crate) fn simulate(params: &CheckedScenario) -> Result<(RunTables, Option<Thresholds>, f64)> {
    let start = Instant::now();
    let records = agent_sim::run_all_recording(params, false, Some(THRESHOLD_EVERY))
        .with_context(|| format!("running {}", params.scenario().name))?;
    let wall = start.elapsed().as_secs_f64();
    Ok((RunTables::from_records(&records), Thresholds::from_records(&records, params.tasks()), wall))
}

fn fresh_run(params: &CheckedScenario, tables: RunTables) -> Result<PlanRun> {
    if params.tasks() > 2 {
        return Ok(PlanRun::Chain(ChainRun::from_run(params, tables)));
    }
    let s = params.scenario();
    RunData::new(s.name.clone(), s.clone(), s.to_toml_string(), tables).map(PlanRun::Two)
}

/// Which figures a report draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Figures {
    /// The paper's layouts whose presets are present and the macro part's
    /// figures (`forager reproduce`).
    #[default]
    Paper,
    /// Those, then the figures of each run, preset or not ([`run_figures`];
    /// `forager report`).
    PaperAndEachRun,
}

/// Figures, macro part and claims from the runs at hand.
pub fn build_report(runs: &Runs, which: Figures, progress: &dyn Progress) -> Result<Report> {
    use rayon::prelude::*;
    progress.stage("figures");
    let mut drawn = figures::paper_figures(runs)?;
    let thresholds = figures::threshold_figures(runs)?;
    drawn.figures.extend(thresholds.figures);
    drawn.skipped.extend(thresholds.skipped);
    progress.stage("macro model and fits");
    let macro_out = macro_part::run(runs)?;
    drawn.figures.extend(macro_out.figures);
    drawn.skipped.extend(macro_out.skipped);
    if which == Figures::PaperAndEachRun {
        progress.stage("figures of each run");
        let stems = figures::run_stems(runs);
        let each: Vec<Drawn> =
            runs.par_iter().map(|(name, run)| run_figures(run, &stems[name])).collect::<Result<_>>()?;
        for d in each {
            drawn.figures.extend(d.figures);
            drawn.skipped.extend(d.skipped);
        }
    }
    let claims = claims::table(runs, &macro_out.findings);
    Ok(Report { drawn, findings: macro_out.findings, claims, page: None, chain_rows: 0 })
}

/// The figures of one run, whatever its scenario, in page order: its
/// tasks and activity over time ([`figures::run_counts`]), the macro model
/// fitted to it and V(t) ([`macro_part::run_figures`]), the arena at the
/// start and the end ([`figures::run_arena`]). Their files are `stem-*.svg`.
pub fn run_figures(run: &RunData, stem: &str) -> Result<Drawn> {
    let mut d = Drawn { figures: figures::run_counts(run, stem)?, skipped: Vec::new() };
    macro_part::run_figures(run, stem, &mut d.figures, &mut d.skipped);
    d.figures.push(figures::run_arena(run, stem)?);
    Ok(d)
}

/// Writes the figures, `claims.json`, `claims.md` and `index.html` into
/// `dir`, the page opening with `intro`; the page is kept in `report`.
pub fn write_report(
    dir: &Path,
    report: &mut Report,
    runs: &Runs,
    chains: &[ChainRun],
    intro: Vec<String>,
) -> Result<()> {
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))
    };
    for f in &report.drawn.figures {
        write(&f.file(), &f.svg)?;
    }
    write(CLAIMS, &claims_json::to_json(&report.claims)?)?;
    write("claims.md", &report.claims.to_markdown())?;
    let notes: Vec<(String, Option<String>)> =
        runs.values().map(|r| (r.name.clone(), r.preset_match().warning(&r.name))).collect();
    let page = ReportPage {
        title: "forager: Lee, Vaughan & Kim, task allocation into a foraging task, reproduced".into(),
        intro,
        warnings: notes
            .iter()
            .filter_map(|(name, note)| note.as_ref().map(|n| run_warning(name, n)))
            .collect(),
        claims: Some(report.claims.clone()),
        figures: report.drawn.figures.iter().map(page_figure).collect(),
        scenarios: runs
            .values()
            .zip(notes)
            .map(|(r, (_, note))| ScenarioText {
                name: r.name.clone(),
                text: r.scenario_toml.clone(),
                note: note.map(|n| format!("This run {n}.")),
            })
            .chain(chains.iter().map(|c| ScenarioText {
                name: c.name.clone(),
                text: c.scenario_toml.clone(),
                note: None,
            }))
            .collect(),
        readings: None,
    };
    write("index.html", &page.to_html()?)?;
    report.page = Some(page);
    Ok(())
}

/// The page's warning about run `name`, which `note`
/// ([`crate::runs::PresetMatch::warning`]).
fn run_warning(name: &str, note: &str) -> String {
    format!(
        "Run {name} {note}: the claims measured on it are marked \"not the preset\" in the table \
         (scenario_matches_preset: false in claims.json) and are not the paper's experiment."
    )
}

fn page_figure(f: &FigureOut) -> PageFigure {
    let group = match &f.run {
        Some(run) => format!("Run {run}"),
        None if PAPER_FIGURES.iter().any(|p| p.0 == f.id) => "The paper's figures".into(),
        None => "forager's macro model and fits".into(),
    };
    PageFigure { id: f.id.clone(), caption: f.caption.clone(), embed: Embed::File(f.file()), group }
}

/// The page's opening paragraphs: what was run (no wall time: the page is
/// the same bytes for the same inputs) and, for `which`, what is drawn.
pub fn intro(runs: &Runs, which: Figures, quick: bool, skipped: &[String]) -> Vec<String> {
    let what = match which {
        Figures::Paper => {
            "Every figure of the paper regenerated from forager's agent-based simulation, the \
             macroscopic model dx/dt = K x with rates fitted to the micro runs, and a table of the \
             paper's claims with forager's measured values."
        }
        Figures::PaperAndEachRun => {
            "forager report of the runs below: for each run its tasks, cache, task \
             changes and deliveries over time, the macroscopic model dx/dt = K x with rates fitted to \
             it, V(t) and the arena; the paper's figures whose presets are present; and a table of the \
             paper's claims with forager's measured values, each naming the run it was measured on."
        }
    };
    let mut p = vec![format!(
        "{what} Tests and tolerances are fixed in code before the data is read \
         (src/claims/specs.rs); a claim that does not hold is a result."
    )];
    let runs_text: Vec<String> = runs
        .values()
        .map(|r| {
            format!(
                "{} ({} repeats x {} steps, seed {})",
                r.name,
                r.repeats().len(),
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

/// The two-task runs by name and the chains (in plan order), from `done`.
fn by_name(done: Vec<PlanRun>) -> (Runs, Vec<ChainRun>) {
    let (mut runs, mut chains) = (Runs::new(), Vec::new());
    for run in done {
        match run {
            PlanRun::Two(run) => drop(runs.insert(run.name.clone(), run)),
            PlanRun::Chain(chain) => chains.push(chain),
        }
    }
    (runs, chains)
}

/// How [`run`] runs its plan.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Options {
    /// The plan is a `--quick` smoke run (only the page's words change).
    pub quick: bool,
    /// Continue the reproduce in the output folder instead of replacing it.
    pub resume: bool,
}

/// Runs `plan` into `out` on `pool`, telling `progress`.
///
/// Fresh (without `opts.resume`), the folder is replaced whole on success.
/// Presets run in parallel as well as their repeats (nested rayon tasks),
/// so a machine with more cores than repeats stays busy; each run depends
/// only on its scenario, so the files are the same for any pool.
///
/// With `opts.resume` it continues an interrupted or partial reproduce in
/// `out`: reuses every complete `runs/<preset>/` whose `scenario.toml` is
/// the one planned, runs the others (each staged on its own), removes run
/// folders of another plan, then redraws the figures, claims and page,
/// each file renamed into place. The result is the same files as a fresh
/// run. A folder that is not a reproduce output is refused as bad input,
/// untouched.
pub fn run(
    plan: &[CheckedScenario],
    out: &Path,
    pool: &rayon::ThreadPool,
    opts: &Options,
    progress: &dyn Progress,
) -> Result<Outcome> {
    let job = Job { plan, out, quick: opts.quick, pool, progress };
    if opts.resume {
        job.resume()
    } else {
        job.fresh()
    }
}

/// One call of [`run`].
struct Job<'a> {
    plan: &'a [CheckedScenario],
    out: &'a Path,
    quick: bool,
    pool: &'a rayon::ThreadPool,
    progress: &'a dyn Progress,
}

impl Job<'_> {
    /// `each(params)` for every run of the plan, in parallel, one progress
    /// step each; the results in plan order.
    fn each_run<T: Send>(&self, each: impl Fn(&CheckedScenario) -> Result<T> + Sync) -> Result<Vec<T>> {
        use rayon::prelude::*;
        self.progress.stage("runs");
        self.pool.install(|| {
            self.plan
                .par_iter()
                .with_max_len(1)
                .map(|params| {
                    let done = each(params)?;
                    self.progress.step();
                    Ok(done)
                })
                .collect()
        })
    }

    /// The report of `runs` and `chains`, written into `dir`.
    fn report(&self, runs: &Runs, chains: &[ChainRun], dir: &Path) -> Result<Report> {
        let mut report = self.pool.install(|| -> Result<Report> {
            let mut report = build_report(runs, Figures::Paper, self.progress)?;
            self.progress.stage("chains");
            report.add_chains(chains)?;
            Ok(report)
        })?;
        self.progress.step();
        let mut intro = intro(runs, Figures::Paper, self.quick, &report.drawn.skipped);
        intro.extend(chains_intro(chains));
        write_report(dir, &mut report, runs, chains, intro)?;
        Ok(report)
    }

    fn fresh(&self) -> Result<Outcome> {
        let staged = Staged::new(self.out)?;
        staged.subdir("runs")?;
        let (runs, chains) = by_name(self.each_run(|params| run_one(params, &staged))?);
        let report = self.report(&runs, &chains, staged.path())?;
        let out = staged.commit()?;
        Ok(Outcome { out, runs: runs.len() + chains.len(), reused: 0, report })
    }

    fn resume(&self) -> Result<Outcome> {
        let out = self.out;
        let allowed = reproduce_names();
        resumable_folder(out, &allowed.iter().map(String::as_str).collect::<Vec<_>>(), "a reproduce")?;
        let runs_dir = out.join("runs");
        std::fs::create_dir_all(&runs_dir).with_context(|| format!("creating {}", runs_dir.display()))?;
        let done = self.each_run(|params| -> Result<(PlanRun, bool)> {
            let dir = runs_dir.join(&params.scenario().name);
            if let Some(run) = complete_run(&dir, params) {
                return Ok((run, true));
            }
            let staged = Staged::nested(&dir)?;
            let (tables, thresholds, wall) = simulate(params)?;
            write_folder(staged.path(), params, &tables, wall)?;
            if let Some(t) = &thresholds {
                t.write(staged.path())?;
            }
            staged.commit()?;
            Ok((fresh_run(params, tables)?.with_thresholds(thresholds), false))
        })?;
        let reused = done.iter().filter(|d| d.1).count();
        let (runs, chains) = by_name(done.into_iter().map(|(run, _)| run).collect());
        let names: Vec<&str> =
            runs.keys().map(String::as_str).chain(chains.iter().map(|c| c.name.as_str())).collect();
        remove_other_runs(&runs_dir, &names)?;
        // The report is written whole beside the runs, then each file renamed
        // into place: an interrupt leaves every file old or new, never torn.
        let staged = Staged::nested(&out.join(".report"))?;
        let report = self.report(&runs, &chains, staged.path())?;
        let mut written = Vec::new();
        for entry in std::fs::read_dir(staged.path())? {
            let entry = entry?;
            let target = out.join(entry.file_name());
            std::fs::rename(entry.path(), &target)
                .with_context(|| format!("writing {}", target.display()))?;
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
        Ok(Outcome { out: out.to_path_buf(), runs: runs.len() + chains.len(), reused, report })
    }
}

/// The top-level names a reproduce folder may hold (besides dot files).
pub fn reproduce_names() -> Vec<String> {
    let mut names: Vec<String> = ["runs", CLAIMS, "claims.md", "index.html"].map(String::from).to_vec();
    let ids = PAPER_FIGURES.iter().map(|f| f.0).chain(MACRO_FIGURES);
    names.extend(ids.map(|id| format!("{id}.svg")));
    for run in figures::THRESHOLD_RUNS {
        names.extend([format!("thresholds-{run}.svg"), format!("specialisation-{run}.svg")]);
    }
    for chain in agent_sim::presets::chains() {
        let stem = figure_stem(chain.name);
        names.extend(CHAIN_FIGURES.iter().map(|kind| format!("{stem}-{kind}.svg")));
    }
    names
}

/// A complete run folder of `params`, read back through
/// [`RunFolder::read`] (None: run it again): its `scenario.toml` is the one
/// planned and it holds every planned repeat.
fn complete_run(dir: &Path, params: &CheckedScenario) -> Option<PlanRun> {
    // A reproduce run records its thresholds: a folder without them is redone.
    if !dir.join(crate::records::thresholds::THRESHOLDS).exists() {
        return None;
    }
    let folder = RunFolder::read(dir).ok()?;
    let s = params.scenario();
    if folder.scenario_toml != s.to_toml_string() || folder.tables.repeats.len() != s.run.repeats as usize {
        return None;
    }
    if params.tasks() > 2 {
        return ChainRun::from_folder(folder).ok().map(PlanRun::Chain);
    }
    RunData::from_folder(folder).ok().map(PlanRun::Two)
}

/// Removes what `runs_dir` holds besides the runs `names` (and dot files):
/// run folders of another plan would make the folder a mix.
fn remove_other_runs(runs_dir: &Path, names: &[&str]) -> Result<()> {
    for entry in std::fs::read_dir(runs_dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.starts_with('.') && !names.contains(&name.as_str()) {
            let p = entry.path();
            if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) }
                .with_context(|| format!("removing {}", p.display()))?;
        }
    }
    Ok(())
}

/// The `forager simulate` folders `dirs`, by the scenario of their
/// `summary.json`; the same scenario twice is refused.
pub fn read_runs(dirs: &[PathBuf]) -> Result<Runs> {
    let mut runs = Runs::new();
    for dir in dirs {
        let run = RunData::read(dir)?;
        if let Some(other) = runs.get(&run.name) {
            return Err(bad_input(format!(
                "--from {}: scenario `{}` is already given ({} repeats); give each scenario once",
                dir.display(),
                run.name,
                other.repeats().len()
            )));
        }
        runs.insert(run.name.clone(), run);
    }
    Ok(runs)
}

/// `forager report`: the figures, claims and page of [`run`] drawn from the
/// simulate folders `from` into `out` (replaced whole on success), and the
/// figures of every run ([`run_figures`]), whatever its scenario. A paper
/// figure whose runs are missing is skipped (listed in the report's
/// `drawn.skipped`), a claim whose runs are missing is "not measured", a
/// claim measured on a run that is not the preset of its name is flagged
/// (`scenario_matches_preset: false`), and so is the run on the page.
///
/// A chain folder (M >= 3 tasks) adds its own figures and claims rows
/// ([`crate::chains::chain_report`]) after those of the two-task runs.
pub fn report(from: &[PathBuf], out: &Path) -> Result<Outcome> {
    let (two, chains) = split_chains(from)?;
    let runs = read_runs(&two)?;
    let staged = Staged::new(out)?;
    let mut report = build_report(&runs, Figures::PaperAndEachRun, &())?;
    let mut names: Vec<String> = runs.keys().cloned().collect();
    for chain in &chains {
        if names.contains(&chain.name) {
            return Err(bad_input(format!(
                "--from: scenario `{}` is given twice; give each scenario once",
                chain.name
            )));
        }
        names.push(chain.name.clone());
    }
    report.add_chains(&chains)?;
    let mut intro = intro(&runs, Figures::PaperAndEachRun, false, &report.drawn.skipped);
    intro.extend(chains_intro(&chains));
    write_report(staged.path(), &mut report, &runs, &chains, intro)?;
    let out = staged.commit()?;
    Ok(Outcome { out, runs: runs.len() + chains.len(), reused: 0, report })
}

/// The folders of `from` that hold two tasks, and the chains read.
fn split_chains(from: &[PathBuf]) -> Result<(Vec<PathBuf>, Vec<crate::chains::ChainRun>)> {
    let (mut two, mut chains) = (Vec::new(), Vec::new());
    for dir in from {
        let folder = RunFolder::read(dir)?;
        if folder.tables.tasks.len() > 2 {
            chains.push(crate::chains::ChainRun::from_folder(folder)?);
        } else {
            two.push(dir.clone());
        }
    }
    Ok((two, chains))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_plan_scales_events_and_keeps_every_preset() {
        let p = plan(None, true).unwrap();
        assert_eq!(
            p.len(),
            agent_sim::presets::all().len()
                + agent_sim::presets::strategies().len()
                + agent_sim::presets::chains().len()
        );
        for s in &p {
            assert_eq!(s.scenario().run.steps, QUICK_STEPS);
            assert_eq!(s.scenario().run.repeats, QUICK_REPEATS);
        }
        let k = p.iter().find(|s| s.scenario().name == "kidnap-1000").unwrap();
        assert_eq!(k.scenario().events[0].step, 300);
        let full = plan(Some(7), false).unwrap();
        let steps = |name: &str| agent_sim::presets::get(name).unwrap().scenario.run.steps;
        assert!(full.iter().all(|s| s.scenario().run.steps == steps(&s.scenario().name)));
        assert!(full.iter().all(|s| s.scenario().run.repeats == 7));
        assert_eq!(full.iter().filter(|s| s.tasks() > 2).count(), 2);
        assert_eq!(
            full.iter().find(|s| s.scenario().name == "kidnap-1000").unwrap().scenario().events[0].step,
            1000
        );
    }

    #[test]
    fn a_reproduce_folder_may_hold_every_figure_and_the_tables() {
        let names = reproduce_names();
        for n in ["runs", "claims.json", "claims.md", "index.html", "fig2.svg", "fig10.svg", "lyapunov.svg"] {
            assert!(names.contains(&n.to_string()), "{n}");
        }
        assert!(names.contains(&"thresholds-baseline.svg".to_string()));
        assert!(names.contains(&"specialisation-baseline.svg".to_string()));
        assert_eq!(
            names.len(),
            4 + PAPER_FIGURES.len()
                + MACRO_FIGURES.len()
                + 2 * figures::THRESHOLD_RUNS.len()
                + 2 * CHAIN_FIGURES.len()
        );
        assert!(names.contains(&"run-chain-4-lyapunov.svg".to_string()));
    }
}
