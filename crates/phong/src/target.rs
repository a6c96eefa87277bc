//! Render targets: the final image and the per-term images (SPEC §4), and their PNG bytes.

use crate::color::{Encoding, quantize};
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
    /// The distance from the eye along the view axis as 16-bit grey, linear from the near
    /// plane (black) to the far plane (white): the depth buffer made readable.
    DepthLinear,
    /// The mean visibility of the shadow-casting lights (SPEC §7) as 8-bit grey.
    Shadow,
}

impl Aov {
    /// Every per-term image, in the order `--aov all` writes them.
    pub const TERMS: [Aov; 8] = [
        Aov::Ambient,
        Aov::Diffuse,
        Aov::Specular,
        Aov::Unlit,
        Aov::Normal,
        Aov::Depth,
        Aov::DepthLinear,
        Aov::Shadow,
    ];

    /// Whether this image is made from the depth buffer (and so needs it kept).
    pub fn from_depth(self) -> bool {
        matches!(self, Aov::Depth | Aov::DepthLinear)
    }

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
            Aov::DepthLinear => "depth_linear",
            Aov::Shadow => "shadow",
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
                format!("unknown image '{s}': expected ambient, diffuse, specular, unlit, normal, depth, depth_linear, shadow or all")
            })
    }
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
    /// (lowest byte), green and blue, and alpha 255 (see [`crate::color::pack_rgba`]); the background where
    /// nothing was drawn. One aligned word per pixel lets the renderer store 8 pixels at once.
    pub rgba: Vec<u32>,
    /// How [`Frame::rgba`] was encoded (the world's encoding).
    pub encoding: Encoding,
    /// Window-space depth, 1.0 (far) where nothing was drawn; empty unless [`Aov::Depth`] or
    /// [`Aov::DepthLinear`] was requested.
    pub depth: Vec<f32>,
    /// The camera's near and far plane distances, which map window depth back to distance.
    pub depth_range: [f32; 2],
    /// Requested linear colour images (`Final`, `Ambient`, `Diffuse`, `Specular`, `Unlit`,
    /// `Normal`), in the order requested.
    pub layers: Vec<(Aov, Vec<Vec3>)>,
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
    /// Prepares the frame for a `width × height` render in `encoding` with `layers`, by a
    /// camera of near and far planes `depth_range`. Buffers are reused when their size is
    /// right; the renderer then writes every pixel of each.
    pub(crate) fn reset(
        &mut self,
        [width, height]: [u32; 2],
        encoding: Encoding,
        layers: &[Aov],
        depth_range: [f32; 2],
    ) {
        let len = width as usize * height as usize;
        self.width = width;
        self.height = height;
        self.encoding = encoding;
        self.depth_range = depth_range;
        if self.rgba.len() != len {
            // Zeroed pages from the allocator: the first write faults them in, in parallel.
            self.rgba = vec![0; len];
        }
        if !layers.iter().any(|a| a.from_depth()) {
            self.depth = Vec::new();
        } else if self.depth.len() != len {
            self.depth = vec![1.0; len];
        }
        let mut colour: Vec<Aov> = Vec::new();
        for &aov in layers {
            if !aov.from_depth() && !colour.contains(&aov) {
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
        sixteen_bit(&self.depth)
    }

    /// The distance along the view axis of each pixel's depth, as a fraction of the way from
    /// the near plane (0) to the far plane (1; also where nothing was drawn). Window depth
    /// `z` is OpenGL's: `z_ndc = 2z − 1`, `d = 2nf / (f + n − z_ndc·(f − n))`.
    pub fn linear_depth(&self) -> Vec<f32> {
        let [n, f] = self.depth_range.map(f64::from);
        self.depth
            .iter()
            .map(|&z| {
                let ndc = 2.0 * f64::from(z) - 1.0;
                let d = 2.0 * n * f / (f + n - ndc * (f - n));
                ((d - n) / (f - n)).clamp(0.0, 1.0) as f32
            })
            .collect()
    }

    /// PNG file bytes of one image: 8-bit RGB for colour images, 16-bit grey for `Depth` and
    /// `DepthLinear`,
    /// 8-bit grey `round(255·v)` for `Shadow` (a visibility, not a colour: never sRGB-encoded).
    pub fn png(&self, aov: Aov, encoding: Encoding) -> Result<Vec<u8>, ImageError> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, self.width, self.height);
        let data = if aov.from_depth() {
            enc.set_color(png::ColorType::Grayscale);
            enc.set_depth(png::BitDepth::Sixteen);
            if self.depth.len() != self.width as usize * self.height as usize {
                return Err(ImageError::Missing(aov));
            }
            let codes = match aov {
                Aov::Depth => self.depth16(),
                _ => sixteen_bit(&self.linear_depth()),
            };
            codes.iter().flat_map(|d| d.to_be_bytes()).collect()
        } else if aov == Aov::Shadow {
            enc.set_color(png::ColorType::Grayscale);
            enc.set_depth(png::BitDepth::Eight);
            let layer = self
                .layer(Aov::Shadow)
                .ok_or(ImageError::Missing(Aov::Shadow))?;
            layer
                .iter()
                .map(|v| quantize(v.x, Encoding::Linear))
                .collect()
        } else {
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            self.rgb8(aov, encoding)?
        };
        if encoding == Encoding::Srgb && !aov.from_depth() && aov != Aov::Shadow {
            enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        let png_err = |e: png::EncodingError| ImageError::Png(e.to_string());
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(&data).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
        Ok(out)
    }
}

/// 16-bit codes `round(65535·v)` of values clamped to [0, 1].
fn sixteen_bit(values: &[f32]) -> Vec<u16> {
    values
        .iter()
        .map(|v| (v.clamp(0.0, 1.0) * 65535.0).round() as u16)
        .collect()
}
