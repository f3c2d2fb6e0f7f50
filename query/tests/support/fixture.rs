//! A small hand-made regrasp database: one bar (3 x 3 x 16 cm), 16 grasps, 6 plane placements
//! and one fixed-gripper placement, station nodes at four yaws, reach computed with the real
//! pick checker, edges by brute force, and two clusterings (k = 6 and k = 3).
//!
//! Placement ids: 0 upright (resting on its -z face), 1 upside down, 2 on its -x face, 3 on +x,
//! 4 on -y, 5 on +y, 6 held upright by the fixed gripper at its -z end.

#![allow(dead_code)]

use regrasp_query::cell::Cell;
use regrasp_query::collide::{halfspace::HalfSpace, obb_obb};
use regrasp_query::ids::PlacementId;
use regrasp_query::math::{pose_to_parts, pose_xyz_yaw, Matrix3, Pose, Quat, Vector3};
use regrasp_query::pick::{PickChecker, Scene, Workspace};
use regrasp_query::planner::{PlanRequest, TablePose};
use regrasp_query::shapes::Obb;
use regrasp_query::store::lower::{encode_nodes, insert_chunks, NodeReach};
use regrasp_query::store::schema::{DDL, SCHEMA_VERSION};
use regrasp_query::support::{Support, SupportSet};
use rusqlite::{params, Connection};
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

/// Half extents of the bar, m.
pub const HALF: [f64; 3] = [0.015, 0.015, 0.08];
/// Placement ids.
pub const UPRIGHT: u32 = 0;
pub const UPSIDE_DOWN: u32 = 1;
pub const ON_MINUS_X: u32 = 2;
pub const ON_PLUS_X: u32 = 3;
pub const ON_MINUS_Y: u32 = 4;
pub const IN_GRIPPER: u32 = 6;
/// Yaw samples of the station nodes.
pub const YAWS: [f64; 4] = [0.0, FRAC_PI_2, PI, -FRAC_PI_2];

/// A table pose of the bar.
pub fn pose(p: u32, x: f64, y: f64, yaw: f64) -> TablePose {
    TablePose {
        placement: PlacementId(p),
        x,
        y,
        yaw,
    }
}

/// A request for the bar with a support set by name ("plane+gripper").
pub fn request(supports: &str, k: u32, start: TablePose, goal: TablePose) -> PlanRequest {
    PlanRequest {
        object: "bar".into(),
        supports: SupportSet::from_name(supports).unwrap(),
        k,
        start,
        goal,
    }
}

/// The reference cell.
pub fn cell_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml")
}

pub fn cell() -> Cell {
    Cell::from_file(&cell_path()).unwrap()
}

fn axis(i: usize, sign: f64) -> Vector3 {
    let mut v = Vector3::zeros();
    v[i] = sign;
    v
}

/// A grasp with the palm on the `side` of the bar, closing along `closing`, its TCP shifted by
/// `along` on the bar's z axis: TCP z = -side, y = closing, x = y × z.
fn grasp(side: Vector3, closing: Vector3, along: f64) -> (Pose, f64) {
    let z = -side;
    let x = closing.cross(&z);
    let r = Matrix3::from_columns(&[x, closing, z]);
    let rot = Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(r));
    let depth = side.abs().dot(&Vector3::from(HALF)) - 0.008;
    let p = side * depth + Vector3::z() * along;
    let width = 2.0 * closing.abs().dot(&Vector3::from(HALF));
    (Pose::from_parts(p.into(), rot), width)
}

/// The 16 grasps: palm on ±x or ±y, closing along the other short axis, at z offsets 0, +5 and
/// -5 cm (in that order, so the first of each side is the centred one); then palm on ±z,
/// closing along x, then along y.
pub fn grasps() -> Vec<(Pose, f64)> {
    let mut out = Vec::new();
    for (i, s) in [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)] {
        let closing = axis(1 - i, 1.0);
        for along in [0.0, 0.05, -0.05] {
            out.push(grasp(axis(i, s), closing, along));
        }
    }
    for c in [0, 1] {
        for s in [1.0, -1.0] {
            out.push(grasp(axis(2, s), axis(c, 1.0), 0.0));
        }
    }
    out
}

