//! The reflection model of [`super::phong`], evaluated for [`LANES`] points at once.
//!
//! Same equations, restated over arrays of lanes so the compiler can keep every lane in a SIMD
//! register: per light, the incident direction and `f_att` (× the spot cone), `max(L·n, 0)` and
//! the specular lobe, masked to 0 where `L·n ≤ 0` instead of branching. Two rearrangements that
//! only change rounding: the lights' sums are taken before the material's `kd·Cd` and `ks·Cs`
//! multiply them, and point lights with window attenuation (the common case) get a loop without
//! a branch per light that reaches `L·n` and the lobe from the offset to the light. The
//! specular power is [`super::pow`]'s. A test checks the whole kernel against `phong::shade`.

use super::lanes::{LANES, Lane, Lane3};
use super::phong::{Attenuation, Light, LightKind, Material, SpecularModel, Terms};
use super::pow::{shared_int_shininess, spec_power};
use glam::Vec3;

/// The per-material constants of the model, folded once per frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FoldedMaterial {
    /// The whole ambient term `Ia·ka·Ca`.
    pub ambient: Vec3,
    /// `kd·Cd`.
    pub kd_cd: Vec3,
    /// `ks·Cs`.
    pub ks_cs: Vec3,
    /// The specular exponent.
    pub shininess: f32,
}

impl FoldedMaterial {
    /// Folds `material` under the ambient light `ambient` (`Ia`).
    pub fn new(material: &Material, ambient: Vec3) -> Self {
        FoldedMaterial {
            ambient: ambient * material.ka * material.ambient_color,
            kd_cd: material.kd * material.color,
            ks_cs: material.ks * material.specular_color,
            shininess: material.shininess,
        }
    }
}

/// The lanes' materials, gathered lane by lane.
#[derive(Clone, Copy, Debug, Default)]
pub struct MaterialLanes {
    /// `kd·Cd` per lane.
    pub kd_cd: Lane3,
    /// `ks·Cs` per lane.
    pub ks_cs: Lane3,
    /// Shininess per lane.
    pub shininess: Lane,
}

impl MaterialLanes {
    /// Puts `m` into lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, m: &FoldedMaterial) {
        for c in 0..3 {
            self.kd_cd[c][i] = m.kd_cd[c];
            self.ks_cs[c][i] = m.ks_cs[c];
        }
        self.shininess[i] = m.shininess;
    }
}

/// The diffuse and specular sums per lane (the ambient term is per material, not per light).
#[derive(Clone, Copy, Debug, Default)]
pub struct LitLanes {
    /// `Σ Ip·f_att·kd·Cd·max(L·n, 0)`.
    pub diffuse: Lane3,
    /// `Σ Ip·f_att·ks·Cs·spec`.
    pub specular: Lane3,
}

/// A light with its constants folded for the kernel.
#[derive(Clone, Copy, Debug)]
struct FoldedLight {
    kind: LightKind,
    radiance: Vec3,
}

/// A point light with window attenuation, folded for the kernel's fast path.
#[derive(Clone, Copy, Debug)]
struct WindowPoint {
    position: Vec3,
    /// `1/r²`.
    inv_r2: f32,
    radiance: Vec3,
}

/// Everything the kernel needs besides the points: lights, eye, specular model.
#[derive(Clone, Debug)]
pub struct LightingCtx {
    lights: Vec<FoldedLight>,
    /// The same lights when every one is a point light with window attenuation (the common
    /// case, which gets a kernel without a branch per light).
    window_points: Option<Vec<WindowPoint>>,
    eye: Vec3,
    specular: SpecularModel,
}

impl LightingCtx {
    /// The frame's lighting.
    pub fn new(lights: &[Light], eye: Vec3, specular: SpecularModel) -> Self {
        let window_points = lights
            .iter()
            .map(|l| match l.kind {
                LightKind::Point {
                    position,
                    attenuation: Attenuation::Window { radius },
                } => Some(WindowPoint {
                    position,
                    inv_r2: 1.0 / (radius * radius),
                    radiance: l.radiance,
                }),
                _ => None,
            })
            .collect();
        LightingCtx {
            lights: lights
                .iter()
                .map(|l| FoldedLight {
                    kind: l.kind,
                    radiance: l.radiance,
                })
                .collect(),
            window_points,
            eye,
            specular,
        }
    }
}

