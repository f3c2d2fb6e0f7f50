//! Writing a catalogue database (schema: `regrasp_query::store::catalogue`): one row per part of
//! a sharded catalogue (its shard, mesh hash, status and stage wall times) and a copy of each
//! built shard's `graph_complexity` rows, atomically (a temporary file beside the destination,
//! renamed into place). The `catalogue` binary writes it from the cluster driver's report.
//!
//! A shard that cannot be read makes its part `failed` (stage `catalogue`), never the whole
//! catalogue: every other part is still listed.

use regrasp_query::store::catalogue::{
    CATALOGUE_KIND, CATALOGUE_SCHEMA, CATALOGUE_VERSION, STAGES,
};
use rusqlite::{params, Connection, OpenFlags};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One part as the driver saw it.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
pub struct PartRecord {
    /// The part's name (the manifest's).
    pub name: String,
    /// "ok" (every stage done) or "failed".
    pub status: String,
    /// The shard, relative to the catalogue file's folder (for an ok part).
    #[serde(default)]
    pub shard: Option<String>,
    /// The stage that failed.
    #[serde(default)]
    pub failed_stage: Option<String>,
    /// Its exit code (`None` when it did not exit: killed, or the worker lost).
    #[serde(default)]
    pub exit_code: Option<i64>,
    /// The end of its error output.
    #[serde(default)]
    pub error: Option<String>,
    /// Each stage that ran: wall seconds of its last attempt.
    #[serde(default)]
    pub wall_s: BTreeMap<String, f64>,
    /// Runs of all its stages (retries included).
    #[serde(default)]
    pub attempts: u32,
    /// The mesh hash every artifact records, when the mesh could be read.
    #[serde(default)]
    pub mesh_sha256: Option<String>,
}

/// What [`write_catalogue`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Written {
    /// Parts listed.
    pub parts: usize,
    /// Of them ok.
    pub ok: usize,
    /// `graph_complexity` rows copied.
    pub complexity_rows: usize,
    /// The parts that failed: (name, stage, error's last line).
    pub failed: Vec<(String, String, String)>,
}

/// Why the catalogue could not be written.
#[derive(Debug, thiserror::Error)]
pub enum CatalogueError {
    /// File system error.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// SQLite error writing the catalogue.
    #[error("{path}: SQLite: {source}")]
    Sql {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: rusqlite::Error,
    },
    /// A record the schema does not allow.
    #[error("part `{part}`: field `{field}` = {value:?}: {reason}")]
    Record {
        /// The part.
        part: String,
        /// The field.
        field: String,
        /// The bad value.
        value: String,
        /// What is allowed.
        reason: String,
    },
}

/// Reads a shard's `graph_complexity` rows for `part`: (support set, k, nodes, edges).
fn shard_rows(shard: &Path, part: &str) -> Result<Vec<(String, i64, i64, i64)>, String> {
    if !shard.is_file() {
        return Err(format!("{}: no such shard file", shard.display()));
    }
    let flags = OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX;
    let conn = Connection::open_with_flags(shard, flags)
        .map_err(|e| format!("{}: cannot open: {e}", shard.display()))?;
    let mut st = conn
        .prepare(
            "SELECT support_set, k, nodes, edges FROM graph_complexity WHERE object = ?1 \
             ORDER BY support_set, k",
        )
        .map_err(|e| format!("{}: SQLite: {e}", shard.display()))?;
    let rows = st
        .query_map([part], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))
        .and_then(|rows| rows.collect::<Result<Vec<_>, _>>())
        .map_err(|e| format!("{}: SQLite: {e}", shard.display()))?;
    if rows.is_empty() {
        return Err(format!(
            "{}: no graph_complexity rows for object `{part}`",
            shard.display()
        ));
    }
    Ok(rows)
}

/// The last line of `text`, for the short failure list.
fn last_line(text: &str) -> String {
    text.trim().lines().last().unwrap_or("").to_string()
}

