//! The world a frame is rendered from: every object's triangles in world space, the materials,
//! the lights, the camera and the render settings, resolved and validated (see `scene` for the
//! file format that builds one).

use crate::color::Encoding;
use crate::mesh::corner_normals::DEFAULT_CREASE_ANGLE;
use crate::mesh::normals::face_normal_weighted;
use crate::mesh::{Mesh, NO_MATERIAL};
use crate::pipeline::samples::Samples;
use crate::pipeline::setup::Viewport;
use crate::shading::{Light, Material, Shading, SpecularModel};
use crate::shadow::settings::ShadowSettings;
use crate::texture::MipChain;
use glam::{Mat3, Mat4, Vec2, Vec3};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;

/// A perspective camera (SPEC §3): look-at view, OpenGL perspective projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position in world space.
    pub position: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// The up direction.
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y: f32,
    /// Near plane distance, > 0.
    pub near: f32,
    /// Far plane distance, > near.
    pub far: f32,
}

impl Camera {
    /// `view_from_world`: the right-handed look-at matrix.
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.position, self.target, self.up)
    }

    /// `clip_from_view`: OpenGL's perspective matrix (depth to [−1, 1]) for `aspect` = w / h.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh_gl(self.fov_y.to_radians(), aspect, self.near, self.far)
    }
}

/// Everything a frame needs, flattened: one vertex and triangle list for all objects.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// Image size.
    pub viewport: Viewport,
    /// The camera.
    pub camera: Camera,
    /// Where the model is evaluated.
    pub shading: Shading,
    /// Phong or Blinn-Phong specular.
    pub specular: SpecularModel,
    /// Colour where no triangle is drawn.
    pub background: Vec3,
    /// Output encoding of the 8-bit images.
    pub encoding: Encoding,
    /// The multisample pattern (one sample at the pixel centre by default).
    pub samples: Samples,
    /// `Ia`: ambient colour × intensity.
    pub ambient: Vec3,
    /// The light sources.
    pub lights: Vec<Light>,
    /// Shadows (SPEC §7): how they are computed.
    pub shadows: ShadowSettings,
    /// Per light, whether it casts shadows (a light past the end of this list does).
    pub shadow_casting: Vec<bool>,
    /// The materials: for each object, the one of its faces without a file material, then one
    /// per material of its mesh file.
    pub materials: Vec<Material>,
    /// The textures the materials refer to ([`Material::texture`]), as mip chains in this
    /// world's encoding.
    pub textures: Vec<Arc<MipChain>>,
    /// World-space vertex positions of all objects.
    pub positions: Vec<Vec3>,
    /// World-space unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Texture coordinates, one per position ((0, 0) where a mesh has none).
    pub uvs: Vec<Vec2>,
    /// The material of each vertex (a vertex shared by faces of different materials is one
    /// vertex per material).
    pub vertex_material: Vec<u32>,
    /// Triangles (indices into `positions`), zero-area ones excluded.
    pub triangles: Vec<[u32; 3]>,
    /// The material of each triangle.
    pub triangle_material: Vec<u32>,
    /// Each triangle's place in submission order (objects in order, each mesh's triangles in
    /// file order). `triangles` itself is in a memory-friendly order; the depth test breaks
    /// exact depth ties by this rank, so the image is the one drawn in submission order.
    pub triangle_rank: Vec<u32>,
    /// Zero-area triangles skipped while adding meshes.
    pub degenerate_triangles: usize,
}

impl World {
    /// An empty world with the given settings.
    pub fn new(viewport: Viewport, camera: Camera) -> Self {
        World {
            viewport,
            camera,
            shading: Shading::default(),
            specular: SpecularModel::default(),
            background: Vec3::ZERO,
            encoding: Encoding::default(),
            samples: Samples::default(),
            ambient: Vec3::splat(0.2),
            lights: Vec::new(),
            shadows: ShadowSettings::default(),
            shadow_casting: Vec::new(),
            materials: Vec::new(),
            textures: Vec::new(),
            positions: Vec::new(),
            normals: Vec::new(),
            uvs: Vec::new(),
            vertex_material: Vec::new(),
            triangles: Vec::new(),
            triangle_material: Vec::new(),
            triangle_rank: Vec::new(),
            degenerate_triangles: 0,
        }
    }

