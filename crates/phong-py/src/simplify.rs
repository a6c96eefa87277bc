//! `phong.simplify`: quadric edge collapse, as `phong simplify` (and a scene's `simplify`
//! key) performs it, with the GIL released.

use crate::errors::value_error;
use crate::mesh::PyMesh;
use phong::simplify::{SimplifyOptions, simplify as collapse};
use pyo3::prelude::*;

/// The triangle count to reach: from `ratio` (of the mesh's `before` triangles) or
/// `triangles`, with the CLI's messages.
fn target(ratio: Option<f64>, triangles: Option<usize>, before: usize) -> PyResult<usize> {
    match (ratio, triangles) {
        (Some(_), Some(_)) => Err(value_error("give ratio or triangles, not both")),
        (Some(r), None) if !(r > 0.0 && r <= 1.0) => {
            Err(value_error(format!("ratio must be in (0, 1], got {r}")))
        }
        (Some(r), None) => Ok(((before as f64 * r).round() as usize).max(1)),
        (None, Some(0)) => Err(value_error("triangles must be at least 1")),
        (None, Some(n)) => Ok(n),
        (None, None) => Err(value_error("give ratio or triangles")),
    }
}

/// simplify(mesh, ratio=None, *, triangles=None, max_error=None, lock_boundary=False) -> Mesh
///
/// Garland–Heckbert quadric edge collapse to `ratio` of the triangles (in (0, 1]) or to
/// `triangles`; stops early before a collapse whose error exceeds `max_error` × the
/// bounding-box diagonal; `lock_boundary` keeps open boundaries in place. Texture
/// coordinates and materials stay on their faces; the result has no normals (the renderer
/// smooths them). Deterministic: the same input gives the same mesh.
#[pyfunction]
#[pyo3(signature = (mesh, ratio=None, *, triangles=None, max_error=None, lock_boundary=false))]
pub fn simplify(
    py: Python<'_>,
    mesh: &PyMesh,
    ratio: Option<f64>,
    triangles: Option<usize>,
    max_error: Option<f32>,
    lock_boundary: bool,
) -> PyResult<PyMesh> {
    if let Some(e) = max_error.filter(|e| !(e.is_finite() && *e >= 0.0)) {
        return Err(value_error(format!(
            "max_error must be a finite number >= 0, got {e}"
        )));
    }
    let options = SimplifyOptions {
        target_triangles: target(ratio, triangles, mesh.mesh.indices.len())?,
        max_error,
        lock_boundary,
    };
    let result = py.detach(|| collapse(&mesh.mesh, &options));
    Ok(PyMesh::in_memory(result.mesh))
}
