//! Normals per corner (SPEC §6): `normals = "auto" | "file" | "smooth" | "faceted"` with a
//! crease angle, resolved into a mesh with one normal per vertex by splitting the vertices
//! whose corners get different normals.
//!
//! `smooth` welds the vertices of equal positions (bit for bit) for this purpose only, so texture
//! seams, duplicated vertices and separate groups do not show as hard edges; each corner then
//! takes the area-weighted sum of the normals of the faces around its position whose unit
//! normal is within the crease angle (≤) of its own face's. The faces around a position are
//! summed in face order, so the corners of one vertex that keep the same faces get bitwise the
//! same normal and the vertex is not split.

use super::Mesh;
use super::fan_tree::FanTree;
use super::normals::face_normal_weighted;
use super::weld::weld_by_position;
use glam::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::collections::HashMap;

/// The default `crease_angle`, degrees.
pub const DEFAULT_CREASE_ANGLE: f32 = 60.0;

/// Where a mesh's normals come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalsMode {
    /// The file's normals where it has them, else `Smooth`.
    #[default]
    Auto,
    /// The file's normals; an error where it has none.
    File,
    /// Welded by position, area-weighted, split at creases.
    Smooth,
    /// The face normal at every corner.
    Faceted,
}

/// `normals = "file"` on a mesh without normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoFileNormals;

impl Mesh {
    /// The mesh with one normal per vertex as `mode` says (`crease_angle` in degrees, for
    /// `Smooth` and an `Auto` that smooths); vertices are split where their corners differ,
    /// the triangles keep their order. A mesh whose own normals are used is borrowed as it is.
    pub fn with_normals(
        &self,
        mode: NormalsMode,
        crease_angle: f32,
    ) -> Result<Cow<'_, Mesh>, NoFileNormals> {
        match mode {
            NormalsMode::Auto => Ok(self.auto_normals(crease_angle)),
            NormalsMode::File if self.has_normals() || self.positions.is_empty() => {
                Ok(Cow::Borrowed(self))
            }
            NormalsMode::File => Err(NoFileNormals),
            NormalsMode::Smooth => Ok(Cow::Owned(self.smooth_normals(crease_angle))),
            NormalsMode::Faceted => Ok(Cow::Owned(self.split(&faceted(self)))),
        }
    }

    /// `normals = "auto"`: the mesh itself when it has normals, else with smooth ones.
    pub fn auto_normals(&self, crease_angle: f32) -> Cow<'_, Mesh> {
        if self.has_normals() {
            Cow::Borrowed(self)
        } else {
            Cow::Owned(self.smooth_normals(crease_angle))
        }
    }

    /// Whether the mesh has a normal per vertex.
    fn has_normals(&self) -> bool {
        self.normals.len() == self.positions.len() && !self.positions.is_empty()
    }

    /// The mesh with `smooth` normals (see the module docs), whatever normals it had.
    pub fn smooth_normals(&self, crease_angle: f32) -> Mesh {
        self.split(&smooth(self, crease_angle))
    }

    /// The mesh with corner normals `corners` (one per corner of each triangle): a vertex per
    /// distinct (vertex, normal) pair, in order of first use.
    ///
    /// Most vertices keep one normal (all their corners' normals are bitwise equal), so each
    /// vertex remembers the pair it made first and a corner with that normal reuses it without
    /// hashing; only the further pairs of a split vertex (at creases, with faceted normals)
    /// are looked up in a map. The numbering is the same as one map over all pairs would give.
    fn split(&self, corners: &[[Vec3; 3]]) -> Mesh {
        let mut out = Mesh {
            positions: Vec::with_capacity(self.positions.len()),
            normals: Vec::with_capacity(self.positions.len()),
            indices: Vec::with_capacity(self.indices.len()),
            uvs: Vec::with_capacity(self.uvs.len()),
            materials: self.materials.clone(),
            face_materials: self.face_materials.clone(),
        };
        // Each input vertex's first output vertex (`NONE` before its first corner).
        const NONE: u32 = u32::MAX;
        let mut first = vec![NONE; self.positions.len()];
        let mut further: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        for (tri, normals) in self.indices.iter().zip(corners) {
            let mut new = [0u32; 3];
            for c in 0..3 {
                let (v, n) = (tri[c], normals[c]);
                let bits = n.to_array().map(f32::to_bits);
                let made = first[v as usize];
                let same_as_first =
                    made != NONE && out.normals[made as usize].to_array().map(f32::to_bits) == bits;
                new[c] = if same_as_first {
                    made
                } else {
                    let mut add = || {
                        out.positions.push(self.positions[v as usize]);
                        out.normals.push(n);
                        if let Some(&uv) = self.uvs.get(v as usize) {
                            out.uvs.push(uv);
                        }
                        out.positions.len() as u32 - 1
                    };
                    if made == NONE {
                        let id = add();
                        first[v as usize] = id;
                        id
                    } else {
                        *further.entry((v, bits)).or_insert_with(add)
                    }
                };
            }
            out.indices.push(new);
        }
        out
    }
}

