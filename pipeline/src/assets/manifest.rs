//! An object manifest (`assets/objects.toml`, the paper's eight; `assets/catalogue.toml`, further
//! parts; or a user's own): one `[[object]]` entry per part, naming its mesh file and the unit of
//! that file, and for the generated parts the `[object.shape]` they come from.
//!
//! ```toml
//! [[object]]
//! name = "el"               # unique, [a-z0-9_-]+
//! mesh = "objects/el.stl"   # relative to the manifest's folder
//! unit = "mm"               # the unit of the mesh file: "mm", "cm", "in" or "m"
//! density = 2700.0          # optional, kg/m^3 (default: the placements stage's, aluminium)
//! [object.shape]            # optional: absent for a part brought as a mesh
//! kind = "el"
//! long_leg = 100.0          # dimensions in mm
//! ```

use super::shapes::{Shape, ShapeError};
use crate::mesh::Unit;
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One part of the manifest.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectEntry {
    /// Position in the manifest, from 0.
    pub index: usize,
    /// The object's name, unique, of `[a-z0-9_-]+`; it names its artifacts.
    pub name: String,
    /// The mesh path as written in the manifest.
    pub mesh: PathBuf,
    /// The mesh path resolved against the manifest's folder.
    pub mesh_path: PathBuf,
    /// The unit of the mesh file.
    pub unit: Unit,
    /// The parametric source; `None` for a part supplied as a mesh file only.
    pub shape: Option<Shape>,
    /// The part's density, kg/m³, when the entry gives one (`density = 7850.0` for steel); the
    /// placements stage uses it for the part's weight in the fixed gripper, and its `density`
    /// parameter (aluminium, 2,700, by default) for parts without one.
    pub density: Option<f64>,
}

/// The densities a manifest may give, kg/m³ (from a foam to beyond tungsten): the placements
/// stage's own range for its `density` parameter.
pub const DENSITY_RANGE: (f64, f64) = (1.0, 30000.0);

/// A parsed and validated manifest.
#[derive(Clone, Debug, PartialEq)]
pub struct Manifest {
    path: PathBuf,
    objects: Vec<ObjectEntry>,
}

/// Why a manifest was refused; every message names the file, and the entry and field when known.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The manifest.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Not TOML, or not a list of `[[object]]` tables.
    #[error("{path}: {message}")]
    Parse {
        /// The manifest.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An entry has a missing, unknown or mistyped field.
    #[error("{path}: {}: {message}", label(.index, .name))]
    Entry {
        /// The manifest.
        path: PathBuf,
        /// The entry's position, from 0.
        index: usize,
        /// The entry's name, empty when it has none.
        name: String,
        /// The parser's message, which names the field.
        message: String,
    },
    /// A field has a bad value.
    #[error("{path}: {}: field `{field}` = {value}: {reason}", label(.index, .name))]
    Field {
        /// The manifest.
        path: PathBuf,
        /// The entry's position, from 0.
        index: usize,
        /// The entry's name.
        name: String,
        /// The field, as a dotted path (`shape.width`).
        field: String,
        /// The bad value.
        value: String,
        /// What is allowed.
        reason: String,
    },
}

/// "object[3] `el`", or "object[3]" for an entry without a name.
fn label(index: &usize, name: &str) -> String {
    if name.is_empty() {
        format!("object[{index}]")
    } else {
        format!("object[{index}] `{name}`")
    }
}

/// An entry as written, before its values are checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEntry {
    name: String,
    mesh: String,
    unit: String,
    density: Option<f64>,
    shape: Option<toml::Table>,
}

/// True for a name of `[a-z0-9_-]+`.
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .bytes()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == b'_' || c == b'-')
}

