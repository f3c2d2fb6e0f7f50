//! Gripper placements: the part held by the fixed gripper, one placement per grasp.
//!
//! The fixed gripper stands at the station in the pose of `Station::station_t_fixed_tcp` (jaws up,
//! or tilted about its closing axis), so the part's pose is
//! `station_T_fixed_tcp * inverse(object_T_tcp)`. A grasp is dropped when the held part comes
//! within `held_table_clearance` of the table or touches the gripper's base or its mount (the
//! column of `Station::mount_box`), or a cell obstacle, or when its weight would make it slip in
//! the pads ([`hold_ratio`] below `grip_safety_factor`). The part against the fingers and pads was
//! checked by the grasp stage, which built the grasp.

use super::collide::obb_aabb;
use super::tree::TriangleTree;
use super::{
    check_grasp, GraspRef, Origin, Part, Placement, PlacementError, PlacementParams, Support,
};
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::collide::triangle_obb;
use regrasp_query::math::{Point3, Pose, Real, Vector3};
use regrasp_query::shapes::Obb;

/// Counts of the gripper placement search.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GripperStats {
    /// Grasps given.
    pub grasps: u64,
    /// Held part too close to the table.
    pub rejected_table: u64,
    /// Held part touching the fixed gripper's base or its mount.
    pub rejected_mount: u64,
    /// Held part touching a cell obstacle.
    pub rejected_obstacle: u64,
    /// The part's weight would slide or twist it in the pads.
    pub rejected_slip: u64,
    /// Placements kept.
    pub kept: u64,
}

/// Why a grasp gives no gripper placement.
enum Drop {
    Table,
    Mount,
    Obstacle,
    Slip,
}

/// The fixed gripper's TCP in the station frame (`Station::station_t_fixed_tcp`).
pub(crate) fn station_t_fixed_tcp(cell: &Cell) -> Pose {
    cell.station.station_t_fixed_tcp()
}

/// The fixed gripper's mount in the station frame (`Station::mount_box`).
pub(crate) fn mount_box(cell: &Cell) -> Obb {
    cell.station.mount_box(cell.gripper.tcp_offset)
}

/// The cell's obstacles in the station frame.
pub(crate) fn station_obstacles(cell: &Cell) -> Vec<Obb> {
    let station_t_world = cell.station.world_t_station().inverse();
    cell.obstacles
        .iter()
        .map(|o| o.obb().transformed(&station_t_world))
        .collect()
}

/// How many times its weight the fixed gripper's pads hold a part of `mass` kg whose centre of
/// mass is at `com` (station frame), the contact line passing through `tcp` along `closing` (unit).
///
/// Each pad presses with `grip_force`; with Coulomb friction `mu` the two pads resist a load in
/// their plane (gravity's component across the closing axis) up to 2 mu F, and a twist about the
/// contact line up to 2 mu F `torsion_radius`. Gravity's component along the closing axis is
/// taken by the pads' normal forces. The combined load is judged on the linear limit surface
/// (inside the true, elliptic one: conservative): the ratio is 1 / (force / 2 mu F + torque /
/// (2 mu F r)), infinite for a weightless part.
pub fn hold_ratio(
    mass: Real,
    com: &Point3,
    tcp: &Point3,
    closing: &Vector3,
    grip_force: Real,
    mu: Real,
    torsion_radius: Real,
) -> Real {
    let weight = Vector3::new(0.0, 0.0, -9.81 * mass);
    let across = (weight - closing * weight.dot(closing)).norm();
    let twist = (com - tcp).cross(&weight).dot(closing).abs();
    let friction = 2.0 * mu * grip_force;
    let load = across / friction
        + if twist == 0.0 {
            0.0
        } else {
            twist / (friction * torsion_radius)
        };
    1.0 / load
}

