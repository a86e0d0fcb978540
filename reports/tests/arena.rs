//! The Fig. 2 analogue and the animated SVG.

mod common;
use common::*;

use reports::arena::{
    animation_svg, frame_key_times, snapshot_svg, ArenaSnapshot, ArenaStyle, RobotTask, RobotView,
};
use reports::synthetic::arena;
use reports::ReportError;

fn small() -> ArenaSnapshot {
    ArenaSnapshot {
        step: 42,
        nest_radius: 1.0,
        cache_outer_radius: 3.0,
        relay_radii: Vec::new(),
        harvest_outer_radius: 5.0,
        robots: vec![
            RobotView { x: 0.0, y: 4.0, task: RobotTask::Harvesting, laden: true },
            RobotView { x: 2.0, y: 0.0, task: RobotTask::Storing, laden: false },
        ],
        items: vec![(-4.0, 0.0), (0.0, -2.0), (4.5, 0.5)],
    }
}

/// Circles drawn inside the arena square (below the header, above the legend).
fn arena_circles<'a>(doc: &'a roxmltree::Document<'a>) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants().filter(|n| n.has_tag_name("circle")).collect()
}

#[test]
fn snapshot_has_areas_robots_items_and_text() {
    let style = ArenaStyle::default();
    let svg = snapshot_svg(&small(), &style).unwrap();
    let doc = parse(&svg);
    has_text(&doc, "Fig. 2 (forager): arena at step 42");
    has_text(&doc, "robots harvesting 1, storing 1; food objects on the ground 3");
    for t in [
        "harvesting",
        "harvesting, laden",
        "storing",
        "storing, laden",
        "food object",
        "nest",
        "cache (transfer) area",
        "harvesting area",
        "1 m",
    ] {
        has_text(&doc, t);
    }
    let circles = arena_circles(&doc);
    // 3 ground discs + 2 robots + 4 legend marks
    assert_eq!(circles.len(), 3 + 2 + 4);
    let fills: Vec<&str> = circles[..3].iter().map(|c| c.attribute("fill").unwrap()).collect();
    assert_eq!(fills, vec!["#ffffff", "#87ceeb", "#ffe74c"]); // harvest white, cache sky-blue, nest yellow
                                                              // stars: 3 items + 1 legend
    assert_eq!(doc.descendants().filter(|n| n.has_tag_name("polygon")).count(), 4);

    // geometry: centre at (size/2, 64 + size/2); 5 m maps to size/2 - 16 px
    let size = style.size_px as f64;
    let scale = (size - 32.0) / 10.0;
    let (cx, cy) = (size / 2.0, 64.0 + size / 2.0);
    // drawing order: ground discs, legend marks, then the frame's robots
    let harvester = circles[7];
    let x: f64 = harvester.attribute("cx").unwrap().parse().unwrap();
    let y: f64 = harvester.attribute("cy").unwrap().parse().unwrap();
    assert!((x - cx).abs() < 0.01);
    assert!((y - (cy - 4.0 * scale)).abs() < 0.01, "y up in the world is up in the picture");
    assert_eq!(harvester.attribute("fill"), Some("#d62728"), "laden harvester is filled red");
    assert_eq!(circles[8].attribute("fill"), Some("none"), "unladen storer is an empty circle");
    assert_eq!(circles[8].attribute("stroke"), Some("#1f5ac8"));
    let r: f64 = harvester.attribute("r").unwrap().parse().unwrap();
    assert!((r - 0.06 * scale).abs() < 0.01, "robot drawn at its 12 cm diameter");
}

#[test]
fn tiny_robots_in_a_big_arena_stay_visible() {
    let mut s = small();
    s.harvest_outer_radius = 15.0;
    let svg = snapshot_svg(&s, &ArenaStyle::default()).unwrap();
    let doc = parse(&svg);
    let r: f64 = arena_circles(&doc)[7].attribute("r").unwrap().parse().unwrap();
    assert_eq!(r, 3.0);
}

#[test]
fn bad_arenas_are_refused() {
    let mut s = small();
    s.cache_outer_radius = 0.5; // inside the nest
    assert!(matches!(snapshot_svg(&s, &ArenaStyle::default()), Err(ReportError::Inconsistent { .. })));
    let mut s = small();
    s.robots[1].x = f64::NAN;
    assert!(matches!(snapshot_svg(&s, &ArenaStyle::default()), Err(ReportError::NonFinite { index: 1, .. })));
}

/// A chain of three tasks (ring radii 1, 3, 5, 7): four ground discs, the
/// two caches in alternating blues, relay robots in their own colour.
fn chain3() -> ArenaSnapshot {
    let mut s = small();
    s.cache_outer_radius = 3.0;
    s.relay_radii = vec![5.0];
    s.harvest_outer_radius = 7.0;
    s.robots.push(RobotView { x: 4.0, y: 0.0, task: RobotTask::Relay(1), laden: true });
    s
}

