//! The one place with `unsafe`: running a kernel compiled for AVX2 when the CPU has it, and the
//! few 8-lane operations written with AVX2 intrinsics.
//!
//! The hot loops (shading packets, rasterisation) are plain safe Rust over fixed-size lane
//! arrays, marked `#[inline(always)]`; inlined into a `#[target_feature(enable = "avx2")]`
//! function they are compiled with 256-bit vectors. Rust never fuses `a·b + c` into an FMA
//! without an explicit `mul_add`, and AVX2 and SSE2 round every `+ − × ÷ √` identically
//! (IEEE 754), so both paths give the same bytes; only the speed differs.
//!
//! Where the compiler's vectoriser does poorly (the rasteriser's depth test, whose lane masks
//! it splits into halves and rebuilds lane by lane), a kernel calls a method of its [`Isa`]
//! instead: [`Portable`] computes it in plain Rust, [`Avx2`] with the corresponding AVX2
//! instructions, bit for bit the same (integer arithmetic, IEEE comparisons and selects).
//! An [`Avx2`] value exists only where [`with_best_simd`] has checked that the CPU has AVX2.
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
        SimdLevel::Portable => kernel.run(Portable),
    }
}

/// A piece of work whose `run` is `#[inline(always)]`, so it can be compiled for AVX2.
pub(crate) trait Kernel {
    /// What the work produces.
    type Output;
    /// Does the work with the operations of `isa` (implementations mark this
    /// `#[inline(always)]`).
    fn run<I: Isa>(self, isa: I) -> Self::Output;
}

/// Runs `kernel`, compiled with AVX2 enabled when this CPU supports it.
#[inline(always)]
pub(crate) fn with_best_simd<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `run_avx2` only requires AVX2 (its target feature), and the check just
            // above proved that this CPU has it; so does the `Avx2` token it hands on.
            return unsafe { run_avx2(kernel, Avx2 { _checked: () }) };
        }
    }
    kernel.run(Portable)
}

/// Asks the CPU to bring `items[index]` into its caches, for a read a little later (loops
/// that chase indices through large arrays: the load then finds the line there instead of
/// waiting for memory). Only a hint: nothing is read, and an index past the end asks nothing.
#[inline(always)]
pub(crate) fn prefetch<T>(items: &[T], index: usize) {
    #[cfg(target_arch = "x86_64")]
    if let Some(item) = items.get(index) {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: `_mm_prefetch` needs SSE, which every x86-64 CPU has (it is in the target's
        // baseline); a prefetch reads no memory and cannot fault, and the pointer is to a
        // live element anyway.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(item).cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (items, index);
}

/// `kernel.run(isa)`, with everything inlined into it compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<K: Kernel>(kernel: K, isa: Avx2) -> K::Output {
    kernel.run(isa)
}

/// One chunk of eight pixels of a row, as the rasteriser walks a triangle: what every sample's
/// test of the chunk shares.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ChunkRow<'a> {
    /// Each edge's lane offsets from lane 0.
    pub lanes: &'a [[i32; 8]; 3],
    /// Each edge's biased value at the centre of lane 0 (inside where the sum is ≥ 0).
    pub e: [i32; 3],
    /// Lanes `lo..=hi` are within the triangle's columns.
    pub lo: i32,
    /// See `lo`.
    pub hi: i32,
    /// The depth at lane k's centre is `z_row + zx · (dx + k)`.
    pub z_row: f32,
    /// See `z_row`.
    pub zx: f32,
    /// See `z_row`.
    pub dx: i32,
}

/// One sample's offset from the pixel centres: its edge steps and its depth step.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SampleStep {
    /// Added to each edge's value.
    pub edges: [i32; 3],
    /// Added to the depth.
    pub depth: f32,
}

/// The buffers of one chunk of one sample plane.
pub(crate) struct ChunkBuffers<'a> {
    /// Depths.
    pub depth: &'a mut [f32; 8],
    /// List positions of the triangles shown.
    pub shown: &'a mut [u32; 8],
}

