//! Pick checks on hand-made poses: FK of the answer, limits, branch, contacts re-checked by the
//! reference; out of reach, approach through the table, the pin and the fixed gripper.

use super::test_support::*;
use super::*;
use crate::cell::Cell;
use crate::math::{pose_xyz_yaw, Pose, Vector3};
use crate::shapes::Obb;
use crate::support::Support;
use std::f64::consts::PI;

fn cube(h: f64) -> Obb {
    Obb::from_min_max(Vector3::repeat(-h), Vector3::repeat(h))
}

/// A top-down grasp `dz` above the object origin, turned by `turn` about the vertical.
/// The checker's pick in the cell with only the table as obstacle.
fn on_the_table(
    checker: &PickChecker,
    cell: &Cell,
    ws: &mut Workspace,
    world_t_object: &Pose,
    part: &Obb,
    object_t_tcp: &Pose,
    jaw_width: f64,
) -> Result<PickSolution, Infeasible> {
    checker.check(
        ws,
        &Scene::table_only(cell),
        world_t_object,
        part,
        object_t_tcp,
        jaw_width,
    )
}

fn top_down(dz: f64, turn: f64) -> Pose {
    pose_xyz_yaw(0.0, 0.0, dz, turn) * Pose::new(Vector3::zeros(), Vector3::new(PI, 0.0, 0.0))
}

fn pose_error(a: &Pose, b: &Pose) -> f64 {
    (a.translation.vector - b.translation.vector).norm() + a.rotation.angle_to(&b.rotation)
}

/// Checks a solution by the independent path: FK reproduces the reference TCP poses, limits,
/// one branch, and no contact by the reference collision test.
fn verify(
    cell: &Cell,
    sol: &PickSolution,
    world_t_object: &Pose,
    part: &Obb,
    object_t_tcp: &Pose,
    jaw: f64,
    obstacles: &[RefObstacle],
) {
    let arm = crate::kinematics::Arm::from_model(&cell.robot).unwrap();
    let tcp = ref_tcp_poses(cell, world_t_object, object_t_tcp);
    let p = PickParams::default();
    let rest = Obb {
        pose: world_t_object * part.pose,
        half: part.half,
    };
    let mut lifted = rest;
    lifted.pose.translation.vector.z += cell.lift_height;
    let flange_t_tcp = Pose::translation(0.0, 0.0, cell.gripper.tcp_offset);
    let cases = [
        (
            sol.approach,
            tcp[0],
            cell.gripper.open_width(jaw),
            (rest, false),
        ),
        (sol.grasp, tcp[1], jaw, (rest, false)),
        (sol.lift, tcp[2], jaw, (lifted, true)),
    ];
    for (q, target, w, part) in cases {
        let err = pose_error(&(arm.fk(&q) * flange_t_tcp), &target);
        assert!(err < 1e-9, "FK error {err:e} at {q:?}");
        assert!(cell.robot.limits.contains(&q), "{q:?} outside the limits");
        assert_eq!(arm.branch_of(&q).index() as u32, sol.branch);
        assert!(
            !ref_collides(cell, &arm, &p, obstacles, &q, w, Some(part)),
            "contact at {q:?}"
        );
    }
}

#[test]
fn feasible_picks_reproduce_the_tcp_poses_on_one_branch_without_contact() {
    let cell = cell();
    let checker = PickChecker::new(&cell).unwrap();
    let scene = Scene::table_only(&cell);
    let mut ws = Workspace::default();
    let mut rng = Rng(5);
    let part = cube(0.02);
    let mut feasible = 0;
    for _ in 0..300 {
        let w = pose_xyz_yaw(
            rng.uniform(0.25, 0.7),
            rng.uniform(-0.45, 0.45),
            0.02,
            rng.uniform(-PI, PI),
        );
        let grasp = top_down(rng.uniform(0.0, 0.01), rng.uniform(-PI, PI));
        if let Ok(sol) = checker.check(&mut ws, &scene, &w, &part, &grasp, 0.04) {
            verify(&cell, &sol, &w, &part, &grasp, 0.04, &[]);
            feasible += 1;
        }
    }
    assert!(
        feasible > 200,
        "only {feasible} of 300 top-down picks on the grid are feasible"
    );
}

