//! PNG and JPEG decoding into [`TextureImage`]s, with the image size checked from the header
//! before any texel memory is allocated.

use super::TextureImage;
use std::fmt;
use std::path::{Path, PathBuf};

/// The largest texture side accepted (texels), as for rendered images.
pub const MAX_TEXTURE_SIDE: u32 = 16384;
/// The most texels accepted in one texture (a 8192 × 8192 image).
pub const MAX_TEXTURE_PIXELS: u64 = 8192 * 8192;

/// Why a texture could not be read.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureError {
    /// The file (or embedded image) concerned.
    pub source: PathBuf,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TextureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.source.display(), self.message)
    }
}

impl std::error::Error for TextureError {}

/// Reads and decodes the PNG or JPEG image at `path`.
pub fn load_texture(path: &Path) -> Result<TextureImage, TextureError> {
    let bytes = std::fs::read(path).map_err(|e| TextureError {
        source: path.to_path_buf(),
        message: format!("cannot read the texture: {e}"),
    })?;
    decode_texture(&bytes, &path.to_string_lossy())
}

/// Decodes PNG or JPEG `bytes` (told apart by their signature); `source` names them in errors.
pub fn decode_texture(bytes: &[u8], source: &str) -> Result<TextureImage, TextureError> {
    let fail = |message: String| TextureError {
        source: PathBuf::from(source),
        message,
    };
    let decoded = if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        decode_png(bytes)
    } else if bytes.starts_with(&[0xff, 0xd8]) {
        decode_jpeg(bytes)
    } else {
        Err("not a PNG or JPEG image (unknown signature)".to_string())
    };
    let Decoded {
        width,
        height,
        mut texels,
    } = decoded.map_err(fail)?;
    // Files store rows top to bottom; v = 0 is the bottom row (SPEC §6).
    let w = width as usize;
    for row in 0..height as usize / 2 {
        let mirror = height as usize - 1 - row;
        let (top, bottom) = texels.split_at_mut(mirror * w);
        top[row * w..(row + 1) * w].swap_with_slice(&mut bottom[..w]);
    }
    Ok(TextureImage {
        source: source.to_string(),
        width,
        height,
        texels: std::mem::take(&mut texels),
    })
}

/// `image` as an 8-bit RGB PNG (rows top first, as files store them).
pub fn encode_png(image: &TextureImage) -> Vec<u8> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let w = image.width as usize;
    let rows: Vec<u8> = (image.texels.chunks_exact(w).rev())
        .flat_map(|row| row.iter().flatten().copied())
        .collect();
    // Writing into memory fails only on a size mismatch, which the image's invariant excludes.
    let written = encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(&rows));
    debug_assert!(written.is_ok(), "{written:?}");
    out
}

/// Texels top row first, as decoded.
struct Decoded {
    width: u32,
    height: u32,
    texels: Vec<[u8; 3]>,
}

/// Checks that `len` bytes can hold a `width × height` image whose format needs at least
/// `bits_per_pixel` bits of data per texel: a header claiming more texels than its data can
/// describe is refused before the texels are allocated (a 148-byte JPEG claiming 4096 × 5632).
fn check_data(len: usize, width: u64, height: u64, bits_per_pixel: f64) -> Result<(), String> {
    let least = (width as f64 * height as f64 * bits_per_pixel / 8.0).floor();
    if (len as f64) < least {
        return Err(format!(
            "the file is too short for its {width} x {height} texels ({len} bytes)"
        ));
    }
    Ok(())
}

/// Checks a size a header claims (see [`MAX_TEXTURE_SIDE`], [`MAX_TEXTURE_PIXELS`]).
fn check_size(width: u64, height: u64) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("the image is empty ({width} x {height})"));
    }
    let side = u64::from(MAX_TEXTURE_SIDE);
    if width > side || height > side || width * height > MAX_TEXTURE_PIXELS {
        return Err(format!(
            "the image is {width} x {height}; textures may have at most {side} texels a side \
             and {MAX_TEXTURE_PIXELS} in all"
        ));
    }
    Ok(())
}

