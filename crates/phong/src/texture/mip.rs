//! Mip chains (SPEC §6): level 0 is the texture in linear values, each further level the
//! 2 × 2 box average of the one before, down to 1 × 1.
//!
//! A level of size `w × h` has a next level of `max(1, ⌊w/2⌋) × max(1, ⌊h/2⌋)` (OpenGL's
//! sizes); texel (i, j) of the next level averages texels `2i, 2i+1` × `2j, 2j+1`, clamped to
//! the level's last column and row (which an odd size then leaves out, as OpenGL's
//! `glGenerateMipmap` may).

use super::TextureImage;
use crate::color::{Encoding, srgb_decode};
use glam::Vec3;

/// One level of a mip chain.
#[derive(Clone, Debug, PartialEq)]
pub struct MipLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Linear RGB texels, row 0 at v = 0.
    pub texels: Vec<Vec3>,
}

impl MipLevel {
    /// Texel (i, j), both in range.
    #[inline(always)]
    pub fn texel(&self, i: u32, j: u32) -> Vec3 {
        self.texels[(j * self.width + i) as usize]
    }
}

/// A texture's levels, from the full-size one to 1 × 1.
#[derive(Clone, Debug, PartialEq)]
pub struct MipChain {
    /// Level 0 first.
    pub levels: Vec<MipLevel>,
}

impl MipChain {
    /// The chain of `image` with texels decoded as `encoding` says: as stored for
    /// `Linear`, from sRGB for `Srgb` (SPEC §6, so that `unlit` reproduces the image).
    pub fn new(image: &TextureImage, encoding: Encoding) -> Self {
        let decode: fn(u8) -> f32 = match encoding {
            Encoding::Linear => |c| c as f32 / 255.0,
            Encoding::Srgb => |c| srgb_decode(c as f32 / 255.0),
        };
        let mut table = [0.0f32; 256];
        for (code, value) in table.iter_mut().enumerate() {
            *value = decode(code as u8);
        }
        let base = MipLevel {
            width: image.width,
            height: image.height,
            texels: (image.texels.iter())
                .map(|t| {
                    Vec3::new(
                        table[t[0] as usize],
                        table[t[1] as usize],
                        table[t[2] as usize],
                    )
                })
                .collect(),
        };
        let mut levels = vec![base];
        loop {
            let last = levels.last().expect("level 0 exists");
            if last.width == 1 && last.height == 1 {
                break;
            }
            let next = half(last);
            levels.push(next);
        }
        MipChain { levels }
    }

    /// Level 0's width and height.
    pub fn size(&self) -> [u32; 2] {
        [self.levels[0].width, self.levels[0].height]
    }
}

/// The next level of `level` (see the module docs).
fn half(level: &MipLevel) -> MipLevel {
    let (w, h) = ((level.width / 2).max(1), (level.height / 2).max(1));
    let mut texels = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        let rows = [
            (2 * j).min(level.height - 1),
            (2 * j + 1).min(level.height - 1),
        ];
        for i in 0..w {
            let cols = [
                (2 * i).min(level.width - 1),
                (2 * i + 1).min(level.width - 1),
            ];
            let sum = level.texel(cols[0], rows[0])
                + level.texel(cols[1], rows[0])
                + level.texel(cols[0], rows[1])
                + level.texel(cols[1], rows[1]);
            texels.push(sum * 0.25);
        }
    }
    MipLevel {
        width: w,
        height: h,
        texels,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> TextureImage {
        TextureImage::from_fn("test", w, h, |i, j| [f(i, j); 3])
    }

    #[test]
    fn levels_halve_down_to_one_texel_and_average_boxes() {
        let chain = MipChain::new(
            &image(8, 2, |i, j| (i * 10 + j * 100) as u8),
            Encoding::Linear,
        );
        let sizes: Vec<[u32; 2]> = chain.levels.iter().map(|l| [l.width, l.height]).collect();
        assert_eq!(sizes, [[8, 2], [4, 1], [2, 1], [1, 1]]);
        // Level 1, texel 0: texels (0,0)=0, (1,0)=10, (0,1)=100, (1,1)=110.
        let want = (0.0 + 10.0 + 100.0 + 110.0) / 4.0 / 255.0;
        assert!((chain.levels[1].texel(0, 0).x - want).abs() < 1e-6);
        // The last level is the mean of everything (a power-of-two image).
        let mean = (0..8).map(|i| (i * 10 * 2 + 100) as f32).sum::<f32>() / 16.0 / 255.0;
        assert!((chain.levels[3].texel(0, 0).x - mean).abs() < 1e-6);
    }

    #[test]
    fn srgb_texels_are_decoded_before_averaging() {
        let img = image(2, 2, |i, _| if i == 0 { 0 } else { 255 });
        let chain = MipChain::new(&img, Encoding::Srgb);
        assert!((chain.levels[1].texel(0, 0).x - 0.5).abs() < 1e-6);
        let half = image(1, 1, |_, _| 128);
        let linear = MipChain::new(&half, Encoding::Srgb).levels[0].texel(0, 0).x;
        assert!((linear - srgb_decode(128.0 / 255.0)).abs() < 1e-7 && linear < 0.23);
    }
}
