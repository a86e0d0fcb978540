//! forager's own figure: fitted transition rates k_ij against a swept
//! parameter (harvest radius, storing speed factor), with 95 % CIs.

use crate::chart::{Figure, LineKind, Panel, Rgb, Series, YAxis};
use crate::error::{ReportError, Result};
use crate::panels::render;
use serde::{Deserialize, Serialize};

/// One fitted rate over the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateCurve {
    /// Legend text, e.g. "k_hs (harvesting -> storing)".
    pub label: String,
    /// Fitted value at each swept x \[1 / time step\].
    pub value: Vec<f64>,
    /// 95 % confidence interval (lower, upper) at each x, drawn as a band.
    pub ci95: Option<(Vec<f64>, Vec<f64>)>,
    /// Colour (`None`: palette).
    pub colour: Option<Rgb>,
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateSweep {
    /// Parameter name, e.g. "harvest outer radius r_h".
    pub parameter: String,
    /// Its unit, e.g. "m" or "x harvesting speed".
    pub unit: String,
    /// Swept values.
    pub x: Vec<f64>,
    /// The rates.
    pub rates: Vec<RateCurve>,
}

/// Spec: one panel per sweep, rates as lines with markers and CI bands.
pub fn rates_sweep_spec(sweeps: &[RateSweep]) -> Result<Figure> {
    if sweeps.is_empty() {
        return Err(ReportError::Empty { what: "rate sweeps".into() });
    }
    let panels = sweeps
        .iter()
        .zip('a'..)
        .map(|(sw, letter)| {
            let mut p = Panel::new(
                format!("({letter}) fitted rates vs {}", sw.parameter),
                format!("{} [{}]", sw.parameter, sw.unit),
                "k_ij [1 / time step]",
            )
            .y_axis(YAxis::Linear { include_zero: true });
            for r in &sw.rates {
                let mut s =
                    Series::new(r.label.clone(), sw.x.clone(), r.value.clone()).line(LineKind::Markers);
                if let Some((lo, hi)) = &r.ci95 {
                    s = s.with_interval(lo.clone(), hi.clone());
                }
                s.colour = r.colour;
                p.series.push(s);
            }
            p
        })
        .collect();
    let columns = sweeps.len().min(2);
    Ok(Figure::new("forager: fitted transition rates across sweeps (band: 95 % CI)", panels).columns(columns))
}

/// The sweep figure as SVG; see [`rates_sweep_spec`].
pub fn rates_sweep(sweeps: &[RateSweep]) -> Result<String> {
    render(&rates_sweep_spec(sweeps)?)
}
