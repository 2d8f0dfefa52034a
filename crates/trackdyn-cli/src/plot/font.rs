//! The font of every plot, compiled into the binary.
//!
//! DejaVu Sans 2.37 (Bitstream Vera licence with the Arev extension, `assets/fonts/` beside
//! `LICENSE-DejaVu.txt`), registered with plotters' `ab_glyph` renderer under the family name
//! `sans-serif`. Nothing is looked up on the system: no fontconfig, no freetype, so plots work
//! on a bare machine and look the same everywhere. In SVG output the text stays text
//! (`font-family="sans-serif"`), laid out with this font's metrics. In PNG output the glyphs
//! are drawn by [`rasterize`] (through [`crate::plot::bitmap`]), which places each where the
//! font puts it.

use std::sync::{Once, OnceLock};

use ab_glyph::{Font, FontRef, ScaleFont, point};
use plotters::style::FontStyle;

/// The family name the plots ask for.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Register the embedded font once; later calls do nothing.
pub fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a known-good TTF; a failure here is a build defect, caught by the tests.
        if plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_err() {
            panic!("the embedded DejaVu Sans font cannot be parsed");
        }
    });
}

/// The embedded font, parsed once.
fn dejavu() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded DejaVu Sans font parses"))
}

/// Draw `text` at `size` pixels (plotters' font size: the font's ascent to descent), telling
/// `pixel(x, y, coverage)` of every pixel a glyph covers, coverage in (0, 1], in plotters'
/// layout box of the text: the pen starts at x = 0 and advances as plotters measures the
/// text (each glyph's advance, and the font's kerning between neighbours), with the baseline
/// at y = size/2, where plotters' own renderer puts it.
///
/// Unlike plotters' renderer, which draws each glyph's pixels from the pen position and from
/// a top edge rounded toward zero, each glyph is drawn at its place: its left side bearing
/// kept and its outline rasterised at the pen's sub-pixel position on the one baseline. A
/// period then sits on the baseline between its neighbours, not a pixel high and against the
/// digit before it.
pub fn rasterize(text: &str, size: f64, mut pixel: impl FnMut(i32, i32, f32)) {
    let font = dejavu().as_scaled(size as f32);
    let baseline = size as f32 / 2.0;
    let mut pen = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            pen += font.kern(p, id);
        }
        let glyph = id.with_scale_and_position(font.scale(), point(pen, baseline));
        if let Some(outline) = font.outline_glyph(glyph) {
            let at = outline.px_bounds().min;
            outline.draw(|x, y, c| pixel(at.x as i32 + x as i32, at.y as i32 + y as i32, c));
        }
        pen += font.h_advance(id);
        prev = Some(id);
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;

    /// The coverage of each pixel `text` at `size` covers.
    fn coverage(text: &str, size: f64) -> BTreeMap<(i32, i32), f32> {
        let mut px = BTreeMap::new();
        rasterize(text, size, |x, y, c| {
            px.insert((x, y), c);
        });
        px
    }

    /// One glyph's ink, from the columns first..=last.
    struct Ink {
        first: i32,
        last: i32,
    }

    /// The glyphs of a text whose glyphs do not touch: the runs of adjacent columns holding
    /// ink, left to right.
    fn glyphs(px: &BTreeMap<(i32, i32), f32>) -> Vec<Ink> {
        let mut cols: Vec<i32> = px.iter().filter(|(_, c)| **c > 0.1).map(|(p, _)| p.0).collect();
        cols.sort_unstable();
        cols.dedup();
        let mut runs: Vec<Ink> = Vec::new();
        for x in cols {
            match runs.last_mut() {
                Some(r) if r.last + 1 == x => r.last = x,
                _ => runs.push(Ink { first: x, last: x }),
            }
        }
        runs
    }

    /// The most coverage of a pixel where `keep(x, y)`.
    fn most(px: &BTreeMap<(i32, i32), f32>, keep: impl Fn(i32, i32) -> bool) -> f32 {
        px.iter().filter(|(p, _)| keep(p.0, p.1)).map(|(_, c)| *c).fold(0.0, f32::max)
    }

    /// Where a glyph's ink ends, to a fraction of a pixel: its outermost row or column plus
    /// the coverage of that row or column (a straight edge covering a pixel by the fraction c
    /// ends c into it).
    fn right_edge(px: &BTreeMap<(i32, i32), f32>, g: &Ink) -> f32 {
        g.last as f32 + most(px, |x, _| x == g.last)
    }

    fn left_edge(px: &BTreeMap<(i32, i32), f32>, g: &Ink) -> f32 {
        g.first as f32 + 1.0 - most(px, |x, _| x == g.first)
    }

    fn bottom_edge(px: &BTreeMap<(i32, i32), f32>, g: &Ink) -> f32 {
        let inside = |x: i32| x >= g.first && x <= g.last;
        let y = px.iter().filter(|(p, c)| inside(p.0) && **c > 0.1).map(|(p, _)| p.1).max().expect("ink");
        y as f32 + most(px, |x, yy| inside(x) && yy == y)
    }

    /// In "0.0" the period sits on the baseline with the zeros, and midway between them:
    /// DejaVu Sans draws the period centred in its advance and the zero centred in its own,
    /// and the zero's overshoot below the baseline is about 0.01 em (under 0.4 px at 40 px).
    /// So where each glyph is drawn at its bearing on the baseline, the ink's edges (to a
    /// fraction of a pixel) put the period's bottom within half a pixel of the zeros' and the
    /// gaps on either side of it within half a pixel of each other (they come out within
    /// 0.1 px). With plotters' own renderer, which ignores the bearings and rounds each glyph's
    /// top toward zero, this test fails at every size: the period touches the zero before it
    /// up to 15 px, sits 1.2 px high at 19.5 px, and has gaps of 4.1 and 7.1 px at 40 px. The
    /// sizes are those of the plots' tick labels and notes (1200 × 800 px) and larger.
    #[test]
    fn a_period_sits_on_the_baseline_midway_between_its_digits() {
        for size in [11.0, 12.5, 13.0, 15.0, 19.5, 40.0] {
            let px = coverage("0.0", size);
            let g = glyphs(&px);
            assert_eq!(g.len(), 3, "three glyphs apart at {size} px");
            let left = left_edge(&px, &g[1]) - right_edge(&px, &g[0]);
            let right = left_edge(&px, &g[2]) - right_edge(&px, &g[1]);
            assert!((left - right).abs() <= 0.5, "gaps of {left} and {right} px beside the period at {size} px");
            let (zero, dot) = (bottom_edge(&px, &g[0]), bottom_edge(&px, &g[1]));
            assert!((zero - dot).abs() <= 0.5, "the period's bottom at {dot}, the zero's at {zero} ({size} px)");
        }
    }

    /// The pen advances as plotters lays the text out (its box is what centres and aligns a
    /// label): the ink of a text lies within its advance, give or take the first and last
    /// glyphs' bearings (under 0.15 em, 3 px at 20 px).
    #[test]
    fn the_ink_lies_in_the_advance_plotters_measures() {
        register();
        let text = "Impact factor [-] 0.08";
        let size = 20.0;
        let font = plotters::style::FontDesc::new(plotters::style::FontFamily::Name(FAMILY), size, FontStyle::Normal);
        let ((x0, _), (x1, _)) = font.layout_box(text).expect("layout");
        let g = glyphs(&coverage(text, size));
        let (first, last) = (g.first().expect("ink").first, g.last().expect("ink").last);
        assert!(first >= x0 && first <= x0 + 3, "ink starts at {first}, the box at {x0}");
        assert!(last <= x1 && last >= x1 - 3, "ink ends at {last}, the box at {x1}");
    }
}
