//! Writing the export files: each through a temporary file in the same folder and a rename, so
//! a reader (or the controller's file transfer) never sees half a file.

use super::{rapid, ExportError, Trajectory};
use crate::cell::Cell;
use crate::plan::Plan;
use std::io::Write;
use std::path::{Path, PathBuf};

/// An export format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The trajectory as CSV (`NAME.csv`).
    Csv,
    /// The trajectory as JSON (`NAME.json`).
    Json,
    /// The RAPID module (`NAME.mod`).
    Rapid,
}

impl Format {
    /// Every format, in the order the files are written.
    pub const ALL: [Format; 3] = [Format::Csv, Format::Json, Format::Rapid];

    /// The format of a name: `csv`, `json` or `rapid` (also `mod`).
    pub fn from_name(name: &str) -> Result<Format, ExportError> {
        match name.to_ascii_lowercase().as_str() {
            "csv" => Ok(Format::Csv),
            "json" => Ok(Format::Json),
            "rapid" | "mod" => Ok(Format::Rapid),
            _ => Err(ExportError::BadFormat(name.to_string())),
        }
    }

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Json => "json",
            Format::Rapid => "mod",
        }
    }

    /// The text of a trajectory of `plan` in `cell` in this format (`name`: the RAPID module's).
    pub fn render(
        self,
        t: &Trajectory,
        plan: &Plan,
        cell: &Cell,
        name: &str,
    ) -> Result<String, ExportError> {
        match self {
            Format::Csv => Ok(t.to_csv()),
            Format::Json => Ok(t.to_json()),
            Format::Rapid => rapid::rapid_of(t, plan, cell, name),
        }
    }
}

/// The text of `plan` in `format` for `cell`: its trajectory as CSV or JSON, or the RAPID module
/// `name` (default: `rapid::default_name` of the object). A bad module name is refused before the
/// plan is checked. The C ABI and the Python package export through this.
pub fn export_text(
    plan: &Plan,
    cell: &Cell,
    format: Format,
    name: Option<&str>,
) -> Result<String, ExportError> {
    let name = name.map_or_else(|| rapid::default_name(&plan.object), str::to_string);
    if format == Format::Rapid {
        rapid::check_name(&name)?;
    }
    let t = super::trajectory(plan, cell)?;
    format.render(&t, plan, cell, &name)
}

/// Writes `bytes` to `path` atomically: a temporary `.<name>.<pid>.tmp` beside it, flushed to
/// disk, then renamed over `path`. On failure the temporary file is removed and `path` is
/// untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    let err = |source| ExportError::Write {
        path: path.to_path_buf(),
        source,
    };
    let name = path.file_name().ok_or_else(|| {
        err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "no file name",
        ))
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err)
}

/// Exports a found plan into folder `dir` (created if missing) as `NAME.csv`, `NAME.json` and
/// `NAME.mod`, each written atomically; returns the paths. Every text is made before the first
/// file is written, so a plan that cannot be exported writes nothing.
pub fn write_files(
    plan: &Plan,
    cell: &Cell,
    dir: &Path,
    name: &str,
) -> Result<Vec<PathBuf>, ExportError> {
    rapid::check_name(name)?;
    let t = super::trajectory(plan, cell)?;
    let texts = Format::ALL.map(|f| f.render(&t, plan, cell, name).map(|text| (f, text)));
    let mut done = Vec::new();
    let texts: Vec<(Format, String)> = texts.into_iter().collect::<Result<_, _>>()?;
    std::fs::create_dir_all(dir).map_err(|source| ExportError::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    for (f, text) in texts {
        let path = dir.join(format!("{name}.{}", f.extension()));
        write_atomic(&path, text.as_bytes())?;
        done.push(path);
    }
    Ok(done)
}
