//! The figures of `forager reproduce --readings` (issue 13): Fig. 3(a)
//! (the baseline's storers n_s over time) and the storing fraction of
//! Fig. 8 (x_s of the three storing-speed presets, as Fig. 8(d) draws it)
//! with one mean line per reading of an option of [`DRAWN_OPTIONS`], the
//! paper's stated value dotted and Appendix A's Eq. (24) dashed, so a
//! reader sees how far the reading moves the result against the paper.
//!
//! Of each reading's runs only the mean curves these figures draw are kept
//! ([`Curves`]); the runs themselves are dropped once the claims are judged.

use super::{Reading, REGISTRY};
use crate::error::{Context, Result};
use crate::figures::FigureOut;
use crate::runs::{RunData, Runs};
use reports::number::sig4;
use reports::paper_figs::Quantity;
use reports::reading_figs::{reading_panel, readings_figure, ReadingCurve, Reference};
use std::fmt::Write as _;
use std::path::Path;

/// The options whose readings are drawn: where a harvester drops, the
/// reading that moves the baseline most (MODEL.md "Where a harvester drops").
pub const DRAWN_OPTIONS: &[&str] = &["swarm.drop_rule"];

/// One panel: a quantity of one preset, and the claim whose test holds the
/// value the paper states for it (none: the paper gives no number).
struct PanelSpec {
    preset: &'static str,
    what: &'static str,
    quantity: Quantity,
    paper_claim: Option<&'static str>,
}

/// One figure: its id (`readings-<id>-<key>.svg`), title and panels.
struct FigureSpec {
    id: &'static str,
    title: &'static str,
    panels: &'static [PanelSpec],
}

const FIGURES: [FigureSpec; 2] = [
    FigureSpec {
        id: "fig3a",
        title: "Fig. 3(a) (forager): n_s by reading of",
        panels: &[PanelSpec {
            preset: "baseline",
            what: "baseline, 50 robots, 50 objects",
            quantity: Quantity::NStoring,
            paper_claim: Some("fig3a-storing-about-20"),
        }],
    },
    FigureSpec {
        id: "fig8",
        title:
            "Fig. 8(d) (forager): storing fraction x_s for storing speed x1, x0.5, x4 under each reading of",
        panels: &[
            PanelSpec {
                preset: "baseline",
                what: "storing speed x1",
                quantity: Quantity::FractionStoring,
                paper_claim: Some("fig8d-baseline-40-percent"),
            },
            PanelSpec {
                preset: "storing-slow",
                what: "storing speed x0.5",
                quantity: Quantity::FractionStoring,
                paper_claim: None,
            },
            PanelSpec {
                preset: "storing-fast",
                what: "storing speed x4",
                quantity: Quantity::FractionStoring,
                paper_claim: Some("fig8d-storing-fast-30-percent"),
            },
        ],
    },
];

/// One mean curve of one preset.
#[derive(Debug, Clone, PartialEq)]
struct Curve {
    preset: &'static str,
    quantity: Quantity,
    t: Vec<f64>,
    mean: Vec<f64>,
    appendix_a: Option<f64>,
}

/// The mean curves of one reading's runs that the figures draw: all that
/// is kept of its runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Curves(Vec<Curve>);

/// The presets the figures draw, each once.
fn drawn_presets() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for p in FIGURES.iter().flat_map(|f| f.panels) {
        if !out.contains(&p.preset) {
            out.push(p.preset);
        }
    }
    out
}

impl Curves {
    /// The curves of the runs at hand (a preset not among them is left out,
    /// and so are the figures that need it).
    pub fn of(runs: &Runs) -> Result<Curves> {
        let mut out = Vec::new();
        for p in FIGURES.iter().flat_map(|f| f.panels) {
            let Some(run) = runs.get(p.preset) else { continue };
            if out.iter().any(|c: &Curve| c.preset == p.preset && c.quantity == p.quantity) {
                continue;
            }
            let tr = run.trace(p.preset)?;
            out.push(Curve {
                preset: p.preset,
                quantity: p.quantity,
                mean: p.quantity.of(&tr).mean.clone(),
                appendix_a: tr.appendix_a.first().and_then(|a| p.quantity.appendix_a(a)),
                t: tr.t,
            });
        }
        Ok(Curves(out))
    }

