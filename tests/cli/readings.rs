//! `forager reproduce --readings`: the claims under each reading of the paper.

use crate::common::*;
use std::path::Path;

#[test]
fn reproduce_readings_writes_the_contract_of_readings_json() {
    let dir = TempDir::new("readings");
    let out = dir.join("r");
    let o = run(&["reproduce", "--quick", "--readings", "drop_rule", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&out).join("readings.json")).unwrap())
            .unwrap();
    let readings = v["readings"].as_array().unwrap();
    assert_eq!(readings[0]["name"], "default");
    assert_eq!(readings[1]["name"], "swarm.drop_rule=uniform-path");
    assert_eq!(
        (readings[1]["option"].as_str(), readings[1]["value"].as_str()),
        (Some("swarm.drop_rule"), Some("uniform-path"))
    );
    let claims = v["claims"].as_array().unwrap();
    assert_eq!(claims.len(), forager::claims::ids().len());
    // The default reading is the reproduce's own claims table.
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&out).join("claims.json")).unwrap()).unwrap();
    for (c, t) in claims.iter().zip(table["claims"].as_array().unwrap()) {
        assert_eq!(c["id"], t["id"]);
        let by = c["by_reading"].as_array().unwrap();
        assert_eq!(by[0]["reading"], "default");
        assert_eq!(by[0]["verdict"], t["verdict"]);
        assert_eq!(by[0]["measured"], t["measured"]);
        assert_eq!(c["robust"].as_bool().unwrap(), by.iter().all(|b| b["verdict"] == by[0]["verdict"]));
        // A row the default measures is measured under every reading: each
        // reading's runs are recorded as reproduce's (thresholds included).
        if by[0]["verdict"] != "not_measured" {
            for b in by {
                assert_ne!(b["verdict"], "not_measured", "{} under {}", c["id"], b["reading"]);
            }
        }
    }
    assert!(std::fs::read_to_string(Path::new(&out).join("readings.md"))
        .unwrap()
        .contains("| claim | robust |"));
    // The page gains the section, linking both files, a column per reading.
    let page = std::fs::read_to_string(Path::new(&out).join("index.html")).unwrap();
    assert!(page.contains("<h2 id=\"readings\">Claims under every reading</h2>"), "no readings section");
    assert!(page.contains("<a href=\"readings.json\">readings.json</a>"));
    for r in c_names(&v) {
        assert!(page.contains(&format!("<th>{r}</th>")), "no column {r}");
    }
    assert_bad_input(
        &run(&["reproduce", "--quick", "--readings", "gravity", "--out", &dir.join("x")]),
        "--readings gravity",
    );
    assert!(!Path::new(&dir.join("x")).exists());
}

/// The reading names of a readings.json.
fn c_names(v: &serde_json::Value) -> Vec<String> {
    v["readings"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap().to_string()).collect()
}

/// The solid mean lines of an SVG drawn by reports' renderer: polylines of
/// more than 10 points (axes, ticks, legend swatches and reference lines
/// have 2), with their stroke colour, in drawing order.
fn mean_lines(svg: &str) -> Vec<String> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| {
            let tag = &p[..p.find('>')?];
            let attr = |name: &str| {
                let start = tag.find(&format!("{name}=\""))? + name.len() + 2;
                Some(&tag[start..start + tag[start..].find('"')?])
            };
            let points = attr("points")?.split_whitespace().count();
            (points > 10).then(|| attr("stroke").unwrap_or("").to_ascii_lowercase())
        })
        .collect()
}

#[test]
fn reproduce_readings_drop_rule_draws_fig3a_and_fig8_with_a_line_per_reading() {
    let dir = TempDir::new("readings-figs");
    let out = dir.join("r");
    let o = run(&["reproduce", "--quick", "--readings", "drop_rule", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = Path::new(&out);
    let md = std::fs::read_to_string(out.join("readings.md")).unwrap();
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    // Default black, uniform-path red: one line each per panel; Fig. 3(a) has
    // one panel (baseline n_s), Fig. 8's storing fraction three (x1, x0.5, x4).
    let per_reading = ["#000000", "#d62728"];
    for (file, panels) in [("readings-fig3a-drop_rule.svg", 1), ("readings-fig8-drop_rule.svg", 3)] {
        let svg = std::fs::read_to_string(out.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(mean_lines(&svg), per_reading.repeat(panels), "{file}");
        for label in ["swarm.drop_rule = on-entry (default)", "swarm.drop_rule = uniform-path", "paper: "] {
            assert!(svg.contains(label), "{file} has no legend entry {label}");
        }
        assert!(md.contains(&format!("- [{file}]({file}): ")), "readings.md does not list {file}");
        assert!(page.contains(&format!("<img src=\"{file}\"")), "the page does not show {file}");
        let section = &page[page.find("<h2 id=\"readings\">").unwrap()..];
        assert!(section.contains(file), "{file} is not in the readings section");
    }
    // Each line's last value is listed once per reading and panel.
    assert_eq!(md.lines().filter(|l| l.starts_with("| readings-fig")).count(), 2 * (1 + 3));
    // Only the drop rule is drawn: another reading alone draws nothing.
    let other = dir.join("d");
    let o = run(&["reproduce", "--quick", "--readings", "decision", "--out", &other]);
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = std::fs::read_dir(&other)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!names.iter().any(|n| n.starts_with("readings-fig")), "{names:?}");
    assert!(!std::fs::read_to_string(Path::new(&other).join("readings.md")).unwrap().contains("## Figures"));
}