/// Writes the catalogue of `parts` to `out` atomically, with the `meta` entries `meta` besides
/// `kind` and `catalogue_version`. Shards resolve against `out`'s folder.
pub fn write_catalogue(
    out: &Path,
    parts: &[PartRecord],
    meta: &BTreeMap<String, String>,
) -> Result<Written, CatalogueError> {
    let io = |source| CatalogueError::Io {
        path: out.to_path_buf(),
        source,
    };
    let mut seen = BTreeMap::new();
    for p in parts {
        if !matches!(p.status.as_str(), "ok" | "failed") {
            return Err(CatalogueError::Record {
                part: p.name.clone(),
                field: "status".into(),
                value: p.status.clone(),
                reason: "must be \"ok\" or \"failed\"".into(),
            });
        }
        if let Some(stage) = p.wall_s.keys().find(|s| !STAGES.contains(&s.as_str())) {
            return Err(CatalogueError::Record {
                part: p.name.clone(),
                field: "wall_s".into(),
                value: stage.clone(),
                reason: format!("not a stage (stages: {})", STAGES.join(", ")),
            });
        }
        if seen.insert(p.name.clone(), ()).is_some() {
            return Err(CatalogueError::Record {
                part: p.name.clone(),
                field: "name".into(),
                value: p.name.clone(),
                reason: "listed twice".into(),
            });
        }
    }
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    // The shards first: a part whose shard cannot be read is failed, with the reason.
    let mut rows = Vec::with_capacity(parts.len());
    for p in parts {
        let mut p = p.clone();
        let mut counts = Vec::new();
        if p.status == "ok" {
            let read = match &p.shard {
                Some(shard) => shard_rows(&dir.join(shard), &p.name),
                None => Err("no shard recorded for an ok part".to_string()),
            };
            match read {
                Ok(r) => counts = r,
                Err(e) => {
                    p.status = "failed".into();
                    p.failed_stage = Some("catalogue".into());
                    p.exit_code = None;
                    p.error = Some(e);
                    p.shard = None;
                }
            }
        } else {
            p.shard = None;
        }
        let bytes = p
            .shard
            .as_ref()
            .and_then(|s| std::fs::metadata(dir.join(s)).ok())
            .map(|m| m.len() as i64);
        rows.push((p, counts, bytes));
    }
    let tmp = crate::artifacts::temp_file_for(out).map_err(io)?;
    let mut written = Written {
        parts: rows.len(),
        ok: 0,
        complexity_rows: 0,
        failed: Vec::new(),
    };
    {
        let sql = |source| CatalogueError::Sql {
            path: tmp.path().to_path_buf(),
            source,
        };
        let mut db = Connection::open(tmp.path()).map_err(sql)?;
        db.execute_batch("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;")
            .map_err(sql)?;
        let tx = db.transaction().map_err(sql)?;
        tx.execute_batch(CATALOGUE_SCHEMA).map_err(sql)?;
        let mut all_meta = meta.clone();
        all_meta.insert("kind".into(), CATALOGUE_KIND.into());
        all_meta.insert("catalogue_version".into(), CATALOGUE_VERSION.to_string());
        for (k, v) in &all_meta {
            tx.execute(
                "INSERT INTO meta (key, value) VALUES (?1, ?2)",
                params![k, v],
            )
            .map_err(sql)?;
        }
        for (p, counts, bytes) in &rows {
            let t = |s: &str| p.wall_s.get(s).copied();
            tx.execute(
                "INSERT INTO parts (name, shard, mesh_sha256, status, failed_stage, exit_code, error, \
                 grasps_s, placements_s, clusters_s, reach_s, graph_s, attempts, shard_bytes) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)",
                params![
                    p.name,
                    p.shard,
                    p.mesh_sha256,
                    p.status,
                    p.failed_stage,
                    p.exit_code,
                    p.error,
                    t("grasps"),
                    t("placements"),
                    t("clusters"),
                    t("reach"),
                    t("graph"),
                    p.attempts,
                    bytes
                ],
            )
            .map_err(sql)?;
            for (set, k, nodes, edges) in counts {
                tx.execute(
                    "INSERT INTO part_graph_counts (part, support_set, k, nodes, edges) \
                     VALUES (?1, ?2, ?3, ?4, ?5)",
                    params![p.name, set, k, nodes, edges],
                )
                .map_err(sql)?;
            }
            written.complexity_rows += counts.len();
            if p.status == "ok" {
                written.ok += 1;
            } else {
                written.failed.push((
                    p.name.clone(),
                    p.failed_stage.clone().unwrap_or_default(),
                    last_line(p.error.as_deref().unwrap_or("")),
                ));
            }
        }
        tx.commit().map_err(sql)?;
        db.execute_batch("PRAGMA journal_mode = DELETE;")
            .map_err(sql)?;
    }
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(out).map_err(|e| io(e.error))?;
    Ok(written)
}
