//! Trilinear filtering (SPEC §6): the level of detail from the screen derivatives of the
//! texture coordinates, the two nearest levels each sampled bilinearly (texel centres at
//! half-integers), blended by the fraction of the level.

use super::mip::{MipChain, MipLevel};
use glam::{Vec2, Vec3};

/// How coordinates outside [0, 1] map into the image (glTF's sampler modes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrap {
    /// The image tiles the plane (the default).
    #[default]
    Repeat,
    /// The edge texels extend outwards.
    ClampToEdge,
    /// The image tiles the plane, every other copy mirrored.
    MirroredRepeat,
}

impl Wrap {
    /// The texel index for `i` on a side of `n` texels.
    #[inline(always)]
    fn index(self, i: i64, n: u32) -> u32 {
        let n = i64::from(n);
        let k = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => {
                let m = i.rem_euclid(2 * n);
                if m >= n { 2 * n - 1 - m } else { m }
            }
        };
        k as u32
    }
}

/// The screen derivatives of (u, v) at a pixel: per pixel step in x and in y.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoordDerivatives {
    /// `∂(u, v)/∂x`.
    pub d_dx: Vec2,
    /// `∂(u, v)/∂y`.
    pub d_dy: Vec2,
}

impl MipChain {
    /// λ = log2 ρ, ρ = max(|∂(uW, vH)/∂x|, |∂(uW, vH)/∂y|), clamped to [0, last level]
    /// (a NaN ρ gives level 0).
    pub fn level_of_detail(&self, d: &TexCoordDerivatives) -> f32 {
        let [w, h] = self.size().map(|s| s as f32);
        let scale = Vec2::new(w, h);
        let rho = (d.d_dx * scale).length().max((d.d_dy * scale).length());
        let last = (self.levels.len() - 1) as f32;
        let lambda = rho.log2();
        if lambda.is_nan() {
            0.0
        } else {
            lambda.clamp(0.0, last)
        }
    }

    /// The trilinear value at `uv` for level of detail `lambda` (as [`Self::level_of_detail`]
    /// gives it).
    pub fn sample(&self, uv: Vec2, lambda: f32, wrap: [Wrap; 2]) -> Vec3 {
        let lower = lambda.floor();
        let fraction = lambda - lower;
        let lo = lower as usize;
        let a = bilinear(&self.levels[lo], uv, wrap);
        if fraction > 0.0 && lo + 1 < self.levels.len() {
            let b = bilinear(&self.levels[lo + 1], uv, wrap);
            a + (b - a) * fraction
        } else {
            a
        }
    }

    /// The filtered value at `uv` whose derivatives are `d`.
    pub fn filtered(&self, uv: Vec2, d: &TexCoordDerivatives, wrap: [Wrap; 2]) -> Vec3 {
        self.sample(uv, self.level_of_detail(d), wrap)
    }
}

/// The bilinear value of `level` at `uv`: texel (i, j)'s centre is ((i + ½)/W, (j + ½)/H).
#[inline]
fn bilinear(level: &MipLevel, uv: Vec2, [wrap_u, wrap_v]: [Wrap; 2]) -> Vec3 {
    // Coordinates far outside any image are brought near it first (repeat and mirror are
    // periodic; clamp saturates), so the float → int conversion stays exact.
    let x = f64::from(uv.x) * f64::from(level.width) - 0.5;
    let y = f64::from(uv.y) * f64::from(level.height) - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
    let limit = 1e15;
    let (x0, y0) = (
        x0.clamp(-limit, limit) as i64,
        y0.clamp(-limit, limit) as i64,
    );
    let i = [
        wrap_u.index(x0, level.width),
        wrap_u.index(x0 + 1, level.width),
    ];
    let j = [
        wrap_v.index(y0, level.height),
        wrap_v.index(y0 + 1, level.height),
    ];
    let bottom = level.texel(i[0], j[0]).lerp(level.texel(i[1], j[0]), fx);
    let top = level.texel(i[0], j[1]).lerp(level.texel(i[1], j[1]), fx);
    bottom.lerp(top, fy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Encoding;
    use crate::texture::TextureImage;

    fn chain(w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> MipChain {
        let image = TextureImage::from_fn("test", w, h, |i, j| [f(i, j); 3]);
        MipChain::new(&image, Encoding::Linear)
    }

    fn derivs(step: f32) -> TexCoordDerivatives {
        TexCoordDerivatives {
            d_dx: Vec2::new(step, 0.0),
            d_dy: Vec2::new(0.0, step),
        }
    }

    #[test]
    fn texel_centres_return_the_texel_and_midpoints_the_mean() {
        let c = chain(4, 4, |i, j| (i * 50 + j) as u8);
        let at = |u: f32, v: f32| c.sample(Vec2::new(u, v), 0.0, [Wrap::Repeat; 2]).x * 255.0;
        assert!((at(0.375, 0.125) - 50.0).abs() < 1e-4);
        assert!((at(0.5, 0.125) - 75.0).abs() < 1e-4);
        // Repeat: u = 0 lies between the last and first texels.
        assert!((at(0.0, 0.125) - 75.0).abs() < 1e-4);
        let clamped = c
            .sample(Vec2::new(0.0, 0.125), 0.0, [Wrap::ClampToEdge; 2])
            .x
            * 255.0;
        assert!((clamped - 0.0).abs() < 1e-4);
        let mirrored = c.sample(Vec2::new(-0.125, 0.125), 0.0, [Wrap::MirroredRepeat; 2]);
        assert!((mirrored.x * 255.0 - 0.0).abs() < 1e-4);
    }

    #[test]
    fn the_level_follows_the_footprint() {
        let c = chain(256, 256, |i, _| i as u8);
        // One texel per pixel: level 0; four: level 2; tiny or zero steps: level 0.
        assert_eq!(c.level_of_detail(&derivs(1.0 / 256.0)), 0.0);
        assert!((c.level_of_detail(&derivs(4.0 / 256.0)) - 2.0).abs() < 1e-6);
        assert_eq!(c.level_of_detail(&derivs(0.0)), 0.0);
        assert_eq!(c.level_of_detail(&derivs(f32::NAN)), 0.0);
        assert_eq!(c.level_of_detail(&derivs(1e9)), 8.0);
        // Between levels, the two nearest are blended.
        let lambda = 1.25;
        let uv = Vec2::new(0.3, 0.6);
        let a = c.sample(uv, 1.0, [Wrap::Repeat; 2]);
        let b = c.sample(uv, 2.0, [Wrap::Repeat; 2]);
        let mix = c.sample(uv, lambda, [Wrap::Repeat; 2]);
        assert!((mix - (a * 0.75 + b * 0.25)).abs().max_element() < 1e-6);
    }

    #[test]
    fn absurd_coordinates_do_not_panic() {
        let c = chain(3, 5, |i, j| (i + j) as u8);
        for u in [f32::NAN, f32::INFINITY, -1e30, 1e30] {
            for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
                let _ = c.sample(Vec2::new(u, 0.5), 0.0, [wrap; 2]);
            }
        }
    }
}
