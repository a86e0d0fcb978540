//! Every figure function: valid XML, its text as text, the right series.

mod common;
use common::*;

use reports::macro_figs::{lyapunov, micro_vs_macro, MicroMacro, TaskFraction, VTrace};
use reports::paper_figs::*;
use reports::sweep::{rates_sweep, RateCurve, RateSweep};
use reports::synthetic::scenario;
use reports::trace::{MeanSd, ScenarioTrace};
use reports::{render, Figure, LineKind, Panel, RefLine, ReportError, Rgb, Series, YAxis};

const STEPS: usize = 300;

fn sc(label: &str, robots: f64, eq: f64, seed: u64) -> ScenarioTrace {
    scenario(label, robots, eq, STEPS, 4, seed)
}

/// Checks what every time-series figure must have: XML, the title, each
/// panel title, the axis labels with units, the legend labels, one mean
/// line and one band per (panel, scenario).
fn check_figure(svg: &str, spec: &Figure) {
    let doc = parse(svg);
    has_text(&doc, &spec.title);
    for p in &spec.panels {
        has_text(&doc, &p.title);
        has_text(&doc, &p.x_label);
        has_text(&doc, &p.y_label);
        for s in &p.series {
            has_text(&doc, &s.label);
        }
        for r in &p.refs {
            has_text(&doc, &r.label);
        }
    }
    let lines = long_polylines(&doc, 3);
    assert_eq!(lines.len(), spec.series_count(), "mean lines: {lines:?}");
    let with_band = spec.panels.iter().flat_map(|p| &p.series).filter(|s| s.band.is_some()).count();
    assert_eq!(bands(&doc).len(), with_band);
    assert!(!svg.contains("NaN"), "NaN coordinate in SVG");
}

#[test]
fn fig3_has_three_scenarios_in_paper_colours_and_appendix_a() {
    let (a, b, c) = (
        sc("baseline", 50.0, 18.75, 1),
        sc("double both", 100.0, 37.5, 2),
        sc("double robots", 100.0, 20.0, 3),
    );
    let spec = fig3_spec(&a, &b, &c);
    check_figure(&fig3(&a, &b, &c).unwrap(), &spec);
    assert_eq!(spec.panels.len(), 4);
    assert_eq!(spec.series_count(), 12);
    let colours: Vec<Rgb> = spec.panels[0].series.iter().map(|s| s.colour.unwrap()).collect();
    assert_eq!(colours, vec![Rgb::BLACK, Rgb::RED, Rgb::BLUE]);
    // (a) n_s: Appendix A dashed at n_s for each scenario, in its colour.
    let refs = &spec.panels[0].refs;
    assert_eq!(refs.len(), 3);
    assert!(refs.iter().all(|r| r.line == LineKind::Dashed && r.label == APPENDIX_A_LABEL));
    assert_eq!((refs[0].y, refs[0].colour), (18.75, Rgb::BLACK));
    // (d) x_s: n_s / N = 18.75 / 50
    assert!((spec.panels[3].refs[0].y - 0.375).abs() < 1e-12);
    assert!((spec.panels[2].refs[0].y - 0.625).abs() < 1e-12);
    assert_eq!(spec.panels[3].y_axis, YAxis::Fixed { min: 0.0, max: 1.0 });
    // dashed lines are drawn: many two-point polylines in the reference colours
    let svg = fig3(&a, &b, &c).unwrap();
    let doc = parse(&svg);
    assert!(long_polylines(&doc, 2).len() > long_polylines(&doc, 3).len() + 12);
}

#[test]
fn fig4_counts_have_no_appendix_a_line() {
    let (a, b, c) = (
        sc("baseline", 50.0, 18.75, 1),
        sc("double both", 100.0, 37.5, 2),
        sc("double robots", 100.0, 20.0, 3),
    );
    let spec = fig4_spec(&a, &b, &c);
    check_figure(&fig4(&a, &b, &c).unwrap(), &spec);
    assert_eq!(spec.panels.len(), 2);
    assert!(spec.panels.iter().all(|p| p.refs.is_empty()));
    assert_eq!(spec.panels[0].y_label, "task changes [count, cumulative]");
}

