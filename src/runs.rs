//! One scenario's run in memory, the form the figures, the claims table and
//! the macro part read: the same whether it was just simulated
//! (`forager reproduce`) or read back from a `forager simulate` folder
//! (`forager report`).
//!
//! A [`RunData`] is built in one place, [`RunData::new`], from the typed
//! tables of [`crate::records::run`] ([`RunTables`]): fresh runs through
//! [`RunTables::from_records`], folders through [`RunFolder::read`]. So
//! `report` on the `runs/` folders of a `reproduce` output draws the same
//! bytes, and the rate observations come from [`RunTables::observations`]
//! for both.

use crate::error::{bad_input, Context, Result};
use crate::records::run::{RunFolder, RunTables};
use crate::records::thresholds::{Thresholds, THRESHOLDS};
use agent_sim::{presets, EventAction, Scenario, Task};
use reports::trace::{AppendixARef, RepeatTrace, ScenarioTrace};
use std::collections::BTreeMap;
use std::path::Path;

/// Runs by scenario name (the preset names: `baseline`, `double-both`, ...).
pub type Runs = BTreeMap<String, RunData>;

/// How a run's scenario compares with the preset of its name
/// ([`RunData::preset_match`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PresetMatch {
    /// The preset's scenario, up to how long and how often it ran (the
    /// `[run]` block: steps, repeats, seed), with the preset's event steps
    /// scaled to the run's length as `reproduce --quick` scales them
    /// ([`with_steps`]).
    Matches,
    /// The preset's, except for these fields (dotted keys of
    /// `scenario.toml`, e.g. `swarm.drop_rule`, or `events`).
    Differs(Vec<String>),
    /// No preset has the run's name.
    NoPreset,
}

impl PresetMatch {
    /// True for [`PresetMatch::Matches`].
    pub fn matches(&self) -> bool {
        *self == PresetMatch::Matches
    }

    /// What a reader should know about the run `name`, or `None` when it
    /// matches its preset: "differs from the preset baseline in
    /// swarm.drop_rule" or "no preset is named ...".
    pub fn warning(&self, name: &str) -> Option<String> {
        match self {
            PresetMatch::Matches => None,
            PresetMatch::Differs(fields) => {
                Some(format!("differs from the preset {name} in {}", fields.join(", ")))
            }
            PresetMatch::NoPreset => Some(format!("no preset is named {name}: a scenario of its own")),
        }
    }
}

/// `s` run for `steps` steps: `run.steps` set and every event step scaled
/// by `steps / run.steps` (rounded down), so an event keeps its place in
/// the run (the kidnapping at step 1000 of 2000 is at step 300 of 600).
pub fn with_steps(mut s: Scenario, steps: u64) -> Scenario {
    let full = s.run.steps;
    s.run.steps = steps;
    for e in &mut s.events {
        if let Some(scaled) = (e.step * steps).checked_div(full) {
            e.step = scaled;
        }
    }
    s
}

/// The dotted keys under which `a` and `b` differ (`prefix` in front).
fn differing_keys(prefix: &str, a: &toml::Value, b: &toml::Value, out: &mut Vec<String>) {
    match (a, b) {
        (toml::Value::Table(a), toml::Value::Table(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort_unstable();
            keys.dedup();
            for k in keys {
                let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => differing_keys(&path, x, y, out),
                    _ => out.push(path),
                }
            }
        }
        _ if a == b => {}
        _ => out.push(prefix.to_string()),
    }
}

/// A scenario's run: the tables it wrote and every repeat's counts at steps
/// 0..=steps as f64 series (Figs. 3-10 and the claims are read off those).
#[derive(Debug, Clone, PartialEq)]
pub struct RunData {
    /// Scenario name (the preset name for `reproduce`, `summary.json`'s
    /// `scenario` for a folder).
    pub name: String,
    /// The resolved scenario.
    pub scenario: Scenario,
    /// Its TOML text, as written to `scenario.toml` (shown on the page).
    pub scenario_toml: String,
    /// `runs.csv` and `transitions.csv`.
    pub(crate) tables: RunTables,
    /// The counts of `tables`, per repeat in repeat order, as f64 series.
    pub(crate) repeats: Vec<RepeatTrace>,
    /// `thresholds.csv`, when the run recorded it.
    pub(crate) thresholds: Option<Thresholds>,
}

/// One repeat's counts as the figures' series (the two-task arena).
fn repeat_trace(r: &crate::records::run::RepeatRun) -> RepeatTrace {
    let col = |f: &dyn Fn(&crate::records::run::Counts) -> f64| r.counts.iter().map(f).collect();
    RepeatTrace {
        n_harvesting: col(&|c| f64::from(c.n[0])),
        n_storing: col(&|c| f64::from(c.n[1])),
        cache_objects: col(&|c| f64::from(c.caches[0])),
        task_changes: col(&|c| c.task_changes as f64),
        nest_deliveries: col(&|c| c.nest_deliveries as f64),
    }
}

