//! The Fig. 2 analogue: the arena at one step, and an animated SVG of a run.
//!
//! Drawn as hand-written SVG rather than through plotters: the picture is a
//! handful of circles and stars, and the animation needs SMIL elements that
//! plotters cannot emit. The look follows the paper's Fig. 2 caption: the
//! nest (inner circle) yellow, the cache (transfer) ring sky-blue, the
//! harvesting ring white; harvesting robots red and storing robots blue,
//! empty circles when unladen and filled when laden; food objects as black
//! stars. A chain of M >= 3 tasks (forager's, issue 12) draws its M - 1
//! cache rings in two alternating blues and its relay robots in colours of
//! their own.

use crate::error::{ReportError, Result};
use crate::markup::escape;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// Nest ground colour (yellow).
pub const NEST_FILL: &str = "#ffe74c";
/// Cache (transfer) area ground colour (sky-blue).
pub const CACHE_FILL: &str = "#87ceeb";
/// Harvesting area ground colour (white).
pub const HARVEST_FILL: &str = "#ffffff";
/// Ground colour of every other cache ring of a chain, counted from the
/// innermost (a lighter sky-blue), so neighbouring rings stay apart.
pub const CACHE_FILL_ALT: &str = "#c4e6f5";
/// Relay robots' colours, relay_1 first (then again from the start).
pub const RELAY_COLOURS: [&str; 6] = ["#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];

/// A robot's task in a snapshot: harvesting (index 0 of `transitions.csv`),
/// storing (the last index) or, in a chain, relay task `relay_k` (index k).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotTask {
    /// Harvesting, drawn red.
    Harvesting,
    /// Storing, drawn blue.
    Storing,
    /// Relay task `relay_k` of a chain (k >= 1), drawn in
    /// [`RELAY_COLOURS`]`[k - 1]`.
    Relay(u8),
}

impl RobotTask {
    fn colour(self) -> &'static str {
        match self {
            RobotTask::Harvesting => "#d62728",
            RobotTask::Storing => "#1f5ac8",
            RobotTask::Relay(k) => RELAY_COLOURS[usize::from(k.max(1) - 1) % RELAY_COLOURS.len()],
        }
    }

    fn name(self) -> String {
        match self {
            RobotTask::Harvesting => "harvesting".into(),
            RobotTask::Storing => "storing".into(),
            RobotTask::Relay(k) => format!("relay_{k}"),
        }
    }
}

/// What the picture shows of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotView {
    /// x position \[m\], arena centre at 0.
    pub x: f64,
    /// y position \[m\].
    pub y: f64,
    /// Current task.
    pub task: RobotTask,
    /// Carrying an object.
    pub laden: bool,
}

/// The arena at one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArenaSnapshot {
    /// Time step.
    pub step: u64,
    /// Nest radius \[m\] (1 m in the paper, Section IV.A).
    pub nest_radius: f64,
    /// Outer radius of the (innermost) cache ring \[m\] (3 m).
    pub cache_outer_radius: f64,
    /// A chain's other cache rings' outer radii, inside out \[m\]; empty for
    /// the paper's arena.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub relay_radii: Vec<f64>,
    /// Outer radius of the harvesting ring \[m\] (5 m).
    pub harvest_outer_radius: f64,
    /// The robots.
    pub robots: Vec<RobotView>,
    /// Food objects lying on the ground \[m\].
    pub items: Vec<(f64, f64)>,
}

/// Drawing options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArenaStyle {
    /// Width of the picture in pixels; the arena disc fills it less margins.
    pub size_px: u32,
    /// Title before " at step N".
    pub title: String,
    /// Robot diameter \[m\] (12 cm, Section IV.B). Robots are drawn no smaller
    /// than 3 px in radius, so they stay visible in a 15 m arena.
    pub robot_diameter: f64,
    /// Seconds each frame shows in an animation.
    pub frame_seconds: f64,
}

