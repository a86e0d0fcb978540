//! The claims table, the HTML page and reading a run folder.

mod common;
use common::*;

use reports::claims::{Claim, ClaimsTable, Test, Verdict, COLUMNS};
use reports::page::{strip_prologue, Embed, PageFigure, ReportPage, ScenarioText};
use reports::paper_figs::fig7;
use reports::synthetic::scenario;
use reports::ReportError;

fn table() -> ClaimsTable {
    ClaimsTable {
        claims: vec![
            Claim::judged(
                "C1",
                "n_s near Appendix A at 50 robots | 50 objects",
                "Fig. 3(a); Eq. (24)",
                "about 20 (Eq. 24: 18.75)",
                "robots, mean ± sd",
                Test::Relative { expected: 18.75, tol: 0.15 },
                Some(19.4),
                Some(1.3),
            ),
            Claim::judged(
                "C2",
                "fraction storing 40 %",
                "Fig. 8(d)",
                "0.4",
                "fraction",
                Test::Absolute { expected: 0.4, tol: 0.05 },
                Some(0.31),
                None,
            ),
            Claim::judged(
                "C3",
                "no-threshold changes more",
                "Fig. 5(c)",
                "many more",
                "ratio",
                Test::AtLeast { bound: 2.0 },
                None,
                None,
            )
            .note("run <missing>"),
        ],
    }
}

#[test]
fn claims_verdicts_and_markdown() {
    let t = table();
    let v: Vec<Verdict> = t.claims.iter().map(|c| c.verdict).collect();
    assert_eq!(v, vec![Verdict::Holds, Verdict::DoesNotHold, Verdict::NotMeasured]);
    assert_eq!(t.counts(), (1, 1, 1));
    assert_eq!(t.claims[0].test, "|m - 18.75| <= 0.15 * |18.75|");
    // 0.15 x 18.75 = 2.8125 exactly: the tie goes away from zero (reports::number).
    assert_eq!(t.claims[0].tolerance, "15% relative (± 2.813)");
    assert_eq!(t.claims[0].measured_text(), "19.4 ± 1.3");
    let md = t.to_markdown();
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
    assert_eq!(rows.len(), 2 + 3, "header, rule, three claims:\n{md}");
    // every row has the same number of unescaped cell separators
    let seps = |l: &str| l.replace("\\|", "").matches('|').count();
    // (one more column since the table names the runs: 10 columns, 11 separators)
    assert!(rows.iter().all(|r| seps(r) == 11), "{md}");
    assert!(md.contains("1 hold, 1 do not hold, 1 not measured."));
    assert!(rows[2].contains("50 robots \\| 50 objects"));
    assert!(rows[4].ends_with("| not measured |"));
}

#[test]
fn claims_json_round_trips_with_stable_names() {
    let t = table();
    let json = t.to_json().unwrap();
    assert!(json.contains("\"verdict\": \"does_not_hold\""));
    assert!(json.contains("\"verdict\": \"not_measured\""));
    assert!(json.contains("\"note\": \"run <missing>\""));
    let back = ClaimsTable::from_json(&json).unwrap();
    assert_eq!(back, t);
    assert!(matches!(ClaimsTable::from_json("{"), Err(ReportError::Json(_))));
}

#[test]
fn page_is_self_contained_xml_with_figures_table_and_scenarios() {
    let a = scenario("radius 5 m", 50.0, 18.75, 200, 2, 1);
    let b = scenario("radius 15 m", 50.0, 8.33, 200, 2, 2);
    let svg = fig7(&a, &b).unwrap();
    let page = ReportPage {
        title: "forager report <synthetic>".into(),
        intro: vec!["Numbers & shapes only.".into()],
        claims: Some(table()),
        figures: vec![
            PageFigure {
                id: "fig7".into(),
                caption: "Fig. 7".into(),
                embed: Embed::Inline(format!("<?xml version=\"1.0\"?>\n{svg}")),
                group: String::new(),
            },
            PageFigure {
                id: "fig3".into(),
                caption: "Fig. 3".into(),
                embed: Embed::File("fig3.svg".into()),
                group: String::new(),
            },
        ],
        scenarios: vec![ScenarioText {
            name: "baseline".into(),
            text: "[swarm]\nrobots = 50 # <N>\n".into(),
            note: None,
        }],
        warnings: vec![],
        readings: None,
    };
    let html = page.to_html().unwrap();
    let doc = parse(&html);
    let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
    assert_eq!(title.text(), Some("forager report <synthetic>"));
    assert_eq!(doc.descendants().filter(|n| n.has_tag_name("svg")).count(), 1);
    let img = doc.descendants().find(|n| n.has_tag_name("img")).unwrap();
    assert_eq!(img.attribute("src"), Some("fig3.svg"));
    let rows = doc.descendants().filter(|n| n.has_tag_name("tr")).count();
    assert_eq!(rows, 1 + 3);
    let verdict_cells: Vec<&str> =
        doc.descendants().filter(|n| n.has_tag_name("td")).filter_map(|n| n.attribute("class")).collect();
    assert_eq!(verdict_cells, vec!["holds", "does_not_hold", "not_measured"]);
    let pre = doc.descendants().find(|n| n.has_tag_name("pre")).unwrap();
    assert_eq!(pre.text(), Some("[swarm]\nrobots = 50 # <N>\n"));
    // the inlined SVG keeps its text as text
    has_text(&doc, "Fig. 7 (forager): foraging area radius 5 m vs 15 m");
    // no external resources
    for bad in ["<script", "<link", "src=\"http", "href=\"http", "url("] {
        assert!(!html.contains(bad), "page contains {bad}");
    }
    for n in doc.descendants() {
        for a in ["src", "href"] {
            if let Some(v) = n.attribute(a) {
                assert!(!v.contains(':') && !v.starts_with('/'), "{a}={v} leaves the folder");
            }
        }
    }
}

