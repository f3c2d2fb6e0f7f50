//! Column tables written to and read from Parquet against a declared schema, atomically.

use super::provenance::{Provenance, CHECKSUMS_KEY, PROVENANCE_KEY, SHA256_CHECKSUMS_KEY};
use super::strings::Strings;
use arrow_array::types::Int32Type;
use arrow_array::{
    Array, ArrayRef, BooleanArray, DictionaryArray, Float64Array, Int32Array, RecordBatch,
    StringArray, UInt32Array,
};
use arrow_schema::{DataType, Field};
use parquet::arrow::arrow_reader::{
    ArrowReaderMetadata, ArrowReaderOptions, ParquetRecordBatchReaderBuilder,
};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;
use regrasp_query::math::{pose_from_parts, pose_to_parts, Pose};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Text as read: keys into a dictionary of strings.
fn dictionary_of_text() -> DataType {
    DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8))
}

/// The type of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// Unsigned 32-bit integer (ids, counts).
    U32,
    /// Signed 32-bit integer.
    I32,
    /// 64-bit float.
    F64,
    /// Boolean.
    Bool,
    /// UTF-8 text.
    Utf8,
}

impl ColumnKind {
    fn data_type(self) -> DataType {
        match self {
            ColumnKind::U32 => DataType::UInt32,
            ColumnKind::I32 => DataType::Int32,
            ColumnKind::F64 => DataType::Float64,
            ColumnKind::Bool => DataType::Boolean,
            ColumnKind::Utf8 => DataType::Utf8,
        }
    }

    /// The Arrow type a column of this kind is read as: text keeps the Parquet dictionary (the
    /// writer dictionary-codes text), so reading it allocates nothing per row.
    fn read_type(self) -> DataType {
        match self {
            ColumnKind::Utf8 => dictionary_of_text(),
            other => other.data_type(),
        }
    }

    /// The name used in the documentation.
    pub fn name(self) -> &'static str {
        match self {
            ColumnKind::U32 => "u32",
            ColumnKind::I32 => "i32",
            ColumnKind::F64 => "f64",
            ColumnKind::Bool => "bool",
            ColumnKind::Utf8 => "string",
        }
    }
}

/// One column of a schema: name, type, unit and a sentence of documentation.
#[derive(Clone, Copy, Debug)]
pub struct ColumnSpec {
    /// The column's name.
    pub name: &'static str,
    /// Its type.
    pub kind: ColumnKind,
    /// Its unit ("" when none).
    pub unit: &'static str,
    /// What it holds.
    pub doc: &'static str,
}

/// An artifact's schema: a name, a version (bumped on any change), and its columns in order.
#[derive(Clone, Copy, Debug)]
pub struct Schema {
    /// The artifact's name, also its file stem (`<name>.parquet`).
    pub name: &'static str,
    /// Version, recorded in every file.
    pub version: u32,
    /// The columns.
    pub columns: &'static [ColumnSpec],
}

impl Schema {
    /// The file name of the artifact.
    pub fn file_name(&self) -> String {
        format!("{}.parquet", self.name)
    }
}

/// The data of one column.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// u32 values.
    U32(Vec<u32>),
    /// i32 values.
    I32(Vec<i32>),
    /// f64 values.
    F64(Vec<f64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// Text, dictionary-coded.
    Utf8(Strings),
}

impl Column {
    fn len(&self) -> usize {
        match self {
            Column::U32(v) => v.len(),
            Column::I32(v) => v.len(),
            Column::F64(v) => v.len(),
            Column::Bool(v) => v.len(),
            Column::Utf8(v) => v.len(),
        }
    }

    fn kind(&self) -> ColumnKind {
        match self {
            Column::U32(_) => ColumnKind::U32,
            Column::I32(_) => ColumnKind::I32,
            Column::F64(_) => ColumnKind::F64,
            Column::Bool(_) => ColumnKind::Bool,
            Column::Utf8(_) => ColumnKind::Utf8,
        }
    }

