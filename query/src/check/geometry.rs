//! The physical checks of one plan step, from forward kinematics and the collision primitives
//! directly: TCP and joints agree at approach, grasp and lift, joints in limits on one IK branch,
//! and neither the arm's links nor the gripper's boxes touch the table, the cell's obstacles or
//! the station fixtures. The obstacles' boxes, the fixed gripper's pose (its yaw and tilt) and its
//! mount are built here from the cell's numbers with their own code (rotation matrices written
//! out), not with the cell's or the pick scene's pose functions.
//!
//! Margins are zero (touching counts as a collision), weaker than the planner's clearances, so a
//! complaint here is a real defect and not a difference of margins. Against the arm and the
//! gripper the pin is modelled by the capsule inscribed in it, which reports no contact the pin
//! itself has not. The part's box at a free goal is tested against the capsule that covers the
//! pin (from the table to its top, of its radius): a box clear of it is clear of the pin, so
//! a free goal that passes cannot stand in the pin (the planner tests the cylinder itself).

use crate::cell::{Cell, LinkCapsule};
use crate::collide::{capsule_capsule, capsule_obb, halfspace::HalfSpace, obb_obb};
use crate::kinematics::Arm;
use crate::math::{Point3, Pose, Vector3};
use crate::plan::Step;
use crate::planner::FREE_GOAL_TABLE_SLACK;
use crate::shapes::{Capsule, Obb};
use nalgebra::Matrix3;

/// Position tolerance (m) and rotation tolerance (rad) of pose comparisons.
pub const TOLERANCE: f64 = 1e-6;

/// A station fixture standing in the cell during a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fixture {
    /// The pin.
    Pin,
    /// The fixed gripper (with its mount), open or closed to this jaw width, m.
    FixedGripper(f64),
}

/// The pose of a row-major 4x4, if it is rigid.
pub fn pose_of(rows: &[[f64; 4]; 4]) -> Result<Pose, String> {
    let m = nalgebra::Matrix4::from_fn(|r, c| rows[r][c]);
    let r3 = m.fixed_view::<3, 3>(0, 0).into_owned();
    let orthonormal = (r3.transpose() * r3 - nalgebra::Matrix3::identity()).norm() < 1e-9
        && (r3.determinant() - 1.0).abs() < 1e-9;
    let last = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]] == [0.0, 0.0, 0.0, 1.0];
    if !(m.iter().all(|v| v.is_finite()) && orthonormal && last) {
        return Err(format!("pose {rows:?} is not rigid"));
    }
    let rot = nalgebra::Rotation3::from_matrix_unchecked(r3);
    Ok(Pose::from_parts(
        Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]).into(),
        rot.into(),
    ))
}

/// Whether two poses agree within [`TOLERANCE`]; else what differs.
pub fn agree(a: &Pose, b: &Pose, what: &str) -> Result<(), String> {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    if dp > TOLERANCE || dr > TOLERANCE {
        return Err(format!("{what}: off by {dp:.3e} m and {dr:.3e} rad"));
    }
    Ok(())
}

/// The geometry of the cell the checks need.
pub struct Geometry {
    cell: Cell,
    arm: Arm,
    table: HalfSpace,
    /// The cell's obstacles, named, world frame.
    obstacles: Vec<(String, Obb)>,
}

impl Geometry {
    /// From a cell.
    pub fn new(cell: &Cell) -> Result<Geometry, crate::kinematics::KinematicsError> {
        let obstacles = cell
            .obstacles
            .iter()
            .map(|o| {
                let [x, y, z] = o.centre;
                let [hx, hy, hz] = o.half_extents;
                (
                    format!("obstacle `{}`", o.name),
                    Obb {
                        pose: rigid(z_turn(o.yaw), Vector3::new(x, y, z)),
                        half: Vector3::new(hx, hy, hz),
                    },
                )
            })
            .collect();
        Ok(Geometry {
            arm: Arm::from_model(&cell.robot)?,
            cell: cell.clone(),
            table: HalfSpace::table(0.0),
            obstacles,
        })
    }

    /// The cell.
    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    /// The TCP poses of a step at approach, grasp and lift, from its grasp pose.
    fn tcp_poses(&self, tcp: &Pose) -> [Pose; 3] {
        let approach = tcp * Pose::translation(0.0, 0.0, -self.cell.approach_distance);
        let lift = Pose::translation(0.0, 0.0, self.cell.lift_height) * tcp;
        [approach, *tcp, lift]
    }

