//! Writes every figure, the arena pictures, the claims table and the page
//! from synthetic data into a folder, to look at.
//!
//! `cargo run -p reports --example gallery -- /tmp/gallery`
use reports::arena::{animation_svg, snapshot_svg, ArenaStyle};
use reports::claims::{Claim, ClaimsTable, Test};
use reports::macro_figs::{lyapunov, micro_vs_macro, MicroMacro, TaskFraction, VTrace};
use reports::page::{Embed, PageFigure, ReportPage, ScenarioText};
use reports::paper_figs::*;
use reports::sweep::{rates_sweep, RateCurve, RateSweep};
use reports::synthetic::{arena, scenario};
use reports::trace::{AppendixARef, MeanSd};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "gallery".into()));
    std::fs::create_dir_all(&dir)?;
    let base = scenario("50 robots, 50 objects", 50.0, 18.75, 2000, 20, 1);
    let both = scenario("100 robots, 100 objects", 100.0, 37.5, 2000, 20, 2);
    let robots = scenario("100 robots, 50 objects", 100.0, 20.0, 2000, 20, 3);
    let no_thr = scenario("without threshold (Eq. 18)", 50.0, 15.0, 2000, 20, 4);
    let r15 = scenario("harvest radius 15 m", 50.0, 8.33, 2000, 20, 5);
    let half = scenario("storing speed x0.5", 50.0, 25.0, 2000, 20, 6);
    let x4 = scenario("storing speed x4", 50.0, 15.0, 2000, 20, 7);
    let delay = scenario("delay 50 steps", 50.0, 18.75, 2000, 20, 8);
    let mut kid = scenario("kidnapping at step 1000", 50.0, 18.75, 2000, 20, 9);
    kid.appendix_a[0].t_range = Some((0.0, 1000.0));
    kid.appendix_a.push(AppendixARef {
        n_storing: 11.7,
        robots: 31.25,
        cache_objects: None,
        t_range: Some((1000.0, 2000.0)),
    });

    let mut figures = Vec::new();
    let mut w = |name: &str, caption: &str, svg: String| -> Result<(), Box<dyn std::error::Error>> {
        reports::write_svg(&dir.join(name), &svg)?;
        figures.push(PageFigure {
            id: name.trim_end_matches(".svg").into(),
            caption: caption.into(),
            embed: Embed::File(name.into()),
            group: String::new(),
        });
        Ok(())
    };
    w("fig2.svg", "Fig. 2: arena", snapshot_svg(&arena(1500, 50, 50, 1), &ArenaStyle::default())?)?;
    let frames: Vec<_> = (0..40).map(|k| arena(k * 25, 50, 50, 1)).collect();
    w("fig2_animated.svg", "Fig. 2: animation", animation_svg(&frames, &ArenaStyle::default())?)?;
    w("fig3.svg", "Fig. 3", fig3(&base, &both, &robots)?)?;
    w("fig4.svg", "Fig. 4", fig4(&base, &both, &robots)?)?;
    w("fig5.svg", "Fig. 5", fig5(&base, &no_thr)?)?;
    w("fig6.svg", "Fig. 6", fig6(&base, Some(&no_thr))?)?;
    w("fig7.svg", "Fig. 7", fig7(&base, &r15)?)?;
    w("fig8.svg", "Fig. 8", fig8(&base, &half, &x4)?)?;
    w("fig9.svg", "Fig. 9", fig9(&base, &delay)?)?;
    w("fig10.svg", "Fig. 10", fig10(&kid, 1000.0)?)?;

    let macro_t: Vec<f64> = (0..=200).map(|i| i as f64 * 10.0).collect();
    let xs: Vec<f64> = macro_t.iter().map(|t| 0.375 * (1.0 - (-t / 90.0).exp())).collect();
    let mm = MicroMacro {
        scenario: "baseline".into(),
        t: base.t.clone(),
        macro_t: macro_t.clone(),
        tasks: vec![
            TaskFraction {
                name: "harvesting".into(),
                micro: base.fraction_harvesting.clone(),
                macro_x: xs.iter().map(|x| 1.0 - x).collect(),
                macro_measured: None,
                appendix_a: Some(0.625),
                fitted_equilibrium: Some(0.62),
            },
            TaskFraction {
                name: "storing".into(),
                micro: base.fraction_storing.clone(),
                macro_x: xs.clone(),
                macro_measured: None,
                appendix_a: Some(0.375),
                fitted_equilibrium: Some(0.38),
            },
        ],
    };
    w("micro_macro.svg", "micro vs macro", micro_vs_macro(&mm)?)?;
    let v = |x: &[f64], xbar: f64| -> Vec<f64> {
        x.iter()
            .map(|&s| {
                0.5 * xbar * (1.0 - s / xbar).powi(2)
                    + 0.5 * (1.0 - xbar) * (1.0 - (1.0 - s) / (1.0 - xbar)).powi(2)
            })
            .collect()
    };
    let v_micro = v(&base.fraction_storing.mean, 0.375);
    let v_sd: Vec<f64> = v_micro.iter().map(|x| 0.3 * x + 1e-4).collect();
    w(
        "lyapunov.svg",
        "V(t)",
        lyapunov(
            "baseline",
            &[
                VTrace {
                    label: "micro (mean +- sd)".into(),
                    t: base.t.clone(),
                    v: MeanSd { mean: v_micro, sd: Some(v_sd) },
                    colour: None,
                },
                VTrace {
                    label: "macro".into(),
                    t: macro_t.clone(),
                    v: MeanSd { mean: v(&xs, 0.375), sd: None },
                    colour: None,
                },
            ],
        )?,
    )?;
    let radius = vec![3.5, 5.0, 7.5, 10.0, 15.0];
    let speed = vec![0.5, 1.0, 2.0, 4.0];
    let curve = |label: &str, v: Vec<f64>| RateCurve {
        label: label.into(),
        ci95: Some((v.iter().map(|x| 0.8 * x).collect(), v.iter().map(|x| 1.2 * x).collect())),
        value: v,
        colour: None,
    };
    w(
        "rates_sweep.svg",
        "rates vs sweep",
        rates_sweep(&[
            RateSweep {
                parameter: "harvest radius r_h".into(),
                unit: "m".into(),
                x: radius.clone(),
                rates: vec![
                    curve("k_hs", radius.iter().map(|r| 0.01 * 5.0 / r).collect()),
                    curve("k_sh", radius.iter().map(|r| 0.015 * r / 5.0).collect()),
                ],
            },
            RateSweep {
                parameter: "storing speed factor".into(),
                unit: "x harvesting speed".into(),
                x: speed.clone(),
                rates: vec![
                    curve("k_hs", speed.iter().map(|s| 0.01 / s).collect()),
                    curve("k_sh", speed.iter().map(|s| 0.015 * s.sqrt()).collect()),
                ],
            },
        ])?,
    )?;
    let claims = ClaimsTable {
        claims: vec![
            Claim::judged(
                "C1",
                "About 20 robots store at steady state (50 robots, 50 objects)",
                "Fig. 3(a), Sec. V.A",
                "about 20",
                "robots, mean ± sd over repeats",
                Test::Relative { expected: 18.75, tol: 0.15 },
                Some(19.1),
                Some(1.4),
            ),
            Claim::judged(
                "C2",
                "Fewer task changes with threshold",
                "Fig. 5(c)",
                "fewer",
                "ratio",
                Test::AtMost { bound: 1.0 },
                None,
                None,
            )
            .note("no-threshold run missing"),
        ],
    };
    std::fs::write(dir.join("claims.md"), claims.to_markdown())?;
    std::fs::write(dir.join("claims.json"), claims.to_json()?)?;
    let page = ReportPage {
        title: "forager: Lee, Vaughan & Kim reproduced (synthetic data)".into(),
        intro: vec!["Synthetic data; shapes only.".into()],
        claims: Some(claims),
        figures,
        scenarios: vec![ScenarioText {
            name: "baseline".into(),
            text: "[swarm]\nrobots = 50\nobjects = 50\n".into(),
            note: None,
        }],
        warnings: vec![],
        readings: None,
    };
    std::fs::write(dir.join("index.html"), page.to_html()?)?;
    Ok(())
}