    /// The curves of the run folders `runs_dir/<preset>/` (a reproduce's
    /// `runs/`), read through [`RunData::read`]; a preset without a folder
    /// is left out.
    pub fn read(runs_dir: &Path) -> Result<Curves> {
        let mut runs = Runs::new();
        for preset in drawn_presets() {
            let dir = runs_dir.join(preset);
            if dir.is_dir() {
                runs.insert(preset.to_string(), RunData::read(&dir)?);
            }
        }
        Curves::of(&runs)
    }

    fn get(&self, preset: &str, quantity: Quantity) -> Option<&Curve> {
        self.0.iter().find(|c| c.preset == preset && c.quantity == quantity)
    }
}

/// Whether `reading`'s curves are drawn when `readings` run: it is the
/// default and an option of [`DRAWN_OPTIONS`] is among them, or it sets one.
pub fn is_drawn(reading: &Reading, readings: &[Reading]) -> bool {
    let drawn = |r: &Reading| DRAWN_OPTIONS.contains(&r.option.as_str());
    drawn(reading) || (reading.option.is_empty() && readings.iter().any(drawn))
}

/// The value one reading's line ends on.
#[derive(Debug, Clone, PartialEq)]
pub struct End {
    /// The panel's run, e.g. "storing speed x4".
    pub panel: String,
    /// The option's value under the reading, e.g. `uniform-path` or
    /// `on-entry (default)`.
    pub reading: String,
    /// The last step.
    pub step: f64,
    /// The mean there.
    pub value: f64,
}

/// A figure of the readings.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingFigure {
    /// The figure: id and file stem (e.g. `readings-fig3a-drop_rule`),
    /// caption (on the page and in readings.md) and SVG.
    pub figure: FigureOut,
    /// Where each line ends, panel by panel, in reading order.
    pub ends: Vec<End>,
}

/// The value of `option` under `reading`, e.g. `uniform-path`, or
/// `on-entry (default)` for the default reading.
fn value_name(reading: &Reading, option: &str) -> String {
    if reading.option.is_empty() {
        let default = REGISTRY.iter().find(|a| a.option == option).map_or("", |a| a.default);
        format!("{default} (default)")
    } else {
        reading.value.clone()
    }
}

/// The paper's stated value of a panel, from its claim's test.
fn paper_reference(claim: &str) -> Option<Reference> {
    let spec = crate::claims::specs().into_iter().find(|s| s.id == claim)?;
    Some(Reference::paper(spec.test.expected()?, spec.paper, spec.source))
}

/// The figures of every option of [`DRAWN_OPTIONS`] among `readings`, from
/// `curves` (one per reading, in reading order; `None`: not kept). A figure
/// whose presets some reading lacks is not drawn.
pub fn draw(readings: &[Reading], curves: &[Option<Curves>]) -> Result<Vec<ReadingFigure>> {
    let mut out = Vec::new();
    for option in DRAWN_OPTIONS {
        let group: Vec<(&Reading, &Curves)> = readings
            .iter()
            .zip(curves)
            .filter(|(r, _)| r.option.is_empty() || r.option == *option)
            .filter_map(|(r, c)| c.as_ref().map(|c| (r, c)))
            .collect();
        if group.len() < 2 || !group[0].0.option.is_empty() {
            continue;
        }
        let key = option.split_once('.').map_or(*option, |(_, k)| k);
        for spec in &FIGURES {
            if let Some(fig) = draw_one(spec, option, key, &group)? {
                out.push(fig);
            }
        }
    }
    Ok(out)
}