/// `f_att(d)` per lane, from `d` and `d²`.
#[inline(always)]
fn attenuation_lanes(a: Attenuation, d: &Lane, d2: &Lane) -> Lane {
    // One loop per model, so each is a straight run of lane operations.
    let mut out = [1.0; LANES];
    match a {
        Attenuation::Window { radius } => {
            // (d/r)² as d²·(1/r²): no division or square root per lane.
            let inv_r2 = 1.0 / (radius * radius);
            for i in 0..LANES {
                out[i] = (1.0 - d2[i] * inv_r2).max(0.0);
            }
        }
        Attenuation::InverseSquare => {
            for i in 0..LANES {
                out[i] = 1.0 / d2[i];
            }
        }
        Attenuation::Quadratic {
            constant,
            linear,
            quadratic,
        } => {
            for i in 0..LANES {
                out[i] = 1.0 / (constant + linear * d[i] + quadratic * d2[i]);
            }
        }
        Attenuation::None => {}
    }
    out
}

/// The unit direction to the light and `f_att` × cone per lane (`incident` in `phong.rs`).
#[inline(always)]
fn incident_lanes(kind: &LightKind, p: &Lane3) -> (Lane3, Lane) {
    let (position, attenuation, cone) = match *kind {
        LightKind::Directional { direction } => {
            let l = [-direction.x, -direction.y, -direction.z].map(|c| [c; LANES]);
            return (l, [1.0; LANES]);
        }
        LightKind::Point {
            position,
            attenuation,
        } => (position, attenuation, None),
        LightKind::Spot {
            position,
            direction,
            cos_inner,
            cos_outer,
            attenuation,
        } => (
            position,
            attenuation,
            Some((direction, cos_inner, cos_outer)),
        ),
    };
    let mut l = [[0.0; LANES]; 3];
    let mut d = [0.0; LANES];
    let mut d2 = [0.0; LANES];
    for i in 0..LANES {
        let o = [
            position.x - p[0][i],
            position.y - p[1][i],
            position.z - p[2][i],
        ];
        d2[i] = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
        d[i] = d2[i].sqrt();
        let inv = if d[i] > 0.0 { 1.0 / d[i] } else { 0.0 };
        for c in 0..3 {
            l[c][i] = o[c] * inv;
        }
    }
    let mut f = attenuation_lanes(attenuation, &d, &d2);
    if let Some((dir, cos_inner, cos_outer)) = cone {
        for i in 0..LANES {
            let cos_t = -(l[0][i] * dir.x + l[1][i] * dir.y + l[2][i] * dir.z);
            f[i] *= super::phong::spot_factor(cos_t, cos_inner, cos_outer);
        }
    }
    (l, f)
}

/// The unit vectors from the points `p` to the eye.
#[inline(always)]
fn to_eye_lanes(eye: Vec3, p: &Lane3) -> Lane3 {
    let mut v = [[0.0; LANES]; 3];
    for i in 0..LANES {
        let o = [eye.x - p[0][i], eye.y - p[1][i], eye.z - p[2][i]];
        let len = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
        let inv = if len > 0.0 { 1.0 / len } else { 0.0 };
        for c in 0..3 {
            v[c][i] = o[c] * inv;
        }
    }
    v
}

/// `V·R` (Phong) or `n·H` (Blinn) per lane, before clamping.
#[inline(always)]
fn lobe_lanes(model: SpecularModel, n: &Lane3, l: &Lane3, v: &Lane3, n_dot_l: &Lane) -> Lane {
    let mut lobe = [0.0; LANES];
    match model {
        SpecularModel::Phong => {
            for i in 0..LANES {
                let r = [0, 1, 2].map(|c| 2.0 * n_dot_l[i] * n[c][i] - l[c][i]);
                lobe[i] = r[0] * v[0][i] + r[1] * v[1][i] + r[2] * v[2][i];
            }
        }
        SpecularModel::Blinn => {
            for i in 0..LANES {
                let h = [0, 1, 2].map(|c| l[c][i] + v[c][i]);
                let len = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
                let inv = if len > 0.0 { 1.0 / len } else { 0.0 };
                lobe[i] = (n[0][i] * h[0] + n[1][i] * h[1] + n[2][i] * h[2]) * inv;
            }
        }
    }
    lobe
}

