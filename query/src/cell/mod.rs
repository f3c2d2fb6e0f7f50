//! The cell model: robot, gripper and cell descriptions, parsed from the TOML files under `assets/`
//! into typed, validated structs.
//!
//! Every file is read the same way: TOML into a serde struct (a missing or mistyped field is an
//! error naming the file and the field), then a range check of every number (an out-of-range value
//! is an error naming the file, the field and the value). A robot may take its kinematics from a
//! URDF or an OPW YAML file instead (`robot_files`).

// `cell::cell` holds the `Cell` type, re-exported below; renaming the file would only move code.
#[allow(clippy::module_inception)]
mod cell;
mod gripper;
mod obstacles;
mod robot;
pub mod robot_files;

pub use cell::{
    Cell, CellDigests, FixedGripper, Pin, Reachability, Station, Table, TaskGrid, REACH_HEIGHT,
    REACH_YAWS,
};
pub use gripper::{GripperModel, Obb, GRIPPER_PARTS};
pub use obstacles::{BoxObstacle, RESERVED_NAMES};
pub use robot::{JointLimits, LinkCapsule, OpwParameters, RobotModel};

use std::path::{Path, PathBuf};

/// An error in a description file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid TOML for its schema (a missing, unknown or mistyped field).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, which names the field and the line.
        message: String,
    },
    /// A field has a value outside its allowed range.
    #[error("{path}: field `{field}` = {value}: {reason}")]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// The field, as a dotted path.
        field: String,
        /// The bad value.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// A URDF or OPW YAML file a robot file names is not a robot of the OPW form, or is broken.
    #[error(transparent)]
    RobotFile(#[from] robot_files::RobotFileError),
}

/// Reads and parses a TOML file into `T`.
pub(crate) fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_toml(path, &text)
}

/// Parses TOML text (from `path`, named in errors) into `T`.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().replace('\n', " | "),
    })
}

/// Collects range checks of one file; `finish` reports the first failure.
pub(crate) struct Checker<'a> {
    pub path: &'a Path,
    pub errors: Vec<ConfigError>,
}

impl<'a> Checker<'a> {
    pub fn new(path: &'a Path) -> Self {
        Checker {
            path,
            errors: Vec::new(),
        }
    }

    /// Checks `min <= value <= max` and that the value is finite.
    pub fn range(&mut self, field: &str, value: f64, min: f64, max: f64) {
        if !(value.is_finite() && value >= min && value <= max) {
            self.errors.push(ConfigError::OutOfRange {
                path: self.path.to_path_buf(),
                field: field.to_string(),
                value: value.to_string(),
                reason: format!("must be within [{min}, {max}]"),
            });
        }
    }

    /// Records a failed condition.
    pub fn require(&mut self, ok: bool, field: &str, value: impl std::fmt::Display, reason: &str) {
        if !ok {
            self.errors.push(ConfigError::OutOfRange {
                path: self.path.to_path_buf(),
                field: field.to_string(),
                value: value.to_string(),
                reason: reason.to_string(),
            });
        }
    }

    pub fn finish(mut self) -> Result<(), ConfigError> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(self.errors.remove(0))
        }
    }
}

#[cfg(test)]
mod tests;
