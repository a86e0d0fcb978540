//! Run data in the shape the paper's figures need, independent of the
//! simulator's types.
//!
//! A [`ScenarioTrace`] holds, for one scenario, every quantity the paper
//! plots against time (mean and sd across repeats) and the Appendix A
//! reference values. Build it from per-repeat traces with
//! [`ScenarioTrace::from_repeats`] (fractions computed per repeat, exact
//! even when the swarm size changes, as in the kidnapping run of Fig. 10).
//! The binary's `report` reads `forager simulate` folders into it.

use crate::error::{ReportError, Result};
use serde::{Deserialize, Serialize};

/// Mean and optional standard deviation of one quantity at each time step.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MeanSd {
    /// Mean across repeats.
    pub mean: Vec<f64>,
    /// Sample standard deviation across repeats (`None`: not available).
    pub sd: Option<Vec<f64>>,
}

impl MeanSd {
    /// Mean and sample sd (divisor `r - 1`; 0 for a single repeat) of
    /// `columns[r][t]` across repeats `r`.
    pub fn across(columns: &[&[f64]]) -> MeanSd {
        if columns.is_empty() {
            return MeanSd::default();
        }
        let (mean, sd) = macro_model::stats::across(columns);
        MeanSd { mean, sd: Some(sd) }
    }
}

/// One repeat of one scenario: the counts at every step (step 0 first).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RepeatTrace {
    /// Robots on the harvesting task, n_h.
    pub n_harvesting: Vec<f64>,
    /// Robots on the storing task, n_s.
    pub n_storing: Vec<f64>,
    /// Objects lying in the cache (transfer) area.
    pub cache_objects: Vec<f64>,
    /// Cumulative task changes.
    pub task_changes: Vec<f64>,
    /// Cumulative objects delivered to the nest.
    pub nest_deliveries: Vec<f64>,
}

/// The Appendix A equilibrium for one scenario (Eq. (24):
/// n_s = r_s / (r_s + r_h) N), drawn dashed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AppendixARef {
    /// n_s of Eq. (24) \[robots\].
    pub n_storing: f64,
    /// N, the swarm size it was computed for \[robots\]; the fraction lines
    /// are n_s / N and 1 - n_s / N.
    pub robots: f64,
    /// Expected cache objects. Eq. (22) substitutes d_s = n_s, which holds
    /// when robots and objects are equally many; the caller sets this to
    /// `Some(n_storing)` in that case and `None` otherwise.
    pub cache_objects: Option<f64>,
    /// Time span the reference applies to (`None`: the whole run), e.g.
    /// before and after the kidnapping of Fig. 10.
    pub t_range: Option<(f64, f64)>,
}

impl AppendixARef {
    /// Eq. (24) for swarm size `robots` with radii `r_s` (cache outer
    /// radius) and `r_h` (harvest outer radius): n_s = r_s / (r_s + r_h) N.
    /// Sets `cache_objects` when `objects == robots` (Eq. (22)). The one
    /// Eq 24 is macro_model's; radii it refuses (not positive and finite)
    /// give NaN, a line that is not drawn.
    pub fn eq24(r_s: f64, r_h: f64, robots: f64, objects: f64) -> AppendixARef {
        let n_storing = macro_model::appendix_a::eq24_n_storing(r_s, r_h, robots).unwrap_or(f64::NAN);
        AppendixARef {
            n_storing,
            robots,
            cache_objects: (objects == robots).then_some(n_storing),
            t_range: None,
        }
    }
}

/// Everything the paper's figures plot for one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioTrace {
    /// Legend text, e.g. "50 robots, 50 objects".
    pub label: String,
    /// Time steps (0 = initial state).
    pub t: Vec<f64>,
    /// Robots harvesting, n_h \[robots\].
    pub n_harvesting: MeanSd,
    /// Robots storing, n_s \[robots\].
    pub n_storing: MeanSd,
    /// Objects in the cache area \[objects\].
    pub cache_objects: MeanSd,
    /// x_h = n_h / (n_h + n_s), per repeat then averaged.
    pub fraction_harvesting: MeanSd,
    /// x_s = n_s / (n_h + n_s), per repeat then averaged.
    pub fraction_storing: MeanSd,
    /// Cumulative task changes.
    pub task_changes: MeanSd,
    /// Cumulative nest deliveries \[objects\].
    pub nest_deliveries: MeanSd,
    /// Appendix A references (usually one; two around a kidnapping).
    pub appendix_a: Vec<AppendixARef>,
}

