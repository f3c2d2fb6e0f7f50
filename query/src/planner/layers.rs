//! Breadth-first layers over the two-layer graph: for every station node, the fewest station
//! nodes on a path from the task's start (or goal) to it, expanding each grasp once.
//!
//! A grasp feasible at several nodes joins them all, so expanding grasps rather than edges
//! costs O(reach entries) instead of O(edges); the search stops at the first layer that
//! touches the other end (or at a depth limit), so a one-regrasp task reads little more than
//! the nodes of its start grasps. With no removed option (the usual case) the same layers are
//! found 64 nodes at a time from `Graph::node_bits`, which on the dense k = 0 graphs costs
//! O(grasps x nodes / 64) per layer instead of the layer's reach entries.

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
///
/// With no removed option the layers are found 64 nodes at a time (`by_words`), else grasp by
/// grasp (`by_grasps`); the two give the same layers (tested).
pub fn layers(
    graph: &Graph,
    end: &End,
    removed: &Removed,
    limit: u32,
    target: Option<&[bool]>,
) -> Layers {
    if removed.is_empty() {
        by_words(graph, end, limit, target)
    } else {
        by_grasps(graph, end, removed, limit, target)
    }
}

/// `layers` with no removed option, over `Graph::node_bits`: a layer is the nodes of the grasps
/// found at the previous layer's nodes (and not expanded before) that no earlier layer holds.
///
/// Performance: O(grasps x nodes / 64) per layer, instead of O(reach entries of the layer).
pub(super) fn by_words(graph: &Graph, end: &End, limit: u32, target: Option<&[bool]>) -> Layers {
    let (n, grasps) = (graph.nodes.len(), graph.nodes_of_grasp.len());
    let words = n.div_ceil(64);
    let union = |of: &[usize]| -> Vec<u64> {
        (0..words)
            .map(|w| {
                let word = graph.node_word(w);
                of.iter().fold(0u64, |m, &g| m | word[g])
            })
            .collect()
    };
    let live: Vec<usize> = (0..end.candidates.len())
        .filter(|&s| end.alive(s))
        .map(|s| end.candidates[s].0 as usize)
        .collect();
    let aim = target.map(|t| union(&(0..grasps).filter(|&g| t[g]).collect::<Vec<_>>()));
    let mut dist = vec![FAR; n];
    let mut reached = vec![0u64; words];
    let mut frontier = union(&live);
    let mut expanded = vec![false; grasps];
    let mut level = 1;
    let mut touched = None;
    loop {
        // Mark the new layer, and whether it touches the target.
        for (w, &bits) in frontier.iter().enumerate() {
            reached[w] |= bits;
            let mut b = bits;
            while b != 0 {
                dist[w * 64 + b.trailing_zeros() as usize] = level;
                b &= b - 1;
            }
            if aim.as_ref().is_some_and(|a| a[w] & bits != 0) {
                touched = Some(level);
            }
        }
        if touched.is_some() || level >= limit || frontier.iter().all(|&b| b == 0) {
            break;
        }
        // The grasps found at the layer's nodes, not expanded before.
        let mut found = vec![false; grasps];
        for (w, &bits) in frontier.iter().enumerate() {
            if bits != 0 {
                for (f, &word) in found.iter_mut().zip(graph.node_word(w)) {
                    *f |= word & bits != 0;
                }
            }
        }
        let fresh: Vec<usize> = (0..grasps)
            .filter(|&g| found[g] && !std::mem::replace(&mut expanded[g], true))
            .collect();
        frontier = union(&fresh);
        for (f, r) in frontier.iter_mut().zip(&reached) {
            *f &= !r;
        }
        level += 1;
    }
    Layers { dist, touched }
}

/// `layers` grasp by grasp, skipping removed options.
///
/// Performance: O(reach entries of the layers expanded).
pub(super) fn by_grasps(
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
