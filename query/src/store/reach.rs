//! Reading the `reach` rows of a graph's nodes (the lower layer) by the cheapest index.

use super::graph::{ObjectData, StationNode, StationOption};
use super::load::Ctx;
use super::StoreError;
use crate::ids::GraspId;
use crate::kinematics::Branch;
use rusqlite::{params, Row};

/// The reach rows of the graph's nodes, restricted to the k set, read by whichever index
/// touches fewer rows: per node (a primary-key range; few nodes, e.g. the plane alone) or per
/// grasp of the k set (`reach_by_grasp`; few grasps, e.g. k = 24 with the pin), or one scan of
/// the object's rows when both would read most of them (k = 0 with every support).
pub(super) fn load_options(
    c: &Ctx,
    object: &ObjectData,
    in_k: &[bool],
    local: &[u32],
    nodes: &mut [StationNode],
) -> Result<(), StoreError> {
    const COLS: &str = "node_id, grasp_id, branch";
    let sql = |e| c.sql(e);
    let ids: Vec<u32> = nodes.iter().map(|n| n.id.0).collect();
    let node_count = nodes.len();
    let mut add = |r: &Row| -> Result<(), StoreError> {
        let (id, g, b): (i64, i64, i64) = (
            r.get(0).map_err(sql)?,
            r.get(1).map_err(sql)?,
            r.get(2).map_err(sql)?,
        );
        let Some(&n) = local
            .get(id as usize)
            .filter(|&&l| id >= 0 && l != u32::MAX)
        else {
            return Ok(()); // a node outside this support set or k
        };
        if g < 0 || g as usize >= in_k.len() || !in_k[g as usize] {
            return Ok(());
        }
        let bad = |what: &str| {
            c.corrupt(format!(
                "reach: object {} node {id} grasp {g}: {what}",
                object.name
            ))
        };
        let branch = Branch::from_index(u8::try_from(b).unwrap_or(u8::MAX))
            .ok_or_else(|| bad(&format!("branch {b}")))?;
        nodes[n as usize].options.push(StationOption {
            grasp: GraspId(g as u32),
            branch,
        });
        Ok(())
    };
    let all_nodes: i64 = c
        .conn
        .prepare_cached("SELECT COALESCE(MAX(node_id), -1) + 1 FROM nodes WHERE object_id = ?1")
        .and_then(|mut st| st.query_row([object.id], |r| r.get(0)))
        .map_err(sql)?;
    let k_grasps = in_k.iter().filter(|&&b| b).count();
    // Fractions of the object's reach rows each way reads; an index lookup costs about three
    // sequential rows (the index, then the table's primary key).
    let by_node = node_count as f64 / all_nodes.max(1) as f64;
    let by_grasp = 3.0 * k_grasps as f64 / in_k.len().max(1) as f64;
    if by_node.min(by_grasp) > 0.7 {
        let mut st = c
            .conn
            .prepare_cached(&format!("SELECT {COLS} FROM reach WHERE object_id = ?1"))
            .map_err(sql)?;
        let mut rows = st.query([object.id]).map_err(sql)?;
        while let Some(r) = rows.next().map_err(sql)? {
            add(r)?;
        }
    } else if by_node <= by_grasp {
        let mut st = c
            .conn
            .prepare_cached(&format!(
                "SELECT {COLS} FROM reach WHERE object_id = ?1 AND node_id = ?2"
            ))
            .map_err(sql)?;
        for &id in &ids {
            let mut rows = st.query(params![object.id, id]).map_err(sql)?;
            while let Some(r) = rows.next().map_err(sql)? {
                add(r)?;
            }
        }
    } else {
        // SQLite's planner prefers a primary-key scan of the whole object here; the index is
        // part of the schema, so name it.
        let mut st = c
            .conn
            .prepare_cached(&format!("SELECT {COLS} FROM reach INDEXED BY reach_by_grasp WHERE object_id = ?1 AND grasp_id = ?2"))
            .map_err(sql)?;
        for g in (0..in_k.len()).filter(|&g| in_k[g]) {
            let mut rows = st.query(params![object.id, g as i64]).map_err(sql)?;
            while let Some(r) = rows.next().map_err(sql)? {
                add(r)?;
            }
        }
    }
    for node in nodes.iter_mut() {
        node.options.sort_unstable_by_key(|o| o.grasp);
        node.options.dedup_by_key(|o| o.grasp);
    }
    Ok(())
}
