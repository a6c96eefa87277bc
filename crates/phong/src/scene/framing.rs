//! A scene for a bare mesh (`phong render --mesh FILE`): a camera that frames the mesh's
//! bounding sphere and a three-point light rig scaled to it.

use super::format::*;
use glam::Vec3;

/// A scene showing the mesh file `mesh` (as written into the scene) whose bounds are
/// `min..max`: the camera looks at the bounding sphere's centre from the front, a little above
/// and to the right, at the distance where the sphere fills the vertical field of view; a warm
/// key light, a cool fill light and a rim light with window attenuation. The object takes the
/// rig's grey material unless the file `has_materials` of its own.
pub fn mesh_scene(mesh: &str, min: Vec3, max: Vec3, has_materials: bool) -> Scene {
    let centre = (min + max) * 0.5;
    let radius = ((max - min).length() * 0.5).max(1e-6);
    let fov_y = 40.0f32;
    let distance = radius / (fov_y.to_radians() * 0.5).sin() * 1.05;
    let eye = centre + Vec3::new(0.35, 0.3, 1.0).normalize() * distance;
    let at = |offset: Vec3| -> Triple {
        let p = centre + offset * radius;
        [p.x as f64, p.y as f64, p.z as f64]
    };
    let t = |v: Vec3| -> Triple { [v.x as f64, v.y as f64, v.z as f64] };
    let light = |offset: Vec3, color: Triple, intensity: f64| LightDef {
        position: Some(at(offset)),
        color,
        intensity,
        attenuation: Some(AttenuationDef {
            model: AttenuationModel::Window,
            radius: Some(radius as f64 * 10.0),
            ..AttenuationDef::default()
        }),
        ..LightDef::default()
    };
    Scene {
        render: RenderSettings {
            samples: 4,
            ..RenderSettings::default()
        },
        camera: CameraSettings {
            position: t(eye),
            target: t(centre),
            up: [0.0, 1.0, 0.0],
            fov_y: fov_y as f64,
            near: ((distance - radius) * 0.5).max(distance * 1e-3) as f64,
            far: (distance + radius * 2.0) as f64,
        },
        ambient: AmbientLight {
            color: [1.0; 3],
            intensity: 0.15,
        },
        lights: vec![
            light(Vec3::new(-2.5, 3.0, 3.0), [1.0, 0.92, 0.8], 1.0),
            light(Vec3::new(3.0, 1.0, 2.0), [0.6, 0.7, 0.9], 0.5),
            light(Vec3::new(0.0, 2.0, -3.5), [0.9, 0.9, 1.0], 0.6),
        ],
        objects: vec![ObjectDef {
            mesh: Some(mesh.to_string()),
            // The rig's material where the file has none of its own (SPEC §6); a file's
            // materials are drawn as they are.
            material: match has_materials {
                true => MaterialDef::default(),
                false => MaterialDef {
                    color: Some([0.75, 0.75, 0.72]),
                    ka: Some(0.4),
                    kd: Some(0.9),
                    ks: Some(0.4),
                    shininess: Some(32.0),
                    ..MaterialDef::default()
                },
            },
            ..ObjectDef::default()
        }],
        source: SourceText::default(),
    }
}
