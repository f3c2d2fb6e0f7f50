//! A small regrasp database made by the pipeline's own code: a 3 x 3 x 12 cm bar, its grasps
//! (thinned to a few dozen), two clusterings, placements on the three supports, reach at the
//! station and the graph, written with the graph stage's SQLite writer (through
//! `experiment::build`, the same code that times the build per support). The clusterings carry
//! the coverage representatives the clusters stage would add.

use super::build::{build_object, ObjectBuild};
use crate::clusters::{plane_poses, plane_usable, ClusterInput, ClusterParams};
use crate::graph::{write_database, ObjectGraph};
use crate::grasps::{plan_grasps, GraspParams};
use crate::mesh::{tests_support::box_mesh, validate};
use regrasp_query::cell::Cell;
use regrasp_query::math::Vector3;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The reference cell file.
pub fn cell_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cells/default.toml")
}

/// Writes `<dir>/regrasp.sqlite` with the bar; returns its path and the build.
pub fn bar_db(dir: &Path) -> (PathBuf, ObjectBuild) {
    let cell = Cell::from_file(&cell_path()).unwrap();
    let solid = validate(box_mesh(0.03, 0.03, 0.12, Vector3::zeros())).unwrap();
    let all = plan_grasps(&solid.mesh, &cell.gripper, &GraspParams::default())
        .unwrap()
        .grasps;
    assert!(all.len() >= 24, "{} grasps on the bar", all.len());
    let step = all.len().div_ceil(40);
    let grasps: Vec<_> = all.into_iter().step_by(step).collect();
    let (lo, hi) = solid.mesh.aabb();
    let params = ClusterParams::default();
    let ks = [4, 12];
    // Without plane placements there is nothing to cover: the clusterings alone.
    let mut input = ClusterInput {
        grasps: &grasps,
        plane_usable: &[],
        plane_poses: &[],
        object_size: (hi - lo).norm(),
    };
    let plain_clusters = crate::clusters::run(&input, &ks, &params).unwrap().stored;
    let plain = build_object(&cell, "bar", "fixture", &solid, &grasps, &plain_clusters).unwrap();
    // The coverage representatives, as the clusters stage adds them from the plane placements'
    // usable grasps (placements and reach do not depend on the clustering).
    let g = plain.graph;
    let (plane, usable) = plane_usable(&g.placements, &g.placement_grasps);
    let poses = plane_poses(&g.placements, &plane);
    input.plane_usable = &usable;
    input.plane_poses = &poses;
    let clusters = crate::clusters::run(&input, &ks, &params).unwrap().stored;
    let graph = ObjectGraph::assemble(
        g.name,
        g.mesh_sha256,
        g.aabb,
        g.volume,
        g.com,
        g.grasps,
        clusters,
        g.placements,
        g.placement_grasps,
        g.reach,
    );
    let build = ObjectBuild {
        times: plain.times,
        graph,
    };
    let path = dir.join("regrasp.sqlite");
    write_database(&path, std::slice::from_ref(&build.graph), &BTreeMap::new()).unwrap();
    (path, build)
}
