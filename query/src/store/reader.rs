//! The read-only reader of `regrasp.sqlite`, with a cache of loaded graphs.

use super::graph::{Graph, ObjectData};
use super::load::{load_graph, load_object, Ctx};
use super::schema::SCHEMA_VERSION;
use super::StoreError;
use crate::ids::GraspSet;
use crate::support::SupportSet;
use rusqlite::{Connection, OpenFlags};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An open regrasp database.
///
/// Behaviour: the file is opened read-only, so any number of readers may share it. The graph
/// stage replaces the file by renaming a new one into place; an open reader keeps reading the
/// file it opened (its inode) until it is dropped and reopened. Objects and graphs are loaded on
/// first use and kept: one graph per (object, support set, k).
pub struct GraphDb {
    path: PathBuf,
    conn: Connection,
    /// (name, object_id), sorted by name.
    names: Vec<(String, u32)>,
    objects: HashMap<u32, Arc<ObjectData>>,
    graphs: HashMap<(u32, SupportSet, u32), Arc<Graph>>,
}

/// A graph and its object, as returned by [`GraphDb::graph`].
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The object's data.
    pub object: Arc<ObjectData>,
    /// The graph.
    pub graph: Arc<Graph>,
    /// Whether it came from the cache (false: loaded by this call).
    pub cached: bool,
}

impl GraphDb {
    /// Opens `path` read-only and checks its schema version.
    ///
    /// Errors: the file is missing or not SQLite (`Open`), is a catalogue database
    /// (`IsCatalogue`: use [`GraphDb::open_part`]), has no `meta.schema_version`
    /// (`NotRegraspDb`), or another version than `schema::SCHEMA_VERSION` (`SchemaVersion`).
    pub fn open(path: &Path) -> Result<GraphDb, StoreError> {
        let open_err = |message: String| StoreError::Open {
            path: path.to_path_buf(),
            message,
        };
        match std::fs::metadata(path) {
            Ok(m) if m.is_file() => {}
            Ok(m) if m.is_dir() => {
                return Err(open_err("it is a directory, not a database file".into()))
            }
            Ok(_) => return Err(open_err("not a regular file".into())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(open_err("no such file".into()))
            }
            Err(e) => return Err(open_err(e.to_string())),
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let conn = Connection::open_with_flags(path, flags).map_err(|e| open_err(e.to_string()))?;
        if let Some(parts) = super::catalogue::catalogue_parts(&conn) {
            return Err(StoreError::IsCatalogue {
                path: path.to_path_buf(),
                parts,
            });
        }
        let version: String = conn
            .query_row(
                "SELECT value FROM meta WHERE key = 'schema_version'",
                [],
                |r| r.get(0),
            )
            .map_err(|e| StoreError::NotRegraspDb {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        if version.trim().parse::<u32>().ok() != Some(SCHEMA_VERSION) {
            return Err(StoreError::SchemaVersion {
                path: path.to_path_buf(),
                found: version,
                expected: SCHEMA_VERSION,
            });
        }
        let sql = |source| StoreError::Sql {
            path: path.to_path_buf(),
            source,
        };
        let mut names = Vec::new();
        {
            let mut st = conn
                .prepare("SELECT name, object_id FROM objects ORDER BY name")
                .map_err(sql)?;
            let mut rows = st.query([]).map_err(sql)?;
            while let Some(r) = rows.next().map_err(sql)? {
                names.push((
                    r.get::<_, String>(0).map_err(sql)?,
                    r.get::<_, u32>(1).map_err(sql)?,
                ));
            }
        }
        Ok(GraphDb {
            path: path.to_path_buf(),
            conn,
            names,
            objects: HashMap::new(),
            graphs: HashMap::new(),
        })
    }

    /// Opens the regrasp database that holds `part`: when `path` is a catalogue database
    /// ([`super::catalogue`]), the part's shard; otherwise `path` itself, as [`GraphDb::open`].
    ///
    /// Errors: those of [`GraphDb::open`] for the file opened; for a catalogue, `UnknownPart`,
    /// `FailedPart` or `ShardMissing`, each naming the catalogue and the part.
    pub fn open_part(path: &Path, part: &str) -> Result<GraphDb, StoreError> {
        GraphDb::open(&super::catalogue::resolve(path, part)?)
    }

    /// The value of `key` in the `meta` table, if present.
    pub fn meta(&self, key: &str) -> Result<Option<String>, StoreError> {
        use rusqlite::OptionalExtension;
        self.conn
            .query_row("SELECT value FROM meta WHERE key = ?1", [key], |r| r.get(0))
            .optional()
            .map_err(|source| StoreError::Sql {
                path: self.path.clone(),
                source,
            })
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The object names, sorted.
    pub fn object_names(&self) -> Vec<&str> {
        self.names.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// The direct connection, for ad-hoc SQL (read-only).
    pub fn connection(&self) -> &Connection {
        &self.conn
    }

    /// An object's data (loaded once).
    ///
    /// Errors: `UnknownObject` naming the object and the known names.
    pub fn object(&mut self, name: &str) -> Result<Arc<ObjectData>, StoreError> {
        let id = match self.names.binary_search_by(|(n, _)| n.as_str().cmp(name)) {
            Ok(i) => self.names[i].1,
            Err(_) => {
                let known = self
                    .names
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(StoreError::UnknownObject {
                    name: name.to_string(),
                    known,
                });
            }
        };
        if let Some(o) = self.objects.get(&id) {
            return Ok(o.clone());
        }
        let ctx = Ctx {
            path: &self.path,
            conn: &self.conn,
        };
        let o = Arc::new(load_object(&ctx, id, name)?);
        self.objects.insert(id, o.clone());
        Ok(o)
    }

    /// The graph of an object for a support set and k (loaded once, then from the cache).
    ///
    /// Errors: `UnknownObject`; `UnknownK` naming the k values the object has.
    /// Performance: a cached graph is a hash lookup; loading reads only the rows of the graph.
    pub fn graph(
        &mut self,
        name: &str,
        supports: SupportSet,
        grasps: GraspSet,
    ) -> Result<Loaded, StoreError> {
        let k = grasps.k();
        let object = self.object(name)?;
        if let Some(g) = self.graphs.get(&(object.id, supports, k)) {
            return Ok(Loaded {
                object,
                graph: g.clone(),
                cached: true,
            });
        }
        if object.ks.binary_search(&k).is_err() {
            let available = object
                .ks
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(StoreError::UnknownK {
                object: name.to_string(),
                k,
                available,
            });
        }
        let ctx = Ctx {
            path: &self.path,
            conn: &self.conn,
        };
        let g = Arc::new(load_graph(&ctx, &object, supports, grasps)?);
        self.graphs.insert((object.id, supports, k), g.clone());
        Ok(Loaded {
            object,
            graph: g,
            cached: false,
        })
    }

    /// Drops every cached object and graph (the next calls reload them).
    pub fn clear_cache(&mut self) {
        self.objects.clear();
        self.graphs.clear();
    }
}
