//! The built-in default scene: the lecture's shininess slide brought to life. Three spheres of
//! shininess 1, 5 and 50 side by side on a plane, lit by two coloured point lights with window
//! attenuation, each casting shadow-mapped shadows on the floor (SPEC §7). The floor fills the
//! whole frame, so every pixel is shaded.

use super::format::*;

impl Scene {
    /// The scene `phong render` draws with no arguments (`phong scene --default` prints it).
    pub fn default_scene() -> Scene {
        let sphere = |x: f64, shininess: f64| ObjectDef {
            primitive: Some(Primitive::Sphere),
            translate: [x, 1.0, 0.0],
            material: MaterialDef {
                color: Some([0.85, 0.25, 0.2]),
                ka: Some(0.6),
                kd: Some(0.8),
                ks: Some(0.7),
                shininess: Some(shininess),
                ..MaterialDef::default()
            },
            ..ObjectDef::default()
        };
        let floor = ObjectDef {
            primitive: Some(Primitive::Plane),
            resolution: Some(64),
            scale: Scale::Uniform(40.0),
            material: MaterialDef {
                color: Some([0.55, 0.55, 0.5]),
                ka: Some(0.5),
                kd: Some(0.9),
                ks: Some(0.1),
                shininess: Some(8.0),
                ..MaterialDef::default()
            },
            ..ObjectDef::default()
        };
        let light = |position: Triple, color: Triple, radius: f64| LightDef {
            kind: LightType::Point,
            position: Some(position),
            color,
            intensity: 1.0,
            attenuation: Some(AttenuationDef {
                model: AttenuationModel::Window,
                radius: Some(radius),
                ..AttenuationDef::default()
            }),
            ..LightDef::default()
        };
        Scene {
            render: RenderSettings {
                width: 960,
                height: 540,
                background: [0.02, 0.02, 0.03],
                samples: 4,
                shadows: crate::shadow::ShadowMode::Map,
                ..RenderSettings::default()
            },
            camera: CameraSettings {
                position: [0.0, 4.2, 7.0],
                target: [0.0, 0.6, 0.0],
                fov_y: 40.0,
                ..CameraSettings::default()
            },
            ambient: AmbientLight {
                color: [1.0, 1.0, 1.0],
                intensity: 0.15,
            },
            lights: vec![
                light([-3.5, 4.5, 4.0], [1.0, 0.85, 0.7], 14.0),
                light([4.0, 3.0, 3.0], [0.55, 0.7, 1.0], 11.0),
            ],
            objects: vec![
                sphere(-2.5, 1.0),
                sphere(0.0, 5.0),
                sphere(2.5, 50.0),
                floor,
            ],
            source: SourceText::default(),
        }
    }
}