    /// XXH3-128 (hex) of the column's values in a canonical byte form (little-endian numbers, one
    /// byte per boolean, each string's length as u64 then its bytes), as recorded per column in
    /// every artifact and checked on read. A check against damage, not an authentication: XXH3
    /// hashes the reach rows several times faster than SHA-256 did (`docs/architecture.md`).
    pub fn checksum(&self) -> String {
        let mut h = twox_hash::XxHash3_128::new();
        let mut buf: Vec<u8> = Vec::with_capacity(1 << 16);
        // Values in batches of a few thousand: one hash update per 64 kB (numbers on a
        // big-endian machine).
        #[cfg(not(target_endian = "little"))]
        fn feed<T>(
            h: &mut twox_hash::XxHash3_128,
            buf: &mut Vec<u8>,
            values: &[T],
            bytes: impl Fn(&T, &mut Vec<u8>),
        ) {
            for batch in values.chunks(4096) {
                buf.clear();
                batch.iter().for_each(|x| bytes(x, buf));
                h.write(buf);
            }
        }
        // Numbers hash as their little-endian bytes: on a little-endian machine those are the
        // column's memory, hashed in place (XXH3 gives the same digest however the bytes are
        // split into updates).
        #[cfg(target_endian = "little")]
        fn numbers<T: bytemuck::Pod>(
            h: &mut twox_hash::XxHash3_128,
            _: &mut Vec<u8>,
            values: &[T],
            _: impl Fn(&T, &mut Vec<u8>),
        ) {
            h.write(bytemuck::cast_slice(values));
        }
        #[cfg(not(target_endian = "little"))]
        fn numbers<T>(
            h: &mut twox_hash::XxHash3_128,
            buf: &mut Vec<u8>,
            values: &[T],
            bytes: impl Fn(&T, &mut Vec<u8>),
        ) {
            feed(h, buf, values, bytes)
        }
        match self {
            Column::U32(v) => numbers(&mut h, &mut buf, v, |x, b| {
                b.extend_from_slice(&x.to_le_bytes())
            }),
            Column::I32(v) => numbers(&mut h, &mut buf, v, |x, b| {
                b.extend_from_slice(&x.to_le_bytes())
            }),
            Column::F64(v) => numbers(&mut h, &mut buf, v, |x, b| {
                b.extend_from_slice(&x.to_bits().to_le_bytes())
            }),
            // A bool is one byte, 0 or 1: the canonical bytes are the column's memory.
            Column::Bool(v) => h.write(bytemuck::cast_slice::<bool, u8>(v)),
            Column::Utf8(v) => {
                // Each distinct value's canonical bytes, repeated to fill a block of at least
                // 4 kB: a run of rows of one value (a reason over a run of grasps) is copied
                // from its block a piece at a time instead of row by row.
                let blocks: Vec<(usize, Vec<u8>)> = v
                    .values()
                    .iter()
                    .map(|x| {
                        let one = [&(x.len() as u64).to_le_bytes()[..], x.as_bytes()].concat();
                        let times = 4096usize.div_ceil(one.len());
                        (one.len(), one.repeat(times))
                    })
                    .collect();
                let keys = v.keys();
                let mut r = 0;
                while r < keys.len() {
                    let k = keys[r];
                    let run = keys[r..].iter().take_while(|&&x| x == k).count();
                    let (len, block) = &blocks[k as usize];
                    let mut bytes = run * len;
                    while bytes > 0 {
                        let piece = bytes.min(block.len());
                        buf.extend_from_slice(&block[..piece]);
                        bytes -= piece;
                        if buf.len() >= 1 << 16 {
                            h.write(&buf);
                            buf.clear();
                        }
                    }
                    r += run;
                }
                h.write(&buf);
            }
        }
        format!("{:032x}", h.finish_128())
    }

    fn to_arrow(&self) -> ArrayRef {
        match self {
            Column::U32(v) => Arc::new(UInt32Array::from(v.clone())),
            Column::I32(v) => Arc::new(Int32Array::from(v.clone())),
            Column::F64(v) => Arc::new(Float64Array::from(v.clone())),
            Column::Bool(v) => Arc::new(BooleanArray::from(v.clone())),
            // The rows' texts, without one allocation per row.
            Column::Utf8(v) => Arc::new(StringArray::from_iter_values(v.iter())),
        }
    }
}

/// A table of named columns of equal length, in schema order.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file it was read from (empty for a table built in memory).
    pub path: PathBuf,
    /// (name, data) in schema order.
    pub columns: Vec<(&'static str, Column)>,
}

/// An error reading or writing an artifact; every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum ArtifactError {
    /// File system error.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Parquet or Arrow error.
    #[error("{path}: not a readable Parquet artifact: {message}")]
    Parquet {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// A column is missing, of the wrong type, or has nulls.
    #[error("{path}: column `{column}`: {problem}")]
    Column {
        /// The file.
        path: PathBuf,
        /// The column.
        column: String,
        /// What is wrong.
        problem: String,
    },
    /// A row holds a bad value.
    #[error("{path}: row {row}, column `{column}`: {problem}")]
    Row {
        /// The file.
        path: PathBuf,
        /// The row (0-based).
        row: usize,
        /// The column.
        column: String,
        /// What is wrong.
        problem: String,
    },
    /// A column's data does not match the checksum recorded when the file was written: the file
    /// was damaged after writing (a flipped bit on disk, a bad copy).
    #[error(
        "{path}: column `{column}` is corrupt: its data has checksum {found}, the file recorded {recorded} when it \
         was written; rerun the stage that writes it (make {stage})"
    )]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// The stage that writes it.
        stage: String,
        /// The column.
        column: String,
        /// The recorded checksum (shortened).
        recorded: String,
        /// The checksum of the data read (shortened).
        found: String,
    },
    /// The file's recorded provenance does not match what the reader expects.
    #[error("{path}: stale or mismatched artifact: {problem}; rerun the stage that writes it (make {stage})")]
    Stale {
        /// The file.
        path: PathBuf,
        /// The stage that writes it.
        stage: String,
        /// What differs.
        problem: String,
    },
}