/// Each face's unit normal at its three corners.
fn faceted(mesh: &Mesh) -> Vec<[Vec3; 3]> {
    (mesh.indices.par_iter())
        .map(|t| {
            [face_normal_weighted(t.map(|i| mesh.positions[i as usize])).normalize_or_zero(); 3]
        })
        .collect()
}

/// SPEC §6's smooth corner normals (see the module docs).
fn smooth(mesh: &Mesh, crease_angle: f32) -> Vec<[Vec3; 3]> {
    let p = &mesh.positions;
    let (weld, welded) = weld_by_position(p);
    // The faces around each welded position, in face order (counting sort).
    let mut starts = vec![0u32; welded + 1];
    for t in &mesh.indices {
        for &v in t {
            starts[weld[v as usize] as usize + 1] += 1;
        }
    }
    for i in 1..starts.len() {
        starts[i] += starts[i - 1];
    }
    let mut fill = starts.clone();
    let mut around = vec![0u32; starts[starts.len() - 1] as usize];
    for (f, t) in mesh.indices.iter().enumerate() {
        for &v in t {
            let w = weld[v as usize] as usize;
            around[fill[w] as usize] = f as u32;
            fill[w] += 1;
        }
    }
    let weighted: Vec<Vec3> = (mesh.indices.par_iter())
        .map(|t| face_normal_weighted(t.map(|i| p[i as usize])))
        .collect();
    let unit: Vec<Vec3> = weighted.par_iter().map(|n| n.normalize_or_zero()).collect();
    let cos_crease = crease_angle.to_radians().cos();
    let faces_at = |w: usize| &around[starts[w] as usize..starts[w + 1] as usize];
    let around: Vec<Around> = (0..welded)
        .into_par_iter()
        .map(|w| {
            let faces = faces_at(w);
            match shared_normal(faces, &weighted, &unit, cos_crease) {
                Some(n) => Around::Shared(n),
                None if faces.len() > CORNER_SUMS_MAX => {
                    Around::Tree(FanTree::new(faces, &weighted, &unit))
                }
                None => Around::Corners,
            }
        })
        .collect();
    (mesh.indices.par_iter().enumerate())
        .map(|(f, t)| {
            t.map(|v| {
                let w = weld[v as usize] as usize;
                match &around[w] {
                    Around::Shared(n) => *n,
                    Around::Tree(tree) => tree.normal_within(unit[f], cos_crease, &weighted, &unit),
                    Around::Corners => sum_in_order(faces_at(w), &weighted, |g| {
                        unit[g as usize].dot(unit[f]) >= cos_crease
                    }),
                }
            })
        })
        .collect()
}

/// How the corners at one position get their normals.
enum Around {
    /// All the same ([`shared_normal`]).
    Shared(Vec3),
    /// Each from the fan's tree (more than [`CORNER_SUMS_MAX`] faces).
    Tree(FanTree),
    /// Each by its own sum over the position's faces.
    Corners,
}

/// Positions whose faces have more distinct unit normals than this take the corner by corner
/// sums (the test of all pairs is quadratic).
const SHARED_UNITS_MAX: usize = 16;

/// Fans of more faces than this (and no shared normal) take their corners' sums from a
/// [`FanTree`]: one sum over the fan per corner is quadratic in the fan's size (a finely cut
/// cone's apex). Smaller ones sum in face order, corner by corner.
const CORNER_SUMS_MAX: usize = 64;

