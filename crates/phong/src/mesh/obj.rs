//! Wavefront OBJ reading (through `tobj`) and writing, with MTL material hints.
//!
//! Before the text is handed to `tobj`, a light pass checks what `tobj` cannot report with a
//! line number (or would trip over): numbers on `v`/`vt`/`vn` lines, finite coordinates, and
//! face indices (zero, out of range, relative indices before the first element).
//!
//! # Material mapping (MTL → [`MaterialHint`])
//!
//! Only the first material that a face uses is read:
//! * `Kd r g b` → `kd = max(r, g, b)` and `color = [r, g, b] / kd`; when `kd` is 0 the colour
//!   is `None` (white is assumed) and `kd = Some(0.0)`.
//! * `Ka` → `ka` / `ambient_color`, the same way.
//! * `Ks` → `ks` / `specular_color`, the same way.
//! * `Ns` → `shininess`.
//! * `d` → `opacity`; without `d`, `Tr t` gives `opacity = 1 - t`.
//!
//! A missing or unreadable MTL file is not an error (the material is `None`); a malformed one
//! is, reported against the MTL file and line.

use std::cell::RefCell;
use std::fmt::Write as _;
use std::path::Path;

use glam::Vec3;

use super::text::{check_utf8, shorten};
use super::{Failure, LoadedMesh, MaterialHint, Mesh, Parsed, Source};

/// The three kinds of OBJ elements that faces refer to.
const KINDS: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// Parses an OBJ file; MTL libraries are read from `source.dir` when there is one.
pub(crate) fn load(bytes: &[u8], source: Source<'_>) -> Parsed<LoadedMesh> {
    let text = check_utf8(bytes)?;
    prevalidate(text)?;
    let mtl_failure = RefCell::new(None);
    // The struct update covers fields that optional `tobj` features add.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let loader = |p: &Path| load_mtl(p, source.dir, &mtl_failure);
    let (models, materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options, loader)
        .map_err(|e| Failure::msg(format!("invalid OBJ: {e}")))?;
    if let Some(failure) = mtl_failure.into_inner() {
        return Err(failure);
    }
    let mesh = merge(&models)?;
    let used = models.iter().find_map(|m| m.mesh.material_id);
    let material = match (used, materials) {
        (Some(id), Ok(materials)) => materials.get(id).map(hint_from_mtl),
        _ => None,
    };
    Ok(LoadedMesh { mesh, material })
}

/// Checks numbers and face indices line by line (see the module docs).
fn prevalidate(text: &str) -> Parsed<()> {
    let mut counts = [0usize; 3];
    // Largest positive index per kind, with its line: checked against the final counts.
    let mut largest = [(0usize, 0usize); 3];
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let mut words = line.split_whitespace();
        let kind = match words.next() {
            Some("v") => check_vertex(words, counts[0], n).map(|()| 0)?,
            Some("vt") => check_numbers(words, 2, "vt", n).map(|_| 1)?,
            Some("vn") => check_normal(words, counts[2], n).map(|()| 2)?,
            Some(kw @ ("f" | "l")) => {
                check_face(words, kw, &counts, &mut largest, n)?;
                continue;
            }
            _ => continue,
        };
        counts[kind] += 1;
    }
    for k in 0..3 {
        let (index, line) = largest[k];
        if index > counts[k] {
            return Err(Failure::at(
                line,
                format!(
                    "{} index {index} is out of range: the file has only {} {} entries",
                    KINDS[k], counts[k], KINDS[k]
                ),
            ));
        }
    }
    Ok(())
}

/// Parses `n` numbers after keyword `kw` (more may follow).
fn check_numbers<'a>(
    words: impl Iterator<Item = &'a str>,
    n: usize,
    kw: &str,
    line: usize,
) -> Parsed<Vec<f32>> {
    let values: Vec<f32> = words
        .take(n)
        .map(|w| {
            w.parse::<f32>().map_err(|_| {
                Failure::at(
                    line,
                    format!("expected a number after '{kw}', found '{}'", shorten(w)),
                )
            })
        })
        .collect::<Parsed<_>>()?;
    if values.len() < n {
        return Err(Failure::at(
            line,
            format!("'{kw}' needs {n} numbers, found {}", values.len()),
        ));
    }
    Ok(values)
}

/// A `v x y z [w | r g b]` line; `index` is the 0-based number of this vertex.
fn check_vertex<'a>(words: impl Iterator<Item = &'a str>, index: usize, line: usize) -> Parsed<()> {
    let words: Vec<&str> = words.collect();
    let values = check_numbers(words.iter().copied(), words.len().max(3), "v", line)?;
    if !values[..3].iter().all(|c| c.is_finite()) {
        return Err(Failure::at(
            line,
            format!(
                "vertex {index} has a non-finite coordinate ({})",
                words[..3].join(" ")
            ),
        ));
    }
    match values.len() {
        3 | 6 => Ok(()),
        4 if values[3] != 0.0 => Ok(()),
        4 => Err(Failure::at(
            line,
            format!("vertex {index} has weight w = 0"),
        )),
        n => Err(Failure::at(
            line,
            format!("'v' takes 3, 4 or 6 numbers, found {n}"),
        )),
    }
}

