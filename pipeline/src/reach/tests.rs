//! The reach stage on a hand-made box at the station: row order and yaws, feasible rows re-checked
//! by an independent path, infeasible rows by IK, thread-count determinism, input errors.

use super::tests_support::*;
use super::*;
use crate::reach::ReachRow;
use regrasp_query::kinematics::Arm;
use regrasp_query::math::{Pose, Quat, Vector3};

const FIXED: u32 = 2; // a grasp on the +x face, closing along z

/// Every grasp usable at each of the three placements, grasps in descending order.
fn every_pair(grasps: &[ReachGrasp]) -> Vec<(PlacementId, GraspId)> {
    (0..3u32)
        .flat_map(|p| {
            (0..grasps.len() as u32)
                .rev()
                .map(move |g| (PlacementId(p), GraspId(g)))
        })
        .collect()
}

/// The reach inputs of the test box: its collision box with these placements and grasps.
fn box_input<'a>(
    placements: &'a [PlacementRow],
    usable: &'a [(PlacementId, GraspId)],
    grasps: &'a [ReachGrasp],
) -> ReachInput<'a> {
    ReachInput {
        placements,
        usable,
        grasps,
        part_box: part(),
    }
}

fn run(cell: &Cell, params: &ReachParams) -> (Vec<PlacementRow>, Vec<ReachGrasp>, Vec<ReachRow>) {
    let placements = placements(cell, FIXED);
    let grasps = box_grasps();
    let usable = every_pair(&grasps);
    let input = box_input(&placements, &usable, &grasps);
    let rows = reach_rows(cell, &input, params).unwrap();
    (placements, grasps, rows)
}

#[test]
fn rows_come_in_placement_sample_grasp_order_with_the_sampled_yaws() {
    let cell = cell();
    let params = ReachParams {
        yaw_samples: 6.0,
        azimuth_samples: 4.0,
        ..ReachParams::default()
    };
    let (_, grasps, rows) = run(&cell, &params);
    let n = grasps.len();
    assert_eq!(rows.len(), (6 + 4 + 1) * n);
    let mut expected = Vec::new();
    for (p, samples) in [(0u32, 6u32), (1, 4), (2, 1)] {
        for s in 0..samples {
            for g in 0..n as u32 {
                expected.push((p, s, g, std::f64::consts::TAU * s as f64 / samples as f64));
            }
        }
    }
    for (r, (p, s, g, yaw)) in rows.iter().zip(expected) {
        assert_eq!((r.placement.0, r.sample, r.grasp.0), (p, s, g));
        assert!((r.yaw - yaw).abs() < 1e-15);
    }
}

#[test]
fn feasible_rows_hold_up_to_fk_and_an_independent_collision_check() {
    check_rows(&cell(), 50);
}

#[test]
fn with_obstacles_and_a_sideways_fixed_gripper_rows_hold_up_to_the_independent_check() {
    // The wall cell, the fixed gripper turned jaws sideways in memory (as an ablation does), its
    // body along the wall.
    let mut cell = Cell::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/wall.toml"),
    )
    .unwrap();
    cell.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    cell.station.fixed_gripper.yaw = -1.1071487 - std::f64::consts::FRAC_PI_2;
    cell.validate().unwrap();
    let reasons = check_rows(&cell, 30);
    // The wall and the feeder decide some rows: the arm or the gripper against them, or the part.
    let by = |what: &str| {
        reasons
            .iter()
            .filter(|(k, _)| k.ends_with(what))
            .map(|(_, v)| v)
            .sum::<usize>()
    };
    assert!(by("-wall") > 0 || by("-feeder") > 0, "{reasons:?}");
}

