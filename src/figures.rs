//! The paper's figures (Fig. 2 to Fig. 10) from the runs at hand, by preset
//! name; a figure whose runs are missing is skipped and said so. And the
//! figures of any one run ([`run_counts`], [`run_arena`]), preset or not,
//! that `forager report` draws for every run folder.
//!
//! Shared by `reproduce` (runs just simulated) and `report` (runs read from
//! folders): the same runs give the same bytes.

use crate::error::{failed, Context, Result};
use crate::frames::frames;
use crate::runs::{RunData, Runs};
use agent_sim::EventAction;
use reports::arena::{snapshot_svg, ArenaStyle};
use reports::number::sig4;
use reports::page::strip_prologue;
use reports::{paper_figs, run_figs, VLine};
use std::collections::{BTreeMap, BTreeSet};

/// A drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOut {
    /// Anchor id and file stem, e.g. "fig3".
    pub id: String,
    /// Caption on the page.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
    /// The run a figure of one run is about (`None`: a figure of the paper
    /// or of the macro part).
    pub run: Option<String>,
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
            Some(svg) => {
                drawn.figures.push(FigureOut { id: id.into(), caption: caption.into(), svg, run: None })
            }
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

/// The runs whose thresholds are drawn (issue 16), in page order.
pub const THRESHOLD_RUNS: [&str; 1] = ["baseline"];

/// `thresholds-<run>` (theta over time) and `specialisation-<run>` (task
/// changes against the final theta) of each run of [`THRESHOLD_RUNS`] that
/// recorded its thresholds.
pub fn threshold_figures(runs: &Runs) -> Result<Drawn> {
    use crate::specialisation::{robot_points, theta_bands};
    use reports::threshold_figs;
    let mut drawn = Drawn::default();
    for name in THRESHOLD_RUNS {
        let Some(run) = runs.get(name) else {
            drawn.skipped.push(format!("thresholds-{name}: needs runs {name}"));
            continue;
        };
        let (Some(bands), Some(points)) = (theta_bands(run), robot_points(run, 10)) else {
            drawn.skipped.push(format!("thresholds-{name}: the run has no thresholds.csv"));
            continue;
        };
        let every = bands.t.get(1).copied().unwrap_or(0.0);
        drawn.figures.push(FigureOut {
            id: format!("thresholds-{name}"),
            caption: format!(
                "{name}: the robots' thresholds (Eq. 6) over time, recorded every {every} steps: (a) median \
                 and 10-90 % band across the robots of {}, quartiles dotted, theta_min and theta_max dashed; \
                 (b) the sd across a repeat's robots, mean over repeats (\"each robot thus has a different threshold\")",
                repeats_text(run)
            ),
            svg: threshold_figs::theta_over_time(&bands).with_context(|| format!("drawing the thresholds of {name}"))?,
            run: None,
        });
        drawn.figures.push(FigureOut {
            id: format!("specialisation-{name}"),
            caption: format!(
                "{name}: each robot's task changes over the run against its threshold at the last step, one \
                 point per robot and repeat ({}); black: the mean of the robots in each tenth of \
                 [theta_min, theta_max] (\"a robot with lower thresholds ... specializes at one task\")",
                repeats_text(run)
            ),
            svg: threshold_figs::specialisation(&points)
                .with_context(|| format!("drawing the specialisation of {name}"))?,
            run: None,
        });
    }
    Ok(drawn)
}

/// Fig. 2: repeat 0 of `run` re-simulated from its scenario (a repeat's
/// stream depends on (seed, repeat) only), at step 0 and at the last step,
/// side by side.
pub fn fig2(run: &RunData) -> Result<String> {
    start_and_end(
        run,
        format!("Fig. 2(a) (forager): {}, initial state", run.name),
        format!("Fig. 2(b) (forager): {}, last step", run.name),
    )
}

/// Repeat 0 of `run` at step 0 and at its last step, side by side, titled
/// `start` and `end`.
fn start_and_end(run: &RunData, start: String, end: String) -> Result<String> {
    arena_start_and_end(&run.name, &run.scenario, run.steps(), start, end)
}

/// Repeat 0 of `scenario` (the run `name` of `last` steps) re-simulated and
/// drawn at step 0 and step `last`, side by side; titles `start`, `end`.
fn arena_start_and_end(
    name: &str,
    scenario: &agent_sim::Scenario,
    last: u64,
    start: String,
    end: String,
) -> Result<String> {
    let params = scenario.clone().check()?;
    let fr = frames(&params, 0, vec![0, last]);
    let style = |title: String| ArenaStyle {
        title,
        robot_diameter: scenario.swarm.robot_diameter,
        ..ArenaStyle::default()
    };
    // With last = 0 the recorder keeps one frame for both steps.
    let (Some(first), Some(final_frame)) = (fr.first(), fr.last().filter(|_| fr.len() == 2 || last == 0))
    else {
        return Err(failed(format!("re-simulating {name} gave {} frames for steps 0 and {last}", fr.len())));
    };
    let a = snapshot_svg(first, &style(start))?;
    let b = snapshot_svg(final_frame, &style(end))?;
    side_by_side(&[a, b])
}

