//! Writing `regrasp.sqlite` (schema in `regrasp_query::store::schema`), atomically: the database
//! is built in a temporary file beside the destination and renamed into place, so readers never
//! see a half-written graph and keep reading the old one until they reopen.

use super::build::{support_bit, KGraph, Node};
use super::ObjectGraph;
use regrasp_query::math::pose_to_parts;
use regrasp_query::store::schema::{DDL, SCHEMA_VERSION};
use regrasp_query::support::SupportSet;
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
pub fn write_database(path: &Path, objects: &[ObjectGraph], meta: &BTreeMap<String, String>) -> Result<(), GraphDbError> {
    let io = |source| GraphDbError::Io { path: path.to_path_buf(), source };
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    let tmp = tempfile::Builder::new().prefix(".regrasp-").suffix(".sqlite.tmp").tempfile_in(dir).map_err(io)?;
    {
        let sql = |source| GraphDbError::Sql { path: tmp.path().to_path_buf(), source };
        let mut db = Connection::open(tmp.path()).map_err(sql)?;
        db.execute_batch("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; PRAGMA page_size = 8192;").map_err(sql)?;
        let tx = db.transaction().map_err(sql)?;
        tx.execute_batch(DDL).map_err(sql)?;
        fill(&tx, objects, meta).map_err(sql)?;
        tx.commit().map_err(sql)?;
        db.execute_batch("PRAGMA journal_mode = DELETE; VACUUM;").map_err(sql)?;
    }
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

fn fill(tx: &rusqlite::Transaction, objects: &[ObjectGraph], meta: &BTreeMap<String, String>) -> rusqlite::Result<()> {
    let mut m = tx.prepare("INSERT INTO meta (key, value) VALUES (?1, ?2)")?;
    m.execute(params!["schema_version", SCHEMA_VERSION.to_string()])?;
    for (k, v) in meta {
        m.execute(params![k, v])?;
    }
    let mut s = tx.prepare("INSERT INTO support_sets (name, mask) VALUES (?1, ?2)")?;
    for set in SupportSet::PAPER {
        let mask: u32 = regrasp_query::support::Support::ALL.iter().filter(|x| set.contains(**x)).map(|x| support_bit(*x)).sum();
        s.execute(params![set.name(), mask])?;
    }
    let mut ks: Vec<u32> = objects.iter().flat_map(|o| o.graphs.iter().map(|g| g.k)).collect();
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
        params![oid, o.name, o.mesh_sha256, o.grasps.len() as i64, o.volume, o.com.x, o.com.y, o.com.z, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z],
    )?;
    let mut g = tx.prepare("INSERT INTO grasps VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)")?;
    for (i, gr) in o.grasps.iter().enumerate() {
        let (p, q) = pose_to_parts(&gr.object_t_tcp);
        g.execute(params![oid, i as i64, p[0], p[1], p[2], q[0], q[1], q[2], q[3], gr.jaw_width, gr.quality, gr.family.name()])?;
    }
    let mut c = tx.prepare("INSERT INTO cluster_members VALUES (?1, ?2, ?3, ?4, ?5)")?;
    for cl in &o.clusterings {
        for (gid, &cluster) in cl.cluster.iter().enumerate() {
            let rep = cl.representatives[cluster as usize] == gid as u32;
            c.execute(params![oid, cl.k, gid as i64, cluster, rep as i64])?;
        }
    }
    let mut p = tx.prepare("INSERT INTO placements VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)")?;
    for (i, pl) in o.placements.iter().enumerate() {
        let (t, q) = pose_to_parts(&pl.station_t_object);
        let fixed = pl.fixed_grasp.map(|g| g.0 as i64);
        p.execute(params![oid, i as i64, pl.support.name(), fixed, t[0], t[1], t[2], q[0], q[1], q[2], q[3], pl.stability])?;
    }
    let mut pg = tx.prepare("INSERT INTO placement_grasps VALUES (?1, ?2, ?3)")?;
    for (pl, gr) in &o.placement_grasps {
        pg.execute(params![oid, pl.0, gr.0])?;
    }
    let mut n = tx.prepare("INSERT INTO nodes VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")?;
    for (i, node) in o.nodes.iter().enumerate() {
        let Node { placement, sample, yaw, support } = node;
        n.execute(params![oid, i as i64, placement.0, sample, yaw, support.name(), support_bit(*support)])?;
    }
    let mut r = tx.prepare(
        "INSERT INTO reach VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22)",
    )?;
    let mut failures: BTreeMap<(u32, &str), i64> = BTreeMap::new();
    for (row, &node) in o.reach.iter().zip(&o.reach_nodes) {
        match &row.reason {
            Some(reason) => *failures.entry((node, reason.as_str())).or_insert(0) += 1,
            None => {
                let mut values: Vec<rusqlite::types::Value> = vec![oid.into(), (node as i64).into(), (row.grasp.0 as i64).into(), (row.branch as i64).into()];
                values.extend(row.joints.iter().flatten().map(|&q| q.into()));
                r.execute(rusqlite::params_from_iter(values))?;
            }
        }
    }
    let mut f = tx.prepare("INSERT INTO reach_failures VALUES (?1, ?2, ?3, ?4)")?;
    for ((node, reason), count) in failures {
        f.execute(params![oid, node, reason, count])?;
    }
    let mut gn = tx.prepare("INSERT INTO graph_nodes VALUES (?1, ?2, ?3, ?4)")?;
    let mut e = tx.prepare("INSERT INTO edges VALUES (?1, ?2, ?3, ?4, ?5, ?6)")?;
    for KGraph { k, nodes, edges } in &o.graphs {
        for &id in nodes {
            gn.execute(params![oid, k, id, support_bit(o.nodes[id as usize].support)])?;
        }
        for edge in edges {
            let mask = support_bit(o.nodes[edge.a as usize].support) | support_bit(o.nodes[edge.b as usize].support);
            e.execute(params![oid, k, edge.a, edge.b, edge.grasps, mask])?;
        }
    }
    Ok(())
}
