//! Range and consistency checks of a parsed scene. Each failure names the key path
//! (`lights[1].attenuation.radius`) and what was expected.

use super::format::*;
use crate::pipeline::samples::SAMPLE_COUNTS;
use crate::shadow::projection::WIDEST_SPOT_MAP;
use crate::shadow::settings::ShadowMode;
use std::fmt;

/// The largest image side accepted.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// One rule a scene breaks.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// The key path, e.g. `objects[0].material.ks`.
    pub key: String,
    /// What was expected and what was found, e.g. `must be in [0, 1], got 1.5`.
    pub problem: String,
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.key, self.problem)
    }
}

type Check = Result<(), Invalid>;

fn fail(key: &str, problem: String) -> Check {
    Err(Invalid {
        key: key.to_string(),
        problem,
    })
}

fn finite(key: &str, v: f64) -> Check {
    if v.is_finite() {
        Ok(())
    } else {
        fail(key, format!("must be a finite number, got {v}"))
    }
}

fn within(key: &str, v: f64, lo: f64, hi: f64) -> Check {
    finite(key, v)?;
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        fail(key, format!("must be in [{lo}, {hi}], got {v}"))
    }
}

fn positive(key: &str, v: f64) -> Check {
    finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be > 0, got {v}"))
    }
}

fn non_negative(key: &str, v: f64) -> Check {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be >= 0, got {v}"))
    }
}

fn vector(key: &str, v: Triple) -> Check {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        fail(key, format!("must have finite components, got {v:?}"))
    }
}

fn nonzero_vector(key: &str, v: Triple) -> Check {
    vector(key, v)?;
    if v.iter().any(|&c| c != 0.0) {
        Ok(())
    } else {
        fail(key, "must not be the zero vector".to_string())
    }
}

fn color(key: &str, v: Triple, max: f64) -> Check {
    for c in v {
        if !(c.is_finite() && (0.0..=max).contains(&c)) {
            let range = if max.is_finite() {
                format!("[0, {max}]")
            } else {
                ">= 0".to_string()
            };
            return fail(key, format!("must have components in {range}, got {v:?}"));
        }
    }
    Ok(())
}

fn absent<T>(key: &str, v: &Option<T>, why: &str) -> Check {
    match v {
        Some(_) => fail(key, format!("does not apply {why}")),
        None => Ok(()),
    }
}

/// The range of `render.shadow_map_size` (a cube map of the largest is 1.5 GiB of depth; the
/// frame's total is bounded by [`MAX_SHADOW_MAP_BYTES`]).
const MIN_SHADOW_MAP: u32 = 16;
const MAX_SHADOW_MAP: u32 = 8192;

impl Scene {
    /// Checks every value against its range and every key against its context.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.render.validate()?;
        self.camera.validate()?;
        color("ambient.color", self.ambient.color, f64::INFINITY)?;
        non_negative("ambient.intensity", self.ambient.intensity)?;
        for (i, light) in self.lights.iter().enumerate() {
            light.validate(&format!("lights[{i}]"))?;
        }
        for (i, object) in self.objects.iter().enumerate() {
            object.validate(&format!("objects[{i}]"))?;
        }
        self.check_shadow_map_memory()
    }

    /// Shadow maps (SPEC §7) whose texels could not all be held: each shadow-casting light
    /// needs one map of `shadow_map_size²` depths (a cube map, six, for a point light or a
    /// spot wider than 60°), and a scene whose maps could need more than
    /// [`MAX_SHADOW_MAP_BYTES`] is refused rather than left to exhaust memory.
    fn check_shadow_map_memory(&self) -> Check {
        if self.render.shadows != ShadowMode::Map {
            return Ok(());
        }
        let maps: u64 = (self.lights.iter())
            .filter(|l| l.shadows)
            .map(|l| match l.kind {
                LightType::Directional => 1,
                LightType::Spot if l.cone_angles().1 <= WIDEST_SPOT_MAP as f64 => 1,
                _ => 6,
            })
            .sum();
        let size = self.render.shadow_map_size as u64;
        let bytes = maps * size * size * 4;
        if bytes > MAX_SHADOW_MAP_BYTES {
            let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
            return fail(
                "render.shadow_map_size",
                format!(
                    "{maps} shadow maps of {size}² could need {:.1} GiB, more than the {:.0} GiB \
                     allowed: lower it or let fewer lights cast shadows",
                    gib(bytes),
                    gib(MAX_SHADOW_MAP_BYTES)
                ),
            );
        }
        Ok(())
    }
}

