//! What the benchmarks share.

use std::path::{Path, PathBuf};

/// `$PHONG_MESHES`, else the first `shared/meshes` above this crate.
pub fn shared_meshes_dir() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os("PHONG_MESHES").map(PathBuf::from) {
        return dir.is_dir().then_some(dir);
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|a| a.join("shared").join("meshes"))
        .find(|d| d.is_dir())
}
