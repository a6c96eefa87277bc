//! The last world a family of scenes built, and the frames that can reuse it.
//!
//! Building a world can cost more than drawing it for a large mesh (every object's vertices
//! transformed, its normals smoothed; figures in bench/results/python-*.md), and a turntable or
//! a sweep of the image size changes nothing of it but the view.
//! So the family keeps its last world with the scene that built it: the same scene reuses it,
//! and a scene that differs only in the camera, the image size or the sample count reuses it
//! with those three set as the world builder sets them (`Scene::to_world`: `World::new`'s
//! viewport and camera, `Samples::standard`).

use phong::scene::Scene;
use phong::{Samples, Viewport, World};
use std::sync::Arc;

/// A world and the scene that it is the world of.
pub struct BuiltWorld {
    scene: Scene,
    world: Arc<World>,
}

/// `scene` with the keys a view change may change set to those of `like`.
fn with_view_of(scene: &Scene, like: &Scene) -> Scene {
    let mut out = scene.clone();
    out.camera = like.camera.clone();
    out.render.width = like.render.width;
    out.render.height = like.render.height;
    out.render.samples = like.render.samples;
    out
}

impl BuiltWorld {
    /// Keeps `world`, built from `scene`.
    pub fn new(scene: &Scene, world: Arc<World>) -> BuiltWorld {
        BuiltWorld {
            scene: scene.clone(),
            world,
        }
    }

    /// The world of `scene` if it is this one's, or this one's with another view; `None` when
    /// anything else differs. (`scene` is checked: its sample count is a standard one.)
    pub fn reuse(&mut self, scene: &Scene) -> Option<Arc<World>> {
        if self.scene == *scene {
            return Some(self.world.clone());
        }
        if with_view_of(&self.scene, scene) != *scene {
            return None;
        }
        let samples = Samples::standard(scene.render.samples)?;
        // Copied only while an earlier frame still draws the old one.
        let world = Arc::make_mut(&mut self.world);
        world.camera = scene.camera.to_camera();
        world.viewport = Viewport {
            width: scene.render.width,
            height: scene.render.height,
        };
        world.samples = samples;
        self.scene = scene.clone();
        Some(self.world.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn built_default() -> (Scene, BuiltWorld) {
        let scene = Scene::default_scene();
        let world = scene
            .to_world(Path::new("."))
            .expect("the default scene builds");
        let built = BuiltWorld::new(&scene, Arc::new(world));
        (scene, built)
    }

    #[test]
    fn a_changed_view_gives_the_world_the_builder_gives() {
        let (scene, mut built) = built_default();
        let mut moved = scene.clone();
        moved.camera.position = [1.0, 2.5, 3.0];
        moved.camera.fov_y = 20.0;
        moved.camera.near = 0.5;
        moved.render.width = 33;
        moved.render.height = 17;
        moved.render.samples = 8;
        let reused = built.reuse(&moved).expect("only the view changed");
        let fresh = moved.to_world(Path::new(".")).expect("builds");
        assert_eq!(*reused, fresh);
        // And back to the first view.
        let back = built.reuse(&scene).expect("only the view changed");
        assert_eq!(*back, scene.to_world(Path::new(".")).expect("builds"));
    }

    #[test]
    fn the_same_scene_reuses_the_same_world() {
        let (scene, mut built) = built_default();
        let first = built.reuse(&scene).expect("same scene");
        let second = built.reuse(&scene).expect("same scene");
        assert!(Arc::ptr_eq(&first, &second));
    }

    #[test]
    fn any_other_change_builds_anew() {
        let (scene, mut built) = built_default();
        let mut lit = scene.clone();
        lit.lights[0].intensity = 0.5;
        assert!(built.reuse(&lit).is_none());
        let mut moved_object = scene.clone();
        moved_object.objects[0].translate = [0.0, 1.0, 0.0];
        assert!(built.reuse(&moved_object).is_none());
        let mut flat = scene.clone();
        flat.render.shading = phong::Shading::Flat;
        assert!(built.reuse(&flat).is_none());
    }
}
