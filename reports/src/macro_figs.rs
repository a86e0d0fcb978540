//! forager's own figures about the macroscopic model: the micro mean
//! against the macro trajectory from the fitted rates, and the Lyapunov
//! function V(t) of Eq. (8) on a log axis.

use crate::chart::{Figure, LineKind, Panel, RefLine, Rgb, Series, YAxis};
use crate::error::{ReportError, Result};
use crate::panels::render;
use crate::paper_figs::{APPENDIX_A_LABEL, TIME_LABEL};
use crate::trace::MeanSd;
use serde::{Deserialize, Serialize};

/// Legend text of the macro trajectory.
pub const MACRO_LABEL: &str = "macro: dx/dt = K x, fitted K (Eq. 2)";
/// Legend text of the macro curve with the measured K(t).
pub const MACRO_MEASURED_LABEL: &str = "macro: dx/dt = K(t) x, K(t) = Eq. (5) rates of the run";
/// Legend text of the fitted equilibrium line.
pub const FITTED_EQ_LABEL: &str = "fitted equilibrium (K x = 0) (dotted)";

/// One task's fraction, micro and macro.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskFraction {
    /// Task name ("harvesting", "storing", ...).
    pub name: String,
    /// Micro x_i(t): mean and sd across repeats, on [`MicroMacro::t`].
    pub micro: MeanSd,
    /// Macro x_i(t) on [`MicroMacro::macro_t`].
    pub macro_x: Vec<f64>,
    /// Macro x_i(t) with the rates the micro run showed, K(t), on
    /// [`MicroMacro::t`] (grey), if computed.
    #[serde(default)]
    pub macro_measured: Option<Vec<f64>>,
    /// Appendix A fraction (dashed), if it applies.
    pub appendix_a: Option<f64>,
    /// Equilibrium of the fitted K (dotted), if known.
    pub fitted_equilibrium: Option<f64>,
}

/// Micro against macro for one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MicroMacro {
    /// Scenario name, written in the title.
    pub scenario: String,
    /// Time steps of the micro data.
    pub t: Vec<f64>,
    /// Times of the macro solution.
    pub macro_t: Vec<f64>,
    /// One entry per task, one panel each.
    pub tasks: Vec<TaskFraction>,
}

/// The colour of a task: harvesting red and storing blue as in the paper's
/// Fig. 2, other tasks from the palette (skipping black, used for macro).
pub fn task_colour(name: &str, index: usize) -> Rgb {
    match name {
        "harvesting" => Rgb::HARVESTING,
        "storing" => Rgb::STORING,
        _ => Rgb::palette(index + 3),
    }
}

/// Spec of the micro-vs-macro figure: one panel per task with the micro
/// mean +- sd (task colour), the macro trajectory (black), the Appendix A
/// fraction (dashed) and the fitted equilibrium (dotted).
pub fn micro_vs_macro_spec(data: &MicroMacro) -> Result<Figure> {
    if data.tasks.is_empty() {
        return Err(ReportError::Empty { what: format!("tasks of micro-vs-macro `{}`", data.scenario) });
    }
    let panels = data
        .tasks
        .iter()
        .enumerate()
        .zip('a'..)
        .map(|((i, task), letter)| {
            let colour = task_colour(&task.name, i);
            let mut p = Panel::new(
                format!("({letter}) fraction {}", task.name),
                TIME_LABEL,
                format!("x_{} [fraction]", task.name),
            )
            .y_axis(YAxis::Fixed { min: 0.0, max: 1.0 });
            p.series.push(
                Series::new(
                    format!("micro {} (mean +- sd)", task.name),
                    data.t.clone(),
                    task.micro.mean.clone(),
                )
                .with_opt_sd(task.micro.sd.clone())
                .colour(colour),
            );
            if let Some(x) = &task.macro_measured {
                p.series.push(Series::new(MACRO_MEASURED_LABEL, data.t.clone(), x.clone()).colour(Rgb::GREY));
            }
            p.series.push(
                Series::new(MACRO_LABEL, data.macro_t.clone(), task.macro_x.clone()).colour(Rgb::BLACK),
            );
            if let Some(y) = task.appendix_a {
                p.refs.push(RefLine {
                    label: APPENDIX_A_LABEL.into(),
                    y,
                    colour,
                    line: LineKind::Dashed,
                    t_range: None,
                });
            }
            if let Some(y) = task.fitted_equilibrium {
                p.refs.push(RefLine {
                    label: FITTED_EQ_LABEL.into(),
                    y,
                    colour: Rgb::BLACK,
                    line: LineKind::Dotted,
                    t_range: None,
                });
            }
            p
        })
        .collect();
    Ok(Figure::new(format!("forager: micro mean vs macro model ({})", data.scenario), panels))
}

/// The micro-vs-macro figure as SVG; see [`micro_vs_macro_spec`].
pub fn micro_vs_macro(data: &MicroMacro) -> Result<String> {
    render(&micro_vs_macro_spec(data)?)
}

/// One V(t) curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VTrace {
    /// Legend text, e.g. "micro (mean +- sd)" or "macro".
    pub label: String,
    /// Time steps.
    pub t: Vec<f64>,
    /// V(t) of Eq. (8); sd across repeats for the micro curve.
    pub v: MeanSd,
    /// Colour (`None`: palette).
    pub colour: Option<Rgb>,
}

/// Spec of the Lyapunov figure: V(t) = sum_i (x_bar_i / 2) (1 - x_i /
/// x_bar_i)^2, Eq. (8), for each trace on a log10 axis. V = 0 exactly is
/// drawn on the bottom edge of the axis.
pub fn lyapunov_spec(scenario: &str, traces: &[VTrace]) -> Figure {
    let mut p = Panel::new(
        "V(t) = sum_i (x̄_i / 2) (1 - x_i / x̄_i)^2, Eq. (8)",
        TIME_LABEL,
        "V [dimensionless, log scale]",
    )
    .y_axis(YAxis::LOG);
    for tr in traces {
        let mut s =
            Series::new(tr.label.clone(), tr.t.clone(), tr.v.mean.clone()).with_opt_sd(tr.v.sd.clone());
        s.colour = tr.colour;
        p.series.push(s);
    }
    let mut fig = Figure::new(format!("forager: Lyapunov function of micro and macro ({scenario})"), vec![p]);
    fig.panel_size = (900, 460);
    fig.columns = 1;
    fig
}

/// The Lyapunov figure as SVG; see [`lyapunov_spec`].
pub fn lyapunov(scenario: &str, traces: &[VTrace]) -> Result<String> {
    render(&lyapunov_spec(scenario, traces))
}
