//! Tests of the gripper placements and the usable-grasp lists: poses re-derived, and every pair
//! judged again by brute-force point sampling of the gripper boxes against the table, the pin and
//! the fixed gripper (a usable pair must show no sample inside; a rejected one must show samples
//! inside or within the sampling spacing).

use super::tests::part_of;
use super::tests_support::{box_solid, default_cell, Rng};
use super::usable::swept_open_boxes;
use super::*;
use regrasp_query::cell::Cell;
use regrasp_query::ids::GraspId;
use regrasp_query::math::{Point3, Pose, Real, Vector3};
use regrasp_query::shapes::Obb;

/// Random grasps around the origin: random TCP orientation, position within `spread`, jaw width
/// in the stroke.
fn random_grasps(rng: &mut Rng, n: usize, spread: Real) -> Vec<GraspRef> {
    (0..n)
        .map(|i| GraspRef {
            id: GraspId(i as u32),
            object_t_tcp: Pose::new(
                Vector3::new(
                    rng.uniform(-spread, spread),
                    rng.uniform(-spread, spread),
                    rng.uniform(-spread, spread),
                ),
                rng.unit_vector() * rng.uniform(0.0, std::f64::consts::PI),
            ),
            jaw_width: rng.uniform(0.0, 0.085),
        })
        .collect()
}

/// A grid of points over a box (faces and inside), `n` steps per axis, and its spacing.
fn box_grid(b: &Obb, n: usize) -> (Vec<Point3>, Real) {
    let mut out = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            for k in 0..=n {
                let f = |m: usize, h: Real| (2.0 * m as Real / n as Real - 1.0) * h;
                out.push(b.pose * Point3::new(f(i, b.half.x), f(j, b.half.y), f(k, b.half.z)));
            }
        }
    }
    (out, 2.0 * b.half.max() / n as Real)
}

/// The gripper of a grasp as boxes in the station frame: closed at its width, then the open
/// boxes swept along the approach.
fn robot_boxes(cell: &Cell, p: &Placement, g: &GraspRef) -> Vec<Obb> {
    let closed = cell.gripper.boxes(g.jaw_width);
    closed
        .iter()
        .chain(swept_open_boxes(cell, g.jaw_width).iter())
        .map(|b| b.transformed(&(p.station_t_object * g.object_t_tcp)))
        .collect()
}

/// How deep a point is inside a box (negative outside: minus the largest axis excess).
fn depth(b: &Obb, q: &Point3) -> Real {
    let l = b.pose.inverse_transform_point(q);
    (0..3)
        .map(|i| b.half[i] - l[i].abs())
        .fold(Real::INFINITY, Real::min)
}

/// The fixed gripper's TCP and its mount in the station frame, from the cell's numbers: the
/// TCP's axes x = y × z, the closing axis y = (-sin yaw, cos yaw, 0), the approach axis
/// z = (cos yaw sin tilt, sin yaw sin tilt, cos tilt); the mount the vertical column whose
/// footprint centre is (tcp_offset + side / 2) sin tilt behind the TCP, from the table up to
/// side / 2 sin tilt above the flange centre.
fn fixed_gripper(cell: &Cell) -> (Pose, Obb) {
    let f = &cell.station.fixed_gripper;
    let (sy, cy) = f.yaw.sin_cos();
    let (st, ct) = f.tilt.sin_cos();
    let (y, z) = (
        Vector3::new(-sy, cy, 0.0),
        Vector3::new(cy * st, sy * st, ct),
    );
    let r = nalgebra::Rotation3::from_basis_unchecked(&[y.cross(&z), y, z]);
    let tcp = Pose::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, f.tcp_height),
        nalgebra::UnitQuaternion::from_rotation_matrix(&r),
    );
    let (o, half) = (cell.gripper.tcp_offset, f.mount_side / 2.0);
    let back = (o + half) * st;
    let top = f.tcp_height - o * ct + half * st;
    let mount = Obb {
        pose: Pose::from_parts(
            nalgebra::Translation3::new(-back * cy, -back * sy, top / 2.0),
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), f.yaw),
        ),
        half: Vector3::new(half, half, top / 2.0),
    };
    (tcp, mount)
}

/// The cell's obstacles in the station frame (the station frame is the world's moved to the
/// station position), from their numbers.
fn obstacle_boxes(cell: &Cell) -> Vec<Obb> {
    let [sx, sy] = cell.station.position;
    cell.obstacles
        .iter()
        .map(|o| Obb {
            pose: Pose::from_parts(
                nalgebra::Translation3::new(o.centre[0] - sx, o.centre[1] - sy, o.centre[2]),
                nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), o.yaw),
            ),
            half: o.half_extents.into(),
        })
        .collect()
}

