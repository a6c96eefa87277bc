//! # phong
//!
//! The reference implementation of the classic direct-lighting pipeline: the Phong reflection
//! model drawn by a z-buffer rasterizer, on the CPU, deterministically.
//!
//! Conventions (the project's `docs/spec.md`, stated once):
//!
//! - Linear RGB in [0, 1]; `I = Ia·ka·Ca + Σ Ip·f_att·(kd·Cd·max(L·n, 0) + ks·Cs·spec)`, with
//!   `spec = max(V·R, 0)^shininess` only where `L·n > 0`, `R = 2(L·n)n − L`, `0^0 = 1`
//!   ([`shading::phong`]).
//! - World space is right-handed with y up; look-at view and OpenGL perspective; triangles are
//!   clipped in homogeneous space; pixel centres at (x + ½, y + ½), row 0 at the top; top-left
//!   fill rule; perspective-correct interpolation; depth = window z in [0, 1] with `GL_LESS`.
//! - Counter-clockwise triangles (seen from the camera) are front faces; a back face is lit with
//!   `−n` (two-sided lighting).
//! - Output: clamp, then `round(255·I)` (linear) or sRGB-encode first; depth as 16-bit grey.
//!
//! A scene file (or [`Scene::default_scene`]) builds a [`World`]; [`render`] (or a [`Renderer`],
//! which keeps its threads and memory between frames) draws it into a [`Frame`];
//! [`reference::render`] draws the same frame by the plainest code, as the oracle of the tests.
//!
//! ```
//! let scene = phong::Scene::default_scene();
//! let mut world = scene.to_world(std::path::Path::new(".")).unwrap();
//! world.viewport = phong::Viewport { width: 64, height: 48 };
//! let (frame, stats) = phong::render(&world, &phong::RenderOptions::default());
//! assert_eq!(frame.rgba.len(), 64 * 48);
//! assert!(stats.fragments_shaded > 0);
//! ```

#![warn(missing_docs)]

pub use glam;

pub mod color;
#[doc(hidden)]
pub mod fuzzing;
pub mod mesh;
pub(crate) mod pipeline;
pub mod reference;
mod render;
mod renderer;
pub mod scene;
pub mod shading;
pub mod shadow;
mod simd;
pub mod simplify;
mod target;
#[cfg(test)]
mod test_numbers;
pub mod texture;
mod world;

pub use color::Encoding;
pub use mesh::{Mesh, MeshError};
pub use pipeline::samples::Samples;
pub use pipeline::setup::Viewport;
pub use render::{RenderError, RenderOptions, RenderStats, StageTimes};
pub use renderer::{Renderer, render};
pub use scene::{Scene, SceneError};
pub use shading::{Attenuation, Light, LightKind, Material, Shading, SpecularModel};
pub use shadow::{ShadowFilter, ShadowMode, ShadowSettings};
pub use simplify::{SimplifyOptions, simplify};
pub use target::{Aov, Frame, ImageError};
pub use world::{Camera, ObjectMaterials, World};