#[test]
fn fig5_to_fig9_have_the_papers_panels() {
    let base = sc("threshold", 50.0, 18.75, 1);
    let other = sc("other", 50.0, 12.0, 2);
    let third = sc("third", 50.0, 25.0, 3);
    let cases: Vec<(Figure, String)> = vec![
        (fig5_spec(&base, &other), fig5(&base, &other).unwrap()),
        (fig6_spec(&base, None), fig6(&base, None).unwrap()),
        (fig6_spec(&base, Some(&other)), fig6(&base, Some(&other)).unwrap()),
        (fig7_spec(&base, &other), fig7(&base, &other).unwrap()),
        (fig8_spec(&base, &other, &third), fig8(&base, &other, &third).unwrap()),
        (fig9_spec(&base, &other), fig9(&base, &other).unwrap()),
    ];
    for (spec, svg) in &cases {
        check_figure(svg, spec);
    }
    let titles = |f: &Figure| f.panels.iter().map(|p| p.title.clone()).collect::<Vec<_>>();
    assert_eq!(
        titles(&cases[0].0),
        vec![
            "(a) objects remaining in the transfer area",
            "(b) robots assigned to the storing task",
            "(c) total number of task changes",
            "(d) objects stored in the nest"
        ]
    );
    assert_eq!(cases[1].0.series_count(), 2);
    assert_eq!(cases[2].0.series_count(), 4);
    // Fig. 8: x1 black, x0.5 blue, x4 red as in Section V.C
    let c8: Vec<Rgb> = cases[4].0.panels[1].series.iter().map(|s| s.colour.unwrap()).collect();
    assert_eq!(c8, vec![Rgb::BLACK, Rgb::BLUE, Rgb::RED]);
}

#[test]
fn fig10_marks_the_kidnapping() {
    let k = sc("kidnap", 50.0, 18.75, 1);
    let spec = fig10_spec(&k, 150.0);
    let svg = fig10(&k, 150.0).unwrap();
    check_figure(&svg, &spec);
    let doc = parse(&svg);
    has_text(&doc, "storing robots removed (step 150)");
    assert!(spec.panels.iter().all(|p| p.events.len() == 1 && p.events[0].t == 150.0));
}

#[test]
fn micro_vs_macro_draws_micro_macro_and_both_references() {
    let base = sc("baseline", 50.0, 18.75, 1);
    let macro_t: Vec<f64> = (0..=30).map(|i| 10.0 * i as f64).collect();
    let xs: Vec<f64> = macro_t.iter().map(|t| 0.375 * (1.0 - (-t / 90.0f64).exp())).collect();
    let data = MicroMacro {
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
                fitted_equilibrium: Some(0.63),
            },
            TaskFraction {
                name: "storing".into(),
                micro: base.fraction_storing.clone(),
                macro_x: xs,
                macro_measured: None,
                appendix_a: Some(0.375),
                fitted_equilibrium: None,
            },
        ],
    };
    let spec = reports::macro_figs::micro_vs_macro_spec(&data).unwrap();
    let svg = micro_vs_macro(&data).unwrap();
    check_figure(&svg, &spec);
    assert_eq!(spec.panels[0].series[0].colour, Some(Rgb::HARVESTING));
    assert_eq!(spec.panels[1].series[0].colour, Some(Rgb::STORING));
    assert_eq!(spec.panels[0].refs.len(), 2);
    assert_eq!(spec.panels[1].refs.len(), 1);
    assert_eq!(spec.panels[0].series.len(), 2, "no measured K(t) line unless given");
    // With the measured K(t) trajectory: a grey line on the micro time axis.
    let mut with = data.clone();
    let n = with.t.len();
    with.tasks[1].macro_measured = Some(vec![0.3; n]);
    let spec = reports::macro_figs::micro_vs_macro_spec(&with).unwrap();
    check_figure(&micro_vs_macro(&with).unwrap(), &spec);
    let grey = &spec.panels[1].series[1];
    assert_eq!(
        (grey.label.as_str(), grey.colour),
        (reports::macro_figs::MACRO_MEASURED_LABEL, Some(Rgb::GREY))
    );
    assert_eq!(grey.t.len(), n);
    assert_eq!(spec.panels[0].series.len(), 2);
}

