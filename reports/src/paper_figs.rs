//! The paper's result figures, Fig. 3 to Fig. 10, regenerated from
//! [`ScenarioTrace`]s.
//!
//! Every figure is a grid of [`Quantity`] panels with one mean line and one
//! mean +- sd band per scenario, and the Appendix A equilibrium (Eq. (24),
//! n_s = r_s / (r_s + r_h) N) dashed in the scenario's colour wherever n_s,
//! or a fraction derived from it, is drawn. The scenario arguments are
//! named so that each gets the colour the paper gives it (black for the
//! original, red and blue for the variants).

use crate::chart::{Figure, LineKind, Panel, RefLine, Rgb, Series, VLine, YAxis};
use crate::error::Result;
use crate::panels::render;
use crate::trace::{AppendixARef, MeanSd, ScenarioTrace};

/// x-axis label of every time-series panel.
pub const TIME_LABEL: &str = "time [time step]";
/// Legend text of the Appendix A reference lines.
pub const APPENDIX_A_LABEL: &str = "Appendix A, Eq. (24) (dashed)";

/// A quantity the paper plots against time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantity {
    /// n_s, robots on the storing task (Fig. 3(a)).
    NStoring,
    /// n_h, robots on the harvesting task.
    NHarvesting,
    /// Objects remaining in the transfer (cache) area (Fig. 3(b)).
    CacheObjects,
    /// Proportion of robots harvesting (Fig. 3(c)).
    FractionHarvesting,
    /// Proportion of robots storing (Fig. 3(d)).
    FractionStoring,
    /// Total number of task changes, cumulative (Fig. 4(a)).
    TaskChanges,
    /// Objects stored in the nest, cumulative (Fig. 4(b)).
    NestDeliveries,
}

impl Quantity {
    /// Panel title without its letter, after the paper's captions.
    pub fn title(self) -> &'static str {
        match self {
            Quantity::NStoring => "robots assigned to the storing task",
            Quantity::NHarvesting => "robots assigned to the harvesting task",
            Quantity::CacheObjects => "objects remaining in the transfer area",
            Quantity::FractionHarvesting => "proportion of robots harvesting",
            Quantity::FractionStoring => "proportion of robots storing",
            Quantity::TaskChanges => "total number of task changes",
            Quantity::NestDeliveries => "objects stored in the nest",
        }
    }

    /// y-axis label with its unit.
    pub fn y_label(self) -> &'static str {
        match self {
            Quantity::NStoring => "n_s [robots]",
            Quantity::NHarvesting => "n_h [robots]",
            Quantity::CacheObjects => "cache objects [objects]",
            Quantity::FractionHarvesting => "x_h [fraction]",
            Quantity::FractionStoring => "x_s [fraction]",
            Quantity::TaskChanges => "task changes [count, cumulative]",
            Quantity::NestDeliveries => "nest deliveries [objects, cumulative]",
        }
    }

    /// The data of this quantity in `tr`.
    pub fn of(self, tr: &ScenarioTrace) -> &MeanSd {
        match self {
            Quantity::NStoring => &tr.n_storing,
            Quantity::NHarvesting => &tr.n_harvesting,
            Quantity::CacheObjects => &tr.cache_objects,
            Quantity::FractionHarvesting => &tr.fraction_harvesting,
            Quantity::FractionStoring => &tr.fraction_storing,
            Quantity::TaskChanges => &tr.task_changes,
            Quantity::NestDeliveries => &tr.nest_deliveries,
        }
    }

    /// The Appendix A value of this quantity, if Appendix A predicts one:
    /// n_s, N - n_s, n_s / N, 1 - n_s / N, or the cache count of Eq. (22).
    pub fn appendix_a(self, a: &AppendixARef) -> Option<f64> {
        match self {
            Quantity::NStoring => Some(a.n_storing),
            Quantity::NHarvesting => Some(a.robots - a.n_storing),
            Quantity::FractionStoring => Some(a.n_storing / a.robots),
            Quantity::FractionHarvesting => Some(1.0 - a.n_storing / a.robots),
            Quantity::CacheObjects => a.cache_objects,
            Quantity::TaskChanges | Quantity::NestDeliveries => None,
        }
    }

    /// The y axis the quantity is drawn on: fractions on [0, 1], counts
    /// from zero.
    pub fn y_axis(self) -> YAxis {
        match self {
            Quantity::FractionHarvesting | Quantity::FractionStoring => YAxis::Fixed { min: 0.0, max: 1.0 },
            _ => YAxis::Linear { include_zero: true },
        }
    }
}

