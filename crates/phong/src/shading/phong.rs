//! THE reflection model of SPEC §1, in one place.
//!
//! The WebGL viewer ports this file term for term (`viewer/phong.frag`); the two change in the
//! same commit.
//!
//! For each colour channel, with every vector unit length and pointing away from the surface:
//!
//! ```text
//! I = Ia·ka·Ca + Σ_i Ip_i·f_att_i·( kd·Cd·max(L_i·n, 0) + ks·Cs·spec_i )
//! spec_i = max(V·R_i, 0)^shininess  if L_i·n > 0, else 0      R_i = 2(L_i·n)n − L_i
//! ```
//!
//! Blinn-Phong replaces `max(V·R, 0)` by `max(n·H, 0)` with `H = normalize(L + V)`. The ambient
//! term is never attenuated. `0^0` is 1, so shininess 0 never produces NaN.

use super::lanes::{LANES, Lane, Lane3};
use crate::texture::Wrap;
use glam::Vec3;

/// A material's diffuse texture: which of the world's textures, and how it wraps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialTexture {
    /// Index into `World::textures`.
    pub id: u32,
    /// Wrap of u and of v.
    pub wrap: [Wrap; 2],
}

/// A surface's reflection coefficients and colours (linear RGB, each channel in [0, 1]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `Cd`: the diffuse colour (also what the `unlit` image shows).
    pub color: Vec3,
    /// `Ca`: the ambient colour (the scene format defaults it to `color`).
    pub ambient_color: Vec3,
    /// `Cs`: the specular colour (the scene format defaults it to white).
    pub specular_color: Vec3,
    /// Ambient coefficient in [0, 1].
    pub ka: f32,
    /// Diffuse coefficient in [0, 1].
    pub kd: f32,
    /// Specular coefficient in [0, 1].
    pub ks: f32,
    /// Specular exponent ≥ 0.
    pub shininess: f32,
    /// The diffuse texture, whose filtered value multiplies `Cd` at each shaded point (SPEC §6).
    pub texture: Option<MaterialTexture>,
    /// Whether `Ca` is the diffuse colour's and so multiplied by the texture too (an MTL entry
    /// without `Ka`, a scene material without `ambient_color`).
    pub ambient_textured: bool,
}

impl Material {
    /// The material at a point where its texture's filtered value is `texel`: `Cd`, and `Ca`
    /// where it follows `Cd`, multiplied by it.
    pub fn textured(&self, texel: Vec3) -> Material {
        Material {
            color: self.color * texel,
            ambient_color: match self.ambient_textured {
                true => self.ambient_color * texel,
                false => self.ambient_color,
            },
            ..*self
        }
    }
}

impl Default for Material {
    /// The scene format's default material (SPEC §5).
    fn default() -> Self {
        let color = Vec3::new(0.8, 0.4, 0.0);
        Material {
            color,
            ambient_color: color,
            specular_color: Vec3::ONE,
            ka: 1.0,
            kd: 1.0,
            ks: 0.5,
            shininess: 32.0,
            texture: None,
            ambient_textured: true,
        }
    }
}

/// How a light's energy falls off with the distance `d` to the shaded point (SPEC §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attenuation {
    /// `max(1 − (d/r)², 0)`: the lecture's sphere of influence of radius `r > 0`.
    Window {
        /// The radius of the sphere of influence.
        radius: f32,
    },
    /// `1 / d²`, the physical law.
    InverseSquare,
    /// OpenGL's `1 / (kc + kl·d + kq·d²)`.
    Quadratic {
        /// `kc`.
        constant: f32,
        /// `kl`.
        linear: f32,
        /// `kq`.
        quadratic: f32,
    },
    /// No fall-off.
    None,
}

impl Attenuation {
    /// `f_att(d)`.
    #[inline(always)]
    pub fn factor(self, d: f32) -> f32 {
        match self {
            Attenuation::Window { radius } => {
                let x = d / radius;
                (1.0 - x * x).max(0.0)
            }
            Attenuation::InverseSquare => 1.0 / (d * d),
            Attenuation::Quadratic {
                constant,
                linear,
                quadratic,
            } => 1.0 / (constant + linear * d + quadratic * d * d),
            Attenuation::None => 1.0,
        }
    }
}