#[test]
fn a_pose_out_of_reach_is_unreachable() {
    let cell = cell();
    let checker = PickChecker::new(&cell).unwrap();
    let mut ws = Workspace::default();
    let far = Pose::translation(1.5, 0.3, 0.02);
    let far_pick = |ws: &mut Workspace, jaw_width| {
        on_the_table(
            &checker,
            &cell,
            ws,
            &far,
            &cube(0.02),
            &top_down(0.0, 0.0),
            jaw_width,
        )
    };
    let e = far_pick(&mut ws, 0.04).unwrap_err();
    assert_eq!(
        e,
        Infeasible {
            pose: PickPose::Grasp,
            failure: Failure::Unreachable
        }
    );
    assert_eq!(e.to_string(), "grasp: unreachable");
    let bad = far_pick(&mut ws, 0.2).unwrap_err();
    assert_eq!(bad.to_string(), "grasp: jaw width");
}

#[test]
fn an_approach_through_the_table_is_a_table_collision() {
    // Far out, 15 cm above the table, the gripper points outward and a little up: retreating
    // along its approach axis goes back and down, and the forearm comes down with it.
    let z = Vector3::new((1.0f64 - 0.04).sqrt(), 0.0, 0.2);
    let y = Vector3::y();
    let rot = nalgebra::Rotation3::from_basis_unchecked(&[y.cross(&z), y, z]);
    let object = Pose::from_parts(nalgebra::Translation3::new(0.75, 0.0, 0.15), rot.into());
    let grasp = Pose::identity();
    let part = cube(0.005);
    let mut cell = cell();
    cell.approach_distance = 0.02;
    let mut ws = Workspace::default();
    let near = PickChecker::new(&cell).unwrap();
    let sol = on_the_table(&near, &cell, &mut ws, &object, &part, &grasp, 0.01).unwrap();
    verify(&cell, &sol, &object, &part, &grasp, 0.01, &[]);
    cell.approach_distance = 0.1;
    let far = PickChecker::new(&cell).unwrap();
    let e = on_the_table(&far, &cell, &mut ws, &object, &part, &grasp, 0.01).unwrap_err();
    match &e.failure {
        Failure::Collision(c) => {
            assert_eq!((e.pose, &*c.obstacle), (PickPose::Approach, "table"), "{e}")
        }
        other => panic!("expected an approach collision with the table, got {other}"),
    }
    // The reference agrees: every approach solution on every branch touches the table.
    let arm = crate::kinematics::Arm::from_model(&cell.robot).unwrap();
    let approach = ref_tcp_poses(&cell, &object, &grasp)[0]
        * Pose::translation(0.0, 0.0, -cell.gripper.tcp_offset);
    let sols = arm.ik(&approach);
    assert!(!sols.is_empty());
    for s in &sols {
        assert!(ref_collides(
            &cell,
            &arm,
            &PickParams::default(),
            &[],
            &s.joints,
            cell.gripper.open_width(0.01),
            None
        ));
    }
}

#[test]
fn the_pin_and_the_fixed_gripper_block_the_gripper() {
    let cell = cell();
    let checker = PickChecker::new(&cell).unwrap();
    let mut ws = Workspace::default();
    let [sx, sy] = cell.station.position;
    let pin = Scene::for_station(&cell, Support::Pin, None).unwrap();
    // Top down over the pin, the pads closed to 1 cm: the pin stands between them at the grasp.
    let over_pin = Pose::translation(sx, sy, 0.05);
    let tiny = cube(0.001);
    let e = checker
        .check(&mut ws, &pin, &over_pin, &tiny, &top_down(0.0, 0.0), 0.01)
        .unwrap_err();
    assert_eq!(e.to_string(), "grasp: collision pad+-pin");
    // With the jaws open wider than the pin the pads pass beside it.
    let sol = checker
        .check(&mut ws, &pin, &over_pin, &tiny, &top_down(0.0, 0.0), 0.04)
        .unwrap();
    verify(
        &cell,
        &sol,
        &over_pin,
        &tiny,
        &top_down(0.0, 0.0),
        0.04,
        &station_obstacles(&cell, "pin", 0.0),
    );

    // Crossed pads just above the fixed gripper's pads.
    let jaw = 0.02;
    let fixed = Scene::for_station(&cell, Support::Gripper, Some(jaw)).unwrap();
    let h = cell.station.fixed_gripper.tcp_height;
    let above = Pose::translation(sx, sy, h + 0.02);
    let e = checker
        .check(
            &mut ws,
            &fixed,
            &above,
            &tiny,
            &top_down(0.0, PI / 2.0),
            jaw,
        )
        .unwrap_err();
    assert!(
        e.to_string().starts_with("grasp: collision pad") && e.to_string().contains("-fixed-pad"),
        "{e}"
    );
    // High above, it is free.
    let high = Pose::translation(sx, sy, h + 0.1);
    let sol = checker
        .check(&mut ws, &fixed, &high, &tiny, &top_down(0.0, PI / 2.0), jaw)
        .unwrap();
    verify(
        &cell,
        &sol,
        &high,
        &tiny,
        &top_down(0.0, PI / 2.0),
        jaw,
        &station_obstacles(&cell, "gripper", jaw),
    );
}

