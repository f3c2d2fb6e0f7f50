//! The regrasp graph of one object, in memory: station nodes, their membership per k, and the
//! edges per k with the number of grasps each carries.

use crate::artifacts::reach::ReachColumns;
use crate::clusters::StoredClustering;
use crate::placements::PlacementRow;
use regrasp_query::ids::{GraspId, GraspSet, PlacementId};
use regrasp_query::support::Support;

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

/// An edge for one k: two nodes (a < b) with at least one grasp of the k set feasible at both.
/// How many is not counted (the database keeps the edges' numbers; its `edge_grasps` view gives
/// an edge's grasps), so finding an edge stops at the first shared grasp.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Edge {
    /// The lower node id.
    pub a: u32,
    /// The higher node id.
    pub b: u32,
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
///
/// The reach stage writes a node's rows together, so the rows form a few thousand runs of one
/// key: the keys are ordered once per run, not once per row.
pub fn station_nodes(placements: &[PlacementRow], reach: &ReachColumns) -> (Vec<Node>, Vec<u32>) {
    let key = |r: usize| (u64::from(reach.placement[r]) << 32) | u64::from(reach.sample[r]);
    // (key, first row) of each run.
    let mut runs: Vec<(u64, usize)> = Vec::new();
    for r in 0..reach.len() {
        if runs.last().is_none_or(|&(k, _)| k != key(r)) {
            runs.push((key(r), r));
        }
    }
    // The first row of each key sets its yaw, as the rows come.
    let mut keys = runs.clone();
    keys.sort_by_key(|&(k, first)| (k, first));
    keys.dedup_by_key(|&mut (k, _)| k);
    let nodes: Vec<Node> = keys
        .iter()
        .map(|&(k, first)| {
            let p = (k >> 32) as u32;
            Node {
                placement: PlacementId(p),
                sample: k as u32,
                yaw: reach.yaw[first],
                support: placements[p as usize].support,
            }
        })
        .collect();
    let mut of_row = vec![0u32; reach.len()];
    for (i, &(k, first)) in runs.iter().enumerate() {
        let end = runs.get(i + 1).map_or(reach.len(), |&(_, next)| next);
        let node = keys.partition_point(|&(m, _)| m < k) as u32;
        of_row[first..end].fill(node);
    }
    (nodes, of_row)
}

/// The usable (placement, grasp) pairs of the plane placements, ascending: the reach stage checks
/// every grasp usable at a placement at each of its rotation samples, so a plane placement's
/// usable grasps are the grasps of its reach rows (`tests/pipeline.rs` checks this against
/// `placement_grasps.parquet`).
pub fn plane_usable_pairs(
    placements: &[PlacementRow],
    reach: &ReachColumns,
) -> Vec<(PlacementId, GraspId)> {
    let mut pairs: Vec<(PlacementId, GraspId)> = (0..reach.len())
        .filter(|&r| placements[reach.placement[r] as usize].support == Support::Plane)
        .map(|r| (PlacementId(reach.placement[r]), GraspId(reach.grasp[r])))
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    pairs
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

/// The edges: every pair of nodes of the graph whose grasp bitsets over the set (one word per
/// 64 grasps: the k = 0 graph of a part has millions of pairs) share a bit.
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
    pairs(&bits, words, &nodes)
}

/// The edges among `nodes` (ascending), rows of `words` words of `bits`: row a against every
/// later row b, so the edges come sorted by (a, b). The k = 0 graph of a part has millions of
/// pairs of a hundred words each: on x86-64 with AVX2 the loop is compiled for it (the ANDs
/// vectorise), else as plain code; both give the same edges.
fn pairs(bits: &[u64], words: usize, nodes: &[usize]) -> Vec<Edge> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has the features the function is compiled for (checked just above).
        return unsafe { pairs_avx2(bits, words, nodes) };
    }
    pairs_body(bits, words, nodes)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn pairs_avx2(bits: &[u64], words: usize, nodes: &[usize]) -> Vec<Edge> {
    pairs_body(bits, words, nodes)
}

