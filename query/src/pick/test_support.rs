//! An independent reference for the pick tests: the TCP poses from the definitions, collisions
//! written directly with the collide primitives (link capsules through `ChainPoints::capsule`),
//! and a brute force over all IK solutions.

use super::{PickParams, HOME_WEIGHTS};
use crate::cell::Cell;
use crate::collide::{capsule_capsule, capsule_obb, obb_obb};
use crate::kinematics::{Arm, IkSolution};
use crate::math::{Point3, Pose, Quat, Vector3};
use crate::shapes::{Capsule, Obb};

pub fn cell() -> Cell {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml");
    Cell::from_file(&path).unwrap()
}

/// The tests' generator: the project's SplitMix64 ([`crate::rng::SplitMix64`]) by its state.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        let mut r = crate::rng::SplitMix64(self.0);
        let v = r.next_u64();
        self.0 = r.0;
        v
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn rotation(&mut self) -> Quat {
        loop {
            let v = [0; 4].map(|_| self.uniform(-1.0, 1.0));
            let q = nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]);
            if q.norm() > 0.1 && q.norm() <= 1.0 {
                return Quat::from_quaternion(q);
            }
        }
    }
}

/// An obstacle of the reference scene.
#[derive(Clone, Copy, Debug)]
pub enum RefObstacle {
    Box(Obb),
    /// A pin: axis at (x, y) from z = 0 to `height`, tested as its capsule and its z slab.
    Pin {
        x: f64,
        y: f64,
        radius: f64,
        height: f64,
    },
}

/// The reference scene of a station support, from the cell figures (not from `Scene`).
pub fn station_obstacles(cell: &Cell, support: &str, jaw: f64) -> Vec<RefObstacle> {
    let st = &cell.station;
    match support {
        "pin" => vec![RefObstacle::Pin {
            x: st.position[0],
            y: st.position[1],
            radius: st.pin.radius,
            height: st.pin.height,
        }],
        "gripper" => {
            let (tcp, mount) = ref_fixed_gripper(cell);
            let mut v: Vec<_> = cell
                .gripper
                .boxes(jaw)
                .iter()
                .map(|b| {
                    RefObstacle::Box(Obb {
                        pose: tcp * b.pose,
                        half: b.half,
                    })
                })
                .collect();
            v.push(RefObstacle::Box(mount));
            v
        }
        _ => Vec::new(),
    }
}

/// The fixed gripper's TCP and mount from the cell's numbers, written out: the TCP frame's columns
/// are x = c × a, the closing axis c = (-sin yaw, cos yaw, 0) and the approach axis
/// a = (cos yaw sin tilt, sin yaw sin tilt, cos tilt); the mount is the vertical column whose
/// footprint centre is (tcp_offset + side / 2) sin tilt behind the TCP horizontally and whose top
/// is side / 2 sin tilt above the flange centre.
pub fn ref_fixed_gripper(cell: &Cell) -> (Pose, Obb) {
    let st = &cell.station;
    let f = &st.fixed_gripper;
    let (sy, cy) = f.yaw.sin_cos();
    let (stl, ctl) = f.tilt.sin_cos();
    let c = Vector3::new(-sy, cy, 0.0);
    let a = Vector3::new(cy * stl, sy * stl, ctl);
    let m = nalgebra::Matrix3::from_columns(&[c.cross(&a), c, a]);
    let rot = Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m));
    let tcp = Pose::from_parts(
        nalgebra::Translation3::new(st.position[0], st.position[1], f.tcp_height),
        rot,
    );
    let o = cell.gripper.tcp_offset;
    let half = f.mount_side / 2.0;
    let back = (o + half) * stl;
    let top = f.tcp_height - o * ctl + half * stl;
    let mount = Obb {
        pose: Pose::from_parts(
            nalgebra::Translation3::new(
                st.position[0] - back * cy,
                st.position[1] - back * sy,
                top / 2.0,
            ),
            Quat::from_axis_angle(&Vector3::z_axis(), f.yaw),
        ),
        half: Vector3::new(half, half, top / 2.0),
    };
    (tcp, mount)
}

/// The cell's obstacles from their numbers: corners centre ± hx (cos, sin, 0) ± hy (-sin, cos, 0)
/// ± hz z, as boxes.
pub fn cell_obstacles(cell: &Cell) -> Vec<Obb> {
    cell.obstacles
        .iter()
        .map(|o| {
            let (s, c) = o.yaw.sin_cos();
            let m = nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
            Obb {
                pose: Pose::from_parts(
                    nalgebra::Translation3::new(o.centre[0], o.centre[1], o.centre[2]),
                    Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m)),
                ),
                half: Vector3::new(o.half_extents[0], o.half_extents[1], o.half_extents[2]),
            }
        })
        .collect()
}

/// A cell file of `assets/cells`.
pub fn cell_named(name: &str) -> Cell {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/cells")
        .join(name);
    Cell::from_file(&path).unwrap()
}

fn capsule_hits(c: &Capsule, o: &RefObstacle, m: f64) -> bool {
    match *o {
        RefObstacle::Box(b) => capsule_obb::intersects(c, &b, m),
        RefObstacle::Pin {
            x,
            y,
            radius,
            height,
        } => {
            let axis = Capsule {
                a: Point3::new(x, y, 0.0),
                b: Point3::new(x, y, height),
                radius,
            };
            c.min_z() <= height + m
                && c.a.z.max(c.b.z) + c.radius >= -m
                && capsule_capsule::intersects(c, &axis, m)
        }
    }
}

