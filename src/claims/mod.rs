//! The claims table: one row per claim the paper makes, each with its test
//! and tolerance fixed here, in code, before any data is read.
//!
//! [`specs`] lists the 42 claims ([`Spec`]: the paper's words, the test,
//! where the value comes from), [`table`] evaluates them on the runs at hand
//! ([`Runs`]) and the macro part's [`MacroFindings`], giving the
//! [`ClaimsTable`] that `claims.json` ([`crate::records::claims`]),
//! `claims.md` and the page show. [`curves`] holds the statistics the specs
//! read off a run.
//!
//! ```
//! use forager::claims::{ids, table, MacroFindings};
//! use forager::runs::Runs;
//!
//! // Without runs or macro findings every claim is "not measured", and says why.
//! let t = table(&Runs::new(), &MacroFindings::default());
//! assert_eq!(t.claims.len(), ids().len());
//! assert!(t.claims[0].note.as_deref().unwrap().contains("needs runs baseline"));
//! ```
//!
//! Tolerances follow four rules written down once (MODEL.md §6):
//! - "about X" (a number the paper reads off its figures): within 25 %
//!   relative of X;
//! - a proportion the paper states in per cent ("40 %", "30 %"): within
//!   0.05 absolute;
//! - "the same" between two forager runs: the ratio within 10 % of 1;
//! - "more", "fewer", "faster", "lower": the ratio at least 5 % beyond 1 in
//!   the stated direction (a step count: at least 1 step earlier / later),
//!   so that noise alone does not decide; "doubles" / "half": the ratio
//!   within 25 % of 2 or 0.5; "many more": at least twice.
//!
//! Steady values are each repeat's time average over steps [steps / 2,
//! steps] (as in `summary.json`), then mean +- sd across repeats.
//! Comparisons of two runs are ratios or differences of those means with a
//! standard error. Time-course claims (reaching, settling, overshoot,
//! recovery) are read off the mean curve across repeats, as the paper reads
//! its figures, with a trailing 50-step moving mean; they carry no spread.

pub mod curves;
mod specs;

pub use specs::specs;

use crate::runs::Runs;
use macro_model::stats::Stat;
use reports::claims::{Claim, ClaimsTable, Test};
use std::collections::BTreeMap;

/// A value forager measured, with its spread and a remark.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measured {
    /// The value (`None`: could not be measured, e.g. never reached).
    pub value: Option<f64>,
    /// Its spread (see the claim's unit).
    pub spread: Option<f64>,
    /// What happened, when worth saying.
    pub note: Option<String>,
}

impl Measured {
    /// A steady value: mean, with the sd across repeats as its spread.
    pub fn stat(s: Stat) -> Self {
        Measured { value: Some(s.mean), spread: Some(s.sd), note: None }
    }
    /// A value and its standard error (a ratio or a difference of means).
    pub fn pair((v, se): (f64, f64)) -> Self {
        Measured { value: Some(v), spread: Some(se), note: None }
    }
    /// A value without a spread (a count, or read off the mean curve).
    pub fn plain(v: f64) -> Self {
        Measured { value: Some(v), spread: None, note: None }
    }
    /// The same value with a remark.
    pub fn note(mut self, n: impl Into<String>) -> Self {
        self.note = Some(n.into());
        self
    }
}

