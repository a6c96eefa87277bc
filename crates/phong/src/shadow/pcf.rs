//! The shadow maps' filters at one window position: the texel that holds it (`"hard"`), and
//! the percentage-closer filter (`"pcf"`: the mean of nine bilinear comparisons, one weighted sum
//! over the 4×4 texels around it; see [`super::lookup`]), one point at a time or lane by lane
//! with the same bits.

use super::depth_map::DepthMap;
use crate::shading::lanes::{LANES, Lane, Lane3};
use glam::Vec3;

/// The PCF filter at one window position: where its 4×4 texels start, their separable
/// weights, and the filter's value when all 16 comparisons pass.
pub(super) struct PcfKernel {
    x0: i32,
    y0: i32,
    z: f32,
    wx: [f32; 4],
    wy: [f32; 4],
    /// [`weighted_lit`] with every texel passing.
    all_lit: f32,
}

impl PcfKernel {
    /// The kernel around window position `at` (x, y in texels, z the depth).
    #[inline(always)]
    fn at(at: Vec3) -> PcfKernel {
        let (fx, fy) = (floored(at.x - 0.5), floored(at.y - 0.5));
        let (wx, wy) = (weights(fx.fraction), weights(fy.fraction));
        PcfKernel {
            x0: fx.whole - 1,
            y0: fy.whole - 1,
            z: at.z,
            wx,
            wy,
            all_lit: all_lit(wx, wy),
        }
    }

    /// The filtered visibility in `depth`.
    #[inline(always)]
    pub fn lit(&self, depth: &DepthMap) -> f32 {
        let (x0, y0, z) = (self.x0, self.y0, self.z);
        match depth.block(x0, y0) {
            // Nothing drawn near: every comparison passes (the sum of the weights is 9).
            Some(None) => 1.0,
            Some(Some(block)) => {
                // Most lookups pass all 16 comparisons or none. Inside the map the weights are
                // finite, so the weighted sum is then `all_lit` or +0, with the same bits.
                let texels = block.texels();
                let (nearest, farthest) = nearest_and_farthest(&texels);
                if nearest >= z {
                    self.all_lit
                } else if farthest < z {
                    0.0
                } else {
                    weighted_lit(self.wx, self.wy, z, |i, j| texels[j * 4 + i])
                }
            }
            None => weighted_lit(self.wx, self.wy, z, |i, j| {
                depth.at(x0 + i as i32, y0 + j as i32)
            }),
        }
    }
}

/// The separable weights of the 4 texels along one axis, at fraction `t` past the first
/// filter texel's centre.
#[inline(always)]
fn weights(t: f32) -> [f32; 4] {
    [1.0 - t, 1.0, 1.0, t]
}

/// [`weighted_lit`] with every texel passing (the same sums in the same order).
#[inline(always)]
fn all_lit(wx: [f32; 4], wy: [f32; 4]) -> f32 {
    let mut row = 0.0;
    for wx in wx {
        row += wx;
    }
    let mut sum = 0.0;
    for wy in wy {
        sum += wy * row;
    }
    sum / 9.0
}

/// The [`PcfKernel`]s of a packet's lanes, field by field: [`PcfKernel::at`]'s arithmetic in
/// lane loops that vectorise (a loop filling an array of kernels stays lane by lane).
pub(super) struct PcfLanes {
    x0: [i32; LANES],
    y0: [i32; LANES],
    z: Lane,
    /// The weights' fractions along x and y.
    tx: Lane,
    ty: Lane,
    all_lit: Lane,
}

impl PcfLanes {
    /// The kernels around the lanes' window positions `at`.
    #[inline(always)]
    pub fn at(at: &Lane3) -> PcfLanes {
        let mut lanes = PcfLanes {
            x0: [0; LANES],
            y0: [0; LANES],
            z: at[2],
            tx: [0.0; LANES],
            ty: [0.0; LANES],
            all_lit: [0.0; LANES],
        };
        for (k, (&x, &y)) in at[0].iter().zip(&at[1]).enumerate() {
            let (fx, fy) = (floored(x - 0.5), floored(y - 0.5));
            (lanes.x0[k], lanes.y0[k]) = (fx.whole - 1, fy.whole - 1);
            (lanes.tx[k], lanes.ty[k]) = (fx.fraction, fy.fraction);
        }
        for k in 0..LANES {
            lanes.all_lit[k] = all_lit(weights(lanes.tx[k]), weights(lanes.ty[k]));
        }
        lanes
    }

    /// Lane `k`'s kernel.
    #[inline(always)]
    pub fn kernel(&self, k: usize) -> PcfKernel {
        PcfKernel {
            x0: self.x0[k],
            y0: self.y0[k],
            z: self.z[k],
            wx: weights(self.tx[k]),
            wy: weights(self.ty[k]),
            all_lit: self.all_lit[k],
        }
    }
}

/// The 3×3 bilinear comparisons around window position `at` (x, y in texels, z the depth),
/// as one 4×4 weighted sum.
#[inline(always)]
pub(super) fn pcf(depth: &DepthMap, at: Vec3) -> f32 {
    PcfKernel::at(at).lit(depth)
}

