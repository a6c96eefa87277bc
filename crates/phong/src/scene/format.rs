//! The scene file's data model (SPEC §5): one struct per TOML table, every key with its default,
//! unknown keys rejected. The JSON form uses the same keys.

use crate::color::Encoding;
use crate::mesh::corner_normals::NormalsMode;
use crate::shading::{Shading, SpecularModel};
use crate::shadow::settings::{ShadowFilter, ShadowMode};
use serde::{Deserialize, Serialize};

/// An RGB colour or a 3-vector as written in a scene file.
pub type Triple = [f64; 3];

/// A whole scene file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// `[render]`: image size, shading, encoding.
    pub render: RenderSettings,
    /// `[camera]`.
    pub camera: CameraSettings,
    /// `[ambient]`: the ambient light.
    pub ambient: AmbientLight,
    /// `[[lights]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<LightDef>,
    /// `[[objects]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<ObjectDef>,
    /// The text the scene was read from, so that errors found while building it (a missing
    /// mesh or texture) can name the line of their key. Not part of the scene's value.
    #[serde(skip)]
    pub source: SourceText,
}

/// The file and text a scene was parsed from (see [`Scene::source`]); every two compare
/// equal.
#[derive(Clone, Debug, Default)]
pub struct SourceText(pub Option<std::sync::Arc<(std::path::PathBuf, String)>>);

impl PartialEq for SourceText {
    fn eq(&self, _: &SourceText) -> bool {
        true
    }
}

/// `[render]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderSettings {
    /// Image width in pixels, 1..=16384.
    pub width: u32,
    /// Image height in pixels, 1..=16384.
    pub height: u32,
    /// `phong` | `gouraud` | `flat`.
    pub shading: Shading,
    /// `phong` | `blinn`.
    pub specular: SpecularModel,
    /// Colour where nothing is drawn.
    pub background: Triple,
    /// `linear` | `srgb`.
    pub encoding: Encoding,
    /// Samples per pixel: 1 (the pixel-centre rules of SPEC §3), 4, 8 or 16 (SPEC §8).
    pub samples: u32,
    /// `none` | `map` | `ray` (SPEC §7).
    pub shadows: ShadowMode,
    /// Texels per side of each shadow map (and cube-map face), 16..=8192.
    pub shadow_map_size: u32,
    /// `hard` | `pcf`.
    pub shadow_filter: ShadowFilter,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 800,
            height: 600,
            shading: Shading::Phong,
            specular: SpecularModel::Phong,
            background: [0.0; 3],
            encoding: Encoding::Linear,
            samples: 1,
            shadows: ShadowMode::None,
            shadow_map_size: 2048,
            shadow_filter: ShadowFilter::Pcf,
        }
    }
}

/// `[camera]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraSettings {
    /// Eye position.
    pub position: Triple,
    /// Point looked at.
    pub target: Triple,
    /// Up direction.
    pub up: Triple,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y: f64,
    /// Near plane, > 0.
    pub near: f64,
    /// Far plane, > near.
    pub far: f64,
}

impl Default for CameraSettings {
    fn default() -> Self {
        CameraSettings {
            position: [0.0, 1.0, 5.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_y: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

/// `[ambient]`: `Ia = color × intensity`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AmbientLight {
    /// Colour (each channel ≥ 0).
    pub color: Triple,
    /// Intensity ≥ 0.
    pub intensity: f64,
}

impl Default for AmbientLight {
    fn default() -> Self {
        AmbientLight {
            color: [1.0; 3],
            intensity: 0.2,
        }
    }
}

/// A light's `type`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LightType {
    /// Emits from a position in every direction.
    #[default]
    Point,
    /// Parallel rays along `direction`.
    Directional,
    /// A cone from `position` around `direction`.
    Spot,
}

/// `[[lights]]`. Keys that do not apply to the light's type are errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LightDef {
    /// `point` | `directional` | `spot`.
    #[serde(rename = "type")]
    pub kind: LightType,
    /// Point and spot lights; default [2, 4, 3].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<Triple>,
    /// Directional and spot lights: the way the light travels; default [0, −1, 0].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<Triple>,
    /// Colour (each channel ≥ 0).
    pub color: Triple,
    /// Intensity ≥ 0.
    pub intensity: f64,
    /// Point and spot lights; default `{ model = "window", radius = 20 }`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attenuation: Option<AttenuationDef>,
    /// Spot lights: inner half-angle in degrees (default 20).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner_angle: Option<f64>,
    /// Spot lights: outer half-angle in degrees (default 30).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outer_angle: Option<f64>,
    /// Whether the light casts shadows where `render.shadows` is not `none` (default true).
    #[serde(skip_serializing_if = "is_true")]
    pub shadows: bool,
}

fn is_true(b: &bool) -> bool {
    *b
}

impl Default for LightDef {
    fn default() -> Self {
        LightDef {
            kind: LightType::Point,
            position: None,
            direction: None,
            color: [1.0; 3],
            intensity: 1.0,
            attenuation: None,
            inner_angle: None,
            outer_angle: None,
            shadows: true,
        }
    }
}

/// The attenuation model's name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttenuationModel {
    /// `max(1 − (d/r)², 0)`.
    #[default]
    Window,
    /// `1 / d²`.
    InverseSquare,
    /// `1 / (kc + kl·d + kq·d²)`.
    Quadratic,
    /// `1`.
    None,
}

