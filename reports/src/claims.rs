//! The claims table: claim by claim, what the paper reported, what forager
//! measured and whether it holds.
//!
//! The test and its tolerance are part of the claim and are fixed before
//! the data is seen: build a [`Test`], then [`Test::judge`] the measured
//! value. [`ClaimsTable`] renders to `claims.json` (serde) and
//! `claims.md` (a markdown table); [`crate::page`] renders it as HTML.

use crate::error::Result;
use crate::markup::md_cell;
use crate::number::{humanize_numbers, sig4};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Whether a claim holds in forager's runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Verdict {
    /// The measured value passes the test.
    Holds,
    /// The measured value fails the test.
    DoesNotHold,
    /// Nothing was measured (run missing, quantity not defined).
    NotMeasured,
    /// Measured, but on a run whose counts had not settled before the
    /// window the claim reads, so no verdict is given.
    NotSettled,
}

impl Verdict {
    /// `Holds` for `true`, `DoesNotHold` for `false`.
    pub fn from_bool(ok: bool) -> Verdict {
        if ok {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does not hold",
            Verdict::NotMeasured => "not measured",
            Verdict::NotSettled => "not settled",
        })
    }
}

/// What decides a claim, so that a theorem is not read as a measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Evidence {
    /// Measured on micro (agent-based) runs.
    Swarm,
    /// Measured on a rate matrix K fitted to or estimated from runs, or on
    /// Eq. (2) solved with it.
    Macro,
    /// A statement about Eq. (2) for any K, decided by a proof or by
    /// (counter)examples on random K whatever the swarm does; shown for
    /// completeness.
    Theorem,
}

impl Evidence {
    /// Every kind, in the order tables group them.
    pub const ALL: [Evidence; 3] = [Evidence::Swarm, Evidence::Macro, Evidence::Theorem];

    /// A heading for a group of rows of this kind.
    pub fn heading(&self) -> &'static str {
        match self {
            Evidence::Swarm => "Measured on the swarm (micro runs)",
            Evidence::Macro => "Measured on a macro rate matrix K (fitted or estimated from the runs)",
            Evidence::Theorem => "Theorems: true or false for any K, not measurements",
        }
    }
}

impl fmt::Display for Evidence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Evidence::Swarm => "swarm",
            Evidence::Macro => "macro",
            Evidence::Theorem => "theorem",
        })
    }
}

/// |measured - expected| <= tol * |expected|.
pub fn within_relative(measured: f64, expected: f64, tol: f64) -> bool {
    (measured - expected).abs() <= tol * expected.abs()
}

/// |measured - expected| <= tol.
pub fn within_absolute(measured: f64, expected: f64, tol: f64) -> bool {
    (measured - expected).abs() <= tol
}

/// A test stated before the data is seen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Test {
    /// [`within_relative`]: |m - expected| <= tol |expected|.
    Relative {
        /// Expected value.
        expected: f64,
        /// Relative tolerance (0.1 = 10 %).
        tol: f64,
    },
    /// [`within_absolute`]: |m - expected| <= tol.
    Absolute {
        /// Expected value.
        expected: f64,
        /// Absolute tolerance, in the claim's unit.
        tol: f64,
    },
    /// m <= bound.
    AtMost {
        /// Upper bound.
        bound: f64,
    },
    /// m >= bound.
    AtLeast {
        /// Lower bound.
        bound: f64,
    },
    /// lo <= m <= hi.
    Between {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
}

impl Test {
    /// The value a [`Test::Relative`] or [`Test::Absolute`] test expects
    /// (the paper's stated value); `None` for a bound.
    pub fn expected(&self) -> Option<f64> {
        match *self {
            Test::Relative { expected, .. } | Test::Absolute { expected, .. } => Some(expected),
            Test::AtMost { .. } | Test::AtLeast { .. } | Test::Between { .. } => None,
        }
    }

    /// Whether `measured` passes; `None` or a non-finite value is
    /// [`Verdict::NotMeasured`].
    pub fn judge(&self, measured: Option<f64>) -> Verdict {
        let Some(m) = measured.filter(|m| m.is_finite()) else { return Verdict::NotMeasured };
        Verdict::from_bool(match *self {
            Test::Relative { expected, tol } => within_relative(m, expected, tol),
            Test::Absolute { expected, tol } => within_absolute(m, expected, tol),
            Test::AtMost { bound } => m <= bound,
            Test::AtLeast { bound } => m >= bound,
            Test::Between { lo, hi } => lo <= m && m <= hi,
        })
    }

