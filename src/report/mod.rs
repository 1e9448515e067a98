//! The study report: the typed results of the whole study rendered into a small document
//! model ([`document`]: sections of paragraphs, numbered equations, tables, figures and
//! listings), written as one self-contained HTML page and as Markdown, with every conclusion
//! chosen from the numbers. The content follows the exercise: `part1/` (the half car),
//! `part2/` (the single-track model, one file per item), `part3/` (the brush tyre);
//! `pages` puts them together, `text` formats the numbers.
//!
//! The HTML has no external resources: the style sheet is inline and every figure is inline
//! SVG, so the page can be mailed or archived and can never disagree with its own text. A
//! short inline script checks on load that every figure has a size, that every equation is
//! MathML (converted from its LaTeX by latex2mathml, which Chromium renders natively) with a
//! size, that no other file was requested and that no script error occurred, writing the verdict into `#vdyn-check`
//! (what the browser check in `tests/browser_check.sh` reads). The Markdown links its
//! figures as `figures/<stem>.svg`, files that only the report writes.

pub mod document;
mod pages;
pub mod part1;
pub mod part2;
pub mod part3;
/// The report's number formatting, shared with the CLI's sentences.
pub mod text;

pub use document::{mathml, md_escape, Block, Document, Equation, FigureBlock, Section, SortTable};
pub use pages::{case_document, document};
pub use part2::Part2;
pub use part3::brush_listing;

use serde::Serialize;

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

/// The whole `vdyn report`: the study of `folder` with its fit files
/// ([`report`](crate::study::all::report)), rendered into `dir` ([`write`]; in a campaign,
/// from [`CASE_PAGES_FROM`](crate::study::all::CASE_PAGES_FROM) cases on, also
/// `cases/<case>.html`, `.md`, `.json` and their figures, case by case).
pub fn run(
    folder: &crate::study::Folder,
    o: &crate::study::all::StudyOptions,
    dir: &std::path::Path,
    png: bool,
    stage: crate::study::all::Stage,
) -> crate::error::Result<Written> {
    let page = |c: &crate::study::all::CaseReport| write_case_page(c, o, dir, png);
    let study = crate::study::all::report(folder, o, stage, &page)?;
    let t = std::time::Instant::now();
    let mut w = write(&study, dir, png)?;
    if study.case_pages {
        w.case_pages = study.rows.len();
    }
    stage("report written", t.elapsed());
    Ok(w)
}

/// Writes the page of one case: `cases/<case>.html` (self-contained), `cases/<case>.md`
/// with its figures in `cases/figures/`, and `cases/<case>.json` (the case's results).
fn write_case_page(
    r: &crate::study::all::CaseReport,
    o: &crate::study::all::StudyOptions,
    dir: &std::path::Path,
    png: bool,
) -> crate::error::Result<()> {
    use crate::io::atomic;
    let c = r.case;
    let case = &c.cornering.case;
    crate::io::names::check("case", "name", case)?;
    let doc = case_document(c, &r.eigen, o, r.provenance)?;
    let cdir = dir.join("cases");
    let figdir = cdir.join("figures");
    let figs = doc.figures();
    check_stems(&figs)?;
    write_figures(&figs, &figdir, png)?;
    atomic::write_fast_str(&cdir.join(format!("{case}.html")), &doc.to_html())?;
    atomic::write_fast_str(&cdir.join(format!("{case}.md")), &doc.to_markdown())?;
    let json = serde_json::to_string_pretty(c)
        .map_err(|e| crate::error::Error::Internal(format!("{case}.json: {e}")))?;
    atomic::write_fast_str(&cdir.join(format!("{case}.json")), &format!("{json}\n"))?;
    Ok(())
}

/// Refuses a figure whose stem is not a safe file name, before anything is written.
fn check_stems(figs: &[&FigureBlock]) -> crate::error::Result<()> {
    for f in figs {
        crate::io::names::check("figure", "stem", &f.stem)?;
    }
    Ok(())
}

/// Writes each figure's SVG (and PNG on request) as `<stem>.svg` into `figdir`, atomically
/// but without fsync: only the fit files and the three documents are made durable.
fn write_figures(
    figs: &[&FigureBlock],
    figdir: &std::path::Path,
    png: bool,
) -> crate::error::Result<()> {
    use crate::io::atomic;
    for f in figs {
        atomic::write_fast_str(&figdir.join(format!("{}.svg", f.stem)), &f.svg)?;
        if png {
            atomic::write_fast(&figdir.join(format!("{}.png", f.stem)), &f.figure.to_png()?)?;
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
    let doc = document(study)?;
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