/// The wall cell with its fixed gripper turned jaws sideways in memory (as an ablation does), the
/// gripper's body along the wall.
fn sideways_wall_cell() -> Cell {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/wall.toml");
    let mut cell = Cell::from_file(&path).unwrap();
    cell.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    cell.station.fixed_gripper.yaw = -1.1071487 - std::f64::consts::FRAC_PI_2;
    cell.validate().unwrap();
    cell
}

/// Brute-force depth of the worst sample of the robot's boxes in the support (and the table),
/// positive when a sample is inside something.
fn worst_penetration(
    cell: &Cell,
    p: &Placement,
    g: &GraspRef,
    params: &PlacementParams,
) -> (Real, Real) {
    let fixed: Vec<Obb> = match &p.origin {
        Origin::Grasp { jaw_width, .. } => {
            let (tcp, mount) = fixed_gripper(cell);
            let mut v: Vec<Obb> = cell
                .gripper
                .boxes(*jaw_width)
                .iter()
                .map(|b| b.transformed(&tcp))
                .collect();
            v.push(mount);
            // The cell's obstacles, tested at gripper placements only (the reach stage tests them
            // at the plane and pin placements' yaw samples).
            v.extend(obstacle_boxes(cell));
            v
        }
        _ => Vec::new(),
    };
    let (r, h) = (cell.station.pin.radius, cell.station.pin.height);
    let mut worst: Real = Real::NEG_INFINITY;
    let mut spacing: Real = 0.0;
    for b in robot_boxes(cell, p, g) {
        let (pts, s) = box_grid(&b, 16);
        spacing = spacing.max(s);
        for q in &pts {
            worst = worst.max(params.grasp_table_clearance - q.z);
            if p.support == Support::Pin && q.z >= 0.0 && q.z <= h {
                worst = worst.max(r - q.x.hypot(q.y));
            }
            for f in &fixed {
                worst = worst.max(depth(f, q));
            }
        }
    }
    (worst, spacing)
}

#[test]
fn usable_grasps_are_collision_free_by_point_sampling() {
    usable_by_point_sampling(&default_cell());
}

#[test]
fn with_obstacles_and_a_sideways_fixed_gripper_usable_grasps_are_collision_free_by_point_sampling()
{
    let stats = usable_by_point_sampling(&sideways_wall_cell());
    assert!(stats.rejected_obstacle > 0, "{stats:?}");
}

/// Usable pairs of a box's placements in `cell`, each judged again by point sampling.
fn usable_by_point_sampling(cell: &Cell) -> UsableStats {
    let cell = cell.clone();
    let params = PlacementParams::default();
    let mut rng = Rng::new(21);
    let v = box_solid(0.03, 0.04, 0.05, Vector3::zeros());
    let part = part_of(&v);
    let mut placements = plane_placements(&part, &params).0;
    placements.extend(
        pin_placements(&part, &cell.station, &params)
            .0
            .into_iter()
            .step_by(40),
    );
    let fixed = random_grasps(&mut rng, 40, 0.01);
    placements.extend(
        gripper_placements(&part, &cell, &fixed, &params)
            .unwrap()
            .0
            .into_iter()
            .take(6),
    );
    let grasps = random_grasps(&mut rng, 150, 0.03);
    let (usable, stats) = usable_grasps(&cell, &placements, &grasps, &params).unwrap();
    assert_eq!(stats.usable as usize, usable.len());
    assert_eq!(
        stats.pairs,
        stats.usable
            + stats.rejected_table
            + stats.rejected_support
            + stats.rejected_pads
            + stats.rejected_obstacle
    );
    assert!(
        usable.windows(2).all(|w| w[0] < w[1]),
        "sorted by placement then grasp"
    );
    let ok: std::collections::BTreeSet<(u32, u32)> =
        usable.iter().map(|u| (u.placement, u.grasp)).collect();
    let mut seen = [0usize; 2];
    for (pi, p) in placements.iter().enumerate() {
        for (gi, g) in grasps.iter().enumerate() {
            let (worst, spacing) = worst_penetration(&cell, p, g, &params);
            if ok.contains(&(pi as u32, gi as u32)) {
                assert!(
                    worst <= 1e-9,
                    "{:?} placement {pi} grasp {gi}: usable but a sample is {worst} m deep",
                    p.support
                );
                seen[0] += 1;
            } else if worst < 0.0 {
                // Rejected without a sample inside: it must be the pads' clearance, or a contact
                // finer than the sampling.
                assert!(
                    worst > -spacing - params.pad_clearance * 2.0,
                    "{:?} placement {pi} grasp {gi}: rejected but {worst} m clear",
                    p.support
                );
                seen[1] += 1;
            } else {
                seen[1] += 1;
            }
        }
    }
    assert!(seen[0] > 100 && seen[1] > 100, "{seen:?}");
    for s in [Support::Plane, Support::Pin, Support::Gripper] {
        assert!(
            usable
                .iter()
                .any(|u| placements[u.placement as usize].support == s),
            "{s}: some grasp usable"
        );
    }
    stats
}