/// The normal that every corner at a position gets when each of its `faces` (in face order, a
/// degenerate face's repeat next to it) is within the crease of every other: then each corner
/// sums all of them in face order, so all get the same bits, computed here once instead of
/// once a corner. The pairs are tested on the distinct unit normals, so a flat fan of any size
/// (a disc's centre) is one or two. `None` when some pair is not within the crease, or when
/// there are more than [`SHARED_UNITS_MAX`] distinct unit normals.
fn shared_normal(faces: &[u32], weighted: &[Vec3], unit: &[Vec3], cos_crease: f32) -> Option<Vec3> {
    let mut units = [[0u32; 3]; SHARED_UNITS_MAX];
    let mut distinct = 0;
    for &g in faces {
        let bits = unit[g as usize].to_array().map(f32::to_bits);
        if !units[..distinct].contains(&bits) {
            if distinct == SHARED_UNITS_MAX {
                return None;
            }
            units[distinct] = bits;
            distinct += 1;
        }
    }
    let units = units.map(|b| Vec3::from_array(b.map(f32::from_bits)));
    let units = &units[..distinct];
    // The same test, operand for operand, as the corner by corner sum makes.
    let all_within = (units.iter()).all(|own| units.iter().all(|u| u.dot(*own) >= cos_crease));
    all_within.then(|| sum_in_order(faces, weighted, |_| true))
}

