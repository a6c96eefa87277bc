//! Colour encodings (SPEC §4): how a linear value in [0, 1] becomes an 8-bit code, as the
//! lecture and OpenGL without an sRGB framebuffer write it (`linear`), or through the sRGB
//! transfer function first (`srgb`).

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

/// The inverse of [`srgb_encode`]: the linear value of an sRGB-encoded value in [0, 1].
pub fn srgb_decode(e: f32) -> f32 {
    if e <= 0.040_45 {
        e / 12.92
    } else {
        ((e + 0.055) / 1.055).powf(2.4)
    }
}

/// `round(255·v)` of a value clamped to [0, 1] after the encoding's transfer function.
#[inline(always)]
pub fn quantize(v: f32, encoding: Encoding) -> u8 {
    match encoding {
        Encoding::Linear => linear_code(v) as u8,
        Encoding::Srgb => quantize_srgb(v),
    }
}

/// [`quantize`] as its definition reads: clamp, transfer function, scale, round.
fn quantize_by_formula(v: f32, encoding: Encoding) -> u8 {
    let c = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    let e = match encoding {
        Encoding::Linear => c,
        Encoding::Srgb => srgb_encode(c),
    };
    (e * 255.0).round() as u8
}

/// For each sRGB code k in 1..=255, the smallest linear value whose code is at least k: the
/// code of v is then the number of thresholds ≤ v. Found by bisection over the f32 values in
/// [0, 1] with [`quantize_by_formula`] itself (the code never decreases as v grows: the tests
/// check it over every f32 in [0, 1]), so the two agree for every input.
fn srgb_thresholds() -> &'static [f32; 255] {
    static THRESHOLDS: std::sync::OnceLock<[f32; 255]> = std::sync::OnceLock::new();
    THRESHOLDS.get_or_init(|| {
        let code = |bits: u32| quantize_by_formula(f32::from_bits(bits), Encoding::Srgb);
        std::array::from_fn(|k| {
            // The smallest bit pattern in [0, 1.0] whose code reaches k + 1 (non-negative
            // floats order as their bits do).
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if u32::from(code(mid)) > k as u32 {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            f32::from_bits(lo)
        })
    })
}

/// [`quantize`] with [`Encoding::Srgb`] by a search of [`srgb_thresholds`] (8 comparisons)
/// instead of a power per value.
#[inline]
fn quantize_srgb(v: f32) -> u8 {
    // NaN and v ≤ 0 have code 0; `partition_point` counts the thresholds ≤ v.
    if v.is_nan() {
        return 0;
    }
    srgb_thresholds().partition_point(|&t| t <= v) as u8
}

/// The linear code of `v` (0..=255), exactly [`quantize_by_formula`]'s, without its call to
/// `roundf` (`f32::round` takes ties away from zero, which no x86 instruction does) or a
/// float → int conversion, so it inlines and vectorises.
#[inline(always)]
fn linear_code(v: f32) -> u32 {
    const MAGIC: f32 = 12_582_912.0; // 1.5·2²³: adding it leaves an integer in the low bits
    // max/min map NaN to 0 and clamp, as the formula's explicit NaN test and clamp do
    // (`clamp` would keep the NaN).
    #[allow(clippy::manual_clamp)]
    let x = v.max(0.0).min(1.0) * 255.0;
    // x + MAGIC rounds x to the nearest integer, ties to even; round() takes ties away from
    // zero, so a tie (x exactly halfway, seen as x − r = ½ exactly) adds one.
    let t = x + MAGIC;
    let r = t - MAGIC;
    let tie = (x - r == 0.5) as u32;
    t.to_bits() - MAGIC.to_bits() + tie
}

/// Linear values of 8 pixels to 8-bit codes (0..=255, as `u32` lanes), exactly as [`quantize`]
/// with [`Encoding::Linear`].
#[inline(always)]
pub fn quantize_linear_lanes(v: &[f32; 8]) -> [u32; 8] {
    let mut out = [0u32; 8];
    for (code, &v) in out.iter_mut().zip(v) {
        *code = linear_code(v);
    }
    out
}

/// Packs 8-bit red, green and blue into one [`Frame::rgba`] word (alpha 255).
#[inline(always)]
pub fn pack_rgba(r: u32, g: u32, b: u32) -> u32 {
    r | g << 8 | b << 16 | 0xff00_0000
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

    /// The sRGB codes found through the thresholds against the formula: around every
    /// threshold (±4096 floats), every 61st float of [0, 1], and the special values.
    #[test]
    fn srgb_thresholds_give_the_formula_codes() {
        let check = |v: f32| {
            assert_eq!(
                quantize_srgb(v),
                quantize_by_formula(v, Encoding::Srgb),
                "v = {v:e} ({:#x})",
                v.to_bits()
            );
        };
        for v in [
            0.0,
            -0.0,
            -1.0,
            1.0,
            2.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ] {
            check(v);
        }
        for t in srgb_thresholds() {
            let bits = t.to_bits();
            (bits.saturating_sub(4096)..=bits + 4096).for_each(|b| check(f32::from_bits(b)));
        }
        (0..=1.0f32.to_bits())
            .step_by(61)
            .for_each(|b| check(f32::from_bits(b)));
    }

    /// Every f32 in [0, 1] (about 10⁹ values) in both encodings (`cargo test --release -p phong
    /// --lib -- --ignored every_float`).
    #[test]
    #[ignore = "exhaustive: 1.07e9 values twice, about 15 s in a release build"]
    fn every_float_in_the_unit_interval_has_the_formula_codes() {
        for encoding in [Encoding::Srgb, Encoding::Linear] {
            let wrong = (0..=1.0f32.to_bits())
                .filter(|&b| {
                    let v = f32::from_bits(b);
                    quantize(v, encoding) != quantize_by_formula(v, encoding)
                })
                .count();
            assert_eq!(wrong, 0, "{encoding:?}");
        }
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
                let want = quantize_by_formula(v, Encoding::Linear);
                assert_eq!(got[i], want as u32, "{v:e}");
                assert_eq!(quantize(v, Encoding::Linear), want, "{v:e}");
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