/// The most depth a frame's shadow maps may need (every tile drawn): 4 GiB.
const MAX_SHADOW_MAP_BYTES: u64 = 4 << 30;

impl RenderSettings {
    fn validate(&self) -> Check {
        for (key, v) in [("render.width", self.width), ("render.height", self.height)] {
            if v == 0 || v > MAX_IMAGE_SIDE {
                return fail(key, format!("must be in [1, {MAX_IMAGE_SIDE}], got {v}"));
            }
        }
        if !SAMPLE_COUNTS.contains(&self.samples) {
            return fail(
                "render.samples",
                format!("must be 1, 4, 8 or 16, got {}", self.samples),
            );
        }
        let size = self.shadow_map_size;
        if !(MIN_SHADOW_MAP..=MAX_SHADOW_MAP).contains(&size) {
            return fail(
                "render.shadow_map_size",
                format!("must be in [{MIN_SHADOW_MAP}, {MAX_SHADOW_MAP}], got {size}"),
            );
        }
        color("render.background", self.background, 1.0)
    }
}

impl CameraSettings {
    fn validate(&self) -> Check {
        vector("camera.position", self.position)?;
        vector("camera.target", self.target)?;
        nonzero_vector("camera.up", self.up)?;
        finite("camera.fov_y", self.fov_y)?;
        if !(self.fov_y > 0.0 && self.fov_y < 180.0) {
            return fail(
                "camera.fov_y",
                format!("must be in (0, 180), got {}", self.fov_y),
            );
        }
        positive("camera.near", self.near)?;
        finite("camera.far", self.far)?;
        if self.far <= self.near {
            return fail(
                "camera.far",
                format!("must be > camera.near ({}), got {}", self.near, self.far),
            );
        }
        let view = std::array::from_fn::<f64, 3, _>(|k| self.target[k] - self.position[k]);
        if view == [0.0; 3] {
            return fail(
                "camera.target",
                "must differ from camera.position".to_string(),
            );
        }
        let cross = [
            view[1] * self.up[2] - view[2] * self.up[1],
            view[2] * self.up[0] - view[0] * self.up[2],
            view[0] * self.up[1] - view[1] * self.up[0],
        ];
        if cross == [0.0; 3] {
            return fail(
                "camera.up",
                "must not be parallel to the view direction".to_string(),
            );
        }
        Ok(())
    }
}

impl LightDef {
    fn validate(&self, at: &str) -> Check {
        let key = |k: &str| format!("{at}.{k}");
        let kind = match self.kind {
            LightType::Point => "point",
            LightType::Directional => "directional",
            LightType::Spot => "spot",
        };
        let why = format!("to a {kind} light");
        color(&key("color"), self.color, f64::INFINITY)?;
        non_negative(&key("intensity"), self.intensity)?;
        if let Some(p) = self.position {
            vector(&key("position"), p)?;
        }
        if let Some(d) = self.direction {
            nonzero_vector(&key("direction"), d)?;
        }
        if self.kind == LightType::Directional {
            absent(&key("position"), &self.position, &why)?;
            absent(&key("attenuation"), &self.attenuation, &why)?;
        }
        if self.kind == LightType::Point {
            absent(&key("direction"), &self.direction, &why)?;
        }
        if self.kind != LightType::Spot {
            absent(&key("inner_angle"), &self.inner_angle, &why)?;
            absent(&key("outer_angle"), &self.outer_angle, &why)?;
        }
        let (inner, outer) = self.cone_angles();
        within(&key("inner_angle"), inner, 0.0, 180.0)?;
        within(&key("outer_angle"), outer, 0.0, 180.0)?;
        if self.kind == LightType::Spot && inner >= outer {
            return fail(
                &key("inner_angle"),
                format!("must be < outer_angle ({outer}), got {inner}"),
            );
        }
        match &self.attenuation {
            Some(a) => a.validate(&key("attenuation")),
            None => Ok(()),
        }
    }

    /// Spot half-angles in degrees, defaults applied.
    pub fn cone_angles(&self) -> (f64, f64) {
        (
            self.inner_angle.unwrap_or(20.0),
            self.outer_angle.unwrap_or(30.0),
        )
    }
}

