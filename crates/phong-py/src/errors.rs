//! The library's errors as Python exceptions carrying the message the CLI prints (without its
//! `error: ` prefix): `FileNotFoundError` where a file named is not there, `ValueError` for
//! everything else that is wrong with the input.

use phong::{MeshError, SceneError};
use pyo3::PyErr;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// `FileNotFoundError` when `missing` (a file the failed operation needed is not there),
/// else `ValueError`; the message is the library's.
pub fn input_error(message: String, missing: bool) -> PyErr {
    match missing {
        true => PyFileNotFoundError::new_err(message),
        false => PyValueError::new_err(message),
    }
}

/// A scene file that could not be read or checked.
pub fn scene_load_error(error: &SceneError) -> PyErr {
    input_error(error.to_string(), !error.file.exists())
}

/// A mesh file that could not be read or saved.
pub fn mesh_error(error: &MeshError) -> PyErr {
    input_error(error.to_string(), !error.path.exists())
}
