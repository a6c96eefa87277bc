//! MTL material libraries (SPEC §6): `newmtl` entries with `Ka`, `Kd`, `Ks`, `Ns`, `illum` and
//! `map_Kd`, mapped to [`FileMaterial`]s as [`super::material`] says.
//!
//! Inline `#` comments are stripped. `Ni`, `Ke`, `d`, `Tr`, `Tf` are accepted without a word
//! (they have no place in the model); any other keyword is ignored with one warning per
//! keyword and file. Numbers must be finite; a colour takes one number (grey) or three.
//! `map_Kd`'s options (`-s 1 1 1`, `-bm 0.5`, ...) are skipped; the rest of the line is the
//! image file, relative to the library's folder. A missing image is a warning (the material
//! keeps its colour); an image that is not a readable PNG or JPEG is an error.

use super::material::FileMaterial;
use super::text::{check_utf8, parse_number};
use super::{Failure, Parsed};
use crate::texture::{TextureImage, TextureRef, load_texture};
use glam::Vec3;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A parsed library.
pub(crate) struct MtlLibrary {
    /// The entries in file order.
    pub materials: Vec<FileMaterial>,
    /// What was ignored or is missing, each against the library and its line.
    pub warnings: Vec<Failure>,
}

/// Textures already decoded during one mesh load, by path.
pub(crate) type TextureCache = HashMap<PathBuf, Arc<TextureImage>>;

/// `map_Kd` options and how many values each takes (`-o`, `-s`, `-t` take up to three).
const MAP_OPTIONS: [(&str, usize); 12] = [
    ("-blendu", 1),
    ("-blendv", 1),
    ("-bm", 1),
    ("-boost", 1),
    ("-cc", 1),
    ("-clamp", 1),
    ("-imfchan", 1),
    ("-mm", 2),
    ("-o", 3),
    ("-s", 3),
    ("-t", 3),
    ("-texres", 1),
];

/// Parses the library `bytes` read from `path`; textures are read relative to its folder, or
/// with `textures` `None` not at all (each `map_Kd` is then a warning).
pub(crate) fn parse_mtl(
    bytes: &[u8],
    path: &Path,
    mut textures: Option<&mut TextureCache>,
) -> Parsed<MtlLibrary> {
    let text = check_utf8(bytes)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut materials: Vec<FileMaterial> = Vec::new();
    let mut warnings = Vec::new();
    let mut ignored: HashSet<&str> = HashSet::new();
    // `illum 0 | 1` and `Ks` decide `ks` together, whatever their order.
    let mut lit_specular: Vec<(bool, bool)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let Some((keyword, rest)) = split_keyword(line) else {
            continue;
        };
        if keyword == "newmtl" {
            if rest.is_empty() {
                return Err(Failure::at(n, "'newmtl' without a name"));
            }
            materials.push(FileMaterial::mtl_default(rest));
            lit_specular.push((false, true));
            continue;
        }
        let Some(m) = materials.last_mut() else {
            if matches!(keyword, "Ka" | "Kd" | "Ks" | "Ns" | "map_Kd" | "illum") {
                return Err(Failure::at(n, format!("'{keyword}' before any 'newmtl'")));
            }
            continue;
        };
        let flags = lit_specular.last_mut().expect("one per material");
        match keyword {
            "Kd" => m.color = color(rest, keyword, n)?,
            "Ka" => m.ambient_color = Some(color(rest, keyword, n)?),
            "Ks" => {
                m.specular_color = color(rest, keyword, n)?;
                flags.0 = true;
            }
            "Ns" => m.shininess = number(rest, keyword, n)?.max(0.0),
            "illum" => {
                let model = number(rest, keyword, n)?;
                flags.1 = model >= 2.0;
            }
            "map_Kd" => {
                let file =
                    map_file(rest).ok_or_else(|| Failure::at(n, "'map_Kd' without a file"))?;
                let image_path = dir.join(file);
                let Some(textures) = textures.as_deref_mut() else {
                    warnings.push(Failure {
                        path: Some(path.to_path_buf()),
                        ..Failure::at(n, format!("texture {} not read", image_path.display()))
                    });
                    continue;
                };
                match cached_texture(&image_path, textures) {
                    Ok(Some(image)) => m.texture = Some(TextureRef::repeating(image)),
                    Ok(None) => warnings.push(Failure {
                        path: Some(path.to_path_buf()),
                        ..Failure::at(
                            n,
                            format!(
                                "texture {} not found; material '{}' keeps its colour",
                                image_path.display(),
                                m.name
                            ),
                        )
                    }),
                    Err(e) => {
                        return Err(Failure {
                            line: None,
                            message: e.message,
                            path: Some(e.source),
                        });
                    }
                }
            }
            "Ni" | "Ke" | "d" | "Tr" | "Tf" => {}
            other => {
                if ignored.insert(other) {
                    warnings.push(Failure {
                        path: Some(path.to_path_buf()),
                        ..Failure::at(n, format!("MTL keyword '{other}' is ignored"))
                    });
                }
            }
        }
    }
    for (m, (has_ks, lit)) in materials.iter_mut().zip(lit_specular) {
        m.ks = if has_ks && lit { 1.0 } else { 0.0 };
    }
    Ok(MtlLibrary {
        materials,
        warnings,
    })
}

