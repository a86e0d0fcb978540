//! The claims table: one row per claim the paper makes, each with its test
//! and tolerance fixed here, in code, before any data is read.
//!
//! [`specs`] lists the claims ([`Spec`]: the paper's words, the test,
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
use reports::claims::{Claim, ClaimsTable, Evidence, Test, Verdict};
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
    /// Eq. (10) when Eq. (7) fails: (cases where the whole sum of Eq. 10's
    /// terms was positive, cases) over random strongly connected K with
    /// M = 3..6, x uniform on the simplex, x̄ = K's equilibrium.
    pub m3_eq10_sum_positive: Option<(usize, usize)>,
    /// The same K and x with x̄ uniform on the simplex instead (not K's
    /// equilibrium): (cases where the sum was positive, cases).
    pub m3_eq10_sum_positive_random_target: Option<(usize, usize)>,
    /// Sec. III on the swarm against the paper's target x̄ (Appendix A,
    /// Eq. 24): V of the baseline's mean fractions and its rise beyond the
    /// noise band of the repeats.
    pub micro_v_paper_target: Option<NoiseRise>,
    /// The run the fields read off a micro run were measured on
    /// (`m2_fitted_v_rise`, `micro_v_rise`, `kt_v_rise`, `eq5_rate_ratio`;
    /// the baseline), named in their claims' rows.
    pub run: Option<String>,
    /// Why a field is missing (e.g. "calibration failed: ...").
    pub notes: Vec<String>,
}

/// V (Eq. 8) of a measured series against a target, and its rise beyond
/// the series' noise ([`macro_model::lyapunov::noise_band`]: V's pointwise
/// band for x_i ± z standard errors of the mean; a rise counts when the
/// band at a later step lies wholly above an earlier band).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseRise {
    /// The band half-width in standard errors.
    pub z: f64,
    /// The largest rise of the band's floor above the earlier minimum of its
    /// ceiling (0: V non-increasing within its noise).
    pub increase: f64,
    /// The step of that minimum.
    pub from: Option<f64>,
    /// The step the floor was that high.
    pub at: Option<f64>,
    /// V at the first step.
    pub v_start: f64,
    /// V averaged over the steady window [T/2, T].
    pub v_steady: f64,
}

impl MacroFindings {
    /// These findings without those read off a micro run (the fields
    /// [`MacroFindings::run`] names): what the Section III surveys of
    /// random rate matrices give alone. A macro claim whose value this
    /// loses was measured on [`MacroFindings::run`]. (A new finding read
    /// off a run is cleared here too: `micro_v_paper_target` is.)
    pub fn surveys_only(&self) -> MacroFindings {
        MacroFindings {
            m2_fitted_v_rise: None,
            micro_v_rise: None,
            kt_v_rise: None,
            eq5_rate_ratio: None,
            micro_v_paper_target: None,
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
    /// What decides the claim: swarm runs, a macro K, or a theorem.
    pub evidence: Evidence,
    /// The one measured value the verdict hinges on, when other rows hinge
    /// on it too.
    pub depends_on: Option<&'static str>,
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
    let unsettled_in_window: BTreeMap<&str, Vec<String>> = runs
        .iter()
        .map(|(name, run)| {
            let (from, to) = curves::window(run);
            (name.as_str(), curves::unsettled(run, (0, to), (from, to)))
        })
        .collect();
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
                .evidence(s.evidence)
                .measured_on(scenarios, matches);
            if let Some(d) = s.depends_on {
                c = c.depends_on(d);
            }
            let unsettled: Vec<String> = c
                .scenarios
                .iter()
                .filter_map(|n| runs.get(n).map(|run| (n, run)))
                .flat_map(|(n, run)| match run.kidnap_step() {
                    Some(e) => around_the_event_unsettled(run, e as usize),
                    None => unsettled_in_window[n.as_str()].clone(),
                })
                .collect();
            let judged = matches!(c.verdict, Verdict::Holds | Verdict::DoesNotHold);
            let not_settled = (judged && !unsettled.is_empty()).then(|| {
                c.verdict = Verdict::NotSettled;
                format!("not settled: {}", unsettled.join(", "))
            });
            let notes: Vec<String> =
                [s.reading.map(|x| format!("reading: {x}")), m.note, missing, not_settled]
                    .into_iter()
                    .flatten()
                    .collect();
            if !notes.is_empty() {
                c = c.note(notes.join("; "));
            }
            c
        })
        .collect();
    ClaimsTable { claims }
}

