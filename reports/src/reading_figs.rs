//! Figures of the reading sensitivity (issue 13): one quantity the paper
//! plots, of one run, with one mean line per reading of the paper, and the
//! value the paper states (dotted) and Appendix A's Eq. (24) (dashed) as
//! grey reference lines, so a reader sees how far a reading moves the
//! result against the paper's value.
//!
//! The caller keeps only the mean curves ([`ReadingCurve`]) of each
//! reading's runs; no spread is drawn (the lines would hide each other's
//! bands, and the claims table carries the standard errors).

use crate::chart::{Figure, LineKind, Panel, RefLine, Rgb, Series};
use crate::error::Result;
use crate::panels::render;
use crate::paper_figs::{Quantity, APPENDIX_A_LABEL, TIME_LABEL};

/// One reading's mean curve of one quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingCurve {
    /// Legend text, e.g. "default: swarm.drop_rule = on-entry".
    pub label: String,
    /// Time steps.
    pub t: Vec<f64>,
    /// The mean across repeats at each step.
    pub mean: Vec<f64>,
}

/// A reference value of one panel, drawn grey across the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Legend text.
    pub label: String,
    /// The value.
    pub y: f64,
    /// Dotted for the paper's stated value, dashed for Appendix A.
    pub line: LineKind,
}

impl Reference {
    /// The value the paper states, `text` as the paper words it (dotted).
    pub fn paper(y: f64, text: &str, source: &str) -> Reference {
        Reference { label: format!("paper: {text} ({source}) (dotted)"), y, line: LineKind::Dotted }
    }

    /// Appendix A's Eq. (24) value of the quantity (dashed).
    pub fn appendix_a(y: f64) -> Reference {
        Reference { label: APPENDIX_A_LABEL.into(), y, line: LineKind::Dashed }
    }
}

/// The colour of the `index`-th reading: the default black, then the
/// palette (red, blue, ...).
pub fn reading_colour(index: usize) -> Rgb {
    Rgb::palette(index)
}

/// One panel: `q` of the run `what` under each reading (in reading order,
/// the default first), with `refs`; titled "(letter) what: q".
pub fn reading_panel(
    letter: char,
    q: Quantity,
    what: &str,
    curves: &[ReadingCurve],
    refs: &[Reference],
) -> Panel {
    let mut panel =
        Panel::new(format!("({letter}) {what}: {}", q.title()), TIME_LABEL, q.y_label()).y_axis(q.y_axis());
    for (i, c) in curves.iter().enumerate() {
        panel
            .series
            .push(Series::new(c.label.clone(), c.t.clone(), c.mean.clone()).colour(reading_colour(i)));
    }
    panel.refs.extend(refs.iter().map(|r| RefLine {
        label: r.label.clone(),
        y: r.y,
        colour: Rgb::GREY,
        line: r.line,
        t_range: None,
    }));
    panel
}

/// The panels side by side under `title`, as SVG.
pub fn readings_figure(title: impl Into<String>, panels: Vec<Panel>) -> Result<String> {
    let columns = panels.len().min(3);
    render(&Figure::new(title, panels).columns(columns))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(label: &str, level: f64) -> ReadingCurve {
        ReadingCurve { label: label.into(), t: (0..50).map(f64::from).collect(), mean: vec![level; 50] }
    }

    #[test]
    fn a_panel_has_one_line_per_reading_and_grey_references() {
        let curves = [curve("default", 18.0), curve("uniform-path", 14.0)];
        let refs = [Reference::paper(20.0, "20", "Sec. V.A"), Reference::appendix_a(18.75)];
        let p = reading_panel('a', Quantity::NStoring, "baseline", &curves, &refs);
        assert_eq!(p.title, "(a) baseline: robots assigned to the storing task");
        assert_eq!(p.series.len(), 2);
        assert_eq!(p.series[0].colour, Some(Rgb::BLACK));
        assert_eq!(p.series[1].colour, Some(Rgb::RED));
        assert_eq!(
            p.refs.iter().map(|r| (r.y, r.line)).collect::<Vec<_>>(),
            [(20.0, LineKind::Dotted), (18.75, LineKind::Dashed)]
        );
        assert!(p.refs.iter().all(|r| r.colour == Rgb::GREY));
        let svg = readings_figure("t", vec![p]).unwrap();
        assert!(svg.contains("uniform-path") && svg.contains("paper: 20 (Sec. V.A) (dotted)"));
    }
}