impl RunData {
    /// The run `name` of `scenario` (whose TOML text is `scenario_toml`)
    /// from its tables. The figures and claims are those of the paper's
    /// two-task arena: tables of another number of tasks are refused.
    pub fn new(name: String, scenario: Scenario, scenario_toml: String, tables: RunTables) -> Result<Self> {
        if tables.tasks.len() != 2 {
            return Err(bad_input(format!(
                "scenario `{name}`: has {} tasks ({}); the report draws the paper's two-task arena (harvesting, storing)",
                tables.tasks.len(),
                tables.tasks.join(", ")
            )));
        }
        let repeats = tables.repeats.iter().map(repeat_trace).collect();
        Ok(RunData { name, scenario, scenario_toml, tables, repeats, thresholds: None })
    }

    /// A `forager simulate` folder read through [`RunFolder::read`], named
    /// by its `summary.json`, with its `thresholds.csv` when there is one.
    pub fn from_folder(folder: RunFolder) -> Result<Self> {
        let dir = folder.path.display().to_string();
        let path = folder.path.join(THRESHOLDS);
        let thresholds = if path.exists() { Some(Thresholds::read(&path)?) } else { None };
        let run = Self::new(folder.summary.scenario, folder.scenario, folder.scenario_toml, folder.tables)
            .with_context(|| dir)?;
        Ok(run.with_thresholds(thresholds))
    }

    /// The run with its recorded thresholds.
    pub fn with_thresholds(mut self, thresholds: Option<Thresholds>) -> Self {
        self.thresholds = thresholds;
        self
    }

    /// `thresholds.csv`, when the run recorded it.
    pub fn thresholds(&self) -> Option<&Thresholds> {
        self.thresholds.as_ref()
    }

    /// Reads the `forager simulate` folder `dir` ([`RunFolder::read`]).
    pub fn read(dir: &Path) -> Result<Self> {
        Self::from_folder(RunFolder::read(dir)?)
    }

    /// `runs.csv` and `transitions.csv` of the run.
    pub fn tables(&self) -> &RunTables {
        &self.tables
    }

    /// Every repeat's counts as f64 series, in repeat order.
    pub fn repeats(&self) -> &[RepeatTrace] {
        &self.repeats
    }

    /// The calibration crate's observations of the run
    /// ([`RunTables::observations`]).
    pub fn observations(&self) -> Result<calibration::Observations> {
        self.tables.observations()
    }

    /// The last step (every repeat holds steps 0..=steps).
    pub fn steps(&self) -> u64 {
        self.repeats.first().map_or(0, |r| r.n_storing.len().saturating_sub(1) as u64)
    }

    /// Steps 0..=steps, as f64 for the figures.
    pub fn t(&self) -> Vec<f64> {
        (0..=self.steps()).map(|s| s as f64).collect()
    }

    /// N at the start.
    pub fn robots(&self) -> f64 {
        self.scenario.swarm.robots as f64
    }

    /// How the run's scenario compares with the preset of its name: the
    /// claims measured on a run that is not its preset say so.
    pub fn preset_match(&self) -> PresetMatch {
        let Some(preset) = presets::get(&self.name) else { return PresetMatch::NoPreset };
        let expected = with_steps(preset.scenario, self.scenario.run.steps);
        let table = |s: &Scenario| {
            let mut v = toml::Value::try_from(s).unwrap_or(toml::Value::Boolean(false));
            if let toml::Value::Table(t) = &mut v {
                // Who ran it how long and how often is not the experiment.
                t.remove("name");
                t.remove("run");
            }
            v
        };
        let mut fields = Vec::new();
        differing_keys("", &table(&self.scenario), &table(&expected), &mut fields);
        if fields.is_empty() {
            PresetMatch::Matches
        } else {
            PresetMatch::Differs(fields)
        }
    }

    /// The step of the first kidnapping of storers, if any (Fig. 10).
    pub fn kidnap_step(&self) -> Option<u64> {
        self.scenario
            .events
            .iter()
            .filter(|e| e.action == EventAction::Kidnap && e.task == Task::STORING)
            .map(|e| e.step)
            .min()
    }

    /// The figures' trace, labelled `label`, with the Appendix A lines.
    ///
    /// Eq. (24) is drawn for N at the start; after a kidnapping it is drawn
    /// again, from the event on, for N = the mean number of robots left
    /// (the fraction r_s / (r_s + r_h) does not change; see
    /// MODEL.md §6).
    pub fn trace(&self, label: &str) -> Result<ScenarioTrace> {
        let a = &self.scenario.arena;
        let (r_s, r_h) = (a.cache_outer_radius, a.harvest_outer_radius);
        let objects = self.scenario.swarm.objects as f64;
        let tr = ScenarioTrace::from_repeats(label, self.t(), &self.repeats)
            .with_context(|| format!("scenario {}", self.name))?;
        let whole = AppendixARef::eq24(r_s, r_h, self.robots(), objects);
        let end = self.steps() as f64;
        Ok(match self.kidnap_step() {
            None => tr.with_appendix_a(whole),
            Some(ev) => {
                let left = tr.n_harvesting.mean.last().copied().unwrap_or(0.0)
                    + tr.n_storing.mean.last().copied().unwrap_or(0.0);
                let before = AppendixARef { t_range: Some((0.0, ev as f64)), ..whole };
                let after = AppendixARef {
                    t_range: Some((ev as f64, end)),
                    ..AppendixARef::eq24(r_s, r_h, left, objects)
                };
                tr.with_appendix_a(before).with_appendix_a(after)
            }
        })
    }

