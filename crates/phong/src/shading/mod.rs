//! Where light meets surface. [`phong`] is THE reflection model of SPEC §1, in one place; the
//! rest evaluates it for the pixels of a frame in each shading mode of SPEC §2:
//!
//! - `kernel`: the same model for 8 points at once (the lanes of the fast path), with the
//!   specular powers of `pow`;
//! - `per_pixel`: Phong shading, the packets of 8 pixels fed to the kernel;
//! - `gouraud`: vertices lit ahead, colours interpolated per pixel;
//! - `flat`: each triangle lit once at its centroid;
//! - `pass`: the frame's shading inputs and the walk over a rasterised tile;
//! - `multisample`: pixels whose samples show several triangles, and their resolve;
//! - `sample`: one shaded pixel and how it is stored;
//! - `texturing`: texture coordinates and the filtered texel at a shaded point.

pub(crate) mod flat;
pub(crate) mod gouraud;
pub(crate) mod kernel;
pub(crate) mod lanes;
pub(crate) mod multisample;
pub(crate) mod pass;
pub(crate) mod per_pixel;
pub mod phong;
pub(crate) mod pow;
pub(crate) mod sample;
pub(crate) mod texturing;

pub use phong::{
    Attenuation, Light, LightKind, Material, MaterialTexture, ShadePoint, SpecularModel, Terms,
    reflect_about, shade, spot_factor,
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
