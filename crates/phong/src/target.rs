//! Render targets: the final image and the per-term images (SPEC §4), their output encodings
//! and PNG bytes.

use glam::Vec3;
use std::fmt;
use std::str::FromStr;

/// One image the renderer can produce.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Aov {
    /// The lit image: ambient + diffuse + specular.
    Final,
    /// `Ia·ka·Ca` alone.
    Ambient,
    /// The diffuse sum alone.
    Diffuse,
    /// The specular sum alone.
    Specular,
    /// `Cd` only ("pixel colours only").
    Unlit,
    /// The shading normal as `0.5·n + 0.5`.
    Normal,
    /// The depth buffer as 16-bit grey, far = white.
    Depth,
}

impl Aov {
    /// Every per-term image, in the order `--aov all` writes them.
    pub const TERMS: [Aov; 6] = [
        Aov::Ambient,
        Aov::Diffuse,
        Aov::Specular,
        Aov::Unlit,
        Aov::Normal,
        Aov::Depth,
    ];

    /// The name used on the command line and in file names (`out.diffuse.png`).
    pub fn name(self) -> &'static str {
        match self {
            Aov::Final => "final",
            Aov::Ambient => "ambient",
            Aov::Diffuse => "diffuse",
            Aov::Specular => "specular",
            Aov::Unlit => "unlit",
            Aov::Normal => "normal",
            Aov::Depth => "depth",
        }
    }
}

impl fmt::Display for Aov {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Aov {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        [Aov::Final]
            .into_iter()
            .chain(Aov::TERMS)
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                format!("unknown image '{s}': expected ambient, diffuse, specular, unlit, normal, depth or all")
            })
    }
}

/// How linear values become 8-bit codes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// `round(255·clamp(I))`: the value as computed (the default).
    #[default]
    Linear,
    /// The sRGB transfer function first.
    Srgb,
}

/// The sRGB opto-electronic transfer function (IEC 61966-2-1) of a value in [0, 1].
pub fn srgb_encode(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// `round(255·v)` of a value clamped to [0, 1] after the encoding's transfer function.
pub fn quantize(v: f32, encoding: Encoding) -> u8 {
    let c = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    let e = match encoding {
        Encoding::Linear => c,
        Encoding::Srgb => srgb_encode(c),
    };
    (e * 255.0).round() as u8
}

/// Linear values of 8 pixels to 8-bit codes (0..=255, as `u32` lanes), exactly as [`quantize`]
/// with [`Encoding::Linear`] but without a call or a float → int conversion per lane, so it
/// vectorises.
#[inline(always)]
pub fn quantize_linear_lanes(v: &[f32; 8]) -> [u32; 8] {
    const MAGIC: f32 = 12_582_912.0; // 1.5·2²³: adding it leaves an integer in the low bits
    let mut out = [0u32; 8];
    for (i, code) in out.iter_mut().enumerate() {
        // max/min map NaN to 0 and clamp, as quantize's explicit NaN test and clamp do
        // (`clamp` would keep the NaN).
        #[allow(clippy::manual_clamp)]
        let x = v[i].max(0.0).min(1.0) * 255.0;
        // x + MAGIC rounds x to the nearest integer, ties to even; round() takes ties away
        // from zero, so a tie (x exactly halfway, seen as x − r = ½ exactly) adds one.
        let t = x + MAGIC;
        let r = t - MAGIC;
        let tie = (x - r == 0.5) as u32;
        *code = t.to_bits() - MAGIC.to_bits() + tie;
    }
    out
}

/// Packs 8-bit red, green and blue into one [`Frame::rgba`] word (alpha 255).
#[inline(always)]
pub fn pack_rgba(r: u32, g: u32, b: u32) -> u32 {
    r | g << 8 | b << 16 | 0xff00_0000
}

/// A rendered frame, row 0 at the top: the final image as 8-bit RGBA words, and the images that
/// were requested besides it (linear, unclamped colour; window depth).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The final image, one word per pixel: the 8-bit codes in [`Frame::encoding`] of red
    /// (lowest byte), green and blue, and alpha 255 (see [`pack_rgba`]); the background where
    /// nothing was drawn. One aligned word per pixel lets the renderer store 8 pixels at once.
    pub rgba: Vec<u32>,
    /// How [`Frame::rgba`] was encoded (the world's encoding).
    pub encoding: Encoding,
    /// Window-space depth, 1.0 (far) where nothing was drawn; empty unless [`Aov::Depth`] was
    /// requested.
    pub depth: Vec<f32>,
    /// Requested linear colour images (`Final`, `Ambient`, `Diffuse`, `Specular`, `Unlit`,
    /// `Normal`), in the order requested.
    pub layers: Vec<(Aov, Vec<Vec3>)>,
    /// The renderer's working memory, kept for the next frame rendered into this one.
    pub(crate) scratch: crate::render::Scratch,
}

/// Why an image could not be produced from a frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ImageError {
    /// The frame does not hold this image (it was not requested when rendering).
    Missing(Aov),
    /// The final image was rendered in another encoding (and its linear values were not kept).
    Encoding(Encoding),
    /// The PNG encoder refused the image.
    Png(String),
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImageError::Missing(aov) => write!(f, "the '{aov}' image was not rendered"),
            ImageError::Encoding(e) => write!(
                f,
                "the final image was rendered {e:?}-encoded; request the 'final' layer to re-encode it"
            ),
            ImageError::Png(msg) => write!(f, "PNG encoding failed: {msg}"),
        }
    }
}

