//! The paper's figures (Fig. 2 to Fig. 10) from the runs at hand, by preset
//! name; a figure whose runs are missing is skipped and said so.
//!
//! Shared by `reproduce` (runs just simulated) and `report` (runs read from
//! folders): the same runs give the same bytes.

use crate::error::{failed, Context, Result};
use crate::frames::frames;
use crate::runs::{RunData, Runs};
use reports::arena::{snapshot_svg, ArenaStyle};
use reports::page::strip_prologue;
use reports::paper_figs;

/// A drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOut {
    /// Anchor id and file stem, e.g. "fig3".
    pub id: String,
    /// Caption on the page.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

impl FigureOut {
    /// File name beside the page.
    pub fn file(&self) -> String {
        format!("{}.svg", self.id)
    }
}

/// Figures drawn and figures skipped (with the reason).
#[derive(Debug, Default)]
pub struct Drawn {
    /// In page order.
    pub figures: Vec<FigureOut>,
    /// "fig5: needs runs no-threshold" and the like.
    pub skipped: Vec<String>,
}

/// forager's own figures beside the paper's (the macro part draws them).
pub const MACRO_FIGURES: [&str; 3] = ["micro-vs-macro", "lyapunov", "rates-sweep"];

/// What each paper figure needs: id, caption and the runs by name.
pub const PAPER_FIGURES: [(&str, &str, &[&str]); 9] = [
    (
        "fig2",
        "Fig. 2: the arena of the baseline run, repeat 0, (a) at the start and (b) at the last step \
         (harvesters red, storers blue, filled when laden; food objects black stars)",
        &["baseline"],
    ),
    (
        "fig3",
        "Fig. 3: n_s, cache objects and the fractions for 50/50 (black), 100/100 (red) and 100 robots / 50 objects (blue)",
        &["baseline", "double-both", "double-robots"],
    ),
    ("fig4", "Fig. 4: cumulative task changes and nest deliveries for the runs of Fig. 3", &["baseline", "double-both", "double-robots"]),
    ("fig5", "Fig. 5: with threshold (Eq. 4, 6; black) against without threshold (Eq. 18; red)", &["baseline", "no-threshold"]),
    ("fig6", "Fig. 6: known target (Eq. 19; black), with the threshold run (red) for comparison", &["known-target", "baseline"]),
    ("fig7", "Fig. 7: harvest radius 5 m (black) against 15 m (red)", &["baseline", "arena-15"]),
    ("fig8", "Fig. 8: storing speed x1 (black), x0.5 (blue), x4 (red)", &["baseline", "storing-slow", "storing-fast"]),
    ("fig9", "Fig. 9: no task-change delay (black) against a 50-step pause (red)", &["baseline", "delay-50"]),
    ("fig10", "Fig. 10: every storer kidnapped (dotted line: the event)", &["kidnap-1000"]),
];

/// Draws every paper figure whose runs are in `runs`.
pub fn paper_figures(runs: &Runs) -> Result<Drawn> {
    let mut drawn = Drawn::default();
    for (id, caption, needs) in PAPER_FIGURES {
        let missing: Vec<&str> = needs.iter().copied().filter(|n| !runs.contains_key(*n)).collect();
        if !missing.is_empty() {
            drawn.skipped.push(format!("{id}: needs runs {}", missing.join(", ")));
            continue;
        }
        let svg = draw(id, runs).with_context(|| format!("drawing {id}"))?;
        match svg {
            Some(svg) => drawn.figures.push(FigureOut { id: id.into(), caption: caption.into(), svg }),
            None => drawn.skipped.push(format!("{id}: the run has no kidnapping event")),
        }
    }
    Ok(drawn)
}

