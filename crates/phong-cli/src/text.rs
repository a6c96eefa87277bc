//! Text on images: the embedded font (Roboto Regular, Apache-2.0, in `assets/fonts/` with its
//! licence) rasterised by `ab_glyph` into 8-bit RGB images, for the labels of contact sheets.
//! No system font is looked up, so a label is the same pixels on every machine.

use crate::image::RgbImage;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};

/// The font's file, embedded in the binary (also handed to `plotters` for the plots' text).
pub static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/Roboto-Regular.ttf");

/// The height of the labels' glyphs in pixels (the font's em at this scale).
pub const TEXT_PX: f32 = 13.0;
/// The height of one line of label text, glyphs and spacing.
pub const LINE_HEIGHT: u32 = 16;

/// The embedded font.
pub fn font() -> Result<FontRef<'static>, String> {
    FontRef::try_from_slice(FONT_BYTES).map_err(|e| format!("the embedded font: {e}"))
}

/// A rectangle of an image that text is drawn into (and clipped to).
#[derive(Clone, Copy, Debug)]
pub struct TextBox {
    /// Left edge, in pixels.
    pub x: u32,
    /// Top edge of the line.
    pub y: u32,
    /// Width available; glyphs beyond it are cut.
    pub width: u32,
}

/// Calls `plot(x, y, coverage)` for every pixel that `text`, set at `px` pixels per em,
/// covers, in coordinates whose origin is the pen's start on the left and the top of the line
/// (the baseline is the font's ascent below it). Glyphs keep their side bearings and kerning.
pub fn rasterise(font: &FontRef<'_>, px: f32, text: &str, mut plot: impl FnMut(i32, i32, f32)) {
    let scaled = font.as_scaled(PxScale::from(px));
    let baseline = scaled.ascent().round();
    let mut caret = 0.0f32;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret += scaled.kern(p, id);
        }
        previous = Some(id);
        let glyph = id.with_scale_and_position(px, point(caret, baseline));
        caret += scaled.h_advance(id);
        if let Some(outline) = font.outline_glyph(glyph) {
            let bounds = outline.px_bounds();
            let (left, top) = (bounds.min.x as i32, bounds.min.y as i32);
            outline.draw(|gx, gy, coverage| plot(left + gx as i32, top + gy as i32, coverage));
        }
    }
}

/// The advance width of `text` at `px` pixels per em, and the line's height (ascent to
/// descent), in pixels.
pub fn line_size(font: &FontRef<'_>, px: f32, text: &str) -> (f32, f32) {
    let scaled = font.as_scaled(PxScale::from(px));
    let mut width = 0.0f32;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            width += scaled.kern(p, id);
        }
        width += scaled.h_advance(id);
        previous = Some(id);
    }
    (width, scaled.ascent() - scaled.descent())
}

/// Draws one line of `text` in `colour` on `image`, [`TEXT_PX`] high and vertically centred
/// in a [`LINE_HEIGHT`] line whose top is `place.y`, from `place.x`, blending each pixel by the
/// glyph's coverage; nothing outside `place` changes.
pub fn draw_line(
    image: &mut RgbImage,
    font: &FontRef<'_>,
    place: TextBox,
    text: &str,
    colour: [u8; 3],
) {
    let (_, height) = line_size(font, TEXT_PX, text);
    let top = place.y as i32 + ((LINE_HEIGHT as f32 - height).max(0.0) / 2.0).round() as i32;
    let right = (place.x + place.width).min(image.width) as i32;
    let bottom = (place.y + LINE_HEIGHT).min(image.height) as i32;
    rasterise(font, TEXT_PX, text, |x, y, coverage| {
        let (x, y) = (place.x as i32 + x, top + y);
        if x >= place.x as i32 && x < right && y >= place.y as i32 && y < bottom {
            image.blend(x as u32, y as u32, colour, coverage);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_changes_pixels_only_inside_its_box() {
        let font = font().unwrap();
        let mut image = RgbImage::filled(120, 40, [0, 0, 0]);
        let place = TextBox {
            x: 10,
            y: 12,
            width: 50,
        };
        draw_line(&mut image, &font, place, "shininess=50 and more", [255; 3]);
        let mut inside = 0;
        for y in 0..image.height {
            for x in 0..image.width {
                let lit = image.pixel(x, y) != [0, 0, 0];
                let in_box = (10..60).contains(&x) && (12..12 + LINE_HEIGHT).contains(&y);
                assert!(!lit || in_box, "pixel ({x}, {y}) outside the box was drawn");
                inside += usize::from(lit);
            }
        }
        assert!(inside > 50, "only {inside} pixels of text");
    }
}
