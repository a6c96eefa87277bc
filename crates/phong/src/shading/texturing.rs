//! Texture coordinates at a shaded point (SPEC §6): perspective-correct planes of (u, v) over a
//! screen triangle, their exact derivatives at the point, and the filtered texel that
//! multiplies the material's `Cd` there.

use super::phong::Material;
use crate::pipeline::interp::Planes;
use crate::pipeline::setup::ScreenTri;
use crate::texture::TexCoordDerivatives;
use crate::world::World;
use glam::{Vec2, Vec3};

/// The (u, v) planes of one screen triangle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct UvPlanes(Planes<2>);

impl UvPlanes {
    /// The planes of screen triangle `t`'s texture coordinates.
    pub fn new(w: &World, t: &ScreenTri) -> Self {
        let vi = w.triangles[t.source as usize].map(|v| v as usize);
        let uv = vi.map(|i| w.uvs[i]);
        let attrs = t
            .bary
            .map(|b| (uv[0] * b.x + uv[1] * b.y + uv[2] * b.z).to_array());
        UvPlanes(Planes::new(t, attrs))
    }

    /// (u, v) and its derivatives at `offset` pixels from the centre of pixel (x, y). With
    /// `u = A/Q` for the affine planes `A` and `Q`: `∂u/∂x = (A_x − u·Q_x) / Q`.
    #[inline]
    pub fn at(&self, [x, y]: [i32; 2], offset: [f32; 2]) -> (Vec2, TexCoordDerivatives) {
        let p = &self.0;
        let dx = (x - p.origin[0]) as f32 + offset[0];
        let dy = (y - p.origin[1]) as f32 + offset[1];
        let q = p.q[0] + p.q[1] * dx + p.q[2] * dy;
        let [a, b] = p.a.map(|c| c[0] + c[1] * dx + c[2] * dy);
        let uv = Vec2::new(a, b) / q;
        let d_dx = Vec2::new(p.a[0][1] - uv.x * p.q[1], p.a[1][1] - uv.y * p.q[1]) / q;
        let d_dy = Vec2::new(p.a[0][2] - uv.x * p.q[2], p.a[1][2] - uv.y * p.q[2]) / q;
        (uv, TexCoordDerivatives { d_dx, d_dy })
    }
}

/// The filtered value of `material`'s texture at `uv` with derivatives `d` (white without a
/// texture).
#[inline]
pub(crate) fn texel(w: &World, material: &Material, uv: Vec2, d: &TexCoordDerivatives) -> Vec3 {
    match material.texture {
        Some(t) => w.textures[t.id as usize].filtered(uv, d, t.wrap),
        None => Vec3::ONE,
    }
}

/// The texel of screen triangle `t` (of `material`) at `offset` pixels from the centre of
/// pixel (x, y): white without a texture.
pub(crate) fn texel_of(
    w: &World,
    material: &Material,
    t: &ScreenTri,
    xy: [i32; 2],
    offset: [f32; 2],
) -> Vec3 {
    if material.texture.is_none() {
        return Vec3::ONE;
    }
    let (uv, d) = UvPlanes::new(w, t).at(xy, offset);
    texel(w, material, uv, &d)
}
