//! A catalogue database (`catalogue.sqlite`): the index of a catalogue of parts whose graphs are
//! sharded, one regrasp database per part (`shards/<part>.sqlite`, written by `graph --only
//! <part>`). The cluster driver (`pipeline/cluster/`) writes it with the `catalogue` binary; the
//! planner opens a part through it ([`resolve`], [`super::GraphDb::open_part`]).
//!
//! It holds no graph itself: `meta` (`kind = catalogue`), the `parts` table (each part's shard,
//! mesh hash, status, the stage that failed and why, the wall time of each stage) and a copy of
//! every shard's `graph_complexity` rows keyed by part name, so that the complexity of the whole
//! catalogue is one SQL query on one file (the view `graph_complexity` has the shard's columns).

use super::error::PartFailure;
use super::StoreError;
use rusqlite::{Connection, OpenFlags, OptionalExtension};
use std::path::{Path, PathBuf};

/// The value of `meta.kind` in a catalogue database.
pub const CATALOGUE_KIND: &str = "catalogue";

/// The version of the catalogue schema below, in `meta.catalogue_version`.
pub const CATALOGUE_VERSION: u32 = 1;

/// The stages whose wall time `parts` records, in pipeline order (column `<stage>_s`).
pub const STAGES: [&str; 5] = ["grasps", "placements", "clusters", "reach", "graph"];

/// The catalogue's tables and views.
pub const CATALOGUE_SCHEMA: &str = "
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) WITHOUT ROWID;

-- One row per part of the catalogue's manifest. shard: the part's regrasp database, relative to
-- the catalogue file's folder (NULL when it failed). mesh_sha256: the mesh hash every artifact
-- records (NULL when the mesh could not be read). status 'ok' or 'failed'; for a failed part the
-- stage that failed, its exit code and the end of its error output. <stage>_s: wall seconds of
-- the stage's last attempt (NULL when it did not run); attempts: runs of all its stages.
CREATE TABLE parts (
  name          TEXT PRIMARY KEY,
  shard         TEXT,
  mesh_sha256   TEXT,
  status        TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
  failed_stage  TEXT,
  exit_code     INTEGER,
  error         TEXT,
  grasps_s      REAL,
  placements_s  REAL,
  clusters_s    REAL,
  reach_s       REAL,
  graph_s       REAL,
  attempts      INTEGER NOT NULL,
  shard_bytes   INTEGER
) WITHOUT ROWID;

-- Each ok part's shard's graph_complexity rows (nodes and edges per support set and k).
CREATE TABLE part_graph_counts (
  part        TEXT NOT NULL REFERENCES parts(name),
  support_set TEXT NOT NULL,
  k           INTEGER NOT NULL,
  nodes       INTEGER NOT NULL,
  edges       INTEGER NOT NULL,
  PRIMARY KEY (part, support_set, k)
) WITHOUT ROWID;

-- The shard's view over the whole catalogue: the same columns (object is the part's name).
CREATE VIEW graph_complexity AS
  SELECT part AS object, support_set, k, nodes, edges FROM part_graph_counts;

-- Parts and the stage that failed, for a quick report.
CREATE VIEW failures AS
  SELECT name AS part, failed_stage AS stage, exit_code, error FROM parts WHERE status = 'failed';
";

/// True when `conn`'s `meta` says it is a catalogue (false for a regrasp database, or any file
/// without a `meta.kind`).
fn is_catalogue(conn: &Connection) -> bool {
    conn.query_row("SELECT value FROM meta WHERE key = 'kind'", [], |r| {
        r.get::<_, String>(0)
    })
    .optional()
    .ok()
    .flatten()
    .is_some_and(|k| k == CATALOGUE_KIND)
}

/// An open catalogue database (read-only).
pub struct Catalogue {
    path: PathBuf,
    conn: Connection,
}

/// A part's row of the catalogue.
#[derive(Clone, Debug, PartialEq)]
pub struct PartRow {
    /// The part's name.
    pub name: String,
    /// Its shard, relative to the catalogue's folder; `None` for a failed part.
    pub shard: Option<String>,
    /// "ok" or "failed".
    pub status: String,
    /// The stage that failed.
    pub failed_stage: Option<String>,
    /// Its exit code.
    pub exit_code: Option<i64>,
    /// The end of its error output.
    pub error: Option<String>,
}

/// The columns of `parts` that [`part_row`] reads, in its order.
const PART_COLUMNS: &str = "name, shard, status, failed_stage, exit_code, error";

/// A [`PartRow`] from a row of [`PART_COLUMNS`].
fn part_row(r: &rusqlite::Row<'_>) -> rusqlite::Result<PartRow> {
    Ok(PartRow {
        name: r.get(0)?,
        shard: r.get(1)?,
        status: r.get(2)?,
        failed_stage: r.get(3)?,
        exit_code: r.get(4)?,
        error: r.get(5)?,
    })
}

