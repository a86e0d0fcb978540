//! The generic renderer: a [`Figure`] (grid of [`Panel`]s) to an SVG string.
//!
//! Every figure of the report goes through [`render`]: a title line, a grid
//! of panels (each with its own title, axis labels with units, mean lines,
//! translucent spread bands, dashed/dotted reference lines and event
//! markers) and one shared legend strip under the grid that lists every
//! distinct series, reference and event label once.
//!
//! Text is written as SVG `<text>` elements with the generic `sans-serif`
//! family; plotters is built without its font features, so layout uses its
//! built-in size estimate and no font file or fontconfig is needed.

use crate::chart::{Figure, LineKind, Panel, RefLine, Rgb, Series, YAxis};
use crate::decimate::decimate_indices;
use crate::error::{ReportError, Result};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

/// The font family written into every `<text>`: a generic CSS family, so
/// any SVG viewer picks a font it has.
pub const FONT: &str = "sans-serif";
const TITLE_PX: u32 = 44;
const LEGEND_ROW_PX: u32 = 26;
const LEGEND_SWATCH_PX: i32 = 34;
const LEGEND_FONT: u32 = 17;
/// Opacity of the spread bands.
const BAND_ALPHA: f64 = 0.18;

/// Renders `fig` to a standalone SVG document.
///
/// Fails with [`ReportError::Empty`] for a figure without panels and with
/// the first series' [`Series::validate`] error for bad data.
pub fn render(fig: &Figure) -> Result<String> {
    validate(fig)?;
    let cols = fig.columns.clamp(1, fig.panels.len());
    let rows = fig.panels.len().div_ceil(cols);
    let (pw, ph) = fig.panel_size;
    let width = pw * cols as u32;
    let entries = legend_entries(fig);
    let legend_rows = layout_legend(&entries, width);
    let legend_px = LEGEND_ROW_PX * legend_rows.len() as u32 + 8;
    let height = TITLE_PX + ph * rows as u32 + legend_px;
    let err = |e: String| ReportError::Draw { figure: fig.title.clone(), message: e };

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let (title_area, rest) = root.split_vertically(TITLE_PX);
        let title_style =
            TextStyle::from((FONT, 24).into_font()).pos(Pos::new(HPos::Center, VPos::Center)).color(&BLACK);
        title_area
            .draw_text(&fig.title, &title_style, ((width / 2) as i32, (TITLE_PX / 2) as i32))
            .map_err(|e| err(e.to_string()))?;
        let (grid, legend_area) = rest.split_vertically(ph * rows as u32);
        let cells = grid.split_evenly((rows, cols));
        for (panel, cell) in fig.panels.iter().zip(cells.iter()) {
            draw_panel(cell, panel, fig.max_points).map_err(err)?;
        }
        draw_legend(&legend_area, &legend_rows).map_err(|e| err(e.to_string()))?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    Ok(svg)
}