    /// Whether light `i` casts shadows (when the world's shadows are on).
    pub fn light_casts_shadows(&self, i: usize) -> bool {
        self.shadow_casting.get(i).copied().unwrap_or(true)
    }

    /// The unit geometric normal of triangle `t` (counter-clockwise front).
    #[inline(always)]
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let corners = self.triangles[t].map(|i| self.positions[i as usize]);
        face_normal_weighted(corners).normalize_or_zero()
    }

    /// `clip_from_world` for this world's camera and image aspect.
    pub fn clip_from_world(&self) -> Mat4 {
        let aspect = self.viewport.width as f32 / self.viewport.height as f32;
        self.camera.clip_from_view(aspect) * self.camera.view_from_world()
    }

    /// Adds `mesh` placed by `world_from_object` with `material` on every face (whatever
    /// materials its file has).
    pub fn add_mesh(&mut self, mesh: &Mesh, world_from_object: Mat4, material: Material) {
        let materials = ObjectMaterials {
            default: material,
            for_file: Vec::new(),
        };
        self.add_object(mesh, world_from_object, &materials);
    }

    /// Adds `mesh` placed by `world_from_object`, each face with its material of `materials`.
    /// Normals are transformed by the inverse transpose; a mesh without normals gets smooth
    /// ones first (welded by position, split at the default crease angle: `normals = "auto"`
    /// of SPEC §6); zero-area triangles (in world space) are skipped and counted.
    pub fn add_object(
        &mut self,
        mesh: &Mesh,
        world_from_object: Mat4,
        materials: &ObjectMaterials,
    ) {
        let first_material = self.materials.len() as u32;
        self.materials.push(materials.default);
        self.materials.extend_from_slice(&materials.for_file);
        let file_materials = materials.for_file.len() as u32;
        let base = self.positions.len() as u32;
        let normal_from_object = Mat3::from_mat4(world_from_object).inverse().transpose();
        // A mesh without normals gets `normals = "auto"`'s smooth ones (SPEC §6).
        let mesh = &*mesh.auto_normals(DEFAULT_CREASE_ANGLE);
        let face_material = |t: usize| match mesh.face_materials.get(t) {
            Some(&k) if k != NO_MATERIAL && k < file_materials => first_material + 1 + k,
            _ => first_material,
        };
        // Triangles along a Morton curve through the mesh's bounding box, then vertices in the
        // order those triangles first use them: every stage that walks the triangles, and every
        // tile's triangle list, then reads nearby memory (meshes such as subdivided scans list
        // neighbours hundreds of thousands of entries apart). The image does not change: each
        // triangle keeps its vertices' values and its submission rank breaks depth ties.
        let rank_base = self.triangle_rank.len() as u32 + self.degenerate_triangles as u32;
        let placed: Vec<Vec3> = mesh
            .positions
            .iter()
            .map(|&p| world_from_object.transform_point3(p))
            .collect();
        let mut kept: Vec<(u32, [u32; 3])> = mesh
            .indices
            .iter()
            .enumerate()
            .filter(|(_, tri)| face_normal_weighted(tri.map(|i| placed[i as usize])) != Vec3::ZERO)
            .map(|(k, tri)| (k as u32, *tri))
            .collect();
        self.degenerate_triangles += mesh.indices.len() - kept.len();
        let (vertex_source, vertex_material) =
            split_by_material(&mut kept, mesh.positions.len(), |k| {
                face_material(k as usize)
            });
        let positions: Vec<Vec3> = (vertex_source.iter())
            .map(|&v| mesh.positions[v as usize])
            .collect();
        let sorted = morton_order(&positions, &kept);
        let tris: Vec<[u32; 3]> = sorted.iter().map(|&k| kept[k as usize].1).collect();
        let (order, remap) = first_use_order(&tris, positions.len());
        for &new in &order {
            let old = vertex_source[new as usize] as usize;
            self.positions.push(placed[old]);
            let n = mesh.normals[old];
            self.normals
                .push((normal_from_object * n).normalize_or_zero());
            self.uvs
                .push(mesh.uvs.get(old).copied().unwrap_or(Vec2::ZERO));
            self.vertex_material.push(vertex_material[new as usize]);
        }
        for (&k, tri) in sorted.iter().zip(&tris) {
            let file_index = kept[k as usize].0;
            self.triangles.push(tri.map(|i| remap[i as usize] + base));
            self.triangle_material
                .push(face_material(file_index as usize));
            self.triangle_rank.push(rank_base + file_index);
        }
    }
}

