//! The plain data a figure is drawn from: [`Figure`] -> [`Panel`] -> [`Series`].
//!
//! These types know nothing about the simulator: the caller converts its
//! runs into means and spreads over time and the renderer in
//! [`crate::panels`] draws them.

use crate::error::{ReportError, Result};
use serde::{Deserialize, Serialize};

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// First scenario in a comparison (the paper's black line).
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Second scenario (the paper's red line); also the harvesting task.
    pub const RED: Rgb = Rgb(214, 39, 40);
    /// Third scenario (the paper's blue line); also the storing task.
    pub const BLUE: Rgb = Rgb(31, 90, 200);
    /// Further scenarios.
    pub const GREEN: Rgb = Rgb(44, 160, 44);
    /// Further scenarios.
    pub const ORANGE: Rgb = Rgb(255, 127, 14);
    /// Further scenarios.
    pub const PURPLE: Rgb = Rgb(148, 103, 189);
    /// Reference lines and event markers that belong to no series.
    pub const GREY: Rgb = Rgb(110, 110, 110);

    /// The harvesting task (red in the paper's Fig. 2).
    pub const HARVESTING: Rgb = Rgb::RED;
    /// The storing task (blue in the paper's Fig. 2).
    pub const STORING: Rgb = Rgb::BLUE;

    /// The colour of the `index`-th series when none is given: black, red,
    /// blue as in the paper's comparison figures, then green, orange, purple,
    /// repeating.
    pub fn palette(index: usize) -> Rgb {
        const P: [Rgb; 6] = [Rgb::BLACK, Rgb::RED, Rgb::BLUE, Rgb::GREEN, Rgb::ORANGE, Rgb::PURPLE];
        P[index % P.len()]
    }

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// How a line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub enum LineKind {
    /// Solid line (measured means).
    #[default]
    Solid,
    /// Dashed line (the Appendix A equilibrium, Eq. (24)).
    Dashed,
    /// Dotted line (fitted or other model references).
    Dotted,
    /// Solid line with a marker at every point (sweeps with few x values).
    Markers,
    /// A small marker at every point, no line (a scatter of robots).
    Points,
}

/// The spread drawn as a translucent band around a series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Band {
    /// mean +- sd (standard deviation across repeats).
    Sd(Vec<f64>),
    /// An explicit interval, e.g. a 95 % confidence interval.
    Interval {
        /// Lower edge, one value per x.
        lower: Vec<f64>,
        /// Upper edge, one value per x.
        upper: Vec<f64>,
    },
}

/// One curve: a mean over time (or over a swept parameter) with an optional
/// spread band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// x values (time steps for time series).
    pub t: Vec<f64>,
    /// y values (mean across repeats).
    pub mean: Vec<f64>,
    /// Optional spread band.
    pub band: Option<Band>,
    /// Colour; `None` takes [`Rgb::palette`] by the series' index in its panel.
    pub colour: Option<Rgb>,
    /// Line style.
    pub line: LineKind,
}

impl Series {
    /// A solid series without band, colour from the palette.
    pub fn new(label: impl Into<String>, t: Vec<f64>, mean: Vec<f64>) -> Self {
        Series { label: label.into(), t, mean, band: None, colour: None, line: LineKind::Solid }
    }

    /// Adds a mean +- sd band.
    pub fn with_sd(mut self, sd: Vec<f64>) -> Self {
        self.band = Some(Band::Sd(sd));
        self
    }

    /// Adds an optional mean +- sd band.
    pub fn with_opt_sd(mut self, sd: Option<Vec<f64>>) -> Self {
        self.band = sd.map(Band::Sd);
        self
    }

    /// Adds an interval band (e.g. a 95 % CI).
    pub fn with_interval(mut self, lower: Vec<f64>, upper: Vec<f64>) -> Self {
        self.band = Some(Band::Interval { lower, upper });
        self
    }

    /// Sets the colour.
    pub fn colour(mut self, colour: Rgb) -> Self {
        self.colour = Some(colour);
        self
    }

    /// Sets the line style.
    pub fn line(mut self, line: LineKind) -> Self {
        self.line = line;
        self
    }

    /// Lower and upper band edges at index `i`, if there is a band.
    pub fn band_at(&self, i: usize) -> Option<(f64, f64)> {
        match &self.band {
            None => None,
            Some(Band::Sd(sd)) => Some((self.mean[i] - sd[i], self.mean[i] + sd[i])),
            Some(Band::Interval { lower, upper }) => Some((lower[i], upper[i])),
        }
    }

