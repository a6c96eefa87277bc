//! # phong
//!
//! The reference implementation of the classic direct-lighting pipeline: the Phong reflection
//! model drawn by a z-buffer rasterizer, on the CPU, deterministically.
//!
//! Conventions (the project's `SPEC.md`, stated once):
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
//! ```
//! let scene = phong::scene::Scene::default_scene();
//! let mut world = scene.to_world(std::path::Path::new(".")).unwrap();
//! world.viewport = phong::Viewport { width: 64, height: 48 };
//! let (frame, stats) = phong::render(&world, &phong::RenderOptions::default()).unwrap();
//! assert_eq!(frame.rgba.len(), 64 * 48);
//! assert!(stats.fragments_shaded > 0);
//! ```

pub use glam;

pub mod mesh;
pub mod pipeline;
pub mod render;
pub mod scene;
pub mod shading;
mod simd;
pub mod simplify;
pub mod target;
pub mod world;

pub use pipeline::setup::Viewport;
pub use render::{RenderError, RenderOptions, RenderStats, StageTimes, render};
pub use shading::{Attenuation, Light, LightKind, Material, Shading, SpecularModel};
pub use target::{Aov, Encoding, Frame};
pub use world::{Camera, World};