#[test]
fn page_refuses_figures_outside_its_folder() {
    for bad in ["/tmp/fig.svg", "https://example.org/f.svg", "../other/f.svg", "C:\\f.svg"] {
        let page = ReportPage {
            title: "t".into(),
            figures: vec![PageFigure {
                id: "f".into(),
                caption: "f".into(),
                embed: Embed::File(bad.into()),
                group: String::new(),
            }],
            ..ReportPage::default()
        };
        assert!(matches!(page.to_html(), Err(ReportError::Inconsistent { .. })), "{bad} accepted");
    }
}

#[test]
fn prologue_is_stripped() {
    assert_eq!(strip_prologue("<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg/>"), "<svg/>");
    assert_eq!(strip_prologue("<svg/>"), "<svg/>");
}

/// The page opens with the verdict counts, then the warnings and the
/// figures, then the full claims table, then the scenarios.
#[test]
fn page_order_is_counts_figures_claims_scenarios() {
    let fig = |id: &str, group: &str| PageFigure {
        id: id.into(),
        caption: format!("caption of {id}"),
        embed: Embed::File(format!("{id}.svg")),
        group: group.into(),
    };
    let page = ReportPage {
        title: "order".into(),
        intro: vec!["what was run".into()],
        warnings: vec!["run baseline is not the preset baseline".into()],
        claims: Some(table()),
        figures: vec![
            fig("fig3", "The paper's figures"),
            fig("run-x-tasks", "Run x"),
            fig("fig4", "The paper's figures"),
        ],
        scenarios: vec![ScenarioText {
            name: "x".into(),
            text: "name = \"x\"\n".into(),
            note: Some("no preset".into()),
        }],
        readings: None,
    };
    let html = page.to_html().unwrap();
    let at = |needle: &str| html.find(needle).unwrap_or_else(|| panic!("{needle} missing:\n{html}"));
    let order = [
        at("<h1>"),
        at("<p class=\"tally\"><span class=\"holds\">1 hold</span><span class=\"does_not_hold\">1 do not hold</span><span class=\"not_measured\">1 not measured</span>(of 3 claims)</p>"),
        at("<div class=\"warning\">"),
        at("<p>what was run</p>"),
        at("<h2 id=\"figures\">"),
        at("<figure id=\"fig3\">"),
        at("<figure id=\"fig4\">"),
        at("<figure id=\"run-x-tasks\">"),
        at("<h2 id=\"claims\">"),
        at("<table>"),
        at("<h2 id=\"scenarios\">"),
        at("<p>no preset</p>"),
    ];
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}\n{html}");
    // A group's figures stay together under one heading, in order of first appearance.
    assert_eq!(html.matches("<h3 id=\"group-").count(), 2);
    assert!(at("<h3 id=\"group-1\">The paper&#39;s figures</h3>") < at("<h3 id=\"group-2\">Run x</h3>"));
    assert!(html.contains("<img src=\"run-x-tasks.svg\" alt=\"caption of run-x-tasks\"/>"));
    let doc = parse(&html);
    assert_eq!(doc.descendants().filter(|n| n.has_tag_name("img")).count(), 3);
}

