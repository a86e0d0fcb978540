//! The figures of one run, whatever its scenario: what a user wants to see
//! of their own run beside the paper's layouts (which need the presets).
//!
//! - [`tasks`]: n_h, n_s and the fractions x_h, x_s over time, mean +- sd
//!   across repeats, the Appendix A equilibrium (Eq. 24) dashed;
//! - [`activity`]: objects in the cache, cumulative task changes and nest
//!   deliveries.
//!
//! Events of the scenario (a kidnapping) are dotted vertical lines in
//! every panel. The macro model against the run and V(t) are
//! [`crate::macro_figs`]'s; the arena is [`crate::arena`]'s.

use crate::chart::{Figure, Rgb, VLine};
use crate::error::Result;
use crate::panels::render;
use crate::paper_figs::{comparison_figure, Quantity};
use crate::trace::ScenarioTrace;

/// The panels of [`tasks`]: n_h, n_s, x_h, x_s.
pub const TASK_PANELS: [Quantity; 4] =
    [Quantity::NHarvesting, Quantity::NStoring, Quantity::FractionHarvesting, Quantity::FractionStoring];

/// The panels of [`activity`]: cache objects, task changes, nest deliveries.
pub const ACTIVITY_PANELS: [Quantity; 3] =
    [Quantity::CacheObjects, Quantity::TaskChanges, Quantity::NestDeliveries];

fn one_run(title: String, quantities: &[Quantity], run: &ScenarioTrace, events: &[VLine]) -> Figure {
    let mut fig = comparison_figure(title, quantities, &[(run, Rgb::BLACK)]);
    for p in &mut fig.panels {
        p.events.extend(events.iter().cloned());
    }
    fig
}

/// Spec of the task figure of `run` (named by its label): (a) n_h,
/// (b) n_s, (c) x_h, (d) x_s, each mean +- sd with Appendix A dashed.
pub fn tasks_spec(run: &ScenarioTrace, events: &[VLine]) -> Figure {
    one_run(format!("forager: robots on each task ({})", run.label), &TASK_PANELS, run, events)
}

/// The task figure as SVG; see [`tasks_spec`].
pub fn tasks(run: &ScenarioTrace, events: &[VLine]) -> Result<String> {
    render(&tasks_spec(run, events))
}

/// Spec of the activity figure of `run`: (a) cache objects (Appendix A
/// dashed when robots and objects are equally many), (b) cumulative task
/// changes, (c) cumulative nest deliveries; three panels in a row.
pub fn activity_spec(run: &ScenarioTrace, events: &[VLine]) -> Figure {
    let mut fig = one_run(
        format!("forager: cache, task changes and deliveries ({})", run.label),
        &ACTIVITY_PANELS,
        run,
        events,
    )
    .columns(3);
    // As wide as two of the default panels, so the page shows it at the same scale.
    fig.panel_size = (400, 380);
    fig
}

/// The activity figure as SVG; see [`activity_spec`].
pub fn activity(run: &ScenarioTrace, events: &[VLine]) -> Result<String> {
    render(&activity_spec(run, events))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::scenario;

    #[test]
    fn one_run_gets_every_quantity_with_appendix_a_and_its_events() {
        let run = scenario("my run", 50.0, 18.75, 300, 3, 4);
        let kidnap = [VLine { label: "storing robots removed (step 150)".into(), t: 150.0 }];
        let t = tasks_spec(&run, &kidnap);
        assert_eq!(t.panels.len(), 4);
        assert!(t.title.contains("my run"));
        // Appendix A on n_h, n_s and both fractions; the event everywhere.
        assert!(t.panels.iter().all(|p| p.refs.len() == 1 && p.events.len() == 1));
        assert!((t.panels[1].refs[0].y - 18.75).abs() < 1e-12);
        assert!(t.panels.iter().all(|p| p.series.len() == 1 && p.series[0].band.is_some()));
        let a = activity_spec(&run, &[]);
        assert_eq!((a.panels.len(), a.columns), (3, 3));
        assert!(a.panels[1].refs.is_empty() && a.panels[2].refs.is_empty());
        let svg = activity(&run, &[]).unwrap();
        assert!(svg.contains("objects stored in the nest") && svg.contains("total number of task changes"));
        assert!(tasks(&run, &kidnap).unwrap().contains("storing robots removed (step 150)"));
    }
}
