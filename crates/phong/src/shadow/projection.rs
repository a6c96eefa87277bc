//! Where each shadow map looks from (SPEC §7): a directional light's orthographic box fitted to
//! the world's bounds, a spot light's frustum over its outer cone, a point light's six cube
//! faces.
//!
//! Every map is square, `size` texels a side, and is widened by [`MARGIN`] texels on each side
//! beyond what it must cover, so that the filter's footprint around any point it must answer
//! for stays inside the map (a cube face's lookups never need its neighbour's texels).

use glam::{Mat4, Vec3, Vec4};

/// Texels each map reaches past what it must cover, on every side: the PCF footprint reaches
/// two texels from the lookup point, the normal offset one more.
pub(crate) const MARGIN: f32 = 3.0;

/// A spot light whose outer half-angle exceeds this (degrees) gets a cube map: a single
/// perspective map of a wide cone would spend most of its texels on its rim.
pub(crate) const WIDEST_SPOT_MAP: f32 = 60.0;

/// One map's projection and how large its texels are in the world.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MapProjection {
    /// World → the map's clip space (OpenGL conventions: window x, y and depth as the
    /// camera's rasteriser computes them).
    pub clip_from_world: Mat4,
    /// How a texel's world size depends on where the point is.
    pub footprint: Footprint,
}

/// The world size of one texel at a point.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Footprint {
    /// Orthographic: the same everywhere.
    Constant(f32),
    /// Perspective from `eye`: `per_distance · r² / d` at a point at distance `r` from the eye
    /// and depth `d` along the axis `forward` (a texel at depth `d` spans `per_distance · d`
    /// across the axis, and `r / d` more across the ray).
    Perspective {
        /// The light's position.
        eye: Vec3,
        /// The unit axis of the map.
        forward: Vec3,
        /// `2 · tan(half field of view) / size`.
        per_distance: f32,
    },
}

impl Footprint {
    /// The world size of a texel at `p`.
    #[inline(always)]
    pub fn at(&self, p: Vec3) -> f32 {
        match *self {
            Footprint::Constant(w) => w,
            Footprint::Perspective {
                eye,
                forward,
                per_distance,
            } => {
                let to_p = p - eye;
                let depth = to_p.dot(forward).max(1e-6);
                per_distance * to_p.length_squared() / depth
            }
        }
    }
}

impl MapProjection {
    /// `p`'s window coordinates in the map: texel x and y (texel `i`'s centre at `i + 0.5`,
    /// y down as the rasteriser's) and window depth.
    #[inline(always)]
    pub fn window(&self, p: Vec3, size: u32) -> Vec3 {
        let clip: Vec4 = self.clip_from_world * p.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        let s = size as f32;
        Vec3::new(
            (ndc.x + 1.0) * 0.5 * s,
            (1.0 - ndc.y) * 0.5 * s,
            0.5 * ndc.z + 0.5,
        )
    }
}

/// The world's bounding box.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    /// The smallest corner.
    pub lo: Vec3,
    /// The largest corner.
    pub hi: Vec3,
}

impl Bounds {
    fn corners(&self) -> [Vec3; 8] {
        let (lo, hi) = (self.lo, self.hi);
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
    }

    fn diagonal(&self) -> f32 {
        (self.hi - self.lo).length()
    }

    /// The distance from `p` to the box (0 inside).
    fn distance_to(&self, p: Vec3) -> f32 {
        (self.lo - p).max(p - self.hi).max(Vec3::ZERO).length()
    }
}