/// The materials of one object's faces.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectMaterials {
    /// The material of faces without a file material.
    pub default: Material,
    /// The material of the faces of each of the mesh file's materials (in its order); faces
    /// whose file material has no entry here get `default`.
    pub for_file: Vec<Material>,
}

/// Gives each vertex of `kept` (triangles with their file index) one material: a vertex used
/// by faces of several materials is copied once per further material and those faces are
/// pointed at the copies. Returns each vertex's source vertex and material (of `vertices`
/// source vertices, in order, then the copies).
fn split_by_material(
    kept: &mut [(u32, [u32; 3])],
    vertices: usize,
    material_of: impl Fn(u32) -> u32,
) -> (Vec<u32>, Vec<u32>) {
    let mut source: Vec<u32> = (0..vertices as u32).collect();
    let mut material = vec![u32::MAX; vertices];
    let mut copies: HashMap<(u32, u32), u32> = HashMap::new();
    for (file_index, tri) in kept.iter_mut() {
        let m = material_of(*file_index);
        for v in tri.iter_mut() {
            let i = *v as usize;
            if material[i] == u32::MAX {
                material[i] = m;
            } else if material[i] != m {
                *v = *copies.entry((*v, m)).or_insert_with(|| {
                    source.push(*v);
                    material.push(m);
                    source.len() as u32 - 1
                });
            }
        }
    }
    (source, material)
}

/// Positions in `kept` (triangles with their file index) sorted by the Morton code of each
/// centroid in the mesh's bounding box, ties by file index.
fn morton_order(positions: &[Vec3], kept: &[(u32, [u32; 3])]) -> Vec<u32> {
    let (lo, hi) = positions
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let scale = 1023.0 / (hi - lo).max(Vec3::splat(f32::MIN_POSITIVE));
    // 10 bits per axis, spread to every third bit.
    let spread = |v: u32| {
        let mut x = v as u64 & 0x3ff;
        x = (x | (x << 16)) & 0x0300_00ff;
        x = (x | (x << 8)) & 0x0300_f00f;
        x = (x | (x << 4)) & 0x030c_30c3;
        (x | (x << 2)) & 0x0924_9249
    };
    let mut keys: Vec<u64> = kept
        .iter()
        .enumerate()
        .map(|(k, (_, tri))| {
            let c = tri.iter().map(|&i| positions[i as usize]).sum::<Vec3>() / 3.0;
            let q = ((c - lo) * scale).clamp(Vec3::ZERO, Vec3::splat(1023.0));
            let code = spread(q.x as u32) | spread(q.y as u32) << 1 | spread(q.z as u32) << 2;
            code << 32 | k as u64
        })
        .collect();
    keys.par_sort_unstable();
    keys.iter().map(|&key| key as u32).collect()
}

/// The vertices of `indices` in order of first use, and each old index's new index.
fn first_use_order(indices: &[[u32; 3]], vertices: usize) -> (Vec<u32>, Vec<u32>) {
    let mut remap = vec![u32::MAX; vertices];
    let mut order = Vec::with_capacity(vertices);
    for &i in indices.iter().flatten() {
        if remap[i as usize] == u32::MAX {
            remap[i as usize] = order.len() as u32;
            order.push(i);
        }
    }
    (order, remap)
}