#[test]
fn station_scenes_hold_the_support_geometry() {
    let cell = cell();
    assert!(Scene::for_station(&cell, Support::Plane, None)
        .unwrap()
        .obstacles()
        .is_empty());
    let pin = Scene::for_station(&cell, Support::Pin, None).unwrap();
    assert_eq!(pin.obstacles().len(), 1);
    match pin.obstacles()[0].shape {
        Shape::Cylinder(c) => {
            assert_eq!(
                (c.centre, c.bottom, c.top, c.radius),
                (cell.station.position, 0.0, 0.08, 0.008)
            );
        }
        other => panic!("pin is {other:?}"),
    }
    assert_eq!(
        Scene::for_station(&cell, Support::Gripper, None),
        Err(SceneError::MissingJawWidth)
    );
    assert!(matches!(
        Scene::for_station(&cell, Support::Gripper, Some(0.1)),
        Err(SceneError::JawWidth { .. })
    ));
    let g = Scene::for_station(&cell, Support::Gripper, Some(0.03)).unwrap();
    let names: Vec<&str> = g.obstacles().iter().map(|o| &*o.name).collect();
    assert_eq!(
        names,
        [
            "fixed-palm",
            "fixed-finger+",
            "fixed-finger-",
            "fixed-pad+",
            "fixed-pad-",
            "mount"
        ]
    );
    let Shape::Obb(mount) = g.obstacles()[5].shape else {
        panic!()
    };
    let zs = mount.corners().map(|c| c.z);
    let top = cell.station.fixed_gripper.tcp_height - cell.gripper.tcp_offset;
    assert!(zs
        .iter()
        .all(|z| z.abs() < 1e-12 || (z - top).abs() < 1e-12));
    // The fixed palm sits on the mount, the pads' inner faces 3 cm apart about the station.
    let Shape::Obb(pad) = g.obstacles()[3].shape else {
        panic!()
    };
    let inner = pad
        .corners()
        .iter()
        .map(|c| c.y - cell.station.position[1])
        .fold(f64::INFINITY, f64::min);
    assert!((inner - 0.015).abs() < 1e-12);
    let mut bad = Scene::table_only(&cell);
    assert!(bad
        .add_obb(
            "x",
            Obb::from_min_max(Vector3::repeat(1.0), Vector3::repeat(0.0))
        )
        .is_err());
}

#[test]
fn the_cylinder_test_never_misses_a_point_inside() {
    let cyl = VerticalCylinder {
        centre: [0.1, -0.2],
        bottom: 0.0,
        top: 0.08,
        radius: 0.01,
    };
    let shape = Shape::Cylinder(cyl);
    let mut rng = Rng(9);
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..3000 {
        let b = Obb {
            pose: Pose::from_parts(
                nalgebra::Translation3::new(
                    rng.uniform(0.03, 0.17),
                    rng.uniform(-0.27, -0.13),
                    rng.uniform(-0.03, 0.12),
                ),
                rng.rotation(),
            ),
            half: Vector3::new(
                rng.uniform(0.002, 0.03),
                rng.uniform(0.002, 0.03),
                rng.uniform(0.002, 0.03),
            ),
        };
        let inside = (0..400).any(|_| {
            let local = Vector3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            )
            .component_mul(&b.half);
            let p = b.pose * nalgebra::Point3::from(local);
            (p.x - 0.1).hypot(p.y + 0.2) <= 0.01 && p.z >= 0.0 && p.z <= 0.08
        });
        let said = shape.hits_obb(&b, 0.0);
        if inside {
            assert!(
                said,
                "a point of {b:?} is inside the pin, the test says free"
            );
        }
        if said {
            hits += 1
        } else {
            misses += 1
        }
        // Boxes entirely above the top or away from the axis are free.
        if Obb::min_z(&b) > 0.08 + 1e-9 {
            assert!(!said);
        }
    }
    assert!(hits > 300 && misses > 300, "{hits} hits, {misses} misses");
}