fn draw_one(
    spec: &FigureSpec,
    option: &str,
    key: &str,
    group: &[(&Reading, &Curves)],
) -> Result<Option<ReadingFigure>> {
    let mut panels = Vec::new();
    let mut ends = Vec::new();
    let mut refs_text = Vec::new();
    for (p, letter) in spec.panels.iter().zip('a'..) {
        let mut lines = Vec::new();
        for (r, c) in group {
            let Some(curve) = c.get(p.preset, p.quantity) else { return Ok(None) };
            let reading = value_name(r, option);
            let label = format!("{option} = {reading}");
            if let (Some(&step), Some(&value)) = (curve.t.last(), curve.mean.last()) {
                ends.push(End { panel: p.what.into(), reading, step, value });
            }
            lines.push(ReadingCurve { label, t: curve.t.clone(), mean: curve.mean.clone() });
        }
        let mut refs: Vec<Reference> = p.paper_claim.and_then(paper_reference).into_iter().collect();
        refs_text.extend(refs.iter().map(|r| format!("{}: {}", p.what, sig4(r.y))));
        let appendix_a = group[0].1.get(p.preset, p.quantity).and_then(|c| c.appendix_a);
        refs.extend(appendix_a.filter(|y| y.is_finite()).map(Reference::appendix_a));
        panels.push(reading_panel(letter, p.quantity, p.what, &lines, &refs));
    }
    let id = format!("readings-{}-{key}", spec.id);
    let svg = readings_figure(format!("{} {option}", spec.title), panels)
        .with_context(|| format!("drawing {id}"))?;
    let last = ends.first().map_or(0.0, |e| e.step);
    let mut caption = format!(
        "{} {option}: mean over the repeats, one line per reading (black: the default, then red, blue); \
         grey dotted: the paper's value ({}); grey dashed: Appendix A, Eq. (24). At the last step ({last}):",
        spec.title,
        refs_text.join("; ")
    );
    for p in spec.panels {
        let at: Vec<String> = ends
            .iter()
            .filter(|e| e.panel == p.what)
            .map(|e| format!("{} {}", e.reading, sig4(e.value)))
            .collect();
        let _ = write!(caption, " {}: {};", p.what, at.join(", "));
    }
    caption.pop();
    caption.push('.');
    Ok(Some(ReadingFigure { figure: FigureOut { id, caption, svg, run: None }, ends }))
}

