//! Reading one regrasp graph from `regrasp.sqlite` for drawing, by SQL on its documented schema
//! (`regrasp_query::store::schema`): the nodes of the graph of k whose supports lie in the set,
//! and the edges between them with their grasp counts (the same selection as the
//! `graph_complexity` view).

use super::pictures::graph::{GraphEdge, GraphNode};
use super::RenderError;
use regrasp_query::support::{Support, SupportSet};
use rusqlite::{params, Connection, OpenFlags};
use std::collections::BTreeMap;
use std::path::Path;

/// The graph of `object` for the support set and k, nodes in node-id order (labelled
/// `node <id>: placement <p> yaw <deg>`), edges re-indexed into that list.
///
/// Fails naming the database when it cannot be opened or read, the object is not in it, or a
/// node has an unknown support.
pub fn read_graph(
    db: &Path,
    object: &str,
    supports: SupportSet,
    k: u32,
) -> Result<(Vec<GraphNode>, Vec<GraphEdge>), RenderError> {
    let fail = |e: rusqlite::Error| RenderError::BadInput(format!("{}: {e}", db.display()));
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY).map_err(fail)?;
    let mask = i64::from(supports.bits());
    let object_id: Option<i64> = conn
        .query_row(
            "SELECT object_id FROM objects WHERE name = ?1",
            params![object],
            |r| r.get(0),
        )
        .map(Some)
        .or_else(|e| {
            if e == rusqlite::Error::QueryReturnedNoRows {
                Ok(None)
            } else {
                Err(e)
            }
        })
        .map_err(fail)?;
    let object_id = object_id
        .ok_or_else(|| RenderError::BadInput(format!("{}: no object `{object}`", db.display())))?;
    // The edges view is built over the object's packed lower layer.
    regrasp_query::store::sql::expand_reach(&conn, db, &[object])
        .map_err(|e| RenderError::BadInput(e.to_string()))?;
    let rows = select(
        &conn,
        "SELECT n.node_id, n.placement_id, n.yaw, n.support FROM graph_nodes g \
         JOIN nodes n ON n.object_id = g.object_id AND n.node_id = g.node_id \
         WHERE g.object_id = ?1 AND g.k = ?2 AND (g.mask & ?3) = g.mask ORDER BY n.node_id",
        (object_id, k, mask),
        |r| {
            Ok((
                r.get::<_, i64>(0)?,
                r.get::<_, i64>(1)?,
                r.get::<_, f64>(2)?,
                r.get::<_, String>(3)?,
            ))
        },
    )
    .map_err(fail)?;
    let (mut nodes, mut index) = (Vec::new(), BTreeMap::new());
    for (id, placement, yaw, support) in rows {
        let s = Support::from_name(&support).ok_or_else(|| {
            RenderError::BadInput(format!(
                "{}: node {id} has support `{support}`",
                db.display()
            ))
        })?;
        index.insert(id, nodes.len() as u32);
        nodes.push(GraphNode {
            support: s,
            label: format!(
                "node {id}: placement {placement} yaw {:.0}",
                yaw.to_degrees()
            ),
        });
    }
    let rows = select(
        &conn,
        "SELECT node_a, node_b, grasp_count FROM edges \
         WHERE object_id = ?1 AND k = ?2 AND (mask & ?3) = mask ORDER BY node_a, node_b",
        (object_id, k, mask),
        |r| {
            Ok((
                r.get::<_, i64>(0)?,
                r.get::<_, i64>(1)?,
                r.get::<_, i64>(2)?,
            ))
        },
    )
    .map_err(fail)?;
    let mut edges = Vec::new();
    for (a, b, w) in rows {
        // An edge whose end is not a node of this graph (it should not happen) is not drawn.
        if let (Some(&a), Some(&b)) = (index.get(&a), index.get(&b)) {
            edges.push(GraphEdge {
                a,
                b,
                weight: w.clamp(0, u32::MAX as i64) as u32,
            });
        }
    }
    Ok((nodes, edges))
}