#[test]
fn lyapunov_uses_a_log_axis_and_survives_zeros() {
    let t: Vec<f64> = (0..200).map(|i| i as f64).collect();
    let v: Vec<f64> = t.iter().map(|t| 0.3 * (-t / 20.0).exp()).collect();
    let mut micro = v.clone();
    micro[150] = 0.0; // V = 0 exactly must not break the log axis
    let sd: Vec<f64> = micro.iter().map(|x| 2.0 * x).collect(); // mean - sd < 0 everywhere
    let traces = [
        VTrace { label: "micro".into(), t: t.clone(), v: MeanSd { mean: micro, sd: Some(sd) }, colour: None },
        VTrace { label: "macro".into(), t, v: MeanSd { mean: v, sd: None }, colour: Some(Rgb::RED) },
    ];
    let spec = reports::macro_figs::lyapunov_spec("baseline", &traces);
    assert!(matches!(spec.panels[0].y_axis, YAxis::Log { .. }));
    let svg = lyapunov("baseline", &traces).unwrap();
    check_figure(&svg, &spec);
    // decade tick labels from the log axis
    let doc = parse(&svg);
    let labels = texts(&doc);
    assert!(labels.iter().any(|l| l == "0.01" || l == "1e-4" || l == "1e-6"), "{labels:?}");
}

#[test]
fn rates_sweep_has_markers_and_ci_bands() {
    let x = vec![3.5, 5.0, 10.0, 15.0];
    let sweep = RateSweep {
        parameter: "harvest radius r_h".into(),
        unit: "m".into(),
        x: x.clone(),
        rates: vec![RateCurve {
            label: "k_hs".into(),
            value: vec![0.02, 0.01, 0.005, 0.003],
            ci95: Some((vec![0.015, 0.008, 0.004, 0.002], vec![0.025, 0.012, 0.006, 0.004])),
            colour: None,
        }],
    };
    let svg = rates_sweep(std::slice::from_ref(&sweep)).unwrap();
    let spec = reports::sweep::rates_sweep_spec(&[sweep]).unwrap();
    check_figure(&svg, &spec);
    let doc = parse(&svg);
    has_text(&doc, "harvest radius r_h [m]");
    let markers = doc.descendants().filter(|n| n.has_tag_name("circle")).count();
    assert_eq!(markers, 4 + 1, "one marker per point and one in the legend");
    assert!(matches!(reports::sweep::rates_sweep_spec(&[]), Err(ReportError::Empty { .. })));
}

#[test]
fn bad_data_is_refused_with_the_series_named() {
    let mut p = Panel::new("p", "x [m]", "y [m]");
    p.series.push(Series::new("short", vec![0.0, 1.0], vec![1.0]));
    match render(&Figure::new("f", vec![p])) {
        Err(ReportError::LengthMismatch { series, what: "mean", len: 1, expected: 2 }) => {
            assert_eq!(series, "short")
        }
        other => panic!("{other:?}"),
    }
    let mut p = Panel::new("p", "x", "y");
    p.series.push(Series::new("nan", vec![0.0, 1.0], vec![1.0, f64::NAN]));
    assert!(matches!(render(&Figure::new("f", vec![p])), Err(ReportError::NonFinite { index: 1, .. })));
    assert!(matches!(render(&Figure::new("f", vec![])), Err(ReportError::Empty { .. })));
    assert!(matches!(
        render(&Figure::new("f", vec![Panel::new("p", "x", "y")])),
        Err(ReportError::Empty { .. })
    ));
}

