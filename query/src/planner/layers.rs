//! Breadth-first layers over the two-layer graph: for every station node, the fewest station
//! nodes on a path from the task's start (or goal) to it, expanding each grasp once.
//!
//! A grasp feasible at several nodes joins them all, so expanding grasps rather than edges
//! costs O(reach entries) instead of O(edges); the planner uses the layers to find the fewest
//! regrasps and to restrict the cost search to the nodes on such paths.

use super::ends::End;
use super::search::Removed;
use crate::store::Graph;

/// Unreached.
pub const FAR: u32 = u32::MAX;

/// `dist[v]`: the number of station nodes on the shortest path from `end` to node v, counting
/// v (1 for nodes sharing a live candidate grasp with the end); `FAR` when unreachable.
pub fn layers(graph: &Graph, end: &End, removed: &Removed) -> Vec<u32> {
    let mut dist = vec![FAR; graph.nodes.len()];
    let mut expanded = vec![false; graph.nodes_of_grasp.len()];
    let mut frontier = Vec::new();
    for (slot, g) in end.candidates.iter().enumerate() {
        if !end.alive(slot) {
            continue;
        }
        for &(v, _) in &graph.nodes_of_grasp[g.0 as usize] {
            if dist[v as usize] == FAR && !removed.contains(&(v, *g)) {
                dist[v as usize] = 1;
                frontier.push(v);
            }
        }
    }
    let mut level = 1;
    let mut next = Vec::new();
    while !frontier.is_empty() {
        for &u in &frontier {
            for o in &graph.nodes[u as usize].options {
                let g = o.grasp;
                if expanded[g.0 as usize] || removed.contains(&(u, g)) {
                    continue;
                }
                expanded[g.0 as usize] = true;
                for &(v, _) in &graph.nodes_of_grasp[g.0 as usize] {
                    if dist[v as usize] == FAR && !removed.contains(&(v, g)) {
                        dist[v as usize] = level + 1;
                        next.push(v);
                    }
                }
            }
        }
        std::mem::swap(&mut frontier, &mut next);
        next.clear();
        level += 1;
    }
    dist
}
