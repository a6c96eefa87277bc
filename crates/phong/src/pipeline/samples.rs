//! Multisample positions (SPEC §8): the standard patterns of Direct3D, which are also Vulkan's
//! standard sample locations, as offsets from the pixel centre in image space with y down.
//!
//! The tables give the offsets in 1/16 pixel; the rasteriser works in 1/256 pixel, so every
//! sample lies exactly on its fixed-point grid and coverage at a sample is as exact as at the
//! centre. The rasteriser and the shading are compiled once per pattern ([`Pattern`]), so the
//! single-sample path carries no per-sample work at all.

use glam::IVec2;

/// The largest sample count.
pub const MAX_SAMPLES: usize = 16;

/// The sample counts a scene may ask for.
pub const SAMPLE_COUNTS: [u32; 4] = [1, 4, 8, 16];

/// Offsets in 1/16 pixel from the pixel centre, y down (Direct3D's standard multisample
/// patterns).
const STANDARD_4: [[i32; 2]; 4] = [[-2, -6], [6, -2], [-6, 2], [2, 6]];
const STANDARD_8: [[i32; 2]; 8] = [
    [1, -3],
    [-1, 3],
    [5, 1],
    [-3, -5],
    [-5, 5],
    [-7, -1],
    [3, 7],
    [7, -7],
];
const STANDARD_16: [[i32; 2]; 16] = [
    [1, 1],
    [-1, -3],
    [-3, 2],
    [4, -1],
    [-5, -2],
    [2, 5],
    [5, 3],
    [3, -5],
    [-2, 6],
    [0, -7],
    [-4, -6],
    [-6, 4],
    [-8, 0],
    [7, -4],
    [6, 7],
    [-7, -8],
];

/// A sample pattern known at compile time: [`Pattern::N`] offsets, in 1/256 pixel from the
/// pixel centre ([`Pattern::OFFSETS`], only the first `N` used).
pub trait Pattern: Copy + Send + Sync + 'static {
    /// Samples per pixel.
    const N: usize;
    /// Each sample's offset from the pixel centre in 1/256 pixel, y down.
    const OFFSETS: [[i32; 2]; MAX_SAMPLES];
}

/// `table` (in 1/16 pixel) in 1/256 pixel, padded to [`MAX_SAMPLES`].
const fn fixed<const K: usize>(table: [[i32; 2]; K]) -> [[i32; 2]; MAX_SAMPLES] {
    let mut out = [[0; 2]; MAX_SAMPLES];
    let mut i = 0;
    while i < K {
        out[i] = [table[i][0] * 16, table[i][1] * 16];
        i += 1;
    }
    out
}

/// One sample, at the pixel centre (SPEC §3).
#[derive(Clone, Copy, Debug)]
pub struct Single;
/// The standard 4-sample pattern.
#[derive(Clone, Copy, Debug)]
pub struct Standard4;
/// The standard 8-sample pattern.
#[derive(Clone, Copy, Debug)]
pub struct Standard8;
/// The standard 16-sample pattern.
#[derive(Clone, Copy, Debug)]
pub struct Standard16;

impl Pattern for Single {
    const N: usize = 1;
    const OFFSETS: [[i32; 2]; MAX_SAMPLES] = [[0; 2]; MAX_SAMPLES];
}
impl Pattern for Standard4 {
    const N: usize = 4;
    const OFFSETS: [[i32; 2]; MAX_SAMPLES] = fixed(STANDARD_4);
}
impl Pattern for Standard8 {
    const N: usize = 8;
    const OFFSETS: [[i32; 2]; MAX_SAMPLES] = fixed(STANDARD_8);
}
impl Pattern for Standard16 {
    const N: usize = 16;
    const OFFSETS: [[i32; 2]; MAX_SAMPLES] = fixed(STANDARD_16);
}

/// A sample pattern chosen at run time (what a frame is rendered with).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Samples {
    count: usize,
    offsets: [[i32; 2]; MAX_SAMPLES],
}

impl Samples {
    /// The standard pattern of `count` samples (1, 4, 8 or 16), or `None`.
    pub fn standard(count: u32) -> Option<Samples> {
        let offsets = match count {
            1 => Single::OFFSETS,
            4 => Standard4::OFFSETS,
            8 => Standard8::OFFSETS,
            16 => Standard16::OFFSETS,
            _ => return None,
        };
        Some(Samples {
            count: count as usize,
            offsets,
        })
    }

