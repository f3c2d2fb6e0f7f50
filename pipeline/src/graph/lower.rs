//! The lower layer of one object as the database stores it: per station node the number of
//! usable and feasible grasps, the feasible pairs packed in chunks (`reach_chunks`), and the
//! infeasible ones counted by reason (`reach_failures`).
//!
//! It is prepared with the object's graph, in the stage's parallel part, so that writing the
//! database is inserting rows (the packing is most of the work: DEFLATE).

use crate::artifacts::reach::ReachColumns;
use regrasp_query::store::lower::{encode_nodes, Chunk, NodeReach};

/// The lower layer of an object.
#[derive(Clone, Debug, PartialEq)]
pub struct LowerLayer {
    /// Usable grasps per node (the reach rows of the node).
    pub usable: Vec<u32>,
    /// Feasible grasps per node.
    pub feasible: Vec<u32>,
    /// The feasible pairs, `store::lower::CHUNK_NODES` nodes a chunk.
    pub chunks: Vec<Chunk>,
    /// (node, reason, count) of the infeasible pairs, by node then reason.
    pub failures: Vec<(u32, String, u32)>,
}

impl LowerLayer {
    /// The lower layer of `node_count` nodes from the reach rows and the node of each row.
    pub fn of(
        reach: &ReachColumns,
        reach_nodes: &[u32],
        node_count: usize,
        grasp_count: usize,
    ) -> LowerLayer {
        // Failures counted per node and reason key: the reasons are dictionary-coded, a few
        // dozen of them.
        let reasons = reach.reason.values();
        let mut failed = vec![0u32; node_count * reasons.len()];
        let mut usable = vec![0u32; node_count];
        let mut lower: Vec<NodeReach> = vec![Vec::new(); node_count];
        for (r, &node) in reach_nodes.iter().enumerate() {
            usable[node as usize] += 1;
            if reach.feasible(r) {
                lower[node as usize].push((reach.grasp[r], reach.branch[r]));
            } else {
                failed[node as usize * reasons.len() + reach.reason.keys()[r] as usize] += 1;
            }
        }
        for list in &mut lower {
            list.sort_unstable();
        }
        let mut by_text: Vec<usize> = (0..reasons.len()).collect();
        by_text.sort_by_key(|&k| &reasons[k]);
        let mut failures = Vec::new();
        for node in 0..node_count {
            for &key in &by_text {
                let count = failed[node * reasons.len() + key];
                if count > 0 {
                    failures.push((node as u32, reasons[key].clone(), count));
                }
            }
        }
        let chunks = encode_nodes(&lower, grasp_count);
        LowerLayer {
            usable,
            feasible: lower.iter().map(|l| l.len() as u32).collect(),
            chunks,
            failures,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reach::ReachRow;
    use regrasp_query::ids::{GraspId, PlacementId};
    use regrasp_query::store::lower::{decode_chunk, CHUNK_NODES};

    fn row(node: u32, grasp: u32, reason: Option<&str>, branch: u32) -> ReachRow {
        ReachRow {
            placement: PlacementId(node),
            sample: 0,
            yaw: 0.0,
            grasp: GraspId(grasp),
            reason: reason.map(str::to_string),
            branch,
            joints: [[f64::NAN; 6]; 3],
        }
    }

    /// Counts and pairs against a direct reading of the rows, with rows out of grasp order and a
    /// node of more than one chunk's worth of ids.
    #[test]
    fn counts_pairs_and_failures_match_the_rows() {
        let mut rows = Vec::new();
        let mut of_row = Vec::new();
        for node in 0..(CHUNK_NODES as u32 + 5) {
            for g in (0..9u32).rev() {
                let reason = match (node + g) % 4 {
                    0 => Some("grasp: unreachable"),
                    1 if g % 2 == 0 => Some("lift: collision forearm-table"),
                    _ => None,
                };
                rows.push(row(node, g, reason, (node + g) % 8));
                of_row.push(node);
            }
        }
        let reach = ReachColumns::from_rows(&rows);
        let n = CHUNK_NODES + 5;
        let lower = LowerLayer::of(&reach, &of_row, n, 9);
        assert_eq!(lower.chunks.len(), 2);
        for node in 0..n {
            let mine: Vec<&ReachRow> = rows
                .iter()
                .filter(|r| r.placement.0 == node as u32)
                .collect();
            assert_eq!(lower.usable[node] as usize, mine.len());
            let mut want: NodeReach = mine
                .iter()
                .filter(|r| r.reason.is_none())
                .map(|r| (r.grasp.0, r.branch as u8))
                .collect();
            want.sort_unstable();
            assert_eq!(lower.feasible[node] as usize, want.len());
            let c = &lower.chunks[node / CHUNK_NODES];
            let got = decode_chunk(
                &c.grasp_bits,
                &c.branches,
                c.node_count as usize,
                9,
                c.feasible,
            )
            .unwrap();
            assert_eq!(got[node % CHUNK_NODES], want);
            for reason in ["grasp: unreachable", "lift: collision forearm-table"] {
                let count = mine
                    .iter()
                    .filter(|r| r.reason.as_deref() == Some(reason))
                    .count();
                let stored = lower
                    .failures
                    .iter()
                    .find(|(m, t, _)| *m as usize == node && t == reason)
                    .map_or(0, |f| f.2 as usize);
                assert_eq!(stored, count, "node {node} {reason}");
            }
        }
        let mut sorted = lower.failures.clone();
        sorted.sort();
        assert_eq!(sorted, lower.failures);
        assert!(lower.failures.iter().all(|f| f.2 > 0));
    }
}