/// The geometry of a light source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Emits in every direction from `position`.
    Point {
        /// World-space position.
        position: Vec3,
        /// Fall-off with distance.
        attenuation: Attenuation,
    },
    /// Parallel rays travelling along `direction` (unit length); never attenuated.
    Directional {
        /// The way the light travels (unit length).
        direction: Vec3,
    },
    /// A point light restricted to a cone around `direction`.
    Spot {
        /// World-space position.
        position: Vec3,
        /// The cone's axis, the way the light travels (unit length).
        direction: Vec3,
        /// `cos(inner half-angle)`: full intensity inside.
        cos_inner: f32,
        /// `cos(outer half-angle)`: nothing outside.
        cos_outer: f32,
        /// Fall-off with distance.
        attenuation: Attenuation,
    },
}

/// A light source: its geometry and `Ip`, its colour × intensity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Position, direction, cone and attenuation.
    pub kind: LightKind,
    /// `Ip`: colour × intensity (linear RGB).
    pub radiance: Vec3,
}

/// Which specular lobe to evaluate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpecularModel {
    /// The lecture's `max(V·R, 0)^n` (the default).
    #[default]
    Phong,
    /// `max(n·H, 0)^n` with the half vector `H`.
    Blinn,
}

/// The three terms of the model at one point, each an RGB colour before clamping.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    /// `Ia·ka·Ca`.
    pub ambient: Vec3,
    /// `Σ Ip·f_att·kd·Cd·max(L·n, 0)`.
    pub diffuse: Vec3,
    /// `Σ Ip·f_att·ks·Cs·spec`.
    pub specular: Vec3,
}

impl Terms {
    /// The final colour `I`: the sum of the three terms.
    pub fn total(&self) -> Vec3 {
        self.ambient + self.diffuse + self.specular
    }

    /// `a·(1 − t) + b·t` term by term (for interpolating Gouraud colours).
    pub fn weighted(t: [&Terms; 3], w: [f32; 3]) -> Terms {
        Terms {
            ambient: t[0].ambient * w[0] + t[1].ambient * w[1] + t[2].ambient * w[2],
            diffuse: t[0].diffuse * w[0] + t[1].diffuse * w[1] + t[2].diffuse * w[2],
            specular: t[0].specular * w[0] + t[1].specular * w[1] + t[2].specular * w[2],
        }
    }
}

/// A point to shade: its world position, unit normal, and the eye's position.
#[derive(Clone, Copy, Debug)]
pub struct ShadePoint {
    /// World-space position of the surface point.
    pub p_world: Vec3,
    /// Unit shading normal (already flipped for a back face).
    pub normal: Vec3,
    /// World-space eye position (a local viewer).
    pub eye: Vec3,
}

/// `R = 2(L·n)n − L`: the light direction mirrored about the normal.
pub fn reflect_about(to_light: Vec3, normal: Vec3) -> Vec3 {
    2.0 * to_light.dot(normal) * normal - to_light
}