/// The table is for people: four significant digits, the runs named and
/// flagged when they are not the preset of their name; claims.json keeps
/// every digit.
#[test]
fn claims_table_cells_are_for_people_and_json_keeps_every_digit() {
    let c = Claim::judged(
        "eq20",
        "n_s agrees with Eq. (20)",
        "Eq. (20)",
        "8.3",
        "robots",
        Test::Relative { expected: 25.0 / 3.0, tol: 0.25 },
        Some(3.961_123_456),
        Some(0.300_249_9),
    )
    .measured_on(vec!["arena-15".into()], Some(false));
    let t = ClaimsTable { claims: vec![c] };
    let row = &t.rows()[0];
    let cell = |name: &str| &row[COLUMNS.iter().position(|c| *c == name).unwrap()];
    assert_eq!(cell("test"), "|m - 8.333| <= 0.25 * |8.333|");
    assert_eq!(cell("forager (measured)"), "3.961 ± 0.3002");
    assert_eq!(cell("tolerance"), "25% relative (± 2.083)");
    assert_eq!(cell("measured on"), "arena-15 (not the preset)");
    let html = reports::page::claims_html(&t);
    assert!(html.contains("<td class=\"flagged\">arena-15 (not the preset)</td>"), "{html}");
    assert!(!html.contains("8.333333333333334"), "{html}");
    let json = t.to_json().unwrap();
    assert!(json.contains("8.333333333333334"), "{json}");
    assert!(json.contains("\"measured\": 3.961123456"), "{json}");
    assert!(json.contains("\"scenarios\": [\n        \"arena-15\"\n      ]"), "{json}");
    assert!(json.contains("\"scenario_matches_preset\": false"), "{json}");
    assert_eq!(ClaimsTable::from_json(&json).unwrap(), t);
    // A claim on the macro model alone names no run.
    let survey =
        Claim::judged("s", "survey", "Sec. III", "-", "cases", Test::AtMost { bound: 0.0 }, Some(0.0), None);
    assert_eq!(survey.measured_on_text(), "no run");
    assert!(!survey.flagged());
}

#[test]
fn the_readings_section_shows_every_reading_and_links_its_files_only_when_given() {
    use reports::page::{ReadingsRow, ReadingsSection};
    let plain = ReportPage { title: "t".into(), ..ReportPage::default() };
    let without = plain.to_html().unwrap();
    assert!(!without.contains("readings"), "{without}");
    let section = ReadingsSection {
        summary: "1 of 2 claims have the same verdict under all 2 readings.".into(),
        readings: vec!["default".into(), "swarm.drop_rule=uniform-path".into()],
        rows: vec![
            ReadingsRow { id: "a".into(), robust: true, cells: vec![(Verdict::Holds, "1".into()); 2] },
            ReadingsRow {
                id: "b".into(),
                robust: false,
                cells: vec![(Verdict::Holds, "18.7".into()), (Verdict::DoesNotHold, "14.4".into())],
            },
        ],
        files: vec!["readings.md".into(), "readings.json".into()],
        figures: vec![],
    };
    let html = ReportPage { readings: Some(section.clone()), ..plain.clone() }.to_html().unwrap();
    assert!(!html.contains("<figure"), "{html}");
    assert!(html.contains("<li><a href=\"#readings\">"), "{html}");
    assert!(html.contains("<h2 id=\"readings\">Claims under every reading</h2>"));
    assert!(
        html.contains("<a href=\"readings.md\">readings.md</a>, <a href=\"readings.json\">readings.json</a>")
    );
    assert!(html.contains("<th>swarm.drop_rule=uniform-path</th>"));
    assert!(html.contains("<td>b</td><td>depends on the reading</td><td class=\"holds\">holds (18.7)</td><td class=\"does_not_hold\">does not hold (14.4)</td>"));
    // Its figures follow the table, each an image beside the page.
    let fig = |path: &str| PageFigure {
        id: "readings-fig3a-drop_rule".into(),
        caption: "n_s under each drop rule".into(),
        embed: Embed::File(path.into()),
        group: String::new(),
    };
    let with_fig = ReadingsSection { figures: vec![fig("readings-fig3a-drop_rule.svg")], ..section.clone() };
    let html = ReportPage { readings: Some(with_fig), ..plain.clone() }.to_html().unwrap();
    let (table, figure) =
        (html.find("<th>claim</th><th>robust</th>").unwrap(), html.find("<figure").unwrap());
    assert!(table < figure, "{html}");
    assert!(html.contains("<img src=\"readings-fig3a-drop_rule.svg\" alt=\"n_s under each drop rule\"/>"));
    let bad_fig = ReadingsSection { figures: vec![fig("/abs/x.svg")], ..section.clone() };
    assert!(ReportPage { readings: Some(bad_fig), ..plain.clone() }.to_html().is_err());
    let bad = ReadingsSection { files: vec!["/abs/readings.md".into()], ..section };
    assert!(ReportPage { readings: Some(bad), ..plain }.to_html().is_err());
}