    /// A run of `scenario` given by its series alone (no tables), for
    /// tests of the figures and claims on hand-made curves.
    #[cfg(test)]
    pub(crate) fn from_traces(name: &str, scenario: Scenario, repeats: Vec<RepeatTrace>) -> Self {
        RunData {
            name: name.into(),
            scenario_toml: scenario.to_toml_string(),
            scenario,
            tables: RunTables { tasks: vec!["harvesting".into(), "storing".into()], repeats: vec![] },
            repeats,
            thresholds: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::run::write_folder;
    use agent_sim::CheckedScenario;

    fn params(steps: u64, repeats: u32) -> CheckedScenario {
        let mut sc = agent_sim::presets::get("kidnap-1000").unwrap().scenario;
        sc.run.steps = steps;
        sc.run.repeats = repeats;
        sc.events[0].step = steps / 2;
        sc.check().unwrap()
    }

    fn fresh(p: &CheckedScenario, tables: RunTables) -> RunData {
        let s = p.scenario().clone();
        RunData::new(s.name.clone(), s.clone(), s.to_toml_string(), tables).unwrap()
    }

    #[test]
    fn a_folder_reads_back_to_the_same_run() {
        let p = params(80, 2);
        let tables = RunTables::from_records(&agent_sim::run_all(&p, false).unwrap());
        let dir = std::env::temp_dir().join(format!("forager-runs-data-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write_folder(&dir, &p, &tables, 0.0).unwrap();
        let fresh = fresh(&p, tables);
        let read = RunData::read(&dir);
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(read.unwrap(), fresh);
        assert_eq!(fresh.t().len(), 81);
        assert_eq!(fresh.steps(), 80);
        assert_eq!(fresh.kidnap_step(), Some(40));
    }

    #[test]
    fn kidnap_gets_appendix_a_before_and_after_the_event() {
        let p = params(60, 1);
        let run = fresh(&p, RunTables::from_records(&agent_sim::run_all(&p, false).unwrap()));
        let tr = run.trace("k").unwrap();
        assert_eq!(tr.appendix_a.len(), 2);
        assert_eq!(tr.appendix_a[0].t_range, Some((0.0, 30.0)));
        assert!((tr.appendix_a[0].n_storing - 18.75).abs() < 1e-12);
        // Same fraction 3/8 after the event, of the robots left.
        let after = &tr.appendix_a[1];
        assert!((after.n_storing / after.robots - 0.375).abs() < 1e-12);
        assert!(after.robots <= 50.0);
    }

    #[test]
    fn a_run_is_its_preset_up_to_steps_repeats_and_seed() {
        let run = |s: Scenario| RunData::from_traces(&s.name.clone(), s, vec![]);
        let preset = |name: &str| agent_sim::presets::get(name).unwrap().scenario;
        assert_eq!(run(preset("baseline")).preset_match(), PresetMatch::Matches);
        // reproduce --quick's plan: 600 steps, 3 repeats, the event scaled to step 300.
        let mut quick = with_steps(preset("kidnap-1000"), 600);
        quick.run.repeats = 3;
        quick.run.seed = 7;
        assert_eq!(quick.events[0].step, 300);
        assert!(run(quick.clone()).preset_match().matches());
        // The event elsewhere is another experiment.
        quick.events[0].step = 200;
        assert_eq!(run(quick).preset_match(), PresetMatch::Differs(vec!["events".into()]));
        let uniform_path = preset("baseline").with_set("swarm.drop_rule=uniform-path").unwrap();
        let m = run(uniform_path).preset_match();
        assert_eq!(m, PresetMatch::Differs(vec!["swarm.drop_rule".into()]));
        assert_eq!(m.warning("baseline").unwrap(), "differs from the preset baseline in swarm.drop_rule");
        let two = preset("arena-15").with_set("swarm.robots=60").unwrap().with_set("policy.eta=2").unwrap();
        assert_eq!(
            run(two).preset_match(),
            PresetMatch::Differs(vec!["policy.eta".into(), "swarm.robots".into()])
        );
        let own = Scenario { name: "my run".into(), ..preset("baseline") };
        assert_eq!(run(own).preset_match(), PresetMatch::NoPreset);
        assert_eq!(PresetMatch::Matches.warning("baseline"), None);
    }

    #[test]
    fn tables_of_another_number_of_tasks_are_refused() {
        let tables = RunTables { tasks: vec!["a".into(), "b".into(), "c".into()], repeats: vec![] };
        let e = RunData::new("chain".into(), Scenario::default(), String::new(), tables).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("3 tasks"), "{e}");
    }
}