impl ArenaSnapshot {
    /// The ring radii inside out: nest, each cache ring, the wall.
    pub fn ring_radii(&self) -> Vec<f64> {
        let mut r = vec![self.nest_radius, self.cache_outer_radius];
        r.extend_from_slice(&self.relay_radii);
        r.push(self.harvest_outer_radius);
        r
    }

    /// The tasks shown, outer to inner: harvesting, relay_1, ..., storing.
    fn tasks(&self) -> Vec<RobotTask> {
        let relays = (1..=self.relay_radii.len()).map(|k| RobotTask::Relay(k as u8));
        std::iter::once(RobotTask::Harvesting).chain(relays).chain([RobotTask::Storing]).collect()
    }
}

impl Default for ArenaStyle {
    fn default() -> Self {
        ArenaStyle {
            size_px: 720,
            title: "Fig. 2 (forager): arena".into(),
            robot_diameter: 0.12,
            frame_seconds: 0.2,
        }
    }
}

const HEADER_PX: f64 = 64.0;
const LEGEND_PX: f64 = 64.0;
const MARGIN_PX: f64 = 16.0;

/// Pixel geometry shared by every frame.
struct Geometry {
    size: f64,
    scale: f64,
    cx: f64,
    cy: f64,
}

impl Geometry {
    fn new(s: &ArenaSnapshot, style: &ArenaStyle) -> Self {
        let size = style.size_px.max(200) as f64;
        let scale = (size - 2.0 * MARGIN_PX) / (2.0 * s.harvest_outer_radius);
        Geometry { size, scale, cx: size / 2.0, cy: HEADER_PX + size / 2.0 }
    }
    fn height(&self) -> f64 {
        HEADER_PX + self.size + LEGEND_PX
    }
    /// World (m, y up) to SVG pixels (y down).
    fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (self.cx + x * self.scale, self.cy - y * self.scale)
    }
}

fn validate(s: &ArenaSnapshot) -> Result<()> {
    let radii = s.ring_radii();
    if radii.iter().any(|r| !r.is_finite() || *r <= 0.0) || radii.windows(2).any(|w| w[0] >= w[1]) {
        let what = if s.relay_radii.is_empty() {
            format!(
                "arena radii must satisfy 0 < nest {} < cache {} < harvest {}",
                s.nest_radius, s.cache_outer_radius, s.harvest_outer_radius
            )
        } else {
            format!("arena ring radii {radii:?} must be > 0 and strictly increasing")
        };
        return Err(ReportError::Inconsistent { what });
    }
    let bad_robot = s.robots.iter().position(|r| !r.x.is_finite() || !r.y.is_finite());
    let bad_item = s.items.iter().position(|(x, y)| !x.is_finite() || !y.is_finite());
    if let Some(i) = bad_robot {
        return Err(ReportError::NonFinite {
            series: format!("step {}", s.step),
            what: "robot position",
            index: i,
            value: f64::NAN,
        });
    }
    if let Some(i) = bad_item {
        return Err(ReportError::NonFinite {
            series: format!("step {}", s.step),
            what: "item position",
            index: i,
            value: f64::NAN,
        });
    }
    Ok(())
}

fn open_svg(out: &mut String, g: &Geometry) {
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif">"#,
        w = g.size,
        h = g.height()
    );
    let _ =
        writeln!(out, r#"<rect x="0" y="0" width="{:.0}" height="{:.0}" fill="white"/>"#, g.size, g.height());
}