/// A claim on a kidnapping run reads it around its event (the levels over
/// steps [e/2, e - 1] before it and [(e + T)/2, T] after it, or the
/// thresholds at the event and the switches just after it), never its steady
/// window [T/2, T], which starts at the paper's event: so its settling is
/// checked on those windows. The counts of `run` (kidnapping at step `e`)
/// that have not settled before the windows around the event: steps 0..e - 1 before [e/2, e - 1],
/// steps e..=T before [(e + T)/2, T].
fn around_the_event_unsettled(run: &crate::runs::RunData, e: usize) -> Vec<String> {
    let end = run.steps() as usize;
    let before = e.saturating_sub(1);
    let mut out = curves::unsettled(run, (0, before), (e / 2, before));
    out.extend(curves::unsettled(run, (e, end), ((e + end) / 2, end)));
    out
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
        // ramp over 100 steps, then flat: the steady window has no spread to
        // compare an early peak with (0 / 0), so nothing is measured
        let o = claim(&t, "fig3-early-overshoot");
        assert_eq!(o.verdict, Verdict::NotMeasured, "{o:?}");
        assert!(o.note.as_ref().unwrap().contains("early peak 20.000"), "{o:?}");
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
        base.scenario.swarm.drop_rule = agent_sim::DropRule::UniformPath;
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

    /// A kidnapping at step 100 of 300 over two repeats whose storing
    /// fraction is `x(t, base)`, base 0.38 and 0.42 (50 robots).
    fn kidnapped(x: impl Fn(usize, f64) -> f64) -> ClaimsTable {
        let steps = 300;
        let mut run = synthetic("kidnap-1000", steps, &[(31.0, 19.0, 0.0), (29.0, 21.0, 0.0)], 1, 0.0);
        run.scenario.events[0].step = 100;
        for (rep, base) in run.repeats.iter_mut().zip([0.38, 0.42]) {
            for t in 0..=steps {
                rep.n_storing[t] = 50.0 * x(t, base);
                rep.n_harvesting[t] = 50.0 * (1.0 - x(t, base));
            }
        }
        let mut runs = Runs::new();
        runs.insert("kidnap-1000".into(), run);
        table(&runs, &MacroFindings::default())
    }

    /// Back to the old level linearly over the 50 steps after the event.
    fn ramp_back(t: usize, base: f64) -> f64 {
        if t < 100 {
            base
        } else {
            base * ((t - 100).min(50) as f64 / 50.0)
        }
    }

    #[test]
    fn recovery_counts_steps_back_to_the_band() {
        // x_s = 0.4 before the event at 100 (two repeats, 0.38 and 0.42:
        // sd 0.0283, band 0.0566), 0 at the event, back to 0.4 linearly
        // over 50 steps: within the band from 0.4 - 0.0566 = 0.3434, i.e.
        // 0.4 k / 50 >= 0.3434 at k = 43 (42.9).
        let t = kidnapped(ramp_back);
        let c = claim(&t, "fig10-kidnap-recovers");
        assert_eq!(c.measured, Some(43.0), "{c:?}");
        assert_eq!(c.verdict, Verdict::Holds);
        // The level after the event is 0.4 too, with the same band.
        assert_eq!(claim(&t, "fig10-kidnap-settles-at-new-level").measured, Some(43.0));
    }

    #[test]
    fn recovery_counts_only_the_entry_that_lasts() {
        // As above, but x_s dips to 0.2 over steps 160..170 after entering
        // the band at 143: inside for good from 170.
        let t = kidnapped(|t, base| if (160..170).contains(&t) { 0.2 } else { ramp_back(t, base) });
        for id in ["fig10-kidnap-recovers", "fig10-kidnap-settles-at-new-level"] {
            let c = claim(&t, id);
            assert_eq!(c.measured, Some(70.0), "{c:?}");
            assert!(c.note.as_ref().unwrap().contains("inside for good from step 170"), "{c:?}");
        }
    }

    /// kidnap-1000 with the event at 100 of 300 steps: cache 20 before it,
    /// 40 on steps 100..`drop`, then 10.
    fn cache_after_kidnap(drop: usize) -> reports::claims::Claim {
        let steps = 300;
        let mut run = synthetic("kidnap-1000", steps, &[(30.0, 20.0, 20.0)], 1, 0.0);
        run.scenario.events[0].step = 100;
        for t in 0..=steps {
            run.repeats[0].cache_objects[t] = match t {
                0..100 => 20.0,
                t if t < drop => 40.0,
                _ => 10.0,
            };
        }
        let mut runs = Runs::new();
        runs.insert("kidnap-1000".into(), run);
        claim(&table(&runs, &MacroFindings::default()), "fig10-kidnap-demand-reduced").clone()
    }

    #[test]
    fn the_storing_demand_is_reduced_after_its_peak() {
        // The 50-step mean peaks at 40; the last half after the event,
        // [200, 300], averages 10: 10 / 40 = 0.25. It is 10 from step 150,
        // so its 50-step mean settles at 199, before that window.
        let c = cache_after_kidnap(150);
        assert_eq!(c.measured, Some(0.25), "{c:?}");
        assert_eq!(c.verdict, Verdict::Holds);
    }

    #[test]
    fn a_claim_on_data_that_has_not_settled_says_not_settled() {
        // Cache 40 until step 200, the start of the window after the event:
        // its 50-step mean is within 1 (10 %) of 10 only from step 248 (one 40 in
        // it: 10.6), so the claim is
        // measured (0.25 again) but not judged.
        let c = cache_after_kidnap(200);
        assert_eq!(c.measured, Some(0.25), "{c:?}");
        assert_eq!(c.verdict, Verdict::NotSettled);
        let note = c.note.as_deref().unwrap();
        assert!(
            note.contains(
                "not settled: kidnap-1000 cache_objects settles at step 248 (window from step 200)"
            ),
            "{note}"
        );
        // A steady claim on a baseline whose storers ramp through the whole
        // run has not settled either.
        let mut runs = Runs::new();
        runs.insert("baseline".into(), synthetic("baseline", 400, &[(30.0, 20.0, 20.0)], 400, 0.1));
        let t = table(&runs, &MacroFindings::default());
        let c = claim(&t, "fig3a-storing-about-20");
        assert_eq!(c.verdict, Verdict::NotSettled, "{c:?}");
        assert_eq!(t.not_settled(), t.claims.iter().filter(|c| c.verdict == Verdict::NotSettled).count());
        assert!(t.to_markdown().contains(&format!(", {} not settled.", t.not_settled())));
    }

    #[test]
    fn paired_and_balance_rows_by_hand() {
        // Two repeats (n_h, n_s, cache) = (31, 19, 30) and (29, 21, 10), 50
        // objects, steady after a 100-step ramp (T = 400).
        let reps = [(31.0, 19.0, 30.0), (29.0, 21.0, 10.0)];
        let mut runs = Runs::new();
        runs.insert("baseline".into(), synthetic("baseline", 400, &reps, 100, 0.1));
        // 100 robots changing task 3x as often as the 50 of the baseline.
        runs.insert("double-robots".into(), synthetic("double-robots", 400, &[(70.0, 30.0, 20.0)], 100, 0.3));
        runs.insert("double-both".into(), synthetic("double-both", 400, &[(60.0, 40.0, 40.0)], 100, 0.0));
        let t = table(&runs, &MacroFindings::default());
        // n_s / cache per repeat: 19 / 30 and 21 / 10.
        let m = claim(&t, "fig3-storers-match-cache");
        assert!((m.measured.unwrap() - (19.0 / 30.0 + 2.1) / 2.0).abs() < 1e-12, "{m:?}");
        assert_eq!(m.verdict, Verdict::DoesNotHold);
        // (n_s / d_s) / (n_h / d_h), d_h = 50 - cache: (19/30)/(31/20), (21/10)/(29/40).
        let b = claim(&t, "sec5a-groups-equal-to-demand");
        let by_hand = ((19.0 / 30.0) / (31.0 / 20.0) + 2.1 / (29.0 / 40.0)) / 2.0;
        assert!((b.measured.unwrap() - by_hand).abs() < 1e-12, "{b:?}");
        // x_s = 0.4: 0.1 from a half.
        assert_eq!(claim(&t, "sec5a-groups-equal-halves").verdict, Verdict::DoesNotHold);
        // Every curve ramps over 100 steps: the 50-step mean enters 10 % of
        // its steady value at 118 (see faster_ramp_reaches_the_level_earlier)
        // and stays: 118 / 400.
        for id in ["fig3cd-fractions-settle", "sec5a-cache-reaches-equilibrium"] {
            let c = claim(&t, id);
            assert_eq!(c.measured, Some(118.0 / 400.0), "{c:?}");
            assert_eq!(c.verdict, Verdict::Holds);
        }
        // Cumulative changes 0.3 t: at T twice their value at T/2.
        let flat = claim(&t, "fig4a-double-robots-changes-flat");
        assert!((flat.measured.unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(flat.verdict, Verdict::DoesNotHold);
        // Totals 3x, per robot 1.5x: neither reading holds.
        let total = claim(&t, "fig4a-double-robots-changes-do-not-increase");
        assert!((total.measured.unwrap() - 3.0).abs() < 1e-12);
        let per_robot = claim(&t, "fig4a-double-robots-changes-per-robot-do-not-increase");
        assert!((per_robot.measured.unwrap() - 1.5).abs() < 1e-12, "{per_robot:?}");
        assert_eq!(per_robot.verdict, Verdict::DoesNotHold);
        // Rows say what decides them and what they hinge on.
        assert_eq!(m.evidence, Some(reports::claims::Evidence::Swarm));
        assert_eq!(m.depends_on.as_deref(), Some("baseline steady n_s"));
        // double-robots' cache 20, the baseline's (30 + 10) / 2 = 20: ratio 1.
        let same = claim(&t, "fig3-double-robots-cache-unchanged");
        assert!((same.measured.unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn storing_fractions_are_compared_with_demand_fractions_in_every_set_up() {
        // x_s = 0.4 and cache = 0.4 x objects in each run of the method:
        // x_s / (cache / objects) = 1 everywhere.
        let runs_with = |fast_cache: f64| {
            let mut runs = Runs::new();
            for &name in specs::METHOD_RUNS {
                let objects = agent_sim::presets::get(name).unwrap().scenario.swarm.objects as f64;
                let robots = agent_sim::presets::get(name).unwrap().scenario.swarm.robots as f64;
                let cache = if name == "storing-fast" { fast_cache } else { 0.4 } * objects;
                let rep = (0.6 * robots, 0.4 * robots, cache);
                runs.insert(name.into(), synthetic(name, 400, &[rep], 100, 0.1));
            }
            runs
        };
        let c = claim(
            &table(&runs_with(0.4), &MacroFindings::default()),
            "sec7-fractions-equal-demand-fractions",
        )
        .clone();
        assert!((c.measured.unwrap() - 1.0).abs() < 1e-12, "{c:?}");
        assert_eq!(c.verdict, Verdict::Holds);
        // storing-fast with twice the demand: 0.4 / 0.8 = 0.5 is farthest from 1.
        let c = claim(
            &table(&runs_with(0.8), &MacroFindings::default()),
            "sec7-fractions-equal-demand-fractions",
        )
        .clone();
        assert!((c.measured.unwrap() - 0.5).abs() < 1e-12, "{c:?}");
        assert!(c.note.as_ref().unwrap().contains("storing-fast 0.500"));
        assert_eq!(c.verdict, Verdict::DoesNotHold);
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
            m3_eq10_sum_positive: Some((2, 100)),
            m3_eq10_sum_positive_random_target: Some((9, 100)),
            micro_v_paper_target: Some(NoiseRise {
                z: 3.0,
                increase: 0.0,
                from: None,
                at: None,
                v_start: 0.3,
                v_steady: 0.01,
            }),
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
            "eq10-m3-whole-sum-can-be-positive",
            "eq10-m3-whole-sum-off-equilibrium-can-be-positive",
            "sec3-micro-v-paper-target",
        ] {
            assert_eq!(claim(&t, id).verdict, Verdict::Holds, "{id}");
        }
        assert_eq!(
            claim(&t, "eq13-v-decreasing-m2-survey").evidence,
            Some(reports::claims::Evidence::Theorem)
        );
        assert_eq!(claim(&t, "eq5-rates-decrease").evidence, Some(reports::claims::Evidence::Macro));
        // Findings read off the baseline name it (not in `runs`: no verdict
        // on the preset); the surveys of random rate matrices name no run.
        assert_eq!(claim(&t, "eq5-rates-decrease").scenarios, vec!["baseline".to_string()]);
        assert_eq!(claim(&t, "sec3-micro-v-non-increasing").scenarios, vec!["baseline".to_string()]);
        assert_eq!(claim(&t, "eq5-rates-decrease").scenario_matches_preset, None);
        assert!(claim(&t, "eq10-m3-v-can-rise").scenarios.is_empty());
        assert_eq!(claim(&t, "eq10-m3-v-can-rise").scenario_matches_preset, None);
        let rose =
            NoiseRise { increase: 0.02, from: Some(42.0), at: Some(72.0), ..m.micro_v_paper_target.unwrap() };
        let printed = MacroFindings {
            eq14_printed_not_negative: Some((100, 100)),
            kt_v_rise: Some(0.02),
            micro_v_paper_target: Some(rose),
            m3_eq10_sum_positive: Some((0, 100)),
            ..m.clone()
        };
        let t = table(&Runs::new(), &printed);
        assert!(claim(&t, "sec3-micro-v-paper-target")
            .note
            .as_ref()
            .unwrap()
            .contains("rise from step 42 to 72"));
        for id in [
            "eq14-printed-negative",
            "sec3-macro-kt-v-non-increasing",
            "sec3-micro-v-paper-target",
            "eq10-m3-whole-sum-can-be-positive",
        ] {
            assert_eq!(claim(&t, id).verdict, Verdict::DoesNotHold, "{id}");
        }
        let none_rose = MacroFindings { m3_survey: Some((0, 100)), ..m };
        assert_eq!(
            claim(&table(&Runs::new(), &none_rose), "eq10-m3-v-can-rise").verdict,
            Verdict::DoesNotHold
        );
    }
}