    /// The test in words, e.g. "|m - 18.75| <= 0.15 * 18.75" (m: the
    /// measured value).
    pub fn describe(&self) -> String {
        match *self {
            Test::Relative { expected, tol } => format!("|m - {expected}| <= {tol} * |{expected}|"),
            Test::Absolute { expected, tol } => format!("|m - {expected}| <= {tol}"),
            Test::AtMost { bound } => format!("m <= {bound}"),
            Test::AtLeast { bound } => format!("m >= {bound}"),
            Test::Between { lo, hi } => format!("{lo} <= m <= {hi}"),
        }
    }

    /// The tolerance in words.
    pub fn tolerance(&self) -> String {
        match *self {
            Test::Relative { expected, tol } => {
                format!("{}% relative (± {})", sig4(100.0 * tol), sig4(tol * expected.abs()))
            }
            Test::Absolute { tol, .. } => format!("{} absolute", sig4(tol)),
            Test::AtMost { .. } | Test::AtLeast { .. } | Test::Between { .. } => "bound as stated".into(),
        }
    }
}

/// One row of the claims table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// Short stable id, e.g. "C3a-storing-20".
    pub id: String,
    /// The claim in words.
    pub claim: String,
    /// Where the paper makes it: figure, section or equation.
    pub source: String,
    /// What the paper reports, as it reports it (e.g. "about 20", "18.8").
    pub paper_value: String,
    /// forager's measured value.
    pub measured: Option<f64>,
    /// Its spread (sd across repeats, or a CI half-width, see `unit`).
    pub spread: Option<f64>,
    /// Unit and meaning of `measured`/`spread`, e.g. "robots, mean +- sd".
    pub unit: String,
    /// The test, in words.
    pub test: String,
    /// The tolerance, in words.
    pub tolerance: String,
    /// The verdict.
    pub verdict: Verdict,
    /// What decides the claim ([`Evidence`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<Evidence>,
    /// The one measured value the verdict hinges on, when other rows hinge
    /// on it too (e.g. "baseline steady n_s").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depends_on: Option<String>,
    /// The runs (scenario names) the value was measured on, e.g.
    /// `["baseline", "no-threshold"]`; empty for a claim about the macro
    /// model alone (the Section III surveys of random rate matrices).
    #[serde(default)]
    pub scenarios: Vec<String>,
    /// Whether every run of `scenarios` has the scenario of the preset of
    /// its name (`false`: at least one differs, e.g. a baseline run with
    /// another drop rule, so the value is not the paper's experiment);
    /// `None` when no run was measured.
    #[serde(default)]
    pub scenario_matches_preset: Option<bool>,
    /// Caveats (reading chosen, scenario used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl Claim {
    /// A claim judged by `test`: fills `test`, `tolerance` and `verdict`.
    #[allow(clippy::too_many_arguments)]
    pub fn judged(
        id: impl Into<String>,
        claim: impl Into<String>,
        source: impl Into<String>,
        paper_value: impl Into<String>,
        unit: impl Into<String>,
        test: Test,
        measured: Option<f64>,
        spread: Option<f64>,
    ) -> Claim {
        Claim {
            id: id.into(),
            claim: claim.into(),
            source: source.into(),
            paper_value: paper_value.into(),
            measured,
            spread,
            unit: unit.into(),
            test: test.describe(),
            tolerance: test.tolerance(),
            verdict: test.judge(measured),
            evidence: None,
            depends_on: None,
            scenarios: Vec::new(),
            scenario_matches_preset: None,
            note: None,
        }
    }

    /// Says what decides the claim.
    pub fn evidence(mut self, evidence: Evidence) -> Claim {
        self.evidence = Some(evidence);
        self
    }

    /// Names the measured value the verdict hinges on.
    pub fn depends_on(mut self, value: impl Into<String>) -> Claim {
        self.depends_on = Some(value.into());
        self
    }

    /// Names the runs the value was measured on and whether they are the
    /// presets of their names (see [`Claim::scenarios`]).
    pub fn measured_on(mut self, scenarios: Vec<String>, matches_preset: Option<bool>) -> Claim {
        self.scenarios = scenarios;
        self.scenario_matches_preset = matches_preset;
        self
    }

    /// Measured on a run that is not the preset of its name.
    pub fn flagged(&self) -> bool {
        self.scenario_matches_preset == Some(false)
    }

    /// "baseline, no-threshold", with "(not the preset)" when
    /// [`Claim::flagged`]; "no run" for a claim on the macro model alone,
    /// "-" for one not measured that names no run.
    pub fn measured_on_text(&self) -> String {
        if self.scenarios.is_empty() {
            return if self.verdict == Verdict::NotMeasured { "-" } else { "no run" }.into();
        }
        let names = self.scenarios.join(", ");
        if self.flagged() {
            format!("{names} (not the preset)")
        } else {
            names
        }
    }

    /// Adds a note.
    pub fn note(mut self, note: impl Into<String>) -> Claim {
        self.note = Some(note.into());
        self
    }

    /// "18.9 +- 1.2" (or "-" when not measured), with 4 significant digits.
    pub fn measured_text(&self) -> String {
        match (self.measured, self.spread) {
            (None, _) => "-".into(),
            (Some(m), None) => sig4(m),
            (Some(m), Some(s)) => format!("{} ± {}", sig4(m), sig4(s)),
        }
    }
}

