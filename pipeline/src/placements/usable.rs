//! The robot grasps usable at each placement: the robot's gripper, closed on the part at the
//! grasp's jaw width and open to its full stroke along the approach (from the grasp pose back by
//! `cell.approach_distance` along its approach axis), must hit neither the table nor the support.
//!
//! The support is the placement's: nothing more for the plane; the pin's cylinder; the fixed
//! gripper's boxes (closed to its own grasp's jaw width) and its mount, and the robot's pads must
//! keep `pad_clearance` from the fixed gripper's pads. The part itself is not tested: the grasp
//! stage made every grasp clear of it. Plane and pin placements are tested at their canonical
//! yaw; the table and the pin are symmetric about the station's z axis, so any yaw gives the same.

use super::collide::{aabb_overlap, obb_aabb, obb_vertical_cylinder};
use regrasp_query::collide::{halfspace::HalfSpace, obb_obb};
use super::gripper::{mount_box, station_t_fixed_tcp};
use super::{check_grasp, GraspRef, Origin, Placement, PlacementError, PlacementParams, Support};
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::math::{Point3, Real};
use regrasp_query::shapes::Obb;

/// One usable (placement, grasp) pair: indices into the slices given to [`usable_grasps`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Usable {
    /// Index of the placement.
    pub placement: u32,
    /// Index of the robot grasp.
    pub grasp: u32,
}

/// Counts of the usable-grasp check.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct UsableStats {
    /// (placement, grasp) pairs checked.
    pub pairs: u64,
    /// The gripper comes within `grasp_table_clearance` of the table.
    pub rejected_table: u64,
    /// The gripper hits the pin, or the fixed gripper or its mount.
    pub rejected_support: u64,
    /// The robot's pads come within `pad_clearance` of the fixed gripper's pads.
    pub rejected_pads: u64,
    /// Usable pairs.
    pub usable: u64,
}

/// The robot gripper of one grasp in the object frame: the closed boxes (base, fingers, pads),
/// then the open boxes swept along the approach.
struct Hand {
    boxes: Vec<Obb>,
}

/// The open gripper's boxes swept back by `d` along the approach axis (TCP -z): each box is
/// axis-aligned in the TCP frame, so the sweep is the box lengthened towards -z.
pub(crate) fn swept_open_boxes(cell: &Cell) -> [Obb; 5] {
    let d = cell.approach_distance;
    cell.gripper.boxes(cell.gripper.stroke_max).map(|b| {
        let mut s = b;
        s.half.z += d / 2.0;
        s.pose.translation.vector.z -= d / 2.0;
        s
    })
}

fn hand(cell: &Cell, g: &GraspRef) -> Hand {
    let closed = cell.gripper.boxes(g.jaw_width);
    let mut boxes: Vec<Obb> = closed.iter().map(|b| b.transformed(&g.object_t_tcp)).collect();
    boxes.extend(swept_open_boxes(cell).iter().map(|b| b.transformed(&g.object_t_tcp)));
    Hand { boxes }
}

/// What a placement's support is made of, in the station frame.
enum Obstacle {
    None,
    Pin { radius: Real, height: Real },
    Gripper { boxes: Vec<Obb>, bounds: (Point3, Point3), pads: [Obb; 2] },
}

fn obstacle(cell: &Cell, p: &Placement) -> Obstacle {
    match (p.support, &p.origin) {
        (Support::Pin, _) => Obstacle::Pin { radius: cell.station.pin.radius, height: cell.station.pin.height },
        (Support::Gripper, Origin::Grasp { jaw_width, .. }) => {
            let tcp = station_t_fixed_tcp(cell);
            let mut boxes: Vec<Obb> = cell.gripper.boxes(*jaw_width).iter().map(|b| b.transformed(&tcp)).collect();
            let pads = [boxes[3], boxes[4]];
            boxes.push(mount_box(cell));
            let mut bounds = obb_aabb(&boxes[0]);
            for b in &boxes[1..] {
                let (lo, hi) = obb_aabb(b);
                bounds = (bounds.0.inf(&lo), bounds.1.sup(&hi));
            }
            Obstacle::Gripper { boxes, bounds, pads }
        }
        _ => Obstacle::None,
    }
}

/// Why a pair is rejected, or `None` when the grasp is usable.
#[derive(Clone, Copy, PartialEq)]
enum Reject {
    Table,
    Support,
    Pads,
}

fn check(hand: &Hand, place: &regrasp_query::math::Pose, obstacle: &Obstacle, p: &PlacementParams) -> Option<Reject> {
    let boxes: Vec<Obb> = hand.boxes.iter().map(|b| b.transformed(place)).collect();
    let table = HalfSpace::table(0.0);
    if boxes.iter().any(|b| table.intersects_obb(b, p.grasp_table_clearance)) {
        return Some(Reject::Table);
    }
    match obstacle {
        Obstacle::None => None,
        Obstacle::Pin { radius, height } => {
            boxes.iter().any(|b| obb_vertical_cylinder(b, *radius, *height)).then_some(Reject::Support)
        }
        Obstacle::Gripper { boxes: fixed, bounds, pads } => {
            for b in &boxes {
                let bb = obb_aabb(b);
                if aabb_overlap(&bb, bounds)
                    && fixed.iter().any(|f| aabb_overlap(&bb, &obb_aabb(f)) && obb_obb::intersects(b, f, 0.0))
                {
                    return Some(Reject::Support);
                }
            }
            // The closed pads are boxes 3 and 4.
            let near = |m: &Obb| pads.iter().any(|f| obb_obb::intersects(m, f, p.pad_clearance));
            boxes[3..5].iter().any(near).then_some(Reject::Pads)
        }
    }
}

/// For each placement, the robot grasps usable there: (placement, grasp) index pairs sorted by
/// placement then grasp. Parallel over placements; the result does not depend on the number of
/// threads.
///
/// Errors on a grasp with a jaw width outside the stroke or a non-finite pose.
pub fn usable_grasps(
    cell: &Cell,
    placements: &[Placement],
    grasps: &[GraspRef],
    params: &PlacementParams,
) -> Result<(Vec<Usable>, UsableStats), PlacementError> {
    let stroke = (cell.gripper.stroke_min, cell.gripper.stroke_max);
    for g in grasps {
        check_grasp(g, stroke)?;
    }
    let hands: Vec<Hand> = grasps.iter().map(|g| hand(cell, g)).collect();
    let per: Vec<(Vec<Usable>, [u64; 3])> = placements
        .par_iter()
        .enumerate()
        .map(|(pi, p)| {
            let obs = obstacle(cell, p);
            let mut counts = [0u64; 3];
            let mut ok = Vec::new();
            for (gi, h) in hands.iter().enumerate() {
                match check(h, &p.station_t_object, &obs, params) {
                    None => ok.push(Usable { placement: pi as u32, grasp: gi as u32 }),
                    Some(r) => counts[r as usize] += 1,
                }
            }
            (ok, counts)
        })
        .collect();
    let mut stats = UsableStats { pairs: (placements.len() * grasps.len()) as u64, ..Default::default() };
    let mut out = Vec::new();
    for (ok, c) in per {
        stats.rejected_table += c[0];
        stats.rejected_support += c[1];
        stats.rejected_pads += c[2];
        out.extend(ok);
    }
    stats.usable = out.len() as u64;
    Ok((out, stats))
}