impl Manifest {
    /// Reads and validates the manifest at `path`; mesh paths resolve against its folder.
    pub fn from_file(path: &Path) -> Result<Manifest, ManifestError> {
        let text = std::fs::read_to_string(path).map_err(|source| ManifestError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Manifest::parse(path, &text)
    }

    /// Parses manifest `text` as if read from `path` (which names errors and anchors mesh paths).
    ///
    /// Checks: at least one entry; names unique and of `[a-z0-9_-]+`; unit "mm", "cm", "in" or "m"; a
    /// non-empty mesh path, ending in `.stl` when the entry has a shape (the generator writes STL);
    /// every shape dimension positive, finite and consistent. The first failure is returned.
    pub fn parse(path: &Path, text: &str) -> Result<Manifest, ManifestError> {
        let parse_err = |message: String| ManifestError::Parse {
            path: path.to_path_buf(),
            message,
        };
        let mut top: toml::Table = toml::from_str(text)
            .map_err(|e| parse_err(e.to_string().trim_end().replace('\n', " | ")))?;
        if let Some(key) = top.keys().find(|k| *k != "object") {
            return Err(parse_err(format!(
                "unknown top-level key `{key}` (only [[object]] entries are allowed)"
            )));
        }
        let list = match top.remove("object") {
            Some(toml::Value::Array(list)) if !list.is_empty() => list,
            Some(_) => {
                return Err(parse_err(
                    "`object` must be a non-empty list of [[object]] tables".into(),
                ))
            }
            None => return Err(parse_err("no [[object]] entries".into())),
        };
        let dir = path.parent().unwrap_or(Path::new(""));
        let mut objects: Vec<ObjectEntry> = Vec::with_capacity(list.len());
        let mut seen: HashMap<String, usize> = HashMap::new();
        for (index, value) in list.into_iter().enumerate() {
            let entry = parse_entry(path, dir, index, value)?;
            if let Some(first) = seen.insert(entry.name.clone(), index) {
                return Err(ManifestError::Field {
                    path: path.to_path_buf(),
                    index,
                    name: entry.name.clone(),
                    field: "name".into(),
                    value: format!("{:?}", entry.name),
                    reason: format!("repeats the name of object[{first}]"),
                });
            }
            objects.push(entry);
        }
        Ok(Manifest {
            path: path.to_path_buf(),
            objects,
        })
    }

    /// The entries, in manifest order.
    pub fn objects(&self) -> &[ObjectEntry] {
        &self.objects
    }

    /// The entry named `name`.
    pub fn get(&self, name: &str) -> Option<&ObjectEntry> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// The manifest file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Parses and checks entry `index`.
fn parse_entry(
    path: &Path,
    dir: &Path,
    index: usize,
    value: toml::Value,
) -> Result<ObjectEntry, ManifestError> {
    let guessed = value
        .get("name")
        .and_then(|n| n.as_str())
        .unwrap_or("")
        .to_string();
    let entry_err = |name: &str, message: String| ManifestError::Entry {
        path: path.to_path_buf(),
        index,
        name: name.to_string(),
        message,
    };
    let toml::Value::Table(table) = value else {
        return Err(entry_err("", "an [[object]] entry must be a table".into()));
    };
    let raw: RawEntry = table
        .try_into()
        .map_err(|e| entry_err(&guessed, e.to_string().trim_end().to_string()))?;
    let field_err = |field: &str, value: String, reason: String| ManifestError::Field {
        path: path.to_path_buf(),
        index,
        name: raw.name.clone(),
        field: field.to_string(),
        value,
        reason,
    };
    if !valid_name(&raw.name) {
        let reason = "must be non-empty, of lowercase letters, digits, `_` and `-`".into();
        return Err(field_err("name", format!("{:?}", raw.name), reason));
    }
    let Some(unit) = Unit::from_name(&raw.unit) else {
        return Err(field_err(
            "unit",
            format!("{:?}", raw.unit),
            "must be \"mm\", \"cm\", \"in\" or \"m\"".into(),
        ));
    };
    if let Some(d) = raw.density {
        if !(d >= DENSITY_RANGE.0 && d <= DENSITY_RANGE.1) {
            let reason = format!(
                "must be a density in kg/m^3 from {} to {}",
                DENSITY_RANGE.0, DENSITY_RANGE.1
            );
            return Err(field_err("density", d.to_string(), reason));
        }
    }
    if raw.mesh.trim().is_empty() {
        return Err(field_err(
            "mesh",
            format!("{:?}", raw.mesh),
            "must be a file path".into(),
        ));
    }
    let shape = match raw.shape {
        None => None,
        Some(table) => {
            let shape: Shape = table.try_into().map_err(|e| {
                entry_err(
                    &raw.name,
                    format!("[object.shape]: {}", e.to_string().trim_end()),
                )
            })?;
            shape.check().map_err(|e| match e {
                ShapeError::Invalid {
                    field,
                    value,
                    reason,
                } => field_err(&format!("shape.{field}"), value, reason),
                other => field_err("shape", "{..}".into(), other.to_string()),
            })?;
            Some(shape)
        }
    };
    let mesh = PathBuf::from(&raw.mesh);
    let is_stl = mesh
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if shape.is_some() && !is_stl {
        let reason = "must end in .stl: generated meshes are written as binary STL".into();
        return Err(field_err("mesh", format!("{:?}", raw.mesh), reason));
    }
    Ok(ObjectEntry {
        index,
        name: raw.name.clone(),
        mesh_path: dir.join(&mesh),
        mesh,
        unit,
        shape,
        density: raw.density,
    })
}
