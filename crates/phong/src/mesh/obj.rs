//! Wavefront OBJ reading (through `tobj`) and writing, with MTL materials.
//!
//! Before the text is handed to `tobj`, a light pass checks what `tobj` cannot report with a
//! line number (or would trip over): numbers on `v`/`vt`/`vn` lines, finite coordinates, and
//! face indices (zero, out of range, relative indices before the first element).
//!
//! Materials: every `mtllib` is read by [`super::mtl`] (from the OBJ's folder); each face
//! keeps the material of the `usemtl` before it (SPEC §6). A missing library, or a `usemtl`
//! naming no material of the libraries, is a warning and those faces get no file material;
//! a malformed library is an error against the MTL file and line. Texture coordinates are
//! kept when every face corner has them.

use std::cell::RefCell;
use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::Path;

use glam::{Vec2, Vec3};

use super::mtl::{TextureCache, parse_mtl};
use super::text::{check_utf8, shorten};
use super::{Failure, FileMaterial, Loaded, Mesh, NO_MATERIAL, Parsed, Source};

/// The three kinds of OBJ elements that faces refer to.
const KINDS: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// What the MTL libraries of one OBJ gave, in the order `tobj` numbers their materials.
#[derive(Default)]
struct Libraries {
    materials: Vec<FileMaterial>,
    warnings: Vec<Failure>,
    failure: Option<Failure>,
    textures: TextureCache,
}

/// Parses an OBJ file; MTL libraries are read from `source.dir` when there is one.
pub(crate) fn load(bytes: &[u8], source: Source<'_>) -> Parsed<Loaded> {
    let text = check_utf8(bytes)?;
    let used = prevalidate(text)?;
    let libraries = RefCell::new(Libraries::default());
    // The struct update covers fields that optional `tobj` features add.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let loader = |p: &Path| load_mtl(p, source.dir, &libraries);
    let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &options, loader)
        .map_err(|e| Failure::msg(format!("invalid OBJ: {e}")))?;
    let mut libraries = libraries.into_inner();
    if let Some(failure) = libraries.failure.take() {
        return Err(failure);
    }
    let mut mesh = merge(&models)?;
    mesh.materials = std::mem::take(&mut libraries.materials);
    let mut warnings = libraries.warnings;
    let known: HashSet<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
    for (name, line) in used {
        if !known.contains(name.as_str()) {
            let message = format!(
                "usemtl '{}': no such material in the MTL libraries; its faces use the default material",
                shorten(&name)
            );
            warnings.push(Failure::at(line, message));
        }
    }
    Ok(Loaded { mesh, warnings })
}