/// The ground: a disc per ring (the outer one is the wall), a 1 m scale bar
/// and the legend.
fn ground(out: &mut String, s: &ArenaSnapshot, g: &Geometry) {
    let disc = |out: &mut String, r: f64, fill: &str, stroke: &str| {
        let _ = writeln!(
            out,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/>"#,
            g.cx,
            g.cy,
            r * g.scale
        );
    };
    disc(out, s.harvest_outer_radius, HARVEST_FILL, "#444444");
    // The cache rings from the outside in; the innermost is CACHE_FILL.
    let caches: Vec<f64> = s.relay_radii.iter().rev().chain([&s.cache_outer_radius]).copied().collect();
    for (j, r) in caches.iter().enumerate() {
        let fill = if (caches.len() - 1 - j).is_multiple_of(2) { CACHE_FILL } else { CACHE_FILL_ALT };
        disc(out, *r, fill, "#5aa7c8");
    }
    disc(out, s.nest_radius, NEST_FILL, "#c9b226");
    // scale bar, bottom left of the square
    let (x0, y0) = (MARGIN_PX, HEADER_PX + g.size - 8.0);
    let _ = writeln!(
        out,
        r#"<line x1="{x0:.2}" y1="{y0:.2}" x2="{:.2}" y2="{y0:.2}" stroke="black" stroke-width="3"/><text x="{x0:.2}" y="{:.2}" font-size="13">1 m</text>"#,
        x0 + g.scale,
        y0 - 6.0
    );
    legend(out, s, g);
}

fn legend(out: &mut String, s: &ArenaSnapshot, g: &Geometry) {
    let y1 = HEADER_PX + g.size + 22.0;
    let y2 = y1 + 26.0;
    let mut x = 14.0;
    // The paper's two tasks unladen and laden; a chain's tasks unladen
    // only, and a note that filled means laden (they would not fit).
    let robots: Vec<(RobotTask, bool, String)> = if s.relay_radii.is_empty() {
        vec![
            (RobotTask::Harvesting, false, "harvesting".into()),
            (RobotTask::Harvesting, true, "harvesting, laden".into()),
            (RobotTask::Storing, false, "storing".into()),
            (RobotTask::Storing, true, "storing, laden".into()),
        ]
    } else {
        let mut v: Vec<(RobotTask, bool, String)> =
            s.tasks().into_iter().map(|t| (t, false, t.name())).collect();
        v.push((RobotTask::Storing, true, "filled: laden".into()));
        v
    };
    for (task, laden, text) in robots {
        robot_mark(out, x + 6.0, y1, 6.0, task, laden);
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="14">{}</text>"#,
            x + 16.0,
            y1 + 5.0,
            escape(&text)
        );
        x += 24.0 + 8.0 * text.len() as f64;
    }
    let cache_text =
        if s.relay_radii.is_empty() { "cache (transfer) area" } else { "cache (transfer) areas" };
    let mut x = 14.0;
    star(out, x + 6.0, y2, 7.0);
    let _ =
        writeln!(out, r#"<text x="{:.1}" y="{:.1}" font-size="14">food object</text>"#, x + 16.0, y2 + 5.0);
    x += 130.0;
    for (fill, text) in [(NEST_FILL, "nest"), (CACHE_FILL, cache_text), (HARVEST_FILL, "harvesting area")] {
        let _ = writeln!(
            out,
            r##"<rect x="{x:.1}" y="{:.1}" width="14" height="14" fill="{fill}" stroke="#444444"/><text x="{:.1}" y="{:.1}" font-size="14">{text}</text>"##,
            y2 - 7.0,
            x + 20.0,
            y2 + 5.0
        );
        x += 34.0 + 8.0 * text.len() as f64;
    }
}

fn robot_mark(out: &mut String, x: f64, y: f64, r: f64, task: RobotTask, laden: bool) {
    let c = task.colour();
    let fill = if laden { c } else { "none" };
    let _ = writeln!(
        out,
        r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="{fill}" stroke="{c}" stroke-width="1.6"/>"#
    );
}

