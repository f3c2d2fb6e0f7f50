//! Static obstacles of the cell (`[[cell.obstacles]]`): boxes standing in the cell whatever support
//! is in use, such as a wall behind the station or a fixture beside it.
//!
//! Validation in two steps: the values of each box (finite, positive extents, a name of its own)
//! when the file is read, then its place once the robot and gripper are known: a box may not
//! overlap the robot's base, a station fixture (the pin, the fixed gripper over its whole stroke,
//! its mount) or stand over a task position; the error names the obstacle and what it meets.

use super::{Cell, Checker, ConfigError};
use crate::collide::{capsule_obb, obb_obb};
use crate::math::{pose_xyz_yaw, Point3, Vector3};
use crate::pick::Shape;
use crate::shapes::VerticalCylinder;
use crate::shapes::{Capsule, Obb};
use serde::Deserialize;
use std::path::Path;

/// A box obstacle: centre in the world, half extents along its own axes, turned by `yaw` about
/// world z.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxObstacle {
    /// Its name, used in collision reasons (`grasp: collision forearm-wall`): lower-case letters,
    /// digits and `_`, at most 32 characters, none of the scene's own names (`table`, `part`,
    /// `pin`, `mount`).
    pub name: String,
    /// World (x, y, z) of the centre, m.
    pub centre: [f64; 3],
    /// Half extents along the box's x, y and z, m (each positive).
    pub half_extents: [f64; 3],
    /// Rotation about world z, rad (0: edges along the world axes).
    #[serde(default)]
    pub yaw: f64,
}

/// Names the pick scene gives its own obstacles and colliding things; an obstacle may not take one.
pub const RESERVED_NAMES: [&str; 4] = ["table", "part", "pin", "mount"];

impl BoxObstacle {
    /// The box in the world frame.
    pub fn obb(&self) -> Obb {
        let [x, y, z] = self.centre;
        let [hx, hy, hz] = self.half_extents;
        Obb {
            pose: pose_xyz_yaw(x, y, z, self.yaw),
            half: Vector3::new(hx, hy, hz),
        }
    }

    /// Whether the world point (x, y) lies inside the box's footprint on the table.
    fn footprint_contains(&self, x: f64, y: f64) -> bool {
        let (s, c) = self.yaw.sin_cos();
        let (dx, dy) = (x - self.centre[0], y - self.centre[1]);
        // The point in the box's frame: rotate by -yaw.
        let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
        u.abs() < self.half_extents[0] && v.abs() < self.half_extents[1]
    }
}

/// The value checks of the obstacles of a cell file.
pub(super) fn check_values(k: &mut Checker, obstacles: &[BoxObstacle]) {
    for (i, o) in obstacles.iter().enumerate() {
        let field = |f: &str| format!("cell.obstacles[{i}].{f}");
        let name_ok = !o.name.is_empty()
            && o.name.len() <= 32
            && o.name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        k.require(
            name_ok,
            &field("name"),
            format!("{:?}", o.name),
            "must be 1 to 32 lower-case letters, digits or `_`",
        );
        k.require(
            !RESERVED_NAMES.contains(&o.name.as_str()),
            &field("name"),
            format!("{:?}", o.name),
            &format!("is one of the scene's own names {RESERVED_NAMES:?}"),
        );
        if let Some(j) = obstacles[..i].iter().position(|p| p.name == o.name) {
            k.require(
                false,
                &field("name"),
                format!("{:?}", o.name),
                &format!("is already the name of cell.obstacles[{j}]"),
            );
        }
        for a in 0..3 {
            k.range(&field(&format!("centre[{a}]")), o.centre[a], -10.0, 10.0);
            let h = o.half_extents[a];
            k.require(
                h.is_finite() && h > 0.0 && h <= 5.0,
                &field(&format!("half_extents[{a}]")),
                h,
                &format!("obstacle `{}`: must be positive, at most 5 m", o.name),
            );
        }
        k.range(&field("yaw"), o.yaw, -7.0, 7.0);
        let top = o.centre[2] + o.half_extents[2];
        if top.is_finite() {
            k.require(
                top > 0.0,
                &field("centre[2]"),
                o.centre[2],
                &format!(
                    "obstacle `{}` lies entirely below the table top (z = 0)",
                    o.name
                ),
            );
        }
    }
}

