//! Graph complexity before and after clustering (the paper's Table II), counted two ways: as our
//! graph nodes (a placement at the station with one sampled rotation about its axis) and edges,
//! from the database's `graph_complexity` view; and as the paper counts placements, each distinct
//! placement once whatever its rotation samples ([`placement_counts`]).

use rayon::prelude::*;
use regrasp_query::support::{Support, SupportSet};
use rusqlite::{Connection, OpenFlags};
use std::collections::BTreeMap;
use std::path::Path;

/// The graph of one object, support set and k, counted both ways.
#[derive(Clone, Debug, PartialEq)]
pub struct Complexity {
    /// The object.
    pub object: String,
    /// The support set's name.
    pub supports: String,
    /// k (0: before clustering).
    pub k: u32,
    /// Station nodes of the graph: (placement, rotation sample) pairs.
    pub nodes: u64,
    /// Edges between nodes.
    pub edges: u64,
    /// Distinct placements among the nodes (the paper's nodes).
    pub placements: u64,
    /// Pairs of distinct placements joined by at least one edge of their nodes (the paper's
    /// edges: a grasp of the k set feasible at some rotation of each).
    pub placement_edges: u64,
}

/// Every (object, support set, k) of the `graph_complexity` view, ordered by object, support set
/// and k, with the placement counts of [`placement_counts`]. Objects are read in parallel.
pub fn read_complexity(db: &Path) -> rusqlite::Result<Vec<Complexity>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let mut st = conn.prepare("SELECT object, support_set, k, nodes, edges FROM graph_complexity ORDER BY object, support_set, k")?;
    let rows = st.query_map([], |r| {
        Ok(Complexity {
            object: r.get(0)?,
            supports: r.get(1)?,
            k: r.get(2)?,
            nodes: r.get::<_, i64>(3)? as u64,
            edges: r.get::<_, i64>(4)? as u64,
            placements: 0,
            placement_edges: 0,
        })
    })?;
    let mut rows = rows.collect::<rusqlite::Result<Vec<_>>>()?;
    let mut st = conn.prepare("SELECT object_id, name FROM objects ORDER BY object_id")?;
    let objects = st
        .query_map([], |r| Ok((r.get::<_, i64>(0)?, r.get::<_, String>(1)?)))?
        .collect::<rusqlite::Result<Vec<_>>>()?;
    let counted = objects
        .par_iter()
        .map(|(id, name)| {
            let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
            Ok((name.clone(), placement_counts(&conn, *id)?))
        })
        .collect::<rusqlite::Result<Vec<_>>>()?;
    let counted: BTreeMap<String, _> = counted.into_iter().collect();
    for r in &mut rows {
        if let Some(&(p, e)) = counted
            .get(&r.object)
            .and_then(|c| c.get(&(r.supports.clone(), r.k)))
        {
            (r.placements, r.placement_edges) = (p, e);
        }
    }
    Ok(rows)
}

/// The support bit of a support (plane 1, pin 2, gripper 4, as the database's masks).
fn bit(s: Support) -> usize {
    usize::from(s.bit())
}