impl std::error::Error for ImageError {}

impl Frame {
    /// Prepares the frame for a `width × height` render in `encoding` with `layers`. Buffers
    /// are reused when their size is right; the renderer then writes every pixel of each.
    pub(crate) fn reset(&mut self, width: u32, height: u32, encoding: Encoding, layers: &[Aov]) {
        let len = width as usize * height as usize;
        self.width = width;
        self.height = height;
        self.encoding = encoding;
        if self.rgba.len() != len {
            // Zeroed pages from the allocator: the first write faults them in, in parallel.
            self.rgba = vec![0; len];
        }
        if !layers.contains(&Aov::Depth) {
            self.depth = Vec::new();
        } else if self.depth.len() != len {
            self.depth = vec![1.0; len];
        }
        let mut colour: Vec<Aov> = Vec::new();
        for &aov in layers {
            if aov != Aov::Depth && !colour.contains(&aov) {
                colour.push(aov);
            }
        }
        self.layers.retain(|(a, _)| colour.contains(a));
        for &aov in &colour {
            if !self.layers.iter().any(|(a, _)| *a == aov) {
                self.layers.push((aov, Vec::new()));
            }
        }
        self.layers
            .sort_by_key(|(a, _)| colour.iter().position(|l| l == a));
        for (_, buf) in &mut self.layers {
            if buf.len() != len {
                *buf = vec![Vec3::ZERO; len];
            }
        }
    }

    /// The linear colour buffer of `aov`, if it was requested.
    pub fn layer(&self, aov: Aov) -> Option<&[Vec3]> {
        self.layers
            .iter()
            .find(|(a, _)| *a == aov)
            .map(|(_, buf)| buf.as_slice())
    }

    /// 8-bit RGB bytes of a colour image, row-major from the top.
    pub fn rgb8(&self, aov: Aov, encoding: Encoding) -> Result<Vec<u8>, ImageError> {
        match self.layer(aov) {
            Some(buf) => Ok(buf
                .iter()
                .flat_map(|c| c.to_array().map(|v| quantize(v, encoding)))
                .collect()),
            None if aov == Aov::Final && encoding == self.encoding => Ok(self
                .rgba
                .iter()
                .flat_map(|w| [*w as u8, (w >> 8) as u8, (w >> 16) as u8])
                .collect()),
            None if aov == Aov::Final => Err(ImageError::Encoding(self.encoding)),
            None => Err(ImageError::Missing(aov)),
        }
    }

    /// 16-bit depth codes `round(65535·z)`, far = 65535.
    pub fn depth16(&self) -> Vec<u16> {
        self.depth
            .iter()
            .map(|z| (z.clamp(0.0, 1.0) * 65535.0).round() as u16)
            .collect()
    }

    /// PNG file bytes of one image: 8-bit RGB for colour images, 16-bit grey for `Depth`.
    pub fn png(&self, aov: Aov, encoding: Encoding) -> Result<Vec<u8>, ImageError> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, self.width, self.height);
        let data = if aov == Aov::Depth {
            enc.set_color(png::ColorType::Grayscale);
            enc.set_depth(png::BitDepth::Sixteen);
            if self.depth.len() != self.width as usize * self.height as usize {
                return Err(ImageError::Missing(Aov::Depth));
            }
            self.depth16()
                .iter()
                .flat_map(|d| d.to_be_bytes())
                .collect()
        } else {
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            self.rgb8(aov, encoding)?
        };
        if encoding == Encoding::Srgb && aov != Aov::Depth {
            enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        let png_err = |e: png::EncodingError| ImageError::Png(e.to_string());
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(&data).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantize_rounds_and_clamps() {
        assert_eq!(quantize(0.5, Encoding::Linear), 128);
        assert_eq!(quantize(0.498, Encoding::Linear), 127);
        assert_eq!(quantize(-1.0, Encoding::Linear), 0);
        assert_eq!(quantize(7.0, Encoding::Linear), 255);
        assert_eq!(quantize(f32::NAN, Encoding::Linear), 0);
    }

    #[test]
    fn lane_quantizer_matches_quantize() {
        let mut values = vec![
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            2.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.49999997 / 255.0,
            0.5 / 255.0,
            1.5 / 255.0,
            254.5 / 255.0,
        ];
        // Every code's rounding boundary and its float neighbours, and a sweep.
        for k in 0..=255u32 {
            let b = (k as f32 + 0.5) / 255.0;
            values.extend([
                b,
                f32::from_bits(b.to_bits() - 1),
                f32::from_bits(b.to_bits() + 1),
            ]);
        }
        values.extend((0..200_000).map(|i| i as f32 / 190_000.0 - 0.02));
        for chunk in values.chunks(8) {
            let mut lanes = [0.0; 8];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let got = quantize_linear_lanes(&lanes);
            for (i, &v) in lanes.iter().enumerate() {
                assert_eq!(got[i], quantize(v, Encoding::Linear) as u32, "{v:e}");
            }
        }
    }

    #[test]
    fn srgb_matches_reference_points() {
        assert_eq!(quantize(0.5, Encoding::Srgb), 188);
        assert_eq!(quantize(0.0, Encoding::Srgb), 0);
        assert_eq!(quantize(1.0, Encoding::Srgb), 255);
        assert_eq!(quantize(0.216, Encoding::Srgb), 128);
        assert_eq!(quantize(0.214, Encoding::Srgb), 127);
    }
}
