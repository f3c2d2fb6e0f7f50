//! Reading the lower layer (which grasps are feasible at each station node, on which branch)
//! from `reach_chunks` (format in [`super::lower`]).

use super::graph::{ObjectData, StationNode, StationOption};
use super::load::Ctx;
use super::lower::{decode_chunk, NodeReach, CHUNK_NODES};
use super::StoreError;
use crate::ids::GraspId;
use crate::kinematics::Branch;

/// Calls `f` with every station node of `object_id` in the chunks that `wanted(first_node,
/// node_count)` accepts, and its feasible grasps with their branches (ascending by grasp), in
/// node order. An object with `grasp_count` grasps; a chunk that does not decode is `Corrupt`,
/// naming the object and the chunk.
pub(super) fn for_each_node(
    c: &Ctx,
    object_id: u32,
    object_name: &str,
    grasp_count: usize,
    mut wanted: impl FnMut(u32, u32) -> bool,
    mut f: impl FnMut(u32, NodeReach) -> Result<(), StoreError>,
) -> Result<(), StoreError> {
    let sql = |e| c.sql(e);
    let mut st = c
        .conn
        .prepare_cached(
            "SELECT first_node, node_count, feasible, grasp_bits, branches FROM reach_chunks \
             WHERE object_id = ?1 ORDER BY first_node",
        )
        .map_err(sql)?;
    let mut rows = st.query([object_id]).map_err(sql)?;
    while let Some(r) = rows.next().map_err(sql)? {
        let (first, count, feasible): (i64, i64, i64) = (
            r.get(0).map_err(sql)?,
            r.get(1).map_err(sql)?,
            r.get(2).map_err(sql)?,
        );
        let bad = |what: String| {
            c.corrupt(format!(
                "reach_chunks: object {object_name} chunk at node {first}: {what}"
            ))
        };
        let (Ok(first), Ok(count), Ok(feasible)) = (
            u32::try_from(first),
            u32::try_from(count),
            usize::try_from(feasible),
        ) else {
            return Err(bad(format!(
                "node_count {count} or feasible {feasible} invalid"
            )));
        };
        if count as usize > CHUNK_NODES || first.checked_add(count).is_none() {
            return Err(bad(format!("node_count {count} (at most {CHUNK_NODES})")));
        }
        if !wanted(first, count) {
            continue;
        }
        let bits = r
            .get_ref(3)
            .map_err(sql)?
            .as_blob()
            .map_err(|e| bad(e.to_string()))?;
        let branches = r
            .get_ref(4)
            .map_err(sql)?
            .as_blob()
            .map_err(|e| bad(e.to_string()))?;
        let nodes =
            decode_chunk(bits, branches, count as usize, grasp_count, feasible).map_err(bad)?;
        for (i, list) in nodes.into_iter().enumerate() {
            f(first + i as u32, list)?;
        }
    }
    Ok(())
}

/// The feasible grasps of the graph's nodes, restricted to the k set: the chunks holding at
/// least one of the nodes are inflated (a k = 24 graph reads the same chunks as k = 0; a chunk is
/// a few kilobytes).
pub(super) fn load_options(
    c: &Ctx,
    object: &ObjectData,
    in_k: &[bool],
    local: &[u32],
    nodes: &mut [StationNode],
) -> Result<(), StoreError> {
    let local_of = |id: u32| local.get(id as usize).copied().filter(|&l| l != u32::MAX);
    let wanted = |first: u32, count: u32| (first..first + count).any(|id| local_of(id).is_some());
    for_each_node(
        c,
        object.id,
        &object.name,
        in_k.len(),
        wanted,
        |id, list| {
            let Some(n) = local_of(id) else {
                return Ok(()); // a node outside this support set or k
            };
            let options = &mut nodes[n as usize].options;
            for (g, b) in list {
                if !in_k[g as usize] {
                    continue;
                }
                let branch = Branch::from_index(b).ok_or_else(|| {
                    c.corrupt(format!(
                        "reach_chunks: object {} node {id} grasp {g}: branch {b}",
                        object.name
                    ))
                })?;
                options.push(StationOption {
                    grasp: GraspId(g),
                    branch,
                });
            }
            Ok(())
        },
    )
}
