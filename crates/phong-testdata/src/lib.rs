//! The one place that finds the large shared test meshes (`bunny.ply`, `bunny_1m.ply`,
//! `spot/`, …), which are too large for the repository.
//!
//! They are read from `$PHONG_MESHES`, or else from the first `shared/meshes` folder found
//! walking up from this crate. Tests that need them are `#[ignore = "needs the shared
//! meshes"]`; `scripts/test.sh` runs them (`--ignored`) wherever [`shared_meshes_dir`] finds
//! the folder, and says how many it ran.

use std::path::{Path, PathBuf};

/// The shared meshes folder, if there is one.
pub fn shared_meshes_dir() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os("PHONG_MESHES").map(PathBuf::from) {
        return dir.is_dir().then_some(dir);
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|a| a.join("shared").join("meshes"))
        .find(|d| d.is_dir())
}

/// The shared meshes folder; panics, saying how to provide it, when there is none (a test that
/// needs the meshes fails rather than passes without them).
pub fn shared_meshes() -> PathBuf {
    shared_meshes_dir().unwrap_or_else(|| {
        panic!(
            "the shared meshes folder was not found: set PHONG_MESHES to it, or put it at \
             shared/meshes above the checkout"
        )
    })
}

/// The path of the shared mesh file `name` (e.g. `bunny.ply`), which must exist.
pub fn shared_mesh(name: &str) -> PathBuf {
    let path = shared_meshes().join(name);
    assert!(
        path.exists(),
        "{}: the shared mesh is missing",
        path.display()
    );
    path
}
