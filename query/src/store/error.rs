//! Errors of the graph database reader.

use std::path::PathBuf;

/// Why the graph database could not be read, or a request named something it does not hold.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The file does not exist or cannot be opened.
    #[error("{path}: cannot open the regrasp database: {message}")]
    Open {
        /// The database file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// The file is an SQLite database without the `meta` table or its `schema_version`.
    #[error("{path}: not a regrasp database (no meta.schema_version): {message}")]
    NotRegraspDb {
        /// The database file.
        path: PathBuf,
        /// What SQLite said.
        message: String,
    },
    /// The database was written with another schema version.
    #[error(
        "{path}: schema version {found}, this reader needs version {expected}; rebuild it with `make graph`"
    )]
    SchemaVersion {
        /// The database file.
        path: PathBuf,
        /// The version stored in `meta` (as text, it may not even be a number).
        found: String,
        /// The version this reader understands (`schema::SCHEMA_VERSION`).
        expected: u32,
    },
    /// An SQL statement failed.
    #[error("{path}: SQLite: {source}")]
    Sql {
        /// The database file.
        path: PathBuf,
        /// The cause.
        source: rusqlite::Error,
    },
    /// A row holds a value the schema does not allow (a bad quaternion, an unknown support, a
    /// dangling id).
    #[error("{path}: corrupt database: {what}")]
    Corrupt {
        /// The database file.
        path: PathBuf,
        /// The offending table, row and value.
        what: String,
    },
    /// No object of that name.
    #[error("unknown object `{name}` (the database holds: {known})")]
    UnknownObject {
        /// The name asked for.
        name: String,
        /// The names the database holds, comma separated.
        known: String,
    },
    /// The object has no graph for that k.
    #[error("object `{object}` has no graph for k = {k} (available: {available})")]
    UnknownK {
        /// The object.
        object: String,
        /// The k asked for.
        k: u32,
        /// The k values the object has, comma separated.
        available: String,
    },
    /// A placement id beyond the object's placements.
    #[error("object `{object}` has no placement {placement} (it has {count}, ids 0..{count})")]
    BadPlacement {
        /// The object.
        object: String,
        /// The id asked for.
        placement: u32,
        /// How many placements the object has.
        count: usize,
    },
    /// A catalogue database opened as a regrasp database: it holds no graph, only its parts'
    /// shards, so the part must be named ([`super::GraphDb::open_part`], `query --object`).
    #[error("{path}: a catalogue database of {parts} parts, not a regrasp database: open a part's shard through it (GraphDb::open_part; `query` does so for --object)")]
    IsCatalogue {
        /// The catalogue file.
        path: PathBuf,
        /// How many parts it lists.
        parts: i64,
    },
    /// A catalogue database of another version.
    #[error("{path}: catalogue version {found}, this reader needs version {expected}; rebuild it with `make catalogue`")]
    CatalogueVersion {
        /// The catalogue file.
        path: PathBuf,
        /// The version stored in `meta.catalogue_version`.
        found: String,
        /// The version this reader understands.
        expected: u32,
    },
    /// The catalogue does not list the part.
    #[error("{catalogue}: no part named `{part}` in the catalogue ({count} parts, e.g. {some})")]
    UnknownPart {
        /// The catalogue file.
        catalogue: PathBuf,
        /// The part asked for.
        part: String,
        /// How many parts it lists.
        count: usize,
        /// A few of its names (the nearest first), comma separated.
        some: String,
    },
    /// The part is in the catalogue, but its build failed: it has no shard.
    #[error("{catalogue}: part `{part}` failed in its {} stage (exit code {}), so it has no graph: {}", .failure.stage, .failure.exit_code, .failure.error)]
    FailedPart {
        /// The catalogue file.
        catalogue: PathBuf,
        /// The part.
        part: String,
        /// How it failed (boxed: the error stays small).
        failure: Box<PartFailure>,
    },
    /// The catalogue lists the part as built, but its shard file is missing.
    #[error("{catalogue}: part `{part}`: its shard {shard} is missing (rebuild the catalogue)")]
    ShardMissing {
        /// The catalogue file.
        catalogue: PathBuf,
        /// The part.
        part: String,
        /// The shard file expected.
        shard: PathBuf,
    },
}

/// How a catalogue's part failed ([`StoreError::FailedPart`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PartFailure {
    /// The stage that failed.
    pub stage: String,
    /// Its exit code, or "none" when it did not exit (killed, lost worker).
    pub exit_code: String,
    /// The last line of its error output.
    pub error: String,
}
