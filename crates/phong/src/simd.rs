//! The one place with `unsafe`: running a closure compiled for AVX2 when the CPU has it.
//!
//! The hot loops (shading packets, rasterisation) are plain safe Rust over fixed-size lane
//! arrays, marked `#[inline(always)]`; inlined into a `#[target_feature(enable = "avx2")]`
//! function they are compiled with 256-bit vectors. Rust never fuses `a·b + c` into an FMA
//! without an explicit `mul_add`, and AVX2 and SSE2 round every `+ − × ÷ √` identically
//! (IEEE 754), so both paths give the same bytes; only the speed differs.
#![allow(unsafe_code)]

/// Which instruction set the hot loops are compiled for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum SimdLevel {
    /// AVX2 where the CPU has it, else the portable build (the renderer's choice).
    #[default]
    Best,
    /// The portable build only (what tests compare the AVX2 path against).
    #[cfg_attr(not(test), allow(dead_code))]
    Portable,
}

/// Runs `kernel` compiled for `level`.
#[inline(always)]
pub(crate) fn run_kernel<K: Kernel>(level: SimdLevel, kernel: K) -> K::Output {
    match level {
        SimdLevel::Best => with_best_simd(kernel),
        SimdLevel::Portable => kernel.run(),
    }
}

/// A piece of work whose `run` is `#[inline(always)]`, so it can be compiled for AVX2.
pub trait Kernel {
    /// What the work produces.
    type Output;
    /// Does the work (implementations mark this `#[inline(always)]`).
    fn run(self) -> Self::Output;
}

/// Runs `kernel`, compiled with AVX2 enabled when this CPU supports it.
#[inline(always)]
pub fn with_best_simd<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `run_avx2` only requires AVX2 (its target feature), and the check just
            // above proved that this CPU has it.
            return unsafe { run_avx2(kernel) };
        }
    }
    kernel.run()
}

/// `kernel.run()`, with everything inlined into it compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}