/// `attenuation = { model = ..., ... }`. Parameters that do not apply to the model are errors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttenuationDef {
    /// The model.
    pub model: AttenuationModel,
    /// `window`: the radius of influence, > 0 (default 20).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// `quadratic`: kc ≥ 0 (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constant: Option<f64>,
    /// `quadratic`: kl ≥ 0 (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear: Option<f64>,
    /// `quadratic`: kq ≥ 0 (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quadratic: Option<f64>,
}

/// A built-in shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Primitive {
    /// Radius 1 at the origin.
    Sphere,
    /// [−1, 1]² in the xz-plane, facing +y.
    Plane,
    /// [−1, 1]³.
    Cube,
    /// Around the y axis, radii 1 and 0.25.
    Torus,
}

/// `scale = 2.0` or `scale = [1.0, 2.0, 1.0]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Scale {
    /// The same factor on every axis.
    Uniform(f64),
    /// One factor per axis.
    PerAxis(Triple),
}

impl Default for Scale {
    fn default() -> Self {
        Scale::Uniform(1.0)
    }
}

/// `[[objects]]`: a mesh file or a primitive, placed by scale, then rotate (x, y, z), then
/// translate.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectDef {
    /// A mesh file, relative to the scene file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    /// Or a built-in shape.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub primitive: Option<Primitive>,
    /// Segments around for sphere and torus (default 64, 3..=4096); grid divisions per side
    /// for plane (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolution: Option<u32>,
    /// Translation.
    pub translate: Triple,
    /// Rotation in degrees about x, then y, then z.
    pub rotate: Triple,
    /// Scale factor(s), non-zero.
    pub scale: Scale,
    /// Reduce the mesh before drawing: a ratio in (0, 1] or `{ triangles = N }`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplify: Option<SimplifyDef>,
    /// Where the normals come from: `auto` (default), `file`, `smooth`, `faceted` (SPEC §6).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normals: Option<NormalsMode>,
    /// The largest angle between faces smoothed across, in degrees, [0, 180] (default 60).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crease_angle: Option<f64>,
    /// The surface.
    pub material: MaterialDef,
}

/// `simplify = 0.1` (keep that fraction of the triangles) or `simplify = { triangles = 5000 }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SimplifyDef {
    /// The fraction of triangles to keep, in (0, 1].
    Ratio(f64),
    /// The triangle count to reach.
    Target {
        /// Triangles to keep, ≥ 1.
        triangles: usize,
    },
}

/// `[objects.material]`: each key given replaces that key on every face of the object (SPEC §6);
/// a key not given keeps the mesh file's value, or the default material's (SPEC §5) on faces
/// without one.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialDef {
    /// `Cd`, each channel in [0, 1] (default [0.8, 0.4, 0.0]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<Triple>,
    /// In [0, 1] (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ka: Option<f64>,
    /// In [0, 1] (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<f64>,
    /// In [0, 1] (default 0.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ks: Option<f64>,
    /// ≥ 0 (default 32).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shininess: Option<f64>,
    /// `Ca`; default: follows `color` (and the texture).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient_color: Option<Triple>,
    /// `Cs`; default white.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub specular_color: Option<Triple>,
    /// A PNG or JPEG file (relative to the scene file) multiplying `Cd`, or `"none"` to remove
    /// the mesh file's textures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub texture: Option<String>,
}