/// Writes an SVG (or any text) to `path`, through a temporary file renamed
/// into place so that a reader never sees half a figure.
pub fn write_svg(path: &Path, svg: &str) -> Result<()> {
    let io = |source| ReportError::Io { path: path.to_path_buf(), source };
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{file_name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, svg).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

fn validate(fig: &Figure) -> Result<()> {
    if fig.panels.is_empty() {
        return Err(ReportError::Empty { what: format!("figure `{}`", fig.title) });
    }
    for panel in &fig.panels {
        if panel.series.is_empty() {
            return Err(ReportError::Empty {
                what: format!("panel `{}` of figure `{}`", panel.title, fig.title),
            });
        }
        for s in &panel.series {
            s.validate()?;
        }
        for r in &panel.refs {
            if !r.y.is_finite() {
                return Err(ReportError::NonFinite {
                    series: r.label.clone(),
                    what: "reference y",
                    index: 0,
                    value: r.y,
                });
            }
        }
    }
    Ok(())
}

/// The colour a series is drawn in: its own, or the palette's by index.
pub(crate) fn series_colour(s: &Series, index: usize) -> Rgb {
    s.colour.unwrap_or_else(|| Rgb::palette(index))
}

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn x_range(panel: &Panel) -> Range<f64> {
    let xs = panel.series.iter().flat_map(|s| s.t.iter().copied());
    let (mut lo, mut hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if hi <= lo {
        lo -= 0.5;
        hi += 0.5;
    }
    if panel.series.iter().any(|s| matches!(s.line, LineKind::Markers | LineKind::Points)) {
        // Markers on the frame would be half hidden.
        let pad = 0.05 * (hi - lo);
        lo -= pad;
        hi += pad;
    }
    lo..hi
}

/// Every y value that must be visible: means, band edges, reference lines.
fn y_values(panel: &Panel) -> Vec<f64> {
    let mut v = Vec::new();
    for s in &panel.series {
        v.extend_from_slice(&s.mean);
        for i in 0..s.t.len() {
            if let Some((lo, hi)) = s.band_at(i) {
                v.push(lo);
                v.push(hi);
            }
        }
    }
    v.extend(panel.refs.iter().map(|r| r.y));
    v
}

/// The linear y range for `values`, padded by 5 %; 0 stays on the bottom
/// edge of count axes.
pub(crate) fn linear_range(values: &[f64], include_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) =
        values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if hi <= lo {
        let half = if lo.is_finite() && lo != 0.0 { 0.5 * lo.abs() } else { 1.0 };
        let mid = if lo.is_finite() { lo } else { 0.0 };
        return (mid - half, mid + half);
    }
    let pad = 0.05 * (hi - lo);
    let lo = if include_zero && lo == 0.0 { 0.0 } else { lo - pad };
    (lo, hi + pad)
}

/// The log10 y range: whole decades around the positive values, at most
/// `max_decades` deep.
pub(crate) fn log_range(values: &[f64], max_decades: u32) -> (f64, f64) {
    let pos = values.iter().copied().filter(|&y| y > 0.0);
    let (lo, hi) = pos.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    if !lo.is_finite() {
        return (1e-3, 1.0);
    }
    let lo = 10f64.powf(lo.log10().floor());
    let mut hi = 10f64.powf(hi.log10().ceil());
    if hi <= lo {
        hi = lo * 10.0;
    }
    (lo.max(hi / 10f64.powi(max_decades.max(1) as i32)), hi)
}

/// Tick labels without float noise: `0.3`, `1500`, `1e-4`.
pub(crate) fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.0e}");
        return s;
    }
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel,
    max_points: usize,
) -> std::result::Result<(), String> {
    let x = x_range(panel);
    let values = y_values(panel);
    match panel.y_axis {
        YAxis::Linear { include_zero } => {
            let (lo, hi) = linear_range(&values, include_zero);
            draw_on(area, panel, x, lo..hi, f64::NEG_INFINITY, max_points)
        }
        YAxis::Fixed { min, max } => draw_on(area, panel, x, min..max, f64::NEG_INFINITY, max_points),
        YAxis::Log { max_decades } => {
            let (lo, hi) = log_range(&values, max_decades);
            draw_on(area, panel, x, (lo..hi).log_scale(), lo, max_points)
        }
    }
}