/// One panel: `q` for every scenario, in the given colours, with the
/// Appendix A lines; `letter` prefixes the title as in the paper, "(a) ...".
pub fn quantity_panel(letter: char, q: Quantity, scenarios: &[(&ScenarioTrace, Rgb)]) -> Panel {
    let mut panel =
        Panel::new(format!("({letter}) {}", q.title()), TIME_LABEL, q.y_label()).y_axis(q.y_axis());
    for (tr, colour) in scenarios {
        let d = q.of(tr);
        panel.series.push(
            Series::new(tr.label.clone(), tr.t.clone(), d.mean.clone())
                .with_opt_sd(d.sd.clone())
                .colour(*colour),
        );
        for a in &tr.appendix_a {
            if let Some(y) = q.appendix_a(a) {
                panel.refs.push(RefLine {
                    label: APPENDIX_A_LABEL.into(),
                    y,
                    colour: *colour,
                    line: LineKind::Dashed,
                    t_range: a.t_range,
                });
            }
        }
    }
    panel
}

/// A figure with one panel per quantity, lettered (a), (b), ...
pub fn comparison_figure(
    title: impl Into<String>,
    quantities: &[Quantity],
    scenarios: &[(&ScenarioTrace, Rgb)],
) -> Figure {
    let panels =
        quantities.iter().zip('a'..).map(|(&q, letter)| quantity_panel(letter, q, scenarios)).collect();
    Figure::new(title, panels)
}

/// The four panels of Figs. 7-10: cache objects, n_s, x_h, x_s.
pub const FOUR_PANELS: [Quantity; 4] =
    [Quantity::CacheObjects, Quantity::NStoring, Quantity::FractionHarvesting, Quantity::FractionStoring];

/// Fig. 3 spec: (a) n_s, (b) cache objects, (c) x_h, (d) x_s for the
/// original run (black), robots and objects doubled (red) and robots
/// doubled (blue).
pub fn fig3_spec(
    baseline: &ScenarioTrace,
    double_both: &ScenarioTrace,
    double_robots: &ScenarioTrace,
) -> Figure {
    comparison_figure(
        "Fig. 3 (forager): division of labour with varied numbers of robots and objects",
        &[
            Quantity::NStoring,
            Quantity::CacheObjects,
            Quantity::FractionHarvesting,
            Quantity::FractionStoring,
        ],
        &[(baseline, Rgb::BLACK), (double_both, Rgb::RED), (double_robots, Rgb::BLUE)],
    )
}

/// Fig. 3 as SVG; see [`fig3_spec`].
pub fn fig3(
    baseline: &ScenarioTrace,
    double_both: &ScenarioTrace,
    double_robots: &ScenarioTrace,
) -> Result<String> {
    render(&fig3_spec(baseline, double_both, double_robots))
}

/// Fig. 4 spec: (a) cumulative task changes, (b) objects stored in the
/// nest, for the three scenarios of Fig. 3 in the same colours.
pub fn fig4_spec(
    baseline: &ScenarioTrace,
    double_both: &ScenarioTrace,
    double_robots: &ScenarioTrace,
) -> Figure {
    comparison_figure(
        "Fig. 4 (forager): task changes and nest deliveries",
        &[Quantity::TaskChanges, Quantity::NestDeliveries],
        &[(baseline, Rgb::BLACK), (double_both, Rgb::RED), (double_robots, Rgb::BLUE)],
    )
}

/// Fig. 4 as SVG; see [`fig4_spec`].
pub fn fig4(
    baseline: &ScenarioTrace,
    double_both: &ScenarioTrace,
    double_robots: &ScenarioTrace,
) -> Result<String> {
    render(&fig4_spec(baseline, double_both, double_robots))
}

/// Fig. 5 spec: threshold rule, Eq. (4) with Eq. (6) (black), against the
/// no-threshold rule, Eq. (18) (red): (a) cache objects, (b) n_s, (c) task
/// changes, (d) nest deliveries.
pub fn fig5_spec(threshold: &ScenarioTrace, no_threshold: &ScenarioTrace) -> Figure {
    comparison_figure(
        "Fig. 5 (forager): with threshold (Eq. 4) vs without threshold (Eq. 18)",
        &[Quantity::CacheObjects, Quantity::NStoring, Quantity::TaskChanges, Quantity::NestDeliveries],
        &[(threshold, Rgb::BLACK), (no_threshold, Rgb::RED)],
    )
}

