//! The smooth normals of the corners of a large fan (SPEC §6: a corner takes the area-weighted
//! sum of the normals of the faces around its position whose unit normal is within the crease
//! of its own face's) without testing every face of the fan for every corner, which is
//! quadratic in the fan's size: a k-d tree over the faces' unit normals, each node with the box
//! of its unit normals and the sum of its faces' weighted normals. A corner's sum takes whole
//! nodes whose every face passes the crease test, skips nodes where none does, and tests faces
//! one by one only in the leaves that the crease's boundary crosses.
//!
//! Each face is decided by the test the corner by corner sum makes, `unit·own ≥ cos_crease` in
//! `f32`: a node is taken or skipped whole only when the exact bounds of `unit·own` over its
//! box clear `cos_crease` by more than the rounding of that dot product.
//!
//! The order of the additions depends only on which faces pass, not on the corner: a node
//! contributes the sum of its two children's contributions (left first), a leaf the sum of its
//! passing faces in its order, and a node's stored sum is what that gives when all its faces
//! pass. So two corners that take the same faces get bitwise the same normal, and their vertex
//! is not split.

use glam::Vec3;

/// Faces per leaf at most.
const LEAF_FACES: usize = 8;
/// More than the rounding error of an `f32` dot product of two vectors of length at most 2
/// (three products and two sums: under 4 · 2⁻²⁴ · 4).
const DOT_MARGIN: f64 = 1e-6;

/// The faces around one position, arranged for crease queries (see the module docs).
pub(super) struct FanTree {
    nodes: Vec<Node>,
    /// The faces, each once, in the order the leaves hold them.
    faces: Vec<u32>,
}

/// A node of a [`FanTree`]: the box of its faces' unit normals and their weighted sum.
struct Node {
    lo: Vec3,
    hi: Vec3,
    /// Its contribution when all its faces pass.
    sum: Vec3,
    children: Children,
}

enum Children {
    /// `FanTree::faces[start..end]`.
    Leaf { start: usize, end: usize },
    /// Node indices.
    Split { left: usize, right: usize },
}

impl FanTree {
    /// The tree of `faces` (the faces around a position in face order; a face that uses the
    /// position twice is listed twice, next to itself, and counts once), with each face's
    /// `weighted` and `unit` normal.
    pub fn new(faces: &[u32], weighted: &[Vec3], unit: &[Vec3]) -> FanTree {
        let mut members: Vec<u32> = Vec::with_capacity(faces.len());
        for &g in faces {
            if members.last() != Some(&g) {
                members.push(g);
            }
        }
        let mut tree = FanTree {
            nodes: Vec::with_capacity(2 * members.len() / LEAF_FACES + 1),
            faces: Vec::new(),
        };
        tree.build(&mut members, 0, weighted, unit);
        tree.faces = members;
        tree
    }

    /// Builds the node of `members` (at `start` in the final face order) and returns its index.
    fn build(
        &mut self,
        members: &mut [u32],
        start: usize,
        weighted: &[Vec3],
        unit: &[Vec3],
    ) -> usize {
        let (lo, hi) = (members.iter())
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &g| {
                (lo.min(unit[g as usize]), hi.max(unit[g as usize]))
            });
        let at = self.nodes.len();
        if members.len() <= LEAF_FACES {
            // In face order (any fixed order would do).
            members.sort_unstable();
            let mut sum = Vec3::ZERO;
            for &g in members.iter() {
                sum += weighted[g as usize];
            }
            self.nodes.push(Node {
                lo,
                hi,
                sum,
                children: Children::Leaf {
                    start,
                    end: start + members.len(),
                },
            });
            return at;
        }
        // Split at the median along the box's widest axis (ties by face, so the split is
        // the same on every run).
        let axis = (hi - lo)
            .to_array()
            .iter()
            .enumerate()
            .fold(
                0,
                |best, (i, &w)| {
                    if w > (hi - lo)[best] { i } else { best }
                },
            );
        let mid = members.len() / 2;
        members.select_nth_unstable_by(mid, |&a, &b| {
            let (ka, kb) = (unit[a as usize][axis], unit[b as usize][axis]);
            ka.total_cmp(&kb).then(a.cmp(&b))
        });
        self.nodes.push(Node {
            lo,
            hi,
            sum: Vec3::ZERO,
            children: Children::Leaf { start, end: start },
        });
        let (first, second) = members.split_at_mut(mid);
        let left = self.build(first, start, weighted, unit);
        let right = self.build(second, start + mid, weighted, unit);
        let sum = self.nodes[left].sum + self.nodes[right].sum;
        self.nodes[at].sum = sum;
        self.nodes[at].children = Children::Split { left, right };
        at
    }

    /// The normal of a corner whose own face has unit normal `own`: the normalised sum of the
    /// weighted normals of the faces whose unit normal `u` has `u·own ≥ cos_crease`.
    pub fn normal_within(
        &self,
        own: Vec3,
        cos_crease: f32,
        weighted: &[Vec3],
        unit: &[Vec3],
    ) -> Vec3 {
        let query = Query {
            own,
            cos_crease,
            weighted,
            unit,
        };
        self.contribution(0, &query).normalize_or_zero()
    }

    /// Node `i`'s part of the sum for `query` (see the module docs).
    fn contribution(&self, i: usize, query: &Query) -> Vec3 {
        let node = &self.nodes[i];
        let (lower, upper) = dot_bounds(query.own, node.lo, node.hi);
        let cos = f64::from(query.cos_crease);
        if lower - DOT_MARGIN >= cos {
            return node.sum;
        }
        if upper + DOT_MARGIN < cos {
            return Vec3::ZERO;
        }
        match node.children {
            Children::Leaf { start, end } => {
                let mut sum = Vec3::ZERO;
                for &g in &self.faces[start..end] {
                    if query.unit[g as usize].dot(query.own) >= query.cos_crease {
                        sum += query.weighted[g as usize];
                    }
                }
                sum
            }
            Children::Split { left, right } => {
                self.contribution(left, query) + self.contribution(right, query)
            }
        }
    }
}

