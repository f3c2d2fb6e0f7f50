//! Stage 1, assets: the object manifest, and the STL meshes of the paper's eight objects written
//! from their parametric sources (the paper's meshes are not public), and of the catalogue's
//! further parts (`assets/catalogue.toml`) the same way.
//!
//! [`Manifest`] lists every part; [`generate`] builds the mesh of an entry that has a
//! [`Shape`], checks it with [`crate::mesh::validate`] and writes it as binary STL in the entry's
//! unit. Entries without a shape are parts brought as meshes; the generator leaves them alone.
//! [`generated`] draws a catalogue of any size from the shapes with a seed (`assets --generate`).

pub mod generated;
pub mod manifest;
pub mod shapes;
pub mod stl;
#[cfg(test)]
mod tests;

pub use manifest::{Manifest, ManifestError, ObjectEntry};
pub use shapes::{Shape, ShapeError};

use crate::mesh::{validate, MeshDefect};
use regrasp_query::math::{Point3, Real};
use std::path::PathBuf;

/// What [`generate`] wrote for one object.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    /// The object's name.
    pub name: String,
    /// The file written.
    pub path: PathBuf,
    /// Number of vertices (shared between triangles).
    pub vertices: usize,
    /// Number of triangles.
    pub triangles: usize,
    /// Enclosed volume, m³.
    pub volume: Real,
    /// Bounding box (min, max) in the object frame, m.
    pub aabb: (Point3, Point3),
}

/// Why an object could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    /// `--only` named no entry of the manifest.
    #[error("{manifest}: no object named `{name}`")]
    UnknownObject {
        /// The manifest.
        manifest: PathBuf,
        /// The name asked for.
        name: String,
    },
    /// The entry has no shape, so there is nothing to generate.
    #[error("object `{name}` has no [object.shape]: its mesh is supplied, not generated")]
    NoShape {
        /// The object.
        name: String,
    },
    /// The shape's parameters are out of range.
    #[error("object `{name}`: shape: {source}")]
    Shape {
        /// The object.
        name: String,
        /// The cause.
        source: ShapeError,
    },
    /// The built mesh failed validation (a bug in the shape builders, never bad input).
    #[error("object `{name}`: the generated mesh is not a valid solid: {defect}")]
    Invalid {
        /// The object.
        name: String,
        /// The defect.
        defect: MeshDefect,
    },
    /// The built mesh is inside out (a bug in the shape builders).
    #[error("object `{name}`: the generated mesh is inside out")]
    InsideOut {
        /// The object.
        name: String,
    },
    /// The file could not be written.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// The entries to generate: all that have a shape, or just the one named `only` (which must
/// exist and have a shape).
pub fn select<'a>(
    manifest: &'a Manifest,
    only: Option<&str>,
) -> Result<Vec<&'a ObjectEntry>, AssetError> {
    match only {
        None => Ok(manifest
            .objects()
            .iter()
            .filter(|o| o.shape.is_some())
            .collect()),
        Some(name) => {
            let entry = manifest
                .get(name)
                .ok_or_else(|| AssetError::UnknownObject {
                    manifest: manifest.path().to_path_buf(),
                    name: name.to_string(),
                })?;
            if entry.shape.is_none() {
                return Err(AssetError::NoShape {
                    name: name.to_string(),
                });
            }
            Ok(vec![entry])
        }
    }
}

/// Builds, validates and writes the mesh of `entry` to its `mesh_path` (creating the folder).
///
/// Deterministic: the same entry writes the same bytes. An entry without a shape is an error.
pub fn generate(entry: &ObjectEntry) -> Result<Generated, AssetError> {
    let name = entry.name.clone();
    let Some(shape) = &entry.shape else {
        return Err(AssetError::NoShape { name });
    };
    let mesh = shape.build().map_err(|source| AssetError::Shape {
        name: name.clone(),
        source,
    })?;
    let checked = validate(mesh).map_err(|defect| AssetError::Invalid {
        name: name.clone(),
        defect,
    })?;
    if checked.flipped {
        // The builders emit outward triangles; an inside-out result is a bug, not something to fix.
        return Err(AssetError::InsideOut { name });
    }
    let path = entry.mesh_path.clone();
    let write_err = |source| AssetError::Write {
        path: path.clone(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(write_err)?;
    }
    stl::write_stl(&path, &checked.mesh, entry.unit, &name).map_err(write_err)?;
    Ok(Generated {
        name,
        path: path.clone(),
        vertices: checked.mesh.vertices.len(),
        triangles: checked.mesh.triangles.len(),
        volume: checked.mass.volume,
        aabb: checked.mesh.aabb(),
    })
}