/// Fig. 5 as SVG; see [`fig5_spec`].
pub fn fig5(threshold: &ScenarioTrace, no_threshold: &ScenarioTrace) -> Result<String> {
    render(&fig5_spec(threshold, no_threshold))
}

/// Fig. 6 spec: the known-target rule, Eq. (19) (black): (a) n_s,
/// (b) task changes. The paper draws it alone; `compare` (e.g. the
/// threshold run of Fig. 5) is drawn in red when given.
pub fn fig6_spec(known_target: &ScenarioTrace, compare: Option<&ScenarioTrace>) -> Figure {
    let mut scenarios = vec![(known_target, Rgb::BLACK)];
    scenarios.extend(compare.map(|c| (c, Rgb::RED)));
    comparison_figure(
        "Fig. 6 (forager): known target distribution (Eq. 19)",
        &[Quantity::NStoring, Quantity::TaskChanges],
        &scenarios,
    )
}

/// Fig. 6 as SVG; see [`fig6_spec`].
pub fn fig6(known_target: &ScenarioTrace, compare: Option<&ScenarioTrace>) -> Result<String> {
    render(&fig6_spec(known_target, compare))
}

/// Fig. 7 spec: harvest radius 5 m (black) against 15 m (red), the four
/// panels of [`FOUR_PANELS`].
pub fn fig7_spec(radius_5m: &ScenarioTrace, radius_15m: &ScenarioTrace) -> Figure {
    comparison_figure(
        "Fig. 7 (forager): foraging area radius 5 m vs 15 m",
        &FOUR_PANELS,
        &[(radius_5m, Rgb::BLACK), (radius_15m, Rgb::RED)],
    )
}

/// Fig. 7 as SVG; see [`fig7_spec`].
pub fn fig7(radius_5m: &ScenarioTrace, radius_15m: &ScenarioTrace) -> Result<String> {
    render(&fig7_spec(radius_5m, radius_15m))
}

/// Fig. 8 spec: storing speed x1 (black), x0.5 (blue) and x4 (red), as in
/// the paper's Section V.C.
pub fn fig8_spec(speed_x1: &ScenarioTrace, speed_half: &ScenarioTrace, speed_x4: &ScenarioTrace) -> Figure {
    comparison_figure(
        "Fig. 8 (forager): storing robots' speed x1, x0.5, x4",
        &FOUR_PANELS,
        &[(speed_x1, Rgb::BLACK), (speed_half, Rgb::BLUE), (speed_x4, Rgb::RED)],
    )
}

/// Fig. 8 as SVG; see [`fig8_spec`].
pub fn fig8(
    speed_x1: &ScenarioTrace,
    speed_half: &ScenarioTrace,
    speed_x4: &ScenarioTrace,
) -> Result<String> {
    render(&fig8_spec(speed_x1, speed_half, speed_x4))
}

/// Fig. 9 spec: no task-change delay (black) against a 50-step pause after
/// every change (red). The paper does not name the colours; we keep black
/// for the original condition.
pub fn fig9_spec(no_delay: &ScenarioTrace, delay: &ScenarioTrace) -> Figure {
    comparison_figure(
        "Fig. 9 (forager): task-change delay 0 vs 50 steps",
        &FOUR_PANELS,
        &[(no_delay, Rgb::BLACK), (delay, Rgb::RED)],
    )
}

/// Fig. 9 as SVG; see [`fig9_spec`].
pub fn fig9(no_delay: &ScenarioTrace, delay: &ScenarioTrace) -> Result<String> {
    render(&fig9_spec(no_delay, delay))
}

/// Fig. 10 spec: all storing robots removed at `event_step` (1000 in the
/// paper), with a dotted marker at the event. Fractions are of the robots
/// remaining (see [`ScenarioTrace::from_repeats`]).
pub fn fig10_spec(kidnap: &ScenarioTrace, event_step: f64) -> Figure {
    let mut fig = comparison_figure(
        "Fig. 10 (forager): storing robots kidnapped",
        &FOUR_PANELS,
        &[(kidnap, Rgb::BLACK)],
    );
    for p in &mut fig.panels {
        p.events.push(VLine { label: format!("storing robots removed (step {event_step})"), t: event_step });
    }
    fig
}

/// Fig. 10 as SVG; see [`fig10_spec`].
pub fn fig10(kidnap: &ScenarioTrace, event_step: f64) -> Result<String> {
    render(&fig10_spec(kidnap, event_step))
}
