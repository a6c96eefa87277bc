//! Powers for the specular lobe `max(cos α, 0)^shininess`, 8 lanes at a time: repeated
//! squaring for integer exponents up to [`MAX_INT_SHININESS`] (the common case), and otherwise
//! `exp(s·ln x)` by polynomials whose error is far below half an 8-bit step (tested against
//! `f64::powf`). Each lane's value depends only on its own base and exponent.

use super::lanes::{LANES, Lane};

/// `x^s` for `x ∈ [0, 1]` and `s ≥ 0`, with `0^0 = 1` and `0^s = 0` for `s > 0`.
///
/// `ln x` by range reduction to `m ∈ [√½, √2)` and the series of `2·atanh((m − 1)/(m + 1))`
/// (truncation error < 1e-9), then `exp` by `2^k · e^f` with `|f| ≤ ln2 / 2` and a degree-7
/// Taylor polynomial (truncation error < 1e-8). Branch-free apart from selects.
#[inline(always)]
pub fn pow_unit(x: f32, s: f32) -> f32 {
    const LN2_HI: f32 = 0.693_145_75;
    const LN2_LO: f32 = 1.428_606_8e-6;
    let bits = x.max(1e-30).to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let big = m > std::f32::consts::SQRT_2;
    m = if big { m * 0.5 } else { m };
    e += big as i32;
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let series = 1.0 + t2 * (1.0 / 3.0 + t2 * (0.2 + t2 * (1.0 / 7.0 + t2 * (1.0 / 9.0))));
    let ln_x = 2.0 * t * series + e as f32 * LN2_HI + e as f32 * LN2_LO;
    let y = (s * ln_x).max(-87.0);
    // k = round(y·log2 e) without a float → int conversion (Rust's saturating `as` does not
    // vectorise): adding 1.5·2²³ rounds to an integer that lands in the low mantissa bits.
    const MAGIC: f32 = 12_582_912.0;
    let shifted = y * std::f32::consts::LOG2_E + MAGIC;
    let k = shifted - MAGIC;
    let k_int = (shifted.to_bits() as i32).wrapping_sub(MAGIC.to_bits() as i32);
    let f = (y - k * LN2_HI) - k * LN2_LO;
    let p = 1.0
        + f * (1.0
            + f * (0.5
                + f * (1.0 / 6.0
                    + f * (1.0 / 24.0
                        + f * (1.0 / 120.0 + f * (1.0 / 720.0 + f * (1.0 / 5040.0)))))));
    let scale = f32::from_bits(((k_int + 127).max(0) as u32) << 23);
    let r = if x <= 0.0 || y <= -87.0 {
        0.0
    } else {
        p * scale
    };
    if s == 0.0 { 1.0 } else { r }
}

/// The largest integer shininess raised by repeated squaring ([`pow_int_lanes`]).
pub const MAX_INT_SHININESS: u32 = 64;

/// `x^n` per lane for an integer `n ≥ 1` shared by every lane, by binary exponentiation: at
/// most 2·log2(n) multiplications instead of a logarithm and an exponential. Each squaring at
/// most doubles the relative error, so it stays below `n · 2⁻²³` (< 8e-6 for n ≤ 64, tested).
#[inline(always)]
pub fn pow_int_lanes(x: &Lane, n: u32) -> Lane {
    if n.is_power_of_two() {
        // The same squarings as below (whose one multiplication is by 1, exact), as a counted
        // loop without a test per bit.
        let mut base = *x;
        for _ in 0..n.trailing_zeros() {
            for b in base.iter_mut() {
                *b *= *b;
            }
        }
        return base;
    }
    let mut result = [1.0; LANES];
    let mut base = *x;
    let mut n = n;
    while n > 0 {
        if n & 1 == 1 {
            for i in 0..LANES {
                result[i] *= base[i];
            }
        }
        n >>= 1;
        if n > 0 {
            for b in base.iter_mut() {
                *b *= *b;
            }
        }
    }
    result
}

/// The shininess of every lane when they share one integer value in 1..=[`MAX_INT_SHININESS`].
#[inline(always)]
pub fn shared_int_shininess(s: &Lane) -> Option<u32> {
    let s0 = s[0];
    let shared = s.iter().all(|&v| v == s0);
    (shared && s0 >= 1.0 && s0 <= MAX_INT_SHININESS as f32 && s0 == s0.trunc()).then_some(s0 as u32)
}

/// `base^n` per lane: repeated squaring for a shared integer `n`, else [`pow_lanes`].
#[inline(always)]
pub fn spec_power(base: &Lane, int_shininess: Option<u32>, shininess: &Lane) -> Lane {
    match int_shininess {
        Some(n) => pow_int_lanes(base, n),
        None => pow_lanes(base, shininess),
    }
}

