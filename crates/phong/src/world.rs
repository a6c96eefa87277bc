//! The world a frame is rendered from: every object's triangles in world space, the materials,
//! the lights, the camera and the render settings, resolved and validated (see `scene` for the
//! file format that builds one).

use crate::mesh::Mesh;
use crate::mesh::normals::face_normal_weighted;
use crate::pipeline::setup::Viewport;
use crate::shading::{Light, Material, Shading, SpecularModel};
use crate::target::Encoding;
use glam::{Mat3, Mat4, Vec3};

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
    /// `Ia`: ambient colour × intensity.
    pub ambient: Vec3,
    /// The light sources.
    pub lights: Vec<Light>,
    /// One material per object.
    pub materials: Vec<Material>,
    /// World-space vertex positions of all objects.
    pub positions: Vec<Vec3>,
    /// World-space unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// The material (object) of each vertex.
    pub vertex_material: Vec<u32>,
    /// Triangles (indices into `positions`), zero-area ones excluded.
    pub triangles: Vec<[u32; 3]>,
    /// The material of each triangle.
    pub triangle_material: Vec<u32>,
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
            ambient: Vec3::splat(0.2),
            lights: Vec::new(),
            materials: Vec::new(),
            positions: Vec::new(),
            normals: Vec::new(),
            vertex_material: Vec::new(),
            triangles: Vec::new(),
            triangle_material: Vec::new(),
            degenerate_triangles: 0,
        }
    }

    /// `clip_from_world` for this world's camera and image aspect.
    pub fn clip_from_world(&self) -> Mat4 {
        let aspect = self.viewport.width as f32 / self.viewport.height as f32;
        self.camera.clip_from_view(aspect) * self.camera.view_from_world()
    }

    /// Adds `mesh` placed by `world_from_object` with `material`. Normals are transformed by the
    /// inverse transpose; a mesh without normals gets area-weighted ones first; zero-area
    /// triangles (in world space) are skipped and counted.
    pub fn add_mesh(&mut self, mesh: &Mesh, world_from_object: Mat4, material: Material) {
        let id = self.materials.len() as u32;
        self.materials.push(material);
        let base = self.positions.len() as u32;
        let normal_from_object = Mat3::from_mat4(world_from_object).inverse().transpose();
        let computed;
        let normals = if mesh.normals.len() == mesh.positions.len() {
            &mesh.normals
        } else {
            computed = crate::mesh::normals::area_weighted_normals(&mesh.positions, &mesh.indices);
            &computed
        };
        // Vertices in the order the triangles first use them, so every stage that walks the
        // triangles reads vertex data nearly sequentially (the image does not change: each
        // triangle keeps its place and its vertices' values). Unused vertices are dropped.
        let (order, remap) = first_use_order(&mesh.indices, mesh.positions.len());
        for &old in &order {
            let (p, n) = (mesh.positions[old as usize], normals[old as usize]);
            self.positions.push(world_from_object.transform_point3(p));
            self.normals
                .push((normal_from_object * n).normalize_or_zero());
            self.vertex_material.push(id);
        }
        for tri in &mesh.indices {
            let global = tri.map(|i| remap[i as usize] + base);
            let p = global.map(|i| self.positions[i as usize]);
            if face_normal_weighted(p) == Vec3::ZERO {
                self.degenerate_triangles += 1;
                continue;
            }
            self.triangles.push(global);
            self.triangle_material.push(id);
        }
    }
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
