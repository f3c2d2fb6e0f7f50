//! Graph complexity before and after clustering (the paper's Table II), read from the
//! database's `graph_complexity` view.

use regrasp_query::support::SupportSet;
use rusqlite::{Connection, OpenFlags};
use std::path::Path;

/// One row of `graph_complexity`.
#[derive(Clone, Debug, PartialEq)]
pub struct Complexity {
    /// The object.
    pub object: String,
    /// The support set's name.
    pub supports: String,
    /// k (0: before clustering).
    pub k: u32,
    /// Station nodes of the graph.
    pub nodes: u64,
    /// Edges.
    pub edges: u64,
}

/// Every row of the view, ordered by object, support set and k.
pub fn read_complexity(db: &Path) -> rusqlite::Result<Vec<Complexity>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let mut st = conn.prepare("SELECT object, support_set, k, nodes, edges FROM graph_complexity ORDER BY object, support_set, k")?;
    let rows = st.query_map([], |r| Ok(Complexity { object: r.get(0)?, supports: r.get(1)?, k: r.get(2)?, nodes: r.get::<_, i64>(3)? as u64, edges: r.get::<_, i64>(4)? as u64 }))?;
    rows.collect()
}

/// The mean (nodes, edges) over `objects` for a support set and k; `None` when no row matches.
pub fn mean_complexity(rows: &[Complexity], objects: &[String], set: SupportSet, k: u32) -> Option<(f64, f64)> {
    let name = set.name();
    let hits: Vec<&Complexity> = rows.iter().filter(|r| r.supports == name && r.k == k && objects.contains(&r.object)).collect();
    if hits.is_empty() {
        return None;
    }
    let n = hits.len() as f64;
    Some((hits.iter().map(|r| r.nodes as f64).sum::<f64>() / n, hits.iter().map(|r| r.edges as f64).sum::<f64>() / n))
}

/// Placements per (object, support) from the `placement_counts` view.
pub fn read_placement_counts(db: &Path) -> rusqlite::Result<Vec<(String, String, u64)>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let mut st = conn.prepare("SELECT object, support, placements FROM placement_counts ORDER BY object, support")?;
    let rows = st.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get::<_, i64>(2)? as u64)))?;
    rows.collect()
}

/// Reach rows per (object, support name): (checked, feasible), from `reach` (the feasible rows)
/// and `reach_failures` (the infeasible ones, counted by reason).
pub fn read_reach_counts(db: &Path) -> rusqlite::Result<Vec<(String, String, u64, u64)>> {
    let conn = Connection::open_with_flags(db, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
    let query = |sql: &str| -> rusqlite::Result<Vec<(String, String, u64)>> {
        let mut st = conn.prepare(sql)?;
        let rows = st.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get::<_, i64>(2)? as u64)))?;
        rows.collect()
    };
    let feasible = query(
        "SELECT o.name, n.support, COUNT(*) FROM reach r JOIN nodes n ON n.object_id = r.object_id AND n.node_id = r.node_id \
         JOIN objects o ON o.object_id = r.object_id GROUP BY o.name, n.support",
    )?;
    let failed = query(
        "SELECT o.name, n.support, SUM(f.count) FROM reach_failures f JOIN nodes n ON n.object_id = f.object_id AND n.node_id = f.node_id \
         JOIN objects o ON o.object_id = f.object_id GROUP BY o.name, n.support",
    )?;
    let mut out: Vec<(String, String, u64, u64)> = feasible.iter().map(|(o, s, n)| (o.clone(), s.clone(), *n, *n)).collect();
    for (o, s, n) in failed {
        match out.iter_mut().find(|r| r.0 == o && r.1 == s) {
            Some(r) => r.2 += n,
            None => out.push((o, s, n, 0)),
        }
    }
    out.sort();
    Ok(out)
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
    let rows = st.query_map([k], |r| Ok((r.get(0)?, r.get(1)?, r.get::<_, i64>(2)? as u64, r.get::<_, i64>(3)? as u64)))?;
    rows.collect()
}