/// A `vn x y z` line; `index` is the 0-based number of this normal.
fn check_normal<'a>(words: impl Iterator<Item = &'a str>, index: usize, line: usize) -> Parsed<()> {
    let values = check_numbers(words, 3, "vn", line)?;
    if values.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(Failure::at(line, format!("normal {index} is not finite")))
    }
}

/// The indices of an `f` (or `l`) line, against the counts seen so far.
fn check_face<'a>(
    words: impl Iterator<Item = &'a str>,
    kw: &str,
    counts: &[usize; 3],
    largest: &mut [(usize, usize); 3],
    line: usize,
) -> Parsed<()> {
    let mut corners = 0;
    for word in words {
        corners += 1;
        let parts: Vec<&str> = word.split('/').collect();
        if parts.len() > 3 || parts[0].is_empty() {
            return Err(Failure::at(
                line,
                format!("invalid face vertex '{}'", shorten(word)),
            ));
        }
        for (k, part) in parts.iter().enumerate().filter(|(_, p)| !p.is_empty()) {
            let index = check_index(part, k, counts[k], line)?;
            if index > largest[k].0 {
                largest[k] = (index, line);
            }
        }
    }
    if corners == 0 {
        return Err(Failure::at(line, format!("'{kw}' without vertices")));
    }
    Ok(())
}

/// One face index of kind `k`; returns the positive index (0 for a valid relative one).
fn check_index(part: &str, k: usize, count: usize, line: usize) -> Parsed<usize> {
    let value: isize = part.parse().map_err(|_| {
        Failure::at(
            line,
            format!("invalid {} index '{}'", KINDS[k], shorten(part)),
        )
    })?;
    match value {
        0 => Err(Failure::at(
            line,
            format!("{} index 0 is invalid (OBJ indices start at 1)", KINDS[k]),
        )),
        v if v < 0 && v.unsigned_abs() > count => Err(Failure::at(
            line,
            format!(
                "relative {} index {v} is out of range: only {count} {}s precede it",
                KINDS[k], KINDS[k]
            ),
        )),
        v if v < 0 => Ok(0),
        v => Ok(v.unsigned_abs()),
    }
}

/// All models in one mesh, indices offset; normals kept only if every vertex has one.
fn merge(models: &[tobj::Model]) -> Parsed<Mesh> {
    let with_normals = models
        .iter()
        .all(|m| m.mesh.normals.len() == m.mesh.positions.len());
    let mut mesh = Mesh::default();
    for model in models {
        let base = u32::try_from(mesh.positions.len())
            .map_err(|_| Failure::msg("too many vertices for 32-bit indices"))?;
        let to_vec3 = |c: &[f32]| Vec3::new(c[0], c[1], c[2]);
        mesh.positions
            .extend(model.mesh.positions.chunks_exact(3).map(to_vec3));
        if with_normals {
            mesh.normals
                .extend(model.mesh.normals.chunks_exact(3).map(to_vec3));
        }
        let tri = |c: &[u32]| [c[0] + base, c[1] + base, c[2] + base];
        mesh.indices
            .extend(model.mesh.indices.chunks_exact(3).map(tri));
    }
    Ok(mesh)
}

/// Loads MTL library `name` from `dir` for `tobj`; malformed libraries are recorded in `failure`.
fn load_mtl(
    name: &Path,
    dir: Option<&Path>,
    failure: &RefCell<Option<Failure>>,
) -> tobj::MTLLoadResult {
    let path = dir.ok_or(tobj::LoadError::OpenFileFailed)?.join(name);
    // A missing or unreadable library only means: no material.
    let bytes = std::fs::read(&path).map_err(|_| tobj::LoadError::OpenFileFailed)?;
    let parsed = check_mtl(&bytes).and_then(|text| {
        tobj::load_mtl_buf(&mut text.as_bytes())
            .map_err(|e| Failure::msg(format!("invalid MTL: {e}")))
    });
    parsed.map_err(|mut f| {
        f.path = Some(path);
        failure.borrow_mut().get_or_insert(f);
        tobj::LoadError::MaterialParseError
    })
}