/// Results of the macroscopic part that claims read. Every field is
/// optional: what was not computed is "not measured".
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MacroFindings {
    /// Eq. (13): the largest rise of V (Eq. 8) between consecutive samples
    /// of the macro trajectory from the fitted 2-task K, towards its own
    /// equilibrium, relative to V(0).
    pub m2_fitted_v_rise: Option<f64>,
    /// Eq. (13): (cases where V rose, cases) over random 2-task rate matrices.
    pub m2_survey: Option<(usize, usize)>,
    /// Eq. (10)/(14): (cases where V rose, cases) over random strongly
    /// connected rate matrices with M = 3..6 tasks, towards their own
    /// equilibrium.
    pub m3_survey: Option<(usize, usize)>,
    /// The same cases: (cases where a single term of Eq. 10 was positive, cases).
    pub m3_eq10_terms: Option<(usize, usize)>,
    /// (cases where V rose, cases) over random reversible rate matrices
    /// (Eq. 7 holds) with M = 3..6, towards their own equilibrium.
    pub m3_reversible_survey: Option<(usize, usize)>,
    /// Sec. III on the micro swarm: the largest rise of the smoothed V of
    /// the baseline's mean fractions (towards the fitted equilibrium) over
    /// the monitor's noise tolerance.
    pub micro_v_rise: Option<f64>,
    /// Eq. (14) as printed: (cases where it was not < 0, cases) over random
    /// K, x and x_bar with M = 3..6.
    pub eq14_printed_not_negative: Option<(usize, usize)>,
    /// Eq. (14) read as task i against the rest: (cases where every term
    /// was <= 0 yet dV/dt > 0, cases), same draws.
    pub eq14_two_group_misses: Option<(usize, usize)>,
    /// Sec. III along the rates the swarm showed: the largest rise of V
    /// along dx/dt = K(t) x, K(t) the baseline's Eq. (5) rates over a
    /// moving window, towards the fitted equilibrium, relative to V(0).
    pub kt_v_rise: Option<f64>,
    /// Eq. (5): late / early window estimate of k_hs (harvesting -> storing)
    /// in the baseline run, with its standard error.
    pub eq5_rate_ratio: Option<(f64, f64)>,
    /// The run the fields read off a micro run were measured on
    /// (`m2_fitted_v_rise`, `micro_v_rise`, `kt_v_rise`, `eq5_rate_ratio`;
    /// the baseline), named in their claims' rows.
    pub run: Option<String>,
    /// Why a field is missing (e.g. "calibration failed: ...").
    pub notes: Vec<String>,
}

impl MacroFindings {
    /// These findings without those read off a micro run (the fields
    /// [`MacroFindings::run`] names): what the Section III surveys of
    /// random rate matrices give alone. A macro claim whose value this
    /// loses was measured on [`MacroFindings::run`]. (A new finding read
    /// off a run is cleared here too.)
    pub fn surveys_only(&self) -> MacroFindings {
        MacroFindings {
            m2_fitted_v_rise: None,
            micro_v_rise: None,
            kt_v_rise: None,
            eq5_rate_ratio: None,
            run: None,
            ..self.clone()
        }
    }
}

/// Where a claim's value comes from.
#[derive(Clone, Copy)]
pub enum Source {
    /// From micro runs, by name, all of which must be present (else the
    /// claim is "not measured" and says which are missing).
    Runs(&'static [&'static str], fn(&Runs) -> Measured),
    /// From the macro findings (`None`: not computed, see its notes).
    Macro(fn(&MacroFindings) -> Option<Measured>),
}

/// One claim's fixed definition: written before any data is read, so a
/// claim that does not hold is a result, not a tolerance to adjust.
#[derive(Clone, Copy)]
pub struct Spec {
    /// Short stable id, e.g. `fig3a-storing-about-20`.
    pub id: &'static str,
    /// The claim in words.
    pub claim: &'static str,
    /// Where the paper makes it: figure, section or equation.
    pub source: &'static str,
    /// What the paper reports, as it reports it.
    pub paper: &'static str,
    /// Unit and meaning of the measured value (`MEAN_CURVE` is expanded to
    /// how time-course values are read).
    pub unit: &'static str,
    /// The test and its tolerance (the four rules above).
    pub test: Test,
    /// Where the value comes from.
    pub how: Source,
    /// The reading chosen, when the paper's words allow more than one.
    pub reading: Option<&'static str>,
}

