//! Figures (plotters), written as SVG, and as PNG on request.
//!
//! A [`Figure`] is one or more stacked [`Panel`]s, each with labelled axes (units in the
//! label), a legend, and series that differ in colour AND in dash or marker, so that they can
//! be told apart in print and by readers with colour-vision deficiency. Titles carry the
//! figure number used in the report. Log axes are drawn by plotting log10 of the data on a
//! linear axis with decade labels, which keeps one code path for all axis types.
//!
//! The font (DejaVu Sans, Bitstream Vera licence, in `assets/fonts`) is compiled into the
//! binary and registered with plotters' ab_glyph backend, so figures render the same on a
//! machine without any system fonts.

pub mod cornering;
pub mod frf;
pub mod halfcar;
pub mod sim;
pub mod tyre;

use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The embedded font is valid, so registration cannot fail; if it ever did, text
        // would be skipped rather than the program stopped.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Line or marker style of a series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// Solid line.
    Solid,
    /// Dashed line.
    Dashed,
    /// Dotted line.
    Dotted,
    /// Long dashes.
    LongDash,
    /// Markers (circles) only.
    Points,
    /// Small faint markers (raw samples behind their means).
    Faint,
    /// Markers (crosses) only.
    Crosses,
}

/// One data series.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label (none: not in the legend).
    pub label: Option<String>,
    /// x values.
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// Line or marker style.
    pub style: Style,
    /// Palette index.
    pub color: usize,
    /// Symmetric error bars (±), for marker series.
    pub err: Option<Vec<f64>>,
}

/// Colour-blind-safe palette (Okabe-Ito).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 0, 0),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
];

const LINE_STYLES: [Style; 4] = [Style::Solid, Style::Dashed, Style::Dotted, Style::LongDash];

impl Series {
    /// A line; colour and dash chosen from the series' position by [`Panel::line`].
    pub fn new(label: &str, x: Vec<f64>, y: Vec<f64>, style: Style, color: usize) -> Self {
        Series {
            label: if label.is_empty() {
                None
            } else {
                Some(label.into())
            },
            x,
            y,
            style,
            color,
            err: None,
        }
    }
}

/// One set of axes.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// x-axis label with unit.
    pub xlabel: String,
    /// y-axis label with unit.
    pub ylabel: String,
    /// Logarithmic x axis.
    pub xlog: bool,
    /// Logarithmic y axis.
    pub ylog: bool,
    /// Series in drawing order.
    pub series: Vec<Series>,
    /// Fixed x range (data units).
    pub xrange: Option<(f64, f64)>,
    /// Fixed y range (data units).
    pub yrange: Option<(f64, f64)>,
    /// Vertical marker lines (x, label).
    pub vlines: Vec<(f64, String)>,
    /// Prefer the left corners for the legend (it goes to the corner it hides least of the
    /// data; this only breaks ties).
    pub legend_left: bool,
    /// Shaded x ranges (from, to, legend label), drawn behind the data.
    pub bands: Vec<(f64, f64, String)>,
}

impl Panel {
    /// Empty panel with axis labels.
    pub fn new(xlabel: &str, ylabel: &str) -> Self {
        Panel {
            xlabel: xlabel.into(),
            ylabel: ylabel.into(),
            ..Default::default()
        }
    }

    /// Log-log panel.
    pub fn loglog(mut self) -> Self {
        self.xlog = true;
        self.ylog = true;
        self
    }

    /// Log x, linear y (Bode phase).
    pub fn logx(mut self) -> Self {
        self.xlog = true;
        self
    }

    /// Adds a line whose colour and dash follow from the number of lines already there.
    pub fn line(&mut self, label: &str, x: Vec<f64>, y: Vec<f64>) -> &mut Self {
        let i = self
            .series
            .iter()
            .filter(|s| {
                matches!(
                    s.style,
                    Style::Solid | Style::Dashed | Style::Dotted | Style::LongDash
                )
            })
            .count();
        self.series.push(Series::new(
            label,
            x,
            y,
            LINE_STYLES[i % LINE_STYLES.len()],
            (i + 1) % PALETTE.len(),
        ));
        self
    }

    /// A panel of series over one shared x, each given as (label, y, style, colour).
    pub fn over(
        xlabel: &str,
        ylabel: &str,
        x: &[f64],
        series: Vec<(&str, Vec<f64>, Style, usize)>,
    ) -> Self {
        let mut p = Panel::new(xlabel, ylabel);
        for (label, y, style, color) in series {
            p.add(Series::new(label, x.to_vec(), y, style, color));
        }
        p
    }

    /// Adds a series with explicit style and colour.
    pub fn add(&mut self, s: Series) -> &mut Self {
        self.series.push(s);
        self
    }
}