impl Table {
    /// Builds a table, checking it against `schema` (names, order, types, equal lengths).
    ///
    /// A mismatch is a programming error in a stage, so it panics with the details.
    pub fn new(schema: &Schema, columns: Vec<Column>) -> Table {
        assert_eq!(
            columns.len(),
            schema.columns.len(),
            "{}: column count",
            schema.name
        );
        let n = columns.first().map_or(0, Column::len);
        let columns = schema
            .columns
            .iter()
            .zip(columns)
            .map(|(spec, c)| {
                assert_eq!(spec.kind, c.kind(), "{}.{}: type", schema.name, spec.name);
                assert_eq!(c.len(), n, "{}.{}: length", schema.name, spec.name);
                (spec.name, c)
            })
            .collect();
        Table {
            path: PathBuf::new(),
            columns,
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    fn get(&self, name: &str) -> Result<&Column, ArtifactError> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, c)| c)
            .ok_or_else(|| ArtifactError::Column {
                path: self.path.clone(),
                column: name.to_string(),
                problem: "missing".into(),
            })
    }

    fn wrong(&self, name: &str, want: &str) -> ArtifactError {
        ArtifactError::Column {
            path: self.path.clone(),
            column: name.into(),
            problem: format!("expected {want}"),
        }
    }

    typed_columns! {
        /// The u32 column `name`.
        u32: U32, u32, "u32";
        /// The i32 column `name`.
        i32: I32, i32, "i32";
        /// The f64 column `name`.
        f64: F64, f64, "f64";
        /// The bool column `name`.
        bool: Bool, bool, "bool";
    }

    /// The text column `name`.
    pub fn utf8(&self, name: &str) -> Result<&Strings, ArtifactError> {
        match self.get(name)? {
            Column::Utf8(v) => Ok(v),
            _ => Err(self.wrong(name, "string")),
        }
    }

    /// Moves the column `name` out of the table (leaving it empty there) without copying it; a
    /// reader takes the columns it keeps once it has checked them.
    pub fn take(&mut self, name: &str) -> Result<Column, ArtifactError> {
        let (_, c) = self
            .columns
            .iter_mut()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| ArtifactError::Column {
                path: self.path.clone(),
                column: name.to_string(),
                problem: "missing".into(),
            })?;
        let kind = c.kind();
        Ok(std::mem::replace(c, empty(kind, 0)))
    }

    /// Refuses row `row` of `column` when its id `value` is not below `count`, saying there are
    /// `count` `what`.
    pub fn id_below(
        &self,
        row: usize,
        column: &str,
        value: u32,
        count: usize,
        what: &str,
    ) -> Result<(), ArtifactError> {
        if value as usize >= count {
            return Err(self.row_error(
                row,
                column,
                format!("{value} but there are {count} {what}"),
            ));
        }
        Ok(())
    }

    /// The pose columns `px` .. `qz` (see [`pose_columns`]).
    pub fn poses(&self) -> Result<PoseColumns<'_>, ArtifactError> {
        let c = |n: &str| self.f64(n);
        Ok(PoseColumns {
            table: self,
            p: [c("px")?, c("py")?, c("pz")?],
            q: [c("qw")?, c("qx")?, c("qy")?, c("qz")?],
        })
    }

    /// An error about `row` of column `column`, naming this table's file.
    pub fn row_error(&self, row: usize, column: &str, problem: impl Into<String>) -> ArtifactError {
        ArtifactError::Row {
            path: self.path.clone(),
            row,
            column: column.into(),
            problem: problem.into(),
        }
    }
}

/// Generates the typed column getters of [`Table`]: `name: Variant, element type, "kind"`.
macro_rules! typed_columns {
    ($( #[doc = $doc:literal] $name:ident: $variant:ident, $ty:ty, $kind:literal; )*) => {
        $(
            #[doc = $doc]
            pub fn $name(&self, name: &str) -> Result<&[$ty], ArtifactError> {
                match self.get(name)? {
                    Column::$variant(v) => Ok(v),
                    _ => Err(self.wrong(name, $kind)),
                }
            }
        )*
    };
}
use typed_columns;

/// The seven columns of a pose, `px`, `py`, `pz` (position, m) and `qw`, `qx`, `qy`, `qz` (unit
/// quaternion, w >= 0), in that order, of `poses`.
pub fn pose_columns<'a>(poses: impl Iterator<Item = &'a Pose>) -> Vec<Column> {
    let parts: Vec<_> = poses.map(pose_to_parts).collect();
    let p = |i: usize| Column::F64(parts.iter().map(|(p, _)| p[i]).collect());
    let q = |i: usize| Column::F64(parts.iter().map(|(_, q)| q[i]).collect());
    vec![p(0), p(1), p(2), q(0), q(1), q(2), q(3)]
}

/// A table's pose columns, read ([`Table::poses`]).
pub struct PoseColumns<'t> {
    table: &'t Table,
    p: [&'t [f64]; 3],
    q: [&'t [f64]; 4],
}

impl PoseColumns<'_> {
    /// The pose of row `r`; a non-finite one or one whose quaternion is not unit is an error
    /// naming the row.
    pub fn pose(&self, r: usize) -> Result<Pose, ArtifactError> {
        let (p, q) = (&self.p, &self.q);
        pose_from_parts(
            [p[0][r], p[1][r], p[2][r]],
            [q[0][r], q[1][r], q[2][r], q[3][r]],
        )
        .ok_or_else(|| {
            self.table.row_error(
                r,
                "qw",
                "the pose is not finite or its quaternion is not unit",
            )
        })
    }
}

