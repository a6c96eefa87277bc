//! The counting sorts of the simplifier: LSD radix sorts of 11-bit digits, stable (ties keep
//! their order), so that the simplifier's result does not depend on the thread count.

/// Turns the counts of a counting sort's buckets into the buckets' starts (exclusive prefix
/// sums).
fn counts_to_starts(count: &mut [usize]) {
    let mut sum = 0;
    for c in count.iter_mut() {
        let here = *c;
        *c = sum;
        sum += here;
    }
}

/// Sets `v`'s length to `len`, filling only what it grows by (the caller overwrites it all).
fn set_len<T: Copy + Default>(v: &mut Vec<T>, len: usize) {
    if v.len() > len {
        v.truncate(len);
    } else {
        v.resize(len, T::default());
    }
}

/// Sorts `v` stably (ties keep their order) by `key`, of which only the low `bits` bits may be
/// set, by LSD radix passes of 11 bits through `tmp`; a pass whose digit is the same for all is
/// skipped.
pub(super) fn radix_sort<T: Copy + Default>(
    v: &mut Vec<T>,
    tmp: &mut Vec<T>,
    bits: u32,
    key: impl Fn(&T) -> u32,
) {
    set_len(tmp, v.len());
    for shift in (0..bits).step_by(11) {
        let mut count = [0usize; 2048];
        for c in v.iter() {
            count[((key(c) >> shift) & 2047) as usize] += 1;
        }
        if count.contains(&v.len()) {
            continue;
        }
        counts_to_starts(&mut count);
        for c in v.iter() {
            let d = ((key(c) >> shift) & 2047) as usize;
            tmp[count[d]] = *c;
            count[d] += 1;
        }
        std::mem::swap(v, tmp);
    }
}

/// The items of `parts`, in order, into `out`, sorted like [`radix_sort`] by a key of at most
/// 22 bits (`tmp` is scratch): both digits are counted in one read of the parts, and the first
/// pass scatters straight from them, so they are not copied into one list first.
pub(super) fn radix_sort_parts<T: Copy + Default>(
    parts: &[Vec<T>],
    out: &mut Vec<T>,
    tmp: &mut Vec<T>,
    key: impl Fn(&T) -> u32,
) {
    let total = parts.iter().map(Vec::len).sum();
    set_len(out, total);
    set_len(tmp, total);
    let (mut low, mut high) = ([0usize; 2048], [0usize; 2048]);
    for c in parts.iter().flatten() {
        let k = key(c);
        debug_assert!(k < 1 << 22);
        low[(k & 2047) as usize] += 1;
        high[((k >> 11) & 2047) as usize] += 1;
    }
    // A digit that is the same for all is skipped (its pass would keep the order).
    let (skip_low, skip_high) = (low.contains(&total), high.contains(&total));
    counts_to_starts(&mut low);
    counts_to_starts(&mut high);
    if skip_low {
        let mut at = 0;
        for p in parts {
            tmp[at..at + p.len()].copy_from_slice(p);
            at += p.len();
        }
    } else {
        for c in parts.iter().flatten() {
            let d = (key(c) & 2047) as usize;
            tmp[low[d]] = *c;
            low[d] += 1;
        }
    }
    if skip_high {
        std::mem::swap(out, tmp);
    } else {
        for c in tmp.iter() {
            let d = ((key(c) >> 11) & 2047) as usize;
            out[high[d]] = *c;
            high[d] += 1;
        }
    }
}

/// Sorts `keys` stably by their bits `lo..hi` (LSD radix, 11 bits a pass).
pub(super) fn radix_sort_u64(keys: &mut Vec<u64>, lo: u32, hi: u32) {
    let mut tmp = vec![0u64; keys.len()];
    let mut shift = lo;
    while shift < hi {
        let width = (hi - shift).min(11);
        let mask = (1u64 << width) - 1;
        let mut count = vec![0usize; 1 << width];
        for &k in keys.iter() {
            count[((k >> shift) & mask) as usize] += 1;
        }
        counts_to_starts(&mut count);
        for &k in keys.iter() {
            let d = ((k >> shift) & mask) as usize;
            tmp[count[d]] = k;
            count[d] += 1;
        }
        std::mem::swap(keys, &mut tmp);
        shift += width;
    }
}