#[test]
fn gripper_placements_hold_the_part_at_the_fixed_tcp_and_drop_deep_grasps() {
    let cell = default_cell();
    let params = PlacementParams::default();
    // A long bar held across its 30 mm width from the side: its long axis along the approach
    // reaches into the palm when the TCP is at its middle, not when the TCP is near its far end.
    // TCP frame: closing y along object x, approach z along object -z.
    let (v, grasps) = held_bar();
    let part = part_of(&v);
    let (placed, stats) = gripper_placements(&part, &cell, &grasps, &params).unwrap();
    assert_eq!(stats.rejected_mount, 1, "{stats:?}");
    assert_eq!(placed.len(), 1);
    let p = &placed[0];
    assert!(
        matches!(
            p.origin,
            Origin::Grasp { grasp: GraspId(1), jaw_width, hold } if jaw_width == 0.03 && hold >= params.grip_safety_factor
        ),
        "{:?}",
        p.origin
    );
    let tcp = p.station_t_object * grasps[1].object_t_tcp;
    let want = super::gripper::station_t_fixed_tcp(&cell);
    assert!((tcp.to_homogeneous() - want.to_homogeneous()).norm() < 1e-12);
    // Held 10 mm from its end, the bar reaches 15 cm up from the TCP and 10 mm down.
    let low = v
        .mesh
        .vertices
        .iter()
        .map(|q| (p.station_t_object * q).z)
        .fold(Real::INFINITY, Real::min);
    assert!(
        (low - (cell.station.fixed_gripper.tcp_height - 0.01)).abs() < 1e-12,
        "{low}"
    );
    // A bad jaw width is an error naming the grasp.
    let mut bad = grasps[1];
    bad.jaw_width = 0.2;
    let e = gripper_placements(&part, &cell, &[bad], &params)
        .unwrap_err()
        .to_string();
    assert!(e.contains("grasp 1") && e.contains("0.2"), "{e}");
}

#[test]
fn a_held_part_reaching_down_to_the_table_is_dropped() {
    let cell = default_cell();
    let params = PlacementParams::default();
    // A 400 x 10 x 50 mm plate gripped across its thickness near one corner, its long side
    // pointing 45 deg down beside the gripper's base and mount: its far end goes 0.28 m below the
    // TCP, which is 0.25 m above the table.
    let v = box_solid(0.4, 0.01, 0.05, Vector3::zeros());
    let part = part_of(&v);
    let object_r_tcp =
        nalgebra::UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -std::f64::consts::FRAC_PI_4);
    let g = GraspRef {
        id: GraspId(0),
        object_t_tcp: Pose::from_parts(
            nalgebra::Translation3::new(-0.195, 0.0, -0.02),
            object_r_tcp,
        ),
        jaw_width: 0.01,
    };
    let (placed, stats) = gripper_placements(&part, &cell, &[g], &params).unwrap();
    assert!(
        placed.is_empty() && stats.rejected_table == 1 && stats.rejected_mount == 0,
        "{stats:?}"
    );
    // Shorter, it stays clear of everything.
    let short = box_solid(0.2, 0.01, 0.05, Vector3::new(-0.1, 0.0, 0.0));
    let (placed, stats) = gripper_placements(&part_of(&short), &cell, &[g], &params).unwrap();
    assert_eq!(placed.len(), 1, "{stats:?}");
}

