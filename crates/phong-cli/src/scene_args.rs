//! The flags that choose what to render, shared by `phong render` and `phong bench`: a scene
//! file, the default scene or `--mesh`, and the overrides of its `[render]` settings.

use clap::{Args, ValueEnum};
use phong::scene::{MAX_IMAGE_SIDE, MeshCache, Scene, mesh_scene};
use phong::{Shading, ShadowFilter, ShadowMode, SpecularModel, World};
use std::path::{Path, PathBuf};

/// What to render and how.
#[derive(Args)]
pub struct SceneArgs {
    /// Scene file (TOML, or JSON by extension). Default: the built-in default scene.
    #[arg(value_name = "SCENE.toml", conflicts_with = "mesh")]
    pub scene: Option<PathBuf>,
    /// Render one mesh file (OBJ, PLY, STL, glTF) with an automatic camera and light rig instead.
    #[arg(long, value_name = "FILE")]
    pub mesh: Option<PathBuf>,
    // The integer flags take any integer (negative ones included) so that a value out of
    // range gets the scene key's own message rather than clap's.
    /// Image width in pixels [default: the scene's, 800 if unset].
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub width: Option<i64>,
    /// Image height in pixels [default: the scene's, 600 if unset].
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub height: Option<i64>,
    /// Where the model is evaluated [default: the scene's, phong if unset].
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,
    /// Specular lobe [default: the scene's, phong if unset].
    #[arg(long, value_enum)]
    pub specular: Option<SpecularArg>,
    /// Samples per pixel: 1, 4, 8 or 16 (multisampling) [default: the scene's; 4 for the
    /// default scene and --mesh, 1 for scene files that do not say].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub samples: Option<i64>,
    /// Shadows: none, map (depth maps from each light) or ray (exact) [default: the scene's;
    /// map for the default scene, none for scene files that do not say].
    #[arg(long, value_enum)]
    pub shadows: Option<ShadowsArg>,
    /// Shadow-map lookup: hard (one comparison) or pcf (filtered) [default: the scene's, pcf].
    #[arg(long, value_enum)]
    pub shadow_filter: Option<ShadowFilterArg>,
    /// Texels per side of each shadow map (and cube-map face), 16..=8192 [default: the
    /// scene's, 2048].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub shadow_map_size: Option<i64>,
    /// Worker threads [default: one per core]. The output is the same for any count.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub threads: Option<usize>,
}

/// `--shadows`.
#[derive(Clone, Copy, ValueEnum)]
pub enum ShadowsArg {
    None,
    Map,
    Ray,
}

/// `--shadow-filter`.
#[derive(Clone, Copy, ValueEnum)]
pub enum ShadowFilterArg {
    Hard,
    Pcf,
}

/// `--shading`.
#[derive(Clone, Copy, ValueEnum)]
pub enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

/// `--specular`.
#[derive(Clone, Copy, ValueEnum)]
pub enum SpecularArg {
    Phong,
    Blinn,
}

impl SceneArgs {
    /// Loads the scene, applies the overrides, checks everything and builds the world.
    pub fn world(&self) -> Result<World, String> {
        if self.threads == Some(0) {
            return Err("--threads: must be at least 1".into());
        }
        let (mut scene, dir, mut cache) = self.load_scene()?;
        self.apply_overrides(&mut scene)?;
        // Likely mistakes that still render.
        let name = self
            .scene
            .as_ref()
            .map_or_else(|| "the scene".to_string(), |p| p.display().to_string());
        if scene.lights.is_empty() {
            eprintln!("warning: {name} has no lights: only the ambient term lights the image");
        }
        if scene.objects.is_empty() {
            eprintln!("warning: {name} has no objects: the image is the background only");
        }
        let world = scene.to_world_cached(&dir, &mut cache);
        // The meshes' warnings (a missing MTL or texture, ignored MTL keywords), once each.
        for warning in cache.take_warnings() {
            eprintln!("{warning}");
        }
        world.map_err(|e| e.to_string())
    }

    /// The scene to render, its folder (for relative mesh paths) and meshes already loaded.
    fn load_scene(&self) -> Result<(Scene, PathBuf, MeshCache), String> {
        let mut cache = MeshCache::new();
        if let Some(path) = &self.mesh {
            let loaded = phong::mesh::load_mesh(path).map_err(|e| e.to_string())?;
            let info = phong::mesh::mesh_info(&loaded.mesh);
            let has_materials = !loaded.mesh.face_materials.is_empty();
            let (min, max) = (info.bounds_min, info.bounds_max);
            let scene = mesh_scene(&path.to_string_lossy(), min, max, has_materials);
            cache.warn(loaded.warnings);
            cache.insert(PathBuf::from(".").join(path), loaded.mesh);
            return Ok((scene, PathBuf::from("."), cache));
        }
        match &self.scene {
            Some(path) => {
                let scene = Scene::load(path).map_err(|e| e.to_string())?;
                let dir = path
                    .parent()
                    .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
                Ok((scene, dir, cache))
            }
            None => Ok((Scene::default_scene(), PathBuf::from("."), cache)),
        }
    }

    /// Applies the command-line overrides and checks the result like a scene file.
    fn apply_overrides(&self, scene: &mut Scene) -> Result<(), String> {
        let side = format!("must be in [1, {MAX_IMAGE_SIDE}]");
        if let Some(w) = self.width {
            scene.render.width = flag_u32("--width", w, &side)?;
        }
        if let Some(h) = self.height {
            scene.render.height = flag_u32("--height", h, &side)?;
        }
        if let Some(s) = self.shading {
            scene.render.shading = match s {
                ShadingArg::Flat => Shading::Flat,
                ShadingArg::Gouraud => Shading::Gouraud,
                ShadingArg::Phong => Shading::Phong,
            };
        }
        if let Some(n) = self.samples {
            scene.render.samples = flag_u32("--samples", n, "must be 1, 4, 8 or 16")?;
        }
        if let Some(s) = self.shadows {
            scene.render.shadows = match s {
                ShadowsArg::None => ShadowMode::None,
                ShadowsArg::Map => ShadowMode::Map,
                ShadowsArg::Ray => ShadowMode::Ray,
            };
        }
        if let Some(f) = self.shadow_filter {
            scene.render.shadow_filter = match f {
                ShadowFilterArg::Hard => ShadowFilter::Hard,
                ShadowFilterArg::Pcf => ShadowFilter::Pcf,
            };
        }
        if let Some(n) = self.shadow_map_size {
            scene.render.shadow_map_size =
                flag_u32("--shadow-map-size", n, "must be in [16, 8192]")?;
        }
        if let Some(s) = self.specular {
            scene.render.specular = match s {
                SpecularArg::Phong => SpecularModel::Phong,
                SpecularArg::Blinn => SpecularModel::Blinn,
            };
        }
        scene.validate().map_err(|bad| {
            let flag = bad.key.strip_prefix("render.").unwrap_or(&bad.key);
            format!("--{} {}", flag.replace('_', "-"), bad.problem)
        })
    }
}

/// The value `v` of integer flag `flag` as the `u32` its scene key holds; one that does not fit
/// is out of the key's range, `range` (checked again, with the same words, by the scene's
/// validation).
fn flag_u32(flag: &str, v: i64, range: &str) -> Result<u32, String> {
    u32::try_from(v).map_err(|_| format!("{flag} {range}, got {v}"))
}
