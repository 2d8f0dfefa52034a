//! A figure — title, one or more stacked panels sharing an x axis, line series, vertical
//! markers and bands — and its rendering to PNG or SVG with plotters.
//!
//! The commands build a [`Figure`] from their tables; this file knows nothing of runs or
//! histories. Conventions the tests rely on: in SVG each series is one `<polyline>` of stroke
//! width 2 (nothing else is drawn that wide), a series of at most [`DOTS_UP_TO`] points also
//! gets a marker at each point (series 0 a `<circle>`, the next ones other shapes), legend
//! swatches are rectangles, markers are dashed lines of width 1 (grey, or in the colour of the
//! series they belong to) with their label as text at the top of the first panel; series take
//! the [`PALETTE`] colours in order within a panel, and the dash patterns and marker shapes of
//! [`style`] (solid with circles first), so that they stay apart in greyscale.
//!
//! The legend is drawn by hand, not by plotters, so that it can go where it hides no data: by
//! default ([`LegendPosition::Auto`]) in the first corner of the plot whose box covers no point
//! of any line, else outside the axes on the right.
//!
//! Log axes are drawn on log10 of the values, with ticks at 1, 2 and 5 times the powers of ten
//! labelled by their values; points at or below zero are left out.
//!
//! In PNG a series is drawn as three 1-pixel polylines offset by one pixel right and down (a
//! 2-pixel brush), not as one polyline of width 2: plotters' bitmap rasterizer turns a wide
//! polyline into a polygon with unbounded inner miter joins, so a sharp peak or a dense
//! history grows spikes far outside the data.

use std::path::Path;

use anyhow::{Context, anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::bitmap::Bitmap;
use super::{decimate, font, style};
use trackdyn_study::columns::format_number;

/// Series with at most this many points get a dot at each point, so that a few samples do not
/// read as a curve.
pub const DOTS_UP_TO: usize = 40;

/// One line: legend label and points (x, y), drawn in the given order.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y), finite.
    pub points: Vec<(f64, f64)>,
}

/// One chart of the figure: a y axis and its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Y axis label, with unit.
    pub y_label: String,
    /// A shorter y label, used where `y_label` would not fit beside the panel (e.g. the
    /// quantity and unit instead of the column names, which the legend then gives).
    pub y_label_short: String,
    /// Series drawn in this panel.
    pub series: Vec<Series>,
}

/// A vertical line across all panels at `x`, labelled at the top, e.g. a resonant speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position on the x axis.
    pub x: f64,
    /// Short label drawn beside the line, e.g. `n=1: 37.2 m/s`.
    pub label: String,
    /// The series (index in the first panel) whose colour the line takes; grey if none.
    pub series: Option<usize>,
}

/// A shaded x interval across all panels, e.g. the evaluation window of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Start on the x axis.
    pub x0: f64,
    /// End on the x axis.
    pub x1: f64,
    /// Legend entry (first panel).
    pub label: String,
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LegendPosition {
    /// The first corner (upper right, upper left, lower right, lower left) where it covers no
    /// data point, else outside the axes.
    Auto,
    /// Outside the axes, on the right.
    Outside,
    /// Inside, top left.
    UpperLeft,
    /// Inside, top right.
    UpperRight,
    /// Inside, bottom left.
    LowerLeft,
    /// Inside, bottom right.
    LowerRight,
    /// No legend.
    None,
}

/// The whole figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title at the top.
    pub title: String,
    /// X axis label, with unit.
    pub x_label: String,
    /// Panels, top to bottom, sharing the x axis.
    pub panels: Vec<Panel>,
    /// Vertical markers, drawn in every panel.
    pub markers: Vec<Marker>,
    /// Legend for the markers (drawn once, in the first panel), e.g. what the lines estimate.
    pub marker_legend: Option<String>,
    /// Shaded x intervals, drawn in every panel.
    pub bands: Vec<Band>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axes.
    pub log_y: bool,
}

/// Output format, from the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// PNG bitmap.
    Png,
    /// SVG vector drawing.
    Svg,
}

impl Format {
    /// The format of `path` by its extension (`.png` or `.svg`, any case).
    pub fn of(path: &Path) -> anyhow::Result<Format> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => bail!("cannot tell the image format of {}: name the output FILE.png or FILE.svg", path.display()),
        }
    }
}