/// The normalised sum of the `weighted` normals of those `faces` that pass `within` (a corner's
/// crease test), in order; a face using the position twice (a degenerate one, its repeat next
/// to it) counts once.
#[inline(always)]
fn sum_in_order(faces: &[u32], weighted: &[Vec3], within: impl Fn(u32) -> bool) -> Vec3 {
    let mut sum = Vec3::ZERO;
    let mut last = u32::MAX;
    for &g in faces {
        if g != last && within(g) {
            sum += weighted[g as usize];
        }
        last = g;
    }
    sum.normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::test_support::cube;

    /// The 8-vertex cube: smooth with the default crease keeps its 90° edges (24 vertices, each
    /// normal a face's), smooth with a crease of 180° rounds it (8 vertices, normals out through
    /// the corners), faceted is the face normals.
    #[test]
    fn a_cube_keeps_its_edges_under_the_default_crease() {
        let cube = cube();
        let sharp = cube
            .with_normals(NormalsMode::Smooth, DEFAULT_CREASE_ANGLE)
            .unwrap();
        assert_eq!(sharp.positions.len(), 24);
        for (t, tri) in sharp.indices.iter().enumerate() {
            let face = face_normal_weighted(tri.map(|i| sharp.positions[i as usize])).normalize();
            for &i in tri {
                assert!(
                    (sharp.normals[i as usize] - face).length() < 1e-6,
                    "face {t}"
                );
            }
        }
        let round = cube.with_normals(NormalsMode::Smooth, 180.0).unwrap();
        assert_eq!(round.positions.len(), 8);
        // Each corner's normal points out through its corner (the triangles' areas weigh the
        // three faces unevenly, so it is not exactly the diagonal).
        for (p, n) in round.positions.iter().zip(&round.normals) {
            let outward = (0..3).all(|c| n[c] * p[c] > 0.2);
            assert!(outward && (n.length() - 1.0).abs() < 1e-6, "{p} {n}");
        }
        let faceted = cube.with_normals(NormalsMode::Faceted, 0.0).unwrap();
        assert_eq!(faceted.positions.len(), 24);
        assert_eq!(faceted.indices.len(), cube.indices.len());
    }

    /// Duplicated vertices along a seam (as a UV-mapped mesh has) are welded: the two halves of
    /// a flat-ish strip get one normal along their shared edge.
    #[test]
    fn duplicated_positions_are_welded_for_smoothing() {
        // Two triangles folded 30° along x = 0, the edge's vertices duplicated.
        let (c, s) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
        let mesh = Mesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(-1.0, 0.5, 0.0),
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(c, 0.5, -s),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            normals: Vec::new(),
            indices: vec![[0, 2, 1], [3, 5, 4]],
            ..Default::default()
        };
        let smooth = mesh
            .with_normals(NormalsMode::Auto, DEFAULT_CREASE_ANGLE)
            .unwrap();
        let at = |v: usize| smooth.normals[smooth.indices[v / 3][v % 3] as usize];
        // Corner 0 of face 0 and corner 0 of face 1 are the same position.
        assert_eq!(at(0), at(3));
        assert_eq!(at(2), at(4));
        // With a crease below the fold, the seam is hard again.
        let hard = mesh.with_normals(NormalsMode::Smooth, 20.0).unwrap();
        let at = |v: usize| hard.normals[hard.indices[v / 3][v % 3] as usize];
        assert!((at(0) - at(3)).length() > 0.1);
    }

    /// [`Mesh::split`] numbered as one map over all (vertex, normal) pairs numbers them: the
    /// plain version it replaced, kept here as the oracle.
    fn split_by_one_map(mesh: &Mesh, corners: &[[Vec3; 3]]) -> Mesh {
        let mut out = Mesh {
            materials: mesh.materials.clone(),
            face_materials: mesh.face_materials.clone(),
            ..Mesh::default()
        };
        let mut made: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        for (tri, normals) in mesh.indices.iter().zip(corners) {
            let new = std::array::from_fn(|c| {
                let (v, n) = (tri[c], normals[c]);
                *made
                    .entry((v, n.to_array().map(f32::to_bits)))
                    .or_insert_with(|| {
                        out.positions.push(mesh.positions[v as usize]);
                        out.normals.push(n);
                        if let Some(&uv) = mesh.uvs.get(v as usize) {
                            out.uvs.push(uv);
                        }
                        out.positions.len() as u32 - 1
                    })
            });
            out.indices.push(new);
        }
        out
    }

    /// Vertices that keep one normal, vertices split in two or more (creases, faceted), and
    /// texture coordinates: the split mesh is the oracle's, vertex for vertex.
    #[test]
    fn splitting_numbers_vertices_as_one_map_of_all_pairs() {
        use crate::mesh::shapes;
        let mut split_vertices = 0;
        for mesh in [cube(), shapes::sphere(12), shapes::torus(16)] {
            for corners in [
                smooth(&mesh, DEFAULT_CREASE_ANGLE),
                smooth(&mesh, 20.0),
                faceted(&mesh),
            ] {
                let fast = mesh.split(&corners);
                assert_eq!(fast, split_by_one_map(&mesh, &corners));
                let used: std::collections::HashSet<u32> =
                    mesh.indices.iter().flatten().copied().collect();
                split_vertices += fast.positions.len() - used.len();
            }
        }
        // Splits happened (a vertex with several normals takes the map's path).
        assert!(split_vertices > 1000, "{split_vertices}");
    }

    /// SPEC §6's smooth corner normals summed corner by corner: the plain version, as the
    /// oracle of [`smooth`]'s shared normals.
    fn smooth_corner_by_corner(mesh: &Mesh, crease_angle: f32) -> Vec<[Vec3; 3]> {
        let p = &mesh.positions;
        let (weld, _) = weld_by_position(p);
        let weighted: Vec<Vec3> = (mesh.indices.iter())
            .map(|t| face_normal_weighted(t.map(|i| p[i as usize])))
            .collect();
        let unit: Vec<Vec3> = weighted.iter().map(|n| n.normalize_or_zero()).collect();
        let cos_crease = crease_angle.to_radians().cos();
        let mut faces_at: HashMap<u32, Vec<u32>> = HashMap::new();
        for (f, t) in mesh.indices.iter().enumerate() {
            for &v in t {
                faces_at.entry(weld[v as usize]).or_default().push(f as u32);
            }
        }
        (mesh.indices.iter().enumerate())
            .map(|(f, t)| {
                t.map(|v| {
                    let (mut sum, mut last) = (Vec3::ZERO, u32::MAX);
                    for &g in &faces_at[&weld[v as usize]] {
                        if g != last && unit[g as usize].dot(unit[f]) >= cos_crease {
                            sum += weighted[g as usize];
                        }
                        last = g;
                    }
                    sum.normalize_or_zero()
                })
            })
            .collect()
    }

    /// Smooth positions (one normal shared by all their corners), creased ones, fans of more
    /// than 16 distinct face normals (the sphere's poles, a cone) and a flat one of 3000 faces,
    /// a degenerate face and a zero-area one: every corner's normal has the oracle's bits.
    #[test]
    fn shared_normals_are_the_corner_by_corner_sums() {
        use crate::mesh::shapes;
        let mut odd = cube();
        // A face using a vertex twice, and one of zero area (three corners on a line).
        odd.indices.push([0, 0, 1]);
        odd.positions.extend([Vec3::ZERO, Vec3::X, Vec3::X * 2.0]);
        let n = odd.positions.len() as u32;
        odd.indices.push([n - 3, n - 2, n - 1]);
        // A flat disc of 3000 triangles around its centre (a fan with one or two distinct unit
        // normals) with a cone of 60 on its rim's far side (a fan of 60 distinct ones).
        let mut fans = Mesh::default();
        let ring = |i: u32, r: f32, z: f32| {
            let a = i as f32 * std::f32::consts::TAU / 3000.0;
            Vec3::new(r * a.cos(), r * a.sin(), z)
        };
        fans.positions.push(Vec3::ZERO);
        fans.positions.extend((0..3000).map(|i| ring(i, 1.0, 0.0)));
        fans.indices
            .extend((0..3000).map(|i| [0, 1 + i, 1 + (i + 1) % 3000]));
        fans.positions.push(Vec3::new(5.0, 0.0, 1.0));
        let apex = fans.positions.len() as u32 - 1;
        let base = fans.positions.len() as u32;
        fans.positions
            .extend((0..60).map(|i| ring(50 * i, 0.5, 0.0) + Vec3::X * 5.0));
        fans.indices
            .extend((0..60).map(|i| [apex, base + i, base + (i + 1) % 60]));
        for mesh in [odd, fans, shapes::sphere(40), shapes::torus(16)] {
            for crease in [DEFAULT_CREASE_ANGLE, 20.0, 5.0, 180.0] {
                let bits = |c: Vec<[Vec3; 3]>| -> Vec<[[u32; 3]; 3]> {
                    c.iter()
                        .map(|t| t.map(|n| n.to_array().map(f32::to_bits)))
                        .collect()
                };
                assert_eq!(
                    bits(smooth(&mesh, crease)),
                    bits(smooth_corner_by_corner(&mesh, crease)),
                    "crease {crease}"
                );
            }
        }
    }

    /// Fans past [`CORNER_SUMS_MAX`] (a cone's apex of 2000 faces, a wavy one of 1000) take
    /// their corners' normals from a [`FanTree`]: each within the rounding of two `f32` sums
    /// in different orders of the corner by corner sum (one face more or fewer would move it
    /// a hundred times as far), and the vertices split the same way (corners that take the
    /// same faces share a normal in both).
    #[test]
    fn large_fans_match_the_corner_by_corner_sums() {
        let cone = |n: u32, z: &dyn Fn(f32) -> f32| {
            let mut mesh = Mesh::default();
            mesh.positions.push(Vec3::ZERO);
            mesh.positions.extend((0..n).map(|i| {
                let a = i as f32 * std::f32::consts::TAU / n as f32;
                Vec3::new(a.cos(), a.sin(), z(a))
            }));
            mesh.indices
                .extend((0..n).map(|i| [0, 1 + i, 1 + (i + 1) % n]));
            mesh
        };
        for mesh in [
            cone(2000, &|_| -0.8),
            cone(1000, &|a| 0.6 * (5.0 * a).sin()),
        ] {
            for crease in [DEFAULT_CREASE_ANGLE, 20.0, 5.0] {
                let (tree, corners) = (
                    smooth(&mesh, crease),
                    smooth_corner_by_corner(&mesh, crease),
                );
                for (a, b) in tree.iter().flatten().zip(corners.iter().flatten()) {
                    assert!(
                        (*a - *b).length() < 1e-5,
                        "crease {crease}: {a} against {b}"
                    );
                }
                let count = |c: &[[Vec3; 3]]| split_by_one_map(&mesh, c).positions.len();
                assert_eq!(count(&tree), count(&corners), "crease {crease}");
            }
        }
    }

    #[test]
    fn file_normals_are_kept_or_required() {
        let with = crate::mesh::test_support::cube_with_normals();
        assert_eq!(*with.with_normals(NormalsMode::Auto, 60.0).unwrap(), with);
        assert_eq!(*with.with_normals(NormalsMode::File, 60.0).unwrap(), with);
        assert_eq!(
            cube().with_normals(NormalsMode::File, 60.0).unwrap_err(),
            NoFileNormals
        );
    }
}