/// The lights' sums per lane, before the material's colours multiply them.
#[derive(Clone, Copy, Debug, Default)]
struct LightSums {
    /// `Σ Ip·f_att·max(L·n, 0)`.
    diffuse: Lane3,
    /// `Σ Ip·f_att·spec`.
    specular: Lane3,
}

/// Adds one light of radiance `e`: `w` is `f_att` where the light reaches (0 elsewhere),
/// `n_dot_l` is `max(L·n, 0)` and `base` the clamped lobe, raised to the shininess here.
#[inline(always)]
fn add_light(
    sums: &mut LightSums,
    e: Vec3,
    [w, n_dot_l, base]: [&Lane; 3],
    int_shininess: Option<u32>,
    shininess: &Lane,
) {
    let spec = spec_power(base, int_shininess, shininess);
    let mut dw = [0.0; LANES];
    let mut sw = [0.0; LANES];
    for i in 0..LANES {
        dw[i] = w[i] * n_dot_l[i];
        sw[i] = w[i] * spec[i];
    }
    for c in 0..3 {
        let e = e[c];
        for i in 0..LANES {
            sums.diffuse[c][i] += e * dw[i];
            sums.specular[c][i] += e * sw[i];
        }
    }
}

/// Point lights with window attenuation. `L·n` and the lobe come from the offset `o` to the
/// light without forming `L`: `L·n = (o·n)/|o|` and `L·V = (o·V)/|o|`; Phong's
/// `V·R = 2(L·n)(n·V) − L·V` (`R = 2(L·n)n − L`), Blinn's `n·H = (L·n + n·V)/|L + V|` with
/// `|L + V|² = 2 + 2·L·V`.
#[inline(always)]
fn window_points<const BLINN: bool>(
    lights: &[WindowPoint],
    Surface { p, n, v }: Surface,
    m: &MaterialLanes,
    int_shininess: Option<u32>,
    visibility: Option<&[Lane]>,
    sums: &mut LightSums,
) {
    let mut n_dot_v = [0.0; LANES];
    for i in 0..LANES {
        n_dot_v[i] = n[0][i] * v[0][i] + n[1][i] * v[1][i] + n[2][i] * v[2][i];
    }
    for (li, light) in lights.iter().enumerate() {
        let pos = light.position;
        let mut w = [0.0; LANES];
        let mut n_dot_l = [0.0; LANES];
        let mut base = [0.0; LANES];
        for i in 0..LANES {
            let o = [pos.x - p[0][i], pos.y - p[1][i], pos.z - p[2][i]];
            let d2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
            let d = d2.sqrt();
            let inv = if d > 0.0 { 1.0 / d } else { 0.0 };
            let on = o[0] * n[0][i] + o[1] * n[1][i] + o[2] * n[2][i];
            let ov = o[0] * v[0][i] + o[1] * v[1][i] + o[2] * v[2][i];
            let ndl = on * inv;
            let ldv = ov * inv;
            let lobe = if BLINN {
                let h2 = (2.0 + 2.0 * ldv).max(0.0);
                let h = h2.sqrt();
                if h > 0.0 { (ndl + n_dot_v[i]) / h } else { 0.0 }
            } else {
                2.0 * ndl * n_dot_v[i] - ldv
            };
            let att = (1.0 - d2 * light.inv_r2).max(0.0);
            let lit = (ndl > 0.0) & (att > 0.0);
            w[i] = if lit { att } else { 0.0 };
            n_dot_l[i] = ndl.max(0.0);
            base[i] = lobe.max(0.0);
        }
        if let Some(seen) = visibility {
            see(&mut w, &seen[li]);
        }
        let lanes = [&w, &n_dot_l, &base];
        add_light(sums, light.radiance, lanes, int_shininess, &m.shininess);
    }
}