/// Checks the numbers of an MTL library (`tobj` panics on short colour lines).
fn check_mtl(bytes: &[u8]) -> Parsed<&str> {
    let text = check_utf8(bytes)?;
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some(kw @ ("Ka" | "Kd" | "Ks" | "Ke")) => {
                check_numbers(words, 3, kw, i + 1).map(drop)?
            }
            Some(kw @ ("Ns" | "Ni" | "d" | "Tr")) => {
                check_numbers(words, 1, kw, i + 1).map(drop)?
            }
            _ => {}
        }
    }
    Ok(text)
}

/// Splits a colour into (colour / max channel, max channel); see the module docs.
fn split_color(c: Option<[f32; 3]>) -> (Option<[f32; 3]>, Option<f32>) {
    let Some(c) = c else { return (None, None) };
    let k = c[0].max(c[1]).max(c[2]);
    if k > 0.0 && k.is_finite() {
        (Some(c.map(|x| x / k)), Some(k))
    } else {
        (None, Some(k))
    }
}

/// The [`MaterialHint`] of an MTL material (see the module docs).
fn hint_from_mtl(m: &tobj::Material) -> MaterialHint {
    let (color, kd) = split_color(m.diffuse);
    let (ambient_color, ka) = split_color(m.ambient);
    let (specular_color, ks) = split_color(m.specular);
    let transparency = m
        .unknown_param
        .get("Tr")
        .and_then(|t| t.parse::<f32>().ok());
    MaterialHint {
        color,
        ambient_color,
        specular_color,
        ka,
        kd,
        ks,
        shininess: m.shininess,
        opacity: m.dissolve.or(transparency.map(|t| 1.0 - t)),
    }
}