/// The paper's counts of one object (`object_id`) for every paper support set and k of its
/// graphs: (support set name, k) to (placements, placement edges).
///
/// Placements: `COUNT(DISTINCT placement_id)` over the graph's nodes, in SQL. Edges: two distinct
/// placements are joined when a grasp of the k set is feasible (`reach`) at a node of each; the
/// feasible (node, grasp) rows, the graph's nodes and the k sets are read with SQL and the pairs
/// counted with one grasp bitset per placement (the popcount of an AND, as the graph stage counts
/// node edges), because the SQL self-join of `reach` on the grasp is hundreds of millions of rows
/// for the k = all graphs. `tests.rs` checks both against SQL over the `edge_grasps` view.
pub fn placement_counts(
    conn: &Connection,
    object_id: i64,
) -> rusqlite::Result<BTreeMap<(String, u32), (u64, u64)>> {
    let pairs = |sql: &str| -> rusqlite::Result<Vec<(i64, i64)>> {
        let mut st = conn.prepare(sql)?;
        let rows = st.query_map([object_id], |r| Ok((r.get(0)?, r.get(1)?)))?;
        rows.collect()
    };
    // Distinct placements per (k, support).
    let mut st = conn.prepare(
        "SELECT gn.k, n.support, COUNT(DISTINCT n.placement_id) FROM graph_nodes gn \
         JOIN nodes n ON n.object_id = gn.object_id AND n.node_id = gn.node_id WHERE gn.object_id = ?1 GROUP BY gn.k, n.support",
    )?;
    let per_support = st
        .query_map([object_id], |r| {
            Ok((
                r.get::<_, u32>(0)?,
                r.get::<_, String>(1)?,
                r.get::<_, i64>(2)? as u64,
            ))
        })?
        .collect::<rusqlite::Result<Vec<_>>>()?;
    // Each node's placement and support bit.
    let mut st = conn.prepare(
        "SELECT node_id, placement_id, support FROM nodes WHERE object_id = ?1 ORDER BY node_id",
    )?;
    let nodes = st
        .query_map([object_id], |r| {
            Ok((
                r.get::<_, i64>(0)?,
                r.get::<_, i64>(1)?,
                r.get::<_, String>(2)?,
            ))
        })?
        .collect::<rusqlite::Result<Vec<_>>>()?;
    let n_nodes = nodes.iter().map(|n| n.0 as usize + 1).max().unwrap_or(0);
    let n_placements = nodes.iter().map(|n| n.1 as usize + 1).max().unwrap_or(0);
    let mut node_placement = vec![usize::MAX; n_nodes];
    let mut placement_bit = vec![0usize; n_placements];
    for (node, placement, support) in &nodes {
        node_placement[*node as usize] = *placement as usize;
        placement_bit[*placement as usize] = Support::ALL
            .iter()
            .copied()
            .find(|s| s.name() == support)
            .map_or(0, bit);
    }
    // Feasible grasps per node (the packed lower layer; a chunk that does not decode is a
    // conversion failure of its blob).
    let mut feasible: Vec<Vec<u32>> = vec![Vec::new(); n_nodes];
    let path = conn
        .path()
        .map(std::path::PathBuf::from)
        .unwrap_or_default();
    let lower =
        regrasp_query::store::sql::node_reach(conn, &path, object_id as u32).map_err(|e| {
            rusqlite::Error::FromSqlConversionFailure(0, rusqlite::types::Type::Blob, Box::new(e))
        })?;
    for (node, list) in lower.into_iter().enumerate().take(n_nodes) {
        feasible[node] = list.into_iter().map(|(g, _)| g).collect();
    }
    let mut graph: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (k, node) in
        pairs("SELECT k, node_id FROM graph_nodes WHERE object_id = ?1 ORDER BY k, node_id")?
    {
        graph.entry(k as u32).or_default().push(node as usize);
    }
    let mut members: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for (k, grasp) in pairs("SELECT k, grasp_id FROM k_grasps WHERE object_id = ?1")? {
        members.entry(k as u32).or_default().push(grasp as u32);
    }
    let grasp_count = members
        .values()
        .flatten()
        .map(|&g| g as usize + 1)
        .max()
        .unwrap_or(0);
    let mut out = BTreeMap::new();
    for (&k, graph_nodes) in &graph {
        // Bit positions over the k set's grasps only.
        let mut index = vec![u32::MAX; grasp_count];
        let set = members.get(&k).map_or(&[][..], |v| v.as_slice());
        for (i, &g) in set.iter().enumerate() {
            index[g as usize] = i as u32;
        }
        let words = set.len().div_ceil(64).max(1);
        let mut bits = vec![0u64; n_placements * words];
        let mut in_graph = vec![false; n_placements];
        for &node in graph_nodes {
            let p = node_placement[node];
            in_graph[p] = true;
            for &g in &feasible[node] {
                if let Some(&i) = index.get(g as usize).filter(|&&i| i != u32::MAX) {
                    bits[p * words + i as usize / 64] |= 1 << (i % 64);
                }
            }
        }
        // Edges by the union of the two placements' support bits.
        let row = |p: usize| &bits[p * words..(p + 1) * words];
        let live: Vec<usize> = (0..n_placements)
            .filter(|&p| in_graph[p] && row(p).iter().any(|&w| w != 0))
            .collect();
        let mut by_mask = [0u64; 8];
        for (i, &q) in live.iter().enumerate() {
            let rq = row(q);
            for &p in &live[..i] {
                if row(p).iter().zip(rq).any(|(x, y)| x & y != 0) {
                    by_mask[placement_bit[p] | placement_bit[q]] += 1;
                }
            }
        }
        for set in SupportSet::PAPER {
            let mask = usize::from(set.bits());
            let placements = per_support
                .iter()
                .filter(|(kk, s, _)| {
                    *kk == k
                        && Support::ALL
                            .iter()
                            .any(|x| x.name() == s && set.contains(*x))
                })
                .map(|r| r.2)
                .sum();
            let edges = (0..8).filter(|m| m & !mask == 0).map(|m| by_mask[m]).sum();
            out.insert((set.name(), k), (placements, edges));
        }
    }
    Ok(out)
}

