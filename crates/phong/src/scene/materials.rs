//! An object's materials (SPEC §6): each face starts from its mesh file's material (or, without
//! one, the default material of SPEC §5), and each key the scene object's `[objects.material]`
//! gives replaces that key; `texture` sets or (`"none"`) removes the texture.

use super::format::{MaterialDef, Triple};
use crate::mesh::{FileMaterial, Mesh};
use crate::shading::{Material, MaterialTexture};
use crate::texture::{MipChain, TextureImage, TextureRef};
use crate::world::{ObjectMaterials, World};
use glam::Vec3;
use std::sync::Arc;

/// What an object's `texture` key says.
pub(super) enum SceneTexture {
    /// No `texture` key: the file's textures stay.
    Keep,
    /// `texture = "none"`.
    Remove,
    /// `texture = "file.png"`, loaded.
    Use(TextureRef),
}

/// The world's textures, each image once (a mip chain per image in the world's encoding).
#[derive(Default)]
pub(super) struct TextureTable {
    images: Vec<Arc<TextureImage>>,
}

impl TextureTable {
    /// The world texture of `image`, made on first use.
    fn id(&mut self, world: &mut World, image: &Arc<TextureImage>) -> u32 {
        if let Some(i) = self.images.iter().position(|i| Arc::ptr_eq(i, image)) {
            return i as u32;
        }
        self.images.push(image.clone());
        world
            .textures
            .push(Arc::new(MipChain::new(image, world.encoding)));
        (world.textures.len() - 1) as u32
    }
}

fn v3(t: Triple) -> Vec3 {
    Vec3::new(t[0] as f32, t[1] as f32, t[2] as f32)
}

/// The materials of an object showing `mesh` whose scene material is `def`.
pub(super) fn object_materials(
    def: &MaterialDef,
    mesh: &Mesh,
    texture: &SceneTexture,
    world: &mut World,
    table: &mut TextureTable,
) -> ObjectMaterials {
    let mut resolve = |file| resolve(def, file, texture, world, table);
    ObjectMaterials {
        default: resolve(None),
        for_file: mesh.materials.iter().map(|m| resolve(Some(m))).collect(),
    }
}

/// The material of a face whose file material is `file` (see the module docs).
fn resolve(
    def: &MaterialDef,
    file: Option<&FileMaterial>,
    texture: &SceneTexture,
    world: &mut World,
    table: &mut TextureTable,
) -> Material {
    let (mut m, mut image) = match file {
        Some(f) => (
            Material {
                color: f.color,
                ambient_color: f.ambient_color.unwrap_or(f.color),
                specular_color: f.specular_color,
                ka: f.ka,
                kd: f.kd,
                ks: f.ks,
                shininess: f.shininess,
                texture: None,
                ambient_textured: f.ambient_color.is_none(),
            },
            f.texture.clone(),
        ),
        None => (Material::default(), None),
    };
    if let Some(c) = def.color {
        m.color = v3(c);
        if m.ambient_textured {
            m.ambient_color = m.color;
        }
    }
    if let Some(c) = def.ambient_color {
        m.ambient_color = v3(c);
        m.ambient_textured = false;
    }
    if let Some(c) = def.specular_color {
        m.specular_color = v3(c);
    }
    for (value, key) in [
        (&mut m.ka, def.ka),
        (&mut m.kd, def.kd),
        (&mut m.ks, def.ks),
        (&mut m.shininess, def.shininess),
    ] {
        if let Some(v) = key {
            *value = v as f32;
        }
    }
    match texture {
        SceneTexture::Keep => {}
        SceneTexture::Remove => image = None,
        SceneTexture::Use(t) => image = Some(t.clone()),
    }
    m.texture = image.map(|t| MaterialTexture {
        id: table.id(world, &t.image),
        wrap: t.wrap,
    });
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::setup::Viewport;
    use crate::world::Camera;

    fn world() -> World {
        let camera = Camera {
            position: Vec3::Z,
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 45.0,
            near: 0.1,
            far: 10.0,
        };
        World::new(
            Viewport {
                width: 4,
                height: 4,
            },
            camera,
        )
    }

    fn image() -> Arc<TextureImage> {
        Arc::new(TextureImage {
            source: "t".into(),
            width: 1,
            height: 1,
            texels: vec![[255, 0, 0]],
        })
    }

    fn red_textured() -> FileMaterial {
        FileMaterial {
            texture: Some(TextureRef::repeating(image())),
            ..FileMaterial::mtl_default("red")
        }
    }

    #[test]
    fn keys_given_replace_only_themselves() {
        let mut w = world();
        let mut table = TextureTable::default();
        let def = MaterialDef {
            shininess: Some(50.0),
            ..MaterialDef::default()
        };
        let file = red_textured();
        let m = resolve(&def, Some(&file), &SceneTexture::Keep, &mut w, &mut table);
        assert_eq!(m.shininess, 50.0);
        assert_eq!((m.color, m.ks), (Vec3::ONE, 0.0));
        assert!(m.texture.is_some() && m.ambient_textured);
        assert_eq!(w.textures.len(), 1);
        // The same image again is the same texture.
        let again = resolve(&def, Some(&file), &SceneTexture::Keep, &mut w, &mut table);
        assert_eq!(again.texture, m.texture);
        assert_eq!(w.textures.len(), 1);
        let removed = resolve(&def, Some(&file), &SceneTexture::Remove, &mut w, &mut table);
        assert!(removed.texture.is_none());
    }

    #[test]
    fn faces_without_a_file_material_start_from_the_default() {
        let mut w = world();
        let mut table = TextureTable::default();
        let def = MaterialDef {
            color: Some([0.0, 1.0, 0.0]),
            ambient_color: None,
            ..MaterialDef::default()
        };
        let m = resolve(&def, None, &SceneTexture::Keep, &mut w, &mut table);
        let d = Material::default();
        assert_eq!(m.color, Vec3::Y);
        // The ambient colour follows the colour given.
        assert_eq!(m.ambient_color, Vec3::Y);
        assert_eq!(
            (m.ka, m.kd, m.ks, m.shininess),
            (d.ka, d.kd, d.ks, d.shininess)
        );
        let def = MaterialDef {
            ambient_color: Some([0.1, 0.2, 0.3]),
            ..def
        };
        let m = resolve(&def, None, &SceneTexture::Keep, &mut w, &mut table);
        assert!(!m.ambient_textured);
        assert_eq!(m.ambient_color, Vec3::new(0.1, 0.2, 0.3));
    }
}