/// Draws one panel on `area` with y coordinates `y`; values below `floor`
/// are drawn at `floor` (the bottom of a log axis).
fn draw_on<Y>(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel,
    x: Range<f64>,
    y: Y,
    floor: f64,
    max_points: usize,
) -> std::result::Result<(), String>
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 19))
        .margin(10)
        .margin_right(18)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d::<Range<f64>, Y>(x.clone(), y)
        .map_err(|x| e(&x))?;
    let (y_lo, y_hi) = {
        let r = chart.y_range();
        (r.start, r.end)
    };
    let fmt = |v: &f64| tick_label(*v);
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 15))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .max_light_lines(1)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|x| e(&x))?;
    let clamp = |v: f64| v.max(floor);

    // Bands first so that every line lies on top of every band.
    for (i, s) in panel.series.iter().enumerate() {
        if s.band.is_none() {
            continue;
        }
        let keep = decimate_indices(&s.mean, max_points);
        let colour = rgb(series_colour(s, i));
        let mut poly: Vec<(f64, f64)> = Vec::with_capacity(2 * keep.len());
        for &k in &keep {
            let (_, hi) = s.band_at(k).expect("band checked above");
            poly.push((s.t[k], clamp(hi)));
        }
        for &k in keep.iter().rev() {
            let (lo, _) = s.band_at(k).expect("band checked above");
            poly.push((s.t[k], clamp(lo)));
        }
        chart
            .draw_series(std::iter::once(Polygon::new(poly, colour.mix(BAND_ALPHA).filled())))
            .map_err(|x| e(&x))?;
    }
    for r in &panel.refs {
        let (a, b) = r.t_range.unwrap_or((x.start, x.end));
        let (a, b) = (a.max(x.start), b.min(x.end));
        if a < b {
            draw_line(&mut chart, vec![(a, clamp(r.y)), (b, clamp(r.y))], r.line, rgb(r.colour), 2)
                .map_err(|x| e(&x))?;
        }
    }
    for ev in &panel.events {
        if ev.t >= x.start && ev.t <= x.end {
            draw_line(&mut chart, vec![(ev.t, y_lo), (ev.t, y_hi)], LineKind::Dotted, rgb(Rgb::GREY), 2)
                .map_err(|x| e(&x))?;
        }
    }
    for (i, s) in panel.series.iter().enumerate() {
        let keep = decimate_indices(&s.mean, max_points);
        let pts: Vec<(f64, f64)> = keep.iter().map(|&k| (s.t[k], clamp(s.mean[k]))).collect();
        draw_line(&mut chart, pts, s.line, rgb(series_colour(s, i)), 2).map_err(|x| e(&x))?;
    }
    Ok(())
}

fn draw_line<'a, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    pts: Vec<(f64, f64)>,
    line: LineKind,
    colour: RGBColor,
    width: u32,
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    Y: Ranged<ValueType = f64>,
{
    let style = colour.stroke_width(width);
    match line {
        LineKind::Solid => {
            chart.draw_series(std::iter::once(PathElement::new(pts, style)))?;
        }
        LineKind::Dashed => {
            chart.draw_series(DashedLineSeries::new(pts, 9, 6, style))?;
        }
        LineKind::Dotted => {
            chart.draw_series(DashedLineSeries::new(pts, 2, 5, style))?;
        }
        LineKind::Markers => {
            chart.draw_series(std::iter::once(PathElement::new(pts.clone(), style)))?;
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))?;
        }
        LineKind::Points => {
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 2, colour.mix(0.5).filled())))?;
        }
    }
    Ok(())
}

/// One legend item: a swatch and its text.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub label: String,
    pub colour: Rgb,
    pub line: LineKind,
    pub band: bool,
    pub event: bool,
}

/// Distinct legend entries over all panels, in order of first appearance:
/// series, then reference lines, then events. A reference label used with
/// several colours (Appendix A for each scenario) gets one grey entry.
pub(crate) fn legend_entries(fig: &Figure) -> Vec<LegendEntry> {
    let mut out: Vec<LegendEntry> = Vec::new();
    for p in &fig.panels {
        for (i, s) in p.series.iter().enumerate() {
            let colour = series_colour(s, i);
            if !out.iter().any(|e| e.label == s.label && e.colour == colour) {
                out.push(LegendEntry {
                    label: s.label.clone(),
                    colour,
                    line: s.line,
                    band: s.band.is_some(),
                    event: false,
                });
            }
        }
    }
    let refs: Vec<&RefLine> = fig.panels.iter().flat_map(|p| p.refs.iter()).collect();
    for r in &refs {
        if out.iter().any(|e| e.label == r.label) {
            continue;
        }
        let one_colour = refs.iter().filter(|o| o.label == r.label).all(|o| o.colour == r.colour);
        out.push(LegendEntry {
            label: r.label.clone(),
            colour: if one_colour { r.colour } else { Rgb::GREY },
            line: r.line,
            band: false,
            event: false,
        });
    }
    for ev in fig.panels.iter().flat_map(|p| p.events.iter()) {
        if !out.iter().any(|e| e.label == ev.label) {
            out.push(LegendEntry {
                label: ev.label.clone(),
                colour: Rgb::GREY,
                line: LineKind::Dotted,
                band: false,
                event: true,
            });
        }
    }
    out
}

/// Estimated pixel width of `text` drawn with plotters font size `size`
/// (plotters writes `size / 1.24` px into the SVG; sans-serif averages
/// about 0.56 em per character).
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    0.56 * size / 1.24 * text.chars().count() as f64
}