/// The mean (nodes, edges) over `objects` for a support set and k; `None` when no row matches.
pub fn mean_complexity(
    rows: &[Complexity],
    objects: &[String],
    set: SupportSet,
    k: u32,
) -> Option<(f64, f64)> {
    mean_of(rows, objects, set, k, |r| (r.nodes, r.edges))
}

/// The mean (placements, placement edges) over `objects` for a support set and k, the paper's
/// way of counting; `None` when no row matches.
pub fn mean_placement_complexity(
    rows: &[Complexity],
    objects: &[String],
    set: SupportSet,
    k: u32,
) -> Option<(f64, f64)> {
    mean_of(rows, objects, set, k, |r| (r.placements, r.placement_edges))
}

fn mean_of(
    rows: &[Complexity],
    objects: &[String],
    set: SupportSet,
    k: u32,
    f: fn(&Complexity) -> (u64, u64),
) -> Option<(f64, f64)> {
    let name = set.name();
    let hits: Vec<(u64, u64)> = rows
        .iter()
        .filter(|r| r.supports == name && r.k == k && objects.contains(&r.object))
        .map(f)
        .collect();
    if hits.is_empty() {
        return None;
    }
    let n = hits.len() as f64;
    Some((
        hits.iter().map(|h| h.0 as f64).sum::<f64>() / n,
        hits.iter().map(|h| h.1 as f64).sum::<f64>() / n,
    ))
}

/// Placements per (object, support) from the `placement_counts` view.
pub fn read_placement_counts(db: &Path) -> rusqlite::Result<Vec<(String, String, u64)>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let mut st = conn.prepare(
        "SELECT object, support, placements FROM placement_counts ORDER BY object, support",
    )?;
    let rows = st.query_map([], |r| {
        Ok((r.get(0)?, r.get(1)?, r.get::<_, i64>(2)? as u64))
    })?;
    rows.collect()
}

/// Reach rows per (object, support name): (checked, feasible), from the node counts (`nodes`:
/// the usable grasps at each node, each checked once, and the feasible ones).
pub fn read_reach_counts(db: &Path) -> rusqlite::Result<Vec<(String, String, u64, u64)>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let mut st = conn.prepare(
        "SELECT o.name, n.support, SUM(n.usable), SUM(n.feasible) FROM nodes n \
         JOIN objects o ON o.object_id = n.object_id GROUP BY o.name, n.support ORDER BY o.name, n.support",
    )?;
    let rows = st.query_map([], |r| {
        Ok((
            r.get(0)?,
            r.get(1)?,
            r.get::<_, i64>(2)? as u64,
            r.get::<_, i64>(3)? as u64,
        ))
    })?;
    rows.collect()
}

/// For every plane placement: (object, placement id, usable grasps, usable grasps in the k set).
pub fn read_plane_usable(db: &Path, k: u32) -> rusqlite::Result<Vec<(String, u32, u64, u64)>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let mut st = conn.prepare(
        "SELECT o.name, p.placement_id, \
           (SELECT COUNT(*) FROM placement_grasps pg WHERE pg.object_id = p.object_id AND pg.placement_id = p.placement_id), \
           (SELECT COUNT(*) FROM placement_grasps pg JOIN k_grasps kg ON kg.object_id = pg.object_id AND kg.grasp_id = pg.grasp_id AND kg.k = ?1 \
              WHERE pg.object_id = p.object_id AND pg.placement_id = p.placement_id) \
         FROM placements p JOIN objects o USING (object_id) WHERE p.support = 'plane' ORDER BY o.name, p.placement_id",
    )?;
    let rows = st.query_map([k], |r| {
        Ok((
            r.get(0)?,
            r.get(1)?,
            r.get::<_, i64>(2)? as u64,
            r.get::<_, i64>(3)? as u64,
        ))
    })?;
    rows.collect()
}