/// What [`Isa::keep_nearer`] did to a chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Kept {
    /// How many lanes took the fragment (it was nearer).
    pub nearer: u32,
    /// Bit j: lane j is covered at exactly the depth it holds, and was left as it was: a tie,
    /// which the caller breaks by submission rank lane by lane (ties are rare, so the planes
    /// store no ranks).
    pub ties: u32,
}

/// The operations a kernel may take from the instruction set it runs on.
pub(crate) trait Isa: Copy {
    /// A chunk prepared for its samples' tests.
    type Chunk: Copy;

    /// Prepares `row` for [`Isa::keep_nearer`].
    fn chunk(self, row: &ChunkRow) -> Self::Chunk;

    /// Keeps, in each lane of `chunk` that the triangle covers at the sample `step` from the
    /// centres (`None`: at the centres; covered: every edge sum ≥ 0, within the columns), the
    /// fragment of list position `slot` when it is nearer than `b` holds (`GL_LESS`); returns
    /// how many lanes it kept and which covered lanes hold exactly its depth (see [`Kept`]).
    /// A sample that no lane covers leaves `b` untouched.
    fn keep_nearer(
        self,
        chunk: &Self::Chunk,
        step: Option<&SampleStep>,
        slot: u32,
        b: ChunkBuffers,
    ) -> Kept;

    /// [`Isa::keep_nearer`]'s depths alone: each covered lane's depth where it is nearer than
    /// `depth` holds (`GL_LESS`; no triangle is recorded and no tie reported).
    fn keep_nearer_depth(
        self,
        chunk: &Self::Chunk,
        step: Option<&SampleStep>,
        depth: &mut [f32; 8],
    );
}

/// Plain Rust, for any CPU.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Portable;

/// AVX2 instructions; only [`with_best_simd`] makes one, after checking the CPU.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2 {
    _checked: (),
}

/// A chunk for [`Portable`]: each lane's edge sums, column test and depth.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PortableChunk {
    edges: [[i32; 8]; 3],
    /// Negative outside the columns.
    columns: [i32; 8],
    z: [f32; 8],
}

impl Isa for Portable {
    type Chunk = PortableChunk;

    #[inline(always)]
    fn chunk(self, row: &ChunkRow) -> PortableChunk {
        let mut c = PortableChunk {
            edges: [[0; 8]; 3],
            columns: [0; 8],
            z: [0.0; 8],
        };
        for k in 0..3 {
            for j in 0..8 {
                // Offsets wrap, sums are exact (every lane value fits, see the rasteriser).
                c.edges[k][j] = row.lanes[k][j].wrapping_add(row.e[k]);
            }
        }
        for j in 0..8 {
            let jj = j as i32;
            c.columns[j] = (jj - row.lo) | (row.hi - jj);
            c.z[j] = row.z_row + row.zx * (row.dx + jj) as f32;
        }
        c
    }

    #[inline(always)]
    fn keep_nearer(
        self,
        c: &PortableChunk,
        step: Option<&SampleStep>,
        slot: u32,
        b: ChunkBuffers,
    ) -> Kept {
        let (steps, dz) = step.map_or(([0; 3], None), |s| (s.edges, Some(s.depth)));
        let mut outside = [0i32; 8];
        for (j, out) in outside.iter_mut().enumerate() {
            let edges = c.edges[0][j].wrapping_add(steps[0])
                | c.edges[1][j].wrapping_add(steps[1])
                | c.edges[2][j].wrapping_add(steps[2]);
            // All-ones / zero lane masks from sign bits.
            *out = (edges | c.columns[j]) >> 31;
        }
        if step.is_some() && outside.iter().all(|&o| o == -1) {
            return Kept { nearer: 0, ties: 0 };
        }
        let mut z = c.z;
        if let Some(dz) = dz {
            for z in &mut z {
                *z += dz;
            }
        }
        let (old_d, old_id) = (*b.depth, *b.shown);
        let (mut keep, mut ties) = ([0i32; 8], 0u32);
        for j in 0..8 {
            keep[j] = !outside[j] & -((z[j] < old_d[j]) as i32);
            ties |= u32::from((outside[j] == 0) & (z[j] == old_d[j])) << j;
        }
        for j in 0..8 {
            let k = keep[j];
            b.depth[j] =
                f32::from_bits((z[j].to_bits() & k as u32) | (old_d[j].to_bits() & !k as u32));
            b.shown[j] = (slot & k as u32) | (old_id[j] & !k as u32);
        }
        Kept {
            nearer: keep.iter().map(|&k| (k & 1) as u32).sum(),
            ties,
        }
    }

