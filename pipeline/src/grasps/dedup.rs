//! Removal of near-identical grasps (the facet and curved samplers can find the same grasp, and a
//! curved sample and its antipode give the two pad-swapped versions of one grasp).

use super::Grasp;
use regrasp_query::math::{Real, Vector3};
use std::collections::HashMap;

/// True when `a` and `b` touch the same two points (in either order, within `dist`) at the same
/// depth on the pads (within `dist`) with approach axes within `angle`: the same grasp, up to the
/// gripper's half-turn symmetry.
pub fn same_grasp(a: &Grasp, b: &Grasp, dist: Real, angle: Real) -> bool {
    let close = |i: usize, j: usize| (a.contacts[i] - b.contacts[j]).norm() <= dist;
    let contacts = (close(0, 0) && close(1, 1)) || (close(0, 1) && close(1, 0));
    let contacts = contacts && (a.contact_depth - b.contact_depth).abs() <= dist;
    let za = a.object_t_tcp.rotation * Vector3::z();
    let zb = b.object_t_tcp.rotation * Vector3::z();
    contacts && za.dot(&zb) >= angle.cos()
}

/// Keeps the first of each group of duplicates, in the given order; returns the kept grasps and
/// how many were dropped.
///
/// Duplicates have contact midpoints within `dist` of each other, so a hash grid of cell `dist`
/// over the midpoints finds every candidate among the 27 neighbouring cells.
pub fn dedup(grasps: Vec<Grasp>, dist: Real, angle: Real) -> (Vec<Grasp>, u64) {
    if dist <= 0.0 {
        return (grasps, 0);
    }
    let key = |g: &Grasp| {
        let c = (g.contacts[0].coords + g.contacts[1].coords) * (0.5 / dist);
        [c.x.floor() as i64, c.y.floor() as i64, c.z.floor() as i64]
    };
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let mut kept: Vec<Grasp> = Vec::with_capacity(grasps.len());
    let mut dropped = 0;
    for g in grasps {
        let k = key(&g);
        let mut dup = false;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = cells.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                        if list.iter().any(|&i| same_grasp(&kept[i], &g, dist, angle)) {
                            dup = true;
                            break 'search;
                        }
                    }
                }
            }
        }
        if dup {
            dropped += 1;
        } else {
            cells.entry(k).or_default().push(kept.len());
            kept.push(g);
        }
    }
    (kept, dropped)
}