    /// FK of the step's three joint vectors against its TCP poses; limits; one branch.
    pub fn kinematics(&self, s: &Step, tcp: &Pose) -> Result<(), String> {
        let flange_t_tcp = self.cell.gripper.flange_t_tcp();
        let joints = [
            ("approach", &s.approach_joints),
            ("grasp", &s.joints),
            ("lift", &s.lift_joints),
        ];
        for ((name, q), want) in joints.iter().zip(self.tcp_poses(tcp)) {
            agree(
                &(self.arm.fk(q) * flange_t_tcp),
                &want,
                &format!("FK of the {name} joints vs the {name} pose"),
            )?;
            if !self.cell.robot.limits.contains(q) {
                return Err(format!("{name} joints {q:?} outside the joint limits"));
            }
            let b = self.arm.branch_of(q).index();
            if b != s.branch {
                return Err(format!(
                    "{name} joints on IK branch {b}, the step says {}",
                    s.branch
                ));
            }
        }
        Ok(())
    }

    /// Arm and gripper against the table and `fixtures` at the step's three poses.
    pub fn collisions(&self, s: &Step, tcp: &Pose, fixtures: &[Fixture]) -> Result<(), String> {
        let (boxes, pins) = self.fixture_shapes(fixtures);
        let g = &self.cell.gripper;
        let on_base = |l: &LinkCapsule| {
            [&l.from, &l.to]
                .iter()
                .all(|p| *p == "base" || *p == "shoulder_base")
        };
        let poses = self.tcp_poses(tcp);
        let stages = [
            (
                "approach",
                &s.approach_joints,
                poses[0],
                g.open_width(s.jaw_width),
            ),
            ("grasp", &s.joints, poses[1], s.jaw_width),
            ("lift", &s.lift_joints, poses[2], s.jaw_width),
        ];
        for (name, q, at, width) in stages {
            let chain = self.arm.chain_points(q);
            for link in &self.cell.robot.links {
                let cap = chain
                    .capsule(link)
                    .ok_or_else(|| format!("link {} names an unknown chain point", link.name))?;
                if !on_base(link) && self.table.intersects_capsule(&cap, 0.0) {
                    return Err(format!("{name}: arm link {} touches the table", link.name));
                }
                if let Some((what, _)) = boxes
                    .iter()
                    .find(|(_, b)| capsule_obb::intersects(&cap, b, 0.0))
                {
                    return Err(format!("{name}: arm link {} touches the {what}", link.name));
                }
                if pins
                    .iter()
                    .any(|p| capsule_capsule::intersects(&cap, p, 0.0))
                {
                    return Err(format!("{name}: arm link {} touches the pin", link.name));
                }
            }
            for b in g.boxes(width) {
                let wb = b.transformed(&at);
                if self.table.intersects_obb(&wb, 0.0) {
                    return Err(format!("{name}: the gripper touches the table"));
                }
                if let Some((what, _)) =
                    boxes.iter().find(|(_, o)| obb_obb::intersects(&wb, o, 0.0))
                {
                    return Err(format!("{name}: the gripper touches the {what}"));
                }
                if pins.iter().any(|p| capsule_obb::intersects(p, &wb, 0.0)) {
                    return Err(format!("{name}: the gripper touches the pin"));
                }
            }
        }
        Ok(())
    }

    /// The part's box (world frame) at a free goal: at most
    /// [`FREE_GOAL_TABLE_SLACK`] below the table top, clear of the cell's obstacles and of
    /// `fixtures` (the pin by its covering capsule).
    pub fn part_clearance(&self, part: &Obb, fixtures: &[Fixture]) -> Result<(), String> {
        if let Some(c) = part.corners().iter().find(|c| c.z < -FREE_GOAL_TABLE_SLACK) {
            return Err(format!(
                "the part's box corner ({:.4}, {:.4}, {:.4}) is {:.1} mm below the table top",
                c.x,
                c.y,
                c.z,
                -c.z * 1e3
            ));
        }
        let (boxes, _) = self.fixture_shapes(fixtures);
        if let Some((what, _)) = boxes
            .iter()
            .find(|(_, b)| obb_obb::intersects(part, b, 0.0))
        {
            return Err(format!("the part's box meets the {what}"));
        }
        let st = &self.cell.station;
        let (x, y) = (st.position[0], st.position[1]);
        let covering = Capsule {
            a: Point3::new(x, y, 0.0),
            b: Point3::new(x, y, st.pin.height),
            radius: st.pin.radius,
        };
        if fixtures.contains(&Fixture::Pin) && capsule_obb::intersects(&covering, part, 0.0) {
            return Err("the part's box meets the pin".into());
        }
        Ok(())
    }

