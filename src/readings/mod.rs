//! Reading sensitivity: the claims table under every reasonable reading of
//! the paper's ambiguous sentences (issue 13).
//!
//! Every ambiguous reading that moves numbers is a named scenario option,
//! listed once in [`REGISTRY`] (MODEL.md's "Readings registry" table lists
//! the same entries; a test checks that). [`run`] runs the paper's
//! experiments under the default readings (the entry named `default`) and
//! under each alternative reading one at a time (that option off its
//! default, all others at default), and judges every claim under each:
//! a claim is `robust` when its verdict is the same under every reading.
//!
//! `readings.json` ([`ReadingsTable`], one writer and one reader) is the
//! contract: `{"readings": [{"name", "option", "value"}...], "claims":
//! [{"id", "robust", "by_reading": [{"reading", "measured", "verdict"}...]}...]}`.
//!
//! [`figures`] draws Fig. 3(a) and the storing fraction of Fig. 8 with one
//! line per reading of the drop rule (`readings-fig3a-drop_rule.svg`,
//! `readings-fig8-drop_rule.svg`, beside readings.md).

pub mod figures;

use crate::claims;
use crate::error::{bad_input, Context, Result};
use crate::reproduce::macro_part;
use crate::runs::{RunData, Runs};
use agent_sim::CheckedScenario;
use figures::{Curves, ReadingFigure};
use reports::claims::{ClaimsTable, Verdict};
use reports::number::sig4;
use reports::page::{Embed, PageFigure, ReadingsRow, ReadingsSection, ReportPage};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// One ambiguous reading of the paper: a scenario option, its default and
/// the other values a reasonable reader could choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ambiguity {
    /// The scenario option, `section.key`.
    pub option: &'static str,
    /// Its default (the value `forager presets --show baseline` prints).
    pub default: &'static str,
    /// The other readings, as option values.
    pub alternatives: &'static [&'static str],
    /// The sentences that admit more than one reading.
    pub sentences: &'static str,
}

/// Every reading of the paper that is a choice and moves numbers.
pub const REGISTRY: &[Ambiguity] = &[
    Ambiguity {
        option: "swarm.drop_rule",
        default: "on-entry",
        alternatives: &["uniform-path"],
        sentences: "Sec. II-A \"A robot that arrives at the cache area ... drops its food object\"; \
                    Sec. IV-A \"They drop their object at random locations along the path to the light source\"; \
                    Sec. IV-B \"When robot i with a food object arrives in the transfer area, it drops the object\"",
    },
    Ambiguity {
        option: "policy.decision",
        default: "probabilistic",
        alternatives: &["argmax"],
        sentences: "Sec. II-B \"Each robot decides to change the current task or not, relying on the probability \
                    obtained from Eq. (4). A robot can change the currently assigned task to task j if the \
                    probability of task j is the largest among all tasks\"",
    },
    Ambiguity {
        option: "policy.known_target_count",
        default: "in-ring",
        alternatives: &["all-storers"],
        sentences: "Sec. V-A, Eq. (19): \"assuming each robot knows the desired number of robots remaining in \
                    the transfer area ... the threshold can be updated depending only on the current number of \
                    robots in the transfer area\", with n_bar from Eq. (20)/(24), which counts every storer",
    },
    Ambiguity {
        option: "swarm.speed_reading",
        default: "mean",
        alternatives: &["max"],
        sentences: "Sec. IV-B \"The maximum moving speed of robots is 10 cm per time step\" with \"maximum 10% \
                    random noise signals are added to ... motor control\": 10 cm is the wheels' mean (top 11 cm) \
                    or their top (mean 9.1 cm)",
    },
    Ambiguity {
        option: "swarm.bearing_noise_scale_deg",
        default: "90",
        alternatives: &["180", "360"],
        sentences: "Sec. IV-B \"maximum 10% random noise signals are added to sensor data\": 10 % of which angle \
                    for a bearing (a quarter, a half or a whole turn: up to 9, 18 or 36 deg)",
    },
];

