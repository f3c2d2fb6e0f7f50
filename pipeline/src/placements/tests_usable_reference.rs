//! The usable-grasp check as it was before its filters ([`super::separation`]): every pair
//! through the exact tests, in their old order. The tests of `usable` compare the filtered check
//! against it, pair by pair and count by count (an independent path: no filter, no shared code
//! but the exact tests themselves).

use super::collide::{aabb_overlap, obb_aabb, MARGIN};
use super::gripper::{mount_box, station_obstacles, station_t_fixed_tcp};
use super::usable::swept_open_boxes;
use super::{
    check_grasp, GraspRef, Origin, Placement, PlacementError, PlacementParams, Support, Usable,
    UsableStats,
};
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::collide::{obb_cylinder::obb_cylinder, obb_obb};
use regrasp_query::math::{Matrix3, Point3, Pose, Real, Vector3};
use regrasp_query::shapes::{Obb, VerticalCylinder};

/// The robot gripper of one grasp in the object frame: the closed boxes (base, fingers, pads),
/// then the open boxes swept along the approach; with each box's axes as a matrix, so that the
/// table test needs no quaternion arithmetic.
struct Hand {
    boxes: [Obb; 10],
    axes: [Matrix3; 10],
}

fn hand(cell: &Cell, g: &GraspRef) -> Hand {
    let closed = cell.gripper.boxes(g.jaw_width);
    let open = swept_open_boxes(cell, g.jaw_width);
    let boxes: [Obb; 10] = std::array::from_fn(|i| {
        if i < 5 { closed[i] } else { open[i - 5] }.transformed(&g.object_t_tcp)
    });
    let axes = boxes.map(|b| *b.pose.rotation.to_rotation_matrix().matrix());
    Hand { boxes, axes }
}

/// What a placement's support is made of, in the station frame.
enum Obstacle {
    None,
    Pin { radius: Real, height: Real },
    Gripper(Box<Fixed>),
}

/// The fixed gripper closed at a placement's jaw width, and its mount: each box with its bounds,
/// the bounds of all, and the two pads; the cell's obstacles with their bounds (station frame).
struct Fixed {
    boxes: Vec<(Obb, (Point3, Point3))>,
    bounds: (Point3, Point3),
    pads: [Obb; 2],
    obstacles: Vec<(Obb, (Point3, Point3))>,
}

