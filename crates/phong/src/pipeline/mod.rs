//! The z-buffer pipeline, one stage per module, in the order a frame runs them (as Mesa's
//! llvmpipe splits setup, binning and rasterisation):
//!
//! 1. [`front`] drives the geometry: [`vertex`] (world → clip space), [`clip`]
//!    (Sutherland–Hodgman in homogeneous clip space against the near and far planes and a wide
//!    guard band, OpenGL spec §13.7) and [`setup`] (perspective divide, viewport transform to
//!    8-bit sub-pixel fixed point, facing, orientation, bounds).
//! 2. [`bin`]: each screen triangle is listed, in submission order, in every 64×64 tile its
//!    bounding box touches.
//! 3. [`tile`]: per tile, [`raster`] (Pineda 1988 edge functions with the top-left rule and a
//!    depth buffer with the LESS test and submission rank) produces a visibility buffer, which
//!    the shading (`crate::shading::pass`) turns into pixels of the tile's [`segment`]; the
//!    visibility buffer's [`sample_planes`] hold depth and the triangle shown per sample.
//!    [`interp`] gives the perspective-correct attribute planes the shading evaluates.
//!
//! Tiles are fixed by the image size alone and each is processed by the same code in the same
//! triangle order, so the output is the same bytes whatever the number of threads.

pub mod bin;
pub mod clip;
pub mod front;
pub mod interp;
pub mod raster;
pub mod sample_planes;
pub mod samples;
pub mod segment;
pub mod setup;
pub mod tile;
pub mod vertex;

#[cfg(test)]
mod rules_tests;

/// Sub-pixel precision of screen coordinates: 8 fractional bits.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub const SUBPIXEL_ONE: i64 = 1 << SUBPIXEL_BITS;
/// Tile edge length in pixels.
pub const TILE: usize = 64;
/// The triangle index a tile buffer holds where no triangle was drawn.
pub const NO_TRIANGLE: u32 = u32::MAX;
