//! The regrasp graph of one object, in memory: station nodes, their membership per k, and the
//! edges per k with the number of grasps each carries.

use crate::clusters::StoredClustering;
use crate::placements::PlacementRow;
use crate::reach::ReachRow;
use regrasp_query::ids::{GraspId, GraspSet, PlacementId};
use regrasp_query::support::Support;
use std::collections::BTreeMap;

/// A node of the upper layer: a placement at the station with one sampled rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The placement.
    pub placement: PlacementId,
    /// The rotation sample.
    pub sample: u32,
    /// The rotation about the station's vertical axis, rad.
    pub yaw: f64,
    /// The placement's support.
    pub support: Support,
}

/// An edge for one k: two nodes (a < b) and how many grasps of the k set are feasible at both.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Edge {
    /// The lower node id.
    pub a: u32,
    /// The higher node id.
    pub b: u32,
    /// Grasps feasible at both ends.
    pub grasps: u32,
}

/// The graph of one object for one k.
#[derive(Clone, Debug, PartialEq)]
pub struct KGraph {
    /// k (0: before clustering, every grasp).
    pub k: u32,
    /// The nodes in play for this k, ascending.
    pub nodes: Vec<u32>,
    /// The edges, sorted by (a, b).
    pub edges: Vec<Edge>,
}

/// The support bit of a mask (plane 1, pin 2, gripper 4).
pub fn support_bit(s: Support) -> u32 {
    u32::from(s.bit())
}

/// The station nodes of an object: one per distinct (placement, sample) in the reach rows, in
/// (placement, sample) order; returns them and the node id of each reach row.
pub fn station_nodes(placements: &[PlacementRow], reach: &[ReachRow]) -> (Vec<Node>, Vec<u32>) {
    let mut keys: BTreeMap<(u32, u32), f64> = BTreeMap::new();
    for r in reach {
        keys.entry((r.placement.0, r.sample)).or_insert(r.yaw);
    }
    let mut index = BTreeMap::new();
    let nodes: Vec<Node> = keys
        .iter()
        .enumerate()
        .map(|(i, (&(p, s), &yaw))| {
            index.insert((p, s), i as u32);
            Node {
                placement: PlacementId(p),
                sample: s,
                yaw,
                support: placements[p as usize].support,
            }
        })
        .collect();
    let of_row = reach
        .iter()
        .map(|r| index[&(r.placement.0, r.sample)])
        .collect();
    (nodes, of_row)
}

/// The graphs for k = 0 (every grasp) and every stored clustering.
///
/// The grasp set of k is its representatives and coverage representatives
/// ([`StoredClustering::grasp_set`]), for the robot and for the fixed gripper alike. A node is in
/// the graph of k unless it is a gripper placement whose fixed grasp is not in the set. An edge
/// joins two nodes of the graph when at least one grasp of the k set is feasible at both.
pub fn build_graphs(
    placements: &[PlacementRow],
    grasp_count: usize,
    clusterings: &[StoredClustering],
    nodes: &[Node],
    feasible: &[(u32, GraspId)],
) -> Vec<KGraph> {
    let mut sets: Vec<(u32, Vec<bool>)> = vec![(GraspSet::All.k(), vec![true; grasp_count])];
    for c in clusterings {
        let mut member = c.member_mask();
        member.resize(grasp_count, false);
        sets.push((c.k, member));
    }
    // Nodes where each grasp is feasible, ascending.
    let mut by_grasp: Vec<Vec<u32>> = vec![Vec::new(); grasp_count];
    for &(node, g) in feasible {
        by_grasp[g.0 as usize].push(node);
    }
    for list in &mut by_grasp {
        list.sort_unstable();
        list.dedup();
    }
    sets.iter()
        .map(|(k, member)| {
            let in_graph: Vec<bool> = nodes
                .iter()
                .map(|n| match placements[n.placement.0 as usize].fixed_grasp {
                    Some(f) if n.support == Support::Gripper => member[f.0 as usize],
                    _ => true,
                })
                .collect();
            let ids: Vec<u32> = (0..nodes.len() as u32)
                .filter(|&i| in_graph[i as usize])
                .collect();
            KGraph {
                k: *k,
                edges: count_edges(nodes.len(), &in_graph, member, &by_grasp),
                nodes: ids,
            }
        })
        .collect()
}