/// Writes `v`, `vn` and `f` lines (1-based; `f a//a ...` when there are normals).
pub(crate) fn encode(mesh: &Mesh) -> Parsed<Vec<u8>> {
    let mut out = String::with_capacity(mesh.positions.len() * 40 + mesh.indices.len() * 24);
    // Writing into a String cannot fail.
    let _ = writeln!(out, "# written by phong");
    for p in &mesh.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
    }
    let with_normals = !mesh.normals.is_empty();
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| u64::from(i) + 1);
        let _ = if with_normals {
            writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")
        } else {
            writeln!(out, "f {a} {b} {c}")
        };
    }
    Ok(out.into_bytes())
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{corners, cube_with_normals};
    use super::super::{MeshFormat, load_mesh, load_mesh_bytes, save_mesh};
    use super::*;

    fn load_str(text: &str) -> Result<LoadedMesh, super::super::MeshError> {
        load_mesh_bytes(text.as_bytes(), MeshFormat::Obj, Path::new("test.obj"))
    }

    #[test]
    fn round_trip_keeps_positions_indices_and_normals() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cube.obj");
        let mesh = cube_with_normals();
        save_mesh(&path, &mesh).unwrap();
        let back = load_mesh(&path).unwrap().mesh;
        assert_eq!(back.positions.len(), 8);
        assert_eq!(corners(&back), corners(&mesh));
        for (t, tri) in back.indices.iter().enumerate() {
            for (k, &i) in tri.iter().enumerate() {
                let original = mesh.indices[t][k] as usize;
                assert_eq!(back.normals[i as usize], mesh.normals[original]);
            }
        }
    }

    #[test]
    fn round_trip_is_exact_for_first_use_order() {
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.1, 0.2, 1e-7)],
            normals: Vec::new(),
            indices: vec![[0, 1, 2], [2, 1, 3]],
        };
        let bytes = encode(&mesh).unwrap();
        let back = load_mesh_bytes(&bytes, MeshFormat::Obj, Path::new("m.obj")).unwrap();
        assert_eq!(back.mesh, mesh);
    }

    #[test]
    fn polygons_are_triangulated_and_negative_indices_work() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n";
        let mesh = load_str(text).unwrap().mesh;
        assert_eq!(mesh.indices.len(), 2);
        assert_eq!(mesh.positions.len(), 4);
    }

    #[test]
    fn groups_and_objects_are_merged() {
        let text = "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\
                    g b\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf 4 5 6\nf 1 2 3\n";
        let mesh = load_str(text).unwrap().mesh;
        assert_eq!(mesh.indices.len(), 3);
        let c = corners(&mesh);
        assert_eq!(
            c[1],
            [Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 1.0)]
        );
        assert_eq!(c[2], [Vec3::ZERO, Vec3::X, Vec3::Y]);
        assert!(
            mesh.indices
                .iter()
                .flatten()
                .all(|&i| (i as usize) < mesh.positions.len())
        );
    }

    #[test]
    fn normals_are_read_when_present() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";
        let mesh = load_str(text).unwrap().mesh;
        assert_eq!(mesh.normals, vec![Vec3::Z; 3]);
    }

    #[test]
    fn mtl_maps_to_material_hint() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
        let mtl = "newmtl other\nKd 0 0 1\nnewmtl red\nKa 0 0 0\nKd 0.8 0.4 0.2\n\
                   Ks 0.5 0.5 0.5\nNs 32\nd 0.75\n";
        std::fs::write(dir.path().join("a.obj"), obj).unwrap();
        std::fs::write(dir.path().join("m.mtl"), mtl).unwrap();
        let loaded = load_mesh(&dir.path().join("a.obj")).unwrap();
        let hint = loaded.material.expect("material");
        assert_eq!(hint.kd, Some(0.8));
        assert_eq!(hint.color, Some([1.0, 0.5, 0.25]));
        assert_eq!(hint.ka, Some(0.0));
        assert_eq!(hint.ambient_color, None);
        assert_eq!(hint.ks, Some(0.5));
        assert_eq!(hint.specular_color, Some([1.0, 1.0, 1.0]));
        assert_eq!(hint.shininess, Some(32.0));
        assert_eq!(hint.opacity, Some(0.75));
        // From memory, no MTL can be read.
        let bytes = std::fs::read(dir.path().join("a.obj")).unwrap();
        let mem = load_mesh_bytes(&bytes, MeshFormat::Obj, Path::new("a.obj")).unwrap();
        assert!(mem.material.is_none());
    }

    #[test]
    fn missing_mtl_is_not_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib gone.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        std::fs::write(dir.path().join("a.obj"), obj).unwrap();
        let loaded = load_mesh(&dir.path().join("a.obj")).unwrap();
        assert!(loaded.material.is_none());
        assert_eq!(loaded.mesh.indices.len(), 1);
    }

    #[test]
    fn malformed_mtl_names_the_mtl_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib m.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        std::fs::write(dir.path().join("a.obj"), obj).unwrap();
        std::fs::write(dir.path().join("m.mtl"), "newmtl x\nKd 1 1\n").unwrap();
        let err = load_mesh(&dir.path().join("a.obj"))
            .err()
            .expect("must fail");
        assert_eq!(err.path, dir.path().join("m.mtl"));
        assert_eq!(err.line, Some(2));
        assert!(err.message.contains("'Kd' needs 3 numbers"), "{err}");
    }

    #[test]
    fn index_out_of_range_names_the_line() {
        let err = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")
            .err()
            .unwrap();
        assert_eq!(err.line, Some(5));
        assert!(
            err.message.contains("vertex index 9 is out of range"),
            "{err}"
        );
        let err = load_str("v 0 0 0\nf 0 1 1\n").err().unwrap();
        assert!(err.message.contains("index 0 is invalid"), "{err}");
        let err = load_str("v 0 0 0\nf -1 -2 -1\n").err().unwrap();
        assert!(
            err.message
                .contains("relative vertex index -2 is out of range"),
            "{err}"
        );
        let err = load_str("v 0 0 0\nvn 0 0 1\nf 1//1 1//2 1//1\n")
            .err()
            .unwrap();
        assert!(
            err.message.contains("normal index 2 is out of range"),
            "{err}"
        );
    }

    #[test]
    fn non_finite_coordinate_names_vertex_and_line() {
        let err = load_str("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")
            .err()
            .unwrap();
        assert_eq!(err.line, Some(2));
        assert!(
            err.message.contains("vertex 1 has a non-finite coordinate"),
            "{err}"
        );
        let err = load_str("v 0 0 0\nv 1 0 0\nv inf 1 0\nf 1 2 3\n")
            .err()
            .unwrap();
        assert!(err.message.contains("vertex 2"), "{err}");
    }

    #[test]
    fn bad_numbers_and_empty_meshes_are_reported() {
        let err = load_str("v 0 0 0\nv 1 x 0\n").err().unwrap();
        assert_eq!(
            err.to_string(),
            "test.obj:2: expected a number after 'v', found 'x'"
        );
        let err = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\n").err().unwrap();
        assert_eq!(err.to_string(), "test.obj: mesh has no triangles");
        let err = load_str("v 0 0\n").err().unwrap();
        assert!(
            err.message.contains("'v' needs 3 numbers, found 2"),
            "{err}"
        );
    }

    #[test]
    fn non_utf8_names_the_line() {
        let bytes = b"v 0 0 0\nv 1 0 0\n# caf\xe9\nv 0 1 0\nf 1 2 3\n";
        let err = load_mesh_bytes(bytes, MeshFormat::Obj, Path::new("x.obj"))
            .err()
            .unwrap();
        assert_eq!(err.line, Some(3));
        assert!(err.message.contains("not valid UTF-8"), "{err}");
    }

    #[test]
    fn truncated_file_is_reported() {
        let err = load_str("v 0 0 0\nv 1 0 0\nv 0 1").err().unwrap();
        assert_eq!(err.line, Some(3));
        assert!(
            err.message.contains("'v' needs 3 numbers, found 2"),
            "{err}"
        );
    }
}