fn draw(id: &str, runs: &Runs) -> Result<Option<String>> {
    let tr = |name: &str, label: &str| runs[name].trace(label);
    Ok(Some(match id {
        "fig2" => fig2(&runs["baseline"])?,
        "fig3" | "fig4" => {
            let b = tr("baseline", "50 robots, 50 objects")?;
            let d = tr("double-both", "100 robots, 100 objects")?;
            let r = tr("double-robots", "100 robots, 50 objects")?;
            if id == "fig3" {
                paper_figs::fig3(&b, &d, &r)?
            } else {
                paper_figs::fig4(&b, &d, &r)?
            }
        }
        "fig5" => paper_figs::fig5(
            &tr("baseline", "with threshold (Eq. 4, 6)")?,
            &tr("no-threshold", "without threshold (Eq. 18)")?,
        )?,
        "fig6" => paper_figs::fig6(
            &tr("known-target", "known target (Eq. 19)")?,
            Some(&tr("baseline", "with threshold (Eq. 4, 6)")?),
        )?,
        "fig7" => {
            paper_figs::fig7(&tr("baseline", "harvest radius 5 m")?, &tr("arena-15", "harvest radius 15 m")?)?
        }
        "fig8" => paper_figs::fig8(
            &tr("baseline", "storing speed x1")?,
            &tr("storing-slow", "storing speed x0.5")?,
            &tr("storing-fast", "storing speed x4")?,
        )?,
        "fig9" => paper_figs::fig9(&tr("baseline", "no delay")?, &tr("delay-50", "50-step delay")?)?,
        "fig10" => {
            let run = &runs["kidnap-1000"];
            let Some(ev) = run.kidnap_step() else { return Ok(None) };
            paper_figs::fig10(&run.trace("storers kidnapped")?, ev as f64)?
        }
        other => return Err(failed(format!("unknown figure {other}"))),
    }))
}

/// Fig. 2: repeat 0 of `run` re-simulated from its scenario (a repeat's
/// stream depends on (seed, repeat) only), at step 0 and at the last step,
/// side by side.
pub fn fig2(run: &RunData) -> Result<String> {
    let params = run.scenario.clone().check()?;
    let last = run.steps();
    let fr = frames(&params, 0, vec![0, last]);
    let style = |title: String| ArenaStyle {
        title,
        robot_diameter: run.scenario.swarm.robot_diameter,
        ..ArenaStyle::default()
    };
    // With last = 0 the recorder keeps one frame for both steps.
    let (Some(start), Some(end)) = (fr.first(), fr.last().filter(|_| fr.len() == 2 || last == 0)) else {
        return Err(failed(format!(
            "re-simulating {} gave {} frames for steps 0 and {last}",
            run.name,
            fr.len()
        )));
    };
    let a = snapshot_svg(start, &style(format!("Fig. 2(a) (forager): {}, initial state", run.name)))?;
    let b = snapshot_svg(end, &style(format!("Fig. 2(b) (forager): {}, last step", run.name)))?;
    side_by_side(&[a, b])
}

/// Nests standalone SVG documents left to right in one SVG.
pub fn side_by_side(parts: &[String]) -> Result<String> {
    let mut x = 0.0;
    let mut height: f64 = 0.0;
    let mut body = String::new();
    for p in parts {
        let p = strip_prologue(p);
        let w = svg_attr(p, "width").context("nested SVG without a width")?;
        let h = svg_attr(p, "height").context("nested SVG without a height")?;
        body.push_str(&p.replacen("<svg ", &format!("<svg x=\"{x}\" y=\"0\" "), 1));
        x += w;
        height = height.max(h);
    }
    Ok(format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{x}\" height=\"{height}\" viewBox=\"0 0 {x} {height}\">\n{body}</svg>\n"
    ))
}

/// A numeric attribute of the root `<svg ...>` tag.
fn svg_attr(svg: &str, name: &str) -> Option<f64> {
    let open = &svg[..svg.find('>')?];
    let key = format!(" {name}=\"");
    let start = open.find(&key)? + key.len();
    let len = open[start..].find('"')?;
    open[start..start + len].trim_end_matches("px").parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_by_side_offsets_each_part_by_the_widths_before_it() {
        let a = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"50\"><rect/></svg>\n"
            .to_string();
        let b = "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"30\" height=\"80\"><circle/></svg>".to_string();
        let s = side_by_side(&[a, b]).unwrap();
        assert!(
            s.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"130\" height=\"80\""),
            "{s}"
        );
        assert!(s.contains("<svg x=\"0\" y=\"0\" xmlns"), "{s}");
        assert!(s.contains("<svg x=\"100\" y=\"0\" xmlns"), "{s}");
        assert!(!s.contains("<?xml"));
        assert!(side_by_side(&["<svg height=\"1\"></svg>".into()]).is_err());
    }

    #[test]
    fn missing_runs_are_skipped_with_their_names() {
        let drawn = paper_figures(&Runs::new()).unwrap();
        assert!(drawn.figures.is_empty());
        assert_eq!(drawn.skipped.len(), PAPER_FIGURES.len());
        assert!(drawn.skipped.contains(&"fig5: needs runs baseline, no-threshold".to_string()));
    }
}
