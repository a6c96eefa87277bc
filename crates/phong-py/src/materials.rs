//! A mesh file's materials (SPEC §6) as Python dictionaries, their textures as NumPy images,
//! and back: the dictionaries `Mesh.materials` gives are what `Mesh(..., materials=...)` takes.

use crate::arrays::image_array;
use crate::errors::value_error;
use numpy::prelude::*;
use numpy::{PyReadonlyArray3, PyUntypedArray};
use phong::glam::Vec3;
use phong::mesh::{FileMaterial, NO_MATERIAL};
use phong::texture::{MAX_TEXTURE_PIXELS, MAX_TEXTURE_SIDE, TextureImage, TextureRef, Wrap};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The keys of a material dictionary.
const MATERIAL_KEYS: [&str; 9] = [
    "name",
    "color",
    "ambient_color",
    "specular_color",
    "ka",
    "kd",
    "ks",
    "shininess",
    "texture",
];

/// The keys of a texture dictionary (`width` and `height`, where given, must be the texels').
const TEXTURE_KEYS: [&str; 5] = ["source", "width", "height", "texels", "wrap"];

/// The names of the wrap modes, as glTF's samplers have them.
const WRAP_NAMES: [(&str, Wrap); 3] = [
    ("repeat", Wrap::Repeat),
    ("clamp_to_edge", Wrap::ClampToEdge),
    ("mirrored_repeat", Wrap::MirroredRepeat),
];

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
        Some(t) => Some(texture_dict(py, t)?),
        None => None,
    };
    dict.set_item("texture", texture)?;
    Ok(dict)
}

/// `{"source", "width", "height", "texels", "wrap"}`: where the texture came from, its texels
/// as an `(height, width, 3)` uint8 array, row 0 at the top as images are shown (the library
/// keeps row 0 at v = 0, the bottom), and its wrap of u and v (names of [`WRAP_NAMES`]).
pub fn texture_dict<'py>(py: Python<'py>, texture: &TextureRef) -> PyResult<Bound<'py, PyDict>> {
    let image = &texture.image;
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
    dict.set_item("wrap", texture.wrap.map(wrap_name))?;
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

/// The name of `wrap` in [`WRAP_NAMES`].
fn wrap_name(wrap: Wrap) -> &'static str {
    (WRAP_NAMES.iter())
        .find(|(_, w)| *w == wrap)
        .map_or("repeat", |(name, _)| name)
}

/// `materials[index]` as a [`FileMaterial`]: a dictionary with the keys of [`material_dict`]
/// (those it leaves out keep an MTL entry's defaults: white, `ka = kd = 1`, `ks = 0`,
/// shininess 32, no texture), each value checked: colours finite and ≥ 0 (as an MTL file's
/// may be), `ka`, `kd`, `ks` in [0, 1], shininess finite and ≥ 0.
pub fn material_from_dict(dict: &Bound<'_, PyAny>, index: usize) -> PyResult<FileMaterial> {
    let at = format!("materials[{index}]");
    let dict = dict
        .cast::<PyDict>()
        .map_err(|_| value_error(format!("{at} must be a dict")))?;
    check_keys(dict, &MATERIAL_KEYS, &at)?;
    let mut m = FileMaterial::mtl_default(&format!("material{index}"));
    if let Some(name) = present(dict, "name")? {
        m.name = name
            .extract()
            .map_err(|_| value_error(format!("{at}.name must be a str")))?;
    }
    let colour = |key: &str| -> PyResult<Option<Vec3>> {
        let Some(value) = present(dict, key)? else {
            return Ok(None);
        };
        let rgb: [f64; 3] = value
            .extract()
            .map_err(|_| value_error(format!("{at}.{key} must be three numbers, got {value}")))?;
        if let Some(v) = rgb.into_iter().find(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(value_error(format!(
                "{at}.{key} must be finite and >= 0, got {v}"
            )));
        }
        Ok(Some(Vec3::from_array(rgb.map(|v| v as f32))))
    };
    m.color = colour("color")?.unwrap_or(m.color);
    m.ambient_color = colour("ambient_color")?;
    m.specular_color = colour("specular_color")?.unwrap_or(m.specular_color);
    for (key, slot) in [("ka", &mut m.ka), ("kd", &mut m.kd), ("ks", &mut m.ks)] {
        if let Some(v) = number(dict, key, &at)? {
            *slot = unit_interval(v, &format!("{at}.{key}"))? as f32;
        }
    }
    if let Some(v) = number(dict, "shininess", &at)? {
        if !(v.is_finite() && v >= 0.0) {
            return Err(value_error(format!(
                "{at}.shininess must be finite and >= 0, got {v}"
            )));
        }
        m.shininess = v as f32;
    }
    if let Some(texture) = present(dict, "texture")? {
        m.texture = Some(texture_from_dict(&texture, &format!("{at}.texture"))?);
    }
    Ok(m)
}