/// The claims table from the runs at hand and the macro findings: every
/// row of [`specs`], judged by its test, or "not measured" with the reason.
/// Each row names the runs it was measured on and whether each is the
/// preset of its name ([`crate::runs::RunData::preset_match`]).
pub fn table(runs: &Runs, macro_findings: &MacroFindings) -> ClaimsTable {
    let matches: BTreeMap<&str, bool> =
        runs.iter().map(|(name, run)| (name.as_str(), run.preset_match().matches())).collect();
    let on = |names: Vec<String>| {
        let all = names.iter().map(|n| matches.get(n.as_str()).copied()).collect::<Option<Vec<bool>>>();
        let matches = all.filter(|a| !a.is_empty()).map(|a| a.iter().all(|&m| m));
        (names, matches)
    };
    let surveys_only = macro_findings.surveys_only();
    let claims = specs()
        .into_iter()
        .map(|s| {
            let (m, missing, scenarios) = match s.how {
                Source::Runs(needs, f) => {
                    let names = needs.iter().map(|n| n.to_string()).collect();
                    let missing: Vec<&str> =
                        needs.iter().copied().filter(|n| !runs.contains_key(*n)).collect();
                    if missing.is_empty() {
                        (f(runs), None, names)
                    } else {
                        (Measured::default(), Some(format!("needs runs {}", missing.join(", "))), names)
                    }
                }
                Source::Macro(f) => match f(macro_findings) {
                    Some(m) => {
                        let read_off_run = f(&surveys_only).is_none();
                        let names = macro_findings.run.iter().filter(|_| read_off_run).cloned().collect();
                        (m, None, names)
                    }
                    None => {
                        let why = if macro_findings.notes.is_empty() {
                            "the macro part was not run".to_string()
                        } else {
                            macro_findings.notes.join("; ")
                        };
                        (Measured::default(), Some(why), Vec::new())
                    }
                },
            };
            let unit = s.unit.replace("MEAN_CURVE", specs::MEAN_CURVE);
            let (scenarios, matches) = on(scenarios);
            let mut c = Claim::judged(s.id, s.claim, s.source, s.paper, unit, s.test, m.value, m.spread)
                .measured_on(scenarios, matches);
            let notes: Vec<String> =
                [s.reading.map(|x| format!("reading: {x}")), m.note, missing].into_iter().flatten().collect();
            if !notes.is_empty() {
                c = c.note(notes.join("; "));
            }
            c
        })
        .collect();
    ClaimsTable { claims }
}