fn obstacle(cell: &Cell, p: &Placement) -> Obstacle {
    match (p.support, &p.origin) {
        (Support::Pin, _) => Obstacle::Pin {
            radius: cell.station.pin.radius,
            height: cell.station.pin.height,
        },
        (Support::Gripper, Origin::Grasp { jaw_width, .. }) => {
            let tcp = station_t_fixed_tcp(cell);
            let mut boxes: Vec<Obb> = cell
                .gripper
                .boxes(*jaw_width)
                .iter()
                .map(|b| b.transformed(&tcp))
                .collect();
            let pads = [boxes[3], boxes[4]];
            boxes.push(mount_box(cell));
            let boxes: Vec<(Obb, (Point3, Point3))> =
                boxes.iter().map(|b| (*b, obb_aabb(b))).collect();
            let mut bounds = boxes[0].1;
            for (_, (lo, hi)) in &boxes[1..] {
                bounds = (bounds.0.inf(lo), bounds.1.sup(hi));
            }
            let obstacles = station_obstacles(cell)
                .into_iter()
                .map(|b| (b, obb_aabb(&b)))
                .collect();
            Obstacle::Gripper(Box::new(Fixed {
                boxes,
                bounds,
                pads,
                obstacles,
            }))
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
    Obstacle,
}

/// A placement's pose, also as a matrix.
struct Place {
    pose: Pose,
    r: Matrix3,
}

fn check(hand: &Hand, place: &Place, obstacle: &Obstacle, p: &PlacementParams) -> Option<Reject> {
    // The table first, from the z row alone: a box within the clearance of z <= 0 (the same
    // support-point test as `HalfSpace::intersects_obb`).
    let rz = place.r.row(2);
    let tz = place.pose.translation.vector.z;
    for (b, axes) in hand.boxes.iter().zip(&hand.axes) {
        let z = rz.dot(&b.pose.translation.vector.transpose()) + tz;
        let reach: Real = (0..3)
            .map(|i| b.half[i] * rz.dot(&axes.column(i).transpose()).abs())
            .sum();
        if z - reach <= p.grasp_table_clearance.max(0.0) {
            return Some(Reject::Table);
        }
    }
    // Each box's bounds from the matrices; its posed `Obb` only for the exact tests.
    let bounds = |i: usize| {
        let b = &hand.boxes[i];
        let c = place.r * b.pose.translation.vector + place.pose.translation.vector;
        let m = place.r * hand.axes[i];
        let e = Vector3::from_fn(|r, _| (0..3).map(|k| (m[(r, k)] * b.half[k]).abs()).sum());
        (Point3::from(c - e), Point3::from(c + e))
    };
    let posed = |i: usize| hand.boxes[i].transformed(&place.pose);
    match obstacle {
        Obstacle::None => None,
        Obstacle::Pin { radius, height } => {
            let (r, h) = (*radius, *height);
            let pin = (Point3::new(-r, -r, 0.0), Point3::new(r, r, h));
            let cylinder = VerticalCylinder {
                centre: [0.0, 0.0],
                bottom: 0.0,
                top: h,
                radius: r,
            };
            (0..10)
                .any(|i| {
                    aabb_overlap(&bounds(i), &pin) && obb_cylinder(&posed(i), &cylinder, MARGIN)
                })
                .then_some(Reject::Support)
        }
        Obstacle::Gripper(g) => {
            let (fixed, all, pads) = (&g.boxes, &g.bounds, &g.pads);
            for i in 0..10 {
                let bb = bounds(i);
                if !aabb_overlap(&bb, all) {
                    continue;
                }
                let b = posed(i);
                if fixed
                    .iter()
                    .any(|(f, fb)| aabb_overlap(&bb, fb) && obb_obb::intersects(&b, f, 0.0))
                {
                    return Some(Reject::Support);
                }
            }
            // The closed pads (boxes 3 and 4) against the fixed pads, with the pad clearance.
            let near = |i: usize| {
                pads.iter()
                    .any(|f| obb_obb::intersects(&posed(i), f, p.pad_clearance))
            };
            if near(3) || near(4) {
                return Some(Reject::Pads);
            }
            let blocked = (0..10).any(|i| {
                let bb = bounds(i);
                g.obstacles
                    .iter()
                    .any(|(o, ob)| aabb_overlap(&bb, ob) && obb_obb::intersects(&posed(i), o, 0.0))
            });
            blocked.then_some(Reject::Obstacle)
        }
    }
}

/// The reference: for each placement, the robot grasps usable there: (placement, grasp) index pairs sorted by
/// placement then grasp. Parallel over placements; the result does not depend on the number of
/// threads.
///
/// Errors on a grasp with a jaw width outside the stroke or a non-finite pose.
pub fn reference_usable_grasps(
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
    let per: Vec<(Vec<Usable>, [u64; 4])> = placements
        .par_iter()
        .enumerate()
        .map(|(pi, p)| {
            let obs = obstacle(cell, p);
            let place = Place {
                pose: p.station_t_object,
                r: *p.station_t_object.rotation.to_rotation_matrix().matrix(),
            };
            let mut counts = [0u64; 4];
            let mut ok = Vec::new();
            for (gi, h) in hands.iter().enumerate() {
                match check(h, &place, &obs, params) {
                    None => ok.push(Usable {
                        placement: pi as u32,
                        grasp: grasps[gi].id.0,
                    }),
                    Some(r) => counts[r as usize] += 1,
                }
            }
            (ok, counts)
        })
        .collect();
    let mut stats = UsableStats {
        pairs: (placements.len() * grasps.len()) as u64,
        ..Default::default()
    };
    let mut out = Vec::new();
    for (ok, c) in per {
        stats.rejected_table += c[0];
        stats.rejected_support += c[1];
        stats.rejected_pads += c[2];
        stats.rejected_obstacle += c[3];
        out.extend(ok);
    }
    stats.usable = out.len() as u64;
    Ok((out, stats))
}
