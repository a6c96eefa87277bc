//! From a checked [`Scene`] to a [`World`]: meshes loaded (each file once), primitives built,
//! transforms applied, lights and materials resolved with their defaults.

use super::SceneError;
use super::cache::MeshCache;
use super::format::*;
use super::materials::{SceneTexture, TextureTable, object_materials};
use crate::mesh::corner_normals::{DEFAULT_CREASE_ANGLE, NoFileNormals};
use crate::mesh::{Mesh, load_mesh, shapes};
use crate::pipeline::samples::Samples;
use crate::pipeline::setup::Viewport;
use crate::shading::{Attenuation, Light, LightKind};
use crate::shadow::settings::ShadowSettings;
use crate::texture::TextureRef;
use crate::world::{Camera, World};
use glam::{EulerRot, Mat4, Quat, Vec3};
use std::borrow::Cow;
use std::path::Path;

fn v3(t: Triple) -> Vec3 {
    Vec3::new(t[0] as f32, t[1] as f32, t[2] as f32)
}

impl Scene {
    /// Builds the world; relative mesh paths are resolved against `base_dir` (the scene file's
    /// folder). The scene is assumed valid (as [`Scene::load`] and friends return it).
    pub fn to_world(&self, base_dir: &Path) -> Result<World, SceneError> {
        self.to_world_cached(base_dir, &mut MeshCache::new())
    }

    /// [`Scene::to_world`] reusing (and filling) `cache`.
    pub fn to_world_cached(
        &self,
        base_dir: &Path,
        cache: &mut MeshCache,
    ) -> Result<World, SceneError> {
        let viewport = Viewport {
            width: self.render.width,
            height: self.render.height,
        };
        let mut world = World::new(viewport, self.camera.to_camera());
        world.shading = self.render.shading;
        world.specular = self.render.specular;
        world.background = v3(self.render.background);
        world.encoding = self.render.encoding;
        let samples = self.render.samples;
        world.samples = Samples::standard(samples).ok_or_else(|| {
            let message = format!("render.samples must be 1, 4, 8 or 16, got {samples}");
            SceneError::in_file(base_dir, message)
        })?;
        world.ambient = v3(self.ambient.color) * self.ambient.intensity as f32;
        world.lights = self.lights.iter().map(LightDef::to_light).collect();
        world.shadows = ShadowSettings {
            mode: self.render.shadows,
            map_size: self.render.shadow_map_size,
            filter: self.render.shadow_filter,
        };
        world.shadow_casting = self.lights.iter().map(|l| l.shadows).collect();
        let mut textures = TextureTable::default();
        for (index, object) in self.objects.iter().enumerate() {
            let key = |k: &str| format!("objects[{index}].{k}");
            let mesh_path = object.mesh.as_ref().map(|file| base_dir.join(file));
            if let Some(path) = &mesh_path {
                if !cache.contains_key(path) {
                    let loaded = load_mesh(path).map_err(|e| match &self.source.0 {
                        Some(_) => self.key_error(base_dir, &key("mesh"), &e.to_string()),
                        None => SceneError {
                            file: e.path.clone(),
                            line: e.line,
                            column: None,
                            message: e.message.clone(),
                        },
                    })?;
                    cache.warn(loaded.warnings);
                    cache.insert(path.clone(), loaded.mesh);
                }
            }
            let texture = match object.material.texture.as_deref() {
                None => SceneTexture::Keep,
                Some("none") => SceneTexture::Remove,
                Some(file) => {
                    let path = base_dir.join(file);
                    let image = cache.texture(&path).map_err(|e| {
                        self.key_error(base_dir, &key("material.texture"), &e.to_string())
                    })?;
                    SceneTexture::Use(TextureRef::repeating(image))
                }
            };
            let mesh: Cow<'_, Mesh> = match (&mesh_path, object.primitive) {
                (Some(path), _) => Cow::Borrowed(cache.get(path).expect("loaded above")),
                (None, Some(shape)) => Cow::Owned(primitive_mesh(shape, object.resolution)),
                (None, None) => unreachable!("validated: an object has a mesh or a primitive"),
            };
            let reduced = object.simplify.map(|spec| simplified(&mesh, spec));
            let mesh = reduced.as_ref().unwrap_or(&mesh);
            let mode = object.normals.unwrap_or_default();
            let crease = object
                .crease_angle
                .map_or(DEFAULT_CREASE_ANGLE, |a| a as f32);
            let mesh = &*mesh.with_normals(mode, crease).map_err(|NoFileNormals| {
                let what = object.mesh.as_deref().unwrap_or("the primitive");
                SceneError::in_file(
                    base_dir,
                    format!("objects[{index}].normals = \"file\": {what} has no normals"),
                )
            })?;
            let materials =
                object_materials(&object.material, mesh, &texture, &mut world, &mut textures);
            world.add_object(mesh, object.world_from_object(), &materials);
        }
        Ok(world)
    }
}