#[inline(always)]
fn pairs_body(bits: &[u64], words: usize, nodes: &[usize]) -> Vec<Edge> {
    let row = |v: usize| &bits[v * words..(v + 1) * words];
    let mut edges = Vec::new();
    for (i, &a) in nodes.iter().enumerate() {
        let ra = row(a);
        for &b in &nodes[i + 1..] {
            if shares_a_bit(ra, row(b)) {
                edges.push(Edge {
                    a: a as u32,
                    b: b as u32,
                });
            }
        }
    }
    edges
}

/// Whether two bitsets of equal length share a set bit, eight words at a time (most pairs of a
/// dense graph share one in the first few).
#[inline(always)]
fn shares_a_bit(x: &[u64], y: &[u64]) -> bool {
    let (xs, ys) = (x.chunks_exact(8), y.chunks_exact(8));
    let tail = xs
        .remainder()
        .iter()
        .zip(ys.remainder())
        .any(|(p, q)| p & q != 0);
    tail || xs
        .zip(ys)
        .any(|(p, q)| p.iter().zip(q).fold(0, |acc, (u, v)| acc | (u & v)) != 0)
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
                if (0..member.len()).any(|g| member[g] && at(a, g) && at(b, g)) {
                    out.push(Edge { a, b });
                }
            }
        }
        out.sort_unstable();
        out
    }

    /// One shared bit anywhere (first word, inside an eight-word block, in the remainder) is an
    /// edge; none is not, on both the plain and the compiled-for-AVX2 paths.
    #[test]
    fn a_single_shared_bit_anywhere_makes_an_edge() {
        for words in [1usize, 7, 8, 9, 17, 103] {
            for at in 0..words * 64 {
                if at % 61 != 0 && at != words * 64 - 1 {
                    continue;
                }
                let mut bits = vec![0u64; 3 * words];
                // Nodes 0 and 1 have bit `at` only; node 2 every other bit of the row, so it
                // shares none with them.
                bits[at / 64] |= 1 << (at % 64);
                bits[words + at / 64] |= 1 << (at % 64);
                for w in 0..words {
                    bits[2 * words + w] = !bits[w];
                }
                let want = vec![Edge { a: 0, b: 1 }];
                assert_eq!(
                    pairs(&bits, words, &[0, 1, 2]),
                    want,
                    "{words} words, bit {at}"
                );
                assert_eq!(pairs_body(&bits, words, &[0, 1, 2]), want);
            }
        }
    }

    /// Graphs over more grasps than one eight-word block, sparse and dense, against brute force.
    #[test]
    fn wide_graphs_match_a_brute_force_count() {
        let mut rng = 99u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            rng >> 33
        };
        for (grasps, per_mille) in [(700usize, 2u64), (700, 30), (1100, 300)] {
            let placements = vec![placement(Support::Plane, None)];
            let nodes: Vec<Node> = (0..40)
                .map(|s| Node {
                    placement: PlacementId(0),
                    sample: s,
                    yaw: 0.0,
                    support: Support::Plane,
                })
                .collect();
            let mut feasible = Vec::new();
            for n in 0..40u32 {
                for g in 0..grasps as u32 {
                    if next() % 1000 < per_mille {
                        feasible.push((n, GraspId(g)));
                    }
                }
            }
            let graphs = build_graphs(&placements, grasps, &[], &nodes, &feasible);
            let set: std::collections::BTreeSet<(u32, u32)> =
                feasible.iter().map(|&(n, g)| (n, g.0)).collect();
            let mut want = Vec::new();
            for a in 0..40u32 {
                for b in a + 1..40 {
                    if (0..grasps as u32).any(|g| set.contains(&(a, g)) && set.contains(&(b, g))) {
                        want.push(Edge { a, b });
                    }
                }
            }
            assert_eq!(
                graphs[0].edges, want,
                "{grasps} grasps, {per_mille} per mille"
            );
            assert!(per_mille < 100 || want.len() > 700, "{}", want.len());
        }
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
