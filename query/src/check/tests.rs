//! The geometry checks on hand-made steps: each contact is found and named (the table, the pin,
//! the fixed gripper upright and sideways, a cell obstacle), the same step is free without the
//! fixture, and the part's box at a free goal is held to the table, the pin and the fixed gripper.

use super::geometry::{Fixture, Geometry};
use crate::cell::Cell;
use crate::kinematics::Arm;
use crate::math::{Pose, Vector3};
use crate::plan::{Action, Step};
use crate::shapes::Obb;
use std::path::{Path, PathBuf};

/// The reference cell file.
fn cell_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml")
}

/// The reference cell with a post 15 cm tall, 2 cm square, centred at (0.44, 0.062).
fn cell_with_post() -> Cell {
    let mut cell = Cell::from_file(&cell_path()).unwrap();
    cell.obstacles.push(crate::cell::BoxObstacle {
        name: "post".into(),
        centre: [0.44, 0.062, 0.075],
        half_extents: [0.01, 0.01, 0.075],
        yaw: 0.0,
    });
    cell.validate().unwrap();
    cell
}

/// A step at a TCP pose with joints by IK (all three poses on the grasp's first branch).
fn step_at(cell: &Cell, tcp: Pose, jaw: f64) -> Option<Step> {
    let arm = Arm::from_model(&cell.robot).unwrap();
    let flange = |t: &Pose| t * cell.gripper.flange_t_tcp().inverse();
    let approach = tcp * Pose::translation(0.0, 0.0, -cell.approach_distance);
    let lift = Pose::translation(0.0, 0.0, cell.lift_height) * tcp;
    let at = arm.ik(&flange(&tcp));
    let g = at.iter().find(|s| cell.robot.limits.contains(&s.joints))?;
    let same = |p: &Pose| {
        arm.ik(&flange(p))
            .iter()
            .filter(|s| s.branch == g.branch && cell.robot.limits.contains(&s.joints))
            .map(|s| s.joints)
            .next()
    };
    Some(Step {
        action: Action::Pick,
        support: "start".into(),
        placement: Some(0),
        node: None,
        grasp: 0,
        object_pose: Step::rows(&tcp),
        tcp_pose: Step::rows(&tcp),
        jaw_width: jaw,
        joints: g.joints,
        approach_joints: same(&approach)?,
        lift_joints: same(&lift)?,
        branch: g.branch.index(),
        duration_s: None,
    })
}

#[test]
fn the_geometry_check_finds_table_and_fixture_contacts() {
    let cell = Cell::from_file(&cell_path()).unwrap();
    let geo = Geometry::new(&cell).unwrap();
    // Gripper pointing down (approach = world -z) above a point of the grid.
    let down = |x: f64, y: f64, z: f64| {
        Pose::new(
            Vector3::new(x, y, z),
            Vector3::new(std::f64::consts::PI, 0.0, 0.0),
        )
    };
    let high = down(0.5, 0.1, 0.10);
    let s = step_at(&cell, high, 0.03).expect("reachable");
    geo.kinematics(&s, &high).unwrap();
    geo.collisions(&s, &high, &[]).unwrap();
    // 5 mm above the table, the pads (about 19 mm below the TCP) are in it.
    let low = down(0.5, 0.1, 0.005);
    let s = step_at(&cell, low, 0.03).expect("reachable");
    geo.kinematics(&s, &low).unwrap();
    let e = geo.collisions(&s, &low, &[]).unwrap_err();
    assert!(e.contains("gripper touches the table"), "{e}");
    // Closed to 5 mm around the station's axis, 6 cm above the table: the pads overlap the pin
    // (radius 8 mm, 8 cm high) and the fixed gripper's mount, but only when they stand there.
    let st = cell.station.position;
    let over_pin = down(st[0], st[1], 0.06);
    let s = step_at(&cell, over_pin, 0.005).expect("reachable");
    geo.collisions(&s, &over_pin, &[]).unwrap();
    let e = geo.collisions(&s, &over_pin, &[Fixture::Pin]).unwrap_err();
    assert!(e.contains("pin"), "{e}");
    let e = geo
        .collisions(&s, &over_pin, &[Fixture::FixedGripper(0.02)])
        .unwrap_err();
    assert!(e.contains("fixed gripper"), "{e}");
}

