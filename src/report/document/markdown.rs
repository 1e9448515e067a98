//! The Markdown writer: figures linked as `figures/<stem>.svg`, text escaped, listings and
//! equations as code.

use super::{Block, Document};

/// Escapes Markdown's inline syntax in plain text (`|` breaks tables, `*` and `_` make
/// emphasis, `[`, `]`, `<`, `>` and backticks make links, HTML and code).
pub fn md_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        if matches!(
            ch,
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '|' | '#'
        ) {
            o.push('\\');
        }
        o.push(ch);
    }
    o
}

impl Document {
    /// Renders the Markdown version (figures linked as `figures/<stem>.svg`); text is
    /// escaped, listings and equations are code.
    pub fn to_markdown(&self) -> String {
        let mut m = format!("# {}\n\n", md_escape(&self.title));
        for p in &self.intro {
            m.push_str(&format!("{}\n\n", md_escape(p)));
        }
        let mut eq = 0;
        for s in &self.sections {
            m.push_str(&format!("## {} {}\n\n", s.id, md_escape(&s.title)));
            for b in &s.blocks {
                match b {
                    Block::Para(p) => m.push_str(&format!("{}\n\n", md_escape(p))),
                    Block::Eq(e) => {
                        eq += 1;
                        m.push_str(&format!("    {}        ({eq})\n\n", e.text));
                    }
                    Block::Table(c, head, rows) => {
                        md_table(&mut m, c, head, rows, &vec![None; rows.len()])
                    }
                    Block::Figure(f) => m.push_str(&format!(
                        "![{}](figures/{}.svg)\n\n*{}*\n\n",
                        md_escape(&f.caption),
                        f.stem,
                        md_escape(&f.caption)
                    )),
                    Block::Pre(t) => m.push_str(&format!("```\n{t}\n```\n\n")),
                    Block::Sortable(t) => md_table(&mut m, &t.caption, &t.head, &t.rows, &t.links),
                }
            }
        }
        m
    }
}

/// Appends a Markdown table: bold caption, header, rows; a row's link (to a `.html` page)
/// turns its first cell into a link to the page's Markdown twin.
fn md_table(
    m: &mut String,
    caption: &str,
    head: &[String],
    rows: &[Vec<String>],
    links: &[Option<String>],
) {
    let cells = |r: &[String]| {
        r.iter()
            .map(|x| md_escape(x))
            .collect::<Vec<_>>()
            .join(" | ")
    };
    m.push_str(&format!(
        "**{}**\n\n| {} |\n|{}|\n",
        md_escape(caption),
        cells(head),
        head.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    ));
    for (r, link) in rows.iter().zip(links) {
        match (link, r.split_first()) {
            (Some(l), Some((first, rest))) => m.push_str(&format!(
                "| [{}]({}) | {} |\n",
                md_escape(first),
                l.replace(".html", ".md"),
                cells(rest)
            )),
            _ => m.push_str(&format!("| {} |\n", cells(r))),
        }
    }
    m.push('\n');
}
