//! Breadth-first layers over the two-layer graph: for every station node, the fewest station
//! nodes on a path from the task's start (or goal) to it, expanding each grasp once.
//!
//! A grasp feasible at several nodes joins them all, so expanding grasps rather than edges
//! costs O(reach entries) instead of O(edges); the search stops at the first layer that
//! touches the other end (or at a depth limit), so a one-regrasp task reads little more than
//! the nodes of its start grasps.

use super::ends::End;
use super::search::{is_removed, Removed};
use crate::store::Graph;

/// Unreached (or beyond the limit).
pub const FAR: u32 = u32::MAX;

/// Layers from one end of the task.
pub struct Layers {
    /// `dist[v]`: the number of station nodes on the shortest path from the end to node v,
    /// counting v (1 for nodes sharing a live candidate grasp with the end); `FAR` when
    /// unreachable or deeper than where the search stopped.
    pub dist: Vec<u32>,
    /// The first layer holding a node that shares a grasp marked in `target`, if any.
    pub touched: Option<u32>,
}

/// Layers from `end`, up to `limit` layers, stopping after the first layer with a node that has
/// a live option whose grasp is marked in `target` (by grasp id).
pub fn layers(
    graph: &Graph,
    end: &End,
    removed: &Removed,
    limit: u32,
    target: Option<&[bool]>,
) -> Layers {
    let mut dist = vec![FAR; graph.nodes.len()];
    let mut expanded = vec![false; graph.nodes_of_grasp.len()];
    let touches = |v: u32| {
        target.is_some_and(|t| {
            graph.nodes[v as usize]
                .options
                .iter()
                .any(|o| t[o.grasp.0 as usize] && !is_removed(removed, v, o.grasp))
        })
    };
    let mut touched = None;
    let mut frontier = Vec::new();
    for (slot, g) in end.candidates.iter().enumerate() {
        if !end.alive(slot) {
            continue;
        }
        for &(v, _) in &graph.nodes_of_grasp[g.0 as usize] {
            if dist[v as usize] == FAR && !is_removed(removed, v, *g) {
                dist[v as usize] = 1;
                frontier.push(v);
                if touched.is_none() && touches(v) {
                    touched = Some(1);
                }
            }
        }
    }
    let mut level = 1;
    let mut next = Vec::new();
    while !frontier.is_empty() && touched.is_none() && level < limit {
        for &u in &frontier {
            for o in &graph.nodes[u as usize].options {
                let g = o.grasp;
                if expanded[g.0 as usize] || is_removed(removed, u, g) {
                    continue;
                }
                expanded[g.0 as usize] = true;
                for &(v, _) in &graph.nodes_of_grasp[g.0 as usize] {
                    if dist[v as usize] == FAR && !is_removed(removed, v, g) {
                        dist[v as usize] = level + 1;
                        next.push(v);
                        if touched.is_none() && touches(v) {
                            touched = Some(level + 1);
                        }
                    }
                }
            }
        }
        std::mem::swap(&mut frontier, &mut next);
        next.clear();
        level += 1;
    }
    Layers { dist, touched }
}