#[test]
fn a_chain_draws_every_ring_and_its_relays() {
    let svg = snapshot_svg(&chain3(), &ArenaStyle::default()).unwrap();
    let doc = parse(&svg);
    has_text(&doc, "robots harvesting 1, relay_1 1, storing 1; food objects on the ground 3");
    for t in ["relay_1", "filled: laden", "cache (transfer) areas"] {
        has_text(&doc, t);
    }
    let circles = arena_circles(&doc);
    let fills: Vec<&str> = circles[..4].iter().map(|c| c.attribute("fill").unwrap()).collect();
    // wall white, cache_1 (3..5 m) the lighter blue, cache_2 (1..3 m) sky-blue, nest yellow
    assert_eq!(fills, vec!["#ffffff", "#c4e6f5", "#87ceeb", "#ffe74c"]);
    let relay = circles.last().unwrap();
    assert_eq!((relay.attribute("fill"), relay.attribute("stroke")), (Some("#2ca02c"), Some("#2ca02c")));
    // The paper's arena is drawn as before: three discs.
    let doc2 = snapshot_svg(&small(), &ArenaStyle::default()).unwrap();
    assert_eq!(doc2.matches("stroke-width=\"1.5\"").count(), 3);
    assert_eq!(svg.matches("stroke-width=\"1.5\"").count(), 4);
}

#[test]
fn chain_radii_must_increase_and_agree_across_frames() {
    let mut s = chain3();
    s.relay_radii = vec![2.0];
    assert!(matches!(snapshot_svg(&s, &ArenaStyle::default()), Err(ReportError::Inconsistent { .. })));
    let mut other = chain3();
    other.relay_radii = vec![4.0];
    let e = animation_svg(&[chain3(), other], &ArenaStyle::default()).unwrap_err();
    assert!(matches!(e, ReportError::Inconsistent { .. }), "{e:?}");
}

#[test]
fn key_times_by_hand() {
    assert_eq!(frame_key_times(0, 4), ("visible;hidden".into(), "0;0.250000".into()));
    assert_eq!(frame_key_times(1, 4), ("hidden;visible;hidden".into(), "0;0.250000;0.500000".into()));
    assert_eq!(frame_key_times(3, 4), ("hidden;visible".into(), "0;0.750000".into()));
    assert_eq!(frame_key_times(0, 1), ("visible".into(), "0".into()));
}

#[test]
fn animation_has_every_frame_with_a_valid_smil_timeline() {
    let frames: Vec<ArenaSnapshot> = (0..12).map(|k| arena(k * 50, 20, 20, 7)).collect();
    let style = ArenaStyle { frame_seconds: 0.25, ..ArenaStyle::default() };
    let svg = animation_svg(&frames, &style).unwrap();
    let doc = parse(&svg);
    let groups: Vec<_> =
        doc.descendants().filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("frame")).collect();
    assert_eq!(groups.len(), 12);
    for (k, g) in groups.iter().enumerate() {
        assert_eq!(g.attribute("data-step"), Some((k * 50).to_string().as_str()));
        assert_eq!(g.attribute("visibility"), Some(if k == 0 { "visible" } else { "hidden" }));
        let anim = g.children().find(|n| n.has_tag_name("animate")).expect("frame without <animate>");
        assert_eq!(anim.attribute("dur"), Some("3.000s"));
        assert_eq!(anim.attribute("calcMode"), Some("discrete"));
        assert_eq!(anim.attribute("repeatCount"), Some("indefinite"));
        let values: Vec<&str> = anim.attribute("values").unwrap().split(';').collect();
        let times: Vec<f64> =
            anim.attribute("keyTimes").unwrap().split(';').map(|t| t.parse().unwrap()).collect();
        assert_eq!(values.len(), times.len());
        assert_eq!(times[0], 0.0);
        assert!(times.windows(2).all(|w| w[0] < w[1]) && *times.last().unwrap() < 1.0);
        // visible exactly during [k/n, (k+1)/n)
        let vis_at = values.iter().position(|v| *v == "visible").unwrap();
        assert!((times[vis_at] - k as f64 / 12.0).abs() < 1e-6);
        // each frame carries its robots (20) and its step caption
        let robots = g.descendants().filter(|n| n.has_tag_name("circle")).count();
        assert_eq!(robots, 20);
        let caption = format!("Fig. 2 (forager): arena at step {}", k * 50);
        assert!(g
            .descendants()
            .any(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(caption.as_str())));
    }
}

#[test]
fn animation_refuses_mixed_arenas_and_no_frames() {
    let a = small();
    let mut b = small();
    b.harvest_outer_radius = 15.0;
    assert!(matches!(
        animation_svg(&[a.clone(), b], &ArenaStyle::default()),
        Err(ReportError::Inconsistent { .. })
    ));
    assert!(matches!(animation_svg(&[], &ArenaStyle::default()), Err(ReportError::Empty { .. })));
    let style = ArenaStyle { frame_seconds: 0.0, ..ArenaStyle::default() };
    assert!(matches!(animation_svg(&[a], &style), Err(ReportError::Inconsistent { .. })));
}

/// Golden file for the hand-written arena SVG; regenerate with UPDATE_GOLDEN=1.
#[test]
fn golden_arena_snapshot() {
    let svg = snapshot_svg(&small(), &ArenaStyle::default()).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/arena_small.svg");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &svg).unwrap();
    }
    let want = std::fs::read_to_string(&path).expect("golden file missing: run with UPDATE_GOLDEN=1");
    assert_eq!(svg, want);
}
