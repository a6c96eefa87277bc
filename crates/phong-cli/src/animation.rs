//! Animations as files: APNG (the `png` crate's animation chunks: lossless, every frame in
//! full) and GIF (each frame quantised to its own 256-colour palette by NeuQuant, looping
//! forever). Both encoders are pure functions of the frames, so the same frames give the same
//! bytes.

use crate::image::RgbImage;
use rayon::prelude::*;

/// Frames of equal size shown at a fixed rate, looping.
pub struct Animation {
    /// The frames, in order; all the same size.
    pub frames: Vec<RgbImage>,
    /// Frames per second.
    pub fps: u16,
}

/// NeuQuant's sampling factor for GIF palettes (1 = best and slowest, 30 = fastest); 10 is
/// the gif crate's suggestion, and a palette per frame keeps smooth shading smooth.
const GIF_QUANTISER_SPEED: i32 = 10;

impl Animation {
    fn size(&self) -> Result<(u32, u32), String> {
        let first = self
            .frames
            .first()
            .ok_or("an animation needs at least one frame")?;
        if self
            .frames
            .iter()
            .any(|f| (f.width, f.height) != (first.width, first.height))
        {
            return Err("the frames of an animation differ in size".into());
        }
        Ok((first.width, first.height))
    }

    /// The animation as an animated PNG, each frame shown for `1/fps` s, looping forever.
    pub fn apng(&self) -> Result<Vec<u8>, String> {
        let (width, height) = self.size()?;
        let count = u32::try_from(self.frames.len()).map_err(|e| e.to_string())?;
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let fail = |e: png::EncodingError| format!("APNG: {e}");
        encoder.set_animated(count, 0).map_err(fail)?;
        encoder.set_frame_delay(1, self.fps).map_err(fail)?;
        let mut writer = encoder.write_header().map_err(fail)?;
        for frame in &self.frames {
            writer.write_image_data(&frame.pixels).map_err(fail)?;
        }
        writer.finish().map_err(fail)?;
        Ok(out)
    }

    /// The animation as a GIF looping forever. GIF delays are whole hundredths of a second:
    /// `round(100/fps)`, at least 1. Frames are quantised in parallel.
    pub fn gif(&self) -> Result<Vec<u8>, String> {
        let (width, height) = self.size()?;
        let too_big = || format!("GIF: {width}x{height} is larger than 65535 pixels a side");
        let (w, h) = (
            u16::try_from(width).map_err(|_| too_big())?,
            u16::try_from(height).map_err(|_| too_big())?,
        );
        let delay = (100.0 / f64::from(self.fps)).round().max(1.0) as u16;
        let frames: Vec<gif::Frame<'static>> = self
            .frames
            .par_iter()
            .map(|f| {
                let mut frame = gif::Frame::from_rgb_speed(w, h, &f.pixels, GIF_QUANTISER_SPEED);
                frame.delay = delay;
                frame
            })
            .collect();
        let mut out = Vec::new();
        let fail = |e: gif::EncodingError| format!("GIF: {e}");
        let mut encoder = gif::Encoder::new(&mut out, w, h, &[]).map_err(fail)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(fail)?;
        for frame in &frames {
            encoder.write_frame(frame).map_err(fail)?;
        }
        encoder.into_inner().map_err(fail)?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(n: u8) -> Animation {
        Animation {
            frames: (0..n)
                .map(|i| RgbImage::filled(8, 5, [i * 40, 100, 200 - i * 40]))
                .collect(),
            fps: 10,
        }
    }

    #[test]
    fn apng_has_every_frame() {
        let bytes = frames(3).apng().unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let reader = decoder.read_info().unwrap();
        let control = reader.info().animation_control.unwrap();
        assert_eq!(control.num_frames, 3);
        assert_eq!(control.num_plays, 0);
    }

    #[test]
    fn gif_has_every_frame_with_its_delay() {
        let bytes = frames(4).gif().unwrap();
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(std::io::Cursor::new(bytes)).unwrap();
        let mut count = 0;
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            assert_eq!((frame.width, frame.height, frame.delay), (8, 5, 10));
            count += 1;
        }
        assert_eq!(count, 4);
    }

    #[test]
    fn frames_of_different_sizes_are_refused() {
        let mut a = frames(2);
        a.frames.push(RgbImage::filled(3, 3, [0; 3]));
        assert!(a.apng().is_err() && a.gif().is_err());
    }
}