    /// Samples per pixel.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Sample `s`'s offset from the pixel centre in 1/256 pixel.
    pub fn offset(&self, s: usize) -> IVec2 {
        IVec2::from_array(self.offsets[s])
    }

    /// Sample `s`'s offset from the pixel centre in pixels (exact in `f32`).
    pub fn offset_px(&self, s: usize) -> [f32; 2] {
        self.offsets[s].map(|c| c as f32 / 256.0)
    }

    /// The largest distance of a sample from the centre along x or y, in 1/256 pixel: how far
    /// beyond its centre a pixel's samples reach.
    pub fn reach(&self) -> i32 {
        self.offsets[..self.count]
            .iter()
            .flatten()
            .map(|c| c.abs())
            .max()
            .unwrap_or(0)
    }
}

/// The centroid of the samples of `mask` (bit s: sample s) among `offsets` (in 1/256 pixel),
/// in pixels from the pixel centre: where a triangle that covers those samples but not the
/// centre is shaded (SPEC §8).
#[inline(always)]
pub fn centroid(offsets: &[[i32; 2]], mask: u32) -> [f32; 2] {
    let mut sum = [0i32; 2];
    for (s, offset) in offsets.iter().enumerate() {
        if (mask >> s) & 1 == 1 {
            sum[0] += offset[0];
            sum[1] += offset[1];
        }
    }
    let scale = (mask.count_ones() as i32 * 256) as f32;
    sum.map(|c| c as f32 / scale)
}

impl Samples {
    /// The offsets of the pattern's samples, in 1/256 pixel.
    pub fn offsets(&self) -> &[[i32; 2]] {
        &self.offsets[..self.count]
    }
}

impl Default for Samples {
    fn default() -> Self {
        Samples {
            count: 1,
            offsets: Single::OFFSETS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Twice the signed area of the triangle (o, a, b), with o the pixel centre.
    fn cross(a: [i32; 2], b: [i32; 2]) -> i64 {
        a[0] as i64 * b[1] as i64 - a[1] as i64 * b[0] as i64
    }

    #[test]
    fn patterns_are_the_standard_tables_and_lie_in_the_pixel() {
        for count in SAMPLE_COUNTS {
            let s = Samples::standard(count).unwrap();
            assert_eq!(s.count(), count as usize);
            for i in 0..s.count() {
                let o = s.offset(i);
                assert!(o.x.abs() <= 128 && o.y.abs() <= 128, "{count}: {o}");
                assert_eq!((o.x % 16, o.y % 16), (0, 0));
            }
        }
        assert_eq!(Samples::standard(4).unwrap().offset_px(0), [-0.125, -0.375]);
        assert_eq!(Samples::standard(16).unwrap().reach(), 128);
        assert_eq!(Samples::standard(1).unwrap().reach(), 0);
        assert!(Samples::standard(2).is_none() && Samples::standard(32).is_none());
    }

    /// The shading relies on it: a triangle that covers every sample of a pixel contains their
    /// convex hull, so it covers the centre too, strictly inside (whatever the top-left rule
    /// says on edges). True when every direction has a sample strictly on each side of the
    /// line through the centre, i.e. the centre is strictly inside the hull: no half-plane
    /// through the centre holds all the samples.
    #[test]
    fn centre_is_strictly_inside_the_hull_of_every_pattern() {
        for count in [4, 8, 16] {
            let s = Samples::standard(count).unwrap();
            let offsets: Vec<[i32; 2]> = (0..s.count()).map(|i| s.offset(i).to_array()).collect();
            // A half-plane through the centre bounded by the line through the centre and a
            // sample is the extreme case; check each, both ways.
            for &d in &offsets {
                let sides: Vec<i64> = offsets.iter().map(|&o| cross(d, o)).collect();
                assert!(
                    sides.iter().any(|&c| c > 0),
                    "{count}: all on one side of {d:?}"
                );
                assert!(
                    sides.iter().any(|&c| c < 0),
                    "{count}: all on one side of {d:?}"
                );
            }
        }
    }
}