/// A spot light's cone factor: 1 inside the inner cone, 0 outside the outer one,
/// `smoothstep(cos_outer, cos_inner, cos_t)` between.
pub fn spot_factor(cos_t: f32, cos_inner: f32, cos_outer: f32) -> f32 {
    if cos_t >= cos_inner {
        return 1.0;
    }
    if cos_t <= cos_outer {
        return 0.0;
    }
    let t = ((cos_t - cos_outer) / (cos_inner - cos_outer)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// `x^n` with `0^0 = 1` and no NaN for `x = 0`.
fn pow_spec(x: f32, n: f32) -> f32 {
    if n == 0.0 { 1.0 } else { x.powf(n) }
}

/// The unit vector to the light and the light's `f_att` × cone factor at `p`.
#[inline(always)]
fn incident(kind: &LightKind, p: Vec3) -> (Vec3, f32) {
    match *kind {
        LightKind::Directional { direction } => (-direction, 1.0),
        LightKind::Point {
            position,
            attenuation,
        } => {
            let offset = position - p;
            let d = offset.length();
            (offset.normalize_or_zero(), attenuation.factor(d))
        }
        LightKind::Spot {
            position,
            direction,
            cos_inner,
            cos_outer,
            attenuation,
        } => {
            let offset = position - p;
            let d = offset.length();
            let to_light = offset.normalize_or_zero();
            let cone = spot_factor((-to_light).dot(direction), cos_inner, cos_outer);
            (to_light, attenuation.factor(d) * cone)
        }
    }
}

/// Evaluates the reflection model at one point: ambient once, then diffuse and specular summed
/// over `lights`. `ambient` is `Ia` (colour × intensity).
pub fn shade(
    at: &ShadePoint,
    material: &Material,
    ambient: Vec3,
    lights: &[Light],
    specular: SpecularModel,
) -> Terms {
    shade_with(at, material, ambient, lights, specular, |_, _| 1.0)
}

/// [`shade`] with each light's share scaled by its visibility (SPEC §7): `visibility(i,
/// to_light)` is asked only for the lights that can light the point (`f_att > 0`, `L·n > 0`),
/// in order, and a light seen with visibility v adds v times its diffuse and specular.
pub fn shade_with(
    at: &ShadePoint,
    material: &Material,
    ambient: Vec3,
    lights: &[Light],
    specular: SpecularModel,
    visibility: impl FnMut(usize, Vec3) -> f32,
) -> Terms {
    let mut terms = Terms {
        ambient: ambient_term(material, ambient),
        ..Terms::default()
    };
    shade_each(at, material, lights, specular, visibility, |_, share| {
        terms.diffuse += share.diffuse;
        terms.specular += share.specular;
    });
    terms
}

/// `Ia·ka·Ca`: the ambient term, which no light and no shadow changes.
pub(crate) fn ambient_term(material: &Material, ambient: Vec3) -> Vec3 {
    ambient * material.ka * material.ambient_color
}

/// One light's diffuse and specular at a point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct LightShare {
    /// `Ip·f_att·kd·Cd·(L·n)`, times the visibility it was computed with.
    pub diffuse: Vec3,
    /// `Ip·f_att·ks·Cs·spec`, times the visibility it was computed with.
    pub specular: Vec3,
}

/// Each light's share at `at`, as [`shade_with`] sums them: `add(i, share)` is called, in
/// order, for every light that can light the point and is seen with a visibility above 0.
pub(crate) fn shade_each(
    at: &ShadePoint,
    material: &Material,
    lights: &[Light],
    specular: SpecularModel,
    mut visibility: impl FnMut(usize, Vec3) -> f32,
    mut add: impl FnMut(usize, LightShare),
) {
    let n = at.normal;
    let to_eye = (at.eye - at.p_world).normalize_or_zero();
    for (i, light) in lights.iter().enumerate() {
        let (to_light, f_att) = incident(&light.kind, at.p_world);
        if !can_light(f_att, to_light, n) {
            continue;
        }
        let seen = visibility(i, to_light);
        if seen <= 0.0 {
            continue;
        }
        let n_dot_l = n.dot(to_light);
        let lobe = match specular {
            SpecularModel::Phong => reflect_about(to_light, n).dot(to_eye),
            SpecularModel::Blinn => n.dot((to_light + to_eye).normalize_or_zero()),
        };
        let spec = pow_spec(lobe.max(0.0), material.shininess);
        // `f_att · 1` is `f_att` exactly: an unshadowed light adds what `shade` always added.
        let energy = light.radiance * (f_att * seen);
        add(
            i,
            LightShare {
                diffuse: energy * (material.kd * n_dot_l) * material.color,
                specular: energy * (material.ks * spec) * material.specular_color,
            },
        );
    }
}

/// Whether a light arriving from `to_light` with `f_att` (× cone) reaches a surface of normal
/// `n`: `f_att` finite and positive, `L·n > 0`. A light exactly at the point has no direction
/// (and 1/d² is infinite): it adds nothing.
#[inline(always)]
fn can_light(f_att: f32, to_light: Vec3, n: Vec3) -> bool {
    !(f_att.is_nan() || f_att <= 0.0 || f_att.is_infinite() || to_light == Vec3::ZERO)
        && n.dot(to_light) > 0.0
}

/// The unit direction to `light` from `p` when it can light a surface of unit normal `n`
/// there (see [`shade_with`]), else `None`.
#[inline(always)]
pub fn lighting_direction(light: &Light, p: Vec3, n: Vec3) -> Option<Vec3> {
    let (to_light, f_att) = incident(&light.kind, p);
    can_light(f_att, to_light, n).then_some(to_light)
}

/// Each lane's unit direction from `p` to `position` into `to_light` (zero where it has no
/// direction), and its distance. (A function rather than a closure: a closure was compiled as
/// a function of its own, outside the kernel and its instruction set.)
#[inline(always)]
fn unit_directions_to(position: Vec3, p: &Lane3, to_light: &mut Lane3) -> Lane {
    let mut distance = [0.0; LANES];
    for k in 0..LANES {
        let offset = [
            position.x - p[0][k],
            position.y - p[1][k],
            position.z - p[2][k],
        ];
        let length = (offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]).sqrt();
        let rcp = 1.0 / length;
        // `rcp` finite and positive, in compares that vectorise (`< ∞` would be compiled as a
        // class test, lane by lane).
        let unit = (rcp > 0.0) & (rcp <= f32::MAX);
        for c in 0..3 {
            to_light[c][k] = if unit { offset[c] * rcp } else { 0.0 };
        }
        distance[k] = length;
    }
    distance
}