/// A five-pointed star centred at (x, y) with outer radius `r`.
fn star(out: &mut String, x: f64, y: f64, r: f64) {
    let mut pts = String::new();
    for k in 0..10 {
        let rr = if k % 2 == 0 { r } else { 0.45 * r };
        let a = std::f64::consts::PI * (k as f64 / 5.0 - 0.5);
        let _ = write!(pts, "{:.2},{:.2} ", x + rr * a.cos(), y + rr * a.sin());
    }
    let _ = writeln!(out, r#"<polygon points="{}" fill="black"/>"#, pts.trim_end());
}

/// Robots, items and the step caption of one frame.
fn frame_body(out: &mut String, s: &ArenaSnapshot, g: &Geometry, style: &ArenaStyle) {
    let counts: Vec<String> = s
        .tasks()
        .into_iter()
        .map(|t| format!("{} {}", t.name(), s.robots.iter().filter(|r| r.task == t).count()))
        .collect();
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="26" font-size="20" text-anchor="middle">{} at step {}</text>"#,
        g.size / 2.0,
        escape(&style.title),
        s.step
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="50" font-size="14" text-anchor="middle">robots {}; food objects on the ground {}</text>"#,
        g.size / 2.0,
        counts.join(", "),
        s.items.len()
    );
    let star_r = (0.07 * g.scale).max(4.0);
    for &(x, y) in &s.items {
        let (px, py) = g.px(x, y);
        star(out, px, py, star_r);
    }
    let robot_r = (0.5 * style.robot_diameter * g.scale).max(3.0);
    for r in &s.robots {
        let (px, py) = g.px(r.x, r.y);
        robot_mark(out, px, py, robot_r, r.task, r.laden);
    }
}

/// The arena at one step as a standalone SVG.
pub fn snapshot_svg(s: &ArenaSnapshot, style: &ArenaStyle) -> Result<String> {
    validate(s)?;
    let g = Geometry::new(s, style);
    let mut out = String::new();
    open_svg(&mut out, &g);
    ground(&mut out, s, &g);
    frame_body(&mut out, s, &g, style);
    out.push_str("</svg>\n");
    Ok(out)
}

/// `(values, keyTimes)` of the discrete SMIL animation that shows frame
/// `k` of `n` during `[k/n, (k+1)/n)` of each cycle.
pub fn frame_key_times(k: usize, n: usize) -> (String, String) {
    let at = |i: usize| format!("{:.6}", i as f64 / n as f64);
    if n <= 1 {
        ("visible".into(), "0".into())
    } else if k == 0 {
        ("visible;hidden".into(), format!("0;{}", at(1)))
    } else if k + 1 == n {
        ("hidden;visible".into(), format!("0;{}", at(k)))
    } else {
        ("hidden;visible;hidden".into(), format!("0;{};{}", at(k), at(k + 1)))
    }
}

/// All `frames` as one animated SVG that loops forever, each frame shown
/// for `style.frame_seconds`. Each frame is a `<g class="frame">` whose
/// visibility a discrete SMIL `<animate>` switches; a viewer without SMIL
/// shows the first frame. All frames must share the arena radii.
pub fn animation_svg(frames: &[ArenaSnapshot], style: &ArenaStyle) -> Result<String> {
    let first = frames.first().ok_or_else(|| ReportError::Empty { what: "animation frames".into() })?;
    for f in frames {
        validate(f)?;
        if f.ring_radii() != first.ring_radii() {
            return Err(ReportError::Inconsistent {
                what: format!(
                    "frame at step {} has other arena radii than the frame at step {}",
                    f.step, first.step
                ),
            });
        }
    }
    if !(style.frame_seconds.is_finite() && style.frame_seconds > 0.0) {
        return Err(ReportError::Inconsistent {
            what: format!("frame_seconds = {} must be > 0", style.frame_seconds),
        });
    }
    let g = Geometry::new(first, style);
    let n = frames.len();
    let dur = style.frame_seconds * n as f64;
    let mut out = String::new();
    open_svg(&mut out, &g);
    ground(&mut out, first, &g);
    for (k, f) in frames.iter().enumerate() {
        let (values, key_times) = frame_key_times(k, n);
        let vis = if k == 0 { "visible" } else { "hidden" };
        let _ = writeln!(out, r#"<g class="frame" data-step="{}" visibility="{vis}">"#, f.step);
        if n > 1 {
            let _ = writeln!(
                out,
                r#"<animate attributeName="visibility" values="{values}" keyTimes="{key_times}" dur="{dur:.3}s" calcMode="discrete" repeatCount="indefinite"/>"#
            );
        }
        frame_body(&mut out, f, &g, style);
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    Ok(out)
}