/// The writer's settings: Snappy pages, and an encoding chosen per column by its kind. Integer
/// columns (ids, samples, counts) are delta-encoded without a dictionary: the artifacts' rows are
/// sorted by their ids, so the deltas are small and a dictionary of thousands of grasp ids would
/// cost more than it saves (measured on `reach.parquet` of el: its `grasp_id` column takes 0.63 MB
/// delta-encoded against 2.1 MB with the dictionary). Text, floats and booleans keep the default
/// dictionary with run-length indices: their few distinct values (reasons, yaw samples) repeat.
fn writer_properties(schema: &Schema) -> WriterProperties {
    let mut props = WriterProperties::builder().set_compression(Compression::SNAPPY);
    for c in schema.columns {
        if matches!(c.kind, ColumnKind::U32 | ColumnKind::I32) {
            let path = ColumnPath::from(c.name);
            props = props
                .set_column_dictionary_enabled(path.clone(), false)
                .set_column_encoding(path, Encoding::DELTA_BINARY_PACKED);
        }
    }
    props.build()
}

/// Writes `table` with `provenance` to `path` atomically: a temporary file in the same folder,
/// then a rename, so a reader never sees a half-written file and a failure loses nothing.
pub fn write_artifact(
    path: &Path,
    schema: &Schema,
    table: &Table,
    provenance: &Provenance,
) -> Result<(), ArtifactError> {
    let io = |source| ArtifactError::Io {
        path: path.to_path_buf(),
        source,
    };
    let pq = |e: &dyn std::fmt::Display| ArtifactError::Parquet {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    let fields: Vec<Field> = schema
        .columns
        .iter()
        .map(|c| Field::new(c.name, c.kind.data_type(), false))
        .collect();
    let arrow_schema = Arc::new(arrow_schema::Schema::new(fields));
    let tmp = temp_file_for(path).map_err(io)?;
    // The data are encoded while the per-column checksums (of the same data) are computed; the
    // footer's key-value metadata is written at `close`, in the order appended.
    let encode = || -> Result<ArrowWriter<std::fs::File>, ArtifactError> {
        let arrays: Vec<ArrayRef> = table.columns.iter().map(|(_, c)| c.to_arrow()).collect();
        let batch = RecordBatch::try_new(arrow_schema.clone(), arrays).map_err(|e| pq(&e))?;
        let props = writer_properties(schema);
        let mut writer = ArrowWriter::try_new(
            tmp.as_file().try_clone().map_err(io)?,
            arrow_schema.clone(),
            Some(props),
        )
        .map_err(|e| pq(&e))?;
        writer.append_key_value_metadata(KeyValue::new(
            PROVENANCE_KEY.to_string(),
            provenance.to_json(),
        ));
        writer.write(&batch).map_err(|e| pq(&e))?;
        Ok(writer)
    };
    // Per-column checksums of the data, verified by every reader (Parquet's own page CRCs are
    // verified by the parquet crate's `crc` feature but never written by its writer).
    let checksums = || -> std::collections::BTreeMap<&str, String> {
        use rayon::prelude::*;
        table
            .columns
            .par_iter()
            .map(|(n, c)| (*n, c.checksum()))
            .collect()
    };
    let (writer, sums) = rayon::join(encode, checksums);
    let mut writer = writer?;
    writer.append_key_value_metadata(KeyValue::new(
        CHECKSUMS_KEY.to_string(),
        serde_json::to_string(&sums).expect("plain data"),
    ));
    writer.close().map_err(|e| pq(&e))?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// The prefix of the temporary file names the atomic writers use for `path`:
/// `.<file name>.tmp` (followed by six random characters), in the destination folder.
pub fn temp_prefix(path: &Path) -> String {
    format!(
        ".{}.tmp",
        path.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    )
}

/// Creates the temporary file of an atomic write of `path`: in the same folder, named
/// `.<file name>.tmpXXXXXX`, with mode 0644 subject to the umask (tempfile's default, 0600, would
/// leave every artifact unreadable to the cell's other users).
pub fn temp_file_for(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    use std::os::unix::fs::PermissionsExt;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    tempfile::Builder::new()
        .prefix(&temp_prefix(path))
        .rand_bytes(6)
        .permissions(std::fs::Permissions::from_mode(0o644))
        .tempfile_in(dir)
}

/// Writes `bytes` to `path` atomically: the parent folders are created, the bytes go to a
/// temporary file beside it ([`temp_file_for`]), are synced, and the file is renamed into place,
/// so a reader never sees half a file and a failed write leaves the old file as it was.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let mut tmp = temp_file_for(path)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Removes the temporary files that interrupted atomic writes of `paths` left behind (a killed
/// stage cannot remove its own): in each file's folder, only the names that start with
/// [`temp_prefix`] of that file. Returns the files removed. Stages call it before writing, so
/// do not run two instances of one stage on the same data folder at once.
pub fn remove_stale_temps(paths: &[PathBuf]) -> Result<Vec<PathBuf>, ArtifactError> {
    let mut removed = Vec::new();
    for path in paths {
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let prefix = temp_prefix(path);
        let entries = match std::fs::read_dir(dir) {
            Ok(e) => e,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(source) => {
                return Err(ArtifactError::Io {
                    path: dir.to_path_buf(),
                    source,
                })
            }
        };
        for entry in entries {
            let entry = entry.map_err(|source| ArtifactError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
            let name = entry.file_name();
            let is_temp = name
                .to_str()
                .is_some_and(|n| n.starts_with(&prefix) && n.len() > prefix.len());
            if is_temp && entry.file_type().is_ok_and(|t| t.is_file()) {
                std::fs::remove_file(entry.path()).map_err(|source| ArtifactError::Io {
                    path: entry.path(),
                    source,
                })?;
                removed.push(entry.path());
            }
        }
    }
    Ok(removed)
}

/// Reads the artifact at `path`, checking its columns against `schema` by name and its recorded
/// schema name and version; returns the table and the provenance.
pub fn read_artifact(path: &Path, schema: &Schema) -> Result<(Table, Provenance), ArtifactError> {
    read_artifact_columns(path, schema, None)
}

/// The provenance of the artifact at `path`, its schema name and version checked, without
/// decoding any of its columns (a stage that needs only to know what an upstream artifact was
/// made from).
pub fn read_provenance(path: &Path, schema: &Schema) -> Result<((), Provenance), ArtifactError> {
    read_artifact_columns(path, schema, Some(&[])).map(|(_, p)| ((), p))
}

/// As [`read_artifact`], reading only the named columns of the schema (all when `None`): the
/// others are not decoded, and are absent from the table.
pub fn read_artifact_columns(
    path: &Path,
    schema: &Schema,
    only: Option<&[&str]>,
) -> Result<(Table, Provenance), ArtifactError> {
    // The parquet crate panics on some damaged pages (a corrupted page header: "Decoder for dict
    // should have been set"); a damaged file is an error naming it, not a crash, and its panic
    // message is not printed (the panic hook is told, per thread, that this read expects it).
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_PARQUET_READ.with(|q| q.get()) {
                previous(info)
            }
        }));
    });
    let was = IN_PARQUET_READ.with(|q| q.replace(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        read_columns(path, schema, only)
    }));
    IN_PARQUET_READ.with(|q| q.set(was));
    result.unwrap_or_else(|p| {
        let what = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned());
        Err(ArtifactError::Parquet {
            path: path.to_path_buf(),
            message: format!(
                "the file is damaged (the Parquet reader failed: {})",
                what.unwrap_or_default()
            ),
        })
    })
}