/// Every row of the hand-made box in `cell`: feasible rows by FK and an independent collision
/// check (the part's box against the cell's obstacles too), infeasible ones by IK or a reason of
/// the documented form; at least `min` of each. The reasons by count.
fn check_rows(cell: &Cell, min: usize) -> std::collections::BTreeMap<String, usize> {
    let cell = cell.clone();
    let blockers = cell_boxes(&cell);
    let arm = Arm::from_model(&cell.robot).unwrap();
    let (placements, grasps, rows) = run(&cell, &ReachParams::default());
    let [sx, sy] = cell.station.position;
    let (mut feasible, mut infeasible) = (0, 0);
    for r in &rows {
        let p = &placements[r.placement.0 as usize];
        let g = &grasps[r.grasp.0 as usize];
        // world_T_object = translation to the station, then the turn about its vertical axis.
        let turn = Pose::from_parts(
            nalgebra::Translation3::new(sx, sy, 0.0),
            Quat::from_axis_angle(&Vector3::z_axis(), r.yaw),
        );
        let object = turn * p.station_t_object;
        let grasp_tcp = object * g.object_t_tcp;
        let approach_tcp = grasp_tcp * Pose::translation(0.0, 0.0, -cell.approach_distance);
        let lift_tcp = Pose::translation(0.0, 0.0, cell.lift_height) * grasp_tcp;
        let flange_t_tcp = Pose::translation(0.0, 0.0, cell.gripper.tcp_offset);
        match &r.reason {
            None => {
                feasible += 1;
                let fixed_jaw = p
                    .fixed_grasp
                    .map_or(0.0, |f| grasps[f.0 as usize].jaw_width);
                let (boxes, pin) = obstacles(&cell, p.support, fixed_jaw);
                let rest = part().transformed(&object);
                let lifted =
                    part().transformed(&(Pose::translation(0.0, 0.0, cell.lift_height) * object));
                let poses = [
                    (approach_tcp, cell.gripper.stroke_max, rest, false),
                    (grasp_tcp, g.jaw_width, rest, false),
                    (lift_tcp, g.jaw_width, lifted, true),
                ];
                for b in &blockers {
                    assert!(
                        !regrasp_query::collide::obb_obb::intersects(&rest, b, 0.0),
                        "{r:?}: the part in an obstacle"
                    );
                    assert!(
                        !regrasp_query::collide::obb_obb::intersects(&lifted, b, 0.0),
                        "{r:?}: the lifted part in an obstacle"
                    );
                }
                for (q, (tcp, jaw, part_box, carried)) in r.joints.iter().zip(poses) {
                    let fk = arm.fk(q) * flange_t_tcp;
                    let err = (fk.translation.vector - tcp.translation.vector).norm()
                        + fk.rotation.angle_to(&tcp.rotation);
                    assert!(err < 1e-9, "{r:?}: FK off by {err:e}");
                    assert!(cell.robot.limits.contains(q));
                    assert_eq!(arm.branch_of(q).index() as u32, r.branch);
                    assert!(
                        !touches(&cell, &arm, q, jaw, &boxes, pin, &part_box, carried),
                        "{r:?} touches"
                    );
                }
            }
            Some(why) => {
                infeasible += 1;
                assert!(r.joints.iter().flatten().all(|v| v.is_nan()));
                let (pose, what) = why.split_once(": ").expect("pose: failure");
                assert!(["approach", "grasp", "lift"].contains(&pose), "{why}");
                if what == "unreachable" || what == "joint limits" {
                    let tcp = match pose {
                        "approach" => approach_tcp,
                        "grasp" => grasp_tcp,
                        _ => lift_tcp,
                    };
                    assert!(
                        arm.ik(&(tcp * flange_t_tcp.inverse())).is_empty(),
                        "{why} but IK solves"
                    );
                } else {
                    assert!(
                        what == "no common branch" || what.starts_with("collision "),
                        "{why}"
                    );
                }
            }
        }
    }
    assert!(
        feasible >= min && infeasible >= min,
        "{feasible} feasible, {infeasible} infeasible"
    );
    let s = ReachSummary::of(&placements, &rows);
    println!("{s}");
    assert_eq!(s.rows(), rows.len());
    assert_eq!(
        s.supports.iter().map(|t| t.feasible).sum::<usize>(),
        feasible
    );
    assert_eq!(s.reasons.values().sum::<usize>(), infeasible);
    assert!(s.supports.iter().all(|t| t.rows > 0));
    s.reasons.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

#[test]
fn the_rows_do_not_depend_on_the_thread_count() {
    let cell = cell();
    let at = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let rows = pool.install(|| run(&cell, &ReachParams::default()).2);
        // Bit patterns, so that NaN joints compare equal.
        rows.iter()
            .map(|r| {
                (
                    r.placement,
                    r.sample,
                    r.yaw.to_bits(),
                    r.grasp,
                    r.reason.clone(),
                    r.branch,
                    r.joints.map(|q| q.map(f64::to_bits)),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(at(1), at(2));
}

#[test]
fn bad_inputs_are_named() {
    let cell = cell();
    let mut placements = placements(&cell, FIXED);
    let grasps = box_grasps();
    let params = ReachParams::default();
    let call = |placements: &[PlacementRow], usable: &[(PlacementId, GraspId)]| {
        let input = ReachInput {
            placements,
            usable,
            grasps: &grasps,
            part_box: part(),
        };
        reach_rows(&cell, &input, &params)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let e = call(&placements, &[(PlacementId(0), GraspId(99))]);
    assert!(e.contains("grasp 99") && e.contains("no such grasp"), "{e}");
    let e = call(&placements, &[(PlacementId(7), GraspId(0))]);
    assert!(e.contains("placement 7"), "{e}");
    let e = call(
        &placements,
        &[(PlacementId(1), GraspId(3)), (PlacementId(1), GraspId(3))],
    );
    assert!(e.contains("listed twice"), "{e}");
    placements[2].fixed_grasp = Some(GraspId(500));
    let e = call(&placements, &[]);
    assert!(e.contains("placement 2") && e.contains("500"), "{e}");
    let bad = ReachParams {
        azimuth_samples: 0.0,
        ..params
    };
    let input = ReachInput {
        placements: &placements[..2],
        usable: &[],
        grasps: &grasps,
        part_box: part(),
    };
    assert!(reach_rows(&cell, &input, &bad)
        .unwrap_err()
        .to_string()
        .contains("azimuth_samples"));
}

#[test]
fn the_part_box_is_the_mesh_bounds() {
    let mesh =
        crate::mesh::tests_support::box_mesh(0.04, 0.06, 0.02, Vector3::new(0.01, -0.02, 0.03));
    let b = part_box(&mesh);
    let c = b.pose.translation.vector;
    assert!((c - Vector3::new(0.01, -0.02, 0.03)).norm() < 1e-15);
    assert!((b.half - Vector3::new(0.02, 0.03, 0.01)).norm() < 1e-15);
    assert_eq!(b.pose.rotation, Quat::identity());
}

/// The timed run gives the same rows, with a time for each support that has rows and none for a
/// support without.
#[test]
fn timing_per_support_changes_no_row() {
    let cell = cell();
    let params = ReachParams::default();
    let (placements, grasps, rows) = run(&cell, &params);
    let usable = every_pair(&grasps);
    let input = box_input(&placements, &usable, &grasps);
    let (timed, seconds) = super::run(&cell, &input, &params).unwrap();
    // Compared as text: infeasible rows hold NaN joints, which are not equal to themselves.
    let text = |r: &[ReachRow]| format!("{r:?}");
    assert!(text(&timed) == text(&rows), "the timed rows differ");
    assert!(seconds.iter().all(|&s| s > 0.0), "{seconds:?}");
    // Only the plane placement's pairs: the pin and the gripper took no time.
    let plane: Vec<_> = usable.iter().copied().filter(|(p, _)| p.0 == 0).collect();
    let input = ReachInput {
        usable: &plane,
        ..input
    };
    let (only, seconds) = super::run(&cell, &input, &params).unwrap();
    assert!(
        text(&only) == text(&rows[..only.len()]),
        "the plane's rows differ"
    );
    assert!(
        seconds[0] > 0.0 && seconds[1] == 0.0 && seconds[2] == 0.0,
        "{seconds:?}"
    );
}
