//! Gripper placements: the part held by the fixed gripper, one placement per grasp.
//!
//! The fixed gripper points up at the station (`Station::world_t_fixed_tcp`), so the part's pose is
//! `station_T_fixed_tcp * inverse(object_T_tcp)`. A grasp is dropped when the held part comes
//! within `held_table_clearance` of the table or touches the gripper's base or its mount (the box
//! from the table up to the flange). The part against the fingers and pads was checked by the
//! grasp stage, which built the grasp.

use super::collide::{aabb_overlap, obb_aabb, triangle_obb};
use super::{
    check_grasp, GraspRef, Origin, Part, Placement, PlacementError, PlacementParams, Support,
};
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::math::{pose_xyz_yaw, Point3, Pose, Vector3};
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
    /// Placements kept.
    pub kept: u64,
}

/// The fixed gripper's TCP in the station frame.
pub(crate) fn station_t_fixed_tcp(cell: &Cell) -> Pose {
    let f = &cell.station.fixed_gripper;
    pose_xyz_yaw(0.0, 0.0, f.tcp_height, f.yaw)
}

/// The fixed gripper's mount in the station frame: a square box from the table to the flange,
/// turned with the gripper.
pub(crate) fn mount_box(cell: &Cell) -> Obb {
    let f = &cell.station.fixed_gripper;
    let top = f.tcp_height - cell.gripper.tcp_offset;
    Obb {
        pose: pose_xyz_yaw(0.0, 0.0, top / 2.0, f.yaw),
        half: Vector3::new(f.mount_side / 2.0, f.mount_side / 2.0, top / 2.0),
    }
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
    let tri_boxes: Vec<(Point3, Point3)> = (0..part.mesh.triangles.len())
        .map(|t| {
            let c = part.mesh.corners(t);
            (c[0].inf(&c[1]).inf(&c[2]), c[0].sup(&c[1]).sup(&c[2]))
        })
        .collect();
    let verdicts: Vec<Result<Placement, bool>> = grasps
        .par_iter()
        .map(|g| {
            let station_t_object = fixed * g.object_t_tcp.inverse();
            let lowest = part
                .mesh
                .vertices
                .iter()
                .map(|p| (station_t_object * p).z)
                .fold(f64::INFINITY, f64::min);
            if lowest < params.held_table_clearance {
                return Err(true);
            }
            let object_t_station = station_t_object.inverse();
            let base = cell.gripper.boxes(g.jaw_width)[0].transformed(&g.object_t_tcp);
            for b in [mount.transformed(&object_t_station), base] {
                let bb = obb_aabb(&b);
                let hit = (0..part.mesh.triangles.len()).any(|t| {
                    aabb_overlap(&tri_boxes[t], &bb) && triangle_obb(&part.mesh.corners(t), &b)
                });
                if hit {
                    return Err(false);
                }
            }
            Ok(Placement {
                support: Support::Gripper,
                station_t_object,
                stability: None,
                origin: Origin::Grasp {
                    grasp: g.id,
                    jaw_width: g.jaw_width,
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
            Err(true) => stats.rejected_table += 1,
            Err(false) => stats.rejected_mount += 1,
        }
    }
    stats.kept = out.len() as u64;
    Ok((out, stats))
}