/// The gripper placements of `part`, one per kept grasp, in the order of `grasps`.
///
/// Errors on a grasp with a jaw width outside the stroke or a non-finite pose.
pub fn gripper_placements(
    part: &Part,
    cell: &Cell,
    grasps: &[GraspRef],
    params: &PlacementParams,
) -> Result<(Vec<Placement>, GripperStats), PlacementError> {
    let stroke = (cell.gripper.stroke_min, cell.gripper.stroke_max);
    for g in grasps {
        check_grasp(g, stroke)?;
    }
    let fixed = station_t_fixed_tcp(cell);
    let mount = mount_box(cell);
    let obstacles = station_obstacles(cell);
    let tri_boxes: Vec<(Point3, Point3)> = (0..part.mesh.triangles.len())
        .map(|t| {
            let c = part.mesh.corners(t);
            (c[0].inf(&c[1]).inf(&c[2]), c[0].sup(&c[1]).sup(&c[2]))
        })
        .collect();
    let tree = TriangleTree::new(&tri_boxes);
    let mass = part.volume * params.density;
    let verdicts: Vec<Result<Placement, Drop>> = grasps
        .par_iter()
        .map(|g| {
            let station_t_object = fixed * g.object_t_tcp.inverse();
            // The lowest point of the part is a vertex of its hull.
            let lowest = part
                .hull
                .points
                .iter()
                .map(|p| (station_t_object * p).z)
                .fold(f64::INFINITY, f64::min);
            if lowest < params.held_table_clearance {
                return Err(Drop::Table);
            }
            let object_t_station = station_t_object.inverse();
            let base = cell.gripper.boxes(g.jaw_width)[0].transformed(&g.object_t_tcp);
            let touches = |b: &Obb| {
                let bb = obb_aabb(b);
                tree.any(&bb, |t| {
                    triangle_obb::intersects(&part.mesh.corners(t), b, 0.0)
                })
            };
            if [mount.transformed(&object_t_station), base]
                .iter()
                .any(touches)
            {
                return Err(Drop::Mount);
            }
            if obstacles
                .iter()
                .any(|o| touches(&o.transformed(&object_t_station)))
            {
                return Err(Drop::Obstacle);
            }
            let hold = hold_ratio(
                mass,
                &(station_t_object * part.centre_of_mass),
                &Point3::from(fixed.translation.vector),
                &(fixed.rotation * Vector3::y()),
                params.grip_force,
                params.pad_friction,
                params.pad_torsion_radius,
            );
            if hold < params.grip_safety_factor {
                return Err(Drop::Slip);
            }
            Ok(Placement {
                support: Support::Gripper,
                station_t_object,
                stability: None,
                origin: Origin::Grasp {
                    grasp: g.id,
                    jaw_width: g.jaw_width,
                    hold,
                },
            })
        })
        .collect();
    let mut stats = GripperStats {
        grasps: grasps.len() as u64,
        ..Default::default()
    };
    let mut out = Vec::new();
    for v in verdicts {
        match v {
            Ok(p) => out.push(p),
            Err(Drop::Table) => stats.rejected_table += 1,
            Err(Drop::Mount) => stats.rejected_mount += 1,
            Err(Drop::Obstacle) => stats.rejected_obstacle += 1,
            Err(Drop::Slip) => stats.rejected_slip += 1,
        }
    }
    stats.kept = out.len() as u64;
    Ok((out, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hold_ratio_matches_the_closed_form() {
        let (tcp, y) = (Point3::new(0.0, 0.0, 0.25), Vector3::y());
        // 0.1 kg on the contact line, closing axis horizontal: only the in-plane load, 0.981 N
        // against 2 * 0.5 * 100 N of friction.
        let on_line = hold_ratio(0.1, &tcp, &tcp, &y, 100.0, 0.5, 0.005);
        assert!((on_line - 100.0 / 0.981).abs() < 1e-9, "{on_line}");
        // 5 cm off the line: a twist of 0.05 * 0.981 N m against 100 N * 0.005 m.
        let off = hold_ratio(
            0.1,
            &Point3::new(0.05, 0.0, 0.25),
            &tcp,
            &y,
            100.0,
            0.5,
            0.005,
        );
        let want = 1.0 / (0.981 / 100.0 + 0.05 * 0.981 / 0.5);
        assert!((off - want).abs() < 1e-9, "{off} vs {want}");
        // An offset along the closing axis makes no twist about it.
        let along = hold_ratio(
            0.1,
            &Point3::new(0.0, 0.05, 0.25),
            &tcp,
            &y,
            100.0,
            0.5,
            0.005,
        );
        assert!((along - on_line).abs() < 1e-9);
        // Closing axis vertical: the weight is taken by the pads' normal forces.
        assert!(hold_ratio(0.1, &tcp, &tcp, &Vector3::z(), 100.0, 0.5, 0.005).is_infinite());
        // Holding scales with the grip force, and at the datasheet's least force a heavy part
        // held far from its centre of mass slips.
        let weak = hold_ratio(
            0.5,
            &Point3::new(0.08, 0.0, 0.25),
            &tcp,
            &y,
            20.0,
            0.5,
            0.005,
        );
        let strong = hold_ratio(
            0.5,
            &Point3::new(0.08, 0.0, 0.25),
            &tcp,
            &y,
            200.0,
            0.5,
            0.005,
        );
        assert!(
            weak < 1.0 && (strong / weak - 10.0).abs() < 1e-9,
            "{weak} {strong}"
        );
    }
}