#[test]
fn place_orders_the_supports_and_does_not_depend_on_the_thread_count() {
    let cell = default_cell();
    let params = PlacementParams::default();
    let mut rng = Rng::new(8);
    let v = box_solid(0.03, 0.04, 0.05, Vector3::zeros());
    let part = part_of(&v);
    let fixed = random_grasps(&mut rng, 30, 0.01);
    let robot = random_grasps(&mut rng, 60, 0.03);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| super::run(&part, &cell, &fixed, &robot, &params).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
    let order: Vec<Support> = a.placements.iter().map(|p| p.support).collect();
    assert!(
        order.windows(2).all(|w| w[0] <= w[1]),
        "plane, then pin, then gripper"
    );
    let s = &a.stats;
    assert_eq!(
        a.placements.len() as u64,
        s.plane.kept + s.pin.kept + s.gripper.kept
    );
    assert_eq!(s.usable.pairs, (a.placements.len() * robot.len()) as u64);
    // A subset of the fixed grasps gives the matching subset of gripper placements and pairs.
    let half: Vec<GraspRef> = fixed.iter().step_by(2).copied().collect();
    let c = super::run(&part, &cell, &half, &robot, &params).unwrap();
    let grip = |set: &PlacementSet| -> Vec<(GraspId, Vec<u32>)> {
        set.placements
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match p.origin {
                Origin::Grasp { grasp, .. } => Some((
                    grasp,
                    set.usable
                        .iter()
                        .filter(|u| u.placement as usize == i)
                        .map(|u| u.grasp)
                        .collect(),
                )),
                _ => None,
            })
            .collect()
    };
    let all = grip(&a);
    for entry in grip(&c) {
        assert!(all.contains(&entry), "{:?}", entry.0);
    }
    assert!(s
        .describe()
        .iter()
        .any(|(k, v)| *k == "usable.usable" && *v == a.usable.len() as u64));
}

/// A 30 x 30 x 160 mm bar held across its width, the TCP 7 cm from its centre towards one end and
/// the approach towards the centre (so the centre of mass lies 7 cm along the approach axis), and
/// the same grasp at the centre, whose bar end reaches into the palm.
fn held_bar() -> (crate::mesh::Validated, [GraspRef; 2]) {
    let v = box_solid(0.03, 0.03, 0.16, Vector3::zeros());
    let rot = nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[
        Vector3::y(),
        Vector3::x(),
        -Vector3::z(),
    ]));
    let grasp = |id, z: Real| GraspRef {
        id: GraspId(id),
        object_t_tcp: Pose::from_parts(
            nalgebra::Translation3::new(0.0, 0.0, z),
            nalgebra::UnitQuaternion::from_rotation_matrix(&rot),
        ),
        jaw_width: 0.03,
    };
    (v, [grasp(0, 0.0), grasp(1, 0.07)])
}

#[test]
fn a_sideways_fixed_gripper_holds_the_part_at_its_tilted_tcp_and_the_weight_twists_it() {
    let (v, grasps) = held_bar();
    let part = part_of(&v);
    let params = PlacementParams::default();
    let mass = 0.03 * 0.03 * 0.16 * params.density;
    let (w, friction) = (9.81 * mass, 2.0 * params.pad_friction * params.grip_force);
    let up = default_cell();
    let mut side = default_cell();
    side.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    side.validate().unwrap();
    // Jaws up the centre of mass is straight above the TCP: no twist, the pads hold the weight
    // across them. Sideways it is 7 cm out along the horizontal approach axis: a twist of
    // 0.07 m x the weight about the closing axis (world y, yaw 0).
    let want = [
        friction / w,
        1.0 / (w / friction + 0.07 * w / (friction * params.pad_torsion_radius)),
    ];
    for (cell, want) in [(&up, want[0]), (&side, want[1])] {
        let (placed, stats) = gripper_placements(&part, cell, &grasps, &params).unwrap();
        assert_eq!((stats.rejected_mount, placed.len()), (1, 1), "{stats:?}");
        let p = &placed[0];
        let Origin::Grasp {
            grasp: GraspId(1),
            hold,
            ..
        } = p.origin
        else {
            panic!("{:?}", p.origin)
        };
        assert!((hold - want).abs() < 1e-9 * want, "{hold} vs {want}");
        // The part is held at the fixed TCP built from the cell's numbers.
        let tcp = p.station_t_object * grasps[1].object_t_tcp;
        let (fixed, _) = fixed_gripper(cell);
        assert!((tcp.to_homogeneous() - fixed.to_homogeneous()).norm() < 1e-12);
    }
    assert!(
        want[1] < 2.0 && want[1] > params.grip_safety_factor,
        "{want:?}"
    );
    // Sideways the bar lies level at the TCP's height, reaching 15 cm along +x.
    let (placed, _) = gripper_placements(&part, &side, &grasps, &params).unwrap();
    let zs: Vec<Real> = v
        .mesh
        .vertices
        .iter()
        .map(|q| (placed[0].station_t_object * q).z)
        .collect();
    let xs: Vec<Real> = v
        .mesh
        .vertices
        .iter()
        .map(|q| (placed[0].station_t_object * q).x)
        .collect();
    let h = side.station.fixed_gripper.tcp_height;
    assert!(zs.iter().all(|z| (z - h).abs() <= 0.015 + 1e-12));
    assert!((xs.iter().cloned().fold(Real::NEG_INFINITY, Real::max) - 0.15).abs() < 1e-12);
    // At 80 N the sideways hold falls under the safety factor and the part slips; jaws up holds.
    let weak = PlacementParams {
        grip_force: 80.0,
        ..params
    };
    let (placed, stats) = gripper_placements(&part, &side, &grasps, &weak).unwrap();
    assert!(placed.is_empty() && stats.rejected_slip == 1, "{stats:?}");
    assert_eq!(
        gripper_placements(&part, &up, &grasps, &weak)
            .unwrap()
            .0
            .len(),
        1
    );
}

