//! Writing `regrasp.sqlite` (schema in `regrasp_query::store::schema`), atomically: the database
//! is built in a temporary file beside the destination and renamed into place, so readers never
//! see a half-written graph and keep reading the old one until they reopen.

use super::build::{support_bit, KGraph, Node};
use super::ObjectGraph;
use rayon::prelude::*;
use regrasp_query::math::pose_to_parts;
use regrasp_query::store::lower::{encode_chunk, insert_chunks, Chunk, NodeReach, CHUNK_NODES};
use regrasp_query::store::schema::{INDEXES, SCHEMA_VERSION, TABLES};
use regrasp_query::support::{Support, SupportSet};
use rusqlite::{params, Connection};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why the database could not be written.
#[derive(Debug, thiserror::Error)]
pub enum GraphDbError {
    /// File system error.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// SQLite error.
    #[error("{path}: SQLite: {source}")]
    Sql {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: rusqlite::Error,
    },
}

/// Writes every object's graph, with `meta` entries, to `path` atomically.
pub fn write_database(
    path: &Path,
    objects: &[ObjectGraph],
    meta: &BTreeMap<String, String>,
) -> Result<(), GraphDbError> {
    let io = |source| GraphDbError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    // `.<name>.tmpXXXXXX`, mode 0644 subject to the umask (see `artifacts::temp_file_for`).
    let tmp = crate::artifacts::temp_file_for(path).map_err(io)?;
    {
        let sql = |source| GraphDbError::Sql {
            path: tmp.path().to_path_buf(),
            source,
        };
        let mut db = Connection::open(tmp.path()).map_err(sql)?;
        db.execute_batch(
            "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; PRAGMA page_size = 8192; \
             PRAGMA cache_size = -262144; PRAGMA temp_store = MEMORY;",
        )
        .map_err(sql)?;
        let tx = db.transaction().map_err(sql)?;
        tx.execute_batch(TABLES).map_err(sql)?;
        fill(&tx, objects, meta).map_err(sql)?;
        // Indexes after the rows: one sort instead of row-by-row maintenance.
        tx.execute_batch(INDEXES).map_err(sql)?;
        tx.commit().map_err(sql)?;
        // Built in one transaction into a fresh file: nothing to vacuum.
        db.execute_batch("PRAGMA journal_mode = DELETE;")
            .map_err(sql)?;
    }
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

fn fill(
    tx: &rusqlite::Transaction,
    objects: &[ObjectGraph],
    meta: &BTreeMap<String, String>,
) -> rusqlite::Result<()> {
    let mut m = tx.prepare("INSERT INTO meta (key, value) VALUES (?1, ?2)")?;
    m.execute(params!["schema_version", SCHEMA_VERSION.to_string()])?;
    for (k, v) in meta {
        m.execute(params![k, v])?;
    }
    let mut s = tx.prepare("INSERT INTO support_sets (name, mask) VALUES (?1, ?2)")?;
    for set in SupportSet::PAPER {
        s.execute(params![set.name(), set_mask(set)])?;
    }
    let mut ks: Vec<u32> = objects
        .iter()
        .flat_map(|o| o.graphs.iter().map(|g| g.k))
        .collect();
    ks.sort_unstable();
    ks.dedup();
    let mut k_stmt = tx.prepare("INSERT INTO ks (k) VALUES (?1)")?;
    for k in ks {
        k_stmt.execute(params![k])?;
    }
    for (id, o) in objects.iter().enumerate() {
        fill_object(tx, id as i64, o)?;
    }
    Ok(())
}

fn fill_object(tx: &rusqlite::Transaction, oid: i64, o: &ObjectGraph) -> rusqlite::Result<()> {
    let (lo, hi) = o.aabb;
    tx.execute(
        "INSERT INTO objects VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)",
        params![
            oid,
            o.name,
            o.mesh_sha256,
            o.grasps.len() as i64,
            o.volume,
            o.com.x,
            o.com.y,
            o.com.z,
            lo.x,
            lo.y,
            lo.z,
            hi.x,
            hi.y,
            hi.z
        ],
    )?;
    let mut g = tx
        .prepare("INSERT INTO grasps VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)")?;
    for (i, gr) in o.grasps.iter().enumerate() {
        let (p, q) = pose_to_parts(&gr.object_t_tcp);
        g.execute(params![
            oid,
            i as i64,
            p[0],
            p[1],
            p[2],
            q[0],
            q[1],
            q[2],
            q[3],
            gr.jaw_width,
            gr.quality,
            gr.family.name()
        ])?;
    }
    let mut c = tx.prepare("INSERT INTO cluster_members VALUES (?1, ?2, ?3, ?4, ?5)")?;
    // `representative` = 1 marks the grasp set of k (the planner's `k_grasps`): the nearest
    // representatives and the coverage representatives alike (clusters.parquet tells them apart).
    for cl in &o.clusterings {
        let member = cl.member_mask();
        for (gid, &cluster) in cl.cluster.iter().enumerate() {
            c.execute(params![oid, cl.k, gid as i64, cluster, member[gid] as i64])?;
        }
    }
    let mut p = tx.prepare(
        "INSERT INTO placements VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
    )?;
    for (i, pl) in o.placements.iter().enumerate() {
        let (t, q) = pose_to_parts(&pl.station_t_object);
        let fixed = pl.fixed_grasp.map(|g| g.0 as i64);
        p.execute(params![
            oid,
            i as i64,
            pl.support.name(),
            fixed,
            t[0],
            t[1],
            t[2],
            q[0],
            q[1],
            q[2],
            q[3],
            pl.stability
        ])?;
    }
    // Plane placements only: they are the start and goal candidates. For the station supports
    // the feasible pairs are in reach (the usable ones stay in placement_grasps.parquet).
    let mut pg = tx.prepare("INSERT INTO placement_grasps VALUES (?1, ?2, ?3)")?;
    for (pl, gr) in &o.placement_grasps {
        if o.placements[pl.0 as usize].support == Support::Plane {
            pg.execute(params![oid, pl.0, gr.0])?;
        }
    }
    // The lower layer per node: the reach rows of a node are its usable grasps; the feasible
    // ones (ascending by grasp, as the rows come) with their branch go into reach_chunks.
    let mut failures: BTreeMap<(u32, &str), i64> = BTreeMap::new();
    let mut usable = vec![0i64; o.nodes.len()];
    let mut lower: Vec<NodeReach> = vec![Vec::new(); o.nodes.len()];
    for (row, &node) in o.reach.iter().zip(&o.reach_nodes) {
        usable[node as usize] += 1;
        match &row.reason {
            Some(reason) => *failures.entry((node, reason.as_str())).or_insert(0) += 1,
            None => lower[node as usize].push((row.grasp.0, row.branch as u8)),
        }
    }
    for list in &mut lower {
        list.sort_unstable();
    }
    let mut n = tx.prepare("INSERT INTO nodes VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)")?;
    for (i, node) in o.nodes.iter().enumerate() {
        let Node {
            placement,
            sample,
            yaw,
            support,
        } = node;
        n.execute(params![
            oid,
            i as i64,
            placement.0,
            sample,
            yaw,
            support.name(),
            support_bit(*support),
            usable[i],
            lower[i].len() as i64
        ])?;
    }
    let chunks: Vec<Chunk> = lower
        .par_chunks(CHUNK_NODES)
        .enumerate()
        .map(|(c, nodes)| encode_chunk((c * CHUNK_NODES) as u32, nodes, o.grasps.len()))
        .collect();
    insert_chunks(tx, oid as u32, &chunks)?;
    let mut f = tx.prepare("INSERT INTO reach_failures VALUES (?1, ?2, ?3, ?4)")?;
    for ((node, reason), count) in failures {
        f.execute(params![oid, node, reason, count])?;
    }
    let mut gn = tx.prepare("INSERT INTO graph_nodes VALUES (?1, ?2, ?3, ?4)")?;
    let mut counts = tx.prepare("INSERT INTO graph_counts VALUES (?1, ?2, ?3, ?4, ?5)")?;
    let node_mask = |id: u32| support_bit(o.nodes[id as usize].support);
    for KGraph { k, nodes, edges } in &o.graphs {
        for &id in nodes {
            gn.execute(params![oid, k, id, node_mask(id)])?;
        }
        let masks: Vec<u32> = edges
            .iter()
            .map(|edge| node_mask(edge.a) | node_mask(edge.b))
            .collect();
        for set in SupportSet::PAPER {
            let set_mask = set_mask(set);
            let n = nodes
                .iter()
                .filter(|&&id| node_mask(id) & set_mask == node_mask(id))
                .count();
            let m = masks.iter().filter(|&&m| m & set_mask == m).count();
            counts.execute(params![oid, set.name(), k, n as i64, m as i64])?;
        }
    }
    Ok(())
}

/// The support bits of a set.
fn set_mask(set: SupportSet) -> u32 {
    u32::from(set.bits())
}
