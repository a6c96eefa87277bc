//! What the CLI's end-to-end test files share: running the built binary and reading what it
//! printed.

use std::path::Path;
use std::process::{Command, Output};

/// `phong ARGS` run in `dir`.
pub fn phong(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phong"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run phong")
}

/// Its stdout then its stderr, as text.
pub fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}
