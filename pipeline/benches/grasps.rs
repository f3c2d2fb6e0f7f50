//! Benchmark of the grasps stage on the eight objects of `assets/objects.toml` (loaded, validated
//! and converted from mm as the stage does) plus two hand-built solids (a 40x50x60 mm box and a
//! screw from `grasps::solids`): candidate gripper poses checked, grasps kept by family, time and
//! microseconds per candidate pose. Each object is planned once to warm up, then timed as the best
//! of three runs.
//!
//! Run: `cargo bench -p regrasp-pipeline --bench grasps` (append `-- name=value` to override a
//! parameter of `GraspParams`).

use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::grasps::{plan_grasps, solids, GraspParams};
use regrasp_pipeline::mesh::{load_mesh, validate, Mesh};
use regrasp_query::cell::GripperModel;
use std::path::Path;
use std::time::Instant;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let gripper = GripperModel::from_file(&root.join("assets/grippers/robotiq_2f85.toml"))
        .expect("gripper file");
    // Overrides as `name=value` arguments: `cargo bench ... -- facet_spacing=0.006`.
    let params: GraspParams = regrasp_pipeline::params::from_words(std::env::args().skip(1))
        .unwrap_or_else(|e| panic!("{e}"));
    println!("params: {:?}", params.describe());
    let mut objects: Vec<(String, Mesh)> = Vec::new();
    // The eight objects count towards the total; the catalogue's parts are listed after them
    // (tagged "(catalogue)") and timed apart.
    for (file, tag) in [
        ("assets/objects.toml", ""),
        ("assets/catalogue.toml", " (catalogue)"),
    ] {
        match Manifest::from_file(&root.join(file)) {
            Ok(manifest) => {
                for entry in manifest.objects() {
                    match load_mesh(&entry.mesh_path, entry.unit) {
                        Ok(v) => objects.push((format!("{}{tag}", entry.name), v.mesh)),
                        Err(e) => println!("{}: skipped: {e}", entry.name),
                    }
                }
            }
            Err(e) => println!("no manifest {file} ({e})"),
        }
    }
    let own = [
        ("box 40x50x60 (solids)", solids::cuboid(0.04, 0.05, 0.06)),
        (
            "screw 24 flats (solids)",
            solids::screw(0.024, 0.01, 0.008, 0.1, 64),
        ),
    ];
    for (name, mesh) in own {
        objects.push((
            name.to_string(),
            validate(mesh).expect("solids are valid").mesh,
        ));
    }
    println!("rayon threads: {}", rayon::current_num_threads());
    println!(
        "{:<24} {:>6} {:>10} {:>7} {:>7} {:>7} {:>9} {:>9}",
        "object", "tris", "candidates", "facet", "curved", "total", "time ms", "us/cand"
    );
    let mut total_time = 0.0;
    for (name, mesh) in &objects {
        let set = plan_grasps(mesh, &gripper, &params).expect("valid inputs");
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let start = Instant::now();
            let again = plan_grasps(mesh, &gripper, &params).expect("valid inputs");
            best = best.min(start.elapsed().as_secs_f64());
            assert_eq!(again.grasps.len(), set.grasps.len(), "deterministic");
        }
        if !name.contains("(solids)") && !name.contains("(catalogue)") {
            total_time += best;
        }
        let s = &set.stats;
        println!(
            "{:<24} {:>6} {:>10} {:>7} {:>7} {:>7} {:>9.1} {:>9.2}",
            name,
            mesh.triangles.len(),
            s.candidates,
            s.kept_facet,
            s.kept_curved,
            set.grasps.len(),
            best * 1e3,
            best * 1e6 / s.candidates.max(1) as f64
        );
        let reasons: Vec<String> = s
            .describe()
            .iter()
            .filter(|(_, v)| *v > 0)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        println!("    {}", reasons.join(" "));
    }
    println!("manifest objects total: {:.1} ms", total_time * 1e3);
}