/// `x^s` per lane, each lane with its own exponent, by the rule every lane follows whatever its
/// neighbours are: an integer `s` in 1..=[`MAX_INT_SHININESS`] by repeated squaring (the
/// same products, in the same order, as [`pow_int_lanes`]), any other `s` by [`pow_unit`]. So
/// a pixel's value does not depend on which pixels share its packet. When every lane's `s` is
/// such an integer (materials of integer shininess side by side), no logarithm is taken.
///
/// Not inlined: packets of lanes with different exponents are few (where materials meet), and
/// keeping this out of the kernel keeps the common path's code small.
#[inline(never)]
pub fn pow_lanes(x: &Lane, s: &Lane) -> Lane {
    // Adding 2²³ puts a small non-negative integer in the low mantissa bits.
    const MAGIC: f32 = 8_388_608.0;
    let mut bits = [0u32; LANES];
    let (mut all_integer, mut any_integer) = (true, false);
    for i in 0..LANES {
        let integer = s[i] >= 1.0 && s[i] <= MAX_INT_SHININESS as f32 && s[i] == s[i].trunc();
        let n = (s[i] + MAGIC).to_bits().wrapping_sub(MAGIC.to_bits());
        bits[i] = if integer { n } else { 0 };
        all_integer &= integer;
        any_integer |= integer;
    }
    let by_squaring = if any_integer {
        pow_bits_lanes(x, &bits)
    } else {
        [0.0; LANES]
    };
    if all_integer {
        return by_squaring;
    }
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        out[i] = if bits[i] != 0 {
            by_squaring[i]
        } else {
            pow_unit(x[i], s[i])
        };
    }
    out
}

/// `x^n` per lane for each lane's own integer `n = bits` (0 gives 1): `Π x^(2^k)` over the set
/// bits k, low to high, as [`pow_int_lanes`] multiplies them (a product by 1 is exact).
#[inline(always)]
fn pow_bits_lanes(x: &Lane, bits: &[u32; LANES]) -> Lane {
    let top = bits.iter().fold(0, |m, &b| m | b);
    let mut r = [1.0f32; LANES];
    let mut b = *x;
    for k in 0..u32::BITS - top.leading_zeros() {
        for i in 0..LANES {
            let with = r[i] * b[i];
            r[i] = if (bits[i] >> k) & 1 == 1 { with } else { r[i] };
            b[i] *= b[i];
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow_unit_error_is_far_below_half_an_8_bit_step() {
        let mut worst = 0.0f64;
        for s in [0.5f32, 1.0, 2.0, 5.0, 8.0, 32.0, 50.0, 128.0, 256.0, 1000.0] {
            for k in 0..=20000 {
                let x = k as f32 / 20000.0;
                let want = (x as f64).powf(s as f64);
                worst = worst.max((pow_unit(x, s) as f64 - want).abs());
            }
        }
        assert!(worst < 2e-6, "worst absolute error {worst}");
        assert_eq!(pow_unit(0.0, 0.0), 1.0);
        assert_eq!(pow_unit(0.3, 0.0), 1.0);
        assert_eq!(pow_unit(0.0, 3.0), 0.0);
        assert_eq!(pow_unit(1.0, 77.0), 1.0);
    }

    #[test]
    fn integer_powers_are_accurate() {
        let mut worst = 0.0f64;
        for n in 1..=MAX_INT_SHININESS {
            for k in 0..=4000 {
                let x: Lane =
                    std::array::from_fn(|i| (k * LANES + i) as f32 / (4001 * LANES) as f32);
                let got = pow_int_lanes(&x, n);
                for i in 0..LANES {
                    let want = (x[i] as f64).powi(n as i32);
                    worst = worst.max((got[i] as f64 - want).abs());
                }
            }
        }
        assert!(worst < 8e-6, "worst absolute error {worst}");
        assert_eq!(shared_int_shininess(&[32.0; LANES]), Some(32));
        assert_eq!(shared_int_shininess(&[32.5; LANES]), None);
        assert_eq!(shared_int_shininess(&[0.0; LANES]), None);
        assert_eq!(shared_int_shininess(&[65.0; LANES]), None);
        let mut mixed = [5.0; LANES];
        mixed[3] = 6.0;
        assert_eq!(shared_int_shininess(&mixed), None);
    }

    #[test]
    fn per_lane_powers_match_the_shared_exponent_path() {
        let x: Lane = std::array::from_fn(|i| 0.05 + 0.11 * i as f32);
        for n in 1..=MAX_INT_SHININESS {
            let shared = pow_int_lanes(&x, n);
            let mut s = [n as f32; LANES];
            s[3] = 7.5; // a non-integer neighbour must not change the others
            let mixed = pow_lanes(&x, &s);
            for i in (0..LANES).filter(|&i| i != 3) {
                assert_eq!(mixed[i].to_bits(), shared[i].to_bits(), "n = {n}, lane {i}");
            }
            assert_eq!(mixed[3], pow_unit(x[3], 7.5));
        }
        let s = [0.0, 0.5, 65.0, 64.0, 1.0, 100.0, 2.5, 3.0];
        let got = pow_lanes(&x, &s);
        for i in 0..LANES {
            let want = if [3, 4, 7].contains(&i) {
                pow_int_lanes(&x, s[i] as u32)[i]
            } else {
                pow_unit(x[i], s[i])
            };
            assert_eq!(got[i].to_bits(), want.to_bits(), "lane {i}");
        }
    }
}