/// A numbered figure of stacked panels.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem (`fig_1d_1_flat_accelerations`).
    pub stem: String,
    /// Number as in the report ("Figure 1d.1").
    pub number: String,
    /// Title.
    pub title: String,
    /// Panels top to bottom.
    pub panels: Vec<Panel>,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl Figure {
    /// A figure with one panel per entry.
    pub fn new(stem: &str, number: &str, title: &str, panels: Vec<Panel>) -> Self {
        let h = 360 + 260 * (panels.len().max(1) as u32 - 1);
        Figure {
            stem: stem.into(),
            number: number.into(),
            title: title.into(),
            panels,
            size: (900, h),
        }
    }

    /// Full caption: "Figure 1d.1: title".
    pub fn caption(&self) -> String {
        format!("{}: {}", self.number, self.title)
    }

    /// Width of the caption in pixels at a font size, measured with the embedded font.
    pub fn title_width(&self, size: u32) -> u32 {
        register_font();
        ("sans-serif", size as f64)
            .into_font()
            .box_size(&self.caption())
            .map(|b| b.0)
            .unwrap_or(u32::MAX)
    }

    /// The title's font size: 20 px, or smaller (down to 12 px) so that the caption fits
    /// the frame with 10 px to spare on each side.
    pub fn title_font_size(&self) -> u32 {
        (12..=20)
            .rev()
            .find(|&s| self.title_width(s) + 20 <= self.size.0)
            .unwrap_or(12)
    }

    /// True when the caption fits the frame at [`Figure::title_font_size`].
    pub fn title_fits(&self) -> bool {
        self.title_width(self.title_font_size()) + 20 <= self.size.0
    }

    /// Renders the figure to an SVG string.
    pub fn to_svg(&self) -> Result<String> {
        register_font();
        let mut s = String::new();
        {
            let root = SVGBackend::with_string(&mut s, self.size).into_drawing_area();
            self.draw(&root)?;
            root.present()
                .map_err(|e| Error::Internal(format!("svg: {e}")))?;
        }
        Ok(s)
    }

    /// Renders the figure to PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        register_font();
        let (w, h) = self.size;
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            self.draw(&root)?;
            root.present()
                .map_err(|e| Error::Internal(format!("png: {e}")))?;
        }
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, w, h);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_compression(png::Compression::Fast);
            let mut wr = enc
                .write_header()
                .map_err(|e| Error::Internal(format!("png: {e}")))?;
            wr.write_image_data(&buf)
                .map_err(|e| Error::Internal(format!("png: {e}")))?;
        }
        Ok(out)
    }

    /// Writes `<stem>.svg` (and with `png` also `<stem>.png`) into `dir` atomically, without
    /// fsync (a figure is regenerated by any run); returns the paths written.
    pub fn save(&self, dir: &Path, png: bool) -> Result<Vec<PathBuf>> {
        crate::io::names::check("figure", "stem", &self.stem)?;
        let svg = dir.join(format!("{}.svg", self.stem));
        crate::io::atomic::write_fast_str(&svg, &self.to_svg()?)?;
        let mut out = vec![svg];
        if png {
            let p = dir.join(format!("{}.png", self.stem));
            crate::io::atomic::write_fast(&p, &self.to_png()?)?;
            out.push(p);
        }
        Ok(out)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| Error::Internal(format!("plot: {e:?}"));
        root.fill(&WHITE).map_err(err)?;
        let root = root
            .titled(&self.caption(), ("sans-serif", self.title_font_size()))
            .map_err(err)?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            draw_panel(panel, area).map_err(err)?;
        }
        Ok(())
    }
}

fn tf(v: f64, log: bool) -> f64 {
    if log {
        if v > 0.0 {
            v.log10()
        } else {
            f64::NAN
        }
    } else {
        v
    }
}