impl Catalogue {
    /// Opens `path` when it is a catalogue database: `Ok(None)` for any other SQLite file (a
    /// regrasp database), an error when it cannot be opened or is a catalogue of another version.
    pub fn open(path: &Path) -> Result<Option<Catalogue>, StoreError> {
        let open_err = |message: String| StoreError::Open {
            path: path.to_path_buf(),
            message,
        };
        if !path.is_file() {
            // GraphDb::open names what is wrong with the path.
            return Ok(None);
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let conn = Connection::open_with_flags(path, flags).map_err(|e| open_err(e.to_string()))?;
        if !is_catalogue(&conn) {
            return Ok(None);
        }
        let version: Option<String> = conn
            .query_row(
                "SELECT value FROM meta WHERE key = 'catalogue_version'",
                [],
                |r| r.get(0),
            )
            .optional()
            .map_err(|source| StoreError::Sql {
                path: path.to_path_buf(),
                source,
            })?;
        let found = version.unwrap_or_else(|| "(none)".into());
        if found.trim().parse::<u32>().ok() != Some(CATALOGUE_VERSION) {
            return Err(StoreError::CatalogueVersion {
                path: path.to_path_buf(),
                found,
                expected: CATALOGUE_VERSION,
            });
        }
        Ok(Some(Catalogue {
            path: path.to_path_buf(),
            conn,
        }))
    }

    /// The catalogue file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The direct connection, for ad-hoc SQL (read-only).
    pub fn connection(&self) -> &Connection {
        &self.conn
    }

    fn sql(&self) -> impl Fn(rusqlite::Error) -> StoreError + '_ {
        |source| StoreError::Sql {
            path: self.path.clone(),
            source,
        }
    }

    /// Every part's row, by name.
    pub fn parts(&self) -> Result<Vec<PartRow>, StoreError> {
        let mut st = self
            .conn
            .prepare(&format!("SELECT {PART_COLUMNS} FROM parts ORDER BY name"))
            .map_err(self.sql())?;
        let rows = st.query_map([], part_row).map_err(self.sql())?;
        rows.collect::<Result<Vec<_>, _>>().map_err(self.sql())
    }

    /// The shard of `part`, resolved against the catalogue's folder.
    ///
    /// Errors: `UnknownPart` (not in the catalogue; names the catalogue and how many it holds,
    /// with the nearest names), `FailedPart` (its stage, exit code and error), `ShardMissing`
    /// (listed as ok but its file is gone).
    pub fn shard(&self, part: &str) -> Result<PathBuf, StoreError> {
        let row: Option<PartRow> = self
            .conn
            .query_row(
                &format!("SELECT {PART_COLUMNS} FROM parts WHERE name = ?1"),
                [part],
                part_row,
            )
            .optional()
            .map_err(self.sql())?;
        let Some(row) = row else {
            let names: Vec<String> = self.parts()?.into_iter().map(|p| p.name).collect();
            let mut near: Vec<&String> = names
                .iter()
                .filter(|n| {
                    let stem = part.trim_end_matches(|c: char| c.is_ascii_digit() || c == '_');
                    !stem.is_empty() && n.starts_with(stem)
                })
                .take(5)
                .collect();
            if near.is_empty() {
                near = names.iter().take(5).collect();
            }
            return Err(StoreError::UnknownPart {
                catalogue: self.path.clone(),
                part: part.to_string(),
                count: names.len(),
                some: near
                    .iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        };
        match (row.status.as_str(), &row.shard) {
            ("ok", Some(shard)) => {
                let dir = self.path.parent().unwrap_or(Path::new(""));
                let path = dir.join(shard);
                if !path.is_file() {
                    return Err(StoreError::ShardMissing {
                        catalogue: self.path.clone(),
                        part: part.to_string(),
                        shard: path,
                    });
                }
                Ok(path)
            }
            _ => Err(StoreError::FailedPart {
                catalogue: self.path.clone(),
                part: part.to_string(),
                failure: Box::new(PartFailure {
                    stage: row.failed_stage.unwrap_or_else(|| "(unknown)".into()),
                    exit_code: row
                        .exit_code
                        .map_or_else(|| "none".into(), |c| c.to_string()),
                    error: row
                        .error
                        .map(|e| e.trim().lines().last().unwrap_or("").to_string())
                        .unwrap_or_default(),
                }),
            }),
        }
    }
}

/// The regrasp database to open for `part`: its shard when `path` is a catalogue database,
/// `path` itself otherwise (a regrasp database, or a path [`super::GraphDb::open`] will refuse
/// with its own message).
pub fn resolve(path: &Path, part: &str) -> Result<PathBuf, StoreError> {
    match Catalogue::open(path)? {
        Some(catalogue) => catalogue.shard(part),
        None => Ok(path.to_path_buf()),
    }
}

/// How many parts the catalogue at `conn` lists (for [`super::GraphDb::open`]'s refusal), or
/// `None` when it is not a catalogue.
pub(super) fn catalogue_parts(conn: &Connection) -> Option<i64> {
    if !is_catalogue(conn) {
        return None;
    }
    conn.query_row("SELECT COUNT(*) FROM parts", [], |r| r.get(0))
        .ok()
        .or(Some(0))
}