impl ScenarioTrace {
    /// Mean and sd across `repeats` of every quantity, with the fractions
    /// computed inside each repeat (x_s = n_s / (n_h + n_s), 0 for an empty
    /// swarm) before averaging.
    pub fn from_repeats(
        label: impl Into<String>,
        t: Vec<f64>,
        repeats: &[RepeatTrace],
    ) -> Result<ScenarioTrace> {
        let label = label.into();
        if repeats.is_empty() {
            return Err(ReportError::Empty { what: format!("repeats of `{label}`") });
        }
        for r in repeats {
            let cols: [(&'static str, &Vec<f64>); 5] = [
                ("n_harvesting", &r.n_harvesting),
                ("n_storing", &r.n_storing),
                ("cache_objects", &r.cache_objects),
                ("task_changes", &r.task_changes),
                ("nest_deliveries", &r.nest_deliveries),
            ];
            for (what, v) in cols {
                if v.len() != t.len() {
                    return Err(ReportError::LengthMismatch {
                        series: label.clone(),
                        what,
                        len: v.len(),
                        expected: t.len(),
                    });
                }
            }
        }
        let frac = |r: &RepeatTrace, storing: bool| -> Vec<f64> {
            r.n_harvesting
                .iter()
                .zip(&r.n_storing)
                .map(|(&h, &s)| {
                    let n = h + s;
                    if n > 0.0 {
                        if storing {
                            s / n
                        } else {
                            h / n
                        }
                    } else {
                        0.0
                    }
                })
                .collect()
        };
        let fs: Vec<Vec<f64>> = repeats.iter().map(|r| frac(r, true)).collect();
        let fh: Vec<Vec<f64>> = repeats.iter().map(|r| frac(r, false)).collect();
        let pick = |f: fn(&RepeatTrace) -> &Vec<f64>| {
            let cols: Vec<&[f64]> = repeats.iter().map(|r| f(r).as_slice()).collect();
            MeanSd::across(&cols)
        };
        let of = |v: &[Vec<f64>]| MeanSd::across(&v.iter().map(|c| c.as_slice()).collect::<Vec<_>>());
        Ok(ScenarioTrace {
            label,
            t,
            n_harvesting: pick(|r| &r.n_harvesting),
            n_storing: pick(|r| &r.n_storing),
            cache_objects: pick(|r| &r.cache_objects),
            fraction_harvesting: of(&fh),
            fraction_storing: of(&fs),
            task_changes: pick(|r| &r.task_changes),
            nest_deliveries: pick(|r| &r.nest_deliveries),
            appendix_a: Vec::new(),
        })
    }

    /// Adds an Appendix A reference.
    pub fn with_appendix_a(mut self, r: AppendixARef) -> Self {
        self.appendix_a.push(r);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_sd_by_hand() {
        // values 1, 3 -> mean 2, sample sd sqrt(((1-2)^2 + (3-2)^2) / 1) = sqrt 2
        let m = MeanSd::across(&[&[1.0, 0.0], &[3.0, 0.0]]);
        assert_eq!(m.mean, vec![2.0, 0.0]);
        let sd = m.sd.unwrap();
        assert!((sd[0] - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(sd[1], 0.0);
        let one = MeanSd::across(&[&[5.0]]);
        assert_eq!(one.sd, Some(vec![0.0]));
    }

    #[test]
    fn fractions_are_per_repeat_when_swarm_size_differs() {
        // After a kidnapping repeat A has 40 robots (10 storing), repeat B 30 (0 storing).
        let a = RepeatTrace { n_harvesting: vec![30.0], n_storing: vec![10.0], ..zeros(1) };
        let b = RepeatTrace { n_harvesting: vec![30.0], n_storing: vec![0.0], ..zeros(1) };
        let tr = ScenarioTrace::from_repeats("k", vec![0.0], &[a, b]).unwrap();
        // mean of 10/40 and 0/30 = 0.125, not 5 / 35.
        assert!((tr.fraction_storing.mean[0] - 0.125).abs() < 1e-12);
        assert!((tr.fraction_harvesting.mean[0] - 0.875).abs() < 1e-12);
    }

    #[test]
    fn eq24_matches_the_papers_numbers() {
        // Section V.A: 3 / (3 + 5) * 50 = 18.75; Section V.B: 3 / 18 * 50 = 8.33.
        let a = AppendixARef::eq24(3.0, 5.0, 50.0, 50.0);
        assert!((a.n_storing - 18.75).abs() < 1e-12);
        assert_eq!(a.cache_objects, Some(a.n_storing));
        let b = AppendixARef::eq24(3.0, 15.0, 50.0, 50.0);
        assert!((b.n_storing - 8.333_333).abs() < 1e-6);
        assert_eq!(AppendixARef::eq24(3.0, 5.0, 100.0, 50.0).cache_objects, None);
    }

    #[test]
    fn length_mismatch_is_reported_with_the_column() {
        let r = RepeatTrace { n_storing: vec![1.0], ..zeros(2) };
        match ScenarioTrace::from_repeats("x", vec![0.0, 1.0], &[r]) {
            Err(ReportError::LengthMismatch { what: "n_storing", len: 1, expected: 2, .. }) => {}
            other => panic!("{other:?}"),
        }
    }

    fn zeros(n: usize) -> RepeatTrace {
        RepeatTrace {
            n_harvesting: vec![0.0; n],
            n_storing: vec![0.0; n],
            cache_objects: vec![0.0; n],
            task_changes: vec![0.0; n],
            nest_deliveries: vec![0.0; n],
        }
    }
}