/// One corner's question to a [`FanTree`].
struct Query<'a> {
    own: Vec3,
    cos_crease: f32,
    weighted: &'a [Vec3],
    unit: &'a [Vec3],
}

/// The least and greatest `own·u` (exactly, in `f64`) over the vectors `u` of the box
/// `lo..=hi`.
fn dot_bounds(own: Vec3, lo: Vec3, hi: Vec3) -> (f64, f64) {
    let (mut lower, mut upper) = (0.0, 0.0);
    for c in 0..3 {
        let (a, b) = (
            f64::from(own[c]) * f64::from(lo[c]),
            f64::from(own[c]) * f64::from(hi[c]),
        );
        lower += a.min(b);
        upper += a.max(b);
    }
    (lower, upper)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_numbers::signed_unit_numbers;
    use glam::DVec3;

    /// The faces of a fan around the origin with `n` faces whose rim's height `z(angle)` varies.
    fn fan(n: usize, z: impl Fn(f32) -> f32) -> (Vec<Vec3>, Vec<Vec3>) {
        let rim = |i: usize| {
            let a = i as f32 * std::f32::consts::TAU / n as f32;
            Vec3::new(a.cos(), a.sin(), z(a))
        };
        let weighted: Vec<Vec3> = (0..n)
            .map(|i| rim(i).cross(rim((i + 1) % n)) * 0.5)
            .collect();
        let unit = weighted.iter().map(|w| w.normalize_or_zero()).collect();
        (weighted, unit)
    }

    /// Faces in six clusters of 150 around the axes' directions, each normal up to about 3°
    /// off its axis: at a crease of 20° each corner takes exactly its own cluster, from a
    /// different own normal each time.
    fn clusters(next: &mut impl FnMut() -> f32) -> (Vec<Vec3>, Vec<Vec3>) {
        let axes = [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ];
        let mut weighted = Vec::new();
        for axis in axes {
            for _ in 0..150 {
                let jitter = Vec3::new(next(), next(), next()) * 0.03;
                weighted.push((axis + jitter) * (1.5 + next()));
            }
        }
        let unit = weighted.iter().map(|w| w.normalize_or_zero()).collect();
        (weighted, unit)
    }

    /// Every corner's normal is the sum over exactly the faces that pass its `f32` crease test
    /// (checked against that sum in `f64`: one face more or fewer would move it by far more
    /// than the tolerance), and corners that take the same faces get the same bits (from
    /// different own normals): a cone, a wavy fan whose normals spread in two directions,
    /// clustered normals, and faces turned at random, at several creases.
    #[test]
    fn a_corner_takes_exactly_the_faces_within_its_crease() {
        let mut next = signed_unit_numbers(0x9e37_79b9_7f4a_7c15);
        let random: Vec<Vec3> = (0..600)
            .map(|_| Vec3::new(next(), next(), next()) * (1.0 + next()))
            .collect();
        let fans = [
            fan(2000, |_| -0.8),
            fan(1500, |a| 0.6 * (5.0 * a).sin()),
            clusters(&mut next),
            (
                random.clone(),
                random.iter().map(|w| w.normalize_or_zero()).collect(),
            ),
        ];
        // Corners that took the same faces as an earlier corner with another own normal.
        let mut shared_sets = 0;
        for (weighted, unit) in &fans {
            let faces: Vec<u32> = (0..weighted.len() as u32).collect();
            let tree = FanTree::new(&faces, weighted, unit);
            for crease in [60.0f32, 20.0, 5.0, 180.0] {
                let cos = crease.to_radians().cos();
                let mut by_set: std::collections::HashMap<Vec<u32>, ([u32; 3], [u32; 3])> =
                    Default::default();
                for own in unit {
                    let got = tree.normal_within(*own, cos, weighted, unit);
                    let set: Vec<u32> = faces
                        .iter()
                        .copied()
                        .filter(|&g| unit[g as usize].dot(*own) >= cos)
                        .collect();
                    let exact = set
                        .iter()
                        .fold(DVec3::ZERO, |s, &g| s + weighted[g as usize].as_dvec3())
                        .normalize_or_zero();
                    assert!(
                        (got.as_dvec3() - exact).length() < 2e-6,
                        "crease {crease}: {got} against {exact}"
                    );
                    let bits = got.to_array().map(f32::to_bits);
                    let own_bits = own.to_array().map(f32::to_bits);
                    if let Some((before, before_own)) = by_set.insert(set, (bits, own_bits)) {
                        assert_eq!(before, bits, "crease {crease}: the same faces");
                        shared_sets += usize::from(before_own != own_bits && crease < 180.0);
                    }
                }
            }
        }
        // Such corners were among them, below the crease where all faces pass (the clusters).
        assert!(shared_sets > 500, "{shared_sets}");
    }

    /// A face listed twice (it uses the position twice) counts once, as in the corner by
    /// corner sum.
    #[test]
    fn a_repeated_face_counts_once() {
        let (weighted, unit) = fan(100, |_| -0.3);
        let once: Vec<u32> = (0..100).collect();
        let twice: Vec<u32> = (0..100).flat_map(|g| [g, g]).collect();
        let (a, b) = (
            FanTree::new(&once, &weighted, &unit),
            FanTree::new(&twice, &weighted, &unit),
        );
        for own in &unit {
            let n = |t: &FanTree| t.normal_within(*own, 0.5, &weighted, &unit).to_array();
            assert_eq!(n(&a), n(&b));
        }
    }
}
