//! What a run's `thresholds.csv` shows (issue 16): the spread of the
//! robots' thresholds over time and each robot's final threshold against
//! its task changes (specialisation, Sec. V.A). The figures
//! ([`reports::threshold_figs`]) and the claims read these.
//!
//! Thresholds are those of the paper's one cache ring (cache 1, the
//! storing task's threshold): the figures and claims are of the two-task
//! arena ([`RunData`] holds two-task runs only).

use crate::records::thresholds::{ThresholdRow, Thresholds};
use crate::runs::RunData;
use macro_model::stats::Stat;
use reports::threshold_figs::{RobotPoints, ThetaBands};
use std::collections::BTreeMap;

/// The q-quantile of sorted `v` (linear between order statistics).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let at = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo as f64)
}

fn rows_of(t: &Thresholds) -> impl Iterator<Item = &ThresholdRow> {
    t.rows.iter().filter(|r| r.cache == 1)
}

/// theta of every robot, by (repeat, step).
fn by_repeat_and_step(t: &Thresholds) -> BTreeMap<(u32, u64), Vec<(u32, f64)>> {
    let mut m: BTreeMap<(u32, u64), Vec<(u32, f64)>> = BTreeMap::new();
    for r in rows_of(t) {
        m.entry((r.repeat, r.step)).or_default().push((r.robot, r.theta));
    }
    m
}

/// Population sd (the robots of a repeat are the whole swarm).
fn spread(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// The distribution of theta at each recorded step: quantiles across the
/// robots of every repeat, and the sd across a repeat's robots, mean over
/// repeats. `None` without thresholds.
pub fn theta_bands(run: &RunData) -> Option<ThetaBands> {
    let t = run.thresholds()?;
    let by = by_repeat_and_step(t);
    let steps = t.steps();
    let mut out = ThetaBands {
        label: run.name.clone(),
        t: steps.iter().map(|&s| s as f64).collect(),
        range: (run.scenario.policy.theta_min, run.scenario.policy.theta_max),
        ..ThetaBands::default()
    };
    for &step in &steps {
        let mut all: Vec<f64> = Vec::new();
        let mut spreads = Vec::new();
        for ((_, s), v) in &by {
            if *s == step {
                let thetas: Vec<f64> = v.iter().map(|x| x.1).collect();
                spreads.push(spread(&thetas));
                all.extend(thetas);
            }
        }
        all.sort_by(f64::total_cmp);
        for (k, q) in [0.1, 0.25, 0.5, 0.75, 0.9].into_iter().enumerate() {
            out.quantiles[k].push(quantile(&all, q));
        }
        out.spread.push(spreads.iter().sum::<f64>() / spreads.len().max(1) as f64);
    }
    Some(out)
}

/// Each robot of each repeat: (repeat, robot, theta at the last recorded
/// step, task changes over the run). Robots removed before the end are
/// left out.
pub fn final_theta_and_changes(run: &RunData) -> Option<Vec<(u32, u32, f64, u64)>> {
    let t = run.thresholds()?;
    let last = *t.steps().last()?;
    let mut changes: BTreeMap<(u32, u32), u64> = BTreeMap::new();
    for rep in &run.tables().repeats {
        for c in &rep.changes {
            *changes.entry((rep.repeat, c.robot)).or_default() += 1;
        }
    }
    Some(
        rows_of(t)
            .filter(|r| r.step == last)
            .map(|r| (r.repeat, r.robot, r.theta, changes.get(&(r.repeat, r.robot)).copied().unwrap_or(0)))
            .collect(),
    )
}

/// The specialisation figure's points, with the mean changes in `bins`
/// equal bins of [theta_min, theta_max].
pub fn robot_points(run: &RunData, bins: usize) -> Option<RobotPoints> {
    let pts = final_theta_and_changes(run)?;
    let (lo, hi) = (run.scenario.policy.theta_min, run.scenario.policy.theta_max);
    let width = (hi - lo) / bins.max(1) as f64;
    let mut sums = vec![(0.0, 0usize); bins.max(1)];
    for &(_, _, theta, c) in &pts {
        let b = (((theta - lo) / width).floor().max(0.0) as usize).min(sums.len() - 1);
        sums[b].0 += c as f64;
        sums[b].1 += 1;
    }
    let binned = sums
        .iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(b, s)| (lo + (b as f64 + 0.5) * width, s.0 / s.1 as f64))
        .unzip();
    Some(RobotPoints {
        label: run.name.clone(),
        final_theta: pts.iter().map(|p| p.2).collect(),
        changes: pts.iter().map(|p| p.3 as f64).collect(),
        binned,
    })
}