fn decode_png(bytes: &[u8]) -> Result<Decoded, String> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    // Palettes and low bit depths expanded, 16-bit channels reduced to 8.
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let header = decoder
        .read_header_info()
        .map_err(|e| format!("invalid PNG: {e}"))?;
    let (w, h) = (u64::from(header.width), u64::from(header.height));
    check_size(w, h)?;
    // Deflate compresses at most 1032 : 1, and every row holds at least one bit a texel.
    check_data(bytes.len(), w, h, 1.0 / 1032.0)?;
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("invalid PNG: {e}"))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("invalid PNG: {e}"))?;
    let channels = match frame.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err("invalid PNG: unexpanded palette".to_string()),
    };
    let (w, h) = (frame.width as usize, frame.height as usize);
    let mut texels = Vec::with_capacity(w * h);
    for row in buf[..frame.buffer_size()].chunks_exact(frame.line_size) {
        for px in row[..w * channels].chunks_exact(channels) {
            texels.push(match channels {
                1 | 2 => [px[0]; 3],
                _ => [px[0], px[1], px[2]],
            });
        }
    }
    Ok(Decoded {
        width: frame.width,
        height: frame.height,
        texels,
    })
}

fn decode_jpeg(bytes: &[u8]) -> Result<Decoded, String> {
    let mut decoder = jpeg_decoder::Decoder::new(std::io::Cursor::new(bytes));
    decoder
        .read_info()
        .map_err(|e| format!("invalid JPEG: {e}"))?;
    let info = decoder
        .info()
        .ok_or_else(|| "invalid JPEG: no frame header".to_string())?;
    let (w, h) = (u64::from(info.width), u64::from(info.height));
    check_size(w, h)?;
    // Every 8 × 8 block takes at least one bit of entropy-coded data.
    check_data(bytes.len(), w, h, 1.0 / 64.0)?;
    decoder.set_max_decoding_buffer_size((MAX_TEXTURE_PIXELS * 4) as usize);
    let data = decoder.decode().map_err(|e| format!("invalid JPEG: {e}"))?;
    let (w, h) = (info.width as usize, info.height as usize);
    let texels: Vec<[u8; 3]> = match info.pixel_format {
        jpeg_decoder::PixelFormat::L8 => data.iter().map(|&g| [g; 3]).collect(),
        jpeg_decoder::PixelFormat::L16 => data.chunks_exact(2).map(|g| [g[0]; 3]).collect(),
        jpeg_decoder::PixelFormat::RGB24 => {
            (data.chunks_exact(3)).map(|c| [c[0], c[1], c[2]]).collect()
        }
        // Adobe CMYK as the decoder gives it (inverted): RGB = (255 − C)(255 − K) / 255.
        jpeg_decoder::PixelFormat::CMYK32 => (data.chunks_exact(4))
            .map(|c| {
                let k = 255 - u16::from(c[3]);
                [0, 1, 2].map(|i| ((255 - u16::from(c[i])) * k / 255) as u8)
            })
            .collect(),
    };
    if texels.len() < w * h {
        return Err("invalid JPEG: fewer texels than its size".to_string());
    }
    Ok(Decoded {
        width: u32::from(info.width),
        height: u32::from(info.height),
        texels: texels[..w * h].to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A PNG of `w × h` RGB texels from `f(x, y)` (y = 0 the top row, as files store it).
    pub(crate) fn png_bytes(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().unwrap();
        let mut data = Vec::new();
        for y in 0..h {
            for x in 0..w {
                data.extend_from_slice(&f(x, y));
            }
        }
        writer.write_image_data(&data).unwrap();
        drop(writer);
        out
    }

    #[test]
    fn png_rows_are_stored_bottom_up() {
        let bytes = png_bytes(2, 3, |x, y| [x as u8, y as u8, 7]);
        let image = decode_texture(&bytes, "t.png").unwrap();
        assert_eq!((image.width, image.height), (2, 3));
        // Row 0 is the file's last (bottom) row.
        assert_eq!(image.texels[0], [0, 2, 7]);
        assert_eq!(image.texels[1], [1, 2, 7]);
        assert_eq!(image.texels[4], [0, 0, 7]);
    }

    #[test]
    fn encoding_and_decoding_round_trip() {
        let bytes = png_bytes(3, 2, |x, y| [x as u8 * 9, y as u8 * 70, 200]);
        let image = decode_texture(&bytes, "t.png").unwrap();
        let again = decode_texture(&encode_png(&image), "u.png").unwrap();
        assert_eq!(again.texels, image.texels);
        assert_eq!((again.width, again.height), (3, 2));
    }

    #[test]
    fn a_huge_header_is_refused_before_allocating() {
        let mut bytes = png_bytes(1, 1, |_, _| [0; 3]);
        // IHDR's width and height follow the 8-byte signature, length and type.
        bytes[16..20].copy_from_slice(&100_000u32.to_be_bytes());
        bytes[20..24].copy_from_slice(&100_000u32.to_be_bytes());
        let err = decode_texture(&bytes, "big.png").unwrap_err();
        // The CRC no longer matches, or the size is refused: either way, no allocation.
        assert!(
            err.message.contains("100000 x 100000") || err.message.contains("invalid PNG"),
            "{err}"
        );
        let mut fixed = bytes.clone();
        let crc = png_crc(&fixed[12..29]);
        fixed[29..33].copy_from_slice(&crc.to_be_bytes());
        let err = decode_texture(&fixed, "big.png").unwrap_err();
        assert!(err.message.contains("100000 x 100000"), "{err}");
        assert_eq!(err.to_string().split(':').next(), Some("big.png"));
    }

    /// The CRC-32 a PNG chunk carries over its type and data.
    fn png_crc(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    /// A baseline, a progressive and a grey JPEG (made by fuzz/make_seeds.py with Pillow) of a
    /// gradient: decoded to their size, close to the colours encoded (JPEG is lossy).
    #[test]
    fn jpegs_decode() {
        let files: [&[u8]; 3] = [
            include_bytes!("../../../../fuzz/seeds/texture/gradient16x8.jpg"),
            include_bytes!("../../../../fuzz/seeds/texture/gradient16x8_progressive.jpg"),
            include_bytes!("../../../../fuzz/seeds/texture/gray16x8.jpg"),
        ];
        for (k, bytes) in files.iter().enumerate() {
            let image = decode_texture(bytes, "g.jpg").unwrap();
            assert_eq!((image.width, image.height), (16, 8));
            // Texel (x, y) from the top was (16x, 32y, 128); row 0 here is the bottom.
            let top_right = image.texels[7 * 16 + 15];
            let bottom_left = image.texels[0];
            if k < 2 {
                assert!(top_right[0] > 200 && top_right[1] < 40, "{top_right:?}");
                assert!(
                    bottom_left[0] < 40 && bottom_left[1] > 190,
                    "{bottom_left:?}"
                );
            } else {
                assert_eq!(top_right[0], top_right[1]);
            }
        }
        // Cut short, or claiming far more texels than its bytes can carry: refused.
        let base = files[0];
        assert!(decode_texture(&base[..base.len() / 2], "g.jpg").is_err());
        let mut big = base.to_vec();
        let sof = (0..big.len() - 1)
            .find(|&i| big[i] == 0xff && big[i + 1] == 0xc0)
            .unwrap();
        big[sof + 5..sof + 9].copy_from_slice(&[0x10, 0x00, 0x10, 0x00]);
        let err = decode_texture(&big, "g.jpg").unwrap_err();
        assert!(
            err.message.contains("too short for its 4096 x 4096"),
            "{err}"
        );
    }

    #[test]
    fn truncated_and_unknown_bytes_are_errors() {
        let bytes = png_bytes(4, 4, |x, y| [x as u8 * 60, y as u8 * 60, 0]);
        for cut in [8, 20, 40, bytes.len() - 5] {
            assert!(
                decode_texture(&bytes[..cut], "t.png").is_err(),
                "cut at {cut}"
            );
        }
        let err = decode_texture(b"GIF89a...", "t.gif").unwrap_err();
        assert!(err.message.contains("not a PNG or JPEG"), "{err}");
        assert!(decode_texture(&[0xff, 0xd8, 0xff], "t.jpg").is_err());
    }
}
