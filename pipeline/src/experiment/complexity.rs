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