/// Colours of the series in order: the Okabe–Ito palette (distinguishable with colour-vision
/// deficiencies), yellow last for its low contrast on white.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x00, 0x00, 0x00),
    RGBColor(0xF0, 0xE4, 0x42),
];

const MARKER_COLOR: RGBColor = RGBColor(0x60, 0x60, 0x60);
const BAND_COLOR: RGBColor = RGBColor(0xE8, 0xE8, 0xE8);

/// Default image size in pixels for `panels` stacked panels.
pub fn default_size(panels: usize) -> (u32, u32) {
    if panels <= 1 { (1200, 800) } else { (1200, 120 + 320 * panels as u32) }
}

/// Render `fig` to `path` (PNG or SVG by extension) at `size` pixels, written whole or not
/// at all and never over one of `inputs` ([`crate::output::write`]).
pub fn render(fig: &Figure, path: &Path, size: (u32, u32), inputs: &[&Path]) -> anyhow::Result<()> {
    font::register();
    if fig.panels.iter().all(|p| p.series.iter().all(|s| s.points.is_empty())) {
        bail!("nothing to plot: no series has a point");
    }
    let (w, h) = size;
    if w < 200 || h < 150 {
        bail!("image size {w}x{h} is too small: at least 200x150");
    }
    let bytes = match Format::of(path)? {
        Format::Png => {
            let mut buf = vec![0u8; w as usize * h as usize * 3];
            {
                let root = Bitmap(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
                draw(fig, &root, Format::Png).map_err(|e| anyhow!("drawing the figure: {e}"))?;
                root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
            }
            let mut png_bytes = Vec::new();
            let mut enc = png::Encoder::new(&mut png_bytes, w, h);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut wr = enc.write_header().with_context(|| format!("encoding {}", path.display()))?;
            wr.write_image_data(&buf).with_context(|| format!("encoding {}", path.display()))?;
            wr.finish().with_context(|| format!("encoding {}", path.display()))?;
            png_bytes
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw(fig, &root, Format::Svg).map_err(|e| anyhow!("drawing the figure: {e}"))?;
                root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
            }
            let scale = Sizes::of(w, h).s;
            // In the order drawn: the panels' series that have points (after the log axes' cut).
            let patterns: Vec<Option<Vec<f64>>> = transformed(fig)
                .panels
                .iter()
                .flat_map(|p| p.series.iter().enumerate().filter(|(_, s)| !s.points.is_empty()))
                .map(|(i, _)| style::dash_of(i, scale))
                .collect();
            let svg = style::dash_svg(&svg, &patterns);
            svg.into_bytes()
        }
    };
    crate::output::write(path, &bytes, inputs)
}

/// Range of `values` padded by `pad` of the span each side; a single value gets a range
/// around it.
fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return Some((lo - d, hi + d));
    }
    let d = pad * (hi - lo);
    Some((lo - d, hi + d))
}

/// Tick label format for an axis spanning `lo..hi`: plain decimals with as many digits as the
/// tick spacing needs, or scientific notation for very large or small magnitudes.
fn tick_formatter(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let mag = lo.abs().max(hi.abs());
    // plotters puts about ten ticks on an axis, at 1, 2 or 5 times a power of ten; one digit
    // more than the tick spacing's leading digit tells neighbouring ticks apart.
    let step = (hi - lo) / 10.0;
    let scientific = !(1e-2..1e6).contains(&mag);
    let decimals = if step > 0.0 { (-step.log10().floor()).max(0.0) as usize } else { 0 };
    let sig = if step > 0.0 && mag > 0.0 { ((mag / step).log10().ceil().max(1.0) as usize + 1).min(6) } else { 2 };
    move |v: &f64| {
        if *v == 0.0 || v.abs() < 1e-9 * step {
            "0".to_string()
        } else if scientific {
            format!("{:.*e}", sig.saturating_sub(1).max(1), v)
        } else {
            format!("{:.*}", decimals, v)
        }
    }
}

/// Ticks of a log axis spanning log10 values `lo..hi`: 1, 2, 5 × 10^k over few decades, the
/// powers of ten alone over many; as (log10 value, label).
fn log_ticks(lo: f64, hi: f64) -> Vec<(f64, String)> {
    let mantissas: &[f64] = if hi - lo > 4.0 { &[1.0] } else { &[1.0, 2.0, 5.0] };
    let mut out = Vec::new();
    for k in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for m in mantissas {
            let v = m.log10() + f64::from(k);
            if v >= lo && v <= hi {
                out.push((v, format_number(m * 10f64.powi(k))));
            }
        }
    }
    out
}

