//! NumPy arrays in and out: the checks that turn array-likes into mesh data (shape, dtype
//! kind, finite values, index range), each failure a `ValueError` naming the argument, and
//! the moves of Rust buffers into NumPy arrays without a copy.

use crate::errors::value_error;
use numpy::ndarray::{Array2, Array3};
use numpy::prelude::*;
use numpy::{PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArray};
use pyo3::prelude::*;

/// `obj` as a NumPy array of `rows × columns` (any number of rows), after checking its
/// dtype's kind is one of `kinds` (NumPy's letters: `f` float, `i` signed, `u` unsigned) and
/// converting it to `dtype`. `what` is the argument's name in messages.
fn rows_of<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    columns: usize,
    kinds: &[u8],
    dtype: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let array = numpy.call_method1("asarray", (obj,))?;
    let untyped = array
        .cast::<PyUntypedArray>()
        .map_err(|_| value_error(format!("{what} must be a NumPy array")))?;
    let shape = untyped.shape().to_vec();
    if shape.len() != 2 || shape[1] != columns {
        return Err(value_error(format!(
            "{what} must have shape (N, {columns}), got {}",
            shape_text(&shape)
        )));
    }
    let kind = untyped.dtype().kind();
    if !kinds.contains(&kind) {
        let expected = match kinds.contains(&b'f') {
            true => "a floating-point array (float32 is used as is)",
            false => "an integer array (int32 is used as is)",
        };
        let got = untyped.dtype().str()?.to_string();
        return Err(value_error(format!(
            "{what} must be {expected}, got dtype {got}"
        )));
    }
    array.call_method1("astype", (dtype,))
}

/// `(2, 3)` as Python writes a shape.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// An `(N, K)` array of finite floats (any float dtype; converted to float32) as rows.
pub fn float_rows<const K: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f32; K]>> {
    let array = rows_of(obj, what, K, b"f", "float32")?;
    let array: PyReadonlyArray2<'_, f32> = array.extract()?;
    let view = array.as_array();
    let mut out = Vec::with_capacity(view.nrows());
    for (row, values) in view.rows().into_iter().enumerate() {
        let mut item = [0.0f32; K];
        for (slot, &v) in item.iter_mut().zip(values.iter()) {
            if !v.is_finite() {
                return Err(value_error(format!(
                    "{what}[{row}] must be finite, got {v}"
                )));
            }
            *slot = v;
        }
        out.push(item);
    }
    Ok(out)
}

/// An `(M, 3)` integer array of vertex indices, each in `[0, vertex_count)`.
pub fn index_rows(
    obj: &Bound<'_, PyAny>,
    what: &str,
    vertex_count: usize,
) -> PyResult<Vec<[u32; 3]>> {
    let array = rows_of(obj, what, 3, b"iu", "int64")?;
    let array: PyReadonlyArray2<'_, i64> = array.extract()?;
    let view = array.as_array();
    let mut out = Vec::with_capacity(view.nrows());
    for (row, values) in view.rows().into_iter().enumerate() {
        let mut face = [0u32; 3];
        for (slot, &i) in face.iter_mut().zip(values.iter()) {
            if i < 0 || i as u64 >= vertex_count as u64 {
                return Err(value_error(format!(
                    "{what}[{row}] has index {i}, outside [0, {vertex_count}) (the vertices)"
                )));
            }
            *slot = i as u32;
        }
        out.push(face);
    }
    Ok(out)
}

/// A one-dimensional integer array (any integer dtype) as `i64` values.
pub fn int_list(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<i64>> {
    let numpy = obj.py().import("numpy")?;
    let array = numpy.call_method1("asarray", (obj,))?;
    let untyped = array
        .cast::<PyUntypedArray>()
        .map_err(|_| value_error(format!("{what} must be a NumPy array")))?;
    if untyped.ndim() != 1 {
        return Err(value_error(format!(
            "{what} must have shape (M,), got {}",
            shape_text(untyped.shape())
        )));
    }
    if !b"iu".contains(&untyped.dtype().kind()) {
        let got = untyped.dtype().str()?.to_string();
        return Err(value_error(format!(
            "{what} must be an integer array, got dtype {got}"
        )));
    }
    let array: PyReadonlyArray1<'_, i64> = array.call_method1("astype", ("int64",))?.extract()?;
    Ok(array.as_array().to_vec())
}

/// Rows of `K` values as an `(N, K)` array (one copy, into the array's own buffer).
pub fn rows_to_array<'py, T: numpy::Element + Copy, const K: usize>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [T; K]>,
) -> Bound<'py, PyArray2<T>> {
    let count = rows.len();
    let flat: Vec<T> = rows.flat_map(|r| r.into_iter()).collect();
    let array = Array2::from_shape_vec((count, K), flat).expect("count rows of K values");
    array.into_pyarray(py)
}

/// An image buffer, row-major from the top, as an `(height, width, channels)` array: the
/// buffer itself becomes the array's memory (no copy).
pub fn image_array<T: numpy::Element>(
    py: Python<'_>,
    pixels: Vec<T>,
    height: usize,
    width: usize,
    channels: usize,
) -> Bound<'_, PyArray3<T>> {
    Array3::from_shape_vec((height, width, channels), pixels)
        .expect("an image of height × width × channels values")
        .into_pyarray(py)
}

/// A one-value-per-pixel buffer as an `(height, width)` array (no copy).
pub fn plane_array<T: numpy::Element>(
    py: Python<'_>,
    values: Vec<T>,
    height: usize,
    width: usize,
) -> Bound<'_, PyArray2<T>> {
    Array2::from_shape_vec((height, width), values)
        .expect("an image of height × width values")
        .into_pyarray(py)
}