thread_local! {
    /// Set while this thread decodes an artifact: a panic then is the parquet crate's on damaged
    /// data, turned into an error by [`read_artifact_columns`], so the hook stays quiet.
    static IN_PARQUET_READ: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn read_columns(
    path: &Path,
    schema: &Schema,
    only: Option<&[&str]>,
) -> Result<(Table, Provenance), ArtifactError> {
    let pq = |e: &dyn std::fmt::Display| ArtifactError::Parquet {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let file = std::fs::File::open(path).map_err(|source| ArtifactError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let metadata =
        ArrowReaderMetadata::load(&file, ArrowReaderOptions::new()).map_err(|e| pq(&e))?;
    // Text columns read as dictionaries (the fields of another type keep theirs, and are
    // refused below by name).
    let fields: Vec<Field> = metadata
        .schema()
        .fields()
        .iter()
        .map(|f| match f.data_type() {
            DataType::Utf8 => f.as_ref().clone().with_data_type(dictionary_of_text()),
            _ => f.as_ref().clone(),
        })
        .collect();
    let options =
        ArrowReaderOptions::new().with_schema(Arc::new(arrow_schema::Schema::new(fields)));
    let metadata =
        ArrowReaderMetadata::try_new(metadata.metadata().clone(), options).map_err(|e| pq(&e))?;
    let builder = ParquetRecordBatchReaderBuilder::new_with_metadata(file, metadata);
    let stale = |problem: String| ArtifactError::Stale {
        path: path.to_path_buf(),
        stage: schema.name.into(),
        problem,
    };
    let value_of = |key: &str| {
        builder
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .and_then(|kv| {
                kv.iter()
                    .find(|k| k.key == key)
                    .and_then(|k| k.value.clone())
            })
    };
    let json = value_of(PROVENANCE_KEY).ok_or_else(|| stale("it records no provenance".into()))?;
    let provenance: Provenance = serde_json::from_str(&json)
        .map_err(|e| stale(format!("its provenance is unreadable ({e})")))?;
    let sums: std::collections::BTreeMap<String, String> = value_of(CHECKSUMS_KEY)
        .ok_or_else(|| {
            stale(match value_of(SHA256_CHECKSUMS_KEY) {
                Some(_) => "its column checksums are SHA-256 ones of an earlier version".into(),
                None => "it records no column checksums (written before they were recorded)".into(),
            })
        })
        .and_then(|j| {
            serde_json::from_str(&j)
                .map_err(|e| stale(format!("its column checksums are unreadable ({e})")))
        })?;
    if provenance.schema != schema.name || provenance.schema_version != schema.version {
        return Err(stale(format!(
            "it is a `{}` artifact of schema version {}, expected `{}` version {}",
            provenance.schema, provenance.schema_version, schema.name, schema.version
        )));
    }
    let wanted = |name: &str| only.is_none_or(|o| o.contains(&name));
    let builder = match only {
        None => builder,
        Some(names) => {
            let present: Vec<&str> = names
                .iter()
                .copied()
                .filter(|n| builder.schema().fields().iter().any(|f| f.name() == n))
                .collect();
            let mask = parquet::arrow::ProjectionMask::columns(builder.parquet_schema(), present);
            builder.with_projection(mask)
        }
    };
    // Batches of 64 k rows instead of the reader's 1 k: fewer per-batch look-ups, type checks
    // and dictionary set-ups over the reach rows' millions.
    let reader = builder
        .with_batch_size(1 << 16)
        .build()
        .map_err(|e| pq(&e))?;
    let mut batches = Vec::new();
    for b in reader {
        batches.push(b.map_err(|e| pq(&e))?);
    }
    // Each column allocated once at its full length (appending batch by batch to a growing
    // vector copied every column again on each doubling).
    let rows = batches.iter().map(|b| b.num_rows()).sum();
    let mut columns = Vec::with_capacity(schema.columns.len());
    for spec in schema.columns.iter().filter(|c| wanted(c.name)) {
        let col_err = |problem: String| ArtifactError::Column {
            path: path.to_path_buf(),
            column: spec.name.into(),
            problem,
        };
        let mut data = empty(spec.kind, rows);
        for batch in &batches {
            let array = batch
                .column_by_name(spec.name)
                .ok_or_else(|| col_err("missing".into()))?;
            if array.data_type() != &spec.kind.read_type() {
                return Err(col_err(format!(
                    "type {} instead of {}",
                    array.data_type(),
                    spec.kind.name()
                )));
            }
            if array.null_count() > 0 {
                return Err(col_err(format!("{} null value(s)", array.null_count())));
            }
            append(&mut data, array.as_ref());
        }
        let recorded = sums
            .get(spec.name)
            .ok_or_else(|| stale(format!("it records no checksum for column `{}`", spec.name)))?;
        let found = data.checksum();
        if &found != recorded {
            return Err(ArtifactError::Corrupt {
                path: path.to_path_buf(),
                stage: schema.name.into(),
                column: spec.name.into(),
                recorded: recorded[..recorded.len().min(12)].to_string(),
                found: found[..12].to_string(),
            });
        }
        columns.push((spec.name, data));
    }
    Ok((
        Table {
            path: path.to_path_buf(),
            columns,
        },
        provenance,
    ))
}

/// An empty column of `kind` with room for `rows` values.
fn empty(kind: ColumnKind, rows: usize) -> Column {
    match kind {
        ColumnKind::U32 => Column::U32(Vec::with_capacity(rows)),
        ColumnKind::I32 => Column::I32(Vec::with_capacity(rows)),
        ColumnKind::F64 => Column::F64(Vec::with_capacity(rows)),
        ColumnKind::Bool => Column::Bool(Vec::with_capacity(rows)),
        ColumnKind::Utf8 => Column::Utf8(Strings::with_capacity(rows)),
    }
}

fn append(data: &mut Column, array: &dyn Array) {
    let any = array.as_any();
    match data {
        Column::U32(v) => v.extend_from_slice(
            any.downcast_ref::<UInt32Array>()
                .expect("type checked")
                .values(),
        ),
        Column::I32(v) => v.extend_from_slice(
            any.downcast_ref::<Int32Array>()
                .expect("type checked")
                .values(),
        ),
        Column::F64(v) => v.extend_from_slice(
            any.downcast_ref::<Float64Array>()
                .expect("type checked")
                .values(),
        ),
        // No nulls (refused before): the value bits alone.
        Column::Bool(v) => v.extend(
            any.downcast_ref::<BooleanArray>()
                .expect("type checked")
                .values()
                .iter(),
        ),
        Column::Utf8(v) => {
            let dict = any
                .downcast_ref::<DictionaryArray<Int32Type>>()
                .expect("type checked");
            let values = dict
                .values()
                .as_any()
                .downcast_ref::<StringArray>()
                .expect("type checked");
            v.extend_dictionary(values.iter().map(|s| s.unwrap_or("")), dict.keys().values());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    const SCHEMA: Schema = Schema {
        name: "demo",
        version: 3,
        columns: &[
            ColumnSpec {
                name: "id",
                kind: ColumnKind::U32,
                unit: "",
                doc: "id",
            },
            ColumnSpec {
                name: "x",
                kind: ColumnKind::F64,
                unit: "m",
                doc: "x",
            },
            ColumnSpec {
                name: "ok",
                kind: ColumnKind::Bool,
                unit: "",
                doc: "ok",
            },
            ColumnSpec {
                name: "why",
                kind: ColumnKind::Utf8,
                unit: "",
                doc: "why",
            },
        ],
    };

    fn provenance() -> Provenance {
        Provenance {
            schema: "demo".into(),
            schema_version: 3,
            object: "box".into(),
            mesh_sha256: "ab".into(),
            params: BTreeMap::from([("mu".to_string(), "0.5".to_string())]),
            upstream: BTreeMap::new(),
        }
    }

    fn table() -> Table {
        Table::new(
            &SCHEMA,
            vec![
                Column::U32(vec![0, 1, 2]),
                Column::F64(vec![0.5, -1.25, 1e-9]),
                Column::Bool(vec![true, false, true]),
                Column::Utf8(["", "unreachable", "é"].into_iter().collect()),
            ],
        )
    }

    #[test]
    fn round_trip_preserves_rows_and_provenance_and_bytes_are_stable() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        write_artifact(&path, &SCHEMA, &table(), &provenance()).unwrap();
        let first = std::fs::read(&path).unwrap();
        let (back, prov) = read_artifact(&path, &SCHEMA).unwrap();
        assert_eq!(back.columns, table().columns);
        assert_eq!(prov, provenance());
        write_artifact(&path, &SCHEMA, &table(), &provenance()).unwrap();
        assert_eq!(
            first,
            std::fs::read(&path).unwrap(),
            "same table, same bytes"
        );
    }

    #[test]
    fn another_schema_version_is_refused_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        let mut old = provenance();
        old.schema_version = 2;
        write_artifact(&path, &SCHEMA, &table(), &old).unwrap();
        let err = read_artifact(&path, &SCHEMA).unwrap_err().to_string();
        assert!(
            err.contains("demo.parquet") && err.contains("version 2"),
            "{err}"
        );
    }

    /// A number column's checksum is XXH3-128 of its values' little-endian bytes, row after row
    /// (the definition in docs/artifacts.md), computed here one value at a time.
    #[test]
    fn number_checksums_are_xxh3_of_the_little_endian_rows() {
        let mut rng = regrasp_query::rng::SplitMix64::new(3);
        for n in [0usize, 1, 7, 4095, 4096, 4097, 100_000] {
            let u: Vec<u32> = (0..n).map(|_| rng.next_u64() as u32).collect();
            let i: Vec<i32> = u.iter().map(|&x| x as i32).collect();
            let f: Vec<f64> = (0..n).map(|_| rng.next_f64() * 1e3 - 5e2).collect();
            let one_by_one = |bytes: &mut dyn Iterator<Item = Vec<u8>>| {
                let mut h = twox_hash::XxHash3_128::new();
                bytes.for_each(|b| h.write(&b));
                format!("{:032x}", h.finish_128())
            };
            let want_u = one_by_one(&mut u.iter().map(|x| x.to_le_bytes().to_vec()));
            let want_i = one_by_one(&mut i.iter().map(|x| x.to_le_bytes().to_vec()));
            let want_f = one_by_one(&mut f.iter().map(|x| x.to_bits().to_le_bytes().to_vec()));
            assert_eq!(Column::U32(u).checksum(), want_u, "{n} rows");
            assert_eq!(Column::I32(i).checksum(), want_i, "{n} rows");
            assert_eq!(Column::F64(f).checksum(), want_f, "{n} rows");
        }
    }

    /// A boolean column hashes one byte per row, a text column each row's length (u64) then its
    /// bytes; computed here one row at a time, over runs of one value shorter and longer than
    /// the blocks the checksum copies runs from (the empty text included).
    #[test]
    fn bool_and_text_checksums_are_xxh3_of_their_canonical_rows() {
        let mut rng = regrasp_query::rng::SplitMix64::new(8);
        let texts = [
            "",
            "grasp: joint limits",
            "approach: collision forearm-table",
            "x",
        ];
        for case in 0..40 {
            let (mut rows, mut flags) = (Vec::new(), Vec::new());
            while rows.len() < 30_000 {
                let run = match case % 4 {
                    0 => 1,
                    1 => 1 + (rng.next_u64() % 20) as usize,
                    _ => 1 + (rng.next_u64() % 3_000) as usize,
                };
                let t = texts[(rng.next_u64() % texts.len() as u64) as usize];
                rows.extend(std::iter::repeat_n(t, run));
                flags.extend(std::iter::repeat_n(t.is_empty(), run));
            }
            let mut h = twox_hash::XxHash3_128::new();
            for t in &rows {
                h.write(&(t.len() as u64).to_le_bytes());
                h.write(t.as_bytes());
            }
            let want_text = format!("{:032x}", h.finish_128());
            let mut h = twox_hash::XxHash3_128::new();
            flags.iter().for_each(|&b| h.write(&[b as u8]));
            let want_bool = format!("{:032x}", h.finish_128());
            let mut column = Strings::new();
            rows.iter().for_each(|t| column.push(t));
            assert_eq!(Column::Utf8(column).checksum(), want_text, "case {case}");
            assert_eq!(Column::Bool(flags).checksum(), want_bool, "case {case}");
        }
    }

    /// A file whose only checksums are an earlier version's SHA-256 ones is stale, and says so.
    #[test]
    fn a_file_with_the_earlier_sha256_checksums_is_refused_as_stale() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        let t = table();
        let fields: Vec<Field> = SCHEMA
            .columns
            .iter()
            .map(|c| Field::new(c.name, c.kind.data_type(), false))
            .collect();
        let arrow = Arc::new(arrow_schema::Schema::new(fields));
        let arrays: Vec<ArrayRef> = t.columns.iter().map(|(_, c)| c.to_arrow()).collect();
        let batch = RecordBatch::try_new(arrow.clone(), arrays).unwrap();
        let mut w =
            ArrowWriter::try_new(std::fs::File::create(&path).unwrap(), arrow, None).unwrap();
        w.append_key_value_metadata(KeyValue::new(
            PROVENANCE_KEY.to_string(),
            provenance().to_json(),
        ));
        w.append_key_value_metadata(KeyValue::new(
            SHA256_CHECKSUMS_KEY.to_string(),
            "{}".to_string(),
        ));
        w.write(&batch).unwrap();
        w.close().unwrap();
        let err = read_artifact(&path, &SCHEMA).unwrap_err();
        assert!(matches!(err, ArtifactError::Stale { .. }), "{err:?}");
        let text = err.to_string();
        assert!(
            text.contains("demo.parquet")
                && text.contains("SHA-256")
                && text.contains("earlier version"),
            "{text}"
        );
    }

    #[test]
    fn a_missing_column_is_named() {
        const FEWER: Schema = Schema {
            name: "demo",
            version: 3,
            columns: &[
                ColumnSpec {
                    name: "id",
                    kind: ColumnKind::U32,
                    unit: "",
                    doc: "id",
                },
                ColumnSpec {
                    name: "x",
                    kind: ColumnKind::F64,
                    unit: "m",
                    doc: "x",
                },
            ],
        };
        const MORE: Schema = Schema {
            name: "demo",
            version: 3,
            columns: &[
                ColumnSpec {
                    name: "id",
                    kind: ColumnKind::U32,
                    unit: "",
                    doc: "id",
                },
                ColumnSpec {
                    name: "yaw",
                    kind: ColumnKind::F64,
                    unit: "rad",
                    doc: "yaw",
                },
            ],
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        let t = Table::new(&FEWER, vec![Column::U32(vec![1]), Column::F64(vec![2.0])]);
        write_artifact(&path, &FEWER, &t, &provenance()).unwrap();
        let err = read_artifact(&path, &MORE).unwrap_err().to_string();
        assert!(err.contains("`yaw`") && err.contains("missing"), "{err}");
    }

    #[test]
    fn artifacts_are_readable_by_others_subject_to_the_umask() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        write_artifact(&path, &SCHEMA, &table(), &provenance()).unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        // The test harness runs with umask 022 or 002: group and others can read.
        assert_eq!(mode & 0o044, 0o044, "mode {mode:o}");
        assert_eq!(mode & 0o111, 0, "mode {mode:o}");
    }

    #[test]
    fn stale_temporary_files_of_the_artifact_are_removed_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        let stale = dir.path().join(".demo.parquet.tmpAb12Cd");
        let other = dir.path().join(".other.parquet.tmpAb12Cd");
        let user = dir.path().join("demo.parquet.tmp-notes");
        for f in [&stale, &other, &user] {
            std::fs::write(f, b"half written").unwrap();
        }
        write_artifact(&path, &SCHEMA, &table(), &provenance()).unwrap();
        let removed = remove_stale_temps(std::slice::from_ref(&path)).unwrap();
        assert_eq!(removed, vec![stale.clone()]);
        assert!(!stale.exists() && other.exists() && user.exists() && path.exists());
        // The writer's own temporary files match the pattern the cleanup removes.
        let tmp = temp_file_for(&path).unwrap();
        let name = tmp
            .path()
            .file_name()
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        assert!(
            name.starts_with(".demo.parquet.tmp") && name.len() == ".demo.parquet.tmp".len() + 6,
            "{name}"
        );
    }

    #[test]
    fn a_flipped_byte_in_a_data_page_is_refused_naming_the_file_never_read_as_other_values() {
        use std::f64::consts::FRAC_1_SQRT_2;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        let n = 1000u32;
        let t = Table::new(
            &SCHEMA,
            vec![
                Column::U32((0..n).collect()),
                Column::F64((0..n).map(|i| (i as f64 * FRAC_1_SQRT_2).sin()).collect()),
                Column::Bool((0..n).map(|i| i % 3 == 0).collect()),
                Column::Utf8((0..n).map(|i| format!("reason {}", i % 7)).collect()),
            ],
        );
        write_artifact(&path, &SCHEMA, &t, &provenance()).unwrap();
        let good = std::fs::read(&path).unwrap();
        // The column chunks lie between the leading "PAR1" and the footer.
        let footer =
            u32::from_le_bytes(good[good.len() - 8..good.len() - 4].try_into().unwrap()) as usize;
        let data_end = good.len() - 8 - footer;
        let (mut corrupt, mut other_error, mut same) = (0, 0, 0);
        for at in (4..data_end).step_by(5) {
            let mut bytes = good.clone();
            bytes[at] ^= 0x10;
            std::fs::write(&path, &bytes).unwrap();
            match read_artifact(&path, &SCHEMA) {
                Ok((back, _)) => {
                    // Only bytes that carry no value (page statistics) may change unnoticed.
                    assert_eq!(
                        back.columns, t.columns,
                        "byte {at} flipped: read as other values"
                    );
                    same += 1;
                }
                Err(e) => {
                    assert!(
                        e.to_string().starts_with(&path.display().to_string()),
                        "{e}"
                    );
                    if matches!(e, ArtifactError::Corrupt { .. }) {
                        corrupt += 1;
                    } else {
                        other_error += 1;
                    }
                }
            }
        }
        // Many flips decode to other values: the checksums catch them (without them, silent).
        assert!(
            corrupt > 20,
            "corrupt {corrupt}, other errors {other_error}, unchanged {same}"
        );
        std::fs::write(&path, &good).unwrap();
        assert!(read_artifact(&path, &SCHEMA).is_ok());
    }

    #[test]
    fn garbage_is_a_clear_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.parquet");
        std::fs::write(&path, b"not parquet at all").unwrap();
        let err = read_artifact(&path, &SCHEMA).unwrap_err().to_string();
        assert!(err.starts_with(&path.display().to_string()), "{err}");
    }
}
