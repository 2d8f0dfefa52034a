//! How a series looks besides its colour, so that the lines of a figure stay apart in
//! greyscale print: a dash pattern and a marker shape per series, both cycling with the
//! series' index (series 0 is solid with circles, 1 dashed with squares, 2 dotted with
//! triangles, ...).
//!
//! plotters draws no dashed polylines, so the dashes are made here: in PNG the pixel polyline
//! is cut into dashes by arc length ([`dashes`]); in SVG the series stays one `<polyline>` and
//! gets a `stroke-dasharray` attribute after rendering ([`dash_svg`]), so a series is still one
//! element holding all its points.

use plotters::element::{Circle, EmptyElement, Polygon, Rectangle};
use plotters::prelude::*;

/// Dash patterns (on, off, on, off, ... in pixels at 1200 px width), by series index; `None`
/// for a solid line.
pub const DASHES: [Option<&[f64]>; 6] =
    [None, Some(&[14.0, 7.0]), Some(&[3.0, 5.0]), Some(&[14.0, 5.0, 3.0, 5.0]), Some(&[26.0, 8.0]), Some(&[7.0, 4.0])];

/// Marker shapes, by series index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A filled circle.
    Circle,
    /// A filled square.
    Square,
    /// A filled triangle, point up.
    Triangle,
    /// A filled diamond.
    Diamond,
    /// A filled triangle, point down.
    TriangleDown,
    /// An open circle.
    Ring,
}

/// The shapes in the order the series take them.
pub const SHAPES: [Shape; 6] =
    [Shape::Circle, Shape::Square, Shape::Triangle, Shape::Diamond, Shape::TriangleDown, Shape::Ring];

/// The dash pattern of series `i`, scaled by `scale` (pixels per pixel at 1200 px width).
pub fn dash_of(i: usize, scale: f64) -> Option<Vec<f64>> {
    DASHES[i % DASHES.len()].map(|p| p.iter().map(|d| (d * scale).max(1.0)).collect())
}

/// The marker shape of series `i`.
pub fn shape_of(i: usize) -> Shape {
    SHAPES[i % SHAPES.len()]
}

/// Draw marker `shape` of radius `r` pixels at pixel `at`.
pub fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    shape: Shape,
    at: (i32, i32),
    r: i32,
    color: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let fill = color.filled();
    let poly = |pts: Vec<(i32, i32)>| EmptyElement::at(at) + Polygon::new(pts, fill);
    match shape {
        Shape::Circle => root.draw(&Circle::new(at, r, fill)),
        Shape::Ring => root.draw(&Circle::new(at, r, color.stroke_width(1))),
        Shape::Square => {
            let s = (f64::from(r) * 0.85).round() as i32;
            root.draw(&Rectangle::new([(at.0 - s, at.1 - s), (at.0 + s, at.1 + s)], fill))
        }
        Shape::Triangle => root.draw(&poly(vec![(0, -r - 1), (r + 1, r), (-r - 1, r)])),
        Shape::TriangleDown => root.draw(&poly(vec![(0, r + 1), (r + 1, -r), (-r - 1, -r)])),
        Shape::Diamond => root.draw(&poly(vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)])),
    }
}

/// The "on" pieces of polyline `px` under dash `pattern` (on, off, ... lengths in pixels),
/// cut by arc length; the pattern runs on across the vertices.
pub fn dashes(px: &[(i32, i32)], pattern: &[f64]) -> Vec<Vec<(i32, i32)>> {
    let mut out = Vec::new();
    if px.len() < 2 || pattern.is_empty() || pattern.iter().any(|d| !(*d > 0.0)) {
        return vec![px.to_vec()];
    }
    let (mut k, mut left, mut on) = (0usize, pattern[0], true);
    let mut cur: Vec<(f64, f64)> = vec![(f64::from(px[0].0), f64::from(px[0].1))];
    let round = |p: &(f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    for w in px.windows(2) {
        let (mut a, b) = ((f64::from(w[0].0), f64::from(w[0].1)), (f64::from(w[1].0), f64::from(w[1].1)));
        let mut seg = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while seg > left {
            let t = left / seg;
            let cut = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if on {
                cur.push(cut);
                out.push(cur.iter().map(round).collect());
            }
            cur = vec![cut];
            seg -= left;
            a = cut;
            on = !on;
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= seg;
        cur.push(b);
    }
    if on && cur.len() > 1 {
        out.push(cur.iter().map(round).collect());
    }
    out
}

/// `svg` with `stroke-dasharray` added to its series polylines (those of stroke width 2, in
/// the order drawn): the `k`-th gets `patterns[k]`, none where that is `None` or missing.
pub fn dash_svg(svg: &str, patterns: &[Option<Vec<f64>>]) -> String {
    const MARK: &str = "stroke-width=\"2\" points=";
    let mut out = String::with_capacity(svg.len() + 32 * patterns.len());
    let mut rest = svg;
    let mut k = 0;
    while let Some(at) = rest.find(MARK) {
        out.push_str(&rest[..at]);
        if let Some(Some(p)) = patterns.get(k) {
            let list: Vec<String> = p.iter().map(|d| format!("{d:.1}")).collect();
            out.push_str(&format!("stroke-dasharray=\"{}\" ", list.join(" ")));
        }
        out.push_str(MARK);
        rest = &rest[at + MARK.len()..];
        k += 1;
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_follow_the_pattern_along_the_line() {
        // A 30 px line with 10 on, 5 off: on 0-10, off -15, on 15-25, off -30.
        let d = dashes(&[(0, 0), (30, 0)], &[10.0, 5.0]);
        assert_eq!(d, vec![vec![(0, 0), (10, 0)], vec![(15, 0), (25, 0)]]);
        // The pattern runs on across a vertex: 6 px then a corner, then 4 px more of the dash.
        let d = dashes(&[(0, 0), (6, 0), (6, 10)], &[10.0, 5.0]);
        assert_eq!(d[0], vec![(0, 0), (6, 0), (6, 4)]);
        assert_eq!(d[1], vec![(6, 9), (6, 10)]);
        assert_eq!(dashes(&[(0, 0), (5, 5)], &[]), vec![vec![(0, 0), (5, 5)]]);
    }

    #[test]
    fn svg_series_get_their_dash_in_order() {
        let svg = "<polyline stroke-width=\"2\" points=\"a\"/><polyline stroke-width=\"1\" points=\"b\"/>\
                   <polyline stroke-width=\"2\" points=\"c\"/>";
        let out = dash_svg(svg, &[None, Some(vec![14.0, 7.0])]);
        assert_eq!(
            out,
            "<polyline stroke-width=\"2\" points=\"a\"/><polyline stroke-width=\"1\" points=\"b\"/>\
             <polyline stroke-dasharray=\"14.0 7.0\" stroke-width=\"2\" points=\"c\"/>"
        );
    }

    #[test]
    fn series_differ_by_dash_and_shape() {
        for i in 1..DASHES.len() {
            assert_ne!(DASHES[i], DASHES[0]);
            assert_ne!(shape_of(i), shape_of(0));
        }
        assert_eq!(dash_of(0, 1.0), None);
        assert_eq!(dash_of(1, 2.0), Some(vec![28.0, 14.0]));
    }
}