fn range(vals: impl Iterator<Item = f64>, fixed: Option<(f64, f64)>, log: bool) -> (f64, f64) {
    if let Some((a, b)) = fixed {
        return (tf(a, log), tf(b, log));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals {
        let v = tf(v, log);
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if log {
        return (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn fmt_tick(v: f64, log: bool) -> String {
    if log {
        let x = 10f64.powf(v);
        if (v - v.round()).abs() < 1e-9 {
            let e = v.round() as i32;
            if (-3..=4).contains(&e) {
                return format!("{}", 10f64.powi(e));
            }
            return crate::study::wording::power_of_ten(e);
        }
        return crate::study::wording::sci(x, 3);
    }
    let a = v.abs();
    if a < 1e-12 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        crate::study::wording::sci(v, 2)
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

/// Thins a long line to about `buckets` × 2 points, keeping each bucket's minimum and maximum
/// (in order), so peaks survive and a 22 500-sample record stays a small SVG.
fn decimate(pts: Vec<(f64, f64)>, buckets: usize) -> Vec<(f64, f64)> {
    if pts.len() <= 2 * buckets {
        return pts;
    }
    let size = pts.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 1);
    for chunk in pts.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// The axis ranges of a panel (in its log/linear coordinates), wide enough for every
/// series and its error bars.
fn panel_ranges(p: &Panel) -> ((f64, f64), (f64, f64)) {
    let xs = p.series.iter().flat_map(|s| s.x.iter().copied());
    let ys = p.series.iter().flat_map(|s| {
        let e = s.err.clone().unwrap_or_default();
        s.y.iter()
            .enumerate()
            .flat_map(move |(i, &y)| {
                let d = e.get(i).copied().unwrap_or(0.0);
                [y - d, y + d]
            })
            .collect::<Vec<_>>()
    });
    let (x0, x1) = range(xs, p.xrange, p.xlog);
    let (y0, y1) = range(ys, p.yrange, p.ylog);
    ((x0, x1), (y0, y1))
}

/// The legend's sample of a series style, drawn at (x, y) in pixels.
fn legend_glyph<DB: DrawingBackend>(
    st: Style,
    color: RGBColor,
    x: i32,
    y: i32,
) -> DynElement<'static, DB, (i32, i32)> {
    match st {
        Style::Points | Style::Faint => Circle::new((x + 10, y), 4, color.filled()).into_dyn(),
        Style::Crosses => Cross::new((x + 10, y), 4, color.stroke_width(2)).into_dyn(),
        Style::Solid => {
            PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2)).into_dyn()
        }
        Style::Dashed => {
            DashedPathElement::new(vec![(x, y), (x + 24, y)], 7, 4, color.stroke_width(2))
                .into_dyn()
        }
        Style::Dotted => {
            DashedPathElement::new(vec![(x, y), (x + 24, y)], 2, 3, color.stroke_width(2))
                .into_dyn()
        }
        Style::LongDash => {
            DashedPathElement::new(vec![(x, y), (x + 24, y)], 12, 4, color.stroke_width(2))
                .into_dyn()
        }
    }
}

fn draw_panel<DB: DrawingBackend>(
    p: &Panel,
    area: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ((x0, x1), (y0, y1)) = panel_ranges(p);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let xl = p.xlog;
    let yl = p.ylog;
    let xfmt = move |v: &f64| fmt_tick(*v, xl);
    let yfmt = move |v: &f64| fmt_tick(*v, yl);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(p.xlabel.as_str())
        .y_desc(p.ylabel.as_str())
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235));
    if p.xlog {
        mesh.x_labels(((x1 - x0).round() as usize + 1).clamp(2, 12));
    }
    if p.ylog {
        mesh.y_labels(((y1 - y0).round() as usize + 1).clamp(2, 12));
    }
    mesh.draw()?;
    let mut has_legend = false;
    for (a, b, label) in &p.bands {
        let (xa, xb) = (tf(*a, p.xlog).max(x0), tf(*b, p.xlog).min(x1));
        if xb.partial_cmp(&xa) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        let shade = RGBColor(120, 120, 120).mix(0.15);
        let anno = chart.draw_series(std::iter::once(Rectangle::new(
            [(xa, y0), (xb, y1)],
            shade.filled(),
        )))?;
        if !label.is_empty() {
            has_legend = true;
            anno.label(label.as_str()).legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 22, y + 5)], shade.filled())
            });
        }
    }
    for (x, label) in &p.vlines {
        let xv = tf(*x, p.xlog);
        if !(xv >= x0 && xv <= x1) {
            continue;
        }
        let grey = RGBColor(150, 150, 150);
        chart.draw_series(DashedLineSeries::new(
            vec![(xv, y0), (xv, y1)],
            4,
            4,
            grey.stroke_width(1),
        ))?;
        if !label.is_empty() {
            chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (xv, y1 - 0.04 * (y1 - y0)),
                ("sans-serif", 11).into_font().color(&grey),
            )))?;
        }
    }
    for s in &p.series {
        let color = PALETTE[s.color % PALETTE.len()];
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .map(|(&x, &y)| (tf(x, p.xlog), tf(y, p.ylog)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
        let pts = match s.style {
            Style::Solid => decimate(pts, 600),
            // Dashes of a dense line become one SVG element each: thin harder.
            Style::Dashed | Style::Dotted | Style::LongDash => decimate(pts, 250),
            _ => pts,
        };
        let style = color.stroke_width(2);
        let anno = match s.style {
            Style::Solid => chart.draw_series(LineSeries::new(pts.clone(), style))?,
            Style::Dashed => chart.draw_series(DashedLineSeries::new(pts.clone(), 9, 5, style))?,
            Style::Dotted => chart.draw_series(DashedLineSeries::new(pts.clone(), 2, 4, style))?,
            Style::LongDash => {
                chart.draw_series(DashedLineSeries::new(pts.clone(), 16, 5, style))?
            }
            Style::Points => {
                if let Some(e) = &s.err {
                    for (i, &(x, y)) in pts.iter().enumerate() {
                        let d = e.get(i).copied().unwrap_or(0.0);
                        chart.draw_series(std::iter::once(PathElement::new(
                            vec![(x, y - d), (x, y + d)],
                            color.stroke_width(1),
                        )))?;
                    }
                }
                chart.draw_series(pts.iter().map(|&c| Circle::new(c, 4, color.filled())))?
            }
            Style::Crosses => chart.draw_series(pts.iter().map(|&c| Cross::new(c, 4, style)))?,
            Style::Faint => {
                let faint = color.mix(0.25);
                chart.draw_series(pts.iter().map(|&c| Circle::new(c, 1, faint.filled())))?
            }
        };
        if let Some(label) = &s.label {
            has_legend = true;
            let st = s.style;
            anno.label(label.as_str())
                .legend(move |(x, y)| legend_glyph::<DB>(st, color, x, y));
        }
    }
    if has_legend {
        let pixels: Vec<Vec<(i32, i32)>> = p
            .series
            .iter()
            .map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .map(|(&x, &y)| (tf(x, p.xlog), tf(y, p.ylog)))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|c| chart.backend_coord(&c))
                    .collect()
            })
            .collect();
        let labels: Vec<&str> = p
            .bands
            .iter()
            .map(|b| b.2.as_str())
            .chain(p.series.iter().filter_map(|s| s.label.as_deref()))
            .filter(|l| !l.is_empty())
            .collect();
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let corner = legend_corner(&pixels, &labels, (xr, yr), p.legend_left);
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 13))
            .position(corner.position())
            .draw()?;
    }
    Ok(())
}

