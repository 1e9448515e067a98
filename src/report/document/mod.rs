//! The report's document model: sections of paragraphs, numbered equations, tables,
//! figures and listings, written as one self-contained HTML page ([`html`]) and as
//! Markdown ([`markdown`]).

pub mod captions;
pub mod html;
mod markdown;

pub use markdown::md_escape;

use crate::error::Result;
use crate::plot::Figure;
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
///
/// Bare delimiters `( ) [ ] |` keep their size, as in LaTeX: MathML's operator dictionary
/// makes them stretchy, so without `stretchy="false"` the parentheses of `x = (v, r)` would
/// grow to the height of a matrix beside them. `\left…\right` and the matrix environments
/// are converted with explicit `stretchy="true"` and still stretch.
pub fn mathml(tex: &str) -> Option<String> {
    let mut m = latex2mathml::latex_to_mathml(tex, latex2mathml::DisplayStyle::Block).ok()?;
    for d in ["(", ")", "[", "]", "|"] {
        m = m.replace(
            &format!("<mo>{d}</mo>"),
            &format!("<mo stretchy=\"false\">{d}</mo>"),
        );
    }
    Some(m)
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
    /// Per row and cell: the number the column sorts by (the page's `data-value`), or None
    /// to sort by the cell's text; a row shorter than its cells sorts the rest by text.
    pub values: Vec<Vec<Option<f64>>>,
}

/// A figure of the report.
#[derive(Clone, Debug, Serialize)]
pub struct FigureBlock {
    /// File stem (`fig_2c_steer_loaded`).
    pub stem: String,
    /// Caption: the figure's number and how to read it (`captions`), not its title.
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

impl Document {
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

/// Adds a figure with its caption; its SVG is rendered by [`render_figures`] once every
/// section is built. A figure without a caption in `captions` is an error.
pub fn fig(sec: &mut Section, figure: Figure) -> Result<()> {
    sec.fig(FigureBlock {
        stem: figure.stem.clone(),
        caption: captions::caption(&figure)?,
        svg: String::new(),
        figure,
    });
    Ok(())
}

/// Renders the SVG of every figure of `doc` on `jobs` threads, each taking the next figure
/// in order. Each SVG is a pure function of its figure, so the page does not depend on
/// the number of threads.
pub fn render_figures(doc: &mut Document, jobs: usize) -> Result<()> {
    let mut figs: Vec<&mut FigureBlock> = doc
        .sections
        .iter_mut()
        .flat_map(|s| s.blocks.iter_mut())
        .filter_map(|b| match b {
            Block::Figure(f) => Some(f),
            _ => None,
        })
        .collect();
    let svgs = {
        let shared: Vec<&FigureBlock> = figs.iter().map(|f| &**f).collect();
        crate::parallel::map_in_order(&shared, jobs, |f| f.figure.to_svg())
    };
    for (f, svg) in figs.iter_mut().zip(svgs) {
        f.svg = svg.unwrap_or_else(|| {
            Err(crate::error::Error::Internal(format!(
                "{}: rendering panicked",
                f.stem
            )))
        })?;
    }
    Ok(())
}