/// The keyword and the rest of the line (trimmed), or `None` for an empty line.
fn split_keyword(line: &str) -> Option<(&str, &str)> {
    if line.is_empty() {
        return None;
    }
    Some(match line.split_once(char::is_whitespace) {
        Some((k, rest)) => (k, rest.trim()),
        None => (line, ""),
    })
}

/// One number after `keyword`.
fn number(rest: &str, keyword: &str, line: usize) -> Parsed<f32> {
    let word = rest.split_whitespace().next().unwrap_or("");
    parse_number(word, keyword, line)
}

/// A colour after `keyword`: three numbers, or one for grey.
fn color(rest: &str, keyword: &str, line: usize) -> Parsed<Vec3> {
    let words: Vec<&str> = rest.split_whitespace().collect();
    if words.first().is_some_and(|w| w.parse::<f32>().is_err()) {
        return Err(Failure::at(
            line,
            format!("'{keyword}' takes numbers (spectral and xyz colours are not read)"),
        ));
    }
    let values = (words.iter().take(3))
        .map(|w| parse_number(w, keyword, line))
        .collect::<Parsed<Vec<f32>>>()?;
    match values[..] {
        [g] => Ok(Vec3::splat(g)),
        [r, g, b] => Ok(Vec3::new(r, g, b)),
        _ => Err(Failure::at(
            line,
            format!("'{keyword}' takes 1 or 3 numbers, found {}", values.len()),
        )),
    }
}

/// The image file of a `map_Kd` line after its options.
fn map_file(rest: &str) -> Option<&str> {
    let mut tail = rest.trim_start();
    while let Some((word, after)) = tail.split_once(char::is_whitespace) {
        let Some(&(_, most)) = MAP_OPTIONS.iter().find(|(o, _)| *o == word) else {
            break;
        };
        tail = after.trim_start();
        // An option takes up to `most` values; `-o`, `-s`, `-t` stop at the first non-number.
        for _ in 0..most {
            match tail.split_once(char::is_whitespace) {
                Some((value, after)) if most == 1 || value.parse::<f32>().is_ok() => {
                    tail = after.trim_start();
                }
                // The option's value ends the line: no file follows.
                None if most == 1 || tail.parse::<f32>().is_ok() => return None,
                _ => break,
            }
        }
    }
    let file = tail.trim();
    (!file.is_empty()).then_some(file)
}

