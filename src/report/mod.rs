//! The study report: a small document model (sections of paragraphs, numbered equations,
//! tables, figures and listings) rendered as one self-contained HTML page and as Markdown.
//!
//! The HTML has no external resources: the style sheet is inline, figures are linked by
//! relative path (SVG), and a short inline script checks on load that every image decoded
//! and that no script error occurred, writing the verdict into `#vdyn-check` (what the
//! browser check in `tests/browser_check.sh` reads).

use serde::Serialize;

/// A block of a section.
#[derive(Clone, Debug, Serialize)]
pub enum Block {
    /// A paragraph (plain text; `**x**` is not interpreted).
    Para(String),
    /// A numbered equation (plain-text mathematics).
    Eq(String),
    /// A table: caption, header, rows.
    Table(String, Vec<String>, Vec<Vec<String>>),
    /// A figure: relative path of the SVG, caption.
    Figure(String, String),
    /// Preformatted text (listings, command output).
    Pre(String),
}

/// A section, e.g. "1a".
#[derive(Clone, Debug, Serialize)]
pub struct Section {
    /// Identifier ("1a" … "3d").
    pub id: String,
    /// Title.
    pub title: String,
    /// Content.
    pub blocks: Vec<Block>,
}

impl Section {
    /// A new section.
    pub fn new(id: &str, title: &str) -> Self {
        Section {
            id: id.into(),
            title: title.into(),
            blocks: Vec::new(),
        }
    }
    /// Adds a paragraph.
    pub fn p(&mut self, s: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Para(s.into()));
        self
    }
    /// Adds an equation.
    pub fn eq(&mut self, s: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Eq(s.into()));
        self
    }
    /// Adds a table.
    pub fn table(&mut self, caption: &str, header: &[&str], rows: Vec<Vec<String>>) -> &mut Self {
        self.blocks.push(Block::Table(
            caption.into(),
            header.iter().map(|h| h.to_string()).collect(),
            rows,
        ));
        self
    }
    /// Adds a figure.
    pub fn fig(&mut self, path: &str, caption: &str) -> &mut Self {
        self.blocks.push(Block::Figure(path.into(), caption.into()));
        self
    }
    /// Adds preformatted text.
    pub fn pre(&mut self, s: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Pre(s.into()));
        self
    }
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Document {
    /// Title.
    pub title: String,
    /// Paragraphs before the first section.
    pub intro: Vec<String>,
    /// Sections in order.
    pub sections: Vec<Section>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:DejaVu Sans,Arial,sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.7em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:right}\
th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}caption{caption-side:top;text-align:left;font-weight:bold;padding:.3em 0}\
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\
.eq{display:flex;justify-content:space-between;font-family:DejaVu Sans Mono,monospace;background:#fafafa;padding:.4em .8em;margin:.5em 0}\
pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:.85em}nav a{margin-right:.6em}#vdyn-check{display:none}";

const CHECK: &str = "<script>\nwindow.vdynErrors=[];window.addEventListener('error',function(e){window.vdynErrors.push(String(e.message||e))});\nwindow.addEventListener('load',function(){var imgs=document.images,bad=[];for(var i=0;i<imgs.length;i++){if(!imgs[i].complete||imgs[i].naturalWidth===0){bad.push(imgs[i].getAttribute('src'))}}\nvar c=document.getElementById('vdyn-check');c.textContent=(bad.length===0&&window.vdynErrors.length===0?'VDYN-CHECK-OK':'VDYN-CHECK-FAIL')+' images='+imgs.length+' broken='+bad.join(',')+' errors='+window.vdynErrors.join('|');});\n</script>";

impl Document {
    /// Renders the HTML page.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>");
        h.push_str(&esc(&self.title));
        h.push_str("</title><style>");
        h.push_str(STYLE);
        h.push_str("</style>");
        h.push_str(CHECK);
        h.push_str("</head><body>\n<h1>");
        h.push_str(&esc(&self.title));
        h.push_str("</h1>\n");
        for p in &self.intro {
            h.push_str(&format!("<p>{}</p>\n", esc(p)));
        }
        h.push_str("<nav>");
        for s in &self.sections {
            h.push_str(&format!("<a href=\"#s{}\">{}</a>", s.id, s.id));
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
                    Block::Para(p) => h.push_str(&format!("<p>{}</p>\n", esc(p))),
                    Block::Eq(e) => {
                        eq += 1;
                        h.push_str(&format!(
                            "<div class=\"eq\"><span>{}</span><span>({eq})</span></div>\n",
                            esc(e)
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
                    Block::Figure(p, c) => h.push_str(&format!(
                        "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
                        esc(p),
                        esc(c),
                        esc(c)
                    )),
                    Block::Pre(t) => h.push_str(&format!("<pre>{}</pre>\n", esc(t))),
                }
            }
            h.push_str("</section>\n");
        }
        h.push_str("<div id=\"vdyn-check\">pending</div>\n</body></html>\n");
        h
    }

    /// Renders the Markdown version (images linked by the same relative paths).
    pub fn to_markdown(&self) -> String {
        let mut m = format!("# {}\n\n", self.title);
        for p in &self.intro {
            m.push_str(&format!("{p}\n\n"));
        }
        let mut eq = 0;
        for s in &self.sections {
            m.push_str(&format!("## {} {}\n\n", s.id, s.title));
            for b in &s.blocks {
                match b {
                    Block::Para(p) => m.push_str(&format!("{p}\n\n")),
                    Block::Eq(e) => {
                        eq += 1;
                        m.push_str(&format!("    {e}        ({eq})\n\n"));
                    }
                    Block::Table(c, head, rows) => {
                        m.push_str(&format!(
                            "**{c}**\n\n| {} |\n|{}|\n",
                            head.join(" | "),
                            head.iter().map(|_| "---").collect::<Vec<_>>().join("|")
                        ));
                        for r in rows {
                            m.push_str(&format!("| {} |\n", r.join(" | ")));
                        }
                        m.push('\n');
                    }
                    Block::Figure(p, c) => m.push_str(&format!("![{c}]({p})\n\n*{c}*\n\n")),
                    Block::Pre(t) => m.push_str(&format!("```\n{t}\n```\n\n")),
                }
            }
        }
        m
    }
}