/// The smallest and the largest of 16 depths, by halves (in compares that vectorise).
#[inline(always)]
fn nearest_and_farthest(texels: &[f32; 16]) -> (f32, f32) {
    let (mut lo, mut hi) = ([0.0; 8], [0.0; 8]);
    for k in 0..8 {
        let (a, b) = (texels[k], texels[k + 8]);
        (lo[k], hi[k]) = (if a < b { a } else { b }, if a > b { a } else { b });
    }
    let mut width = 4;
    while width > 0 {
        for k in 0..width {
            let (a, b) = (lo[k], lo[k + width]);
            lo[k] = if a < b { a } else { b };
            let (a, b) = (hi[k], hi[k + width]);
            hi[k] = if a > b { a } else { b };
        }
        width /= 2;
    }
    (lo[0], hi[0])
}

/// How far from the map's origin, in texels, a window coordinate is taken as it is (2²²): far
/// past any map's 8192 texels, and near enough that adding 1.5 · 2²³ rounds it to an integer
/// exactly.
const COORD_LIMIT: f32 = 4_194_304.0;

/// A window coordinate split at its texel: `whole = ⌊x⌋` and `fraction = x − whole` in
/// [0, 1] (1 only by rounding, just below an integer), x first clamped to ±[`COORD_LIMIT`] (NaN to −[`COORD_LIMIT`]).
/// Past the map's edge every texel read is the edge's, so the filters' results are those of
/// the coordinate unclamped: all four columns (or rows) of a PCF kernel are then one texel,
/// and the weights of the ones that pass sum to 3 whatever the fraction.
pub(super) struct Floored {
    pub whole: i32,
    pub fraction: f32,
}

/// [`Floored`] of `x`, in selects and integer arithmetic that vectorise in lane loops (Rust's
/// saturating `as i32` is lowered lane by lane, and `f32::floor` is a function call in the
/// baseline x86-64 target).
#[inline(always)]
pub(super) fn floored(x: f32) -> Floored {
    let x = if x > -COORD_LIMIT { x } else { -COORD_LIMIT };
    let x = if x < COORD_LIMIT { x } else { COORD_LIMIT };
    // x + 1.5 · 2²³ lies in [2²³, 2²⁴], where floats are the integers: the sum is x rounded to
    // the nearest integer, and its bits less those of 1.5 · 2²³ are that integer.
    let nearest = (x + 12_582_912.0).to_bits() as i32 - 0x4B40_0000;
    let whole = if nearest as f32 > x {
        nearest - 1
    } else {
        nearest
    };
    Floored {
        whole,
        fraction: x - whole as f32,
    }
}

/// `Σ wx[i] · wy[j] · [texel(i, j) ≥ z] / 9` over the 4×4 texels (the same sum whichever
/// way the texels are fetched).
#[inline(always)]
fn weighted_lit(wx: [f32; 4], wy: [f32; 4], z: f32, texel: impl Fn(usize, usize) -> f32) -> f32 {
    let mut sum = 0.0;
    for (j, wy) in wy.iter().enumerate() {
        let mut row = 0.0;
        for (i, wx) in wx.iter().enumerate() {
            row += if texel(i, j) >= z { *wx } else { 0.0 };
        }
        sum += wy * row;
    }
    sum / 9.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_numbers::signed_unit_numbers;

    /// `floored` is `f32::floor` and the remainder within ±2²² (integers, halves, values just
    /// below and above integers, random ones at every scale), and clamps beyond, NaN low.
    #[test]
    fn floored_is_the_floor_within_the_limit_and_clamps_beyond() {
        let mut next = signed_unit_numbers(0x6a09_e667_f3bc_c908);
        let mut values = vec![0.0, -0.0, 0.5, -0.5, 1.0, -1.0, COORD_LIMIT, -COORD_LIMIT];
        for _ in 0..100_000 {
            let scale = [1.0, 100.0, 8192.0, COORD_LIMIT][values.len() % 4];
            let x = next() * scale;
            values.extend([x, x.floor(), x.floor().next_down(), x.floor().next_up()]);
        }
        for x in values.into_iter().filter(|x| x.abs() <= COORD_LIMIT) {
            let f = floored(x);
            assert_eq!(f.whole as f32, x.floor(), "{x}");
            assert_eq!(f.fraction, x - x.floor(), "{x}");
            // 1 only where x lies just below an integer and `x − ⌊x⌋` rounds up.
            assert!((0.0..=1.0).contains(&f.fraction), "{x}");
        }
        let limit = COORD_LIMIT as i32;
        for (x, whole) in [
            (COORD_LIMIT * 1.5, limit),
            (1e30, limit),
            (f32::INFINITY, limit),
            (-COORD_LIMIT * 1.5, -limit),
            (-3e9, -limit),
            (f32::NEG_INFINITY, -limit),
            (f32::NAN, -limit),
        ] {
            let f = floored(x);
            assert_eq!((f.whole, f.fraction), (whole, 0.0), "{x}");
        }
    }
}
