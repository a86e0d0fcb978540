//! The threshold figures (issue 16): how the robots' response thresholds
//! (Eq. 6) spread from their common start, and whether robots with low
//! thresholds change task less (specialisation, Sec. V.A).
//!
//! - [`theta_over_time`]: (a) the distribution of theta across the robots
//!   of every repeat at each recorded step, median with the 10-90 % band
//!   and the quartiles; (b) the sd of theta across one repeat's robots,
//!   mean over repeats (0 at the start: every robot starts at theta_min);
//! - [`specialisation`]: each robot's task changes over the run against
//!   its threshold at the last step, one point per robot and repeat, with
//!   the mean changes of robots binned by threshold.
//!
//! The caller computes the statistics ([`ThetaBands`], [`RobotPoints`]);
//! the figures only draw them.

use crate::chart::{Figure, LineKind, Panel, RefLine, Rgb, Series, YAxis};
use crate::error::Result;
use crate::panels::render;

/// The distribution of theta over time, one entry per recorded step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThetaBands {
    /// The run's label.
    pub label: String,
    /// The recorded steps.
    pub t: Vec<f64>,
    /// 10 %, 25 %, 50 %, 75 % and 90 % quantiles across robots and repeats.
    pub quantiles: [Vec<f64>; 5],
    /// sd of theta across a repeat's robots, mean over repeats.
    pub spread: Vec<f64>,
    /// theta_min and theta_max (dashed).
    pub range: (f64, f64),
}

/// One point per robot and repeat.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotPoints {
    /// The run's label.
    pub label: String,
    /// Each robot's theta at the last step.
    pub final_theta: Vec<f64>,
    /// Each robot's task changes over the run.
    pub changes: Vec<f64>,
    /// Bin centres of theta and the mean changes of the robots in each bin
    /// (bins without robots left out).
    pub binned: (Vec<f64>, Vec<f64>),
}

fn bounds(range: (f64, f64)) -> Vec<RefLine> {
    [("theta_min", range.0), ("theta_max", range.1)]
        .into_iter()
        .map(|(_, y)| RefLine {
            label: "theta_min, theta_max".into(),
            y,
            colour: Rgb::GREY,
            line: LineKind::Dashed,
            t_range: None,
        })
        .collect()
}

/// Spec of the theta-over-time figure; see the module docs.
pub fn theta_over_time_spec(b: &ThetaBands) -> Figure {
    let [q10, q25, q50, q75, q90] = b.quantiles.clone();
    let mut a = Panel::new("(a) thresholds across robots and repeats", "time [time step]", "theta (Eq. 6)");
    a.series.push(
        Series::new("median, 10-90 % band", b.t.clone(), q50).with_interval(q10, q90).colour(Rgb::BLUE),
    );
    a.series.push(Series::new("quartiles", b.t.clone(), q25).colour(Rgb::BLUE).line(LineKind::Dotted));
    a.series.push(Series::new("quartiles", b.t.clone(), q75).colour(Rgb::BLUE).line(LineKind::Dotted));
    a.refs = bounds(b.range);
    let mut s = Panel::new(
        "(b) spread of thresholds within a repeat",
        "time [time step]",
        "sd of theta across robots",
    );
    s.series.push(
        Series::new("sd across robots, mean over repeats", b.t.clone(), b.spread.clone()).colour(Rgb::BLACK),
    );
    Figure::new(format!("forager: the robots' thresholds over time ({})", b.label), vec![a, s])
}

/// The theta-over-time figure as SVG.
pub fn theta_over_time(b: &ThetaBands) -> Result<String> {
    render(&theta_over_time_spec(b))
}

/// Spec of the specialisation figure; see the module docs.
pub fn specialisation_spec(p: &RobotPoints) -> Figure {
    let mut a = Panel::new(
        "task changes of each robot against its final threshold",
        "theta at the last step",
        "task changes over the run [changes]",
    );
    a.series.push(
        Series::new("one robot of one repeat", p.final_theta.clone(), p.changes.clone())
            .colour(Rgb::GREY)
            .line(LineKind::Points),
    );
    if !p.binned.0.is_empty() {
        a.series.push(
            Series::new("mean of the robots in each theta bin", p.binned.0.clone(), p.binned.1.clone())
                .colour(Rgb::BLACK)
                .line(LineKind::Markers),
        );
    }
    a.y_axis = YAxis::Linear { include_zero: true };
    let mut fig = Figure::new(
        format!("forager: specialisation, task changes against threshold ({})", p.label),
        vec![a],
    )
    .columns(1);
    // Every robot is a point: never thinned.
    fig.max_points = usize::MAX;
    fig
}

/// The specialisation figure as SVG.
pub fn specialisation(p: &RobotPoints) -> Result<String> {
    render(&specialisation_spec(p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_figures_draw_what_they_are_given() {
        let t: Vec<f64> = (0..5).map(|i| 50.0 * i as f64).collect();
        let q = |k: f64| t.iter().map(|&x| 0.1 + k * x / 1000.0).collect::<Vec<f64>>();
        let b = ThetaBands {
            label: "baseline".into(),
            t: t.clone(),
            quantiles: [q(0.0), q(0.5), q(1.0), q(1.5), q(2.0)],
            spread: q(0.3),
            range: (0.1, 1.0),
        };
        let f = theta_over_time_spec(&b);
        assert_eq!(f.panels.len(), 2);
        assert_eq!(f.panels[0].series[0].band_at(4), Some((0.1, 0.5)));
        let svg = theta_over_time(&b).unwrap();
        assert!(svg.contains("median, 10-90 % band") && svg.contains("baseline"));
        let p = RobotPoints {
            label: "baseline".into(),
            final_theta: vec![0.1, 0.5, 0.9],
            changes: vec![2.0, 10.0, 30.0],
            binned: (vec![0.25, 0.75], vec![6.0, 30.0]),
        };
        let svg = specialisation(&p).unwrap();
        // Three robots drawn as points (and one legend swatch), two bin means.
        assert!(svg.matches("<circle").count() >= 3 + 2, "{}", svg.matches("<circle").count());
        assert!(svg.contains("theta at the last step"));
    }
}
