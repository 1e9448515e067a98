//! The HTML writer: one self-contained page, the style sheet and the check script inline,
//! every figure inline SVG and every equation MathML.

use super::{mathml, Block, Document};

/// `text` between backticks as `<code>` (after escaping), as Markdown shows it; an unpaired
/// backtick stays as it is.
pub fn code_spans(s: &str) -> String {
    let parts: Vec<&str> = s.split('`').collect();
    if parts.len() < 3 {
        return s.to_string();
    }
    let mut out = String::new();
    let pairs = (parts.len() - 1) / 2 * 2;
    for (i, p) in parts.iter().enumerate() {
        if i > 0 {
            out.push_str(if i > pairs {
                "`"
            } else if i % 2 == 1 {
                "<code>"
            } else {
                "</code>"
            });
        }
        out.push_str(p);
    }
    out
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A sortable table's header cell: the name, and its unit ("C1 [kN/rad]": "[kN/rad]") on a
/// line of its own, so a column is as narrow as its numbers allow.
fn head_cell(x: &str) -> String {
    match x.rfind(" [") {
        Some(i) if x.ends_with(']') => format!(
            "{}<br><span class=\"unit\">{}</span>",
            esc(&x[..i]),
            esc(&x[i + 1..])
        ),
        _ => esc(x),
    }
}

/// Whether a sortable table's cell is a phrase ("characteristic 169 [166, 173]"), which may
/// wrap; a number with its interval, or one word, stays on one line (page.css).
fn words(x: &str) -> bool {
    x.contains(' ')
        && x.split(' ')
            .next()
            .is_some_and(|w| w.chars().any(char::is_alphabetic))
}

/// An escaped phrase with the spaces inside its intervals ("[166.0, 172.8]") non-breaking,
/// so a phrase wraps between its words, never inside an interval.
fn whole_intervals(x: &str) -> String {
    let mut depth = 0usize;
    let mut out = String::with_capacity(x.len());
    for c in x.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
        if c == ' ' && depth > 0 {
            out.push_str("&nbsp;");
        } else {
            out.push(c);
        }
    }
    out
}

/// The page's style sheet, one group of rules per line in the file; the page inlines it as
/// one line ([`style`]).
const STYLE: &str = include_str!("../page.css");

/// The page's script, inlined in `<script>`: the sortable tables (`vdynSort`) and the check
/// on load that writes `VDYN-CHECK-OK` or `VDYN-CHECK-FAIL` with its counts into
/// `#vdyn-check`.
pub const SCRIPT: &str = include_str!("../page.js");

/// The style sheet as the page inlines it: its lines joined into one.
pub fn style() -> String {
    STYLE.lines().collect()
}

impl Document {
    /// Renders the HTML page.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>");
        h.push_str(&esc(&self.title));
        h.push_str("</title><style>");
        h.push_str(&style());
        h.push_str("</style>");
        h.push_str("<script>\n");
        h.push_str(SCRIPT);
        h.push_str("</script>");
        h.push_str("</head><body>\n<h1>");
        h.push_str(&esc(&self.title));
        h.push_str("</h1>\n");
        for p in &self.intro {
            h.push_str(&format!("<p>{}</p>\n", code_spans(&esc(p))));
        }
        h.push_str("<nav>");
        for s in &self.sections {
            h.push_str(&format!(
                "<a href=\"#s{}\">{} {}</a>",
                s.id,
                s.id,
                esc(&s.title)
            ));
        }
        h.push_str("</nav>\n");
        let mut eq = 0;
        for s in &self.sections {
            h.push_str(&format!(
                "<section id=\"s{}\"><h2>{} {}</h2>\n",
                s.id,
                s.id,
                esc(&s.title)
            ));
            for b in &s.blocks {
                match b {
                    Block::Para(p) => h.push_str(&format!("<p>{}</p>\n", code_spans(&esc(p)))),
                    Block::Eq(e) => {
                        eq += 1;
                        let body = mathml(&e.tex).unwrap_or_else(|| {
                            format!("<span class=\"eqtext\">{}</span>", esc(&e.text))
                        });
                        h.push_str(&format!(
                            "<div class=\"eq\">{body}<span>({eq})</span></div>\n"
                        ));
                    }
                    Block::Table(c, head, rows) => {
                        h.push_str(&format!("<table><caption>{}</caption><tr>", esc(c)));
                        for x in head {
                            h.push_str(&format!("<th>{}</th>", esc(x)));
                        }
                        h.push_str("</tr>\n");
                        for r in rows {
                            h.push_str("<tr>");
                            for x in r {
                                h.push_str(&format!("<td>{}</td>", esc(x)));
                            }
                            h.push_str("</tr>\n");
                        }
                        h.push_str("</table>\n");
                    }
                    Block::Figure(f) => {
                        let svg = f.svg.find("<svg").map_or("", |i| &f.svg[i..]);
                        h.push_str(&format!(
                            "<figure id=\"{}\" role=\"img\" aria-label=\"{}\">{}<figcaption>{}</figcaption></figure>\n",
                            esc(&f.stem),
                            esc(&f.caption),
                            svg,
                            esc(&f.caption)
                        ))
                    }
                    Block::Pre(t) => h.push_str(&format!("<pre>{}</pre>\n", esc(t))),
                    Block::Sortable(t) => {
                        h.push_str(&format!(
                            "<table class=\"sortable\"><caption>{}</caption><thead><tr>",
                            esc(&t.caption)
                        ));
                        for x in &t.head {
                            h.push_str(&format!(
                                "<th onclick=\"vdynSort(this)\" title=\"sort\">{}</th>",
                                head_cell(x)
                            ));
                        }
                        h.push_str("</tr></thead><tbody>\n");
                        for (j, (r, link)) in t.rows.iter().zip(&t.links).enumerate() {
                            h.push_str("<tr>");
                            for (i, x) in r.iter().enumerate() {
                                // The number a numeric cell sorts by, not its text.
                                let key = t
                                    .values
                                    .get(j)
                                    .and_then(|v| v.get(i).copied().flatten())
                                    .filter(|v| v.is_finite())
                                    .map_or(String::new(), |v| format!(" data-value=\"{v}\""));
                                match link {
                                    Some(l) if i == 0 => h.push_str(&format!(
                                        "<td{key}><a href=\"{}\">{}</a></td>",
                                        esc(l),
                                        esc(x)
                                    )),
                                    _ if words(x) => h.push_str(&format!(
                                        "<td class=\"words\"{key}>{}</td>",
                                        whole_intervals(&esc(x))
                                    )),
                                    _ => h.push_str(&format!("<td{key}>{}</td>", esc(x))),
                                }
                            }
                            h.push_str("</tr>\n");
                        }
                        h.push_str("</tbody></table>\n");
                    }
                }
            }
            h.push_str("</section>\n");
        }
        h.push_str("<div id=\"vdyn-check\">pending</div>\n</body></html>\n");
        h
    }
}
