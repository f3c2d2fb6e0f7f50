//! The pick checker against a brute force over every combination of IK solutions, with the
//! reference collision test, on random picks around the station and in the workspace.

use super::test_support::*;
use super::*;
use crate::kinematics::{Arm, IkSolution};
use crate::math::{Pose, Vector3};
use crate::shapes::Obb;
use crate::support::Support;
use std::collections::BTreeMap;

/// The reference answer: the grasp solution nearest home among those with some collision-free
/// approach and lift solution on its branch; none when the part, at rest or lifted, touches one
/// of `blockers` (the cell's obstacles).
#[allow(clippy::too_many_arguments)]
fn brute_force(
    cell: &crate::cell::Cell,
    arm: &Arm,
    obstacles: &[RefObstacle],
    blockers: &[Obb],
    world_t_object: &Pose,
    part: &Obb,
    object_t_tcp: &Pose,
    jaw: f64,
) -> Option<(IkSolution, [[f64; 6]; 3])> {
    let p = PickParams::default();
    let tcp = ref_tcp_poses(cell, world_t_object, object_t_tcp);
    let tcp_t_flange = Pose::translation(0.0, 0.0, -cell.gripper.tcp_offset);
    let sols: Vec<Vec<IkSolution>> = tcp
        .iter()
        .map(|t| arm.ik(&(t * tcp_t_flange)).iter().copied().collect())
        .collect();
    let rest = Obb {
        pose: world_t_object * part.pose,
        half: part.half,
    };
    let mut lifted = rest;
    lifted.pose.translation.vector.z += cell.lift_height;
    if blockers.iter().any(|b| {
        crate::collide::obb_obb::intersects(&rest, b, 0.0)
            || crate::collide::obb_obb::intersects(&lifted, b, 0.0)
    }) {
        return None;
    }
    let widths = [cell.gripper.open_width(jaw), jaw, jaw];
    let parts = [(rest, false), (rest, false), (lifted, true)];
    let free: Vec<Vec<bool>> = (0..3)
        .map(|i| {
            sols[i]
                .iter()
                .map(|s| {
                    !ref_collides(
                        cell,
                        arm,
                        &p,
                        obstacles,
                        &s.joints,
                        widths[i],
                        Some(parts[i]),
                    )
                })
                .collect()
        })
        .collect();
    // The ±2π copies of a branch share their geometry: the same verdict (what the checker relies on).
    for i in 0..3 {
        for (a, fa) in sols[i].iter().zip(&free[i]) {
            for (b, fb) in sols[i].iter().zip(&free[i]) {
                if a.branch == b.branch {
                    assert_eq!(fa, fb, "copies {:?} and {:?} disagree", a.joints, b.joints);
                }
            }
        }
    }
    let mut best: Option<(f64, IkSolution)> = None;
    for (g, fg) in sols[1].iter().zip(&free[1]) {
        let combos = sols[0]
            .iter()
            .zip(&free[0])
            .filter(|(a, _)| a.branch == g.branch)
            .flat_map(|(_, fa)| {
                sols[2]
                    .iter()
                    .zip(&free[2])
                    .filter(|(l, _)| l.branch == g.branch)
                    .map(move |(_, fl)| *fa && *fl)
            });
        let feasible = *fg && combos.into_iter().any(|ok| ok);
        let d = ref_home_distance(&g.joints, &cell.robot.home);
        if feasible && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, *g));
        }
    }
    best.map(|(_, g)| {
        let a = nearest_same_branch(&sols[0], &g).unwrap().joints;
        let l = nearest_same_branch(&sols[2], &g).unwrap().joints;
        (g, [a, g.joints, l])
    })
}

