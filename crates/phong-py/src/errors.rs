//! What the library reports, as Python reports it: errors as exceptions carrying the message
//! the CLI prints (without its `error: ` prefix), `FileNotFoundError` where a file named is not
//! there and `ValueError` for everything else that is wrong with the input; warnings (a missing
//! MTL file, a scene without lights) as `UserWarning`s.

use phong::{MeshError, SceneError};
use pyo3::exceptions::{PyFileNotFoundError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use std::ffi::CString;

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

/// A mesh file that could not be read.
pub fn mesh_error(error: &MeshError) -> PyErr {
    input_error(error.to_string(), !error.path.exists())
}

/// Says each of `warnings` as a Python `UserWarning` (what the CLI prints to standard error).
pub fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<PyUserWarning>();
    for warning in warnings {
        let text = warning.strip_prefix("warning: ").unwrap_or(warning);
        let message = CString::new(text.replace('\0', " ")).expect("NULs replaced");
        PyErr::warn(py, &category, &message, 2)?;
    }
    Ok(())
}
