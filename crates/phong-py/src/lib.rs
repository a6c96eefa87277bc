//! `phong._phong`: the Rust half of the `phong` Python package (the Python half, with the
//! editable scene views, the `Image` array and the batch engines, is `python/phong/`).
//!
//! What lives here is what must be fast or exact: loading scenes and meshes through the
//! library, checking NumPy arrays into meshes, rendering with the GIL released, handing the
//! images back as NumPy arrays without copying them again, and PNG bytes made by the same
//! encoder `phong render` uses.

mod arrays;
mod errors;
mod materials;
mod mesh;
mod render;
mod scene;
mod simplify;
mod world_cache;

use pyo3::prelude::*;

/// The extension module; `phong/__init__.py` re-exports what users call.
#[pymodule]
fn _phong(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<mesh::PyMesh>()?;
    module.add_class::<scene::SceneCore>()?;
    module.add_function(wrap_pyfunction!(render::render, module)?)?;
    module.add_function(wrap_pyfunction!(render::render_png, module)?)?;
    module.add_function(wrap_pyfunction!(render::render_stats, module)?)?;
    module.add_function(wrap_pyfunction!(render::encode_png, module)?)?;
    module.add_function(wrap_pyfunction!(simplify::simplify, module)?)?;
    module.add("AOV_NAMES", render::aov_names())?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // What the benchmark checks before it times anything.
    let profile = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    module.add("BUILD_PROFILE", profile)?;
    Ok(())
}
