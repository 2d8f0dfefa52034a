//! The PNG canvas: plotters' bitmap backend, its text drawn by [`font::rasterize`].
//!
//! Every drawing call goes to [`BitMapBackend`] unchanged but text, whose glyphs plotters'
//! `ab_glyph` renderer draws from the pen position without their side bearings and from a
//! top edge rounded toward zero (a period a pixel high and against the digit before it).
//! Paths, circles and polygons, which the bitmap does not draw itself either, keep plotters'
//! defaults, drawn through the delegated lines and pixels as the bitmap's own would be.
//! Text is laid out and anchored exactly as plotters does it (its layout box, anchor and
//! rotation), so labels stay where the figure's layout puts them; only the glyphs within a
//! label move, by at most their bearing.

use plotters::backend::BitMapBackend;
use plotters::prelude::DrawingBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};

use crate::plot::font;

/// A [`BitMapBackend`] whose text is drawn by [`font::rasterize`].
pub struct Bitmap<'a>(pub BitMapBackend<'a>);

type Drawn<E> = Result<(), DrawingErrorKind<E>>;

impl DrawingBackend for Bitmap<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn<Self::ErrorType> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Drawn<Self::ErrorType> {
        self.0.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn<Self::ErrorType> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn<Self::ErrorType> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn<Self::ErrorType> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Drawn<Self::ErrorType> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// As plotters' default (the same layout box, anchor and rotation), the glyphs by
    /// [`font::rasterize`].
    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, style: &T, pos: BackendCoord) -> Drawn<Self::ErrorType> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) =
            style.layout_box(text).map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut drawn = Ok(());
        font::rasterize(text, style.size(), |x, y, coverage| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if drawn.is_ok() && x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                let c = BackendColor { alpha: color.alpha * f64::from(coverage), rgb: color.rgb };
                drawn = self.0.draw_pixel((x, y), c);
            }
        });
        drawn
    }
}