/// Random picks around the station and in the workspace of `cell`, each answered by the checker and
/// the brute force: the same verdict and the same joints. Returns the feasible count and the
/// failures by kind.
fn against_brute_force(
    cell: &crate::cell::Cell,
    seed: u64,
    trials: usize,
) -> (usize, BTreeMap<String, usize>) {
    let arm = Arm::from_model(&cell.robot).unwrap();
    let checker = PickChecker::new(cell).unwrap();
    let mut ws = Workspace::default();
    let mut rng = Rng(seed);
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut feasible = 0;
    let blockers = cell_obstacles(cell);
    for trial in 0..trials {
        let (support, name) = [
            (Support::Plane, "plane"),
            (Support::Pin, "pin"),
            (Support::Gripper, "gripper"),
        ][trial % 3];
        let fixed_jaw = rng.uniform(0.005, 0.08);
        let scene = Scene::for_station(cell, support, Some(fixed_jaw)).unwrap();
        let mut obstacles = station_obstacles(cell, name, fixed_jaw);
        obstacles.extend(blockers.iter().map(|b| RefObstacle::Box(*b)));
        let [sx, sy] = cell.station.position;
        let (x, y) = if rng.uniform(0.0, 1.0) < 0.6 {
            (sx + rng.uniform(-0.1, 0.1), sy + rng.uniform(-0.1, 0.1))
        } else {
            (rng.uniform(-0.2, 0.8), rng.uniform(-0.7, 0.7))
        };
        // The approach axis mostly points down (as picks from a table do), sometimes up.
        let dir = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 0.3),
        )
        .normalize();
        let turn = nalgebra::UnitQuaternion::from_axis_angle(
            &nalgebra::Unit::new_normalize(dir),
            rng.uniform(-3.2, 3.2),
        );
        let tilt = nalgebra::UnitQuaternion::rotation_between(&Vector3::z(), &dir)
            .unwrap_or_else(|| rng.rotation());
        let world_t_tcp = Pose::from_parts(
            nalgebra::Translation3::new(x, y, rng.uniform(0.01, 0.35)),
            turn * tilt,
        );
        let offset = Vector3::new(
            rng.uniform(-0.02, 0.02),
            rng.uniform(-0.02, 0.02),
            rng.uniform(-0.02, 0.02),
        );
        let world_t_object = Pose::from_parts(
            (world_t_tcp.translation.vector + offset).into(),
            rng.rotation(),
        );
        let object_t_tcp = world_t_object.inverse() * world_t_tcp;
        let size = if rng.uniform(0.0, 1.0) < 0.3 {
            0.15
        } else {
            0.04
        };
        let h = Vector3::new(
            rng.uniform(0.005, size),
            rng.uniform(0.005, size),
            rng.uniform(0.005, size),
        );
        let part = Obb::from_min_max(-h, h);
        let jaw = rng.uniform(0.0, 0.085);
        let got = checker.check(&mut ws, &scene, &world_t_object, &part, &object_t_tcp, jaw);
        let want = brute_force(
            cell,
            &arm,
            &obstacles,
            &blockers,
            &world_t_object,
            &part,
            &object_t_tcp,
            jaw,
        );
        match (&got, &want) {
            (Ok(sol), Some((g, joints))) => {
                feasible += 1;
                assert_eq!(sol.branch, g.branch.index() as u32);
                for (pose, want) in PickPose::ALL.iter().zip(joints) {
                    let have = sol.joints(*pose);
                    assert!(
                        (0..6).all(|i| (have[i] - want[i]).abs() < 1e-9),
                        "trial {trial} {pose:?}: {have:?} vs {want:?}"
                    );
                }
            }
            (Err(e), None) => {
                // Which pose a failure names: the grasp when it has no solution; else the
                // approach, then the lift, when it has none on any of the grasp's branches
                // (with the reason of its own solve); else a candidate's own failure.
                let tcp = ref_tcp_poses(cell, &world_t_object, &object_t_tcp);
                let tcp_t_flange = Pose::translation(0.0, 0.0, -cell.gripper.tcp_offset);
                let sols: Vec<Vec<IkSolution>> = tcp
                    .iter()
                    .map(|t| arm.ik(&(t * tcp_t_flange)).iter().copied().collect())
                    .collect();
                let on_grasp_branch = |i: usize| {
                    sols[i]
                        .iter()
                        .any(|s| sols[1].iter().any(|g| g.branch == s.branch))
                };
                let blocked = matches!(&e.failure, Failure::Collision(c) if &*c.part == "part");
                if !blocked && !sols[1].is_empty() {
                    let named = if !on_grasp_branch(0) {
                        Some(PickPose::Approach)
                    } else if !on_grasp_branch(2) {
                        Some(PickPose::Lift)
                    } else {
                        None
                    };
                    if let Some(pose) = named {
                        assert_eq!(e.pose, pose, "trial {trial}: {e}");
                        assert!(
                            matches!(e.failure, Failure::Unreachable | Failure::JointLimits),
                            "trial {trial}: {e}"
                        );
                    } else {
                        assert!(
                            matches!(e.failure, Failure::Collision(_) | Failure::NoCommonBranch),
                            "trial {trial}: {e}"
                        );
                    }
                }
                let kind = match &e.failure {
                    Failure::Collision(c) => format!(
                        "{}: collision {}with {}",
                        e.pose.name(),
                        if &*c.part == "part" {
                            "of the part "
                        } else {
                            ""
                        },
                        c.obstacle
                    ),
                    _ => e.to_string(),
                };
                *reasons.entry(kind).or_default() += 1;
            }
            _ => panic!("trial {trial} ({name}): checker {got:?}, brute force {want:?}"),
        }
    }
    println!("{feasible} feasible; {reasons:?}");
    (feasible, reasons)
}

#[test]
fn the_choice_is_the_feasible_configuration_nearest_home() {
    let (feasible, reasons) = against_brute_force(&cell(), 77, 900);
    // The sample exercises both answers and the main kinds of failure.
    assert!(feasible >= 100, "{feasible} feasible");
    for kind in [
        "grasp: unreachable",
        "grasp: collision with table",
        "grasp: collision with part",
    ] {
        assert!(
            reasons.get(kind).copied().unwrap_or(0) >= 5,
            "{kind}: {reasons:?}"
        );
    }
    let station: usize = reasons
        .iter()
        .filter(|(k, _)| k.contains("pin") || k.contains("fixed") || k.contains("mount"))
        .map(|(_, v)| v)
        .sum();
    assert!(station >= 10, "{reasons:?}");
}

#[test]
fn with_obstacles_and_a_sideways_fixed_gripper_the_choice_is_still_the_brute_forces() {
    // The wall cell, its fixed gripper turned jaws sideways in memory (as an ablation does),
    // facing the robot.
    let mut cell = cell_named("wall.toml");
    cell.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    cell.station.fixed_gripper.yaw = 2.0;
    let (feasible, reasons) = against_brute_force(&cell, 78, 900);
    assert!(feasible >= 100, "{feasible} feasible");
    let count = |f: &dyn Fn(&str) -> bool| {
        reasons
            .iter()
            .filter(|(k, _)| f(k))
            .map(|(_, v)| v)
            .sum::<usize>()
    };
    // The arm or gripper against the wall and the feeder, the part against them, and the tilted
    // fixed gripper's boxes and mount: each decided the same way by both.
    assert!(
        count(&|k| !k.contains("of the part") && k.ends_with("wall")) >= 5,
        "{reasons:?}"
    );
    assert!(
        count(&|k| !k.contains("of the part") && k.ends_with("feeder")) >= 1,
        "{reasons:?}"
    );
    assert!(count(&|k| k.contains("of the part")) >= 5, "{reasons:?}");
    assert!(
        count(&|k| k.contains("fixed") || k.contains("mount")) >= 5,
        "{reasons:?}"
    );
}