fn box_hits(b: &Obb, o: &RefObstacle, m: f64) -> bool {
    match *o {
        RefObstacle::Box(f) => obb_obb::intersects(b, &f, m),
        RefObstacle::Pin {
            x,
            y,
            radius,
            height,
        } => box_pin_distance(b, x, y, -m, height + m) <= radius + m + 1e-9,
    }
}

/// Horizontal distance from the axis (x, y) to the part of the box between heights `lo` and `hi`
/// (infinite when there is none), by support functions over 3600 directions: the clipped box's
/// vertices are the corners in the slab and the edges' crossings of its planes.
pub fn box_pin_distance(b: &Obb, x: f64, y: f64, lo: f64, hi: f64) -> f64 {
    let c = b.corners();
    let mut pts: Vec<[f64; 2]> = c
        .iter()
        .filter(|p| p.z >= lo && p.z <= hi)
        .map(|p| [p.x, p.y])
        .collect();
    for i in 0..8usize {
        for j in i + 1..8 {
            if (i ^ j).count_ones() != 1 {
                continue;
            }
            for z in [lo, hi] {
                let (a, e) = (c[i], c[j]);
                if (a.z < z) != (e.z < z) && a.z != e.z {
                    let t = (z - a.z) / (e.z - a.z);
                    pts.push([a.x + t * (e.x - a.x), a.y + t * (e.y - a.y)]);
                }
            }
        }
    }
    if pts.is_empty() {
        return f64::INFINITY;
    }
    // Separation of the axis point from the shadow: the largest gap over directions u.
    let gap = (0..3600)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 3600.0;
            let u = [a.cos(), a.sin()];
            pts.iter()
                .map(|q| u[0] * (x - q[0]) + u[1] * (y - q[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    gap.max(0.0)
}

/// The reference TCP poses: approach = grasp moved by -d along its z axis, lift = grasp moved
/// up by h.
pub fn ref_tcp_poses(cell: &Cell, world_t_object: &Pose, object_t_tcp: &Pose) -> [Pose; 3] {
    let grasp = world_t_object * object_t_tcp;
    let z = grasp.rotation * Vector3::z();
    let mut approach = grasp;
    approach.translation.vector -= z * cell.approach_distance;
    let mut lift = grasp;
    lift.translation.vector.z += cell.lift_height;
    [approach, grasp, lift]
}

/// Whether the reference finds a contact at `q`: `part` is the part's world box and whether it is
/// carried (then the wrist link is not tested against it).
pub fn ref_collides(
    cell: &Cell,
    arm: &Arm,
    p: &PickParams,
    obstacles: &[RefObstacle],
    q: &[f64; 6],
    jaw: f64,
    part: Option<(Obb, bool)>,
) -> bool {
    let chain = arm.chain_points(q);
    for link in &cell.robot.links {
        let cap = chain.capsule(link).unwrap();
        let fixed = ["base", "shoulder_base"];
        let on_base = fixed.contains(&link.from.as_str()) && fixed.contains(&link.to.as_str());
        if !on_base && cap.min_z() <= p.link_clearance {
            return true;
        }
        if obstacles
            .iter()
            .any(|o| capsule_hits(&cap, o, p.link_clearance))
        {
            return true;
        }
        if let Some((b, carried)) = part {
            let rigid = ["wrist", "flange"];
            let on_flange =
                rigid.contains(&link.from.as_str()) && rigid.contains(&link.to.as_str());
            if !(carried && on_flange) && capsule_obb::intersects(&cap, &b, p.link_clearance) {
                return true;
            }
        }
    }
    let tcp = arm.fk(q) * Pose::translation(0.0, 0.0, cell.gripper.tcp_offset);
    for b in cell.gripper.boxes(jaw) {
        let w = Obb {
            pose: tcp * b.pose,
            half: b.half,
        };
        let lowest = w
            .corners()
            .iter()
            .map(|c| c.z)
            .fold(f64::INFINITY, f64::min);
        if lowest <= p.gripper_table_clearance {
            return true;
        }
        if obstacles
            .iter()
            .any(|o| box_hits(&w, o, p.gripper_obstacle_clearance))
        {
            return true;
        }
    }
    false
}

/// The reference weighted distance to home.
pub fn ref_home_distance(q: &[f64; 6], home: &[f64; 6]) -> f64 {
    (0..6)
        .map(|i| HOME_WEIGHTS[i] * (q[i] - home[i]) * (q[i] - home[i]))
        .sum()
}

/// The same-branch solution nearest `q` in plain squared joint distance.
pub fn nearest_same_branch<'a>(sols: &'a [IkSolution], of: &IkSolution) -> Option<&'a IkSolution> {
    let d = |s: &IkSolution| {
        (0..6)
            .map(|i| (s.joints[i] - of.joints[i]).powi(2))
            .sum::<f64>()
    };
    sols.iter()
        .filter(|s| s.branch == of.branch)
        .min_by(|a, b| d(a).total_cmp(&d(b)))
}