#[test]
fn a_held_part_reaching_into_a_cell_obstacle_is_dropped() {
    let (v, grasps) = held_bar();
    let part = part_of(&v);
    let params = PlacementParams::default();
    // Jaws up the held bar reaches from 1 cm below the TCP to 15 cm above it (0.40 m up): a hood
    // over the station from 0.38 m meets it; from 0.41 m it does not.
    let hood = |bottom: f64| {
        let mut cell = default_cell();
        let [x, y] = cell.station.position;
        cell.obstacles.push(regrasp_query::cell::BoxObstacle {
            name: "hood".into(),
            centre: [x, y, bottom + 0.02],
            half_extents: [0.05, 0.05, 0.02],
            yaw: 0.3,
        });
        cell.validate().unwrap();
        cell
    };
    let (placed, stats) = gripper_placements(&part, &hood(0.38), &grasps, &params).unwrap();
    assert!(
        placed.is_empty() && stats.rejected_obstacle == 1 && stats.rejected_mount == 1,
        "{stats:?}"
    );
    let (placed, stats) = gripper_placements(&part, &hood(0.41), &grasps, &params).unwrap();
    assert!(
        placed.len() == 1 && stats.rejected_obstacle == 0,
        "{stats:?}"
    );
}

/// The filtered check against the old one, which runs every pair through the exact tests
/// (`tests_usable_reference`): the same usable pairs and the same counts, on a box and an L prism,
/// at the reference cell, at the wall cell with its obstacles and a sideways fixed gripper, and
/// with the fixed gripper tilted and turned; the robot's grasps random near the part, and the
/// fixed grasps themselves among them (hands that coincide with the fixed gripper).
#[test]
fn the_filtered_check_gives_the_pairs_and_counts_of_the_exact_tests_alone() {
    use super::tests_support::{el_outline, star_prism};
    let params = PlacementParams::default();
    let mut tilted = default_cell();
    tilted.station.fixed_gripper.tilt = 0.7;
    tilted.station.fixed_gripper.yaw = 0.4;
    tilted.validate().unwrap();
    let parts = [
        box_solid(0.03, 0.04, 0.05, Vector3::zeros()),
        star_prism(&el_outline(0.02), [0.01, 0.01], 0.02),
    ];
    let mut rng = Rng::new(1414);
    let mut seen = [0u64; 5];
    for cell in [default_cell(), sideways_wall_cell(), tilted] {
        for v in &parts {
            let part = part_of(v);
            let mut placements = plane_placements(&part, &params).0;
            placements.extend(pin_placements(&part, &cell.station, &params).0);
            let fixed = random_grasps(&mut rng, 40, 0.015);
            placements.extend(gripper_placements(&part, &cell, &fixed, &params).unwrap().0);
            let mut robot = random_grasps(&mut rng, 300, 0.04);
            let n = robot.len() as u32;
            robot.extend(fixed.iter().map(|g| GraspRef {
                id: GraspId(n + g.id.0),
                ..*g
            }));
            let (fast, stats) = usable_grasps(&cell, &placements, &robot, &params).unwrap();
            let (slow, want) = super::tests_usable_reference::reference_usable_grasps(
                &cell,
                &placements,
                &robot,
                &params,
            )
            .unwrap();
            assert_eq!(stats, want);
            assert!(
                fast == slow,
                "{} vs {} usable pairs",
                fast.len(),
                slow.len()
            );
            for (s, n) in seen.iter_mut().zip([
                stats.usable,
                stats.rejected_table,
                stats.rejected_support,
                stats.rejected_pads,
                stats.rejected_obstacle,
            ]) {
                *s += n;
            }
        }
    }
    // Every outcome occurs.
    assert!(seen.iter().all(|&n| n > 50), "{seen:?}");
}
