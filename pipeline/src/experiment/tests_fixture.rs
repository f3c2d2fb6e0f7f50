//! A small regrasp database made by the pipeline's own code: a 3 x 3 x 12 cm bar, its grasps
//! (thinned to a few dozen), two clusterings, placements on the three supports, reach at the
//! station and the graph, written with the graph stage's SQLite writer (through
//! `experiment::build`, the same code that times the build per support).

use super::build::{build_object, ObjectBuild};
use crate::artifacts::clusters::StoredClustering;
use crate::clusters::{cluster_grasps, ClusterParams};
use crate::graph::write_database;
use crate::grasps::{plan_grasps, GraspParams};
use crate::mesh::{tests_support::box_mesh, validate};
use regrasp_query::cell::Cell;
use regrasp_query::math::Vector3;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The reference cell file.
pub fn cell_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml")
}

/// Writes `<dir>/regrasp.sqlite` with the bar; returns its path and the build.
pub fn bar_db(dir: &Path) -> (PathBuf, ObjectBuild) {
    let cell = Cell::from_file(&cell_path()).unwrap();
    let solid = validate(box_mesh(0.03, 0.03, 0.12, Vector3::zeros())).unwrap();
    let all = plan_grasps(&solid.mesh, &cell.gripper, &GraspParams::default()).unwrap().grasps;
    assert!(all.len() >= 24, "{} grasps on the bar", all.len());
    let step = all.len().div_ceil(40);
    let grasps: Vec<_> = all.into_iter().step_by(step).collect();
    let poses: Vec<_> = grasps.iter().map(|g| g.object_t_tcp).collect();
    let (lo, hi) = solid.mesh.aabb();
    let clusterings: Vec<StoredClustering> = cluster_grasps(&poses, (hi - lo).norm(), &[4, 12], &ClusterParams::default())
        .unwrap()
        .into_iter()
        .map(|c| StoredClustering {
            k: c.k as u32,
            cluster: c.assignment,
            representatives: c.representative.iter().map(|&r| r as u32).collect(),
            coverage: Vec::new(),
            distance_to_centre: c.distance_to_centre,
        })
        .collect();
    let build = build_object(&cell, "bar", "fixture", &solid, &grasps, &clusterings).unwrap();
    let path = dir.join("regrasp.sqlite");
    write_database(&path, std::slice::from_ref(&build.graph), &BTreeMap::new()).unwrap();
    (path, build)
}
