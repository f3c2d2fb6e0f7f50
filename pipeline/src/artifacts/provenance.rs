//! What an artifact was made from: its schema and version, the object's mesh hash, the stage's
//! parameters and the digests of the upstream artifacts it read.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;

/// The Parquet key-value metadata key holding the provenance JSON.
pub const PROVENANCE_KEY: &str = "regrasp.provenance";

/// The Parquet key-value metadata key holding the per-column checksums (JSON: column name to
/// the XXH3-128 hex of its values, see `Column::checksum`).
pub const CHECKSUMS_KEY: &str = "regrasp.checksums.xxh3";

/// The key under which earlier versions recorded SHA-256 column checksums: a file that has only
/// it was written by an earlier version, and its stage must run again.
pub const SHA256_CHECKSUMS_KEY: &str = "regrasp.checksums";

/// The recorded inputs of an artifact.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// The artifact's schema name (e.g. "grasps").
    pub schema: String,
    /// The schema version the file was written with.
    pub schema_version: u32,
    /// The object's name.
    pub object: String,
    /// SHA-256 of the object's mesh, in metres, as loaded and validated (hex).
    pub mesh_sha256: String,
    /// The stage's parameters, by name, as text.
    pub params: BTreeMap<String, String>,
    /// Digest of each upstream artifact read, by schema name.
    pub upstream: BTreeMap<String, String>,
}

impl Provenance {
    /// The canonical JSON (keys sorted by the BTreeMaps), as stored.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("provenance is plain data")
    }

    /// The digest that downstream artifacts record for this one.
    pub fn digest(&self) -> String {
        sha256_hex(self.to_json().as_bytes())
    }
}

/// The SHA-256 of `bytes` as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let d = Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}