/// `mesh` reduced as `spec` asks (its normals are recomputed from the reduced surface), as an
/// object's `simplify` key draws it (the viewer asks for the same triangles).
pub fn simplified(mesh: &Mesh, spec: SimplifyDef) -> Mesh {
    let before = mesh.indices.len();
    let target = match spec {
        SimplifyDef::Ratio(r) => ((before as f64 * r).round() as usize).max(1),
        SimplifyDef::Target { triangles } => triangles,
    };
    let options = crate::simplify::SimplifyOptions {
        target_triangles: target,
        max_error: None,
        lock_boundary: false,
    };
    crate::simplify::simplify(mesh, &options).mesh
}

/// The built-in shape with its resolution (default 64 segments; plane: 1 division).
pub fn primitive_mesh(shape: Primitive, resolution: Option<u32>) -> Mesh {
    match shape {
        Primitive::Sphere => shapes::sphere(resolution.unwrap_or(64)),
        Primitive::Torus => shapes::torus(resolution.unwrap_or(64)),
        Primitive::Plane => shapes::plane(resolution.unwrap_or(1)),
        Primitive::Cube => shapes::cube(),
    }
}

impl CameraSettings {
    /// The camera these settings describe (what the world builder places).
    pub fn to_camera(&self) -> Camera {
        Camera {
            position: v3(self.position),
            target: v3(self.target),
            up: v3(self.up),
            fov_y: self.fov_y as f32,
            near: self.near as f32,
            far: self.far as f32,
        }
    }
}

impl LightDef {
    /// The light with its defaults applied.
    pub fn to_light(&self) -> Light {
        let position = v3(self.position.unwrap_or([2.0, 4.0, 3.0]));
        let direction = v3(self.direction.unwrap_or([0.0, -1.0, 0.0])).normalize();
        let attenuation = self.attenuation.as_ref().map_or(
            Attenuation::Window { radius: 20.0 },
            AttenuationDef::to_attenuation,
        );
        let (inner, outer) = self.cone_angles();
        let kind = match self.kind {
            LightType::Point => LightKind::Point {
                position,
                attenuation,
            },
            LightType::Directional => LightKind::Directional { direction },
            LightType::Spot => LightKind::Spot {
                position,
                direction,
                cos_inner: (inner as f32).to_radians().cos(),
                cos_outer: (outer as f32).to_radians().cos(),
                attenuation,
            },
        };
        Light {
            kind,
            radiance: v3(self.color) * self.intensity as f32,
        }
    }
}

impl AttenuationDef {
    fn to_attenuation(&self) -> Attenuation {
        let (kc, kl, kq) = self.coefficients();
        match self.model {
            AttenuationModel::Window => Attenuation::Window {
                radius: self.radius.unwrap_or(20.0) as f32,
            },
            AttenuationModel::InverseSquare => Attenuation::InverseSquare,
            AttenuationModel::Quadratic => Attenuation::Quadratic {
                constant: kc as f32,
                linear: kl as f32,
                quadratic: kq as f32,
            },
            AttenuationModel::None => Attenuation::None,
        }
    }
}

impl ObjectDef {
    /// `translate · rotate_z · rotate_y · rotate_x · scale`.
    pub fn world_from_object(&self) -> Mat4 {
        let scale = match self.scale {
            Scale::Uniform(s) => Vec3::splat(s as f32),
            Scale::PerAxis(s) => v3(s),
        };
        let r = v3(self.rotate);
        let rotation = Quat::from_euler(
            EulerRot::ZYX,
            r.z.to_radians(),
            r.y.to_radians(),
            r.x.to_radians(),
        );
        Mat4::from_scale_rotation_translation(scale, rotation, v3(self.translate))
    }
}