/// Pearson's r of `x` and `y` (0 when either is constant).
pub fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len()) as f64;
    if n < 2.0 {
        return 0.0;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// Per repeat: Pearson's r between the robots' final theta and their task
/// changes; mean and sd across repeats.
pub fn theta_changes_correlation(run: &RunData) -> Option<Stat> {
    let pts = final_theta_and_changes(run)?;
    let mut per: BTreeMap<u32, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for (rep, _, theta, c) in pts {
        let e = per.entry(rep).or_default();
        e.0.push(theta);
        e.1.push(c as f64);
    }
    let r: Vec<f64> = per.values().map(|(x, y)| correlation(x, y)).collect();
    (!r.is_empty()).then(|| Stat::of(&r))
}

/// Per repeat: the share of pairs of robots whose thresholds at the last
/// step differ (thresholds are whole numbers under Eq. 6 with integer
/// counts, so at most theta_max - theta_min + 1 values exist); mean and sd
/// across repeats.
pub fn pairs_differing(run: &RunData) -> Option<Stat> {
    let pts = final_theta_and_changes(run)?;
    let mut per: BTreeMap<u32, Vec<f64>> = BTreeMap::new();
    for (rep, _, theta, _) in pts {
        per.entry(rep).or_default().push(theta);
    }
    let shares: Vec<f64> = per
        .values()
        .filter(|v| v.len() >= 2)
        .map(|v| {
            let mut differ = 0usize;
            for i in 0..v.len() {
                differ += v[i + 1..].iter().filter(|&&b| b != v[i]).count();
            }
            differ as f64 / (v.len() * (v.len() - 1) / 2) as f64
        })
        .collect();
    (!shares.is_empty()).then(|| Stat::of(&shares))
}

/// Per repeat: the mean task changes of the robots whose final theta is
/// above the repeat's median over those at or below it; mean and sd across
/// repeats (repeats where either group has no changes left out).
pub fn high_over_low_theta_changes(run: &RunData) -> Option<Stat> {
    let pts = final_theta_and_changes(run)?;
    let mut per: BTreeMap<u32, Vec<(f64, f64)>> = BTreeMap::new();
    for (rep, _, theta, c) in pts {
        per.entry(rep).or_default().push((theta, c as f64));
    }
    let ratios: Vec<f64> = per
        .values()
        .filter_map(|v| {
            let mut thetas: Vec<f64> = v.iter().map(|p| p.0).collect();
            thetas.sort_by(f64::total_cmp);
            let median = quantile(&thetas, 0.5);
            let mean = |f: &dyn Fn(f64) -> bool| {
                let g: Vec<f64> = v.iter().filter(|p| f(p.0)).map(|p| p.1).collect();
                (!g.is_empty()).then(|| g.iter().sum::<f64>() / g.len() as f64)
            };
            let (hi, lo) = (mean(&|t| t > median)?, mean(&|t| t <= median)?);
            (lo > 0.0).then(|| hi / lo)
        })
        .collect();
    (!ratios.is_empty()).then(|| Stat::of(&ratios))
}

/// The sd of theta across a repeat's robots at `step` (mean over repeats);
/// `None` when the step was not recorded.
pub fn spread_at(run: &RunData, step: u64) -> Option<f64> {
    let by = by_repeat_and_step(run.thresholds()?);
    let v: Vec<f64> = by
        .iter()
        .filter(|((_, s), _)| *s == step)
        .map(|(_, v)| spread(&v.iter().map(|x| x.1).collect::<Vec<_>>()))
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Sec. V.E: among the harvesters at step `event` (thresholds recorded
/// there), the mean theta of those that switch to storing within `within`
/// steps over the mean theta of those that do not, pooled over repeats;
/// with the counts of switchers and stayers. `None` when the step was not
/// recorded or a group is empty.
pub fn switchers_theta_ratio(run: &RunData, event: u64, within: u64) -> Option<(f64, usize, usize)> {
    let t = run.thresholds()?;
    let mut switched: BTreeMap<(u32, u32), bool> = BTreeMap::new();
    for rep in &run.tables().repeats {
        for c in rep.changes.iter().filter(|c| c.step > event && c.step <= event + within && c.to == 1) {
            switched.insert((rep.repeat, c.robot), true);
        }
    }
    let (mut yes, mut no) = (Vec::new(), Vec::new());
    for r in rows_of(t).filter(|r| r.step == event && r.task == 0) {
        if switched.contains_key(&(r.repeat, r.robot)) {
            yes.push(r.theta);
        } else {
            no.push(r.theta);
        }
    }
    if yes.is_empty() || no.is_empty() {
        return None;
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    Some((mean(&yes) / mean(&no), yes.len(), no.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_and_correlation_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.25), 2.0);
        assert_eq!(quantile(&v, 0.1), 1.4);
        assert!((correlation(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]) - 1.0).abs() < 1e-12);
        assert!((correlation(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        assert_eq!(correlation(&[1.0, 1.0], &[1.0, 2.0]), 0.0);
        assert_eq!(spread(&[1.0, 3.0]), 1.0);
    }
}
