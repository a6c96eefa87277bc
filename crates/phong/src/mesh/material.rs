//! The materials a mesh file defines, in the reflection model's terms (SPEC §6).
//!
//! MTL maps by its products: `kd·Cd = Kd`, `ks·Cs = Ks`, `ka·Ca = Ka`, `shininess = Ns`, stored
//! with `ka = kd = ks = 1` and the colours as given; where an entry omits a keyword, `Kd` is
//! white, `Ka` follows the diffuse colour (and its texture), `Ks` means no specular (`ks = 0`)
//! and `Ns` is 32; `illum 0` and `illum 1` mean no specular. glTF: `Cd` = `baseColorFactor`,
//! `ka = kd = 1`, `ks = 0.5`, `shininess = 32`, `Cs` white.

use crate::texture::TextureRef;
use glam::Vec3;

/// One material of a mesh file.
#[derive(Clone, Debug, PartialEq)]
pub struct FileMaterial {
    /// Its name in the file (`newmtl`, glTF `name`; glTF materials without one are named
    /// `material<i>`).
    pub name: String,
    /// `Cd`.
    pub color: Vec3,
    /// `Ca`, or `None` where the ambient colour follows `Cd` (and the texture).
    pub ambient_color: Option<Vec3>,
    /// `Cs`.
    pub specular_color: Vec3,
    /// Ambient coefficient.
    pub ka: f32,
    /// Diffuse coefficient.
    pub kd: f32,
    /// Specular coefficient.
    pub ks: f32,
    /// Specular exponent.
    pub shininess: f32,
    /// The diffuse texture, multiplying `Cd`.
    pub texture: Option<TextureRef>,
}

impl FileMaterial {
    /// An MTL entry named `name` before any of its keywords: white, no specular, `Ns` 32.
    pub fn mtl_default(name: &str) -> Self {
        FileMaterial {
            name: name.to_string(),
            color: Vec3::ONE,
            ambient_color: None,
            specular_color: Vec3::ONE,
            ka: 1.0,
            kd: 1.0,
            ks: 0.0,
            shininess: 32.0,
            texture: None,
        }
    }

    /// A glTF material with base colour factor `color` (rgb).
    pub fn gltf(name: &str, color: Vec3) -> Self {
        FileMaterial {
            color,
            ks: 0.5,
            ..FileMaterial::mtl_default(name)
        }
    }
}