/// One reading to run: all options at default (`default`) or one off it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reading {
    /// `default`, or `<option>=<value>`.
    pub name: String,
    /// The option set off its default (empty for `default`).
    pub option: String,
    /// Its value (empty for `default`).
    pub value: String,
}

impl Reading {
    fn default_reading() -> Self {
        Reading { name: "default".into(), option: String::new(), value: String::new() }
    }

    fn alternative(option: &str, value: &str) -> Self {
        Reading { name: format!("{option}={value}"), option: option.into(), value: value.into() }
    }
}

/// The readings `--readings` names: `all`, or options of [`REGISTRY`]
/// separated by commas (by `section.key` or by the key alone, e.g.
/// `drop_rule,decision`); `default` always comes first.
pub fn select(text: &str) -> Result<Vec<Reading>> {
    let wanted: Vec<&str> = text.split(',').map(str::trim).filter(|w| !w.is_empty()).collect();
    let mut out = vec![Reading::default_reading()];
    let known = || REGISTRY.iter().map(|a| a.option).collect::<Vec<_>>().join(", ");
    let all = wanted == ["all"];
    if !all && wanted.is_empty() {
        return Err(bad_input(format!("--readings: give `all` or options among {}", known())));
    }
    for w in &wanted {
        if !all
            && !REGISTRY.iter().any(|a| a.option == *w || a.option.split_once('.').map(|(_, k)| k) == Some(w))
        {
            return Err(bad_input(format!("--readings {w}: not a reading; known: all, {}", known())));
        }
    }
    for a in REGISTRY {
        let key = a.option.split_once('.').map_or(a.option, |(_, k)| k);
        if all || wanted.iter().any(|w| *w == a.option || *w == key) {
            out.extend(a.alternatives.iter().map(|v| Reading::alternative(a.option, v)));
        }
    }
    Ok(out)
}

/// One claim under one reading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ByReading {
    /// The reading's name.
    pub reading: String,
    /// The measured value (none when not measured).
    pub measured: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
}

/// One claim under every reading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimReadings {
    /// The claim's id (as in `claims.json`).
    pub id: String,
    /// The same verdict under every reading.
    pub robust: bool,
    /// Its value and verdict under each reading, in reading order.
    pub by_reading: Vec<ByReading>,
}

/// `readings.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReadingsTable {
    /// The readings run, `default` first.
    pub readings: Vec<Reading>,
    /// Every claim, in the claims table's order.
    pub claims: Vec<ClaimReadings>,
}

/// What [`run`] gives: the table and the figures of the drawn options.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingsRun {
    /// `readings.json`.
    pub table: ReadingsTable,
    /// The figures ([`figures::draw`]), none when no drawn option ran.
    pub figures: Vec<ReadingFigure>,
}

impl ReadingsRun {
    /// `readings.md`: the table ([`ReadingsTable::to_markdown`]), then the
    /// figures with the values their lines end on.
    pub fn to_markdown(&self) -> String {
        self.table.to_markdown() + &figures::markdown(&self.figures)
    }

    /// The page's section: the table's, with the figures after it.
    pub fn page_section(&self) -> ReadingsSection {
        let figures = self
            .figures
            .iter()
            .map(|f| PageFigure {
                id: f.figure.id.clone(),
                caption: f.figure.caption.clone(),
                embed: Embed::File(f.figure.file()),
                group: String::new(),
            })
            .collect();
        ReadingsSection { figures, ..self.table.page_section() }
    }
}

