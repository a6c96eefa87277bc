//! A mesh file's materials (SPEC §6) as Python dictionaries, their textures as NumPy images.

use crate::arrays::image_array;
use phong::mesh::{FileMaterial, NO_MATERIAL};
use phong::texture::TextureImage;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `{"name", "color", "ambient_color", "specular_color", "ka", "kd", "ks", "shininess",
/// "texture"}`: the material in the reflection model's terms (`ambient_color` None where it
/// follows the colour and texture; `texture` None or [`texture_dict`]).
pub fn material_dict<'py>(
    py: Python<'py>,
    material: &FileMaterial,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("name", &material.name)?;
    dict.set_item("color", material.color.to_array())?;
    dict.set_item(
        "ambient_color",
        material.ambient_color.map(|c| c.to_array()),
    )?;
    dict.set_item("specular_color", material.specular_color.to_array())?;
    dict.set_item("ka", material.ka)?;
    dict.set_item("kd", material.kd)?;
    dict.set_item("ks", material.ks)?;
    dict.set_item("shininess", material.shininess)?;
    let texture = match &material.texture {
        Some(t) => Some(texture_dict(py, &t.image)?),
        None => None,
    };
    dict.set_item("texture", texture)?;
    Ok(dict)
}

/// `{"source", "width", "height", "texels"}`: where the texture came from and its texels as an
/// `(height, width, 3)` uint8 array, row 0 at the top as images are shown (the library keeps
/// row 0 at v = 0, the bottom).
pub fn texture_dict<'py>(py: Python<'py>, image: &TextureImage) -> PyResult<Bound<'py, PyDict>> {
    let (w, h) = (image.width as usize, image.height as usize);
    let rows_top_first: Vec<u8> = (image.texels.chunks_exact(w))
        .rev()
        .flat_map(|row| row.iter().flatten().copied())
        .collect();
    let dict = PyDict::new(py);
    dict.set_item("source", &image.source)?;
    dict.set_item("width", w)?;
    dict.set_item("height", h)?;
    dict.set_item("texels", image_array(py, rows_top_first, h, w, 3))?;
    Ok(dict)
}

/// Each face's index into the materials, -1 for a face without one.
pub fn face_material_indices(face_materials: &[u32]) -> Vec<i32> {
    (face_materials.iter())
        .map(|&m| match m {
            NO_MATERIAL => -1,
            m => i32::try_from(m).unwrap_or(-1),
        })
        .collect()
}