#[test]
fn chain_points_from_the_flange_pose_match_the_full_fk() {
    let cell = cell();
    let checker = PickChecker::new(&cell).unwrap();
    let arm = checker.arm();
    let mut rng = Rng(21);
    for _ in 0..2000 {
        let q: [f64; 6] = std::array::from_fn(|i| {
            rng.uniform(cell.robot.limits.min[i], cell.robot.limits.max[i])
        });
        let fast = checker.chain_at(&q, &arm.fk(&q));
        let full = arm.chain_points(&q);
        for p in crate::kinematics::ChainPoint::ALL {
            assert!((fast.get(p) - full.get(p)).norm() < 1e-12, "{p:?} at {q:?}");
        }
    }
}

#[test]
fn the_checker_and_scenes_can_be_shared_between_threads() {
    fn shared<T: Send + Sync>() {}
    shared::<PickChecker>();
    shared::<Scene>();
    shared::<Infeasible>();
    fn sendable<T: Send>() {}
    sendable::<Workspace>();
}

#[test]
fn a_gripper_or_a_part_through_a_cell_obstacle_is_refused() {
    // The default cell with a post 15 cm tall, 2 cm square, whose near face is 5.2 cm from a grasp
    // point on the table along +y.
    let mut posted = cell();
    posted.obstacles.push(crate::cell::BoxObstacle {
        name: "post".into(),
        centre: [0.44, 0.062, 0.075],
        half_extents: [0.01, 0.01, 0.075],
        yaw: 0.0,
    });
    let checker = PickChecker::new(&posted).unwrap();
    let mut ws = Workspace::default();
    let at = Pose::translation(0.44, 0.0, 0.02);
    let part = cube(0.01);
    // Top down, jaws 6 cm apart (open to 8 cm on the approach): closing along x, the palm (3.75 cm
    // across) and the fingers (1.35 cm across) clear the post...
    let along_x = top_down(0.0, PI / 2.0);
    let along_y = top_down(0.0, 0.0);
    let closing = |g: &Pose| (at * g).rotation * Vector3::y();
    assert!(
        (closing(&along_x) - Vector3::x()).norm() < 1e-9
            && (closing(&along_y).y.abs() - 1.0).abs() < 1e-9
    );
    let mut refs = station_obstacles(&posted, "plane", 0.0);
    refs.extend(cell_obstacles(&posted).into_iter().map(RefObstacle::Box));
    let arm = crate::kinematics::Arm::from_model(&posted.robot).unwrap();
    let scenes = [
        ("cell", Scene::of_cell(&posted).unwrap()),
        (
            "plane station",
            Scene::for_station(&posted, Support::Plane, None).unwrap(),
        ),
    ];
    for (what, scene) in scenes {
        let sol = checker
            .check(&mut ws, &scene, &at, &part, &along_x, 0.06)
            .unwrap();
        verify(&posted, &sol, &at, &part, &along_x, 0.06, &refs);
        // ... closing along y, the open finger on the post's side reaches 4 + 0.635 + 1.2 = 5.8 cm
        // out: into the post, on the approach.
        let e = checker
            .check(&mut ws, &scene, &at, &part, &along_y, 0.06)
            .unwrap_err();
        assert!(
            e.to_string().starts_with("approach: collision finger")
                && e.to_string().ends_with("-post"),
            "{what}: {e}"
        );
        // The reference finds a contact at every in-limit configuration of that approach.
        let approach = at * along_y * Pose::translation(0.0, 0.0, -posted.approach_distance);
        let sols = arm.ik(&(approach * posted.gripper.flange_t_tcp().inverse()));
        let mut tried = 0;
        for s in sols
            .iter()
            .filter(|s| posted.robot.limits.contains(&s.joints))
        {
            tried += 1;
            assert!(ref_collides(
                &posted,
                &arm,
                &PickParams::default(),
                &refs,
                &s.joints,
                posted.gripper.open_width(0.06),
                None
            ));
        }
        assert!(tried > 0);
    }
    // Without the post (the default cell) the same pick is free.
    checker
        .check(
            &mut ws,
            &Scene::of_cell(&cell()).unwrap(),
            &at,
            &part,
            &along_y,
            0.06,
        )
        .unwrap();
    let cell = cell_named("wall.toml");
    let [sx, sy] = cell.station.position;
    let out = Vector3::new(sx, sy, 0.0).normalize();
    // The part itself 9.5 cm behind the station reaches 10.5 cm: it stands in the wall.
    let into = Pose::translation(sx + 0.095 * out.x, sy + 0.095 * out.y, 0.02);
    let e = checker
        .check(
            &mut ws,
            &Scene::of_cell(&cell).unwrap(),
            &into,
            &part,
            &along_x,
            0.04,
        )
        .unwrap_err();
    assert_eq!(e.to_string(), "grasp: collision part-wall");
    // A shelf 5 cm above the part's top: free at rest, the lifted part (8 cm up) meets it. The
    // scene without the cell's obstacles sees nothing.
    let mut shelved = cell.clone();
    shelved.obstacles.push(crate::cell::BoxObstacle {
        name: "shelf".into(),
        centre: [0.45, 0.1, 0.09],
        half_extents: [0.05, 0.05, 0.01],
        yaw: 0.0,
    });
    let under = Pose::translation(0.45, 0.1, 0.02);
    let e = checker
        .check(
            &mut ws,
            &Scene::of_cell(&shelved).unwrap(),
            &under,
            &part,
            &top_down(0.0, 0.0),
            0.04,
        )
        .unwrap_err();
    assert_eq!(e.to_string(), "lift: collision part-shelf");
    checker
        .check(
            &mut ws,
            &Scene::table_only(&shelved),
            &under,
            &part,
            &top_down(0.0, 0.0),
            0.04,
        )
        .unwrap();
}