/// Writes the figures, `readings.json` and `readings.md` into `dir`, each
/// atomically, and, given the `page` a reproduce wrote there, `index.html`
/// again with the readings section ([`ReadingsRun::page_section`]).
pub fn write(dir: &Path, done: &ReadingsRun, page: Option<&ReportPage>) -> Result<()> {
    for f in &done.figures {
        crate::output::write_file_atomic(&dir.join(f.figure.file()), f.figure.svg.as_bytes())?;
    }
    crate::output::write_file_atomic(&dir.join(READINGS_JSON), done.table.to_json()?.as_bytes())?;
    crate::output::write_file_atomic(&dir.join(READINGS_MD), done.to_markdown().as_bytes())?;
    if let Some(page) = page {
        let page = ReportPage { readings: Some(done.page_section()), ..page.clone() };
        crate::output::write_file_atomic(&dir.join("index.html"), page.to_html()?.as_bytes())?;
    }
    Ok(())
}

/// `readings.json`'s file name.
pub const READINGS_JSON: &str = "readings.json";
/// `readings.md`'s file name.
pub const READINGS_MD: &str = "readings.md";

impl ReadingsTable {
    /// `readings.json`'s text.
    pub fn to_json(&self) -> Result<String> {
        crate::records::json_text(self)
    }

    /// Reads `readings.json` at `path`.
    pub fn read(path: &Path) -> Result<Self> {
        crate::records::read_json(path, "the readings.json of forager reproduce", "")
    }

    /// The claims whose verdict depends on the reading, each with the
    /// readings under which it differs from the default.
    pub fn fragile(&self) -> Vec<(&str, Vec<&str>)> {
        self.claims
            .iter()
            .filter(|c| !c.robust)
            .map(|c| {
                let base = &c.by_reading[0].verdict;
                let differ =
                    c.by_reading.iter().filter(|b| b.verdict != *base).map(|b| b.reading.as_str()).collect();
                (c.id.as_str(), differ)
            })
            .collect()
    }

    /// "R of C claims have the same verdict under all N readings."
    pub fn summary(&self) -> String {
        let robust = self.claims.iter().filter(|c| c.robust).count();
        format!(
            "{robust} of {} claims have the same verdict under all {} readings.",
            self.claims.len(),
            self.readings.len()
        )
    }

    /// The page's section: the summary, the table, links to the files.
    pub fn page_section(&self) -> ReadingsSection {
        ReadingsSection {
            summary: self.summary(),
            readings: self.readings.iter().map(|r| r.name.clone()).collect(),
            rows: self
                .claims
                .iter()
                .map(|c| ReadingsRow {
                    id: c.id.clone(),
                    robust: c.robust,
                    cells: c
                        .by_reading
                        .iter()
                        .map(|b| (b.verdict, b.measured.map_or("-".into(), sig4)))
                        .collect(),
                })
                .collect(),
            files: vec![READINGS_MD.into(), READINGS_JSON.into()],
            figures: Vec::new(),
        }
    }

    /// `readings.md`: one line of summary, then a table of every claim.
    pub fn to_markdown(&self) -> String {
        let mut out = format!("# Claims under every reading\n\n{}\n\n", self.summary());
        out.push_str("| claim | robust |");
        for r in &self.readings {
            let _ = write!(out, " {} |", r.name);
        }
        out.push_str("\n|---|---|");
        out.push_str(&"---|".repeat(self.readings.len()));
        out.push('\n');
        for c in &self.claims {
            let _ = write!(out, "| {} | {} |", c.id, if c.robust { "yes" } else { "**no**" });
            for b in &c.by_reading {
                let m = b.measured.map_or("-".into(), |m| format!("{m:.4}"));
                let _ = write!(out, " {} ({m}) |", b.verdict);
            }
            out.push('\n');
        }
        out
    }
}

/// `plan` with `reading` applied to every scenario.
fn with_reading(plan: &[CheckedScenario], reading: &Reading) -> Result<Vec<CheckedScenario>> {
    plan.iter()
        .map(|p| {
            let s = p.scenario().clone();
            if reading.option.is_empty() {
                return Ok(p.clone());
            }
            let s = s
                .with_set(&format!("{}={}", reading.option, reading.value))
                .map_err(|e| bad_input(format!("--readings {}: {e}", reading.name)))?;
            crate::scenario::check(s)
        })
        .collect()
}

