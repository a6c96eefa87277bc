//! A mesh uploaded with the files it names (`POST /api/upload-set/<mesh>`): an OBJ with its MTL
//! libraries and their textures, or a glTF with its buffers and images, picked or dropped
//! together, so that an uploaded mesh keeps its materials. The body holds the files one after
//! another: `u32 count`, then per file `u32 name_len, name (UTF-8), u32 size, bytes`
//! (little-endian). The files are written to a fresh scratch folder that holds nothing else,
//! the mesh is loaded from there with the library's loaders (which read what it names from its
//! folder), and the folder is removed again. Every name must be a plain file name, and every
//! file a mesh, MTL or glTF names must be one too, so nothing outside the folder is read.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The extensions of the files a set may hold.
const ALLOWED: &[&str] = &[
    "obj", "mtl", "ply", "stl", "gltf", "glb", "bin", "png", "jpg", "jpeg",
];

/// Reads a set body front to back.
struct Reader<'a> {
    body: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn bytes(&mut self, n: usize) -> Result<&'a [u8], String> {
        let bytes = (self.body.get(self.at..self.at.saturating_add(n)))
            .ok_or("the upload ends inside a file's entry")?;
        self.at += n;
        Ok(bytes)
    }

    fn count(&mut self) -> Result<usize, String> {
        let b = self.bytes(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    }
}

/// The files of a set body: (name, bytes), names checked.
pub fn parse(body: &[u8]) -> Result<Vec<(String, &[u8])>, String> {
    let mut reader = Reader { body, at: 0 };
    let count = reader.count()?;
    if count == 0 || count > 64 {
        return Err(format!("an upload holds 1 to 64 files, got {count}"));
    }
    let mut files: Vec<(String, &[u8])> = Vec::with_capacity(count);
    for _ in 0..count {
        let name_len = reader.count()?;
        let name = std::str::from_utf8(reader.bytes(name_len)?)
            .map_err(|_| "a file name is not UTF-8".to_string())?
            .to_string();
        check_name(&name)?;
        if files.iter().any(|(n, _)| n.eq_ignore_ascii_case(&name)) {
            return Err(format!("'{name}' is uploaded twice"));
        }
        let size = reader.count()?;
        files.push((name, reader.bytes(size)?));
    }
    if reader.at != body.len() {
        return Err("the upload has bytes after its last file".into());
    }
    Ok(files)
}

/// A plain file name of an allowed kind: no folder, nothing hidden, nothing to climb.
fn check_name(name: &str) -> Result<(), String> {
    let plain = !name.is_empty()
        && name.len() <= 255
        && !name.starts_with('.')
        && !name.contains(['/', '\\', ':', '\0'])
        && Path::new(name).file_name().and_then(|f| f.to_str()) == Some(name);
    if !plain {
        return Err(format!("'{name}' is not a file name"));
    }
    let ext = Path::new(name)
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !ext.is_some_and(|e| ALLOWED.contains(&e.as_str())) {
        return Err(format!(
            "{name}: only meshes (.obj, .ply, .stl, .gltf, .glb) and the files they name (.mtl, .bin, .png, .jpg) can be uploaded"
        ));
    }
    Ok(())
}

/// The files `name` (with contents `bytes`) names: an OBJ's `mtllib` libraries, an MTL's
/// texture maps, a glTF's buffer and image URIs (other than `data:` ones).
fn references(name: &str, bytes: &[u8]) -> Vec<String> {
    let ext = Path::new(name)
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let text = String::from_utf8_lossy(bytes);
    let mut named = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        let rest: Vec<&str> = words.collect();
        match ext.as_str() {
            "obj" if key == "mtllib" => named.extend(rest.iter().map(|w| (*w).to_string())),
            "mtl"
                if key.starts_with("map_")
                    || ["bump", "disp", "decal", "refl", "norm"].contains(&key) =>
            {
                // The options come first; the file is the last word.
                named.extend(rest.last().map(|w| (*w).to_string()));
            }
            _ => {}
        }
    }
    if ext == "gltf" {
        if let Ok(json) = serde_json::from_slice::<serde_json::Value>(bytes) {
            for list in ["buffers", "images"] {
                let uris = json[list].as_array().into_iter().flatten();
                named.extend(
                    uris.filter_map(|entry| entry["uri"].as_str())
                        .filter(|uri| !uri.starts_with("data:"))
                        .map(str::to_string),
                );
            }
        }
    }
    named
}