/// The decoded image at `path` (decoded once per load), `None` when there is no such file.
fn cached_texture(
    path: &Path,
    cache: &mut TextureCache,
) -> Result<Option<Arc<TextureImage>>, crate::texture::TextureError> {
    if let Some(image) = cache.get(path) {
        return Ok(Some(image.clone()));
    }
    if !path.is_file() {
        return Ok(None);
    }
    let image = Arc::new(load_texture(path)?);
    cache.insert(path.to_path_buf(), image.clone());
    Ok(Some(image))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> MtlLibrary {
        parse_mtl(
            text.as_bytes(),
            Path::new("/nonexistent/lib.mtl"),
            Some(&mut TextureCache::new()),
        )
        .unwrap()
    }

    #[test]
    fn keywords_map_to_the_model_and_omissions_take_the_spec_defaults() {
        let lib = parse(
            "# two materials\nnewmtl red\nKd 0.9 0.1 0.1 # inline comment\nKs 0.5 0.5 0.5\nNs 10\n\
             illum 2\nNi 1.5\nd 1\n\nnewmtl plain\nKa 0.2\nillum 1\nKs 1 1 1\n",
        );
        assert_eq!(lib.materials.len(), 2);
        let red = &lib.materials[0];
        assert_eq!(red.name, "red");
        assert_eq!(red.color, Vec3::new(0.9, 0.1, 0.1));
        assert_eq!(
            (red.ka, red.kd, red.ks, red.shininess),
            (1.0, 1.0, 1.0, 10.0)
        );
        assert_eq!(red.specular_color, Vec3::splat(0.5));
        assert_eq!(red.ambient_color, None);
        let plain = &lib.materials[1];
        assert_eq!(plain.color, Vec3::ONE);
        assert_eq!(plain.ambient_color, Some(Vec3::splat(0.2)));
        // illum 1 means no specular, even with Ks.
        assert_eq!((plain.ks, plain.shininess), (0.0, 32.0));
        assert!(lib.warnings.is_empty(), "{:?}", lib.warnings);
    }

    #[test]
    fn unknown_keywords_warn_once_each_and_missing_textures_warn() {
        let lib = parse(
            "newmtl a\nmap_Bump b.png\nbump c.png\nmap_Bump d.png\nmap_Kd -s 1 1 1 tex.png\n",
        );
        assert_eq!(lib.warnings.len(), 3, "{:?}", lib.warnings);
        let said: Vec<String> = (lib.warnings.iter().cloned())
            .map(|w| w.into_error(Path::new("x.obj")).to_string())
            .collect();
        assert_eq!(
            said[0],
            "/nonexistent/lib.mtl:2: MTL keyword 'map_Bump' is ignored"
        );
        assert!(said[1].contains("'bump'"));
        assert!(
            said[2].contains("texture /nonexistent/tex.png not found"),
            "{said:?}"
        );
        assert!(lib.materials[0].texture.is_none());
    }

    #[test]
    fn bad_numbers_name_the_line() {
        let bad = |text: &str| {
            parse_mtl(
                text.as_bytes(),
                Path::new("l.mtl"),
                Some(&mut TextureCache::new()),
            )
            .err()
            .expect("an error")
        };
        let e = bad("newmtl a\nKd 1 x 1\n");
        assert_eq!(e.line, Some(2));
        assert!(bad("newmtl a\nKd 1 1\n").message.contains("1 or 3 numbers"));
        assert!(bad("newmtl a\nNs inf\n").message.contains("finite"));
        assert!(
            bad("newmtl a\nKd spectral file.rfl\n")
                .message
                .contains("spectral")
        );
        assert!(bad("Kd 1 1 1\n").message.contains("before any 'newmtl'"));
        assert!(bad("newmtl\n").message.contains("without a name"));
    }

    #[test]
    fn map_options_are_skipped() {
        assert_eq!(map_file("tex.png"), Some("tex.png"));
        assert_eq!(map_file("-s 2 2 1 -bm 0.3 my tex.png"), Some("my tex.png"));
        assert_eq!(map_file("-o 0.5 t.png"), Some("t.png"));
        assert_eq!(map_file("-clamp on"), None);
    }
}
