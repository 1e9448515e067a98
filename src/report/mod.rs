//! The study report: a small document model (sections of paragraphs, numbered equations,
//! tables, figures and listings) rendered as one self-contained HTML page and as Markdown,
//! and [`build`], which renders the typed results of the whole study into it with every
//! conclusion chosen from the numbers.
//!
//! The HTML has no external resources: the style sheet is inline and every figure is inline
//! SVG, so the page can be mailed or archived and can never disagree with its own text. A
//! short inline script checks on load that every figure has a size, that every equation is
//! MathML (converted from its LaTeX by latex2mathml, which Chromium renders natively) with a
//! size, that no other file was requested and that no script error occurred, writing the verdict into `#vdyn-check`
//! (what the browser check in `tests/browser_check.sh` reads). The Markdown links its
//! figures as `figures/<stem>.svg`, files that only the report writes.

pub mod build;

use serde::Serialize;

/// A numbered equation in two forms.
#[derive(Clone, Debug, Serialize)]
pub struct Equation {
    /// Plain-text mathematics (report.md; the fallback where the LaTeX does not convert).
    pub text: String,
    /// LaTeX source of the same equation.
    pub tex: String,
}

/// The MathML of a LaTeX equation (display style), or None when latex2mathml cannot
/// convert it.
pub fn mathml(tex: &str) -> Option<String> {
    latex2mathml::latex_to_mathml(tex, latex2mathml::DisplayStyle::Block).ok()
}

/// A block of a section.
#[derive(Clone, Debug, Serialize)]
pub enum Block {
    /// A paragraph (plain text; `**x**` is not interpreted).
    Para(String),
    /// A numbered equation: plain text (report.md) and LaTeX, rendered to MathML in
    /// index.html.
    Eq(Equation),
    /// A table: caption, header, rows.
    Table(String, Vec<String>, Vec<Vec<String>>),
    /// A figure: file stem, caption and the SVG text.
    Figure(FigureBlock),
    /// Preformatted text (listings, command output).
    Pre(String),
    /// A table the reader can sort by clicking a column header.
    Sortable(SortTable),
}

/// A sortable table: like [`Block::Table`], with an optional link per row on its first cell.
#[derive(Clone, Debug, Serialize)]
pub struct SortTable {
    /// Caption.
    pub caption: String,
    /// Column headers.
    pub head: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
    /// Per row: the page its first cell links to (relative), or None.
    pub links: Vec<Option<String>>,
}

