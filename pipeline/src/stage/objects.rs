//! Loading a manifest entry's mesh for a stage, with the hash that artifacts record.

use crate::artifacts::sha256_hex;
use crate::assets::ObjectEntry;
use crate::mesh::{load_mesh, Mesh, MeshError, Validated};

/// A manifest object with its validated mesh.
#[derive(Clone, Debug)]
pub struct LoadedObject {
    /// The manifest entry.
    pub entry: ObjectEntry,
    /// The mesh in metres, validated, with its mass properties.
    pub solid: Validated,
    /// SHA-256 of the mesh as loaded (see [`mesh_sha256`]).
    pub mesh_sha256: String,
}

/// Loads and validates the entry's mesh; warns on stderr when it had to be flipped outward.
pub fn load_object(entry: &ObjectEntry) -> Result<LoadedObject, MeshError> {
    let solid = load_mesh(&entry.mesh_path, entry.unit)?;
    if solid.flipped {
        eprintln!(
            "warning: {}: the mesh was inside out (negative volume); it has been flipped outward",
            entry.mesh_path.display()
        );
    }
    let mesh_sha256 = mesh_sha256(&solid.mesh);
    Ok(LoadedObject {
        entry: entry.clone(),
        solid,
        mesh_sha256,
    })
}

/// SHA-256 of a mesh's vertices (f64, little endian, metres) and triangles (u32), so the same solid
/// hashes the same whatever file format it came in, and any change of geometry or unit changes it.
pub fn mesh_sha256(mesh: &Mesh) -> String {
    let mut bytes = Vec::with_capacity(mesh.vertices.len() * 24 + mesh.triangles.len() * 12);
    for v in &mesh.vertices {
        for c in [v.x, v.y, v.z] {
            bytes.extend(c.to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        for i in t {
            bytes.extend(i.to_le_bytes());
        }
    }
    sha256_hex(&bytes)
}

/// Refuses an upstream artifact made from another mesh than the object's current one.
pub fn check_mesh(
    object: &LoadedObject,
    path: &std::path::Path,
    upstream: &crate::artifacts::Provenance,
) -> Result<(), crate::artifacts::ArtifactError> {
    if upstream.object != object.entry.name || upstream.mesh_sha256 != object.mesh_sha256 {
        return Err(crate::artifacts::ArtifactError::Stale {
            path: path.to_path_buf(),
            stage: stage_of(&upstream.schema).to_string(),
            problem: format!(
                "it was made from object `{}` with mesh {}, but `{}` now has mesh {}",
                upstream.object,
                &upstream.mesh_sha256[..upstream.mesh_sha256.len().min(12)],
                object.entry.name,
                &object.mesh_sha256[..12]
            ),
        });
    }
    Ok(())
}

/// The stage (make target) that writes the artifact of `schema`.
pub fn stage_of(schema: &str) -> &str {
    match schema {
        "placement_grasps" => "placements",
        "trials" => "experiment",
        s => s,
    }
}

/// Refuses an artifact made with other description files than the current cell's: `key` is the
/// digest recorded in its parameters (`cell_sha256`, `gripper_sha256`, see
/// [`regrasp_query::cell::CellDigests`]), `current` the digest of the files given now. The
/// message names both digests, the files and the stage to rerun.
pub fn check_cell(
    path: &std::path::Path,
    provenance: &crate::artifacts::Provenance,
    key: &str,
    current: &str,
    cell: &std::path::Path,
) -> Result<(), crate::artifacts::ArtifactError> {
    let what = if key == regrasp_query::cell::CellDigests::GRIPPER_KEY {
        "gripper file"
    } else {
        "cell (cell, robot and gripper files)"
    };
    match provenance.params.get(key) {
        Some(d) if d == current => Ok(()),
        found => Err(crate::artifacts::ArtifactError::Stale {
            path: path.to_path_buf(),
            stage: stage_of(&provenance.schema).to_string(),
            problem: format!(
                "it was made with a {what} of digest {} ({key}), but {} now gives digest {}",
                found.map_or("(none recorded)", |d| &d[..d.len().min(12)]),
                cell.display(),
                &current[..current.len().min(12)]
            ),
        }),
    }
}

/// Refuses an artifact that was not made from the upstream artifact `name` whose provenance digest
/// is `expected` (another run of that stage wrote it since).
pub fn check_upstream(
    path: &std::path::Path,
    provenance: &crate::artifacts::Provenance,
    name: &str,
    expected: &str,
) -> Result<(), crate::artifacts::ArtifactError> {
    match provenance.upstream.get(name) {
        Some(d) if d == expected => Ok(()),
        found => Err(crate::artifacts::ArtifactError::Stale {
            path: path.to_path_buf(),
            stage: stage_of(&provenance.schema).to_string(),
            problem: format!(
                "it was made from a {name} artifact with digest {}, but the current one has digest {}",
                found.map_or("(none)", |d| &d[..d.len().min(12)]),
                &expected[..expected.len().min(12)]
            ),
        }),
    }
}
