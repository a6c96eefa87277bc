//! A fixed sequence of pseudo-random numbers for tests that probe many points: the same
//! numbers on every run and machine (xorshift64), so a failure names a reproducible case.

/// Numbers in `[−1, 1)` from the xorshift64 state `seed` (not zero).
pub(crate) fn signed_unit_numbers(seed: u64) -> impl FnMut() -> f32 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 23) as f32 - 1.0
    }
}