/// Pixel span of a label `width` wide beside a line at `x`: right of it, or left of it where
/// it would run past the image edge `edge`.
fn label_span(x: f64, width: f64, edge: f64) -> (f64, f64) {
    if x + 5.0 + width > edge - 4.0 { (x - 5.0 - width, x - 5.0) } else { (x + 5.0, x + 5.0 + width) }
}

/// Pixel sizes of a figure `w` × `h` pixels.
#[derive(Clone, Copy)]
struct Sizes {
    title: i32,
    desc: i32,
    tick: i32,
    legend: i32,
    label: i32,
    row: i32,
    s: f64,
}

impl Sizes {
    fn of(w: u32, h: u32) -> Sizes {
        let s = f64::from(w.min(h * 3 / 2)) / 1200.0;
        let px = |v: f64| ((v * s).round() as i32).max(6);
        Sizes { title: px(28.0), desc: px(21.0), tick: px(17.0), legend: px(17.0), label: px(15.0), row: px(20.0), s }
    }

    fn px(&self, v: f64) -> i32 {
        ((v * self.s).round() as i32).max(6)
    }
}

/// What the figure's data become on the axes: log10 where the axis is logarithmic, points at
/// or below zero dropped there.
fn transformed(fig: &Figure) -> Figure {
    let tx = |x: f64| if fig.log_x { if x > 0.0 { x.log10() } else { f64::NAN } } else { x };
    let ty = |y: f64| if fig.log_y { if y > 0.0 { y.log10() } else { f64::NAN } } else { y };
    let mut f = fig.clone();
    for p in &mut f.panels {
        for s in &mut p.series {
            s.points =
                s.points.iter().map(|&(x, y)| (tx(x), ty(y))).filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        }
    }
    f.markers.retain_mut(|m| {
        m.x = tx(m.x);
        m.x.is_finite()
    });
    f.bands.retain_mut(|b| {
        (b.x0, b.x1) = (tx(b.x0), tx(b.x1));
        b.x0.is_finite() && b.x1.is_finite()
    });
    f
}

/// One legend entry: its label and how its swatch looks.
struct Entry {
    label: String,
    swatch: Swatch,
}

enum Swatch {
    /// Series `index` in `colour`; with its marker where the series has them.
    Line {
        colour: RGBColor,
        index: usize,
        marked: bool,
    },
    Dash(RGBColor),
    Band,
}

/// The legend entries of panel `k`: its series (unless the y label already names its one
/// series), and in the first panel the markers' and bands' entries.
fn entries(fig: &Figure, k: usize, markers_shown: bool) -> Vec<Entry> {
    let panel = &fig.panels[k];
    let mut out = Vec::new();
    let named = panel.series.len() == 1 && panel.y_label.starts_with(panel.series[0].label.as_str());
    if !named {
        for (i, s) in panel.series.iter().enumerate() {
            let swatch =
                Swatch::Line { colour: PALETTE[i % PALETTE.len()], index: i, marked: s.points.len() <= DOTS_UP_TO };
            out.push(Entry { label: s.label.clone(), swatch });
        }
    }
    if k == 0 {
        if let (Some(l), true) = (&fig.marker_legend, markers_shown) {
            out.push(Entry { label: l.clone(), swatch: Swatch::Dash(MARKER_COLOR) });
        }
        for b in &fig.bands {
            out.push(Entry { label: b.label.clone(), swatch: Swatch::Band });
        }
    }
    out
}

/// Pixel size of the legend box of `entries`.
fn legend_size<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, entries: &[Entry], z: Sizes) -> (i32, i32) {
    let font = (font::FAMILY, z.legend).into_text_style(root);
    let text_w = entries.iter().map(|e| root.estimate_text_size(&e.label, &font).map_or(0, |s| s.0 as i32)).max();
    let rows = entries.len() as i32;
    (text_w.unwrap_or(0) + z.px(22.0) + z.px(30.0), rows * (z.legend + z.px(6.0)) + z.px(14.0))
}