/// Refuses a set in which a file names one by a path (anything but a plain file name), which
/// could reach outside the scratch folder.
pub fn check_references(files: &[(String, &[u8])]) -> Result<(), String> {
    for (name, bytes) in files {
        for named in references(name, bytes) {
            let path = named.contains(['/', '\\', ':']) || named == "." || named == "..";
            if path {
                return Err(format!(
                    "{name} names '{named}', a path: upload the files together and name each by its file name"
                ));
            }
        }
    }
    Ok(())
}

/// Scratch folders made so far (each gets its own number).
static SCRATCH: AtomicU64 = AtomicU64::new(0);

/// A fresh, empty folder for one set, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Scratch, String> {
        let n = SCRATCH.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("phong-view-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir(&dir).map_err(|e| format!("cannot store the upload: {e}"))?;
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Loads mesh `mesh` of the set `files` from a scratch folder holding exactly those files;
/// messages name the files by their upload names.
pub fn load(mesh: &str, files: &[(String, &[u8])]) -> Result<phong::mesh::Mesh, String> {
    if !files.iter().any(|(n, _)| n == mesh) {
        return Err(format!("{mesh} is not among the uploaded files"));
    }
    check_references(files)?;
    let scratch = Scratch::new()?;
    for (name, bytes) in files {
        std::fs::write(scratch.0.join(name), bytes)
            .map_err(|e| format!("cannot store the upload: {e}"))?;
    }
    let prefix = format!("{}{}", scratch.0.display(), std::path::MAIN_SEPARATOR);
    phong::mesh::load_mesh(&scratch.0.join(mesh))
        .map(|loaded| loaded.mesh)
        .map_err(|e| e.to_string().replace(&prefix, ""))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(files: &[(&str, &[u8])]) -> Vec<u8> {
        let mut out = (files.len() as u32).to_le_bytes().to_vec();
        for (name, bytes) in files {
            out.extend((name.len() as u32).to_le_bytes());
            out.extend(name.as_bytes());
            out.extend((bytes.len() as u32).to_le_bytes());
            out.extend(*bytes);
        }
        out
    }

    #[test]
    fn names_must_be_plain_files_of_known_kinds() {
        assert!(parse(&body(&[("a.obj", b"v 0 0 0"), ("a.mtl", b"")])).is_ok());
        for bad in [
            "../a.obj",
            "a/b.obj",
            "a\\b.obj",
            ".hidden.obj",
            "c:x.obj",
            "a.exe",
            "",
        ] {
            assert!(parse(&body(&[(bad, b"")])).is_err(), "{bad}");
        }
        assert!(parse(&body(&[("a.obj", b""), ("A.OBJ", b"")])).is_err());
        let mut cut = body(&[("a.obj", b"v 0 0 0")]);
        cut.pop();
        assert!(parse(&cut).is_err());
    }

    #[test]
    fn references_by_path_are_refused() {
        let ok: &[(String, &[u8])] = &[
            ("m.obj".into(), b"mtllib m.mtl\n"),
            ("m.mtl".into(), b"map_Kd -s 1 1 1 tex.png\n"),
        ];
        assert!(check_references(ok).is_ok());
        for (name, text) in [
            ("m.obj", &b"mtllib ../m.mtl\n"[..]),
            ("m.obj", b"mtllib /etc/m.mtl\n"),
            ("m.mtl", b"map_Kd ../../secret.png\n"),
            ("m.mtl", b"bump C:\\x.png\n"),
            ("m.gltf", br#"{"buffers": [{"uri": "../b.bin"}]}"#),
        ] {
            let files: &[(String, &[u8])] = &[(name.into(), text)];
            assert!(check_references(files).is_err(), "{name}: {text:?}");
        }
    }
}