/// The table of claims.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ClaimsTable {
    /// The rows, in the order the paper makes the claims.
    pub claims: Vec<Claim>,
}

/// Column headers of `claims.md` and of the HTML table.
pub const COLUMNS: [&str; 10] = [
    "id",
    "claim",
    "source",
    "measured on",
    "paper",
    "forager (measured)",
    "unit",
    "test",
    "tolerance",
    "verdict",
];

/// The index of the "measured on" column in [`COLUMNS`].
pub const MEASURED_ON_COLUMN: usize = 3;
/// The index of the "verdict" column in [`COLUMNS`].
pub const VERDICT_COLUMN: usize = 9;

impl ClaimsTable {
    /// Number of claims with each verdict: (holds, does not hold, not
    /// measured); [`ClaimsTable::not_settled`] counts the rest.
    pub fn counts(&self) -> (usize, usize, usize) {
        (self.count(Verdict::Holds), self.count(Verdict::DoesNotHold), self.count(Verdict::NotMeasured))
    }

    /// Number of claims whose data had not settled ([`Verdict::NotSettled`]).
    pub fn not_settled(&self) -> usize {
        self.count(Verdict::NotSettled)
    }

    fn count(&self, v: Verdict) -> usize {
        self.claims.iter().filter(|c| c.verdict == v).count()
    }

    /// "H hold, D do not hold, N not measured", with ", S not settled" when
    /// any claim's data had not settled.
    pub fn tally_text(&self) -> String {
        let (h, d, n) = self.counts();
        let mut out = format!("{h} hold, {d} do not hold, {n} not measured");
        if self.not_settled() > 0 {
            out.push_str(&format!(", {} not settled", self.not_settled()));
        }
        out
    }

    /// The cells of each row, in [`COLUMNS`] order, for people: notes and
    /// what the verdict depends on appended to the claim, numbers with four
    /// significant digits ([`crate::number`]; `claims.json` keeps every digit).
    pub fn rows(&self) -> Vec<[String; 10]> {
        self.claims
            .iter()
            .map(|c| {
                let extra: Vec<String> = [
                    c.note.as_ref().map(|n| format!("note: {n}")),
                    c.depends_on.as_ref().map(|d| format!("depends on: {d}")),
                ]
                .into_iter()
                .flatten()
                .collect();
                let claim = match extra.is_empty() {
                    false => format!("{} ({})", c.claim, extra.join("; ")),
                    true => c.claim.clone(),
                };
                [
                    c.id.clone(),
                    claim,
                    c.source.clone(),
                    c.measured_on_text(),
                    c.paper_value.clone(),
                    c.measured_text(),
                    c.unit.clone(),
                    humanize_numbers(&c.test),
                    humanize_numbers(&c.tolerance),
                    c.verdict.to_string(),
                ]
            })
            .collect()
    }

    /// `claims.md`: a heading, the verdict counts and a markdown table;
    /// when rows say what decides them, one table per [`Evidence`] kind
    /// (rows in table order within each).
    pub fn to_markdown(&self) -> String {
        let mut out = String::from("# Claims: the paper against forager\n\n");
        out.push_str(&format!("{}.\n\n", self.tally_text()));
        let rows = self.rows();
        for (g, (title, group)) in self.by_evidence().into_iter().enumerate() {
            if let Some(title) = title {
                out.push_str(&format!("{}## {title}\n\n", if g > 0 { "\n" } else { "" }));
            }
            out.push_str(&format!("| {} |\n", COLUMNS.join(" | ")));
            out.push_str(&format!("|{}\n", "---|".repeat(COLUMNS.len())));
            for i in group {
                let cells: Vec<String> = rows[i].iter().map(|c| md_cell(c)).collect();
                out.push_str(&format!("| {} |\n", cells.join(" | ")));
            }
        }
        out
    }