/// The claim ids, in table order (the rows of `claims.json`).
pub fn ids() -> Vec<&'static str> {
    specs().iter().map(|s| s.id).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use reports::claims::Verdict;
    use reports::trace::RepeatTrace;

    /// A run with repeats given as (n_h, n_s, cache) constant after a
    /// linear ramp over the first `ramp` steps from all-harvesting.
    fn synthetic(
        name: &str,
        steps: usize,
        repeats: &[(f64, f64, f64)],
        ramp: usize,
        changes_per_step: f64,
    ) -> crate::runs::RunData {
        let mut scenario = agent_sim::presets::get(name).map(|p| p.scenario).unwrap_or_default();
        scenario.run.steps = steps as u64;
        let reps = repeats
            .iter()
            .map(|&(h, s, c)| {
                let n = h + s;
                let f = |t: usize| (t.min(ramp) as f64) / ramp as f64;
                RepeatTrace {
                    n_storing: (0..=steps).map(|t| s * f(t)).collect(),
                    n_harvesting: (0..=steps).map(|t| n - s * f(t)).collect(),
                    cache_objects: (0..=steps).map(|t| c * f(t)).collect(),
                    task_changes: (0..=steps).map(|t| changes_per_step * t as f64).collect(),
                    nest_deliveries: (0..=steps).map(|t| t as f64).collect(),
                }
            })
            .collect();
        crate::runs::RunData::from_traces(name, scenario, reps)
    }

    fn claim<'a>(t: &'a ClaimsTable, id: &str) -> &'a reports::claims::Claim {
        t.claims.iter().find(|c| c.id == id).unwrap()
    }

    #[test]
    fn ids_are_unique_and_every_row_has_a_verdict() {
        let ids = ids();
        let mut sorted = ids.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), ids.len());
        let t = table(&Runs::new(), &MacroFindings::default());
        assert_eq!(t.claims.len(), ids.len());
        assert!(t.claims.iter().all(|c| c.verdict == Verdict::NotMeasured));
        assert!(claim(&t, "fig5b-no-threshold-fewer-storers")
            .note
            .as_ref()
            .unwrap()
            .contains("needs runs no-threshold, baseline"));
    }

    #[test]
    fn steady_claims_by_hand() {
        // Two repeats at 19 and 21 storers, 30 and 10 cache objects.
        let mut runs = Runs::new();
        runs.insert(
            "baseline".into(),
            synthetic("baseline", 400, &[(31.0, 19.0, 30.0), (29.0, 21.0, 10.0)], 100, 0.1),
        );
        runs.insert(
            "double-both".into(),
            synthetic("double-both", 400, &[(60.0, 40.0, 40.0), (60.0, 40.0, 40.0)], 100, 0.0),
        );
        let t = table(&runs, &MacroFindings::default());
        let c = claim(&t, "fig3a-storing-about-20");
        assert_eq!(c.measured, Some(20.0));
        assert!((c.spread.unwrap() - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(c.verdict, Verdict::Holds);
        // cache: mean 20, within 25 %
        assert_eq!(claim(&t, "fig3b-cache-about-20").measured, Some(20.0));
        // 40 / 20 = 2 exactly
        let d = claim(&t, "fig3-double-both-storing-doubles");
        assert!((d.measured.unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(d.verdict, Verdict::Holds);
        // x_s: 0.4 vs 0.4 -> difference 0
        assert!(claim(&t, "fig3-double-both-same-fractions").measured.unwrap().abs() < 1e-12);
        // 40 % by hand
        assert!((claim(&t, "fig8d-baseline-40-percent").measured.unwrap() - 0.4).abs() < 1e-12);
        // ramp over 100 steps, no overshoot: does not hold
        let o = claim(&t, "fig3-early-overshoot");
        assert!(o.measured.unwrap().abs() < 1e-12);
        assert_eq!(o.verdict, Verdict::DoesNotHold);
        // deliveries exactly linear -> ratio 1
        assert!((claim(&t, "fig4b-deliveries-linear").measured.unwrap() - 1.0).abs() < 1e-12);
        // constant change rate: early / late = 1 < 3, does not hold
        let s = claim(&t, "fig4a-changes-steep-then-gentle");
        assert_eq!(s.verdict, Verdict::DoesNotHold);
        // macro rows say why they are empty
        assert!(claim(&t, "eq10-m3-v-can-rise").note.as_ref().unwrap().contains("macro part was not run"));
    }

    #[test]
    fn rows_name_their_runs_and_flag_those_that_are_not_their_preset() {
        let mut runs = Runs::new();
        let mut base = synthetic("baseline", 400, &[(30.0, 20.0, 20.0)], 100, 0.1);
        runs.insert("double-both".into(), synthetic("double-both", 400, &[(60.0, 40.0, 40.0)], 100, 0.0));
        runs.insert("baseline".into(), base.clone());
        let findings = MacroFindings {
            eq5_rate_ratio: Some((0.5, 0.1)),
            run: Some("baseline".into()),
            ..MacroFindings::default()
        };
        let t = table(&runs, &findings);
        let c = claim(&t, "fig3a-storing-about-20");
        assert_eq!(
            (c.scenarios.clone(), c.scenario_matches_preset),
            (vec!["baseline".to_string()], Some(true))
        );
        let d = claim(&t, "fig3-double-both-storing-doubles");
        assert_eq!(d.scenarios.len(), 2);
        assert_eq!(d.scenario_matches_preset, Some(true));
        assert_eq!(claim(&t, "eq5-rates-decrease").scenario_matches_preset, Some(true));
        // Missing runs: the row names what it needs, and judges no preset.
        let f = claim(&t, "fig5b-no-threshold-fewer-storers");
        assert!(f.scenarios.contains(&"no-threshold".to_string()));
        assert_eq!(f.scenario_matches_preset, None);
        // The baseline with another drop rule: every row measured on it is flagged.
        base.scenario.swarm.drop_rule = agent_sim::DropRule::OnEntry;
        runs.insert("baseline".into(), base);
        let t = table(&runs, &findings);
        assert_eq!(claim(&t, "fig3a-storing-about-20").scenario_matches_preset, Some(false));
        assert_eq!(claim(&t, "fig3-double-both-storing-doubles").scenario_matches_preset, Some(false));
        assert_eq!(claim(&t, "eq5-rates-decrease").scenario_matches_preset, Some(false));
        assert!(claim(&t, "fig3a-storing-about-20").flagged());
    }

    #[test]
    fn faster_ramp_reaches_the_level_earlier() {
        let mut runs = Runs::new();
        runs.insert("baseline".into(), synthetic("baseline", 600, &[(30.0, 20.0, 20.0)], 200, 0.1));
        runs.insert("no-threshold".into(), synthetic("no-threshold", 600, &[(35.0, 15.0, 20.0)], 100, 0.5));
        let t = table(&runs, &MacroFindings::default());
        // cache = 20 min(t, L) / L, steady 20, level 18. L = 200: the window
        // 156..=205 sums to 0.1 (156 + ... + 200) + 5 x 20 = 901 (18.02; at
        // 204: 17.93). L = 100: window 69..=118 sums to 0.2 (69 + ... + 100)
        // + 18 x 20 = 900.8 (18.016; at 117: 17.89).
        let c = claim(&t, "fig5a-no-threshold-cache-faster");
        assert_eq!(c.measured, Some(118.0 - 205.0));
        assert_eq!(c.verdict, Verdict::Holds);
        // 15 / 20 = 0.75 <= 0.95
        assert_eq!(claim(&t, "fig5b-no-threshold-fewer-storers").verdict, Verdict::Holds);
        // 5x the changes
        let m = claim(&t, "fig5c-no-threshold-many-more-changes");
        assert!((m.measured.unwrap() - 5.0).abs() < 1e-12);
        // constant runs have no fluctuation: 0 / 0 is not a measurement
        assert_eq!(claim(&t, "fig5b-no-threshold-noisier").verdict, Verdict::NotMeasured);
    }

    #[test]
    fn recovery_counts_steps_back_to_the_band() {
        // x_s = 0.4 before the event at 100 (two repeats, 0.38 and 0.42:
        // sd 0.0283, band 0.0566), 0 at the event, back to 0.4 linearly
        // over 50 steps: within the band from 0.4 - 0.0566 = 0.3434, i.e.
        // 0.4 k / 50 >= 0.3434 at k = 43 (42.9).
        let steps = 300;
        let mut run = synthetic("kidnap-1000", steps, &[(31.0, 19.0, 0.0), (29.0, 21.0, 0.0)], 1, 0.0);
        run.scenario.events[0].step = 100;
        for (rep, base) in run.repeats.iter_mut().zip([0.38, 0.42]) {
            for t in 0..=steps {
                let x = if t < 100 { base } else { base * ((t - 100).min(50) as f64 / 50.0) };
                rep.n_storing[t] = 50.0 * x;
                rep.n_harvesting[t] = 50.0 * (1.0 - x);
            }
        }
        let mut runs = Runs::new();
        runs.insert("kidnap-1000".into(), run);
        let t = table(&runs, &MacroFindings::default());
        let c = claim(&t, "fig10-kidnap-recovers");
        assert_eq!(c.measured, Some(43.0), "{c:?}");
        assert_eq!(c.verdict, Verdict::Holds);
    }

    #[test]
    fn macro_rows_read_the_findings() {
        let m = MacroFindings {
            m2_fitted_v_rise: Some(0.0),
            m2_survey: Some((0, 100)),
            m3_survey: Some((7, 100)),
            m3_eq10_terms: Some((3, 100)),
            m3_reversible_survey: Some((0, 100)),
            micro_v_rise: Some(0.5),
            eq14_printed_not_negative: Some((0, 100)),
            eq14_two_group_misses: Some((0, 100)),
            kt_v_rise: Some(0.0),
            eq5_rate_ratio: Some((0.5, 0.1)),
            run: Some("baseline".into()),
            notes: vec![],
        };
        let t = table(&Runs::new(), &m);
        for id in [
            "eq5-rates-decrease",
            "eq13-v-decreasing-m2-fitted",
            "eq13-v-decreasing-m2-survey",
            "eq10-m3-v-can-rise",
            "eq10-m3-terms-can-be-positive",
            "eq7-m3-reversible-v-decreasing",
            "eq14-printed-negative",
            "eq14-two-group-implies-decrease",
            "sec3-macro-kt-v-non-increasing",
            "sec3-micro-v-non-increasing",
        ] {
            assert_eq!(claim(&t, id).verdict, Verdict::Holds, "{id}");
        }
        // Findings read off the baseline name it (not in `runs`: no verdict
        // on the preset); the surveys of random rate matrices name no run.
        assert_eq!(claim(&t, "eq5-rates-decrease").scenarios, vec!["baseline".to_string()]);
        assert_eq!(claim(&t, "sec3-micro-v-non-increasing").scenarios, vec!["baseline".to_string()]);
        assert_eq!(claim(&t, "eq5-rates-decrease").scenario_matches_preset, None);
        assert!(claim(&t, "eq10-m3-v-can-rise").scenarios.is_empty());
        assert_eq!(claim(&t, "eq10-m3-v-can-rise").scenario_matches_preset, None);
        let printed =
            MacroFindings { eq14_printed_not_negative: Some((100, 100)), kt_v_rise: Some(0.02), ..m.clone() };
        let t = table(&Runs::new(), &printed);
        for id in ["eq14-printed-negative", "sec3-macro-kt-v-non-increasing"] {
            assert_eq!(claim(&t, id).verdict, Verdict::DoesNotHold, "{id}");
        }
        let none_rose = MacroFindings { m3_survey: Some((0, 100)), ..m };
        assert_eq!(
            claim(&table(&Runs::new(), &none_rose), "eq10-m3-v-can-rise").verdict,
            Verdict::DoesNotHold
        );
    }
}