#[test]
fn long_series_are_thinned_but_keep_their_peak() {
    let n = 5000;
    let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let mut y = vec![1.0; n];
    y[3210] = 40.0;
    let mut p = Panel::new("peak", "time [time step]", "y [robots]");
    p.series.push(Series::new("s", t, y));
    let mut fig = Figure::new("thin", vec![p]);
    fig.max_points = 200;
    let svg = render(&fig).unwrap();
    let doc = parse(&svg);
    let lines = long_polylines(&doc, 3);
    assert_eq!(lines.len(), 1);
    assert!(lines[0].1 <= 200, "{} points drawn", lines[0].1);
    // The peak reaches the top of the plotting area: its y is the minimum pixel y.
    let pts: Vec<(f64, f64)> = doc
        .descendants()
        .find(|n| {
            n.has_tag_name("polyline") && n.attribute("points").unwrap().split_whitespace().count() >= 3
        })
        .unwrap()
        .attribute("points")
        .unwrap()
        .split_whitespace()
        .map(|p| {
            let (a, b) = p.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    let top = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let base = pts[0].1;
    assert!(base - top > 100.0, "peak flattened: base {base}, top {top}");
}

#[test]
fn shared_reference_label_gets_one_legend_entry() {
    let mut p = Panel::new("p", "x", "y");
    p.series.push(Series::new("a", vec![0.0, 1.0, 2.0], vec![1.0, 2.0, 3.0]).colour(Rgb::BLACK));
    p.series.push(Series::new("b", vec![0.0, 1.0, 2.0], vec![2.0, 3.0, 4.0]).colour(Rgb::RED));
    for (y, c) in [(1.5, Rgb::BLACK), (2.5, Rgb::RED)] {
        p.refs.push(RefLine {
            label: "Appendix A".into(),
            y,
            colour: c,
            line: LineKind::Dashed,
            t_range: None,
        });
    }
    let svg = render(&Figure::new("legend", vec![p])).unwrap();
    let doc = parse(&svg);
    assert_eq!(texts(&doc).iter().filter(|t| *t == "Appendix A").count(), 1);
}

/// Golden file: the bytes of a small fixed figure. Regenerate with
/// `UPDATE_GOLDEN=1 cargo test -p reports --test figures` and look at the diff.
#[test]
fn golden_small_figure() {
    let mut p = Panel::new("(a) robots assigned to the storing task", "time [time step]", "n_s [robots]");
    let t = vec![0.0, 100.0, 200.0, 300.0];
    p.series.push(
        Series::new("baseline", t.clone(), vec![0.0, 15.0, 21.0, 19.0]).with_sd(vec![0.0, 2.0, 1.5, 1.0]),
    );
    p.refs.push(RefLine {
        label: APPENDIX_A_LABEL.into(),
        y: 18.75,
        colour: Rgb::BLACK,
        line: LineKind::Dashed,
        t_range: None,
    });
    let svg = render(&Figure::new("golden", vec![p]).columns(1)).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/small_figure.svg");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &svg).unwrap();
    }
    let want = std::fs::read_to_string(&path).expect("golden file missing: run with UPDATE_GOLDEN=1");
    assert_eq!(svg, want, "SVG bytes changed; inspect and regenerate the golden file if intended");
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// Any finite data renders to XML without NaN, with one line per series.
        #[test]
        fn any_finite_data_renders(
            data in proptest::collection::vec(
                proptest::collection::vec((-1e6f64..1e6, 0f64..1e3), 1..40), 1..4),
            log in any::<bool>(),
            include_zero in any::<bool>(),
        ) {
            let mut p = Panel::new("p", "time [time step]", "y [robots]");
            p.y_axis = if log { YAxis::LOG } else { YAxis::Linear { include_zero } };
            for (i, pts) in data.iter().enumerate() {
                let t: Vec<f64> = (0..pts.len()).map(|k| k as f64).collect();
                let mean: Vec<f64> = pts.iter().map(|p| p.0).collect();
                let sd: Vec<f64> = pts.iter().map(|p| p.1).collect();
                p.series.push(Series::new(format!("s{i}"), t, mean).with_sd(sd));
            }
            let fig = Figure::new("prop", vec![p]);
            let svg = render(&fig).unwrap();
            prop_assert!(!svg.contains("NaN") && !svg.contains("inf"));
            let doc = parse(&svg);
            let lines = long_polylines(&doc, 3).len();
            let expected = data.iter().filter(|d| d.len() >= 3).count();
            prop_assert_eq!(lines, expected);
        }
    }
}