    /// Checks lengths and finiteness.
    pub fn validate(&self) -> Result<()> {
        let n = self.t.len();
        if n == 0 {
            return Err(ReportError::Empty { what: format!("series `{}`", self.label) });
        }
        let mut vectors: Vec<(&'static str, &[f64])> = vec![("t", &self.t), ("mean", &self.mean)];
        match &self.band {
            None => {}
            Some(Band::Sd(sd)) => vectors.push(("sd", sd)),
            Some(Band::Interval { lower, upper }) => {
                vectors.push(("lower", lower));
                vectors.push(("upper", upper));
            }
        }
        for (what, v) in vectors {
            if v.len() != n {
                return Err(ReportError::LengthMismatch {
                    series: self.label.clone(),
                    what,
                    len: v.len(),
                    expected: n,
                });
            }
            if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(ReportError::NonFinite { series: self.label.clone(), what, index, value });
            }
        }
        Ok(())
    }
}

/// A horizontal reference line, e.g. the Appendix A equilibrium (dashed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefLine {
    /// Legend text; lines sharing a label get one legend entry.
    pub label: String,
    /// The y value.
    pub y: f64,
    /// Colour (usually the colour of the series it belongs to).
    pub colour: Rgb,
    /// Stroke (dashed for Appendix A, dotted for fitted equilibria).
    pub line: LineKind,
    /// Restricts the line to `[from, to]` on the x axis; `None` spans the panel.
    pub t_range: Option<(f64, f64)>,
}

/// A vertical marker at an event, e.g. the kidnapping at step 1000.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VLine {
    /// Text written beside the line and in the legend.
    pub label: String,
    /// x position.
    pub t: f64,
}

/// The y axis of a panel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum YAxis {
    /// Linear axis; the range is fitted to the data (and 0 when `include_zero`).
    Linear {
        /// Keep 0 inside the range (counts of robots or objects).
        include_zero: bool,
    },
    /// Fixed linear range, e.g. `[0, 1]` for fractions.
    Fixed {
        /// Bottom of the axis.
        min: f64,
        /// Top of the axis.
        max: f64,
    },
    /// log10 axis fitted to the positive data, widened to whole decades
    /// and at most `max_decades` deep below its top. Values under the
    /// bottom (including values <= 0, e.g. V(t) = 0 exactly, or a band edge
    /// mean - sd <= 0) are drawn on the bottom edge.
    Log {
        /// Depth limit of the axis in decades (see [`YAxis::LOG`]).
        max_decades: u32,
    },
}

impl YAxis {
    /// A log axis at most 8 decades deep: enough for V(t) from its start
    /// (about 0.3 for the paper's baseline) down to the noise floor of a
    /// 50-robot swarm, without a macro solution that decays to 1e-19
    /// flattening everything else.
    pub const LOG: YAxis = YAxis::Log { max_decades: 8 };
}

/// One plot of a figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Panel title, e.g. "(a) robots on the storing task".
    pub title: String,
    /// x-axis label with unit, e.g. "time \[time step\]".
    pub x_label: String,
    /// y-axis label with unit, e.g. "n_s \[robots\]".
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Horizontal reference lines.
    pub refs: Vec<RefLine>,
    /// Vertical event markers.
    pub events: Vec<VLine>,
    /// The y axis.
    pub y_axis: YAxis,
}

impl Panel {
    /// An empty panel with a linear axis that includes zero.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            refs: Vec::new(),
            events: Vec::new(),
            y_axis: YAxis::Linear { include_zero: true },
        }
    }

    /// Sets the y axis.
    pub fn y_axis(mut self, y_axis: YAxis) -> Self {
        self.y_axis = y_axis;
        self
    }
}

/// A titled grid of panels, rendered by [`crate::panels::render`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// Figure title (first line of the SVG).
    pub title: String,
    /// The panels, filled row by row.
    pub panels: Vec<Panel>,
    /// Number of panel columns.
    pub columns: usize,
    /// Size in pixels of one panel (width, height).
    pub panel_size: (u32, u32),
    /// A line series with more points than this is thinned for drawing by
    /// keeping the first, the last and the minimum and maximum of each bucket
    /// ([`crate::decimate`]), so the envelope of the curve is kept.
    pub max_points: usize,
}

impl Figure {
    /// A figure with two columns, 560 x 380 px panels and at most 1000 drawn
    /// points per series.
    pub fn new(title: impl Into<String>, panels: Vec<Panel>) -> Self {
        Figure { title: title.into(), panels, columns: 2, panel_size: (560, 380), max_points: 1000 }
    }

    /// Sets the number of columns.
    pub fn columns(mut self, columns: usize) -> Self {
        self.columns = columns.max(1);
        self
    }

    /// Number of series over all panels.
    pub fn series_count(&self) -> usize {
        self.panels.iter().map(|p| p.series.len()).sum()
    }
}
