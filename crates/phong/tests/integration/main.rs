//! The library's integration tests, in one binary: closed-form lighting, rasterisation rules,
//! clipping, shading modes, determinism and golden images.

mod analytic;
mod common;
mod golden;
mod normals;
mod raster_rules;
mod reference;
mod scenes;
mod shading_modes;
mod shadow_maps;
mod shadows;
mod simplify_seams;
mod textures;
