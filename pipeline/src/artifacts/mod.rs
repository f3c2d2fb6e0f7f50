//! The Parquet artifacts of the stages: one schema value per artifact, shared by the writer, the
//! reader, the SQLite loader and the documentation (`docs/artifacts.md` is checked against it).
//!
//! Each file records its provenance (the stage's inputs) in the Parquet key-value metadata, so a
//! later stage refuses a stale or mismatched input instead of mixing it in silently.

pub mod clusters;
mod docs;
pub mod grasps;
pub mod placements;
mod provenance;
pub mod reach;
pub mod results;
mod strings;
mod table;

pub use docs::{reference_markdown, schema_markdown};
pub use provenance::{sha256_hex, Provenance, CHECKSUMS_KEY, PROVENANCE_KEY};
pub use strings::Strings;
pub use table::{
    pose_columns, read_artifact, read_artifact_columns, read_provenance, remove_stale_temps,
    temp_file_for, temp_prefix, write_artifact, write_bytes_atomic, ArtifactError, Column,
    ColumnKind, ColumnSpec, PoseColumns, Schema, Table,
};

use std::path::{Path, PathBuf};

/// Where the artifacts of `object` live under the data folder.
pub fn object_dir(data: &Path, object: &str) -> PathBuf {
    data.join(object)
}

/// Every artifact schema, in pipeline order.
pub const ALL_SCHEMAS: &[&Schema] = &[
    &grasps::GRASPS,
    &placements::PLACEMENTS,
    &placements::PLACEMENT_GRASPS,
    &clusters::CLUSTERS,
    &reach::REACH,
    &results::TRIALS,
];
