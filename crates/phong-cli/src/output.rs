//! Writing files atomically: a temporary file in the same folder, then a rename, so a reader
//! never sees half an image and a failure leaves nothing behind.

use std::io::Write;
use std::path::{Path, PathBuf};

/// `out.png` + `diffuse` → `out.diffuse.png` (beside the output).
pub fn term_path(output: &Path, term: &str) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "phong".into());
    let ext = output
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_else(|| "png".into());
    output.with_file_name(format!("{stem}.{term}.{ext}"))
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| format!("{}: not a file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: cannot write: {e}", path.display())
    })
}

/// Checks an output path before any work is done: its extension must be one of `allowed`
/// (`png`, `gif`, `svg`), which decides the format returned (lower-cased), and its folder must
/// exist. Errors name the file, the command and the formats it writes.
pub fn check_output<'a>(
    path: &Path,
    command: &str,
    allowed: &[&'a str],
) -> Result<&'a str, String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let found = allowed
        .iter()
        .find(|a| ext.as_deref() == Some(**a))
        .copied();
    let format = found.ok_or_else(|| {
        let names: Vec<String> = allowed.iter().map(|a| format!(".{a}")).collect();
        format!(
            "{}: {command} writes {}; the extension decides the format",
            path.display(),
            names.join(" or ")
        )
    })?;
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => Err(format!(
            "{}: cannot write: the folder {} does not exist",
            path.display(),
            dir.display()
        )),
        _ => Ok(format),
    }
}
