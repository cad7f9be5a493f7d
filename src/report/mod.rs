//! The HTML report: one self-contained page (inline CSS and SVG, no JavaScript, no network)
//! that opens from the file system.
//!
//! Plain data in ([`Report`]: strings already formatted with their units, and
//! [`crate::plots::Figure`]s), a `String` out; the output layer (`output::pictures`) writes it. Every
//! string interpolated into the page is HTML-escaped ([`escape`]); figure SVGs are embedded
//! as markup after a check that they are a single `<svg>` element without scripts
//! ([`embeddable_svg`]).
//!
//! Sections, in order: the study's inputs, the best sets, the Pareto plot, each drive's
//! checks with their margins, the other figures, and — for the paper study — the paper's
//! values beside ours.

use std::fmt::Write as _;

use crate::plots::Figure;

/// A plain table: a header row and rows of already formatted cells.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column headings (with units).
    pub headers: Vec<String>,
    /// Rows; a row shorter than the header is padded with empty cells.
    pub rows: Vec<Vec<String>>,
}

/// One check of one drive (e.g. "continuous torque ≥ RMS torque").
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// What is checked.
    pub check: String,
    /// What the drive needs, with unit.
    pub required: String,
    /// What the motor offers, with unit.
    pub available: String,
    /// The margin, with unit or percent.
    pub margin: String,
    /// Whether the check passes.
    pub passed: bool,
    /// The assumed or derived catalog values the check rests on (empty: all read off a
    /// source).
    pub assumed: String,
}

/// The checks of one drive's chosen motor.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveChecks {
    /// Drive name ("traction", "fan", "hydraulic").
    pub drive: String,
    /// Chosen motor.
    pub motor: String,
    /// The checks.
    pub rows: Vec<CheckRow>,
}

/// One value of the paper beside ours.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperRow {
    /// Quantity, with unit.
    pub key: String,
    /// The paper's value.
    pub paper: String,
    /// Our value.
    pub computed: String,
    /// Their difference (absolute or relative, as formatted by the caller).
    pub difference: String,
    /// Whether they agree within the stated tolerance.
    pub agrees: bool,
}

/// Everything on the report page.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Report {
    /// Page title (the study name).
    pub title: String,
    /// One-line description under the title.
    pub description: String,
    /// The study's inputs, key and value.
    pub inputs: Vec<(String, String)>,
    /// The best sets.
    pub best_sets: Table,
    /// The Pareto plot, if any.
    pub pareto: Option<Figure>,
    /// The duty: each load case and the shift's route with its energy per phase, as titled
    /// tables.
    pub duty: Vec<(String, Table)>,
    /// Each drive's checks.
    pub checks: Vec<DriveChecks>,
    /// The other figures, in order.
    pub figures: Vec<Figure>,
    /// For the paper study: the paper's values beside ours.
    pub paper: Option<Vec<PaperRow>>,
    /// Footer text (e.g. the program version and run time).
    pub footer: String,
}

/// HTML-escapes text for element content and quoted attribute values: `& < > " '`.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// An id safe for an HTML `id` attribute and a URL fragment: ASCII letters, digits, `-`, `_`
/// kept, everything else `-`.
fn anchor(id: &str) -> String {
    let a: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if a.is_empty() { "figure".into() } else { a }
}

/// The SVG markup to embed, or `None` when it is not a single `<svg>…</svg>` element (an XML
/// declaration before it is dropped) or contains `<script`, `<foreignObject`, an event
/// handler attribute (`on…=`) or a `javascript:` URL.
pub fn embeddable_svg(svg: &str) -> Option<&str> {
    let mut s = svg.trim();
    if s.starts_with("<?xml") {
        s = s[s.find("?>")? + 2..].trim_start();
    }
    if !(s.starts_with("<svg") && s.ends_with("</svg>")) {
        return None;
    }
    let lower = s.to_ascii_lowercase();
    if lower.contains("<script")
        || lower.contains("<foreignobject")
        || lower.contains("javascript:")
    {
        return None;
    }
    // Event handlers: an attribute name starting with "on" after whitespace.
    let b = lower.as_bytes();
    for i in 0..b.len().saturating_sub(3) {
        if b[i].is_ascii_whitespace() && b[i + 1] == b'o' && b[i + 2] == b'n' {
            let rest = &lower[i + 3..];
            let name_len = rest.bytes().take_while(|c| c.is_ascii_alphabetic()).count();
            if name_len > 0 && rest[name_len..].trim_start().starts_with('=') {
                // Only inside a tag: the last '<' before i must be after the last '>'.
                let before = &lower[..i];
                if before.rfind('<') > before.rfind('>') {
                    return None;
                }
            }
        }
    }
    Some(s)
}

