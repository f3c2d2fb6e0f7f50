//! Hand-made inputs for the reach tests (a box on the table, against the pin and in the fixed
//! gripper, with grasps on all its faces) and an independent re-check of a row.

use super::ReachGrasp;
use crate::placements::PlacementRow;
use regrasp_query::cell::Cell;
use regrasp_query::collide::{capsule_capsule, capsule_obb, obb_obb};
use regrasp_query::ids::GraspId;
use regrasp_query::kinematics::Arm;
use regrasp_query::math::{Point3, Pose, Quat, Vector3};
use regrasp_query::shapes::{Capsule, Obb};
use regrasp_query::support::Support;

pub const HALF: [f64; 3] = [0.02, 0.025, 0.03];

pub fn cell() -> Cell {
    Cell::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml"),
    )
    .unwrap()
}

/// The TCP frame with approach `z` and closing axis `y` (x = y × z) at `p`.
fn frame(p: Vector3, y: Vector3, z: Vector3) -> Pose {
    let r = nalgebra::Rotation3::from_basis_unchecked(&[y.cross(&z), y, z]);
    Pose::from_parts(p.into(), Quat::from_rotation_matrix(&r))
}

/// Grasps of the box on all six faces: approach into the face, closing along each of the other
/// two axes, both half turns; the pads 1.5 cm inside the face. 24 grasps.
pub fn box_grasps() -> Vec<ReachGrasp> {
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    let mut out = Vec::new();
    for n in 0..3 {
        for s in [1.0, -1.0] {
            let normal = axes[n] * s;
            for c in (0..3).filter(|&c| c != n) {
                for t in [1.0, -1.0] {
                    let p = normal * (HALF[n] - 0.015);
                    out.push(ReachGrasp {
                        object_t_tcp: frame(p, axes[c] * t, -normal),
                        jaw_width: 2.0 * HALF[c],
                    });
                }
            }
        }
    }
    out
}

/// The part's box.
pub fn part() -> Obb {
    let h = Vector3::from(HALF);
    Obb::from_min_max(-h, h)
}

/// A plane placement (on its largest face at the station), a pin one (standing against the pin)
/// and a gripper one (held by grasp `fixed` of [`box_grasps`]).
pub fn placements(cell: &Cell, fixed: u32) -> Vec<PlacementRow> {
    let g = box_grasps()[fixed as usize];
    let mut station_t_fixed = fixed_tcp(cell).0;
    station_t_fixed.translation.vector -=
        Vector3::new(cell.station.position[0], cell.station.position[1], 0.0);
    let lying = Pose::new(
        Vector3::new(0.0, 0.0, HALF[1]),
        Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    );
    vec![
        PlacementRow {
            support: Support::Plane,
            fixed_grasp: None,
            station_t_object: lying,
            stability: 1.0,
        },
        PlacementRow {
            support: Support::Pin,
            fixed_grasp: None,
            station_t_object: Pose::translation(-(HALF[0] + cell.station.pin.radius), 0.0, HALF[2]),
            stability: 1.0,
        },
        PlacementRow {
            support: Support::Gripper,
            fixed_grasp: Some(GraspId(fixed)),
            station_t_object: station_t_fixed * g.object_t_tcp.inverse(),
            stability: 1.0,
        },
    ]
}

/// The fixed gripper's TCP in the world and its mount, from the cell figures: the TCP frame's
/// axes are x = y × z, the closing axis y = (-sin yaw, cos yaw, 0) and the approach axis
/// z = (cos yaw sin tilt, sin yaw sin tilt, cos tilt); the mount is the column whose footprint
/// centre is (tcp_offset + side / 2) sin tilt behind the TCP, from the table to side / 2 sin tilt
/// above the flange centre.
pub fn fixed_tcp(cell: &Cell) -> (Pose, Obb) {
    let st = &cell.station;
    let f = &st.fixed_gripper;
    let [x, y] = st.position;
    let (sy, cy) = f.yaw.sin_cos();
    let (stl, ctl) = f.tilt.sin_cos();
    let approach = Vector3::new(cy * stl, sy * stl, ctl);
    let tcp = frame(
        Vector3::new(x, y, f.tcp_height),
        Vector3::new(-sy, cy, 0.0),
        approach,
    );
    let (o, half) = (cell.gripper.tcp_offset, f.mount_side / 2.0);
    let back = (o + half) * stl;
    let top = f.tcp_height - o * ctl + half * stl;
    let mount = Obb {
        pose: Pose::from_parts(
            nalgebra::Translation3::new(x - back * cy, y - back * sy, top / 2.0),
            Quat::from_axis_angle(&Vector3::z_axis(), f.yaw),
        ),
        half: Vector3::new(half, half, top / 2.0),
    };
    (tcp, mount)
}

