//! Prints the shared meshes folder and exits 0, or exits 1 when there is none (for
//! `scripts/test.sh`, which runs the tests that need the meshes only where they are).
#![allow(clippy::print_stdout)]

fn main() -> std::process::ExitCode {
    match phong_testdata::shared_meshes_dir() {
        Some(dir) => {
            println!("{}", dir.display());
            std::process::ExitCode::SUCCESS
        }
        None => std::process::ExitCode::FAILURE,
    }
}
