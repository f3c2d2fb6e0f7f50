//! SQL over the packed lower layer: `reach_chunks` expanded into a temporary table, for the
//! pair-level questions (which grasps join two nodes, the edges of a graph) that the database's
//! own tables answer only as counts (`graph_counts`, `nodes.feasible`).

use super::load::Ctx;
use super::lower::NodeReach;
use super::reach::for_each_node;
use super::schema::PAIR_VIEWS;
use super::StoreError;
use rusqlite::{params, Connection};
use std::path::Path;

/// Creates, on `conn` (read-only connections included: the tables are in the `temp` schema),
/// the temporary table `reach (object_id, node_id, grasp_id, branch)` with one row per feasible
/// (node, grasp) pair of the objects named (every object when `objects` is empty), its index by
/// grasp, and the views `edges` and `edge_grasps` over it ([`PAIR_VIEWS`]). Returns the rows
/// written. `path` names the file in errors; an unknown object name is an error.
pub fn expand_reach(conn: &Connection, path: &Path, objects: &[&str]) -> Result<usize, StoreError> {
    let c = Ctx { path, conn };
    let sql = |e| c.sql(e);
    let mut all: Vec<(u32, String, usize)> = Vec::new();
    {
        let mut st = conn
            .prepare("SELECT object_id, name, grasp_count FROM objects ORDER BY object_id")
            .map_err(sql)?;
        let mut rows = st.query([]).map_err(sql)?;
        while let Some(r) = rows.next().map_err(sql)? {
            let (id, name, count): (i64, String, i64) = (
                r.get(0).map_err(sql)?,
                r.get(1).map_err(sql)?,
                r.get(2).map_err(sql)?,
            );
            let (Ok(id), Ok(count)) = (u32::try_from(id), usize::try_from(count)) else {
                return Err(c.corrupt(format!(
                    "objects: object {name}: id {id} or grasp_count {count}"
                )));
            };
            all.push((id, name, count));
        }
    }
    for name in objects {
        if !all.iter().any(|(_, n, _)| n == name) {
            return Err(StoreError::UnknownObject {
                name: name.to_string(),
                known: all
                    .iter()
                    .map(|(_, n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    }
    conn.execute_batch(
        "DROP VIEW IF EXISTS temp.edges; DROP VIEW IF EXISTS temp.edge_grasps; \
         DROP TABLE IF EXISTS temp.reach; \
         CREATE TEMP TABLE reach (object_id INTEGER NOT NULL, node_id INTEGER NOT NULL, \
           grasp_id INTEGER NOT NULL, branch INTEGER NOT NULL, \
           PRIMARY KEY (object_id, node_id, grasp_id)) WITHOUT ROWID;",
    )
    .map_err(sql)?;
    let mut written = 0;
    let mut insert = conn
        .prepare("INSERT INTO temp.reach VALUES (?1, ?2, ?3, ?4)")
        .map_err(sql)?;
    for (id, name, count) in &all {
        if !objects.is_empty() && !objects.contains(&name.as_str()) {
            continue;
        }
        for_each_node(
            &c,
            *id,
            name,
            *count,
            |_, _| true,
            |node, list| {
                for (g, b) in list {
                    insert.execute(params![id, node, g, b]).map_err(sql)?;
                    written += 1;
                }
                Ok(())
            },
        )?;
    }
    conn.execute_batch("CREATE INDEX temp.reach_by_grasp ON reach (object_id, grasp_id);")
        .map_err(sql)?;
    conn.execute_batch(PAIR_VIEWS).map_err(sql)?;
    Ok(written)
}

/// The lower layer of one object as Rust data: for every node id (dense from 0), its feasible
/// grasps with their branch indices, ascending by grasp. `path` names the file in errors.
pub fn node_reach(
    conn: &Connection,
    path: &Path,
    object_id: u32,
) -> Result<Vec<NodeReach>, StoreError> {
    let c = Ctx { path, conn };
    let sql = |e| c.sql(e);
    let (name, grasps, nodes): (String, i64, i64) = conn
        .query_row(
            "SELECT name, grasp_count, (SELECT COUNT(*) FROM nodes n WHERE n.object_id = o.object_id) \
             FROM objects o WHERE object_id = ?1",
            [object_id],
            |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
        )
        .map_err(sql)?;
    let grasps = usize::try_from(grasps)
        .map_err(|_| c.corrupt(format!("objects: object {name}: grasp_count {grasps}")))?;
    let mut out = vec![Vec::new(); nodes.max(0) as usize];
    for_each_node(
        &c,
        object_id,
        &name,
        grasps,
        |_, _| true,
        |node, list| {
            match out.get_mut(node as usize) {
                Some(slot) => *slot = list,
                None => {
                    return Err(c.corrupt(format!(
                        "reach_chunks: object {name}: node {node} is not in nodes ({} nodes)",
                        out.len()
                    )))
                }
            }
            Ok(())
        },
    )?;
    Ok(out)
}