/// Top-left pixel of the legend box `size` in the plotting area `area` (x range, y range), at
/// `pos`; `None` for outside.
fn corner(
    pos: LegendPosition,
    area: &(std::ops::Range<i32>, std::ops::Range<i32>),
    size: (i32, i32),
    m: i32,
) -> Option<(i32, i32)> {
    let (xs, ys) = area;
    let (l, r) = (xs.start + m, xs.end - m - size.0);
    let (t, b) = (ys.start + m, ys.end - m - size.1);
    match pos {
        LegendPosition::UpperRight => Some((r, t)),
        LegendPosition::UpperLeft => Some((l, t)),
        LegendPosition::LowerRight => Some((r, b)),
        LegendPosition::LowerLeft => Some((l, b)),
        _ => None,
    }
}

/// Whether a box at `at` of `size` pixels covers any of `pixels` (with a few pixels' margin).
fn covers(at: (i32, i32), size: (i32, i32), pixels: &[(i32, i32)]) -> bool {
    let pad = 4;
    pixels
        .iter()
        .any(|&(x, y)| x >= at.0 - pad && x <= at.0 + size.0 + pad && y >= at.1 - pad && y <= at.1 + size.1 + pad)
}

/// The legend position for a panel whose data are at `pixels`: the one asked for, or for
/// `Auto` the first free corner, else outside.
fn place(
    asked: LegendPosition,
    area: &(std::ops::Range<i32>, std::ops::Range<i32>),
    size: (i32, i32),
    m: i32,
    pixels: &[(i32, i32)],
) -> LegendPosition {
    if asked != LegendPosition::Auto {
        return asked;
    }
    let order =
        [LegendPosition::UpperRight, LegendPosition::UpperLeft, LegendPosition::LowerRight, LegendPosition::LowerLeft];
    let fits = |p: &&LegendPosition| {
        corner(**p, area, size, m)
            .is_some_and(|at| at.0 >= area.0.start && at.1 >= area.1.start && !covers(at, size, pixels))
    };
    order.iter().find(fits).copied().unwrap_or(LegendPosition::Outside)
}

/// Draw a legend box at `at` (top left, pixels).
fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    at: (i32, i32),
    size: (i32, i32),
    z: Sizes,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (x, y) = at;
    root.draw(&Rectangle::new([(x, y), (x + size.0, y + size.1)], WHITE.mix(0.9).filled()))?;
    root.draw(&Rectangle::new([(x, y), (x + size.0, y + size.1)], RGBColor(0x90, 0x90, 0x90).stroke_width(1)))?;
    let row = z.legend + z.px(6.0);
    let sw = z.px(22.0);
    for (i, e) in entries.iter().enumerate() {
        let cy = y + z.px(7.0) + row * i as i32 + row / 2;
        let sx = x + z.px(10.0);
        match e.swatch {
            Swatch::Line { colour, index, marked } => {
                let line = [(sx, cy), (sx + sw, cy)];
                let pieces = match style::dash_of(index, z.s) {
                    Some(p) => style::dashes(&line, &p),
                    None => vec![line.to_vec()],
                };
                for piece in pieces {
                    let (a, b) = (piece[0].0, piece[piece.len() - 1].0);
                    root.draw(&Rectangle::new([(a, cy - 2), (b.max(a + 1), cy + 2)], colour.filled()))?;
                }
                if marked {
                    style::draw_marker(root, style::shape_of(index), (sx + sw / 2, cy), z.px(4.0), colour)?;
                }
            }
            Swatch::Dash(c) => {
                let dash = sw / 3;
                for d in [0, 2 * dash] {
                    root.draw(&PathElement::new(vec![(sx + d, cy), (sx + d + dash, cy)], c.stroke_width(1)))?;
                }
            }
            Swatch::Band => root.draw(&Rectangle::new([(sx, cy - 6), (sx + sw, cy + 6)], BAND_COLOR.filled()))?,
        }
        let style = (font::FAMILY, z.legend).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
        root.draw(&Text::new(e.label.clone(), (sx + sw + z.px(8.0), cy), style))?;
    }
    Ok(())
}

type Chart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;
type PixelArea = (std::ops::Range<i32>, std::ops::Range<i32>);

