//! Writing `regrasp.sqlite` (schema in `regrasp_query::store::schema`), atomically: the database
//! is built in a temporary file beside the destination and renamed into place, so readers never
//! see a half-written graph and keep reading the old one until they reopen.

use super::build::{support_bit, KGraph, Node};
use super::ObjectGraph;
use regrasp_query::math::pose_to_parts;
use regrasp_query::store::lower::insert_chunks;
use regrasp_query::store::schema::{INDEXES, SCHEMA_VERSION, TABLES};
use regrasp_query::support::{Support, SupportSet};
use rusqlite::{params, Connection};
use std::collections::{BTreeMap, BTreeSet};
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
    let mut w = DatabaseWriter::create(path)?;
    for o in objects {
        w.add(o)?;
    }
    w.finish(meta)
}

/// A database being written, one object at a time, into a temporary file beside its destination:
/// [`DatabaseWriter::finish`] renames it into place; dropped unfinished, it leaves nothing (the
/// destination is unchanged). Objects are added as they are ready, so the stage writes one while
/// it still reads the next, and holds only the objects not yet written.
pub struct DatabaseWriter {
    path: PathBuf,
    tmp: tempfile::NamedTempFile,
    db: Connection,
    objects: i64,
    ks: BTreeSet<u32>,
}

impl DatabaseWriter {
    /// Starts the database of `path` (its folder is created if missing).
    pub fn create(path: &Path) -> Result<DatabaseWriter, GraphDbError> {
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
        let sql = |source| GraphDbError::Sql {
            path: tmp.path().to_path_buf(),
            source,
        };
        let db = Connection::open(tmp.path()).map_err(sql)?;
        // One transaction for the whole file, committed by `finish`.
        db.execute_batch(
            "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; PRAGMA page_size = 4096; \
             PRAGMA cache_size = -262144; PRAGMA temp_store = MEMORY; BEGIN;",
        )
        .map_err(sql)?;
        db.execute_batch(TABLES).map_err(sql)?;
        Ok(DatabaseWriter {
            path: path.to_path_buf(),
            tmp,
            db,
            objects: 0,
            ks: BTreeSet::new(),
        })
    }

    fn sql(&self) -> impl Fn(rusqlite::Error) -> GraphDbError + '_ {
        |source| GraphDbError::Sql {
            path: self.tmp.path().to_path_buf(),
            source,
        }
    }

    /// Adds the next object (object ids follow the order of the calls).
    pub fn add(&mut self, o: &ObjectGraph) -> Result<(), GraphDbError> {
        fill_object(&self.db, self.objects, o).map_err(self.sql())?;
        self.ks.extend(o.graphs.iter().map(|g| g.k));
        self.objects += 1;
        Ok(())
    }

    /// Writes `meta` and the tables that list what the objects hold, builds the indexes, packs
    /// the file and renames it into place.
    pub fn finish(self, meta: &BTreeMap<String, String>) -> Result<(), GraphDbError> {
        let sql = self.sql();
        fill_lists(&self.db, meta, &self.ks).map_err(&sql)?;
        // Indexes after the rows: one sort instead of row-by-row maintenance.
        self.db.execute_batch(INDEXES).map_err(&sql)?;
        self.db.execute_batch("COMMIT;").map_err(&sql)?;
        // Rows appended in key order leave the b-tree pages about 85 % full; one rebuild packs
        // them (the screw's database: 3.15 MB as appended, 2.75 MB packed, pages of 4 kB).
        self.db
            .execute_batch("VACUUM; PRAGMA journal_mode = DELETE;")
            .map_err(&sql)?;
        drop(sql);
        let DatabaseWriter { path, tmp, db, .. } = self;
        let io = |source| GraphDbError::Io {
            path: path.clone(),
            source,
        };
        db.close().map_err(|(_, source)| GraphDbError::Sql {
            path: tmp.path().to_path_buf(),
            source,
        })?;
        tmp.as_file().sync_all().map_err(io)?;
        tmp.persist(&path).map_err(|e| io(e.error))?;
        Ok(())
    }
}

/// The meta entries, the support sets and the k values.
fn fill_lists(
    db: &Connection,
    meta: &BTreeMap<String, String>,
    ks: &BTreeSet<u32>,
) -> rusqlite::Result<()> {
    let mut m = db.prepare("INSERT INTO meta (key, value) VALUES (?1, ?2)")?;
    m.execute(params!["schema_version", SCHEMA_VERSION.to_string()])?;
    for (k, v) in meta {
        m.execute(params![k, v])?;
    }
    let mut s = db.prepare("INSERT INTO support_sets (name, mask) VALUES (?1, ?2)")?;
    for set in SupportSet::PAPER {
        s.execute(params![set.name(), set_mask(set)])?;
    }
    let mut k_stmt = db.prepare("INSERT INTO ks (k) VALUES (?1)")?;
    for k in ks {
        k_stmt.execute(params![k])?;
    }
    Ok(())
}

fn fill_object(tx: &Connection, oid: i64, o: &ObjectGraph) -> rusqlite::Result<()> {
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
    let lower = &o.lower;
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
            lower.usable[i],
            lower.feasible[i]
        ])?;
    }
    insert_chunks(tx, oid as u32, &lower.chunks)?;
    let mut f = tx.prepare("INSERT INTO reach_failures VALUES (?1, ?2, ?3, ?4)")?;
    for (node, reason, count) in &lower.failures {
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