/// The claims table of `plan` under one reading, all in memory, and, when
/// `keep_curves`, the mean curves the figures draw; the runs are dropped.
fn claims_under(
    plan: &[CheckedScenario],
    pool: &rayon::ThreadPool,
    keep_curves: bool,
) -> Result<(ClaimsTable, Option<Curves>)> {
    use rayon::prelude::*;
    let runs: Vec<RunData> = pool.install(|| {
        plan.par_iter()
            .with_max_len(1)
            .map(|p| {
                // Recorded as reproduce records them, thresholds included (the
                // rows read off thresholds.csv are judged under every reading).
                let (tables, thresholds, _) = crate::reproduce::simulate(p)?;
                let s = p.scenario();
                RunData::new(s.name.clone(), s.clone(), s.to_toml_string(), tables)
                    .map(|r| r.with_thresholds(thresholds))
            })
            .collect::<Result<_>>()
    })?;
    let runs: Runs = runs.into_iter().map(|r| (r.name.clone(), r)).collect();
    let curves = keep_curves.then(|| Curves::of(&runs)).transpose()?;
    let macro_out = pool.install(|| macro_part::run(&runs))?;
    Ok((claims::table(&runs, &macro_out.findings), curves))
}

/// A reproduce just made: its claims table and its `runs/` folder (the
/// default reading is not run twice; its curves are read back from there).
#[derive(Debug, Clone, Copy)]
pub struct Reproduced<'a> {
    /// The claims table of the plan at the default readings.
    pub claims: &'a ClaimsTable,
    /// The reproduce's `runs/` folder.
    pub runs_dir: &'a Path,
}