/// An up vector not parallel to `forward`.
fn up_for(forward: Vec3) -> Vec3 {
    if forward.y.abs() < 0.9 {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

/// The widening of a map `size` texels a side so that [`MARGIN`] texels lie outside what it
/// must cover on each side.
fn widening(size: u32) -> f32 {
    let s = size as f32;
    s / (s - 2.0 * MARGIN)
}

/// A directional light travelling along the unit `direction`: an orthographic box around
/// `bounds`, square in texels.
pub(crate) fn directional(direction: Vec3, bounds: Bounds, size: u32) -> MapProjection {
    let centre = 0.5 * (bounds.lo + bounds.hi);
    let reach = bounds.diagonal().max(1e-6);
    let eye = centre - direction * reach;
    let view_from_world = Mat4::look_to_rh(eye, direction, up_for(direction));
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for c in bounds.corners() {
        let v = view_from_world.transform_point3(c);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    // Square texels: one half-width for both axes, widened by the margin.
    let half = 0.5 * (hi.x - lo.x).max(hi.y - lo.y).max(1e-6) * widening(size);
    let mid = 0.5 * (lo + hi);
    // View space looks down −z; a little slack in depth keeps the box's faces off the planes.
    let slack = 0.01 * reach;
    let (near, far) = (-hi.z - slack, -lo.z + slack);
    let clip_from_view = Mat4::orthographic_rh_gl(
        mid.x - half,
        mid.x + half,
        mid.y - half,
        mid.y + half,
        near,
        far,
    );
    MapProjection {
        clip_from_world: clip_from_view * view_from_world,
        footprint: Footprint::Constant(2.0 * half / size as f32),
    }
}

/// The near and far planes of a perspective map from `eye` over `bounds`: far past the farthest
/// corner; near at half the distance to the box, but no nearer than 1/1000 of far (window
/// depth then resolves depth `d` to about `6e-5 · d`, finer than a texel of any map size).
fn depth_range(eye: Vec3, bounds: Bounds) -> (f32, f32) {
    let farthest = (bounds.corners().iter())
        .map(|c| (*c - eye).length())
        .fold(0.0, f32::max);
    let far = (1.01 * farthest).max(1e-4);
    let near = (0.5 * bounds.distance_to(eye)).max(1e-3 * far);
    (near, far)
}

/// A perspective map from `eye` along the unit `forward`, covering the half-angle whose tangent
/// is `tan_half`.
fn perspective(
    eye: Vec3,
    forward: Vec3,
    up: Vec3,
    tan_half: f32,
    bounds: Bounds,
    size: u32,
) -> MapProjection {
    let tan_half = tan_half * widening(size);
    let (near, far) = depth_range(eye, bounds);
    let clip_from_view = Mat4::perspective_rh_gl(2.0 * tan_half.atan(), 1.0, near, far);
    let view_from_world = Mat4::look_to_rh(eye, forward, up);
    MapProjection {
        clip_from_world: clip_from_view * view_from_world,
        footprint: Footprint::Perspective {
            eye,
            forward,
            per_distance: 2.0 * tan_half / size as f32,
        },
    }
}

/// A spot light at `eye` along the unit `direction` with outer half-angle `acos(cos_outer)`
/// (at most [`WIDEST_SPOT_MAP`]).
pub(crate) fn spot(
    eye: Vec3,
    direction: Vec3,
    cos_outer: f32,
    bounds: Bounds,
    size: u32,
) -> MapProjection {
    let half = cos_outer.clamp(-1.0, 1.0).acos();
    let up = up_for(direction);
    perspective(eye, direction, up, half.tan(), bounds, size)
}

/// The six faces of a cube map around `eye`, in the order +x, −x, +y, −y, +z, −z (the face of a
/// direction is [`cube_face`]).
pub(crate) fn cube(eye: Vec3, bounds: Bounds, size: u32) -> [MapProjection; 6] {
    CUBE_FACES.map(|(forward, up)| perspective(eye, forward, up, 1.0, bounds, size))
}

/// The tangent of the half-angle that each face of [`cube`] covers: 45°, widened by the margin.
pub(crate) fn cube_tan_half(size: u32) -> f32 {
    widening(size)
}

/// Each cube face's axis and up vector.
const CUBE_FACES: [(Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::NEG_Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_Y),
];

/// The cube face (index into [`cube`]'s faces) that sees the direction `d`: its largest
/// component, ties to x before y before z.
#[inline(always)]
pub(crate) fn cube_face(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if d.y >= 0.0 { 2 } else { 3 }
    } else if d.z >= 0.0 {
        4
    } else {
        5
    }
}

/// Whether a spot light of outer cosine `cos_outer` is drawn into a cube map.
pub(crate) fn spot_needs_cube(cos_outer: f32) -> bool {
    cos_outer < WIDEST_SPOT_MAP.to_radians().cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Bounds {
        Bounds {
            lo: Vec3::splat(-1.0),
            hi: Vec3::splat(1.0),
        }
    }

    /// Every corner of the box lands inside the map, at least `MARGIN` texels from its edges,
    /// and inside the depth range.
    fn assert_covers(p: &MapProjection, points: &[Vec3], size: u32) {
        for &c in points {
            let w = p.window(c, size);
            let s = size as f32;
            assert!(
                (MARGIN - 1e-3..=s - MARGIN + 1e-3).contains(&w.x)
                    && (MARGIN - 1e-3..=s - MARGIN + 1e-3).contains(&w.y),
                "{c} at {w}"
            );
            assert!((0.0..1.0).contains(&w.z), "{c} at depth {}", w.z);
        }
    }

    #[test]
    fn a_directional_map_covers_the_bounds_with_its_margin() {
        let b = unit_box();
        for d in [Vec3::NEG_Y, Vec3::new(0.3, -1.0, 0.2).normalize(), Vec3::X] {
            let p = directional(d, b, 256);
            assert_covers(&p, &b.corners(), 256);
            // The far side of the box is deeper than the near side.
            assert!(p.window(-d * 2.0, 256).z < p.window(d * 2.0, 256).z);
        }
    }

    #[test]
    fn a_spot_map_covers_its_outer_cone() {
        let b = unit_box();
        let eye = Vec3::new(0.0, 4.0, 0.0);
        let cos_outer = 30f32.to_radians().cos();
        let p = spot(eye, Vec3::NEG_Y, cos_outer, b, 512);
        // Points on the cone's rim at several depths.
        let rim: Vec<Vec3> = (0..16)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 16.0;
                let depth = 3.0 + 0.1 * k as f32;
                eye + depth
                    * Vec3::new(
                        30f32.to_radians().tan() * a.cos(),
                        -1.0,
                        30f32.to_radians().tan() * a.sin(),
                    )
                    * 0.999
            })
            .collect();
        assert_covers(&p, &rim, 512);
    }

    #[test]
    fn each_direction_lands_inside_its_cube_face() {
        let b = unit_box();
        let eye = Vec3::new(0.2, 0.1, -0.3);
        let faces = cube(eye, b, 128);
        let mut seen = [false; 6];
        for i in 0..400 {
            let t = i as f32 * 0.37;
            let d = Vec3::new(t.sin() * 1.3, (t * 1.7).cos(), (t * 0.3).sin() - 0.2);
            let f = cube_face(d);
            seen[f] = true;
            let q = eye + d.normalize() * 0.8;
            assert_covers(&faces[f], &[q], 128);
        }
        assert!(seen.iter().all(|s| *s));
    }

    #[test]
    fn footprints_grow_with_distance_and_obliquity() {
        let b = unit_box();
        let eye = Vec3::new(0.0, 5.0, 0.0);
        let p = spot(eye, Vec3::NEG_Y, 0.8, b, 1024);
        let on_axis = p.footprint.at(Vec3::new(0.0, 1.0, 0.0));
        let farther = p.footprint.at(Vec3::new(0.0, -1.0, 0.0));
        let oblique = p.footprint.at(Vec3::new(1.5, 1.0, 0.0));
        assert!(farther > on_axis && oblique > on_axis);
        // On the axis at depth 4: 2 · tan(half) · widening · 4 / size.
        let tan_half = 0.6 / 0.8 * widening(1024);
        assert!((on_axis - 2.0 * tan_half * 4.0 / 1024.0).abs() < 1e-6);
    }
}