/// Any lights, any lobe.
#[inline(always)]
fn any_lights(
    ctx: &LightingCtx,
    Surface { p, n, v }: Surface,
    m: &MaterialLanes,
    int_shininess: Option<u32>,
    visibility: Option<&[Lane]>,
    sums: &mut LightSums,
) {
    for (li, light) in ctx.lights.iter().enumerate() {
        let (l, f_att) = incident_lanes(&light.kind, p);
        let mut n_dot_l = [0.0; LANES];
        for i in 0..LANES {
            n_dot_l[i] = n[0][i] * l[0][i] + n[1][i] * l[1][i] + n[2][i] * l[2][i];
        }
        let lobe = lobe_lanes(ctx.specular, n, &l, v, &n_dot_l);
        let mut w = [0.0; LANES];
        let mut base = [0.0; LANES];
        for i in 0..LANES {
            // `&`, not `&&`: a lane mask, not a branch per lane.
            let lit = (n_dot_l[i] > 0.0) & (f_att[i] > 0.0) & (f_att[i] < f32::INFINITY);
            w[i] = if lit { f_att[i] } else { 0.0 };
            n_dot_l[i] = n_dot_l[i].max(0.0);
            base[i] = lobe[i].max(0.0);
        }
        if let Some(seen) = visibility {
            see(&mut w, &seen[li]);
        }
        let lanes = [&w, &n_dot_l, &base];
        add_light(sums, light.radiance, lanes, int_shininess, &m.shininess);
    }
}

/// The points being lit: positions, unit normals, unit vectors to the eye.
#[derive(Clone, Copy)]
struct Surface<'a> {
    p: &'a Lane3,
    n: &'a Lane3,
    v: &'a Lane3,
}

/// A light's weights `w` times its visibility per lane (SPEC §7; `f_att · 1 = f_att`).
#[inline(always)]
fn see(w: &mut Lane, seen: &Lane) {
    for i in 0..LANES {
        w[i] *= seen[i];
    }
}

/// The lights' sums by the loop that fits the frame's lights.
#[inline(always)]
fn sum_lights(
    ctx: &LightingCtx,
    surface: Surface,
    m: &MaterialLanes,
    int_shininess: Option<u32>,
    visibility: Option<&[Lane]>,
    sums: &mut LightSums,
) {
    match (&ctx.window_points, ctx.specular) {
        (Some(lights), SpecularModel::Phong) => {
            window_points::<false>(lights, surface, m, int_shininess, visibility, sums)
        }
        (Some(lights), SpecularModel::Blinn) => {
            window_points::<true>(lights, surface, m, int_shininess, visibility, sums)
        }
        _ => any_lights(ctx, surface, m, int_shininess, visibility, sums),
    }
}

/// Diffuse and specular sums for the points `p` with unit normals `n` and materials `m`; with
/// `visibility`, light i's share in lane k is scaled by `visibility[i][k]`.
#[inline(always)]
pub fn light_lanes(
    ctx: &LightingCtx,
    p: &Lane3,
    n: &Lane3,
    m: &MaterialLanes,
    visibility: Option<&[Lane]>,
) -> LitLanes {
    let v = to_eye_lanes(ctx.eye, p);
    let int_shininess = shared_int_shininess(&m.shininess);
    let surface = Surface { p, n, v: &v };
    let mut sums = LightSums::default();
    // Two copies of the light loops: without shadows the visibility test folds away.
    match visibility {
        None => sum_lights(ctx, surface, m, int_shininess, None, &mut sums),
        Some(seen) => sum_lights(ctx, surface, m, int_shininess, Some(seen), &mut sums),
    }
    let mut out = LitLanes::default();
    for c in 0..3 {
        for i in 0..LANES {
            out.diffuse[c][i] = sums.diffuse[c][i] * m.kd_cd[c][i];
            out.specular[c][i] = sums.specular[c][i] * m.ks_cs[c][i];
        }
    }
    out
}