/// A texture dictionary (see [`texture_dict`]; `texels` an `(H, W, 3)` uint8 array, row 0 at
/// the top; `wrap` two of [`WRAP_NAMES`], default repeat) as the texture of a material.
fn texture_from_dict(value: &Bound<'_, PyAny>, at: &str) -> PyResult<TextureRef> {
    let dict = value
        .cast::<PyDict>()
        .map_err(|_| value_error(format!("{at} must be a dict or None")))?;
    check_keys(dict, &TEXTURE_KEYS, at)?;
    let Some(texels) = present(dict, "texels")? else {
        return Err(value_error(format!("{at}.texels is missing")));
    };
    let untyped = texels
        .cast::<PyUntypedArray>()
        .map_err(|_| value_error(format!("{at}.texels must be a NumPy array")))?;
    let shape = untyped.shape().to_vec();
    let [h, w, 3] = shape[..] else {
        return Err(value_error(format!(
            "{at}.texels must have shape (H, W, 3), got {shape:?}"
        )));
    };
    if w == 0 || h == 0 || w > MAX_TEXTURE_SIDE as usize || h > MAX_TEXTURE_SIDE as usize {
        return Err(value_error(format!(
            "{at}.texels is {w} x {h}: each side must be in [1, {MAX_TEXTURE_SIDE}]"
        )));
    }
    if (w as u64) * (h as u64) > MAX_TEXTURE_PIXELS {
        return Err(value_error(format!(
            "{at}.texels is {w} x {h}: more than {MAX_TEXTURE_PIXELS} texels"
        )));
    }
    let array: PyReadonlyArray3<'_, u8> = texels.extract().map_err(|_| {
        value_error(format!(
            "{at}.texels must be a uint8 array, got dtype {}",
            untyped.dtype()
        ))
    })?;
    for (key, expected) in [("width", w), ("height", h)] {
        if let Some(v) = present(dict, key)? {
            if v.extract::<usize>().ok() != Some(expected) {
                return Err(value_error(format!(
                    "{at}.{key} is {v} but the texels' is {expected}"
                )));
            }
        }
    }
    let view = array.as_array();
    // The library keeps row 0 at v = 0, the bottom of the image.
    let texels: Vec<[u8; 3]> = (0..h)
        .rev()
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| [view[[y, x, 0]], view[[y, x, 1]], view[[y, x, 2]]])
        .collect();
    let source = match present(dict, "source")? {
        Some(s) => s
            .extract()
            .map_err(|_| value_error(format!("{at}.source must be a str")))?,
        None => "<in-memory texture>".to_string(),
    };
    let mut wrap = [Wrap::Repeat; 2];
    if let Some(given) = present(dict, "wrap")? {
        let names: [String; 2] = given
            .extract()
            .map_err(|_| value_error(format!("{at}.wrap must be two names (u, v), got {given}")))?;
        for (slot, name) in wrap.iter_mut().zip(&names) {
            *slot = (WRAP_NAMES.iter())
                .find(|(n, _)| n == name)
                .map(|(_, w)| *w)
                .ok_or_else(|| {
                    value_error(format!(
                        "{at}.wrap: unknown mode '{name}' (repeat, clamp_to_edge, mirrored_repeat)"
                    ))
                })?;
        }
    }
    let image = TextureImage {
        source,
        width: w as u32,
        height: h as u32,
        texels,
    };
    Ok(TextureRef {
        image: Arc::new(image),
        wrap,
    })
}

/// Each face's material index from `-1` (none) or an index into `count` materials.
pub fn face_materials_from(indices: &[i64], count: usize) -> PyResult<Vec<u32>> {
    (indices.iter().enumerate())
        .map(|(face, &i)| match i {
            -1 => Ok(NO_MATERIAL),
            i if i >= 0 && (i as u64) < count as u64 => Ok(i as u32),
            i => Err(value_error(format!(
                "face_materials[{face}] is {i}: must be -1 (none) or in [0, {count}) (the materials)"
            ))),
        })
        .collect()
}

/// Refuses a key of `dict` that is not one of `known`.
fn check_keys(dict: &Bound<'_, PyDict>, known: &[&str], at: &str) -> PyResult<()> {
    for key in dict.keys() {
        let name: String = key.str()?.extract()?;
        if !known.contains(&name.as_str()) {
            return Err(value_error(format!(
                "{at}: unknown key '{name}' (known: {})",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

/// `dict[key]` where it is there and not None.
fn present<'py>(dict: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
    Ok(dict.get_item(key)?.filter(|v| !v.is_none()))
}

/// `dict[key]` as a number, where present.
fn number(dict: &Bound<'_, PyDict>, key: &str, at: &str) -> PyResult<Option<f64>> {
    match present(dict, key)? {
        Some(v) => v
            .extract::<f64>()
            .map(Some)
            .map_err(|_| value_error(format!("{at}.{key} must be a number, got {v}"))),
        None => Ok(None),
    }
}

/// `v` if it is in [0, 1].
fn unit_interval(v: f64, what: &str) -> PyResult<f64> {
    match (0.0..=1.0).contains(&v) {
        true => Ok(v),
        false => Err(value_error(format!("{what} must be in [0, 1], got {v}"))),
    }
}
