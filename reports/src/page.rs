//! `index.html`: one self-contained page that opens with what a reader
//! wants at a glance (how many claims hold, do not hold, were not
//! measured), then the figures, the full claims table and the scenario of
//! each run.
//!
//! The page uses no external resource: styles are inline, figures are
//! either inline `<svg>` or relative `<img src="fig3.svg">` files written
//! beside the page. The markup is also well-formed XML (XHTML syntax), so
//! tests can parse it with an XML parser.

use crate::claims::{ClaimsTable, Verdict, COLUMNS, MEASURED_ON_COLUMN, VERDICT_COLUMN};
use crate::error::{ReportError, Result};
use crate::markup::escape;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// How a figure gets onto the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Embed {
    /// The SVG document itself, inlined (its `<?xml?>` prologue dropped).
    Inline(String),
    /// A relative path of an SVG beside the page, shown with `<img>`.
    File(String),
}

/// One figure of the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PageFigure {
    /// Anchor id, e.g. "fig3".
    pub id: String,
    /// Caption under the figure, also its alt text.
    pub caption: String,
    /// The figure.
    pub embed: Embed,
    /// The heading the figure is shown under, e.g. "The paper's figures"
    /// or "Run baseline" (figures of one group follow each other; empty:
    /// no heading).
    #[serde(default)]
    pub group: String,
}

/// The scenario text of one run, shown in a `<pre>` block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioText {
    /// Run name, e.g. "baseline".
    pub name: String,
    /// The resolved `scenario.toml`.
    pub text: String,
    /// A remark shown above the text, e.g. how it differs from the preset
    /// of its name.
    #[serde(default)]
    pub note: Option<String>,
}

/// The report page.
///
/// In page order: the title, the verdict counts of the claims, the
/// warnings, the intro, a table of contents, the figures (by group), the
/// full claims table and the scenarios.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReportPage {
    /// Page title and first heading.
    pub title: String,
    /// Paragraphs under the counts (plain text, escaped).
    pub intro: Vec<String>,
    /// What a reader must not miss, shown in a box under the counts (e.g.
    /// runs that are not the preset of their name).
    #[serde(default)]
    pub warnings: Vec<String>,
    /// The claims table: its counts open the page, the table follows the
    /// figures.
    pub claims: Option<ClaimsTable>,
    /// The figures, in order.
    pub figures: Vec<PageFigure>,
    /// The scenarios of the runs.
    pub scenarios: Vec<ScenarioText>,
    /// The claims under every reading (`forager reproduce --readings`),
    /// shown after the claims table; none: no section.
    #[serde(default)]
    pub readings: Option<ReadingsSection>,
}

/// The page's section of the claims under every reading of the paper.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReadingsSection {
    /// One sentence of summary (e.g. "63 of 70 claims ...").
    pub summary: String,
    /// The readings, `default` first (the table's columns).
    pub readings: Vec<String>,
    /// One row per claim.
    pub rows: Vec<ReadingsRow>,
    /// Relative paths of the files the section shows (readings.md, readings.json).
    pub files: Vec<String>,
    /// Figures of quantities under each reading, shown after the table.
    #[serde(default)]
    pub figures: Vec<PageFigure>,
}

/// One claim under every reading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReadingsRow {
    /// The claim's id.
    pub id: String,
    /// The same verdict under every reading.
    pub robust: bool,
    /// Under each reading: the verdict and the measured value (4
    /// significant digits, "-" when not measured).
    pub cells: Vec<(Verdict, String)>,
}