/// The full [`Terms`] of lane `i`.
#[inline(always)]
pub fn lane_terms(lit: &LitLanes, i: usize, ambient: Vec3) -> Terms {
    Terms {
        ambient,
        diffuse: Vec3::new(lit.diffuse[0][i], lit.diffuse[1][i], lit.diffuse[2][i]),
        specular: Vec3::new(lit.specular[0][i], lit.specular[1][i], lit.specular[2][i]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::test_support::lcg;
    use crate::shading::phong::{ShadePoint, shade};

    #[test]
    fn kernel_matches_reference_model() {
        let mut seed = 7u64;
        let mut r = || lcg(&mut seed) * 2.0 - 1.0;
        let att = [
            Attenuation::Window { radius: 4.0 },
            Attenuation::InverseSquare,
            Attenuation::Quadratic {
                constant: 0.5,
                linear: 0.3,
                quadratic: 0.2,
            },
            Attenuation::None,
        ];
        let mut lights: Vec<Light> = att
            .iter()
            .map(|&attenuation| Light {
                kind: LightKind::Point {
                    position: Vec3::new(r() * 3.0, r() * 3.0, 2.0),
                    attenuation,
                },
                radiance: Vec3::new(0.9, 0.7, 0.5),
            })
            .collect();
        lights.push(Light {
            kind: LightKind::Directional {
                direction: Vec3::new(0.2, -1.0, -0.3).normalize(),
            },
            radiance: Vec3::splat(0.4),
        });
        lights.push(Light {
            kind: LightKind::Spot {
                position: Vec3::new(0.0, 0.0, 3.0),
                direction: Vec3::NEG_Z,
                cos_inner: 0.95,
                cos_outer: 0.8,
                attenuation: Attenuation::Window { radius: 10.0 },
            },
            radiance: Vec3::ONE,
        });
        // Point lights with window attenuation only: the kernel's fast path.
        let windows: Vec<Light> = (0..4)
            .map(|k| Light {
                kind: LightKind::Point {
                    position: Vec3::new(r() * 3.0, r() * 3.0, 1.0 + k as f32 * 0.5),
                    attenuation: Attenuation::Window {
                        radius: 2.0 + k as f32,
                    },
                },
                radiance: Vec3::new(0.9, 0.7, 0.5) * (k + 1) as f32 * 0.3,
            })
            .collect();
        let eye = Vec3::new(0.3, 0.5, 4.0);
        let sets = [(lights, false), (windows, true)];
        for (model, (lights, fast)) in [SpecularModel::Phong, SpecularModel::Blinn]
            .into_iter()
            .flat_map(|m| sets.iter().map(move |set| (m, set)))
        {
            let ctx = LightingCtx::new(lights, eye, model);
            assert_eq!(ctx.window_points.is_some(), *fast);
            for case in 0..96 {
                // Every third case an integer shininess (the repeated-squaring path).
                let shininess = (r() + 1.0) * 60.0;
                let material = Material {
                    shininess: if case % 3 == 0 {
                        (shininess / 2.0).ceil()
                    } else {
                        shininess
                    },
                    ..Material::default()
                };
                let folded = FoldedMaterial::new(&material, Vec3::splat(0.2));
                let (mut p, mut n, mut m) = (
                    [[0.0; LANES]; 3],
                    [[0.0; LANES]; 3],
                    MaterialLanes::default(),
                );
                let mut points = Vec::new();
                for i in 0..LANES {
                    let pi = Vec3::new(r(), r(), r() * 0.2);
                    let ni = Vec3::new(r() * 0.5, r() * 0.5, 1.0).normalize();
                    for c in 0..3 {
                        p[c][i] = pi[c];
                        n[c][i] = ni[c];
                    }
                    m.set(i, &folded);
                    points.push((pi, ni));
                }
                let lit = light_lanes(&ctx, &p, &n, &m, None);
                for (i, &(pi, ni)) in points.iter().enumerate() {
                    let want = shade(
                        &ShadePoint {
                            p_world: pi,
                            normal: ni,
                            eye,
                        },
                        &material,
                        Vec3::splat(0.2),
                        lights,
                        model,
                    );
                    let got = lane_terms(&lit, i, folded.ambient);
                    assert!((got.ambient - want.ambient).abs().max_element() < 1e-6);
                    assert!(
                        (got.diffuse - want.diffuse).abs().max_element() < 1e-5,
                        "{got:?} vs {want:?}"
                    );
                    assert!(
                        (got.specular - want.specular).abs().max_element() < 1e-5,
                        "{got:?} vs {want:?}"
                    );
                }
            }
        }
    }
}