    /// World boxes of the cell's obstacles, of the fixed gripper and its mount, and the pin's
    /// inscribed capsule.
    fn fixture_shapes(&self, fixtures: &[Fixture]) -> (Vec<(String, Obb)>, Vec<Capsule>) {
        let st = &self.cell.station;
        let g = &self.cell.gripper;
        let (mut boxes, mut pins) = (self.obstacles.clone(), Vec::new());
        for f in fixtures {
            match *f {
                Fixture::Pin => {
                    let r = st.pin.radius;
                    let (x, y) = (st.position[0], st.position[1]);
                    pins.push(Capsule {
                        a: Point3::new(x, y, r),
                        b: Point3::new(x, y, (st.pin.height - r).max(r)),
                        radius: r,
                    });
                }
                Fixture::FixedGripper(w) => {
                    let (tcp, mount) = fixed_gripper(&self.cell);
                    boxes.extend(
                        g.boxes(w)
                            .iter()
                            .map(|b| ("fixed gripper".to_string(), b.transformed(&tcp))),
                    );
                    boxes.push(("fixed gripper's mount".to_string(), mount));
                }
            }
        }
        (boxes, pins)
    }
}

/// The rotation matrix of a turn by `a` about world z.
fn z_turn(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The rigid pose of a rotation matrix and a translation.
fn rigid(r: Matrix3<f64>, t: Vector3) -> Pose {
    Pose::from_parts(
        t.into(),
        nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(r),
        ),
    )
}

/// The fixed gripper's TCP and its mount in the world, from the cell's numbers: the TCP frame's
/// axes are the closing axis c = (-sin yaw, cos yaw, 0), the approach axis
/// a = (cos yaw sin tilt, sin yaw sin tilt, cos tilt) and x = c x a; the mount is the vertical
/// square column behind the flange (flange centre at TCP - tcp_offset a) whose footprint centre is
/// mount_side / 2 sin(tilt) farther back horizontally and whose top is mount_side / 2 sin(tilt)
/// above the flange centre (docs/architecture.md).
fn fixed_gripper(cell: &Cell) -> (Pose, Obb) {
    let st = &cell.station;
    let f = &st.fixed_gripper;
    let (sy, cy) = f.yaw.sin_cos();
    let (st_, ct) = f.tilt.sin_cos();
    let closing = Vector3::new(-sy, cy, 0.0);
    let approach = Vector3::new(cy * st_, sy * st_, ct);
    let x = closing.cross(&approach);
    let centre = Vector3::new(st.position[0], st.position[1], f.tcp_height);
    let tcp = rigid(Matrix3::from_columns(&[x, closing, approach]), centre);
    let flange = centre - approach * cell.gripper.tcp_offset;
    let half = f.mount_side / 2.0;
    let back = Vector3::new(cy, sy, 0.0) * (half * st_);
    let top = flange.z + half * st_;
    let foot = flange - back;
    let mount = Obb {
        pose: rigid(z_turn(f.yaw), Vector3::new(foot.x, foot.y, top / 2.0)),
        half: Vector3::new(half, half, top / 2.0),
    };
    (tcp, mount)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The corners of a box, rounded to the nanometre and sorted (the order of the axes differs).
    fn corners(b: &Obb) -> Vec<[i64; 3]> {
        let mut v: Vec<[i64; 3]> = b
            .corners()
            .iter()
            .map(|p| [p.x, p.y, p.z].map(|c| (c * 1e9).round() as i64))
            .collect();
        v.sort();
        v
    }

    #[test]
    fn the_own_fixed_gripper_and_obstacles_agree_with_the_cell_model() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/wall.toml");
        let mut cell = Cell::from_file(&path).unwrap();
        for (tilt, yaw) in [
            (0.0, 0.0),
            (0.0, 0.4),
            (std::f64::consts::FRAC_PI_2, -2.68),
            (0.7, 1.3),
        ] {
            cell.station.fixed_gripper.tilt = tilt;
            cell.station.fixed_gripper.yaw = yaw;
            let (tcp, mount) = fixed_gripper(&cell);
            agree(&tcp, &cell.station.world_t_fixed_tcp(), "the fixed TCP").unwrap();
            let theirs = cell
                .station
                .mount_box(cell.gripper.tcp_offset)
                .transformed(&cell.station.world_t_station());
            assert_eq!(corners(&mount), corners(&theirs), "tilt {tilt}, yaw {yaw}");
        }
        let geo = Geometry::new(&cell).unwrap();
        assert_eq!(geo.obstacles.len(), 2);
        for ((name, b), o) in geo.obstacles.iter().zip(&cell.obstacles) {
            assert_eq!(name, &format!("obstacle `{}`", o.name));
            assert_eq!(corners(b), corners(&o.obb()));
        }
    }
}