/// Every row of a query on (object id, k, support mask), each read by `row`.
fn select<T>(
    conn: &Connection,
    sql: &str,
    (object_id, k, mask): (i64, u32, i64),
    row: impl FnMut(&rusqlite::Row<'_>) -> rusqlite::Result<T>,
) -> rusqlite::Result<Vec<T>> {
    conn.prepare(sql)?
        .query_map(params![object_id, k, mask], row)?
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graph_of_a_support_set_is_read_from_the_schema() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("g.sqlite");
        let conn = Connection::open(&path).unwrap();
        conn.execute_batch(regrasp_query::store::schema::DDL)
            .unwrap();
        conn.execute_batch(
            "INSERT INTO objects VALUES (0, 'el', 'x', 22, 1.0, 0,0,0, 0,0,0, 1,1,1);
             INSERT INTO nodes VALUES (0, 0, 0, 0, 0.0, 'plane', 1, 14, 14),
                                      (0, 1, 1, 0, 0.0, 'plane', 1, 7, 7),
                                      (0, 2, 5, 0, 1.0, 'gripper', 4, 2, 2),
                                      (0, 3, 7, 0, 0.0, 'pin', 2, 9, 9);
             INSERT INTO graph_nodes VALUES (0, 24, 0, 1), (0, 24, 1, 1), (0, 24, 2, 4), (0, 24, 3, 2), (0, 0, 0, 1);
             INSERT INTO ks VALUES (0), (24);",
        )
        .unwrap();
        // Edges are a view over the expanded reach: node 0 holds grasps 0-4 and 10-18, node 1 grasps 0-4 and
        // 20-21, node 2 grasps 20-21, node 3 grasps 10-18; all of them represent their cluster
        // for k = 24. So edges 0-1 (5 grasps), 1-2 (2) and 0-3 (9, through the pin).
        let held: [(i64, Vec<i64>); 4] = [
            (0, (0..5).chain(10..19).collect()),
            (1, (0..5).chain(20..22).collect()),
            (2, vec![20, 21]),
            (3, (10..19).collect()),
        ];
        let lower: Vec<regrasp_query::store::lower::NodeReach> = held
            .iter()
            .map(|(_, grasps)| grasps.iter().map(|&g| (g as u32, 0)).collect())
            .collect();
        let chunks = regrasp_query::store::lower::encode_nodes(&lower, 22);
        regrasp_query::store::lower::insert_chunks(&conn, 0, &chunks).unwrap();
        for g in (0..5).chain(10..19).chain(20..22) {
            conn.execute(
                "INSERT INTO cluster_members VALUES (0, 24, ?1, ?1, 1)",
                params![g],
            )
            .unwrap();
        }
        drop(conn);
        let set = SupportSet::from_name("plane,gripper").unwrap();
        let (nodes, edges) = read_graph(&path, "el", set, 24).unwrap();
        let sup: Vec<_> = nodes.iter().map(|n| n.support).collect();
        assert_eq!(
            sup,
            [Support::Plane, Support::Plane, Support::Gripper],
            "the pin node is left out"
        );
        assert_eq!(
            edges,
            [
                GraphEdge {
                    a: 0,
                    b: 1,
                    weight: 5
                },
                GraphEdge {
                    a: 1,
                    b: 2,
                    weight: 2
                }
            ]
        );
        assert!(nodes[2].label.contains("placement 5") && nodes[2].label.contains("yaw 57"));
        let (n0, e0) = read_graph(&path, "el", set, 0).unwrap();
        assert_eq!(
            (n0.len(), e0.len()),
            (1, 0),
            "k = 0 has its own nodes; edge 0-1 needs node 1"
        );
        assert!(read_graph(&path, "cross", set, 24)
            .unwrap_err()
            .to_string()
            .contains("no object `cross`"));
    }
}
