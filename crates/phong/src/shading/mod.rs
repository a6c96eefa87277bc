//! Where light meets surface: the Phong reflection model ([`phong`]) and the
//! light sources it sums over.

pub mod batch;
pub mod phong;

pub use phong::{
    Attenuation, Light, LightKind, Material, ShadePoint, SpecularModel, Terms, reflect_about,
    shade, spot_factor,
};

/// Where the reflection model is evaluated (SPEC §2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shading {
    /// Once per triangle, at its centroid, with the geometric face normal.
    Flat,
    /// At each vertex; the colours are interpolated (perspective-correct).
    Gouraud,
    /// At every pixel, with interpolated position and renormalised normal (the default).
    #[default]
    Phong,
}