/// The layout shared by the panels: x range, marker label rows, right margin, legend places.
struct Layout {
    x: (f64, f64),
    visible: Vec<Marker>,
    rows: Vec<usize>,
    n_rows: usize,
    right: i32,
    legends: Vec<(LegendPosition, Vec<Entry>, (i32, i32))>,
}

/// Rows of the marker labels above the first panel, as many as they need not to overlap;
/// `right` is the chart's right margin. Returns the row of each marker and the row count.
fn marker_rows<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    l: &Layout,
    right: i32,
    z: Sizes,
) -> (Vec<usize>, usize) {
    let (w, _) = root.dim_in_pixel();
    let font = (font::FAMILY, z.label).into_text_style(root);
    let (left, width) = (f64::from(z.px(134.0)), f64::from(w as i32 - z.px(134.0) - right));
    let mut ends: Vec<f64> = Vec::new();
    let mut rows = Vec::new();
    for m in &l.visible {
        let tw = root.estimate_text_size(&m.label, &font).map_or(0.0, |s| f64::from(s.0));
        let (a, b) = label_span(left + (m.x - l.x.0) / (l.x.1 - l.x.0) * width, tw, f64::from(w));
        let r = ends.iter().position(|&e| e + 8.0 < a).unwrap_or(ends.len());
        if r == ends.len() {
            ends.push(b);
        } else {
            ends[r] = b;
        }
        rows.push(r);
    }
    (rows, ends.len())
}

fn y_range(panel: &Panel) -> (f64, f64) {
    padded_range(panel.series.iter().flat_map(|s| &s.points).map(|p| p.1), 0.05).unwrap_or((0.0, 1.0))
}

/// The chart of panel `k` on `area`, built (nothing drawn yet).
fn build<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    fig: &Figure,
    k: usize,
    l: &Layout,
    z: Sizes,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let last = k + 1 == fig.panels.len();
    let top = if k == 0 { z.px(14.0) + z.row * l.n_rows as i32 } else { z.px(14.0) };
    let (y0, y1) = y_range(&fig.panels[k]);
    ChartBuilder::on(area)
        .margin(z.px(14.0))
        .margin_top(top)
        .margin_right(l.right)
        .x_label_area_size(if last { z.px(70.0) } else { z.px(36.0) })
        .y_label_area_size(z.px(120.0))
        .build_cartesian_2d(l.x.0..l.x.1, y0..y1)
}

fn draw<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
    format: Format,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let fig = &transformed(fig);
    let (w, h) = root.dim_in_pixel();
    let z = Sizes::of(w, h);
    root.fill(&WHITE)?;
    let body = root.titled(&fig.title, (font::FAMILY, z.title))?;
    let all = || fig.panels.iter().flat_map(|p| &p.series).flat_map(|s| &s.points);
    let dotted = fig.panels.iter().flat_map(|p| &p.series).any(|s| s.points.len() <= DOTS_UP_TO);
    let Some(x) = padded_range(all().map(|p| p.0), if dotted { 0.02 } else { 0.0 }) else { return Ok(()) };
    let areas = body.split_evenly((fig.panels.len(), 1));
    let mut visible: Vec<Marker> = fig.markers.iter().filter(|m| m.x >= x.0 && m.x <= x.1).cloned().collect();
    visible.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut l = Layout { x, visible, rows: Vec::new(), n_rows: 0, right: z.px(30.0), legends: Vec::new() };
    (l.rows, l.n_rows) = marker_rows(root, &l, l.right, z);

    // Legends: where each goes, from the data's pixels on a chart built with the inside layout.
    let mut outside_w = 0;
    for (k, area) in areas.iter().enumerate() {
        let e = entries(fig, k, !l.visible.is_empty());
        let size = legend_size(root, &e, z);
        let chart = build(area, fig, k, &l, z)?;
        let plot = chart.plotting_area();
        let pixels: Vec<(i32, i32)> = fig.panels[k]
            .series
            .iter()
            .flat_map(|s| decimate::min_max(&s.points, w as usize))
            .map(|p| plot.map_coordinate(&p))
            .collect();
        let pos = if e.is_empty() {
            LegendPosition::None
        } else {
            place(fig.legend, &plot.get_pixel_range(), size, z.px(12.0), &pixels)
        };
        if pos == LegendPosition::Outside {
            outside_w = outside_w.max(size.0);
        }
        l.legends.push((pos, e, size));
    }
    if outside_w > 0 {
        l.right = outside_w + z.px(40.0);
        (l.rows, l.n_rows) = marker_rows(root, &l, l.right, z);
    }
    for (k, area) in areas.iter().enumerate() {
        draw_panel(root, area, fig, k, &l, z, format)?;
    }
    Ok(())
}

