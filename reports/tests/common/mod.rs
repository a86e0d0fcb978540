//! Helpers shared by the integration tests.
#![allow(dead_code)]

use roxmltree::{Document, ParsingOptions};

/// Parses `text` as XML (panics with the parser's message otherwise).
pub fn parse(text: &str) -> Document<'_> {
    let opt = ParsingOptions { allow_dtd: true, ..ParsingOptions::default() };
    Document::parse_with_options(text, opt).unwrap_or_else(|e| panic!("not XML: {e}"))
}

/// The trimmed contents of every `<text>` element.
pub fn texts(doc: &Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            n.descendants()
                .filter(|c| c.is_text())
                .filter_map(|c| c.text())
                .collect::<String>()
                .trim()
                .to_string()
        })
        .collect()
}

/// Asserts that some `<text>` is exactly `want`.
pub fn has_text(doc: &Document<'_>, want: &str) {
    let all = texts(doc);
    assert!(all.iter().any(|t| t == want), "no <text> `{want}` in {all:?}");
}

/// Polylines with at least `min_points` points (mean lines; dashes and
/// legend swatches have two).
pub fn long_polylines(doc: &Document<'_>, min_points: usize) -> Vec<(String, usize)> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter_map(|n| {
            let pts = n.attribute("points")?.split_whitespace().count();
            (pts >= min_points).then(|| (n.attribute("stroke").unwrap_or("").to_string(), pts))
        })
        .collect()
}

/// Translucent band polygons (opacity 0.18) by fill colour.
pub fn bands(doc: &Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("opacity") == Some("0.18"))
        .map(|n| n.attribute("fill").unwrap_or("").to_string())
        .collect()
}