/// readings.md's list of the figures: a link and caption each, then the
/// value every line ends on.
pub fn markdown(figures: &[ReadingFigure]) -> String {
    if figures.is_empty() {
        return String::new();
    }
    let mut out = String::from("\n## Figures\n\n");
    for f in figures {
        let _ = writeln!(out, "- [{0}]({0}): {1}", f.figure.file(), f.figure.caption);
    }
    out.push_str("\n| figure | run | reading | step | mean at the last step |\n|---|---|---|---|---|\n");
    for f in figures {
        for e in &f.ends {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {:.4} |",
                f.figure.file(),
                e.panel,
                e.reading,
                e.step,
                e.value
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::run::{write_folder, RunTables};

    fn reading(option: &str, value: &str) -> Reading {
        if option.is_empty() {
            return Reading::default_reading();
        }
        Reading::alternative(option, value)
    }

    /// Every curve the figures draw, flat at `level` over 11 steps, ending
    /// on `level + 1`.
    fn flat(level: f64) -> Curves {
        let mut out = Vec::new();
        for p in FIGURES.iter().flat_map(|f| f.panels) {
            let mut mean = vec![level; 11];
            mean[10] = level + 1.0;
            let t = (0..11).map(f64::from).collect();
            out.push(Curve { preset: p.preset, quantity: p.quantity, t, mean, appendix_a: Some(0.375) });
        }
        Curves(out)
    }

    #[test]
    fn the_default_and_drop_rule_readings_are_drawn_and_no_other() {
        let drop = reading("swarm.drop_rule", "uniform-path");
        let decision = reading("policy.decision", "argmax");
        let base = reading("", "");
        assert!(is_drawn(&base, &[base.clone(), drop.clone()]));
        assert!(is_drawn(&drop, &[base.clone(), drop.clone()]));
        assert!(!is_drawn(&base, &[base.clone(), decision.clone()]));
        assert!(!is_drawn(&decision, &[base.clone(), decision.clone(), drop.clone()]));
    }

    #[test]
    fn each_figure_has_a_line_per_reading_ending_on_its_last_value() {
        let readings = [
            reading("", ""),
            reading("policy.decision", "argmax"),
            reading("swarm.drop_rule", "uniform-path"),
        ];
        let figs = draw(&readings, &[Some(flat(18.0)), None, Some(flat(14.0))]).unwrap();
        let ids: Vec<&str> = figs.iter().map(|f| f.figure.id.as_str()).collect();
        assert_eq!(ids, ["readings-fig3a-drop_rule", "readings-fig8-drop_rule"]);
        let ends: Vec<(&str, &str, f64)> =
            figs[0].ends.iter().map(|e| (e.panel.as_str(), e.reading.as_str(), e.value)).collect();
        assert_eq!(
            ends,
            [
                ("baseline, 50 robots, 50 objects", "on-entry (default)", 19.0),
                ("baseline, 50 robots, 50 objects", "uniform-path", 15.0)
            ]
        );
        assert_eq!(figs[1].ends.len(), 2 * 3);
        assert!(figs[1].ends.iter().all(|e| e.step == 10.0));
        // The paper's values come from the claims' tests: 20 storers, 40 % and 30 %.
        assert!(
            figs[0].figure.caption.contains("(baseline, 50 robots, 50 objects: 20)"),
            "{}",
            figs[0].figure.caption
        );
        assert!(
            figs[1].figure.caption.contains("storing speed x1: 0.4; storing speed x4: 0.3"),
            "{}",
            figs[1].figure.caption
        );
        assert!(figs[0].figure.svg.contains("paper: about 20 (Fig. 3(a), Sec. V.A) (dotted)"));
        let md = markdown(&figs);
        assert!(md.contains("| readings-fig3a-drop_rule.svg | baseline, 50 robots, 50 objects | uniform-path | 10 | 15.0000 |"));
        // Without a drop-rule reading, or without the default's curves, nothing is drawn.
        assert!(draw(&readings[..2], &[Some(flat(18.0)), None]).unwrap().is_empty());
        assert!(draw(&readings, &[None, None, Some(flat(14.0))]).unwrap().is_empty());
        // A figure whose preset a reading lacks is not drawn.
        let mut partial = flat(14.0);
        partial.0.retain(|c| c.preset == "baseline");
        let figs = draw(&readings, &[Some(flat(18.0)), None, Some(partial)]).unwrap();
        assert_eq!(
            figs.iter().map(|f| f.figure.id.as_str()).collect::<Vec<_>>(),
            ["readings-fig3a-drop_rule"]
        );
        assert!(markdown(&[]).is_empty());
    }

    #[test]
    fn curves_read_back_from_a_run_folder_are_the_curves_in_memory() {
        // The default reading's curves come from the reproduce's runs/ folder.
        let plan = crate::reproduce::plan(Some(2), true).unwrap();
        let params = plan.into_iter().find(|p| p.scenario().name == "baseline").unwrap();
        let tables = RunTables::from_records(&agent_sim::run_all(&params, false).unwrap());
        let root = std::env::temp_dir().join(format!("forager-reading-curves-{}", std::process::id()));
        std::fs::create_dir_all(root.join("baseline")).unwrap();
        write_folder(&root.join("baseline"), &params, &tables, 0.0).unwrap();
        let s = params.scenario();
        let run = RunData::new(s.name.clone(), s.clone(), s.to_toml_string(), tables).unwrap();
        let n_s_last: f64 = run.repeats().iter().map(|r| *r.n_storing.last().unwrap()).sum::<f64>() / 2.0;
        let runs: Runs = [("baseline".to_string(), run)].into_iter().collect();
        let mem = Curves::of(&runs).unwrap();
        let disk = Curves::read(&root);
        std::fs::remove_dir_all(&root).ok();
        assert_eq!(disk.unwrap(), mem);
        // Only the baseline's two curves (n_s, x_s); the other presets are absent.
        assert_eq!(mem.0.len(), 2);
        let n_s = mem.get("baseline", Quantity::NStoring).unwrap();
        assert_eq!(*n_s.mean.last().unwrap(), n_s_last);
        assert_eq!(n_s.t.len(), crate::reproduce::QUICK_STEPS as usize + 1);
        assert_eq!(n_s.appendix_a, Some(18.75));
    }
}
