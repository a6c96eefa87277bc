//! [`RgbImage`]: an 8-bit RGB picture the CLI composes (contact sheets) and encodes as PNG.

/// 8-bit RGB pixels, row-major from the top row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3·width·height` bytes: r, g, b of each pixel.
    pub pixels: Vec<u8>,
}

impl RgbImage {
    /// An image of one colour.
    pub fn filled(width: u32, height: u32, colour: [u8; 3]) -> RgbImage {
        let count = width as usize * height as usize;
        RgbImage {
            width,
            height,
            pixels: colour.repeat(count),
        }
    }

    /// The colour at (x, y).
    #[cfg(test)]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = self.offset(x, y);
        [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]
    }

    fn offset(&self, x: u32, y: u32) -> usize {
        3 * (y as usize * self.width as usize + x as usize)
    }

    /// Mixes `colour` into (x, y) by `alpha` ∈ [0, 1] (values outside are clamped).
    pub fn blend(&mut self, x: u32, y: u32, colour: [u8; 3], alpha: f32) {
        let a = alpha.clamp(0.0, 1.0);
        let i = self.offset(x, y);
        for (channel, &c) in self.pixels[i..i + 3].iter_mut().zip(&colour) {
            let mixed = f32::from(*channel) * (1.0 - a) + f32::from(c) * a;
            *channel = mixed.round() as u8;
        }
    }

    /// Copies `src` with its top-left corner at (x, y); the part outside `self` is dropped.
    pub fn blit(&mut self, src: &RgbImage, x: u32, y: u32) {
        let w = src.width.min(self.width.saturating_sub(x)) as usize;
        for row in 0..src.height.min(self.height.saturating_sub(y)) {
            let from = src.offset(0, row);
            let to = self.offset(x, y + row);
            self.pixels[to..to + 3 * w].copy_from_slice(&src.pixels[from..from + 3 * w]);
        }
    }

    /// The image as PNG file bytes (8-bit RGB, the png crate's default compression: the same
    /// pixels always give the same bytes).
    pub fn png(&self) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer
            .write_image_data(&self.pixels)
            .map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blit_copies_inside_and_clips_at_the_edges() {
        let mut dst = RgbImage::filled(4, 3, [0, 0, 0]);
        let src = RgbImage::filled(2, 2, [9, 8, 7]);
        dst.blit(&src, 3, 2);
        assert_eq!(dst.pixel(3, 2), [9, 8, 7]);
        assert_eq!(dst.pixel(2, 2), [0, 0, 0]);
        assert_eq!(dst.pixel(3, 1), [0, 0, 0]);
    }

    #[test]
    fn blend_mixes_by_coverage() {
        let mut image = RgbImage::filled(1, 1, [0, 100, 200]);
        image.blend(0, 0, [200, 100, 0], 0.5);
        assert_eq!(image.pixel(0, 0), [100, 100, 100]);
    }
}
