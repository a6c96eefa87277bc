//! The scene's shadow settings (SPEC §7): `render.shadows`, `shadow_map_size`, `shadow_filter`.

use serde::{Deserialize, Serialize};

/// `render.shadows`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadowMode {
    /// The local model of the lecture: nothing is obstructed.
    #[default]
    None,
    /// Depth maps rendered from each light.
    Map,
    /// Exact: a ray per point and light.
    Ray,
}

/// `render.shadow_filter`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadowFilter {
    /// One comparison per lookup.
    Hard,
    /// A fixed kernel of comparisons (percentage-closer filtering).
    #[default]
    Pcf,
}

/// The frame's shadow settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShadowSettings {
    /// How visibility is computed.
    pub mode: ShadowMode,
    /// Texels per side of each map (and of each cube-map face).
    pub map_size: u32,
    /// The maps' lookup.
    pub filter: ShadowFilter,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            mode: ShadowMode::None,
            map_size: 2048,
            filter: ShadowFilter::Pcf,
        }
    }
}