/// Mesh, ticks and axis labels of panel `k`.
fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    fig: &Figure,
    k: usize,
    z: Sizes,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let panel = &fig.panels[k];
    let last = k + 1 == fig.panels.len();
    let (px, py) = chart.plotting_area().get_pixel_range();
    let desc = (font::FAMILY, z.desc).into_text_style(root);
    let fits = |t: &str| {
        root.estimate_text_size(t, &desc).is_ok_and(|s| f64::from(s.0) <= 0.95 * f64::from(py.end - py.start))
    };
    let y_label = if fits(&panel.y_label) { panel.y_label.as_str() } else { panel.y_label_short.as_str() };
    let (x0, x1) = (chart.x_range().start, chart.x_range().end);
    let (y0, y1) = (chart.y_range().start, chart.y_range().end);
    let (x_fmt, y_fmt) = (tick_formatter(x0, x1), tick_formatter(y0, y1));
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(if last { fig.x_label.as_str() } else { "" })
        .y_desc(y_label)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((font::FAMILY, z.tick))
        .axis_desc_style((font::FAMILY, z.desc))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .bold_line_style(RGBColor(0xD0, 0xD0, 0xD0));
    if fig.log_x {
        mesh.x_labels(0).disable_x_mesh();
    }
    if fig.log_y {
        mesh.y_labels(0).disable_y_mesh();
    }
    mesh.draw()?;
    let grid = RGBColor(0xD0, 0xD0, 0xD0).stroke_width(1);
    let tick = (font::FAMILY, z.tick).into_font().color(&BLACK);
    if fig.log_x {
        for (v, label) in log_ticks(x0, x1) {
            let (sx, _) = chart.plotting_area().map_coordinate(&(v, y0));
            root.draw(&PathElement::new(vec![(sx, py.start), (sx, py.end)], grid))?;
            if last {
                root.draw(&Text::new(
                    label,
                    (sx, py.end + z.px(8.0)),
                    tick.clone().pos(Pos::new(HPos::Center, VPos::Top)),
                ))?;
            }
        }
    }
    if fig.log_y {
        for (v, label) in log_ticks(y0, y1) {
            let (_, sy) = chart.plotting_area().map_coordinate(&(x0, v));
            root.draw(&PathElement::new(vec![(px.start, sy), (px.end, sy)], grid))?;
            root.draw(&Text::new(
                label,
                (px.start - z.px(8.0), sy),
                tick.clone().pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    k: usize,
    l: &Layout,
    z: Sizes,
    format: Format,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = root.dim_in_pixel();
    let panel = &fig.panels[k];
    let mut chart = build(area, fig, k, l, z)?;
    draw_axes(root, &mut chart, fig, k, z)?;
    let (y0, y1) = (chart.y_range().start, chart.y_range().end);
    for b in &fig.bands {
        chart.draw_series(std::iter::once(Rectangle::new([(b.x0, y0), (b.x1, y1)], BAND_COLOR.mix(0.6).filled())))?;
    }
    for (i, m) in l.visible.iter().enumerate() {
        let colour = m.series.map_or(MARKER_COLOR, |s| PALETTE[s % PALETTE.len()]);
        chart.draw_series(DashedLineSeries::new(
            vec![(m.x, y0), (m.x, y1)],
            z.px(10.0),
            z.px(6.0),
            colour.stroke_width(1),
        ))?;
        if k == 0 {
            let text = (font::FAMILY, z.label).into_font().color(&colour);
            let tw = root.estimate_text_size(&m.label, &text).map_or(0.0, |s| f64::from(s.0));
            let (lx, ty) = chart.plotting_area().map_coordinate(&(m.x, y1));
            let (a, _) = label_span(f64::from(lx), tw, f64::from(w));
            let y = ty - z.row * (l.n_rows - l.rows[i]) as i32;
            root.draw(&Text::new(m.label.clone(), (a as i32, y), text))?;
        }
    }
    for (i, s) in panel.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let points = decimate::min_max(&s.points, w as usize);
        match format {
            // The dash pattern is added to the polyline after rendering (`style::dash_svg`).
            Format::Svg => {
                chart.draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?;
            }
            Format::Png => {
                let mut px: Vec<(i32, i32)> = points.iter().map(|p| chart.plotting_area().map_coordinate(p)).collect();
                px.dedup();
                let pieces = match style::dash_of(i, z.s) {
                    Some(p) => style::dashes(&px, &p),
                    None => vec![px],
                };
                for piece in &pieces {
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1)] {
                        let shifted: Vec<(i32, i32)> = piece.iter().map(|&(x, y)| (x + dx, y + dy)).collect();
                        root.draw(&PathElement::new(shifted, color.stroke_width(1)))?;
                    }
                }
            }
        }
        if s.points.len() <= DOTS_UP_TO {
            for p in &s.points {
                let at = chart.plotting_area().map_coordinate(p);
                style::draw_marker(root, style::shape_of(i), at, z.px(4.0), color)?;
            }
        }
    }
    let (pos, entries, size) = &l.legends[k];
    let area_px: PixelArea = chart.plotting_area().get_pixel_range();
    let at = match pos {
        LegendPosition::None => return Ok(()),
        LegendPosition::Outside | LegendPosition::Auto => (area_px.0.end + z.px(16.0), area_px.1.start),
        p => corner(*p, &area_px, *size, z.px(12.0)).unwrap_or((area_px.0.start, area_px.1.start)),
    };
    draw_legend(root, entries, at, *size, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(Format::of(Path::new("a/fig.PNG")).unwrap(), Format::Png);
        assert_eq!(Format::of(Path::new("fig.svg")).unwrap(), Format::Svg);
        let e = Format::of(Path::new("fig.jpg")).unwrap_err().to_string();
        assert!(e.contains("FILE.png or FILE.svg"), "{e}");
    }

    #[test]
    fn ticks_readable() {
        let f = tick_formatter(10.0, 150.0);
        assert_eq!(f(&37.0), "37");
        let f = tick_formatter(0.0, 0.12);
        assert_eq!(f(&0.05), "0.05");
        let f = tick_formatter(4.0e-4, 5.2e-4);
        assert_eq!(f(&4.5e-4), "4.50e-4");
        let f = tick_formatter(1.1e5, 1.5e5);
        assert_eq!(f(&1.2e5), "120000");
        let f = tick_formatter(1.1e6, 1.5e6);
        assert_eq!(f(&1.2e6), "1.20e6");
        // Ticks 5e3 apart near 1.4e5 stay distinct; round-off near zero prints as 0.
        let f = tick_formatter(1.17e5, 1.46e5);
        assert_ne!(f(&1.40e5), f(&1.45e5));
        let f = tick_formatter(-0.3, 0.3);
        assert_eq!(f(&-1e-17), "0");
    }

    #[test]
    fn log_ticks_at_one_two_five() {
        let t: Vec<String> = log_ticks(7.0, 8.5).into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["1e7", "2e7", "5e7", "1e8", "2e8"]);
        let t: Vec<String> = log_ticks(-1.0, 5.0).into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["0.1", "1", "10", "100", "1000", "10000", "100000"]);
    }

    #[test]
    fn auto_legend_takes_the_first_free_corner_else_goes_outside() {
        let area = (0..1000, 0..600);
        let size = (200, 100);
        // Data in the upper right only: the legend goes upper left.
        assert_eq!(place(LegendPosition::Auto, &area, size, 10, &[(900, 50)]), LegendPosition::UpperLeft);
        // A peak under every corner: outside.
        let corners = [(900, 50), (100, 50), (900, 550), (100, 550)];
        assert_eq!(place(LegendPosition::Auto, &area, size, 10, &corners), LegendPosition::Outside);
        assert_eq!(place(LegendPosition::LowerLeft, &area, size, 10, &corners), LegendPosition::LowerLeft);
    }

    #[test]
    fn ranges_padded_and_degenerate_handled() {
        assert_eq!(padded_range([1.0, 3.0].into_iter(), 0.05), Some((0.9, 3.1)));
        assert_eq!(padded_range([0.0].into_iter(), 0.05), Some((-1.0, 1.0)));
        assert_eq!(padded_range(std::iter::empty(), 0.05), None);
    }
}