/// The readings section as HTML: the summary, links to its files, a table
/// with a column per reading, each cell in the colour of its verdict.
fn readings_html(out: &mut String, r: &ReadingsSection) -> Result<()> {
    out.push_str("<h2 id=\"readings\">Claims under every reading</h2>\n");
    let _ = writeln!(out, "<p>{}</p>", escape(&r.summary));
    let mut links = Vec::new();
    for f in &r.files {
        if !is_relative(f) {
            return Err(ReportError::Inconsistent {
                what: format!("readings file `{f}` is not a relative path"),
            });
        }
        links.push(format!("<a href=\"{0}\">{0}</a>", escape(f)));
    }
    if !links.is_empty() {
        let _ = writeln!(out, "<p>Files: {}</p>", links.join(", "));
    }
    out.push_str("<table>\n<tr><th>claim</th><th>robust</th>");
    for name in &r.readings {
        let _ = write!(out, "<th>{}</th>", escape(name));
    }
    out.push_str("</tr>\n");
    for row in &r.rows {
        let robust = if row.robust { "yes" } else { "depends on the reading" };
        let _ = write!(out, "<tr><td>{}</td><td>{robust}</td>", escape(&row.id));
        for (v, m) in &row.cells {
            let _ = write!(
                out,
                "<td class=\"{}\">{} ({})</td>",
                verdict_class(*v),
                escape(&v.to_string()),
                escape(m)
            );
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    for f in &r.figures {
        figure_html(out, f)?;
    }
    Ok(())
}

const CSS: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#111}\
table{border-collapse:collapse;font-size:0.9em}th,td{border:1px solid #bbb;padding:4px 6px;vertical-align:top;text-align:left}\
th{background:#eee}.holds{background:#d8f0d8}.does_not_hold{background:#f6d3d3}.not_measured{background:#eee}\
td.flagged{background:#ffe9a8}.tally{font-size:1.3em}.tally span{padding:0.2em 0.6em;margin-right:0.4em;border-radius:4px}\
.warning{background:#fff4d0;border:1px solid #e0b000;padding:0 1em;margin:1em 0}\
figure{margin:2em 0}figure svg,figure img{max-width:100%;height:auto}figcaption{font-size:0.95em;color:#333}\
pre{background:#f6f6f6;padding:0.8em;overflow-x:auto;font-size:0.85em}";

/// Drops an XML prologue and doctype so an SVG document can sit inside HTML.
pub fn strip_prologue(svg: &str) -> &str {
    let mut s = svg.trim_start();
    loop {
        if s.starts_with("<?") {
            s = s.find("?>").map(|i| s[i + 2..].trim_start()).unwrap_or("");
        } else if s.starts_with("<!DOCTYPE") || s.starts_with("<!doctype") {
            s = s.find('>').map(|i| s[i + 1..].trim_start()).unwrap_or("");
        } else {
            return s;
        }
    }
}

fn verdict_class(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::DoesNotHold => "does_not_hold",
        Verdict::NotMeasured => "not_measured",
        Verdict::NotSettled => "not_settled",
    }
}

/// "H hold, D do not hold, N not measured (of T claims)", each count in
/// the colour of its verdict.
pub fn tally_html(table: &ClaimsTable) -> String {
    let (h, d, n) = table.counts();
    let s = table.not_settled();
    let settled = if s > 0 {
        format!("<span class=\"not_settled\" style=\"background:#e4dcf2\">{s} not settled</span>")
    } else {
        String::new()
    };
    format!(
        "<p class=\"tally\"><span class=\"holds\">{h} hold</span><span class=\"does_not_hold\">{d} do not hold</span><span class=\"not_measured\">{n} not measured</span>{settled}(of {} claims)</p>\n",
        table.claims.len()
    )
}

/// The claims as HTML, one `<table>` per evidence kind under its `<h3>`
/// heading ([`ClaimsTable::by_evidence`]): the verdict cell in the colour
/// of its verdict, the "measured on" cell marked when the run is not the
/// preset of its name.
pub fn claims_html(table: &ClaimsTable) -> String {
    let rows = table.rows();
    let mut out = String::new();
    for (title, group) in table.by_evidence() {
        if let Some(title) = title {
            let _ = writeln!(out, "<h3>{}</h3>", escape(title));
        }
        let of_group: Vec<(&crate::claims::Claim, &[String; 10])> =
            group.iter().map(|&i| (&table.claims[i], &rows[i])).collect();
        out.push_str(&claims_table_html(&of_group));
    }
    out
}

/// One `<table>` of claims, in the order given.
fn claims_table_html(claims: &[(&crate::claims::Claim, &[String; 10])]) -> String {
    let mut out = String::from("<table>\n<tr>");
    for c in COLUMNS {
        let _ = write!(out, "<th>{}</th>", escape(c));
    }
    out.push_str("</tr>\n");
    for &(claim, row) in claims {
        out.push_str("<tr>");
        for (i, cell) in row.iter().enumerate() {
            let class = match i {
                VERDICT_COLUMN => Some(verdict_class(claim.verdict)),
                MEASURED_ON_COLUMN if claim.flagged() => Some("flagged"),
                _ => None,
            };
            match class {
                Some(c) => {
                    let _ = write!(out, r#"<td class="{c}">{}</td>"#, escape(cell));
                }
                None => {
                    let _ = write!(out, "<td>{}</td>", escape(cell));
                }
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    out
}

/// The figures' groups in order of first appearance, each with its
/// anchor id ("group-1", ...) and its figures.
fn groups(figures: &[PageFigure]) -> Vec<(String, &str, Vec<&PageFigure>)> {
    let mut out: Vec<(String, &str, Vec<&PageFigure>)> = Vec::new();
    for f in figures {
        match out.iter_mut().find(|g| g.1 == f.group) {
            Some(g) => g.2.push(f),
            None => out.push((format!("group-{}", out.len() + 1), f.group.as_str(), vec![f])),
        }
    }
    out
}

fn is_relative(path: &str) -> bool {
    !path.is_empty()
        && !path.contains(':')
        && !path.starts_with('/')
        && !path.starts_with('\\')
        && !path.contains("..")
}

impl ReportPage {
    /// The page as HTML. Fails with [`ReportError::Inconsistent`] when a
    /// [`Embed::File`] is not a plain relative path (a URL or an absolute
    /// path would make the page depend on something outside its folder).
    pub fn to_html(&self) -> Result<String> {
        let mut out = String::new();
        out.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n");
        let _ =
            writeln!(out, "<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>", escape(&self.title));
        let _ = writeln!(out, "<h1>{}</h1>", escape(&self.title));
        if let Some(table) = &self.claims {
            out.push_str(&tally_html(table));
        }
        if !self.warnings.is_empty() {
            out.push_str("<div class=\"warning\">\n");
            for w in &self.warnings {
                let _ = writeln!(out, "<p>{}</p>", escape(w));
            }
            out.push_str("</div>\n");
        }
        for p in &self.intro {
            let _ = writeln!(out, "<p>{}</p>", escape(p));
        }
        let groups = groups(&self.figures);
        out.push_str("<ul>\n");
        if !self.figures.is_empty() {
            out.push_str("<li><a href=\"#figures\">Figures</a>");
            let named: Vec<_> = groups.iter().filter(|g| !g.1.is_empty()).collect();
            if !named.is_empty() {
                out.push_str("<ul>\n");
                for (id, name, figs) in named {
                    let _ = writeln!(out, "<li><a href=\"#{id}\">{}</a> ({})</li>", escape(name), figs.len());
                }
                out.push_str("</ul>");
            }
            out.push_str("</li>\n");
        }
        if self.claims.is_some() {
            out.push_str("<li><a href=\"#claims\">Claims</a></li>\n");
        }
        if self.readings.is_some() {
            out.push_str("<li><a href=\"#readings\">Claims under every reading</a></li>\n");
        }
        if !self.scenarios.is_empty() {
            out.push_str("<li><a href=\"#scenarios\">Scenarios</a></li>\n");
        }
        out.push_str("</ul>\n");
        if !self.figures.is_empty() {
            out.push_str("<h2 id=\"figures\">Figures</h2>\n");
        }
        for (id, name, figs) in &groups {
            if !name.is_empty() {
                let _ = writeln!(out, "<h3 id=\"{id}\">{}</h3>", escape(name));
            }
            for f in figs {
                figure_html(&mut out, f)?;
            }
        }
        if let Some(table) = &self.claims {
            out.push_str("<h2 id=\"claims\">Claims</h2>\n");
            out.push_str(&claims_html(table));
        }
        if let Some(r) = &self.readings {
            readings_html(&mut out, r)?;
        }
        if !self.scenarios.is_empty() {
            out.push_str("<h2 id=\"scenarios\">Scenarios</h2>\n");
            for s in &self.scenarios {
                let _ = writeln!(out, "<h3>{}</h3>", escape(&s.name));
                if let Some(note) = &s.note {
                    let _ = writeln!(out, "<p>{}</p>", escape(note));
                }
                let _ = writeln!(out, "<pre>{}</pre>", escape(&s.text));
            }
        }
        out.push_str("</body>\n</html>\n");
        Ok(out)
    }
}

/// One `<figure>`: the SVG inlined or an `<img>` with the caption as alt
/// text, then the caption.
fn figure_html(out: &mut String, f: &PageFigure) -> Result<()> {
    let _ = writeln!(out, "<figure id=\"{}\">", escape(&f.id));
    match &f.embed {
        Embed::Inline(svg) => {
            out.push_str(strip_prologue(svg));
            out.push('\n');
        }
        Embed::File(path) => {
            if !is_relative(path) {
                return Err(ReportError::Inconsistent {
                    what: format!("figure `{}`: `{path}` is not a relative path beside the page", f.id),
                });
            }
            let _ = writeln!(out, "<img src=\"{}\" alt=\"{}\"/>", escape(path), escape(&f.caption));
        }
    }
    let _ = writeln!(out, "<figcaption>{}</figcaption>\n</figure>", escape(&f.caption));
    Ok(())
}
