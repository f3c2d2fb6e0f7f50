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

/// Runs the stages from grasps to graph on one object of `assets/objects.toml` in `ws`, writing
/// `data/<object>/*.parquet` and `data/regrasp.sqlite` (graphs at k = 8, 24 and every grasp) in
/// about a second: coarse grasps (one contact depth, hand rotations every 60 degrees, a 12 mm
/// grid on the facets; 260 grasps of `el`) and four rotation samples at the station. Placements
/// keep their defaults, so the experiment's build times rerun them as the database has them.
pub fn small_database(ws: &Path, object: &str) {
    let cell = "--cell assets/cells/default.toml";
    let coarse = concat!(
        "--param depth_samples=1 --param facet_spacing=0.012 ",
        "--param rotation_step=1.0471975511965976"
    );
    let stages = [
        ("grasps", format!("{cell} {coarse}")),
        ("placements", cell.to_string()),
        ("clusters", "--ks 8,24".to_string()),
        (
            "reach",
            format!("{cell} --param yaw_samples=4 --param azimuth_samples=2"),
        ),
        ("graph", format!("{cell} --out data/regrasp.sqlite")),
    ];
    for (stage, extra) in &stages {
        let args: Vec<&str> = ["--manifest", "assets/objects.toml", "--data", "data"]
            .into_iter()
            .chain(["--only", object])
            .chain(extra.split(' '))
            .collect();
        run_ok(stage, &args, ws);
    }
}

/// A temporary workspace with a copy of `assets/` (manifest, meshes, cell files), so a test can
/// change inputs without touching the repository.
pub fn workspace() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    copy_dir(&root().join("assets"), &dir.path().join("assets"));
    dir
}

/// Runs the whole chain (grasps, placements, clusters at k = 8 and 24, reach, graph) on one
/// object of the embedded manifest in workspace `ws`, with coarser pin and station sampling to
/// keep it to seconds; returns the graph stage's output. The database is `data/regrasp.sqlite`.
pub fn build_chain(ws: &Path, object: &str) -> String {
    let common = ["--manifest", "assets/objects.toml", "--data", "data"];
    let only = ["--only", object, "--cell", "assets/cells/default.toml"];
    let args = |extra: &[&[&str]]| -> Vec<String> {
        common
            .iter()
            .chain(extra.iter().flat_map(|e| e.iter()))
            .map(|s| s.to_string())
            .collect()
    };
    let run_args = |bin: &str, a: Vec<String>| {
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        run_ok(bin, &refs, ws)
    };
    run_args("grasps", args(&[&only]));
    run_args(
        "placements",
        args(&[&only, &["--param", "pin_azimuth_step=45"]]),
    );
    run_args("clusters", args(&[&["--only", object, "--ks", "8,24"]]));
    run_args(
        "reach",
        args(&[
            &only,
            &["--param", "yaw_samples=4", "--param", "azimuth_samples=2"],
        ]),
    );
    run_args("graph", args(&[&only, &["--out", "data/regrasp.sqlite"]]))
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