/// A corner of the plotting area where the legend can go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
}

impl Corner {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }
}

/// The corner whose legend box covers the fewest drawn samples (lines sampled every few
/// pixels between their points). Ties go to the upper corners, the preferred side first.
///
/// The box is estimated from the labels as plotters lays it out (13 px font, a 30 px glyph
/// area, 10 px margins, 5 px from the axes), rounded up so that a near miss counts as a hit.
pub fn legend_corner(
    series: &[Vec<(i32, i32)>],
    labels: &[&str],
    (xr, yr): (std::ops::Range<i32>, std::ops::Range<i32>),
    prefer_left: bool,
) -> Corner {
    let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as i32;
    let (w, h) = (chars * 8 + 60, labels.len() as i32 * 17 + 26);
    let boxes = |c: Corner| {
        let left = matches!(c, Corner::UpperLeft | Corner::LowerLeft);
        let upper = matches!(c, Corner::UpperLeft | Corner::UpperRight);
        let x = if left { xr.start } else { xr.end - w };
        let y = if upper { yr.start } else { yr.end - h };
        (x..x + w, y..y + h)
    };
    let order = if prefer_left {
        [
            Corner::UpperLeft,
            Corner::UpperRight,
            Corner::LowerLeft,
            Corner::LowerRight,
        ]
    } else {
        [
            Corner::UpperRight,
            Corner::UpperLeft,
            Corner::LowerRight,
            Corner::LowerLeft,
        ]
    };
    let hits = |c: Corner| {
        let (bx, by) = boxes(c);
        let inside = |(x, y): (i32, i32)| bx.contains(&x) && by.contains(&y);
        let mut n = 0usize;
        for pts in series {
            n += pts.iter().filter(|&&q| inside(q)).count();
            for seg in pts.windows(2) {
                let ((xa, ya), (xb, yb)) = (seg[0], seg[1]);
                let steps = ((xb - xa).abs().max((yb - ya).abs()) / 4).clamp(1, 400);
                n += (1..steps)
                    .map(|k| {
                        let f = k as f64 / steps as f64;
                        let x = xa as f64 + f * (xb - xa) as f64;
                        let y = ya as f64 + f * (yb - ya) as f64;
                        (x.round() as i32, y.round() as i32)
                    })
                    .filter(|&q| inside(q))
                    .count();
            }
        }
        n
    };
    // `min_by_key` keeps the first of equal counts, so the order above breaks ties.
    order
        .into_iter()
        .min_by_key(|&c| hits(c))
        .unwrap_or(order[0])
}