const CSS: &str = r#"
:root { --ink: #1d2430; --muted: #5b6472; --line: #d9dde3; --band: #f4f6f8; --ok: #1b7f3b; --bad: #b42318; --accent: #0072b2; }
* { box-sizing: border-box; }
body { margin: 0; font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: var(--ink); background: #fff; line-height: 1.45; }
header { background: #16324f; color: #fff; padding: 22px 32px 18px; }
header h1 { margin: 0 0 4px; font-size: 26px; }
header p { margin: 0; color: #c9d6e3; }
nav { padding: 10px 32px; border-bottom: 1px solid var(--line); background: var(--band); font-size: 14px; }
nav a { color: var(--accent); margin-right: 16px; text-decoration: none; }
main { max-width: 1760px; margin: 0 auto; padding: 8px 32px 40px; }
section > table, section > h3 { max-width: 1180px; }
section { margin-top: 28px; }
h2 { font-size: 20px; border-bottom: 2px solid var(--line); padding-bottom: 4px; }
h3 { font-size: 16px; margin: 18px 0 6px; }
table { border-collapse: collapse; width: 100%; font-size: 14px; margin: 6px 0 12px; }
th, td { text-align: left; padding: 5px 10px; border-bottom: 1px solid var(--line); vertical-align: top; }
th { background: var(--band); font-weight: 600; }
tbody tr:nth-child(even) { background: #fafbfc; }
td.num { font-variant-numeric: tabular-nums; }
table.kv { width: auto; min-width: 50%; }
table.kv th { width: 18em; }
.pass { color: var(--ok); font-weight: 600; }
.fail { color: var(--bad); font-weight: 600; }
.empty { color: var(--muted); font-style: italic; }
.figures { display: grid; grid-template-columns: repeat(auto-fill, minmax(780px, 1fr)); gap: 18px; justify-items: start; }
figure { margin: 0; border: 1px solid var(--line); border-radius: 6px; padding: 8px; background: #fff; width: 100%; max-width: 880px; }
figure svg { display: block; width: 100%; height: auto; }
figcaption { font-size: 13px; color: var(--muted); padding: 4px 4px 0; }
footer { color: var(--muted); font-size: 12px; border-top: 1px solid var(--line); margin-top: 36px; padding-top: 10px; }
@media (max-width: 860px) { .figures { grid-template-columns: 1fr; } main { padding: 8px 12px 32px; } }
@media print { nav { display: none; } .figures { display: block; } figure { break-inside: avoid; margin-bottom: 12px; } }
"#;

fn status(passed: bool, yes: &str, no: &str) -> String {
    if passed {
        format!("<span class=\"pass\">✔ {}</span>", escape(yes))
    } else {
        format!("<span class=\"fail\">✘ {}</span>", escape(no))
    }
}

fn table(out: &mut String, t: &Table) {
    if t.headers.is_empty() && t.rows.is_empty() {
        out.push_str("<p class=\"empty\">None.</p>\n");
        return;
    }
    let width = t
        .rows
        .iter()
        .map(Vec::len)
        .max()
        .unwrap_or(0)
        .max(t.headers.len());
    out.push_str("<table>\n<thead><tr>");
    for i in 0..width {
        let h = t.headers.get(i).map_or("", String::as_str);
        let _ = write!(out, "<th>{}</th>", escape(h));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    if t.rows.is_empty() {
        let _ = writeln!(
            out,
            "<tr><td colspan=\"{width}\" class=\"empty\">No rows.</td></tr>"
        );
    }
    for row in &t.rows {
        out.push_str("<tr>");
        for i in 0..width {
            let c = row.get(i).map_or("", String::as_str);
            let _ = write!(out, "<td>{}</td>", escape(c));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

fn figure(out: &mut String, f: &Figure) {
    let id = anchor(&f.id);
    let _ = writeln!(out, "<figure id=\"fig-{id}\">");
    match embeddable_svg(&f.svg) {
        Some(svg) => {
            out.push_str(svg);
            out.push('\n');
        }
        None => {
            out.push_str("<p class=\"fail\">This figure's SVG could not be embedded.</p>\n");
        }
    }
    let _ = writeln!(
        out,
        "<figcaption>{}</figcaption>\n</figure>",
        escape(&f.title)
    );
}

/// The whole report page as one self-contained HTML document.
pub fn html(report: &Report) -> String {
    let mut o = String::with_capacity(
        64 * 1024 + report.figures.iter().map(|f| f.svg.len()).sum::<usize>(),
    );
    head_and_nav(&mut o, report);
    inputs_section(&mut o, report);

    o.push_str("<section id=\"best\"><h2>Best sets</h2>\n");
    table(&mut o, &report.best_sets);
    o.push_str("</section>\n");

    if let Some(p) = &report.pareto {
        o.push_str("<section id=\"pareto\"><h2>Pareto front</h2>\n<div class=\"figures\">\n");
        figure(&mut o, p);
        o.push_str("</div>\n</section>\n");
    }

    duty_section(&mut o, &report.duty);
    checks_section(&mut o, &report.checks);
    figures_section(&mut o, &report.figures);
    if let Some(rows) = &report.paper {
        paper_section(&mut o, rows);
    }

    let _ = writeln!(
        o,
        "<footer>{}</footer>\n</main>\n</body>\n</html>",
        escape(if report.footer.is_empty() {
            "Generated by motorsizer."
        } else {
            &report.footer
        })
    );
    o
}

/// The document head (title, CSS), the page header and the navigation bar.
fn head_and_nav(o: &mut String, report: &Report) {
    let title = if report.title.trim().is_empty() {
        "motorsizer report"
    } else {
        report.title.as_str()
    };
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{} — motorsizer report</title>\n<style>{CSS}</style>\n</head>\n<body>\n",
        escape(title)
    );
    let _ = writeln!(
        o,
        "<header><h1>{}</h1><p>{}</p></header>",
        escape(title),
        escape(&report.description)
    );
    o.push_str("<nav><a href=\"#inputs\">Inputs</a><a href=\"#best\">Best sets</a>");
    if report.pareto.is_some() {
        o.push_str("<a href=\"#pareto\">Pareto front</a>");
    }
    if !report.duty.is_empty() {
        o.push_str("<a href=\"#duty\">Duty</a>");
    }
    o.push_str("<a href=\"#checks\">Drive checks</a><a href=\"#figures\">Figures</a>");
    if report.paper.is_some() {
        o.push_str("<a href=\"#paper\">Paper vs computed</a>");
    }
    o.push_str("</nav>\n<main>\n");
}

/// The study inputs as a key–value table.
fn inputs_section(o: &mut String, report: &Report) {
    o.push_str("<section id=\"inputs\"><h2>Study inputs</h2>\n");
    if report.inputs.is_empty() {
        o.push_str("<p class=\"empty\">None.</p>\n");
    } else {
        o.push_str("<table class=\"kv\"><tbody>\n");
        for (k, v) in &report.inputs {
            let _ = writeln!(o, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(v));
        }
        o.push_str("</tbody></table>\n");
    }
    o.push_str("</section>\n");
}

/// Each drive's checks with their margins and verdicts.
fn duty_section(o: &mut String, duty: &[(String, Table)]) {
    if duty.is_empty() {
        return;
    }
    o.push_str("<section id=\"duty\"><h2>Duty: load cases and the shift</h2>\n");
    for (title, t) in duty {
        let _ = writeln!(o, "<h3>{}</h3>", escape(title));
        table(o, t);
    }
    o.push_str("</section>\n");
}

fn checks_section(o: &mut String, checks: &[DriveChecks]) {
    o.push_str("<section id=\"checks\"><h2>Drive checks</h2>\n");
    if checks.is_empty() {
        o.push_str("<p class=\"empty\">None.</p>\n");
    }
    for d in checks {
        let all = d.rows.iter().all(|r| r.passed);
        let _ = writeln!(
            o,
            "<h3>{} — {} {}</h3>",
            escape(&d.drive),
            escape(&d.motor),
            status(all, "all checks pass", "a check fails")
        );
        o.push_str(
            "<table>\n<thead><tr><th>check</th><th>required</th><th>available</th>\
             <th>margin</th><th>result</th><th>rests on assumed values</th></tr></thead>\n<tbody>\n",
        );
        for r in &d.rows {
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>",
                escape(&r.check),
                escape(&r.required),
                escape(&r.available),
                escape(&r.margin),
                status(r.passed, "pass", "fail"),
                escape(&r.assumed)
            );
        }
        o.push_str("</tbody>\n</table>\n");
    }
    o.push_str("</section>\n");
}

/// The other figures.
fn figures_section(o: &mut String, figures: &[Figure]) {
    o.push_str("<section id=\"figures\"><h2>Figures</h2>\n");
    if figures.is_empty() {
        o.push_str("<p class=\"empty\">None.</p>\n");
    } else {
        o.push_str("<div class=\"figures\">\n");
        for f in figures {
            figure(o, f);
        }
        o.push_str("</div>\n");
    }
    o.push_str("</section>\n");
}

/// The paper's values beside ours.
fn paper_section(o: &mut String, rows: &[PaperRow]) {
    o.push_str("<section id=\"paper\"><h2>The paper's values beside ours</h2>\n");
    o.push_str(
        "<table>\n<thead><tr><th>quantity</th><th>paper</th><th>computed</th>\
         <th>difference</th><th>agrees</th></tr></thead>\n<tbody>\n",
    );
    for r in rows {
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
             <td class=\"num\">{}</td><td>{}</td></tr>",
            escape(&r.key),
            escape(&r.paper),
            escape(&r.computed),
            escape(&r.difference),
            status(r.agrees, "yes", "no")
        );
    }
    o.push_str("</tbody>\n</table>\n</section>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_the_five_characters() {
        assert_eq!(
            escape(r#"<a href="x">&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
        assert_eq!(escape("N·m ≥ 250"), "N·m ≥ 250");
    }

    #[test]
    fn embeddable_svg_rejects_scripts_and_handlers() {
        assert!(embeddable_svg("<svg width=\"1\"></svg>").is_some());
        assert!(embeddable_svg("<?xml version=\"1.0\"?>\n<svg></svg>").is_some());
        assert!(embeddable_svg("<svg><script>alert(1)</script></svg>").is_none());
        assert!(embeddable_svg("<svg><rect onload = \"x()\"/></svg>").is_none());
        assert!(embeddable_svg("<svg><a href=\"javascript:x\"/></svg>").is_none());
        assert!(embeddable_svg("<div></div>").is_none());
        // Text mentioning "on=" outside a tag is fine.
        assert!(embeddable_svg("<svg><text>a on= b</text></svg>").is_some());
    }

    #[test]
    fn html_escapes_every_string_and_refuses_bad_svg() {
        let evil = "<img src=x onerror=alert(1)> & \"'";
        let r = Report {
            title: evil.into(),
            description: evil.into(),
            inputs: vec![(evil.into(), evil.into())],
            best_sets: Table {
                headers: vec![evil.into()],
                rows: vec![vec![evil.into(), evil.into()]],
            },
            pareto: None,
            duty: vec![(
                evil.into(),
                Table {
                    headers: vec![evil.into()],
                    rows: vec![vec![evil.into()]],
                },
            )],
            checks: vec![DriveChecks {
                drive: evil.into(),
                motor: evil.into(),
                rows: vec![CheckRow {
                    assumed: String::new(),
                    check: evil.into(),
                    required: evil.into(),
                    available: evil.into(),
                    margin: evil.into(),
                    passed: false,
                }],
            }],
            figures: vec![
                Figure {
                    id: "ok".into(),
                    title: evil.into(),
                    svg: "<svg width=\"10\" height=\"10\"></svg>".into(),
                },
                Figure {
                    id: "bad\"id".into(),
                    title: "bad".into(),
                    svg: "<svg><script>alert(1)</script></svg>".into(),
                },
            ],
            paper: Some(vec![PaperRow {
                key: evil.into(),
                paper: evil.into(),
                computed: evil.into(),
                difference: evil.into(),
                agrees: true,
            }]),
            footer: evil.into(),
        };
        let page = html(&r);
        assert!(!page.contains("<img"), "unescaped text");
        assert!(!page.contains("<script"), "script embedded");
        let escaped = "&lt;img src=x onerror=alert(1)&gt; &amp; &quot;&#39;";
        // title ×2, description, input key and value, header, 2 cells, drive, motor, check
        // row ×4, duty title, header and cell, figure title, paper row ×4, footer.
        assert_eq!(page.matches(escaped).count(), 23);
        assert!(page.contains("<svg width=\"10\" height=\"10\"></svg>"));
        assert!(page.contains("id=\"fig-bad-id\""));
        assert!(page.contains("could not be embedded"));
    }

    #[test]
    fn anchors_are_safe() {
        assert_eq!(anchor("fig 1\"><x"), "fig-1---x");
        assert_eq!(anchor(""), "figure");
    }
}
