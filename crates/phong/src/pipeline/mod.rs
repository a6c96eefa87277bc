//! The z-buffer pipeline, one stage per module, in the order a frame runs them:
//!
//! 1. [`vertex`]: world → clip space (`pos_clip = clip_from_world · p_world`).
//! 2. [`clip`]: Sutherland–Hodgman clipping in homogeneous clip space against the near and far
//!    planes and a wide guard band, before the perspective divide (OpenGL spec §13.6).
//! 3. [`setup`]: perspective divide, viewport transform to 8-bit sub-pixel fixed point, facing,
//!    orientation, bounding box.
//! 4. [`bin`]: each screen triangle is listed, in submission order, in every 64×64 tile its
//!    bounding box touches.
//! 5. [`raster`]: per tile, Pineda (1988) edge functions with the top-left rule and a depth
//!    buffer with the LESS test produce a visibility buffer (nearest triangle per pixel).
//!
//! Shading then evaluates each visible pixel exactly once (see `render.rs`). Tiles are fixed by
//! the image size alone and each is processed by the same code in the same triangle order, so the
//! output is the same bytes whatever the number of threads.

pub mod bin;
pub mod clip;
pub mod interp;
pub mod raster;
pub mod setup;
pub mod vertex;

/// Sub-pixel precision of screen coordinates: 8 fractional bits.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub const SUBPIXEL_ONE: i64 = 1 << SUBPIXEL_BITS;
/// Tile edge length in pixels.
pub const TILE: usize = 64;