#[test]
fn scenes_hold_the_cell_obstacles_and_the_tilted_fixed_gripper() {
    let mut cell = cell_named("wall.toml");
    let of_cell = Scene::of_cell(&cell).unwrap();
    let names: Vec<(&str, bool)> = of_cell
        .obstacles()
        .iter()
        .map(|o| (&*o.name, o.blocks_part))
        .collect();
    assert_eq!(names, [("wall", true), ("feeder", true)]);
    // The boxes are the cell's numbers (the reference builds them from the corners' formula).
    for (o, r) in of_cell.obstacles().iter().zip(cell_obstacles(&cell)) {
        let Shape::Obb(b) = o.shape else {
            panic!("{o:?}")
        };
        for (p, q) in b.corners().iter().zip(r.corners()) {
            assert!((p - q).norm() < 1e-12);
        }
    }
    // Every station scene and the planner's task scenes start from them; the fixtures do not block
    // the part.
    for support in [Support::Plane, Support::Pin, Support::Gripper] {
        let s = Scene::for_station(&cell, support, Some(0.03)).unwrap();
        assert_eq!(&s.obstacles()[..2], of_cell.obstacles());
        assert!(s.obstacles()[2..].iter().all(|o| !o.blocks_part));
    }
    // Jaws sideways, facing the robot: the scene's fixed gripper and mount are the reference's.
    cell.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    cell.station.fixed_gripper.yaw = 2.0;
    let jaw = 0.03;
    let g = Scene::for_station(&cell, Support::Gripper, Some(jaw)).unwrap();
    let refs = station_obstacles(&cell, "gripper", jaw);
    assert_eq!(g.obstacles().len(), 2 + refs.len());
    for (o, r) in g.obstacles()[2..].iter().zip(&refs) {
        let (Shape::Obb(b), RefObstacle::Box(r)) = (o.shape, r) else {
            panic!("{o:?}")
        };
        let mut theirs: Vec<[i64; 3]> = r
            .corners()
            .iter()
            .map(|p| [p.x, p.y, p.z].map(|v| (v * 1e9).round() as i64))
            .collect();
        let mut ours: Vec<[i64; 3]> = b
            .corners()
            .iter()
            .map(|p| [p.x, p.y, p.z].map(|v| (v * 1e9).round() as i64))
            .collect();
        theirs.sort();
        ours.sort();
        assert_eq!(ours, theirs, "{}", o.name);
    }
    // The pads' closing axis is horizontal and the approach axis too; the mount stands on the table
    // from z = 0.
    let Shape::Obb(mount) = g.obstacles().last().unwrap().shape else {
        panic!()
    };
    assert!(mount.min_z().abs() < 1e-12);
    let (tcp, _) = ref_fixed_gripper(&cell);
    assert!(
        (tcp.rotation * Vector3::z()).z.abs() < 1e-12
            && (tcp.rotation * Vector3::y()).z.abs() < 1e-12
    );
}