/// Runs `plan` under every reading of `readings` (default first) and
/// judges every claim under each; `on_reading` is told after each. Of the
/// readings [`figures::is_drawn`] names, the mean curves are kept and drawn.
///
/// `default`, when given, is the reproduce of `plan` itself, so the default
/// reading is not run twice.
pub fn run(
    plan: &[CheckedScenario],
    readings: &[Reading],
    pool: &rayon::ThreadPool,
    default: Option<Reproduced<'_>>,
    on_reading: &(dyn Fn(&Reading) + Sync),
) -> Result<ReadingsRun> {
    let mut tables = Vec::with_capacity(readings.len());
    let mut curves = Vec::with_capacity(readings.len());
    for r in readings {
        let keep = figures::is_drawn(r, readings);
        let (table, c) = match default {
            Some(d) if r.option.is_empty() => {
                (d.claims.clone(), keep.then(|| Curves::read(d.runs_dir)).transpose()?)
            }
            _ => claims_under(&with_reading(plan, r)?, pool, keep)
                .with_context(|| format!("the claims under reading {}", r.name))?,
        };
        tables.push(table);
        curves.push(c);
        on_reading(r);
    }
    let figures = figures::draw(readings, &curves)?;
    let claims = tables[0]
        .claims
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let by_reading: Vec<ByReading> = tables
                .iter()
                .zip(readings)
                .map(|(t, r)| ByReading {
                    reading: r.name.clone(),
                    measured: t.claims[i].measured,
                    verdict: t.claims[i].verdict,
                })
                .collect();
            let robust = by_reading.iter().all(|b| b.verdict == by_reading[0].verdict);
            ClaimReadings { id: c.id.clone(), robust, by_reading }
        })
        .collect();
    Ok(ReadingsRun { table: ReadingsTable { readings: readings.to_vec(), claims }, figures })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_registry_defaults_are_the_scenario_defaults() {
        // Setting an option to its registry default changes nothing; each
        // alternative changes the scenario, and scenario.toml writes it
        // (options written only off their default keep old files' bytes).
        let base = agent_sim::Scenario::default();
        for a in REGISTRY {
            let (_, key) = a.option.split_once('.').unwrap();
            let at_default = base.with_set(&format!("{}={}", a.option, a.default)).unwrap();
            assert_eq!(at_default, base, "{} default {} is not the scenario default", a.option, a.default);
            for v in a.alternatives {
                let s = base.with_set(&format!("{}={v}", a.option)).unwrap();
                assert_ne!(s, base, "{} = {v}", a.option);
                let line = s
                    .to_toml_string()
                    .lines()
                    .find(|l| l.starts_with(&format!("{key} = ")))
                    .map(String::from);
                let line = line.unwrap_or_else(|| panic!("{} = {v} not written", a.option));
                assert!(line.trim_matches('"').contains(v.trim_end_matches(".0")), "{line} for {v}");
                s.check().unwrap();
            }
        }
    }

    #[test]
    fn model_md_lists_every_reading_of_the_registry() {
        let model = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/MODEL.md")).unwrap();
        let section = model.split("## Readings registry").nth(1).expect("MODEL.md has a Readings registry");
        for a in REGISTRY {
            let row = section.lines().find(|l| l.contains(&format!("`{}`", a.option)));
            let row = row.unwrap_or_else(|| panic!("MODEL.md's registry lacks {}", a.option));
            assert!(row.contains(&format!("`{}`", a.default)), "{row}");
            for v in a.alternatives {
                assert!(row.contains(&format!("`{v}`")), "{row}");
            }
        }
    }

    #[test]
    fn readings_are_selected_by_option_or_key() {
        let all = select("all").unwrap();
        assert_eq!(all[0].name, "default");
        assert_eq!(all.len(), 1 + REGISTRY.iter().map(|a| a.alternatives.len()).sum::<usize>());
        let one = select("drop_rule").unwrap();
        assert_eq!(one.len(), 2);
        assert_eq!(one[1], Reading::alternative("swarm.drop_rule", "uniform-path"));
        assert_eq!(select("swarm.drop_rule,decision").unwrap().len(), 3);
        for bad in ["", "gravity", "all,x"] {
            assert!(select(bad).unwrap_err().is_bad_input(), "{bad}");
        }
    }

    #[test]
    fn a_claim_is_robust_when_every_reading_gives_its_verdict() {
        // Two readings of a smoke plan: the table has a row per claim and
        // reading; robust is exactly "all verdicts equal".
        let plan: Vec<CheckedScenario> = crate::reproduce::plan(Some(2), true)
            .unwrap()
            .into_iter()
            .filter(|p| p.scenario().name == "baseline")
            .collect();
        let pool = crate::scenario::pool(2).unwrap();
        let done = run(&plan, &select("drop_rule").unwrap(), &pool, None, &|_| {}).unwrap();
        let t = &done.table;
        // Baseline alone: Fig. 3(a) under each drop rule is drawn, Fig. 8
        // (the storing-speed presets) is not.
        let ids: Vec<&str> = done.figures.iter().map(|f| f.figure.id.as_str()).collect();
        assert_eq!(ids, ["readings-fig3a-drop_rule"]);
        assert_eq!(t.claims.len(), claims::ids().len());
        for c in &t.claims {
            assert_eq!(c.by_reading.len(), 2);
            assert_eq!(c.robust, c.by_reading[0].verdict == c.by_reading[1].verdict, "{}", c.id);
        }
        // The drop rule moves the baseline's storers (MODEL.md: 18.7 on entry,
        // 14.4 uniformly along the path).
        let row = t.claims.iter().find(|c| c.id == "fig3a-storing-about-20").unwrap();
        let (a, b) = (row.by_reading[0].measured.unwrap(), row.by_reading[1].measured.unwrap());
        assert!(a > b + 1.0, "{a} vs {b}");
        let dir = std::env::temp_dir().join(format!("forager-readings-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(READINGS_JSON);
        std::fs::write(&path, t.to_json().unwrap()).unwrap();
        let back = ReadingsTable::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(&back, t);
        assert_eq!(back.to_json().unwrap(), t.to_json().unwrap());
        assert!(t.to_markdown().contains("| fig3a-storing-about-20 |"));
    }
}