#[test]
fn the_geometry_check_finds_contacts_with_cell_obstacles_and_a_sideways_fixed_gripper() {
    let down = |x: f64, y: f64, z: f64, turn: f64| {
        Pose::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn),
        ) * Pose::new(
            Vector3::zeros(),
            Vector3::new(std::f64::consts::PI, 0.0, 0.0),
        )
    };
    // A post 15 cm tall, 2 cm square, its near face 5.2 cm from a grasp point along +y: top down
    // with the jaws 6 cm apart (8 cm open on the approach), closing along x the hand clears it,
    // closing along y the open finger (5.8 cm out) is in it on the approach.
    let cell = cell_with_post();
    let geo = Geometry::new(&cell).unwrap();
    let along_x = down(0.44, 0.0, 0.02, std::f64::consts::FRAC_PI_2);
    let s = step_at(&cell, along_x, 0.06).expect("reachable");
    geo.kinematics(&s, &along_x).unwrap();
    geo.collisions(&s, &along_x, &[]).unwrap();
    let along_y = down(0.44, 0.0, 0.02, 0.0);
    let s = step_at(&cell, along_y, 0.06).expect("reachable");
    let e = geo.collisions(&s, &along_y, &[]).unwrap_err();
    assert!(
        e.starts_with("approach: the gripper touches the obstacle `post`"),
        "{e}"
    );
    // The same step in the cell without the post is free: it is the obstacle, at every step.
    Geometry::new(&Cell::from_file(&cell_path()).unwrap())
        .unwrap()
        .collisions(&s, &along_y, &[])
        .unwrap();
    // Jaws sideways (yaw 0: approach along +x), the fixed gripper's body lies 4.8 to 14.1 cm
    // behind its TCP along -x, 3.75 cm above and below its height: a robot gripper pointing down
    // 9 cm behind the station, its pads 3 to 7 cm above the fixed TCP, is in it; jaws up it is not.
    let mut side = Cell::from_file(&cell_path()).unwrap();
    side.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    side.validate().unwrap();
    let [sx, sy] = side.station.position;
    let h = side.station.fixed_gripper.tcp_height;
    let behind = down(sx - 0.09, sy, h + 0.05, 0.0);
    let s = step_at(&side, behind, 0.02).expect("reachable");
    let e = Geometry::new(&side)
        .unwrap()
        .collisions(&s, &behind, &[Fixture::FixedGripper(0.02)])
        .unwrap_err();
    assert!(e.contains("touches the fixed gripper"), "{e}");
    Geometry::new(&Cell::from_file(&cell_path()).unwrap())
        .unwrap()
        .collisions(&s, &behind, &[Fixture::FixedGripper(0.02)])
        .unwrap();
}

#[test]
fn the_part_box_at_a_free_goal_is_held_to_the_table_the_fixtures_and_the_obstacles() {
    let cell = cell_with_post();
    let geo = Geometry::new(&cell).unwrap();
    let st = cell.station.clone();
    let [sx, sy] = st.position;
    let open = cell.gripper.stroke_max;
    let every = [Fixture::Pin, Fixture::FixedGripper(open)];
    // A 3 x 3 cm column from `z0` to `z1` standing at (x, y).
    let column = |x: f64, y: f64, z0: f64, z1: f64| {
        Obb::from_min_max(
            Vector3::new(x - 0.015, y - 0.015, z0),
            Vector3::new(x + 0.015, y + 0.015, z1),
        )
    };
    // Held 20 cm up, away from the station and the post: clear of everything.
    geo.part_clearance(&column(0.6, -0.2, 0.2, 0.36), &every)
        .unwrap();
    // Resting on the table is fine; 1 mm of slack below it too, 2 mm is not.
    geo.part_clearance(&column(0.6, -0.2, -0.0005, 0.16), &every)
        .unwrap();
    let e = geo
        .part_clearance(&column(0.6, -0.2, -0.002, 0.16), &every)
        .unwrap_err();
    assert!(e.contains("2.0 mm below the table top"), "{e}");
    // Over the station's axis, just above the pin's top (within its radius): the covering
    // capsule counts it as the pin; without the pin standing it is clear.
    let over_pin = column(sx, sy, st.pin.height + st.pin.radius / 2.0, 0.3);
    let e = geo.part_clearance(&over_pin, &[Fixture::Pin]).unwrap_err();
    assert_eq!(e, "the part's box meets the pin");
    geo.part_clearance(&over_pin, &[]).unwrap();
    // Down the station's axis into the fixed gripper's palm (its jaws open), or its mount.
    let e = geo
        .part_clearance(&column(sx, sy, 0.001, 0.4), &[Fixture::FixedGripper(open)])
        .unwrap_err();
    assert!(
        e.starts_with("the part's box meets the fixed gripper"),
        "{e}"
    );
    // The post stands whatever the set.
    let e = geo
        .part_clearance(&column(0.44, 0.062, 0.1, 0.3), &[])
        .unwrap_err();
    assert_eq!(e, "the part's box meets the obstacle `post`");
}