fn entry_width(e: &LegendEntry) -> u32 {
    (LEGEND_SWATCH_PX as f64 + 8.0 + text_width(&e.label, LEGEND_FONT as f64) + 24.0) as u32
}

/// Packs entries into centred rows no wider than `width`.
fn layout_legend(entries: &[LegendEntry], width: u32) -> Vec<Vec<LegendEntry>> {
    let mut rows: Vec<Vec<LegendEntry>> = Vec::new();
    let mut used = 0;
    for e in entries {
        let w = entry_width(e);
        match rows.last_mut() {
            Some(row) if used + w <= width.saturating_sub(20) => {
                row.push(e.clone());
                used += w;
            }
            _ => {
                rows.push(vec![e.clone()]);
                used = w;
            }
        }
    }
    rows
}

fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    rows: &[Vec<LegendEntry>],
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let (width, _) = area.dim_in_pixel();
    let text = TextStyle::from((FONT, LEGEND_FONT).into_font())
        .pos(Pos::new(HPos::Left, VPos::Center))
        .color(&BLACK);
    for (r, row) in rows.iter().enumerate() {
        let total: u32 = row.iter().map(entry_width).sum();
        let mut x = (width.saturating_sub(total) / 2) as i32;
        let y = (r as u32 * LEGEND_ROW_PX + LEGEND_ROW_PX / 2) as i32;
        for e in row {
            let c = rgb(e.colour);
            if e.band {
                area.draw(&Rectangle::new(
                    [(x, y - 7), (x + LEGEND_SWATCH_PX, y + 7)],
                    c.mix(BAND_ALPHA).filled(),
                ))?;
            }
            let style = c.stroke_width(2);
            if e.event {
                let mid = x + LEGEND_SWATCH_PX / 2;
                area.draw(&DashedPathElement::new(vec![(mid, y - 9), (mid, y + 9)], 2, 4, style))?;
            } else {
                let pts = vec![(x, y), (x + LEGEND_SWATCH_PX, y)];
                match e.line {
                    LineKind::Solid => area.draw(&PathElement::new(pts, style))?,
                    LineKind::Dashed => area.draw(&DashedPathElement::new(pts, 9, 6, style))?,
                    LineKind::Dotted => area.draw(&DashedPathElement::new(pts, 2, 5, style))?,
                    LineKind::Markers => {
                        area.draw(&PathElement::new(pts, style))?;
                        area.draw(&Circle::new((x + LEGEND_SWATCH_PX / 2, y), 4, c.filled()))?;
                    }
                    LineKind::Points => {
                        area.draw(&Circle::new((x + LEGEND_SWATCH_PX / 2, y), 3, c.filled()))?;
                    }
                }
            }
            area.draw(&Text::new(e.label.clone(), (x + LEGEND_SWATCH_PX + 8, y), text.clone()))?;
            x += entry_width(e) as i32;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick_label(0.30000000000000004), "0.3");
        assert_eq!(tick_label(1500.0), "1500");
        assert_eq!(tick_label(0.0001), "1e-4");
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(2e6), "2e6");
        assert_eq!(tick_label(-2.5), "-2.5");
    }

    #[test]
    fn linear_range_by_hand() {
        // counts: 0 stays on the bottom edge, top padded by 5 % of the span
        assert_eq!(linear_range(&[0.0, 10.0, 20.0], true), (0.0, 21.0));
        // no zero wanted: both ends padded
        assert_eq!(linear_range(&[10.0, 20.0], false), (9.5, 20.5));
        // a flat series gets a visible range around it
        assert_eq!(linear_range(&[4.0, 4.0], false), (2.0, 6.0));
        assert_eq!(linear_range(&[], false), (-1.0, 1.0));
    }

    #[test]
    fn log_range_by_hand() {
        assert_eq!(log_range(&[0.3, 0.002, 0.0, -1.0], 8), (0.001, 1.0));
        assert_eq!(log_range(&[0.3, 1e-19], 8), (1e-8, 1.0));
        assert_eq!(log_range(&[5.0], 8), (1.0, 10.0));
        assert_eq!(log_range(&[0.0], 8), (1e-3, 1.0));
    }
}
