//! The ablations' in-memory build against the whole build.

use super::build::build_variant_object;
use super::Variant;
use crate::experiment::build::{build_object_with, Params};
use crate::experiment::run::{Config, Runner};
use crate::experiment::tests_fixture::{bar_db, cell_path};
use crate::experiment::trials::paper_trials;
use crate::graph::write_database;
use crate::mesh::{tests_support::box_mesh, validate};
use regrasp_query::cell::Cell;
use regrasp_query::ids::PlacementId;
use regrasp_query::math::Vector3;
use regrasp_query::support::{Support, SupportSet};
use std::collections::BTreeMap;

/// A graph built with reach for one k's grasp set only plans every task of every support set as
/// the whole graph (reach for every grasp) does at that k: same found flags, same regrasps.
#[test]
fn a_graph_built_for_the_k_set_plans_as_the_whole_graph() {
    let dir = tempfile::tempdir().unwrap();
    let (whole_db, build) = bar_db(dir.path());
    let g = &build.graph;
    let cell = Cell::from_file(&cell_path()).unwrap();
    let solid = validate(box_mesh(0.03, 0.03, 0.12, Vector3::zeros())).unwrap();
    let k4 = g.clusterings.iter().find(|c| c.k == 4).unwrap().clone();
    let member = k4.member_mask();
    let part = build_object_with(
        &cell,
        &Params::default(),
        "bar",
        "fixture",
        &solid,
        &g.grasps,
        std::slice::from_ref(&k4),
        Some(&member),
    )
    .unwrap()
    .graph;
    assert!(
        part.reach.len() * 2 < g.reach.len(),
        "{} of {} reach rows",
        part.reach.len(),
        g.reach.len()
    );
    assert!(part.reach.grasp.iter().all(|&g| member[g as usize]));
    // The fixed gripper holds only with grasps of the set.
    assert!(part
        .placements
        .iter()
        .filter_map(|p| p.fixed_grasp)
        .all(|f| member[f.0 as usize]));
    let part_db = dir.path().join("part.sqlite");
    write_database(&part_db, std::slice::from_ref(&part), &BTreeMap::new()).unwrap();
    let planes: Vec<PlacementId> = (0..g.placements.len() as u32)
        .filter(|&p| g.placements[p as usize].support == Support::Plane)
        .map(PlacementId)
        .collect();
    let tasks = paper_trials(&cell.grid, "bar", &planes, 1, 5);
    let whole = Runner::new(&whole_db, &cell_path(), 2).unwrap();
    let restricted = Runner::with_cell(&part_db, &cell, 2).unwrap();
    let mut found = 0;
    for supports in SupportSet::PAPER {
        let c = Config {
            object: "bar".into(),
            supports,
            k: 4,
        };
        let (a, b) = (
            whole.run(&c, &tasks, &|| {}),
            restricted.run(&c, &tasks, &|| {}),
        );
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(
                (x.found, x.regrasps, &x.reason),
                (y.found, y.regrasps, &y.reason),
                "{} {:?}",
                supports.name(),
                x.grid
            );
            assert!(!y.found || y.checked_ok, "{}", y.check_error);
        }
        found += b.iter().filter(|r| r.found).count();
    }
    assert!(
        found > 0 && found < 4 * tasks.len(),
        "{found} of {} found: the comparison says little",
        4 * tasks.len()
    );
}

/// The variant build clusters and covers as the clusters stage does, and the weaker pin criterion
/// or the centre-only contacts change what they should.
#[test]
fn variants_change_only_their_factor() {
    let cell = Cell::from_file(&cell_path()).unwrap();
    let solid = validate(box_mesh(0.03, 0.04, 0.06, Vector3::zeros())).unwrap();
    let base = Variant::baseline(&cell, 12);
    let (g, counts) = build_variant_object(&base, "box", "x", &solid, None).unwrap();
    assert_eq!(counts.grasps, g.grasps.len());
    assert!(counts.set >= 12 && counts.set < counts.grasps, "{counts:?}");
    assert_eq!(
        counts.stranded, 0,
        "every face of a box is graspable: {counts:?}"
    );
    assert_eq!(g.clusterings.len(), 1);
    let mut centre = base.clone();
    centre.grasps.depth_samples = 1.0;
    let (h, _) = build_variant_object(&centre, "box", "x", &solid, None).unwrap();
    assert!(h.grasps.len() < g.grasps.len() && h.grasps.iter().all(|x| x.contact_depth == 0.0));
    // Plane placements do not depend on the grasps.
    let planes = |x: &crate::graph::ObjectGraph| {
        x.placements
            .iter()
            .filter(|p| p.support == Support::Plane)
            .map(|p| p.station_t_object)
            .collect::<Vec<_>>()
    };
    assert_eq!(planes(&g), planes(&h));
    let mut one_yaw = base.clone();
    one_yaw.reach.yaw_samples = 1.0;
    let (y, _) = build_variant_object(&one_yaw, "box", "x", &solid, None).unwrap();
    let plane_samples = |x: &crate::graph::ObjectGraph| {
        x.nodes
            .iter()
            .filter(|n| n.support == Support::Plane)
            .map(|n| n.sample)
            .max()
    };
    assert_eq!(plane_samples(&y), Some(0));
    assert_eq!(plane_samples(&g), Some(7));
}

/// The variant build takes a manifest entry's density, as the placements stage does: a bar of
/// 30,000 kg/m³ (21.6 kg) slips out of the fixed gripper's pads at every grasp, while the same
/// bar in aluminium is held.
#[test]
fn a_manifest_density_reaches_the_fixed_gripper_slip_check() {
    let cell = Cell::from_file(&cell_path()).unwrap();
    let solid = validate(box_mesh(0.06, 0.06, 0.2, Vector3::zeros())).unwrap();
    let base = Variant::baseline(&cell, 4);
    let (_, light) = build_variant_object(&base, "bar", "x", &solid, None).unwrap();
    let (_, heavy) = build_variant_object(&base, "bar", "x", &solid, Some(30000.0)).unwrap();
    let gripper = Support::Gripper as usize;
    assert!(light.placements[gripper] > 0, "{light:?}");
    assert_eq!(heavy.placements[gripper], 0, "{heavy:?}");
}