    #[inline(always)]
    fn keep_nearer_depth(self, c: &PortableChunk, step: Option<&SampleStep>, depth: &mut [f32; 8]) {
        let (steps, dz) = step.map_or(([0; 3], 0.0), |s| (s.edges, s.depth));
        for (j, depth) in depth.iter_mut().enumerate() {
            let edges = c.edges[0][j].wrapping_add(steps[0])
                | c.edges[1][j].wrapping_add(steps[1])
                | c.edges[2][j].wrapping_add(steps[2]);
            let z = if step.is_some() { c.z[j] + dz } else { c.z[j] };
            let covered = (edges | c.columns[j]) >= 0;
            *depth = if covered & (z < *depth) { z } else { *depth };
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl Isa for Avx2 {
    type Chunk = avx2::Chunk;

    #[inline(always)]
    fn chunk(self, row: &ChunkRow) -> avx2::Chunk {
        // SAFETY: an `Avx2` exists only where `with_best_simd` found AVX2 on this CPU.
        unsafe { avx2::chunk(row) }
    }

    #[inline(always)]
    fn keep_nearer(
        self,
        chunk: &avx2::Chunk,
        step: Option<&SampleStep>,
        slot: u32,
        b: ChunkBuffers,
    ) -> Kept {
        // SAFETY: as in `chunk`.
        unsafe { avx2::keep_nearer(chunk, step, slot, b) }
    }

    #[inline(always)]
    fn keep_nearer_depth(
        self,
        chunk: &avx2::Chunk,
        step: Option<&SampleStep>,
        depth: &mut [f32; 8],
    ) {
        // SAFETY: as in `chunk`.
        unsafe { avx2::keep_nearer_depth(chunk, step, depth) }
    }
}

#[cfg(not(target_arch = "x86_64"))]
impl Isa for Avx2 {
    type Chunk = PortableChunk;

    fn chunk(self, row: &ChunkRow) -> PortableChunk {
        Portable.chunk(row)
    }

    fn keep_nearer(
        self,
        chunk: &PortableChunk,
        step: Option<&SampleStep>,
        slot: u32,
        b: ChunkBuffers,
    ) -> Kept {
        Portable.keep_nearer(chunk, step, slot, b)
    }

    fn keep_nearer_depth(
        self,
        chunk: &PortableChunk,
        step: Option<&SampleStep>,
        depth: &mut [f32; 8],
    ) {
        Portable.keep_nearer_depth(chunk, step, depth)
    }
}

/// [`Isa`] in AVX2: the same integer sums and masks, the same ordered IEEE comparisons (`<`
/// and `==` are false with a NaN), the same products, sums and selects as [`Portable`].
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{ChunkBuffers, ChunkRow, Kept, SampleStep};
    use std::arch::x86_64::*;

    /// A chunk in registers: edge sums, column signs, depths.
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct Chunk {
        edges: [__m256i; 3],
        columns: __m256i,
        z: __m256,
    }

    /// See [`super::Isa::chunk`].
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) unsafe fn chunk(row: &ChunkRow) -> Chunk {
        // SAFETY: the loads read the three 8-element arrays of `row.lanes` (32 bytes each,
        // unaligned loads); AVX2 is present (this function's contract).
        unsafe {
            let lane = |k: usize| _mm256_loadu_si256(row.lanes[k].as_ptr().cast());
            let edges = [0, 1, 2].map(|k| _mm256_add_epi32(lane(k), _mm256_set1_epi32(row.e[k])));
            let j = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
            let left = _mm256_sub_epi32(j, _mm256_set1_epi32(row.lo));
            let right = _mm256_sub_epi32(_mm256_set1_epi32(row.hi), j);
            let x = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(row.dx), j));
            let z = _mm256_add_ps(
                _mm256_set1_ps(row.z_row),
                _mm256_mul_ps(_mm256_set1_ps(row.zx), x),
            );
            Chunk {
                edges,
                columns: _mm256_or_si256(left, right),
                z,
            }
        }
    }

    /// See [`super::Isa::keep_nearer`].
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) unsafe fn keep_nearer(
        c: &Chunk,
        step: Option<&SampleStep>,
        slot: u32,
        b: ChunkBuffers,
    ) -> Kept {
        // SAFETY: every pointer read or written is one of the 8-element arrays borrowed by
        // `b` (32 bytes each), with unaligned loads and stores; AVX2 is present (this
        // function's contract).
        unsafe {
            let (outside, z) = at_sample(c, step);
            if step.is_some() && _mm256_testc_si256(outside, _mm256_set1_epi32(-1)) == 1 {
                return Kept { nearer: 0, ties: 0 };
            }
            let old_d = _mm256_loadu_ps(b.depth.as_ptr());
            let old_id = _mm256_loadu_si256(b.shown.as_ptr().cast());
            let less = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LT_OQ>(z, old_d));
            let equal = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_EQ_OQ>(z, old_d));
            let keep = _mm256_andnot_si256(outside, less);
            let ties = _mm256_andnot_si256(outside, equal);
            let keep_ps = _mm256_castsi256_ps(keep);
            _mm256_storeu_ps(b.depth.as_mut_ptr(), _mm256_blendv_ps(old_d, z, keep_ps));
            let shown = _mm256_blendv_epi8(old_id, _mm256_set1_epi32(slot as i32), keep);
            _mm256_storeu_si256(b.shown.as_mut_ptr().cast(), shown);
            Kept {
                nearer: (_mm256_movemask_ps(keep_ps) as u32).count_ones(),
                ties: _mm256_movemask_ps(_mm256_castsi256_ps(ties)) as u32,
            }
        }
    }

    /// The lanes of chunk `c` outside the triangle at the sample `step` (all-ones lanes) and
    /// their depths there.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn at_sample(c: &Chunk, step: Option<&SampleStep>) -> (__m256i, __m256) {
        let (mut edges, mut z) = (c.edges, c.z);
        if let Some(s) = step {
            for (e, &step) in edges.iter_mut().zip(&s.edges) {
                *e = _mm256_add_epi32(*e, _mm256_set1_epi32(step));
            }
            z = _mm256_add_ps(z, _mm256_set1_ps(s.depth));
        }
        let signs = _mm256_or_si256(
            _mm256_or_si256(edges[0], edges[1]),
            _mm256_or_si256(edges[2], c.columns),
        );
        (_mm256_srai_epi32::<31>(signs), z)
    }

    /// See [`super::Isa::keep_nearer_depth`].
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) unsafe fn keep_nearer_depth(
        c: &Chunk,
        step: Option<&SampleStep>,
        depth: &mut [f32; 8],
    ) {
        // SAFETY: the load and store are of the 8 floats `depth` borrows (unaligned); AVX2
        // is present (this function's contract).
        unsafe {
            let (outside, z) = at_sample(c, step);
            let old = _mm256_loadu_ps(depth.as_ptr());
            let less = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LT_OQ>(z, old));
            let keep = _mm256_castsi256_ps(_mm256_andnot_si256(outside, less));
            _mm256_storeu_ps(depth.as_mut_ptr(), _mm256_blendv_ps(old, z, keep));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::NO_TRIANGLE;

    /// A prefetch asks nothing of an index past the end (the callers pass indices a few picks
    /// ahead, and ends whose arrays another block holds) and leaves the data as it was.
    #[test]
    fn prefetch_past_the_end_is_nothing() {
        let items = [1u32, 2, 3];
        for i in [0, 2, 3, usize::MAX] {
            prefetch(&items, i);
        }
        prefetch::<u64>(&[], 0);
        assert_eq!(items, [1, 2, 3]);
    }

    /// The AVX2 chunk test against the portable one on random lanes, columns, ties and NaNs,
    /// at the centres and at samples.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_chunk_test_is_the_portable_one() {
        assert!(std::arch::is_x86_feature_detected!("avx2"), "no AVX2 here");
        struct Compare;
        impl Kernel for Compare {
            type Output = (usize, usize);
            #[inline(always)]
            fn run<I: Isa>(self, isa: I) -> (usize, usize) {
                let mut seed = 3u64;
                let mut next = move || {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (seed >> 33) as i32
                };
                let pick = [0.25f32, 0.5, 0.75, f32::NAN, 1.0, 0.0, -0.0];
                let (mut kept, mut ties) = (0, 0);
                for case in 0..20000 {
                    let lanes = [0, 1, 2].map(|_| [0; 8].map(|_: i32| next() % 1000 - 150));
                    let row = ChunkRow {
                        lanes: &lanes,
                        e: [0; 3].map(|_: i32| next() % 600 - 300),
                        lo: next() % 5 - 1,
                        hi: 3 + next() % 6,
                        z_row: pick[(next() % 7) as usize],
                        zx: [0.0, 0.125, -0.25, 1e-3][(next() % 4) as usize],
                        dx: next() % 20 - 10,
                    };
                    let sample = SampleStep {
                        edges: [0; 3].map(|_: i32| next() % 200 - 100),
                        depth: [0.0, 0.125, -0.125][(next() % 3) as usize],
                    };
                    let step = (case % 2 == 1).then_some(&sample);
                    let slot = (next() % 50) as u32;
                    let depth = [0; 8].map(|_: i32| pick[(next() % 7) as usize]);
                    let shown = [0; 8].map(|_: i32| match next() % 8 {
                        0 => NO_TRIANGLE,
                        k => k as u32,
                    });
                    let (mut a, mut p) = ((depth, shown), (depth, shown));
                    fn buffers(t: &mut ([f32; 8], [u32; 8])) -> ChunkBuffers<'_> {
                        ChunkBuffers {
                            depth: &mut t.0,
                            shown: &mut t.1,
                        }
                    }
                    let (ca, cp) = (isa.chunk(&row), Portable.chunk(&row));
                    let ka = isa.keep_nearer(&ca, step, slot, buffers(&mut a));
                    let kp = Portable.keep_nearer(&cp, step, slot, buffers(&mut p));
                    assert_eq!(ka, kp, "case {case}");
                    assert_eq!(a.0.map(f32::to_bits), p.0.map(f32::to_bits), "case {case}");
                    assert_eq!(a.1, p.1, "case {case}");
                    // The depth-only test leaves the same depths.
                    let (mut da, mut dp) = (depth, depth);
                    isa.keep_nearer_depth(&ca, step, &mut da);
                    Portable.keep_nearer_depth(&cp, step, &mut dp);
                    assert_eq!(da.map(f32::to_bits), a.0.map(f32::to_bits), "case {case}");
                    assert_eq!(dp.map(f32::to_bits), a.0.map(f32::to_bits), "case {case}");
                    // A lane changes only where the fragment is nearer; a tie is left as it was.
                    for j in 0..8 {
                        if a.1[j] != shown[j] {
                            assert!(a.1[j] == slot && a.0[j] < depth[j], "case {case}");
                        }
                        if (ka.ties >> j) & 1 == 1 {
                            assert!(a.1[j] == shown[j] && a.0[j] == depth[j], "case {case}");
                        }
                    }
                    kept += ka.nearer as usize;
                    ties += ka.ties.count_ones() as usize;
                }
                (kept, ties)
            }
        }
        let (kept, ties) = with_best_simd(Compare);
        assert!(kept > 10000, "the cases must keep fragments: {kept}");
        assert!(ties > 1000, "and meet ties: {ties}");
    }
}