/// [`Attenuation::factor`] of each lane's distance, the model chosen once for all lanes.
#[inline(always)]
fn factors(attenuation: Attenuation, distance: &Lane) -> Lane {
    let mut f = [1.0; LANES];
    // Each arm's `factor` is of a known model, so its match folds away inside the lane loop.
    match attenuation {
        Attenuation::Window { radius } => {
            for k in 0..LANES {
                f[k] = Attenuation::Window { radius }.factor(distance[k]);
            }
        }
        Attenuation::InverseSquare => {
            for k in 0..LANES {
                f[k] = Attenuation::InverseSquare.factor(distance[k]);
            }
        }
        Attenuation::Quadratic { .. } => {
            for k in 0..LANES {
                f[k] = attenuation.factor(distance[k]);
            }
        }
        Attenuation::None => {}
    }
    f
}

/// [`lighting_direction`] for the lanes `lanes` (bit k: lane k) of the points `p` with unit
/// normals `n`, bit for bit: the same operations in the same order (glam's `length`,
/// `normalize_or_zero` and `dot` add x, y, then z), written per component in lane loops.
/// Returns each lane's direction (zero where it cannot be lit or was not asked) and the lanes
/// that can be lit.
#[inline(always)]
pub fn lighting_directions(light: &Light, p: &Lane3, n: &Lane3, lanes: u32) -> (Lane3, u32) {
    let mut to_light = [[0.0; LANES]; 3];
    let mut f_att = [1.0; LANES];
    match light.kind {
        LightKind::Directional { direction } => {
            for c in 0..3 {
                to_light[c] = [-direction[c]; LANES];
            }
        }
        LightKind::Point {
            position,
            attenuation,
        } => {
            let distance = unit_directions_to(position, p, &mut to_light);
            f_att = factors(attenuation, &distance);
        }
        LightKind::Spot {
            position,
            direction,
            cos_inner,
            cos_outer,
            attenuation,
        } => {
            let distance = unit_directions_to(position, p, &mut to_light);
            f_att = factors(attenuation, &distance);
            for k in 0..LANES {
                let cos_t = (-to_light[0][k]) * direction.x
                    + (-to_light[1][k]) * direction.y
                    + (-to_light[2][k]) * direction.z;
                f_att[k] *= spot_factor(cos_t, cos_inner, cos_outer);
            }
        }
    }
    // `can_light` per lane, as all-ones masks from compares that vectorise (`f > 0 & f ≤ MAX`
    // is `!(f is NaN | f ≤ 0 | f is infinite)`), then the unlit lanes' directions zeroed.
    let mut lights = [0u32; LANES];
    for k in 0..LANES {
        let [x, y, z] = [to_light[0][k], to_light[1][k], to_light[2][k]];
        let f = f_att[k];
        let f_lights = (f > 0.0) & (f <= f32::MAX);
        let some_direction = (x != 0.0) | (y != 0.0) | (z != 0.0);
        let facing = n[0][k] * x + n[1][k] * y + n[2][k] * z > 0.0;
        let asked = (lanes >> k) & 1 == 1;
        lights[k] = 0u32.wrapping_sub(u32::from(asked & f_lights & some_direction & facing));
    }
    for component in &mut to_light {
        for k in 0..LANES {
            component[k] = f32::from_bits(component[k].to_bits() & lights[k]);
        }
    }
    let mut lit = 0;
    for (k, &mask) in lights.iter().enumerate() {
        lit |= (mask & 1) << k;
    }
    (to_light, lit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_numbers::signed_unit_numbers;

    /// The lanes' directions are the one-point function's, bit for bit, for every kind of light
    /// and attenuation model, at points all around the lights, on the light itself, beyond a
    /// window's radius, on surfaces facing either way, and with some lanes not asked.
    #[test]
    fn lanes_light_directions_are_exactly_the_one_point_ones() {
        let models = [
            Attenuation::None,
            Attenuation::InverseSquare,
            Attenuation::Window { radius: 2.5 },
            Attenuation::Quadratic {
                constant: 1.0,
                linear: 0.2,
                quadratic: 0.05,
            },
        ];
        let at = Vec3::new(0.3, 1.2, -0.4);
        let mut kinds = vec![LightKind::Directional {
            direction: Vec3::new(0.2, -1.0, 0.3).normalize(),
        }];
        for attenuation in models {
            kinds.push(LightKind::Point {
                position: at,
                attenuation,
            });
            kinds.push(LightKind::Spot {
                position: at,
                direction: Vec3::new(0.1, -1.0, 0.2).normalize(),
                cos_inner: 20f32.to_radians().cos(),
                cos_outer: 35f32.to_radians().cos(),
                attenuation,
            });
        }
        let mut next = signed_unit_numbers(0x9e37_79b9_7f4a_7c15);
        let (mut lit_lanes, mut unlit_lanes) = (0, 0);
        for kind in kinds {
            let light = Light {
                kind,
                radiance: Vec3::ONE,
            };
            for round in 0..300 {
                let (mut p, mut n) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
                for k in 0..LANES {
                    let point = match (round + k) % 11 {
                        0 => at,
                        _ => at + 3.0 * Vec3::new(next(), next(), next()),
                    };
                    let normal = Vec3::new(next(), next(), next()).normalize_or(Vec3::Y);
                    for c in 0..3 {
                        (p[c][k], n[c][k]) = (point[c], normal[c]);
                    }
                }
                let asked = if round % 5 == 0 { 0b0110_1101 } else { 0xff };
                let (to_light, lit) = lighting_directions(&light, &p, &n, asked);
                for k in 0..LANES {
                    let lane = |v: &Lane3| Vec3::new(v[0][k], v[1][k], v[2][k]);
                    let expected = match (asked >> k) & 1 {
                        1 => lighting_direction(&light, lane(&p), lane(&n)),
                        _ => None,
                    };
                    assert_eq!((lit >> k) & 1 == 1, expected.is_some(), "{kind:?} lane {k}");
                    let got = lane(&to_light).to_array().map(f32::to_bits);
                    let want = expected.unwrap_or(Vec3::ZERO).to_array().map(f32::to_bits);
                    assert_eq!(got, want, "{kind:?} lane {k}");
                    if expected.is_some() {
                        lit_lanes += 1;
                    } else {
                        unlit_lanes += 1;
                    }
                }
            }
        }
        assert!(
            lit_lanes > 2000 && unlit_lanes > 2000,
            "{lit_lanes} / {unlit_lanes}"
        );
    }

    fn white_point(position: Vec3, attenuation: Attenuation) -> Light {
        Light {
            kind: LightKind::Point {
                position,
                attenuation,
            },
            radiance: Vec3::ONE,
        }
    }

    #[test]
    fn reflect_matches_lecture_formula_and_glam() {
        let l = Vec3::new(0.3, 0.8, -0.2).normalize();
        let n = Vec3::new(-0.1, 1.0, 0.4).normalize();
        let r = reflect_about(l, n);
        let lecture = 2.0 * l.dot(n) * n - l;
        assert!((r - lecture).length() < 1e-6);
        // glam reflects an incident vector, so Phong's R is (−L).reflect(n).
        assert!((r - (-l).reflect(n)).length() < 1e-6);
    }

    #[test]
    fn window_attenuation_is_one_at_light_and_zero_at_radius() {
        let w = Attenuation::Window { radius: 4.0 };
        assert_eq!(w.factor(0.0), 1.0);
        assert!((w.factor(2.0) - 0.75).abs() < 1e-7);
        assert_eq!(w.factor(4.0), 0.0);
        assert_eq!(w.factor(9.0), 0.0);
    }

    #[test]
    fn quadratic_attenuation_is_opengl_formula() {
        let q = Attenuation::Quadratic {
            constant: 1.0,
            linear: 0.5,
            quadratic: 0.25,
        };
        assert!((q.factor(2.0) - 1.0 / 3.0).abs() < 1e-7);
        assert!((Attenuation::InverseSquare.factor(2.0) - 0.25).abs() < 1e-7);
    }

    #[test]
    fn specular_is_zero_when_light_is_behind_surface() {
        let m = Material::default();
        let at = ShadePoint {
            p_world: Vec3::ZERO,
            normal: Vec3::Y,
            eye: Vec3::new(0.0, -1.0, 1.0),
        };
        // The eye sees the mirror direction of a light below the surface; still no highlight.
        let light = white_point(Vec3::new(0.0, -1.0, -1.0), Attenuation::None);
        let t = shade(&at, &m, Vec3::ZERO, &[light], SpecularModel::Phong);
        assert_eq!(t.specular, Vec3::ZERO);
        assert_eq!(t.diffuse, Vec3::ZERO);
    }

    #[test]
    fn specular_peaks_in_mirror_direction() {
        let m = Material {
            ks: 1.0,
            shininess: 50.0,
            ..Material::default()
        };
        let at = ShadePoint {
            p_world: Vec3::ZERO,
            normal: Vec3::Y,
            eye: Vec3::new(-1.0, 1.0, 0.0),
        };
        let light = white_point(Vec3::new(1.0, 1.0, 0.0), Attenuation::None);
        let t = shade(&at, &m, Vec3::ZERO, &[light], SpecularModel::Phong);
        assert!((t.specular - Vec3::ONE).length() < 1e-5);
    }

    #[test]
    fn shininess_zero_gives_one_without_nan() {
        let m = Material {
            ks: 1.0,
            shininess: 0.0,
            ..Material::default()
        };
        // L = (1,1,0)/√2 gives R = (−1,1,0)/√2; an eye along (1,1,0) makes V·R exactly 0.
        let at = ShadePoint {
            p_world: Vec3::ZERO,
            normal: Vec3::Y,
            eye: Vec3::new(1.0, 1.0, 0.0),
        };
        let light = white_point(Vec3::new(1.0, 1.0, 0.0), Attenuation::None);
        let t = shade(&at, &m, Vec3::ZERO, &[light], SpecularModel::Phong);
        assert!(t.specular.is_finite());
        assert!((t.specular - Vec3::ONE).length() < 1e-6);
    }

    #[test]
    fn spot_cone_is_smooth_between_angles() {
        let (ci, co) = (20f32.to_radians().cos(), 30f32.to_radians().cos());
        assert_eq!(spot_factor(1.0, ci, co), 1.0);
        assert_eq!(spot_factor(35f32.to_radians().cos(), ci, co), 0.0);
        let mid = spot_factor((ci + co) / 2.0, ci, co);
        assert!((mid - 0.5).abs() < 1e-6);
    }

    #[test]
    fn ambient_is_not_attenuated() {
        let m = Material::default();
        let at = ShadePoint {
            p_world: Vec3::ZERO,
            normal: Vec3::Y,
            eye: Vec3::Y,
        };
        let far = white_point(
            Vec3::new(0.0, 100.0, 0.0),
            Attenuation::Window { radius: 1.0 },
        );
        let t = shade(&at, &m, Vec3::splat(0.2), &[far], SpecularModel::Phong);
        assert_eq!(t.diffuse, Vec3::ZERO);
        assert!((t.ambient - 0.2 * m.color).length() < 1e-7);
    }
}