/// `name` with every character but ASCII letters, digits, `-` and `_`
/// turned into `-`.
pub fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '-' }).collect()
}

/// The file-name stem of each run's own figures, by run name: `run-` and
/// the name with every character but ASCII letters, digits, `-` and `_`
/// turned into `-` (`my run` gives `run-my-run`); a name whose stem another
/// name already has gets `-2`, `-3`, ... in name order.
pub fn run_stems(runs: &Runs) -> BTreeMap<String, String> {
    let mut taken = BTreeSet::new();
    let mut out = BTreeMap::new();
    for name in runs.keys() {
        let base = format!("run-{}", file_stem(name));
        let mut stem = base.clone();
        let mut k = 2;
        while !taken.insert(stem.clone()) {
            stem = format!("{base}-{k}");
            k += 1;
        }
        out.insert(name.clone(), stem);
    }
    out
}

/// The events of `run` as dotted lines of its figures.
fn event_lines(run: &RunData) -> Vec<VLine> {
    let lines = run.scenario.events.iter().map(|e| match e.action {
        EventAction::Kidnap => {
            VLine { label: format!("{} robots removed (step {})", e.task, e.step), t: e.step as f64 }
        }
    });
    lines.collect()
}

/// "over R repeats of S steps".
fn repeats_text(run: &RunData) -> String {
    format!("{} repeats of {} steps", run.repeats().len(), run.steps())
}

/// The counts of one run, whatever its scenario: `<stem>-tasks` (n_h,
/// n_s, x_h, x_s with Appendix A dashed) and `<stem>-activity` (cache
/// objects, cumulative task changes and deliveries).
pub fn run_counts(run: &RunData, stem: &str) -> Result<Vec<FigureOut>> {
    let tr = run.trace(&run.name)?;
    let events = event_lines(run);
    let n_s = tr.appendix_a.first().map(|a| sig4(a.n_storing)).unwrap_or_else(|| "-".into());
    let tasks = FigureOut {
        id: format!("{stem}-tasks"),
        caption: format!(
            "{}: robots on each task (n_h, n_s) and the fractions x_h, x_s, mean ± sd over {}; dashed: \
             Appendix A, Eq. (24), n_s = r_s / (r_s + r_h) N = {n_s} robots",
            run.name,
            repeats_text(run)
        ),
        svg: run_figs::tasks(&tr, &events).with_context(|| format!("drawing the tasks of {}", run.name))?,
        run: Some(run.name.clone()),
    };
    let activity = FigureOut {
        id: format!("{stem}-activity"),
        caption: format!(
            "{}: objects in the cache (transfer) area, cumulative task changes and objects stored in the \
             nest, mean ± sd over {}",
            run.name,
            repeats_text(run)
        ),
        svg: run_figs::activity(&tr, &events)
            .with_context(|| format!("drawing the activity of {}", run.name))?,
        run: Some(run.name.clone()),
    };
    Ok(vec![tasks, activity])
}

/// `<stem>-arena`: repeat 0 of `run` at the start and at the last step
/// (re-simulated, as Fig. 2).
pub fn run_arena(run: &RunData, stem: &str) -> Result<FigureOut> {
    let caption = format!(
        "{}: the arena of repeat 0 at the start and at its last step, step {} (harvesters red, storers \
         blue, filled when laden; food objects black stars)",
        run.name,
        run.steps()
    );
    arena_figure(&run.name, &run.scenario, run.steps(), stem, caption)
}

/// `<stem>-arena` of the run `name` of `scenario` over `last` steps, with
/// `caption`: repeat 0 at the start and at the last step.
pub(crate) fn arena_figure(
    name: &str,
    scenario: &agent_sim::Scenario,
    last: u64,
    stem: &str,
    caption: String,
) -> Result<FigureOut> {
    let svg = arena_start_and_end(
        name,
        scenario,
        last,
        format!("forager: {name}, repeat 0, start"),
        format!("forager: {name}, repeat 0, last step"),
    )
    .with_context(|| format!("drawing the arena of {name}"))?;
    Ok(FigureOut { id: format!("{stem}-arena"), caption, svg, run: Some(name.to_string()) })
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
    fn run_stems_are_file_names_and_unique() {
        let run = |name: &str| {
            let s = agent_sim::Scenario { name: name.into(), ..agent_sim::Scenario::default() };
            (name.to_string(), RunData::from_traces(name, s, vec![]))
        };
        let runs: Runs = ["baseline", "my run", "my/run", "é"].into_iter().map(run).collect();
        let stems = run_stems(&runs);
        assert_eq!(stems["baseline"], "run-baseline");
        assert_eq!(stems["my run"], "run-my-run");
        assert_eq!(stems["my/run"], "run-my-run-2");
        assert_eq!(stems["é"], "run--");
    }

    #[test]
    fn missing_runs_are_skipped_with_their_names() {
        let drawn = paper_figures(&Runs::new()).unwrap();
        assert!(drawn.figures.is_empty());
        assert_eq!(drawn.skipped.len(), PAPER_FIGURES.len());
        assert!(drawn.skipped.contains(&"fig5: needs runs baseline, no-threshold".to_string()));
    }
}
