//! Helpers shared by the end-to-end tests: where the repository and the built binaries are, and
//! running a binary in a temporary folder.
//!
//! The tests run the real release binaries; `make test` builds them first
//! (`cargo build --release --bins`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The path of a release binary of the workspace; panics with the command to build it.
pub fn bin(name: &str) -> PathBuf {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"));
    let p = dir.join("release").join(name);
    assert!(
        p.exists(),
        "{} is missing: run `cargo build --release --workspace --bins` first (make test does)",
        p.display()
    );
    p
}

/// Runs `bin` with `args` in `cwd`, returning its output.
pub fn run(bin_name: &str, args: &[&str], cwd: &Path) -> Output {
    Command::new(bin(bin_name))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("binary runs")
}

/// Runs and asserts success, printing its output on failure.
pub fn run_ok(bin_name: &str, args: &[&str], cwd: &Path) -> String {
    let out = run(bin_name, args, cwd);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success(),
        "{bin_name} {args:?} failed ({}):\n{text}",
        out.status
    );
    text
}

/// A temporary workspace with a copy of `assets/` (manifest, meshes, cell files), so a test can
/// change inputs without touching the repository.
pub fn workspace() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    copy_dir(&root().join("assets"), &dir.path().join("assets"));
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}