    /// The rows grouped by [`Evidence`] kind (swarm, macro, theorem, then
    /// rows that state none), each group's row indices in table order, with
    /// the group's heading; no headings (one group) when no row states its
    /// evidence. `claims.md` and the page show these groups.
    pub fn by_evidence(&self) -> Vec<(Option<&'static str>, Vec<usize>)> {
        let mut groups = Vec::new();
        for kind in Evidence::ALL.map(Some).into_iter().chain([None]) {
            let of_kind: Vec<usize> =
                (0..self.claims.len()).filter(|&i| self.claims[i].evidence == kind).collect();
            if !of_kind.is_empty() {
                groups.push((kind, of_kind));
            }
        }
        let headed = groups.iter().any(|(kind, _)| kind.is_some());
        groups
            .into_iter()
            .map(|(kind, rows)| (headed.then(|| kind.map_or("Evidence not stated", |k| k.heading())), rows))
            .collect()
    }

    /// `claims.json`, pretty-printed.
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string_pretty(self)?)
    }

    /// Reads `claims.json` text.
    pub fn from_json(text: &str) -> Result<ClaimsTable> {
        Ok(serde_json::from_str(text)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tests_judge_by_hand() {
        let t = Test::Relative { expected: 18.75, tol: 0.1 };
        assert_eq!(t.judge(Some(20.0)), Verdict::Holds); // |1.25| <= 1.875
        assert_eq!(t.judge(Some(21.0)), Verdict::DoesNotHold); // |2.25| > 1.875
        assert_eq!(t.judge(None), Verdict::NotMeasured);
        assert_eq!(t.judge(Some(f64::NAN)), Verdict::NotMeasured);
        assert_eq!(Test::Absolute { expected: 0.4, tol: 0.05 }.judge(Some(0.36)), Verdict::Holds);
        assert_eq!(Test::Absolute { expected: 0.4, tol: 0.05 }.judge(Some(0.34)), Verdict::DoesNotHold);
        assert_eq!(Test::AtMost { bound: 1.0 }.judge(Some(1.0)), Verdict::Holds);
        assert_eq!(Test::AtLeast { bound: 1.0 }.judge(Some(0.99)), Verdict::DoesNotHold);
        assert_eq!(Test::Between { lo: 0.0, hi: 1.0 }.judge(Some(1.5)), Verdict::DoesNotHold);
    }

    #[test]
    fn relative_tolerance_is_symmetric_and_scale_free() {
        assert!(within_relative(90.0, 100.0, 0.1));
        assert!(within_relative(110.0, 100.0, 0.1));
        assert!(!within_relative(110.1, 100.0, 0.1));
        assert!(within_relative(-9.0, -10.0, 0.1));
        assert!(within_absolute(1.0, 1.5, 0.5));
        assert!(!within_absolute(1.0, 1.6, 0.5));
    }

    #[test]
    fn markdown_groups_rows_by_evidence_and_json_names_it() {
        let row =
            |id: &str| Claim::judged(id, "c", "s", "p", "u", Test::AtMost { bound: 1.0 }, Some(0.5), None);
        let t = ClaimsTable {
            claims: vec![
                row("a").evidence(Evidence::Theorem),
                row("b").evidence(Evidence::Swarm).depends_on("baseline steady n_s"),
                row("c").evidence(Evidence::Macro),
                row("d").evidence(Evidence::Swarm),
            ],
        };
        let md = t.to_markdown();
        let at = |needle: &str| md.find(needle).unwrap_or_else(|| panic!("{needle} missing:\n{md}"));
        // Swarm rows first (b before d, table order), then macro, then theorems.
        assert!(at(Evidence::Swarm.heading()) < at("| b |"));
        assert!(at("| b |") < at("| d |") && at("| d |") < at(Evidence::Macro.heading()));
        assert!(
            at("| c |") < at(Evidence::Theorem.heading()) && at(Evidence::Theorem.heading()) < at("| a |")
        );
        assert!(md.contains("| b | c (depends on: baseline steady n_s) |"), "{md}");
        assert_eq!(md.matches("depends on").count(), 1);
        assert_eq!(md.matches("| id |").count(), 3);
        let json = t.to_json().unwrap();
        assert!(
            json.contains("\"evidence\": \"theorem\"")
                && json.contains("\"depends_on\": \"baseline steady n_s\"")
        );
        assert_eq!(ClaimsTable::from_json(&json).unwrap(), t);
        // Without evidence: one table, no headings, as before.
        let plain = ClaimsTable { claims: vec![row("x")] };
        assert!(!plain.to_markdown().contains("## ") && !plain.to_json().unwrap().contains("evidence"));
    }
}