/// The side (cluster) of each grasp: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z.
fn side_of(g: usize) -> usize {
    if g < 12 {
        g / 3
    } else {
        4 + (g - 12) % 2
    }
}

/// The plane placements: the face whose outward normal points down, as support_T_object.
pub fn plane_placements() -> Vec<Pose> {
    let rots = [
        Quat::identity(),
        Quat::from_axis_angle(&Vector3::x_axis(), PI),
        Quat::from_axis_angle(&Vector3::y_axis(), -FRAC_PI_2),
        Quat::from_axis_angle(&Vector3::y_axis(), FRAC_PI_2),
        Quat::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2),
        Quat::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2),
    ];
    let heights = [HALF[2], HALF[2], HALF[0], HALF[0], HALF[1], HALF[1]];
    rots.iter()
        .zip(heights)
        .map(|(r, h)| Pose::from_parts(Vector3::new(0.0, 0.0, h).into(), *r))
        .collect()
}

/// The part box in the object frame.
pub fn part_box() -> Obb {
    Obb::from_min_max(-Vector3::from(HALF), Vector3::from(HALF))
}

/// Whether the robot gripper at `world_t_tcp` (open on the approach, closed at `w`) clears
/// the table by 1 mm and the given boxes.
fn gripper_clear(cell: &Cell, world_t_tcp: &Pose, w: f64, obstacles: &[Obb]) -> bool {
    let g = &cell.gripper;
    let approach = world_t_tcp * Pose::translation(0.0, 0.0, -cell.approach_distance);
    let table = HalfSpace::table(0.0);
    [
        (world_t_tcp, g.boxes(w)),
        (&approach, g.boxes(g.open_width(w))),
    ]
    .iter()
    .all(|(tcp, boxes)| {
        boxes.iter().all(|b| {
            let wb = b.transformed(tcp);
            !table.intersects_obb(&wb, 0.001)
                && obstacles.iter().all(|o| !obb_obb::intersects(&wb, o, 0.0))
        })
    })
}

/// What the fixture holds, for the tests.
pub struct Fixture {
    pub path: PathBuf,
    pub fixed_grasp: u32,
    pub nodes: usize,
    pub reach_rows: usize,
}