/// The cell's obstacles from their figures.
pub fn cell_boxes(cell: &Cell) -> Vec<Obb> {
    cell.obstacles
        .iter()
        .map(|o| Obb {
            pose: Pose::from_parts(
                o.centre.into(),
                Quat::from_axis_angle(&Vector3::z_axis(), o.yaw),
            ),
            half: o.half_extents.into(),
        })
        .collect()
}

/// The station obstacles, built from the cell figures: boxes (the cell's obstacles first), and the
/// pin as (axis capsule, top).
pub fn obstacles(
    cell: &Cell,
    support: Support,
    fixed_jaw: f64,
) -> (Vec<Obb>, Option<(Capsule, f64)>) {
    let st = &cell.station;
    let [x, y] = st.position;
    let mut v = cell_boxes(cell);
    match support {
        Support::Plane => (v, None),
        Support::Pin => {
            let axis = Capsule {
                a: Point3::new(x, y, 0.0),
                b: Point3::new(x, y, st.pin.height),
                radius: st.pin.radius,
            };
            (v, Some((axis, st.pin.height)))
        }
        Support::Gripper => {
            let (tcp, mount) = fixed_tcp(cell);
            v.extend(cell.gripper.boxes(fixed_jaw).iter().map(|b| Obb {
                pose: tcp * b.pose,
                half: b.half,
            }));
            v.push(mount);
            (v, None)
        }
    }
}

fn z_range(b: &Obb) -> (f64, f64) {
    let zs = b.corners().map(|c| c.z);
    (
        zs.iter().cloned().fold(f64::INFINITY, f64::min),
        zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Whether configuration `q` touches anything, by the collide primitives and the cell figures:
/// links (the base column excepted from the table) against the table, the obstacles and the
/// part (`part`, with `carried` sparing the wrist link); the gripper at `jaw` against the table
/// and the obstacles. Clearances are the stage defaults. The pin is taken as its capsule hull cut
/// at its top, which is conservative for the gripper's boxes (the stage tests them exactly): a
/// grazing row could fail here; this input has none.
#[allow(clippy::too_many_arguments)]
pub fn touches(
    cell: &Cell,
    arm: &Arm,
    q: &[f64; 6],
    jaw: f64,
    boxes: &[Obb],
    pin: Option<(Capsule, f64)>,
    part: &Obb,
    carried: bool,
) -> bool {
    let (link_m, table_m) = (0.005, 0.001);
    let chain = arm.chain_points(q);
    for link in &cell.robot.links {
        let c = chain.capsule(link).unwrap();
        if link.name != "base" && c.min_z() <= link_m {
            return true;
        }
        if boxes.iter().any(|b| capsule_obb::intersects(&c, b, link_m)) {
            return true;
        }
        if let Some((axis, top)) = pin {
            if c.min_z() <= top + link_m && capsule_capsule::intersects(&c, &axis, link_m) {
                return true;
            }
        }
        if !(carried && link.name == "wrist") && capsule_obb::intersects(&c, part, link_m) {
            return true;
        }
    }
    let tcp = arm.fk(q) * Pose::translation(0.0, 0.0, cell.gripper.tcp_offset);
    for b in cell.gripper.boxes(jaw) {
        let w = Obb {
            pose: tcp * b.pose,
            half: b.half,
        };
        let (lo, _) = z_range(&w);
        if lo <= table_m || boxes.iter().any(|o| obb_obb::intersects(&w, o, 0.0)) {
            return true;
        }
        if let Some((axis, top)) = pin {
            if lo <= top && capsule_obb::intersects(&axis, &w, 0.0) {
                return true;
            }
        }
    }
    false
}
