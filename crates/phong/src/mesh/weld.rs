//! Vertices at equal positions, as one: what "the same point" means for smoothing and for
//! topology, where a mesh duplicates vertices along texture or normal seams.

use glam::Vec3;
use std::collections::HashMap;

/// The vertices of `positions` welded by position (equal coordinates: bit for bit, −0 and +0
/// one value): each vertex's weld id, ids numbered in order of first appearance, and how many
/// there are.
pub(crate) fn weld_by_position(positions: &[Vec3]) -> (Vec<u32>, usize) {
    let mut id_of_bits: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    let ids = positions
        .iter()
        .map(|v| {
            let next = id_of_bits.len() as u32;
            // `+ 0.0` turns −0 into +0 and changes nothing else.
            let key = (*v + Vec3::ZERO).to_array().map(f32::to_bits);
            *id_of_bits.entry(key).or_insert(next)
        })
        .collect();
    (ids, id_of_bits.len())
}
