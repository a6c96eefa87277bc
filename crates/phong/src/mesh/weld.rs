//! Vertices at equal positions, as one: what "the same point" means for smoothing and for
//! topology, where a mesh duplicates vertices along texture or normal seams.

use glam::Vec3;
use rayon::prelude::*;

/// The vertices of `positions` welded by position (equal coordinates: bit for bit, −0 and +0
/// one value): each vertex's weld id, ids numbered in order of first appearance, and how many
/// there are.
///
/// By sorting (position bits, index) keys rather than hashing: no hash table of a million
/// entries missing the cache on every insert, and no input that a hash can be made slow on.
pub(crate) fn weld_by_position(positions: &[Vec3]) -> (Vec<u32>, usize) {
    let keys = |(i, v): (usize, &Vec3)| {
        // `+ 0.0` turns −0 into +0 and changes nothing else.
        let [x, y, z] = (*v + Vec3::ZERO).to_array().map(f32::to_bits);
        (u128::from(x) << 96) | (u128::from(y) << 64) | (u128::from(z) << 32) | i as u128
    };
    let mut sorted: Vec<u128> = positions.par_iter().enumerate().map(keys).collect();
    sorted.par_sort_unstable();
    // Equal positions are runs of the sorted keys, each led by its lowest index: the position's
    // first appearance.
    let mut first = vec![0u32; positions.len()];
    for run in sorted.chunk_by(|a, b| a >> 32 == b >> 32) {
        let leader = run[0] as u32;
        for &k in run {
            first[k as u32 as usize] = leader;
        }
    }
    // A leader takes the next id; every other vertex comes after its leader and takes its id.
    let mut ids = vec![0u32; positions.len()];
    let mut count = 0;
    for (i, &leader) in first.iter().enumerate() {
        ids[i] = if leader as usize == i {
            count += 1;
            count - 1
        } else {
            ids[leader as usize]
        };
    }
    (ids, count as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// The weld as one map from position bits to the next id: the plain version, as the oracle.
    fn weld_by_one_map(positions: &[Vec3]) -> (Vec<u32>, usize) {
        let mut id_of_bits: HashMap<[u32; 3], u32> = HashMap::new();
        let ids = (positions.iter())
            .map(|v| {
                let next = id_of_bits.len() as u32;
                *id_of_bits
                    .entry((*v + Vec3::ZERO).to_array().map(f32::to_bits))
                    .or_insert(next)
            })
            .collect();
        (ids, id_of_bits.len())
    }

    /// Positions from a small grid (so many repeat, in no order), with −0 beside +0 and a NaN:
    /// the ids are the oracle's.
    #[test]
    fn welding_numbers_positions_in_order_of_first_appearance() {
        // Eight values a coordinate, so at most 512 positions.
        let mut next = crate::test_numbers::signed_unit_numbers(7);
        let mut coordinate = || (next() * 4.0).floor() * 0.5;
        let mut positions: Vec<Vec3> = (0..5000)
            .map(|_| Vec3::new(coordinate(), coordinate(), coordinate()))
            .collect();
        positions.extend([
            Vec3::new(-0.0, 0.0, 0.0),
            Vec3::ZERO,
            Vec3::new(f32::NAN, 1.0, 1.0),
        ]);
        let (ids, count) = weld_by_position(&positions);
        assert_eq!((ids.clone(), count), weld_by_one_map(&positions));
        // Many positions repeat, and the two zeros are one.
        assert!(count < 600, "{count}");
        assert_eq!(ids[5000], ids[5001]);
    }
}