impl AttenuationDef {
    fn validate(&self, at: &str) -> Check {
        let key = |k: &str| format!("{at}.{k}");
        let model = match self.model {
            AttenuationModel::Window => "window",
            AttenuationModel::InverseSquare => "inverse_square",
            AttenuationModel::Quadratic => "quadratic",
            AttenuationModel::None => "none",
        };
        let why = format!("to the '{model}' model");
        if self.model != AttenuationModel::Window {
            absent(&key("radius"), &self.radius, &why)?;
        }
        if self.model != AttenuationModel::Quadratic {
            absent(&key("constant"), &self.constant, &why)?;
            absent(&key("linear"), &self.linear, &why)?;
            absent(&key("quadratic"), &self.quadratic, &why)?;
        }
        if let Some(r) = self.radius {
            positive(&key("radius"), r)?;
        }
        let (kc, kl, kq) = self.coefficients();
        non_negative(&key("constant"), kc)?;
        non_negative(&key("linear"), kl)?;
        non_negative(&key("quadratic"), kq)?;
        if self.model == AttenuationModel::Quadratic && kc + kl + kq == 0.0 {
            return fail(at, "needs constant, linear or quadratic > 0".to_string());
        }
        Ok(())
    }

    /// `(kc, kl, kq)` with OpenGL's defaults (1, 0, 0).
    pub fn coefficients(&self) -> (f64, f64, f64) {
        (
            self.constant.unwrap_or(1.0),
            self.linear.unwrap_or(0.0),
            self.quadratic.unwrap_or(0.0),
        )
    }
}

impl ObjectDef {
    fn validate(&self, at: &str) -> Check {
        let key = |k: &str| format!("{at}.{k}");
        match (&self.mesh, &self.primitive) {
            (Some(_), Some(_)) => {
                return fail(at, "sets both mesh and primitive: choose one".into());
            }
            (None, None) => return fail(at, "needs a mesh or a primitive".into()),
            (Some(m), None) if m.is_empty() => {
                return fail(&key("mesh"), "must not be empty".into());
            }
            _ => {}
        }
        if let Some(r) = self.resolution {
            if self.primitive.is_none() || self.primitive == Some(Primitive::Cube) {
                return fail(
                    &key("resolution"),
                    "applies to sphere, torus and plane only".into(),
                );
            }
            let lo = if self.primitive == Some(Primitive::Plane) {
                1
            } else {
                3
            };
            if !(lo..=4096).contains(&r) {
                return fail(
                    &key("resolution"),
                    format!("must be in [{lo}, 4096], got {r}"),
                );
            }
        }
        vector(&key("translate"), self.translate)?;
        vector(&key("rotate"), self.rotate)?;
        let scale = match self.scale {
            Scale::Uniform(s) => [s; 3],
            Scale::PerAxis(s) => s,
        };
        vector(&key("scale"), scale)?;
        if scale.contains(&0.0) {
            return fail(
                &key("scale"),
                format!("must not be 0 on any axis, got {scale:?}"),
            );
        }
        if let Some(a) = self.crease_angle {
            within(&key("crease_angle"), a, 0.0, 180.0)?;
        }
        match self.simplify {
            Some(SimplifyDef::Ratio(r)) if !(r > 0.0 && r <= 1.0) => {
                return fail(&key("simplify"), format!("must be in (0, 1], got {r}"));
            }
            Some(SimplifyDef::Target { triangles: 0 }) => {
                return fail(
                    &key("simplify.triangles"),
                    "must be at least 1, got 0".into(),
                );
            }
            _ => {}
        }
        self.material.validate(&key("material"))
    }
}

impl MaterialDef {
    fn validate(&self, at: &str) -> Check {
        let key = |k: &str| format!("{at}.{k}");
        if let Some(c) = self.color {
            color(&key("color"), c, 1.0)?;
        }
        for (name, value) in [("ka", self.ka), ("kd", self.kd), ("ks", self.ks)] {
            if let Some(v) = value {
                within(&key(name), v, 0.0, 1.0)?;
            }
        }
        if let Some(v) = self.shininess {
            non_negative(&key("shininess"), v)?;
        }
        if self.texture.as_deref().is_some_and(|t| t.trim().is_empty()) {
            return fail(
                &key("texture"),
                "must name an image file or be \"none\"".into(),
            );
        }
        if let Some(c) = self.ambient_color {
            color(&key("ambient_color"), c, 1.0)?;
        }
        if let Some(c) = self.specular_color {
            color(&key("specular_color"), c, 1.0)?;
        }
        Ok(())
    }
}