/// Writes the fixture database to `path` with the given schema version.
pub fn build(path: &Path, schema_version: u32) -> Fixture {
    let cell = cell();
    let checker = PickChecker::new(&cell).unwrap();
    let mut ws = Workspace::default();
    let grasps = grasps();
    let fixed_grasp = 13u32; // palm on -z, closing along x: the bar stands on the fixed gripper
    let station = cell.station.world_t_station();
    let fixed_tcp = cell.station.world_t_fixed_tcp();
    let (g_pose, g_width) = grasps[fixed_grasp as usize];
    // The object in the station frame when the fixed gripper holds it.
    let gripper_placement = station.inverse() * fixed_tcp * g_pose.inverse();
    let mut placements: Vec<(Support, Pose)> = plane_placements()
        .into_iter()
        .map(|p| (Support::Plane, p))
        .collect();
    placements.push((Support::Gripper, gripper_placement));
    let fixed_boxes: Vec<Obb> = {
        let mut v: Vec<Obb> = cell
            .gripper
            .boxes(g_width)
            .iter()
            .map(|b| b.transformed(&fixed_tcp))
            .collect();
        let f = &cell.station.fixed_gripper;
        let top = f.tcp_height - cell.gripper.tcp_offset;
        v.push(Obb {
            pose: pose_xyz_yaw(
                cell.station.position[0],
                cell.station.position[1],
                top / 2.0,
                f.yaw,
            ),
            half: Vector3::new(f.mount_side / 2.0, f.mount_side / 2.0, top / 2.0),
        });
        v
    };
    // Usable grasps: plane placements at the origin of the table (shift and yaw invariant),
    // the gripper placement at the station.
    let usable: Vec<Vec<u32>> = placements
        .iter()
        .map(|(support, p)| {
            (0..grasps.len() as u32)
                .filter(|&g| {
                    let (gp, w) = grasps[g as usize];
                    match support {
                        Support::Plane => gripper_clear(&cell, &(p * gp), w, &[]),
                        _ => {
                            g != fixed_grasp
                                && gripper_clear(&cell, &(station * p * gp), w, &fixed_boxes)
                        }
                    }
                })
                .collect()
        })
        .collect();
    // Station nodes and reach.
    let mut nodes: Vec<(u32, u32, f64, Support)> = Vec::new();
    for (pid, (support, _)) in placements.iter().enumerate() {
        let yaws: &[f64] = if *support == Support::Plane {
            &YAWS
        } else {
            &[0.0]
        };
        for (s, &yaw) in yaws.iter().enumerate() {
            nodes.push((pid as u32, s as u32, yaw, *support));
        }
    }
    let mut reach = Vec::new();
    let mut failures: BTreeMap<(usize, String), i64> = BTreeMap::new();
    for (n, &(pid, _, yaw, support)) in nodes.iter().enumerate() {
        let world = station * pose_xyz_yaw(0.0, 0.0, 0.0, yaw) * placements[pid as usize].1;
        let width = (support == Support::Gripper).then_some(g_width);
        let scene = Scene::for_station(&cell, support, width).unwrap();
        for &g in &usable[pid as usize] {
            let (gp, w) = grasps[g as usize];
            match checker.check(&mut ws, &scene, &world, &part_box(), &gp, w) {
                Ok(s) => reach.push((n, g, s)),
                Err(e) => *failures.entry((n, e.to_string())).or_insert(0) += 1,
            }
        }
    }
    // Clusterings: k = 6 by side, k = 3 by axis; the representative is the lowest id.
    let clusters: Vec<(u32, Vec<u32>)> = vec![
        (6, (0..grasps.len()).map(|g| side_of(g) as u32).collect()),
        (
            3,
            (0..grasps.len()).map(|g| (side_of(g) / 2) as u32).collect(),
        ),
    ];
    let rep = |cl: &[u32], g: usize| cl.iter().position(|&c| c == cl[g]) == Some(g);

    let _ = std::fs::remove_file(path);
    let mut db = Connection::open(path).unwrap();
    let tx = db.transaction().unwrap();
    tx.execute_batch(DDL).unwrap();
    tx.execute(
        "INSERT INTO meta VALUES ('schema_version', ?1)",
        [schema_version.to_string()],
    )
    .unwrap();
    for set in SupportSet::PAPER {
        tx.execute(
            "INSERT INTO support_sets VALUES (?1, ?2)",
            params![set.name(), i64::from(set.bits())],
        )
        .unwrap();
    }
    for k in [0, 3, 6] {
        tx.execute("INSERT INTO ks VALUES (?1)", [k]).unwrap();
    }
    let (lo, hi) = (-Vector3::from(HALF), Vector3::from(HALF));
    tx.execute(
        "INSERT INTO objects VALUES (0, 'bar', 'fixture', ?1, ?2, 0, 0, 0, ?3, ?4, ?5, ?6, ?7, ?8)",
        params![
            grasps.len() as i64,
            8.0 * HALF[0] * HALF[1] * HALF[2],
            lo.x,
            lo.y,
            lo.z,
            hi.x,
            hi.y,
            hi.z
        ],
    )
    .unwrap();
    for (i, (p, w)) in grasps.iter().enumerate() {
        let (t, q) = pose_to_parts(p);
        tx.execute(
            "INSERT INTO grasps VALUES (0, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, 1.0, 'facet')",
            params![i as i64, t[0], t[1], t[2], q[0], q[1], q[2], q[3], w],
        )
        .unwrap();
    }
    for (k, cl) in &clusters {
        for (g, c) in cl.iter().enumerate() {
            tx.execute(
                "INSERT INTO cluster_members VALUES (0, ?1, ?2, ?3, ?4)",
                params![k, g as i64, c, rep(cl, g) as i64],
            )
            .unwrap();
        }
    }
    for (pid, (support, p)) in placements.iter().enumerate() {
        let (t, q) = pose_to_parts(p);
        let fixed = (*support == Support::Gripper).then_some(fixed_grasp as i64);
        tx.execute(
            "INSERT INTO placements VALUES (0, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, 1.0)",
            params![
                pid as i64,
                support.name(),
                fixed,
                t[0],
                t[1],
                t[2],
                q[0],
                q[1],
                q[2],
                q[3]
            ],
        )
        .unwrap();
        for g in &usable[pid] {
            tx.execute(
                "INSERT INTO placement_grasps VALUES (0, ?1, ?2)",
                params![pid as i64, g],
            )
            .unwrap();
        }
    }
    let bit = |s: Support| 1i64 << (s as u8);
    let mut lower: Vec<NodeReach> = vec![Vec::new(); nodes.len()];
    for (n, g, s) in &reach {
        lower[*n].push((*g, s.branch as u8));
    }
    for list in &mut lower {
        list.sort_unstable();
    }
    for (n, &(pid, sample, yaw, support)) in nodes.iter().enumerate() {
        let usable = lower[n].len() as i64
            + failures
                .iter()
                .filter(|((m, _), _)| *m == n)
                .map(|(_, c)| *c)
                .sum::<i64>();
        tx.execute(
            "INSERT INTO nodes VALUES (0, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
            params![
                n as i64,
                pid,
                sample,
                yaw,
                support.name(),
                bit(support),
                usable,
                lower[n].len() as i64
            ],
        )
        .unwrap();
    }
    insert_chunks(&tx, 0, &encode_nodes(&lower, grasps.len())).unwrap();
    for ((n, reason), count) in &failures {
        tx.execute(
            "INSERT INTO reach_failures VALUES (0, ?1, ?2, ?3)",
            params![*n as i64, reason, count],
        )
        .unwrap();
    }
    let feasible = |n: usize, g: u32| reach.iter().any(|(m, h, _)| *m == n && *h == g);
    let mut edge_masks: Vec<(u32, i64)> = Vec::new();
    for (k, member) in std::iter::once((0u32, vec![true; grasps.len()])).chain(
        clusters
            .iter()
            .map(|(k, cl)| (*k, (0..grasps.len()).map(|g| rep(cl, g)).collect())),
    ) {
        let in_graph: Vec<bool> = nodes
            .iter()
            .map(|&(_, _, _, s)| s != Support::Gripper || member[fixed_grasp as usize])
            .collect();
        for (n, &(_, _, _, s)) in nodes.iter().enumerate() {
            if in_graph[n] {
                tx.execute(
                    "INSERT INTO graph_nodes VALUES (0, ?1, ?2, ?3)",
                    params![k, n as i64, bit(s)],
                )
                .unwrap();
            }
        }
        for b in 0..nodes.len() {
            for a in 0..b {
                if !(in_graph[a] && in_graph[b]) {
                    continue;
                }
                let count = (0..grasps.len() as u32)
                    .filter(|&g| member[g as usize] && feasible(a, g) && feasible(b, g))
                    .count();
                let mask = bit(nodes[a].3) | bit(nodes[b].3);
                if count > 0 {
                    edge_masks.push((k, mask));
                }
            }
        }
    }
    for set in SupportSet::PAPER {
        let m = i64::from(set.bits());
        for (k, _) in std::iter::once((0u32, ())).chain(clusters.iter().map(|(k, _)| (*k, ()))) {
            let nodes: i64 = tx
                .query_row(
                    "SELECT COUNT(*) FROM graph_nodes WHERE k = ?1 AND (mask & ?2) = mask",
                    params![k, m],
                    |r| r.get(0),
                )
                .unwrap();
            let edges = edge_masks
                .iter()
                .filter(|&&(ek, em)| ek == k && em & m == em)
                .count() as i64;
            tx.execute(
                "INSERT INTO graph_counts VALUES (0, ?1, ?2, ?3, ?4)",
                params![set.name(), k, nodes, edges],
            )
            .unwrap();
        }
    }
    tx.commit().unwrap();
    Fixture {
        path: path.to_path_buf(),
        fixed_grasp,
        nodes: nodes.len(),
        reach_rows: reach.len(),
    }
}

/// A fixture in a fresh temporary folder (kept alive by the returned guard).
pub fn temp(schema_version: u32) -> (tempfile::TempDir, Fixture) {
    let dir = tempfile::tempdir().unwrap();
    let f = build(&dir.path().join("regrasp.sqlite"), schema_version);
    (dir, f)
}

pub fn current() -> (tempfile::TempDir, Fixture) {
    temp(SCHEMA_VERSION)
}