/// A figure of the report.
#[derive(Clone, Debug, Serialize)]
pub struct FigureBlock {
    /// File stem (`fig_2c_steer_loaded`).
    pub stem: String,
    /// Caption ("Figure 2c.1 (loaded): ...").
    pub caption: String,
    /// The SVG document.
    #[serde(skip)]
    pub svg: String,
    /// The figure itself (for PNG on request).
    #[serde(skip)]
    pub figure: crate::plot::Figure,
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
    /// Adds an equation: its plain text and its LaTeX.
    pub fn eq(&mut self, text: impl Into<String>, tex: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Eq(Equation {
            text: text.into(),
            tex: tex.into(),
        }));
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
    pub fn fig(&mut self, f: FigureBlock) -> &mut Self {
        self.blocks.push(Block::Figure(f));
        self
    }
    /// Adds a sortable table.
    pub fn sortable(&mut self, t: SortTable) -> &mut Self {
        self.blocks.push(Block::Sortable(t));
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

/// `text` between backticks as `<code>` (after escaping), as Markdown shows it; an unpaired
/// backtick stays as it is.
fn code_spans(s: &str) -> String {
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

const STYLE: &str = "body{font-family:DejaVu Sans,Arial,sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.7em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:right}\
th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}caption{caption-side:top;text-align:left;font-weight:bold;padding:.3em 0}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\
.eq{display:flex;justify-content:space-between;font-family:DejaVu Sans Mono,monospace;background:#fafafa;padding:.4em .8em;margin:.5em 0}\
pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:.85em}nav a{display:inline-block;margin:0 .8em .2em 0}#vdyn-check{display:none}table.sortable th{cursor:pointer}table.sortable th:after{content:\" \\2195\";color:#999}";

const CHECK: &str = "<script>\nfunction vdynKey(c){var t=c.textContent.trim(),v=parseFloat(t);return isNaN(v)?t:v}\nfunction vdynSort(th){var tr=th.parentNode,i=Array.prototype.indexOf.call(tr.children,th),tb=tr.parentNode.parentNode.tBodies[0],rows=Array.prototype.slice.call(tb.rows),up=th.getAttribute('data-sorted')!=='up';for(var j=0;j<tr.children.length;j++){tr.children[j].removeAttribute('data-sorted')}th.setAttribute('data-sorted',up?'up':'down');rows.sort(function(a,b){var x=vdynKey(a.cells[i]),y=vdynKey(b.cells[i]);var c=(typeof x==='number'&&typeof y==='number')?x-y:String(x).localeCompare(String(y));return up?c:-c});for(var k=0;k<rows.length;k++){tb.appendChild(rows[k])}}\nfunction vdynSortCheck(){var t=document.querySelector('table.sortable');if(!t){return 'none'}var th=t.tHead.rows[0].cells,col=-1;for(var i=1;i<th.length;i++){if(typeof vdynKey(t.tBodies[0].rows[0].cells[i])==='number'){col=i;break}}if(col<0){return 'no-numeric-column'}var ok=true;for(var pass=0;pass<2;pass++){vdynSort(th[col]);var v=Array.prototype.map.call(t.tBodies[0].rows,function(r){return vdynKey(r.cells[col])});for(var k=1;k<v.length;k++){if(pass===0?v[k]<v[k-1]:v[k]>v[k-1]){ok=false}}}return ok?'ok':'wrong-order'}\nwindow.vdynErrors=[];window.addEventListener('error',function(e){window.vdynErrors.push(String(e.message||e))});\nwindow.addEventListener('load',function(){var figs=document.querySelectorAll('figure svg'),bad=[];for(var i=0;i<figs.length;i++){var r=figs[i].getBoundingClientRect();if(!(r.width>0&&r.height>0)){bad.push(i)}}\nvar ext=(window.performance&&performance.getEntriesByType)?performance.getEntriesByType('resource').map(function(e){return e.name}):[];var imgs=document.images.length;\nvar eqs=document.querySelectorAll('.eq'),maths=document.querySelectorAll('.eq math'),flat=[];for(var j=0;j<maths.length;j++){var q=maths[j].getBoundingClientRect();if(!(q.width>0&&q.height>0)){flat.push(j)}}\nvar sorted=vdynSortCheck();var ok=(sorted==='ok'||sorted==='none')&&bad.length===0&&ext.length===0&&imgs===0&&window.vdynErrors.length===0&&figs.length>0&&maths.length===eqs.length&&flat.length===0;var c=document.getElementById('vdyn-check');c.textContent=(ok?'VDYN-CHECK-OK':'VDYN-CHECK-FAIL')+' figures='+figs.length+' empty='+bad.join(',')+' equations='+eqs.length+' mathml='+maths.length+' zero-size='+flat.join(',')+' sorted='+sorted+' requests='+ext.join(',')+' img='+imgs+' errors='+window.vdynErrors.join('|');});\n</script>";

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
                                esc(x)
                            ));
                        }
                        h.push_str("</tr></thead><tbody>\n");
                        for (r, link) in t.rows.iter().zip(&t.links) {
                            h.push_str("<tr>");
                            for (i, x) in r.iter().enumerate() {
                                match link {
                                    Some(l) if i == 0 => h.push_str(&format!(
                                        "<td><a href=\"{}\">{}</a></td>",
                                        esc(l),
                                        esc(x)
                                    )),
                                    _ => h.push_str(&format!("<td>{}</td>", esc(x))),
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

    /// Every figure of the document, in order.
    pub fn figures(&self) -> Vec<&FigureBlock> {
        self.sections
            .iter()
            .flat_map(|s| s.blocks.iter())
            .filter_map(|b| match b {
                Block::Figure(f) => Some(f),
                _ => None,
            })
            .collect()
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

/// What [`write`] wrote.
#[derive(Clone, Debug, Serialize)]
pub struct Written {
    /// results/index.html.
    pub index: String,
    /// results/report.md.
    pub markdown: String,
    /// results/summary.json.
    pub summary: String,
    /// Figures written for the Markdown (and PNGs on request).
    pub figures: usize,
    /// Section identifiers.
    pub sections: Vec<String>,
    /// Case pages written (`cases/<case>.html`), 0 for a single-page report.
    pub case_pages: usize,
}

/// From this many cases on, each case's part 2 gets a page of its own, written as soon as
/// the case is done, and the study keeps only the case's row of the side-by-side table: the
/// report's memory then stays that of part 1 and the cases in flight, whatever the number
/// of cases (a test campaign), and index.html stays a page a browser opens at once. Below it,
/// one page holds everything.
pub const CASE_PAGES_FROM: usize = 5;

/// The whole `vdyn report`: runs the study on `folder`, writes the fit files of every case,
/// and the report into `dir` ([`write`]; with [`CASE_PAGES_FROM`] cases or more, also
/// `cases/<case>.html`, `.md`, `.json` and their figures, case by case).
pub fn run(
    folder: &crate::study::Folder,
    o: &crate::study::all::StudyOptions,
    dir: &std::path::Path,
    png: bool,
    stage: crate::study::all::Stage,
) -> crate::error::Result<Written> {
    use crate::study::all;
    let (_, cases) = folder.cases(&o.cases, o.cases.is_empty())?;
    if cases.len() < CASE_PAGES_FROM {
        let study = all::run(folder, o, stage)?;
        let t = std::time::Instant::now();
        all::write_fits(folder, &study)?;
        let w = write(&study, dir, png)?;
        stage("report written", t.elapsed());
        return Ok(w);
    }
    let provenance = folder.provenance();
    let sink = |c: &all::CaseStudy| -> crate::error::Result<()> {
        all::write_case_fits(folder, c)?;
        write_case_page(c, o, &provenance, dir, png)
    };
    let study = all::run_streaming(folder, o, stage, Some(&sink))?;
    let t = std::time::Instant::now();
    let mut w = write(&study, dir, png)?;
    w.case_pages = study.rows.len();
    stage("report written", t.elapsed());
    Ok(w)
}

/// Writes the page of one case: `cases/<case>.html` (self-contained), `cases/<case>.md`
/// with its figures in `cases/figures/`, and `cases/<case>.json` (the case's results).
fn write_case_page(
    c: &crate::study::all::CaseStudy,
    o: &crate::study::all::StudyOptions,
    provenance: &crate::study::Provenance,
    dir: &std::path::Path,
    png: bool,
) -> crate::error::Result<()> {
    use crate::io::atomic;
    let case = &c.cornering.case;
    crate::io::names::check("case", "name", case)?;
    let eigen =
        crate::study::dynamics::eigen(std::slice::from_ref(&c.models), &o.eigen_speeds_kmh)?;
    let doc = build::case_document(c, &eigen, o, provenance)?;
    let cdir = dir.join("cases");
    let figdir = cdir.join("figures");
    let figs = doc.figures();
    check_stems(&figs)?;
    write_figures(&figs, &figdir, png)?;
    atomic::write_str(&cdir.join(format!("{case}.html")), &doc.to_html())?;
    atomic::write_str(&cdir.join(format!("{case}.md")), &doc.to_markdown())?;
    let json = serde_json::to_string_pretty(c)
        .map_err(|e| crate::error::Error::Internal(format!("{case}.json: {e}")))?;
    atomic::write_str(&cdir.join(format!("{case}.json")), &format!("{json}\n"))?;
    Ok(())
}

/// Refuses a figure whose stem is not a safe file name, before anything is written.
fn check_stems(figs: &[&FigureBlock]) -> crate::error::Result<()> {
    for f in figs {
        crate::io::names::check("figure", "stem", &f.stem)?;
    }
    Ok(())
}

/// Writes each figure's SVG (and PNG on request) as `<stem>.svg` into `figdir`.
fn write_figures(
    figs: &[&FigureBlock],
    figdir: &std::path::Path,
    png: bool,
) -> crate::error::Result<()> {
    use crate::io::atomic;
    for f in figs {
        atomic::write_str(&figdir.join(format!("{}.svg", f.stem)), &f.svg)?;
        if png {
            atomic::write(&figdir.join(format!("{}.png", f.stem)), &f.figure.to_png()?)?;
        }
    }
    Ok(())
}

/// Renders the study and writes `index.html` (self-contained), `report.md` with its figures
/// in `figures/`, and `summary.json` (the serialised study) into `dir`.
pub fn write(
    study: &crate::study::all::Study,
    dir: &std::path::Path,
    png: bool,
) -> crate::error::Result<Written> {
    use crate::io::atomic;
    let doc = build::document(study)?;
    let figdir = dir.join("figures");
    let figs = doc.figures();
    check_stems(&figs)?;
    let index = dir.join("index.html");
    let md = dir.join("report.md");
    let sj = dir.join("summary.json");
    // Three independent writers: the page, the Markdown with its figure files, the JSON.
    let page = || atomic::write_str(&index, &doc.to_html());
    let markdown = || -> crate::error::Result<()> {
        write_figures(&figs, &figdir, png)?;
        atomic::write_str(&md, &doc.to_markdown())
    };
    let summary = || -> crate::error::Result<()> {
        let json = serde_json::to_string_pretty(study)
            .map_err(|e| crate::error::Error::Internal(format!("summary.json: {e}")))?;
        atomic::write_str(&sj, &format!("{json}\n"))
    };
    if study.options.jobs > 1 {
        let joined = |h: std::thread::ScopedJoinHandle<'_, crate::error::Result<()>>| {
            h.join().unwrap_or_else(|_| {
                Err(crate::error::Error::Internal(
                    "a report writer panicked".into(),
                ))
            })
        };
        std::thread::scope(|sc| {
            let h1 = sc.spawn(page);
            let h2 = sc.spawn(summary);
            let r3 = markdown();
            joined(h1).and(joined(h2)).and(r3)
        })?;
    } else {
        page()?;
        markdown()?;
        summary()?;
    }
    Ok(Written {
        index: index.display().to_string(),
        markdown: md.display().to_string(),
        summary: sj.display().to_string(),
        figures: figs.len(),
        sections: doc.sections.iter().map(|s| s.id.clone()).collect(),
        case_pages: 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_spans_pair_backticks_and_leave_an_odd_one() {
        assert_eq!(
            code_spans("run `vdyn report` now"),
            "run <code>vdyn report</code> now"
        );
        assert_eq!(code_spans("a `b` c `d"), "a <code>b</code> c `d");
        assert_eq!(code_spans("no ticks"), "no ticks");
    }

    #[test]
    fn equations_become_mathml() {
        let m = mathml(r"\frac{r}{\delta_s} = \frac{u}{i_s\,(l + \eta u^2)}").unwrap();
        assert!(
            m.starts_with("<math") && m.contains("<mfrac>") && m.contains("δ"),
            "{m}"
        );
    }
}
