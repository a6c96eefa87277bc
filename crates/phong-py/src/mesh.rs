//! `phong.Mesh`: a triangle mesh, from a file (OBJ, PLY, STL, glTF, GLB, with its materials)
//! or from NumPy arrays, with its data as arrays.

use crate::arrays::{float_rows, index_rows, int_list, rows_to_array};
use crate::errors::{input_error, mesh_error, value_error};
use crate::materials::{
    face_material_indices, face_materials_from, material_dict, material_from_dict,
};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use phong::glam::{Vec2, Vec3};
use phong::mesh::{FileMaterial, load_mesh, mesh_info, save_mesh};
use pyo3::exceptions::{PyImportError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// A triangle mesh (immutable: operations such as `phong.simplify` return a new one).
#[pyclass(module = "phong._phong", name = "Mesh", frozen)]
pub struct PyMesh {
    /// The geometry and the file's materials.
    pub mesh: Arc<phong::Mesh>,
    /// The file it was loaded from, if it was (pickling a mesh with file materials reloads it).
    pub source: Option<PathBuf>,
    /// This process's number for the mesh: a scene names an in-memory mesh by it.
    pub id: u64,
}

/// The next [`PyMesh::id`].
static NEXT_MESH_ID: AtomicU64 = AtomicU64::new(0);

impl PyMesh {
    /// A mesh loaded from `source`, or made in memory.
    pub fn new_from(mesh: Arc<phong::Mesh>, source: Option<PathBuf>) -> PyMesh {
        PyMesh {
            mesh,
            source,
            id: NEXT_MESH_ID.fetch_add(1, Ordering::Relaxed),
        }
    }

    /// A mesh not loaded from a file.
    pub fn in_memory(mesh: phong::Mesh) -> PyMesh {
        PyMesh::new_from(Arc::new(mesh), None)
    }

    /// The name a scene object's `mesh` key holds to draw this mesh (it names no file).
    pub fn scene_name(&self) -> String {
        format!("<in-memory mesh {}>", self.id)
    }
}

#[pymethods]
impl PyMesh {
    /// Mesh(vertices, faces, normals=None, uvs=None, materials=None, face_materials=None)
    ///
    /// `vertices`: (N, 3) floats; `faces`: (M, 3) integer indices into the vertices,
    /// counter-clockwise seen from the front; `normals`: (N, 3) floats, one per vertex (None:
    /// smoothed by the renderer, creased at 60°); `uvs`: (N, 2) texture coordinates. float32
    /// and int32 arrays are used as they are; other float and integer dtypes are converted.
    /// `materials`: the mesh's own materials, dicts as `Mesh.materials` gives them (keys left
    /// out keep an MTL entry's defaults; a texture's `texels` an (H, W, 3) uint8 array, row 0
    /// at the top, its `wrap` two of repeat, clamp_to_edge, mirrored_repeat); `face_materials`:
    /// (M,) integers, each face's index into them or -1 for none (may be left out with one
    /// material: every face has it). Raises ValueError for a wrong shape or dtype, a NaN or
    /// infinite value, an index outside the vertices or the materials, an unknown material
    /// key or a value out of range.
    #[new]
    #[pyo3(signature = (vertices, faces, normals=None, uvs=None, materials=None, face_materials=None))]
    fn new(
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        normals: Option<&Bound<'_, PyAny>>,
        uvs: Option<&Bound<'_, PyAny>>,
        materials: Option<&Bound<'_, PyAny>>,
        face_materials: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyMesh> {
        let positions: Vec<Vec3> = float_rows::<3>(vertices, "vertices")?
            .into_iter()
            .map(Vec3::from_array)
            .collect();
        let indices = index_rows(faces, "faces", positions.len())?;
        let normals: Vec<Vec3> = match normals {
            Some(n) => float_rows::<3>(n, "normals")?
                .into_iter()
                .map(Vec3::from_array)
                .collect(),
            None => Vec::new(),
        };
        let uvs: Vec<Vec2> = match uvs {
            Some(t) => float_rows::<2>(t, "uvs")?
                .into_iter()
                .map(Vec2::from_array)
                .collect(),
            None => Vec::new(),
        };
        for (name, len) in [("normals", normals.len()), ("uvs", uvs.len())] {
            if len != 0 && len != positions.len() {
                return Err(value_error(format!(
                    "{name} must have one row per vertex ({}), got {len}",
                    positions.len()
                )));
            }
        }
        let materials: Vec<FileMaterial> = match materials {
            Some(list) => (list.try_iter()?.enumerate())
                .map(|(i, m)| material_from_dict(&m?, i))
                .collect::<PyResult<_>>()?,
            None => Vec::new(),
        };
        let face_materials = match face_materials {
            Some(given) => {
                let given = int_list(given, "face_materials")?;
                if given.len() != indices.len() {
                    return Err(value_error(format!(
                        "face_materials must have one entry per face ({}), got {}",
                        indices.len(),
                        given.len()
                    )));
                }
                face_materials_from(&given, materials.len())?
            }
            None if materials.is_empty() => Vec::new(),
            None if materials.len() == 1 => vec![0; indices.len()],
            None => {
                return Err(value_error(
                    "face_materials is needed with more than one material (each face's index)",
                ));
            }
        };
        Ok(PyMesh::in_memory(phong::Mesh {
            positions,
            normals,
            indices,
            uvs,
            materials,
            face_materials,
        }))
    }

    /// The mesh a pickle holds: [`PyMesh::new`]'s arguments and the file it was loaded from.
    #[staticmethod]
    #[pyo3(signature = (vertices, faces, normals, uvs, materials, face_materials, source))]
    fn _unpickle(
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        normals: Option<&Bound<'_, PyAny>>,
        uvs: Option<&Bound<'_, PyAny>>,
        materials: Option<&Bound<'_, PyAny>>,
        face_materials: Option<&Bound<'_, PyAny>>,
        source: Option<PathBuf>,
    ) -> PyResult<PyMesh> {
        let mesh = PyMesh::new(vertices, faces, normals, uvs, materials, face_materials)?;
        Ok(PyMesh::new_from(mesh.mesh, source))
    }

    /// Mesh.load(path) -> Mesh
    ///
    /// Reads an OBJ (with its MTL), PLY, STL, glTF or GLB file, as `phong render --mesh` does.
    /// Raises FileNotFoundError or ValueError with the CLI's message (file and line). The
    /// loader's warnings (a missing MTL or texture) are Python warnings.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyMesh> {
        let loaded = py.detach(|| load_mesh(&path)).map_err(|e| mesh_error(&e))?;
        crate::errors::warn_all(py, &loaded.warnings)?;
        Ok(PyMesh::new_from(Arc::new(loaded.mesh), Some(path)))
    }

    /// Mesh.from_trimesh(mesh) -> Mesh
    ///
    /// A `trimesh.Trimesh`'s vertices and faces (and its texture coordinates, when its visual
    /// has one per vertex). Its normals are not taken: the renderer smooths them as for a file
    /// without normals. Needs trimesh installed.
    #[staticmethod]
    fn from_trimesh(py: Python<'_>, mesh: &Bound<'_, PyAny>) -> PyResult<PyMesh> {
        let trimesh = py.import("trimesh").map_err(|_| {
            PyImportError::new_err("Mesh.from_trimesh needs trimesh: pip install trimesh")
        })?;
        if !mesh.is_instance(&trimesh.getattr("Trimesh")?)? {
            return Err(PyTypeError::new_err(format!(
                "Mesh.from_trimesh takes a trimesh.Trimesh, got {} (a trimesh.Scene: use scene.to_geometry())",
                mesh.get_type().name()?
            )));
        }
        let vertices = mesh.getattr("vertices")?;
        let faces = mesh.getattr("faces")?;
        let uv = mesh.getattr("visual")?.getattr("uv").ok();
        let vertex_count: usize = vertices.len()?;
        let uv = uv.filter(|uv| !uv.is_none() && uv.len().ok() == Some(vertex_count));
        PyMesh::new(&vertices, &faces, None, uv.as_ref(), None, None)
    }

    /// (N, 3) float32 vertex positions (a copy).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        rows_to_array(py, self.mesh.positions.iter().map(|p| p.to_array()))
    }

    /// (M, 3) int32 triangles, indices into the vertices (a copy).
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        let too_large = |_| value_error("the mesh has more vertices than int32 indices reach");
        let faces: Vec<[i32; 3]> = (self.mesh.indices.iter())
            .map(|f| {
                Ok([
                    i32::try_from(f[0]).map_err(too_large)?,
                    i32::try_from(f[1]).map_err(too_large)?,
                    i32::try_from(f[2]).map_err(too_large)?,
                ])
            })
            .collect::<PyResult<_>>()?;
        Ok(rows_to_array(py, faces.into_iter()))
    }

    /// (N, 3) float32 vertex normals, or None when the mesh has none (a copy).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f32>>> {
        (!self.mesh.normals.is_empty())
            .then(|| rows_to_array(py, self.mesh.normals.iter().map(|n| n.to_array())))
    }

    /// (N, 2) float32 texture coordinates ((0, 0) at the image's bottom-left), or None.
    #[getter]
    fn uvs<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f32>>> {
        (!self.mesh.uvs.is_empty())
            .then(|| rows_to_array(py, self.mesh.uvs.iter().map(|t| t.to_array())))
    }

    /// The file's materials (MTL entries, glTF materials) in the file's order, each a dict:
    /// name, color, ambient_color (None: follows the colour), specular_color, ka, kd, ks,
    /// shininess, texture (None, or source, width, height and texels as an (H, W, 3) uint8
    /// array, row 0 at the top).
    #[getter]
    fn materials<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        (self.mesh.materials.iter())
            .map(|m| material_dict(py, m))
            .collect()
    }

    /// (M,) int32: each face's index into `materials`, -1 for a face without one; None when no
    /// face has one.
    #[getter]
    fn face_materials<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i32>>> {
        (!self.mesh.face_materials.is_empty())
            .then(|| face_material_indices(&self.mesh.face_materials).into_pyarray(py))
    }

    /// The file the mesh was loaded from, or None.
    #[getter]
    fn source(&self) -> Option<PathBuf> {
        self.source.clone()
    }

    /// Number of vertices.
    #[getter]
    fn vertex_count(&self) -> usize {
        self.mesh.positions.len()
    }

    /// Number of triangles.
    #[getter]
    fn triangle_count(&self) -> usize {
        self.mesh.indices.len()
    }

    /// What `phong info` prints: vertices, triangles, bounds, closed, manifold, degenerate
    /// triangles, seam vertices.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let info = mesh_info(&self.mesh);
        let dict = PyDict::new(py);
        dict.set_item("vertices", info.vertices)?;
        dict.set_item("triangles", info.triangles)?;
        dict.set_item("bounds_min", info.bounds_min.to_array())?;
        dict.set_item("bounds_max", info.bounds_max.to_array())?;
        dict.set_item("closed", info.closed)?;
        dict.set_item("manifold", info.manifold)?;
        dict.set_item("degenerate_triangles", info.degenerate_triangles)?;
        dict.set_item("seam_vertices", info.seam_vertices)?;
        Ok(dict)
    }

    /// Writes the mesh in the format its extension names (as `phong convert` does), atomically.
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| save_mesh(&path, &self.mesh)).map_err(|e| {
            let folder_missing = e
                .path
                .parent()
                .is_some_and(|d| !d.as_os_str().is_empty() && !d.exists());
            input_error(e.to_string(), folder_missing)
        })
    }

    /// Pickled by value, materials and textures included: its arrays, its material
    /// dictionaries and the file it came from (which need not exist where it is unpickled).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let materials = (!this.mesh.materials.is_empty())
            .then(|| this.materials(py))
            .transpose()?;
        let args = (
            this.vertices(py),
            this.faces(py)?,
            this.normals(py),
            this.uvs(py),
            materials,
            this.face_materials(py),
            this.source.clone(),
        );
        (slf.get_type().getattr("_unpickle")?, args).into_pyobject(py)
    }

    fn __repr__(&self) -> String {
        let from = match &self.source {
            Some(path) => format!(" from {}", path.display()),
            None => String::new(),
        };
        format!(
            "<phong.Mesh: {} vertices, {} triangles{from}>",
            self.mesh.positions.len(),
            self.mesh.indices.len()
        )
    }
}