/// Checks numbers and face indices line by line (see the module docs); returns each
/// material name that `usemtl` asks for, with its first line.
fn prevalidate(text: &str) -> Parsed<Vec<(String, usize)>> {
    let mut used: Vec<(String, usize)> = Vec::new();
    // The names in `used`: a linear search per `usemtl` made thousands of names quadratic.
    let mut seen: HashSet<&str> = HashSet::new();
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
            Some("usemtl") => {
                let name = line.trim_start()["usemtl".len()..].trim();
                if !name.is_empty() && seen.insert(name) {
                    used.push((name.to_string(), n));
                }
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
    Ok(used)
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

/// All models in one mesh, indices offset; normals and texture coordinates kept only if
/// every vertex has them; each face with its model's material.
fn merge(models: &[tobj::Model]) -> Parsed<Mesh> {
    let with_normals = models
        .iter()
        .all(|m| m.mesh.normals.len() == m.mesh.positions.len());
    let with_uvs = models
        .iter()
        .all(|m| m.mesh.texcoords.len() / 2 == m.mesh.positions.len() / 3);
    let any_material = models.iter().any(|m| m.mesh.material_id.is_some());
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
        if with_uvs {
            let to_vec2 = |c: &[f32]| Vec2::new(c[0], c[1]);
            mesh.uvs
                .extend(model.mesh.texcoords.chunks_exact(2).map(to_vec2));
        }
        let tri = |c: &[u32]| [c[0] + base, c[1] + base, c[2] + base];
        mesh.indices
            .extend(model.mesh.indices.chunks_exact(3).map(tri));
        if any_material {
            let id = model.mesh.material_id.map_or(NO_MATERIAL, |i| i as u32);
            mesh.face_materials.resize(mesh.indices.len(), id);
        }
    }
    Ok(mesh)
}

/// Reads MTL library `name` from `dir` for `tobj`, keeping our own materials in `libraries`
/// (in the order `tobj` numbers them); `tobj` gets their names only.
fn load_mtl(
    name: &Path,
    dir: Option<&Path>,
    libraries: &RefCell<Libraries>,
) -> tobj::MTLLoadResult {
    let mut libs = libraries.borrow_mut();
    let Some(dir) = dir else {
        let message = format!(
            "material library {} not read (the mesh was given as bytes)",
            name.display()
        );
        libs.warnings.push(Failure::msg(message));
        return Err(tobj::LoadError::OpenFileFailed);
    };
    let path = dir.join(name);
    let Ok(bytes) = std::fs::read(&path) else {
        let message = format!(
            "material library {} not found; its materials are the default one",
            path.display()
        );
        libs.warnings.push(Failure::msg(message));
        return Err(tobj::LoadError::OpenFileFailed);
    };
    let libs = &mut *libs;
    match parse_mtl(&bytes, &path, Some(&mut libs.textures)) {
        Ok(lib) => {
            let mut names = tobj::Material::default();
            let mut list = Vec::with_capacity(lib.materials.len());
            let mut map = std::collections::HashMap::new();
            for (i, m) in lib.materials.iter().enumerate() {
                names.name.clone_from(&m.name);
                list.push(names.clone());
                map.entry(m.name.clone()).or_insert(i);
            }
            libs.materials.extend(lib.materials);
            libs.warnings.extend(lib.warnings);
            Ok((list, map.into_iter().collect()))
        }
        Err(mut f) => {
            f.path.get_or_insert(path);
            libs.failure.get_or_insert(f);
            Err(tobj::LoadError::MaterialParseError)
        }
    }
}

/// Writes `v`, `vt`, `vn` and `f` lines (1-based; `f a/a/a ...` with what the mesh has), and
/// with materials `mtllib mtl_name` and a `usemtl` before each run of faces of one material
/// (faces without one follow `usemtl (none)`, which names no material).
pub(crate) fn encode(mesh: &Mesh, mtl_name: Option<&str>) -> Parsed<Vec<u8>> {
    let mut out = String::with_capacity(mesh.positions.len() * 40 + mesh.indices.len() * 24);
    // Writing into a String cannot fail.
    let _ = writeln!(out, "# written by phong");
    let materials = mtl_name.filter(|_| !mesh.face_materials.is_empty());
    if let Some(name) = materials {
        let _ = writeln!(out, "mtllib {name}");
    }
    for p in &mesh.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for uv in &mesh.uvs {
        let _ = writeln!(out, "vt {} {}", uv.x, uv.y);
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
    }
    let corner = match (!mesh.uvs.is_empty(), !mesh.normals.is_empty()) {
        (false, false) => |i: u64| format!("{i}"),
        (true, false) => |i: u64| format!("{i}/{i}"),
        (false, true) => |i: u64| format!("{i}//{i}"),
        (true, true) => |i: u64| format!("{i}/{i}/{i}"),
    };
    let mut current = None;
    for (t, tri) in mesh.indices.iter().enumerate() {
        if materials.is_some() {
            let id = mesh.face_materials[t];
            if current != Some(id) {
                current = Some(id);
                let name = mesh
                    .materials
                    .get(id as usize)
                    .map_or("(none)", |m| m.name.as_str());
                let _ = writeln!(out, "usemtl {name}");
            }
        }
        let [a, b, c] = tri.map(|i| corner(u64::from(i) + 1));
        let _ = writeln!(out, "f {a} {b} {c}");
    }
    Ok(out.into_bytes())
}

/// The MTL library of `mesh`'s materials; `textures[i]` is the image file written for material
/// i's texture, if any. Products are written as SPEC §6 reads them back (`Kd = kd·Cd`, ...);
/// a material without specular gets no `Ks`.
pub(crate) fn encode_mtl(mesh: &Mesh, textures: &[Option<String>]) -> Vec<u8> {
    let mut out = String::from("# written by phong\n");
    for (m, texture) in mesh.materials.iter().zip(textures) {
        let _ = writeln!(out, "\nnewmtl {}", m.name);
        let kd = m.color * m.kd;
        let _ = writeln!(out, "Kd {} {} {}", kd.x, kd.y, kd.z);
        if let Some(ca) = m.ambient_color {
            let ka = ca * m.ka;
            let _ = writeln!(out, "Ka {} {} {}", ka.x, ka.y, ka.z);
        }
        if m.ks > 0.0 {
            let ks = m.specular_color * m.ks;
            let _ = writeln!(out, "Ks {} {} {}", ks.x, ks.y, ks.z);
        }
        let _ = writeln!(out, "Ns {}", m.shininess);
        if let Some(file) = texture {
            let _ = writeln!(out, "map_Kd {file}");
        }
    }
    out.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{corners, cube_with_normals};
    use super::super::{LoadedMesh, MeshFormat, load_mesh, load_mesh_bytes, save_mesh};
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
            ..Default::default()
        };
        let bytes = encode(&mesh, None).unwrap();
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
    fn each_face_keeps_the_material_of_its_usemtl() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nusemtl red\n\
                   f 2 4 3\nusemtl other\nf 1 2 4\nusemtl red\nf 1 4 3\n";
        let mtl = "newmtl other\nKd 0 0 1\nnewmtl red\nKa 0 0 0\nKd 0.8 0.4 0.2\n\
                   Ks 0.5 0.5 0.5\nNs 32\nd 0.75\n";
        std::fs::write(dir.path().join("a.obj"), obj).unwrap();
        std::fs::write(dir.path().join("m.mtl"), mtl).unwrap();
        let loaded = load_mesh(&dir.path().join("a.obj")).unwrap();
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        let mesh = &loaded.mesh;
        let names: Vec<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["other", "red"]);
        assert_eq!(mesh.face_materials, vec![super::NO_MATERIAL, 1, 0, 1]);
        let red = &mesh.materials[1];
        assert_eq!(red.color, Vec3::new(0.8, 0.4, 0.2));
        assert_eq!(red.ambient_color, Some(Vec3::ZERO));
        assert_eq!((red.ks, red.specular_color), (1.0, Vec3::splat(0.5)));
        // The faces are in file order.
        assert_eq!(mesh.indices.len(), 4);
        // From memory, no MTL can be read: one warning, no materials.
        let bytes = std::fs::read(dir.path().join("a.obj")).unwrap();
        let mem = load_mesh_bytes(&bytes, MeshFormat::Obj, Path::new("a.obj")).unwrap();
        assert!(mem.mesh.materials.is_empty());
        assert!(
            mem.mesh
                .face_materials
                .iter()
                .all(|&m| m == super::NO_MATERIAL)
        );
    }

    #[test]
    fn missing_mtl_and_unknown_materials_are_warnings() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib gone.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        std::fs::write(dir.path().join("a.obj"), obj).unwrap();
        let loaded = load_mesh(&dir.path().join("a.obj")).unwrap();
        assert!(loaded.mesh.materials.is_empty());
        assert_eq!(loaded.mesh.indices.len(), 1);
        assert_eq!(loaded.warnings.len(), 2, "{:?}", loaded.warnings);
        assert!(
            loaded.warnings[0].contains("gone.mtl not found"),
            "{:?}",
            loaded.warnings
        );
        assert!(loaded.warnings[1].contains("a.obj:2: usemtl 'x': no such material"));
    }

    #[test]
    fn materials_and_texture_coordinates_round_trip_through_obj_and_mtl() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
                   vt 1 1\nusemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 2/2 4/4 3/3\n";
        let mtl =
            "newmtl a\nKd 0.5 0.5 0.5\nKs 0.2 0.2 0.2\nNs 10\nnewmtl b\nKd 1 0 0\nKa 0.1 0.1 0.1\n";
        std::fs::write(dir.path().join("a.obj"), obj).unwrap();
        std::fs::write(dir.path().join("m.mtl"), mtl).unwrap();
        let first = load_mesh(&dir.path().join("a.obj")).unwrap().mesh;
        assert_eq!(first.uvs.len(), first.positions.len());
        let out = dir.path().join("out.obj");
        save_mesh(&out, &first).unwrap();
        assert!(dir.path().join("out.mtl").is_file());
        let again = load_mesh(&out).unwrap().mesh;
        assert_eq!(again, first);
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
        assert!(err.message.contains("'Kd' takes 1 or 3 numbers"), "{err}");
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