/// The edges: for every pair of nodes in the graph, the grasps of the set feasible at both, as
/// the popcount of the AND of the two nodes' grasp bitsets (one word per 64 grasps: the k = 0
/// graph of a part has millions of pairs).
fn count_edges(n: usize, in_graph: &[bool], member: &[bool], by_grasp: &[Vec<u32>]) -> Vec<Edge> {
    // Bit positions over the set's grasps only (k = 24 fits one word).
    let words = member.iter().filter(|&&m| m).count().div_ceil(64).max(1);
    let mut bits = vec![0u64; n * words];
    let mut bit = 0usize;
    for (g, nodes) in by_grasp.iter().enumerate() {
        if member[g] {
            for &v in nodes {
                bits[v as usize * words + bit / 64] |= 1 << (bit % 64);
            }
            bit += 1;
        }
    }
    let row = |v: usize| &bits[v * words..(v + 1) * words];
    let nodes: Vec<usize> = (0..n)
        .filter(|&v| in_graph[v] && row(v).iter().any(|&w| w != 0))
        .collect();
    let mut edges = Vec::new();
    for (i, &b) in nodes.iter().enumerate() {
        let rb = row(b);
        for &a in &nodes[..i] {
            let shared: u32 = row(a)
                .iter()
                .zip(rb)
                .map(|(x, y)| (x & y).count_ones())
                .sum();
            if shared > 0 {
                edges.push(Edge {
                    a: a as u32,
                    b: b as u32,
                    grasps: shared,
                });
            }
        }
    }
    edges.sort_unstable();
    edges
}

#[cfg(test)]
mod tests {
    use super::*;
    use regrasp_query::math::Pose;

    fn placement(support: Support, fixed: Option<u32>) -> PlacementRow {
        PlacementRow {
            support,
            fixed_grasp: fixed.map(GraspId),
            station_t_object: Pose::identity(),
            stability: 1.0,
        }
    }

    /// Brute force: for every pair of nodes, count the shared feasible grasps of the set.
    fn brute(
        nodes: usize,
        in_graph: &[bool],
        member: &[bool],
        feasible: &[(u32, GraspId)],
    ) -> Vec<Edge> {
        let at = |n: u32, g: usize| feasible.iter().any(|&(m, h)| m == n && h.0 as usize == g);
        let mut out = Vec::new();
        for b in 0..nodes as u32 {
            for a in 0..b {
                if !(in_graph[a as usize] && in_graph[b as usize]) {
                    continue;
                }
                let c = (0..member.len())
                    .filter(|&g| member[g] && at(a, g) && at(b, g))
                    .count() as u32;
                if c > 0 {
                    out.push(Edge { a, b, grasps: c });
                }
            }
        }
        out.sort_unstable();
        out
    }

    #[test]
    fn edges_match_a_brute_force_count_for_every_k() {
        let placements = vec![
            placement(Support::Plane, None),
            placement(Support::Pin, None),
            placement(Support::Gripper, Some(0)),
            placement(Support::Gripper, Some(3)),
        ];
        let nodes: Vec<Node> = [(0, 0), (0, 1), (1, 0), (2, 0), (3, 0)]
            .iter()
            .map(|&(p, s)| Node {
                placement: PlacementId(p),
                sample: s,
                yaw: s as f64,
                support: placements[p as usize].support,
            })
            .collect();
        let mut rng = 12345u64;
        let mut feasible = Vec::new();
        for n in 0..5u32 {
            for g in 0..6u32 {
                rng = rng
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if !(rng >> 33).is_multiple_of(3) {
                    feasible.push((n, GraspId(g)));
                }
            }
        }
        let k2 = StoredClustering {
            k: 2,
            cluster: vec![0, 0, 1, 1, 1, 0],
            representatives: vec![0, 4],
            coverage: Vec::new(),
            distance_to_centre: vec![0.0; 6],
        };
        // The same clustering with grasps 1 and 3 as coverage representatives.
        let covered = StoredClustering {
            k: 3,
            coverage: vec![1, 3],
            ..k2.clone()
        };
        let graphs = build_graphs(&placements, 6, &[k2, covered], &nodes, &feasible);
        assert_eq!(graphs.len(), 3);
        assert_eq!(graphs[0].nodes, vec![0, 1, 2, 3, 4]);
        assert_eq!(graphs[0].edges, brute(5, &[true; 5], &[true; 6], &feasible));
        // k = 2: representatives 0 and 4; the gripper placement holding grasp 3 drops out.
        assert_eq!(graphs[1].nodes, vec![0, 1, 2, 3]);
        let member = [true, false, false, false, true, false];
        assert_eq!(
            graphs[1].edges,
            brute(5, &[true, true, true, true, false], &member, &feasible)
        );
        // With coverage: grasps 1 and 3 are in the set for the robot, and grasp 3 brings its
        // gripper placement back.
        assert_eq!(graphs[2].nodes, vec![0, 1, 2, 3, 4]);
        let member = [true, true, false, true, true, false];
        assert_eq!(graphs[2].edges, brute(5, &[true; 5], &member, &feasible));
        assert_ne!(graphs[2].edges, graphs[1].edges);
    }
}
