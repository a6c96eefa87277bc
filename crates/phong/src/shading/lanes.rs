//! The lanes of the fast path: [`LANES`] points (pixels, vertices) processed together, one
//! value per lane in an array the compiler keeps in a SIMD register.

/// Points shaded together.
pub const LANES: usize = 8;

/// One `f32` per lane.
pub type Lane = [f32; LANES];

/// A 3-vector per lane, component-major (`v[0]` holds every lane's x).
pub type Lane3 = [Lane; 3];