/// The place checks: each obstacle against the robot's base, the station's fixtures and the task
/// positions. Touching counts as overlapping.
pub(super) fn check_place(cell: &Cell, path: &Path) -> Result<(), ConfigError> {
    let mut k = Checker::new(path);
    let st = &cell.station;
    let g = &cell.gripper;
    // The links that never move: both ends on the base axis below the shoulder.
    let base_points = |n: &str| n == "base" || n == "shoulder_base";
    let shoulder = Point3::new(0.0, 0.0, cell.robot.opw.c1);
    let at = |n: &str| {
        if n == "base" {
            Point3::origin()
        } else {
            shoulder
        }
    };
    let base_links: Vec<_> = cell
        .robot
        .links
        .iter()
        .filter(|l| base_points(&l.from) && base_points(&l.to))
        .map(|l| {
            let (a, b) = (at(&l.from), at(&l.to));
            // Lengthened by `extend` at both ends along the axis (a base link is vertical), as
            // `ChainPoints::capsule` does; a point link is not lengthened.
            let e = if a == b { 0.0 } else { l.extend };
            let (lo, hi) = (a.z.min(b.z) - e, a.z.max(b.z) + e);
            (
                l.name.as_str(),
                Capsule {
                    a: Point3::new(0.0, 0.0, lo),
                    b: Point3::new(0.0, 0.0, hi),
                    radius: l.radius,
                },
            )
        })
        .collect();
    let pin = Shape::Cylinder(VerticalCylinder {
        centre: st.position,
        bottom: 0.0,
        top: st.pin.height,
        radius: st.pin.radius,
    });
    // The fixed gripper over its whole stroke: its base, and one box around both jaws fully open
    // (which holds every narrower jaw position and the space between the pads).
    let tcp = st.world_t_fixed_tcp();
    let open = g.boxes(g.stroke_max);
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for b in &open[1..] {
        for c in b.corners() {
            lo = lo.inf(&c.coords);
            hi = hi.sup(&c.coords);
        }
    }
    let fixed = [
        ("the fixed gripper's base", open[0].transformed(&tcp)),
        (
            "the fixed gripper's jaws",
            Obb::from_min_max(lo, hi).transformed(&tcp),
        ),
        (
            "the fixed gripper's mount",
            st.mount_box(g.tcp_offset)
                .transformed(&st.world_t_station()),
        ),
    ];
    for (i, o) in cell.obstacles.iter().enumerate() {
        let b = o.obb();
        let field = format!("cell.obstacles[{i}]");
        let value = format!("{:?}", o.name);
        for (link, cap) in &base_links {
            k.require(
                !capsule_obb::intersects(cap, &b, 0.0),
                &field,
                &value,
                &format!("overlaps the robot's base (link `{link}`)"),
            );
        }
        let [sx, sy] = st.position;
        k.require(
            !pin.hits_obb(&b, 0.0),
            &field,
            &value,
            &format!("overlaps the pin at the station ({sx}, {sy})"),
        );
        for (what, f) in &fixed {
            k.require(
                !obb_obb::intersects(&b, f, 0.0),
                &field,
                &value,
                &format!("overlaps {what} at the station ({sx}, {sy})"),
            );
        }
        let on_task = (0..cell.grid.nx)
            .flat_map(|i| (0..cell.grid.ny).map(move |j| (i, j)))
            .find(|&(i, j)| {
                let [x, y] = cell.grid.position(i, j);
                o.footprint_contains(x, y)
            });
        if let Some((i, j)) = on_task {
            let [x, y] = cell.grid.position(i, j);
            k.require(
                false,
                &field,
                &value,
                &format!("stands over the task position of square ({i}, {j}) at ({x:.3}, {y:.3})"),
            );
        }
    }
    k.finish()
}
