//! Loading meshes from STL (binary and ASCII, through `stl_io`) and OBJ (through `tobj`), with the
//! unit conversion of the asset entry, then validation and a size check for the gripper.

use super::{validate, Mesh, MeshDefect, Validated};
use regrasp_query::math::{Point3, Real};
use serde::Deserialize;
use std::collections::HashMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};

/// The unit a mesh file is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum Unit {
    /// Metres.
    #[serde(rename = "m")]
    Metre,
    /// Millimetres.
    #[serde(rename = "mm")]
    Millimetre,
    /// Centimetres.
    #[serde(rename = "cm")]
    Centimetre,
    /// Inches (25.4 mm): much published CAD is in inches.
    #[serde(rename = "in")]
    Inch,
}

impl Unit {
    /// The factor from this unit to metres.
    pub fn to_metres(self) -> Real {
        match self {
            Unit::Metre => 1.0,
            Unit::Millimetre => 1e-3,
            Unit::Centimetre => 1e-2,
            Unit::Inch => 0.0254,
        }
    }

    /// Every unit, in the order a manifest documents them.
    pub const ALL: [Unit; 4] = [Unit::Millimetre, Unit::Centimetre, Unit::Inch, Unit::Metre];

    /// The unit of a manifest's name ("m", "mm", "cm", "in").
    pub fn from_name(name: &str) -> Option<Unit> {
        Unit::ALL.into_iter().find(|u| u.name() == name)
    }

    /// The name used in manifests.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Millimetre => "mm",
            Unit::Centimetre => "cm",
            Unit::Inch => "in",
        }
    }
}

/// The file formats read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// Wavefront OBJ (polygons are triangulated).
    Obj,
}

impl MeshFormat {
    /// The format from a file's extension.
    pub fn from_path(path: &Path) -> Option<MeshFormat> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "stl" => Some(MeshFormat::Stl),
            "obj" => Some(MeshFormat::Obj),
            _ => None,
        }
    }
}

/// Smallest and largest part extent (bounding-box diagonal, m) that make sense for a gripper of an
/// 85 mm stroke; outside, the unit in the asset entry is almost certainly wrong.
pub const PLAUSIBLE_SIZE: (Real, Real) = (0.005, 2.0);

/// The largest mesh file read (512 MiB, about 10 million binary STL triangles): a larger file is
/// refused before reading, so a wrong path (a disk image, `/dev/zero`) cannot exhaust memory.
pub const MAX_MESH_BYTES: u64 = 512 << 20;

/// Why a mesh file could not be used; every message starts with the file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The path is not a regular file (a directory, FIFO, socket or device), or is too large.
    #[error("{path}: refused before reading: {reason}")]
    Refused {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The bytes are not a mesh of the format.
    #[error("{path}: not a valid {format} file: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// "STL" or "OBJ".
        format: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The file's extension is neither .stl nor .obj.
    #[error("{path}: unknown mesh format (expected a .stl or .obj file)")]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The mesh is not a valid solid.
    #[error("{path}: {defect}")]
    Defect {
        /// The file.
        path: PathBuf,
        /// The defect.
        defect: MeshDefect,
    },
    /// The mesh's size makes no sense for the gripper: probably the wrong unit.
    #[error(
        "{path}: the part is {size_m:.4} m across when read in {unit}, which makes no sense for an 85 mm \
         gripper (plausible: {min} to {max} m); {hint}"
    )]
    Implausible {
        /// The file.
        path: PathBuf,
        /// The bounding-box diagonal in metres.
        size_m: Real,
        /// The unit the file was read in.
        unit: &'static str,
        /// Lower bound.
        min: Real,
        /// Upper bound.
        max: Real,
        /// Which unit is likely right.
        hint: String,
    },
}

/// Loads, converts to metres, validates and size-checks the mesh file at `path`.
///
/// An inside-out mesh is flipped; `Validated::flipped` says so (the caller warns).
pub fn load_mesh(path: &Path, unit: Unit) -> Result<Validated, MeshError> {
    let bytes = read_limited(path)?;
    let format = MeshFormat::from_path(path).ok_or_else(|| MeshError::UnknownFormat {
        path: path.to_path_buf(),
    })?;
    let raw = read_mesh_bytes(path, &bytes, format)?;
    let mesh = raw.scaled(unit.to_metres());
    let validated = validate(mesh).map_err(|defect| MeshError::Defect {
        path: path.to_path_buf(),
        defect,
    })?;
    check_size(path, &validated.mesh, unit)?;
    Ok(validated)
}

/// Reads a mesh file: only a regular file of at most [`MAX_MESH_BYTES`] (checked before opening,
/// so a FIFO does not block and a device is not read), and no more than that many bytes even if
/// it grows meanwhile.
fn read_limited(path: &Path) -> Result<Vec<u8>, MeshError> {
    use std::io::Read;
    let io = |source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    };
    let refused = |reason: String| MeshError::Refused {
        path: path.to_path_buf(),
        reason,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(refused("it is a directory, not a mesh file".into()));
    }
    if !kind.is_file() {
        return Err(refused(
            "not a regular file (a FIFO, socket or device?)".into(),
        ));
    }
    if meta.len() > MAX_MESH_BYTES {
        return Err(refused(format!(
            "{} bytes, more than the limit of {} bytes (512 MiB)",
            meta.len(),
            MAX_MESH_BYTES
        )));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_MESH_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_MESH_BYTES {
        return Err(refused(format!(
            "it grew past the limit of {MAX_MESH_BYTES} bytes while being read"
        )));
    }
    Ok(bytes)
}

/// Parses mesh bytes (in the file's own unit) into a welded indexed mesh; `path` names errors.
pub fn read_mesh_bytes(path: &Path, bytes: &[u8], format: MeshFormat) -> Result<Mesh, MeshError> {
    match format {
        MeshFormat::Stl => read_stl(path, bytes),
        MeshFormat::Obj => read_obj(path, bytes),
    }
}

fn read_stl(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    let err = |message: String| MeshError::Format {
        path: path.to_path_buf(),
        format: "STL",
        message,
    };
    if bytes.is_empty() {
        return Err(err("the file is empty".into()));
    }
    let looks_ascii = bytes.starts_with(b"solid") && !binary_size_matches(bytes);
    if !looks_ascii {
        if bytes.len() < 84 {
            return Err(err(format!(
                "binary STL truncated: {} bytes, shorter than the 84-byte header",
                bytes.len()
            )));
        }
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        let expect = 84 + 50 * n;
        if bytes.len() != expect {
            return Err(err(format!(
                "binary STL truncated or padded: header says {n} triangles ({expect} bytes), the file has {} bytes",
                bytes.len()
            )));
        }
    }
    if looks_ascii {
        check_ascii_numbers(bytes).map_err(err)?;
    }
    let indexed = stl_io::read_stl(&mut Cursor::new(bytes)).map_err(|e| err(e.to_string()))?;
    let mut welder = Welder::default();
    let mut triangles = Vec::with_capacity(indexed.faces.len());
    for f in &indexed.faces {
        let tri = f.vertices.map(|i| {
            let v = indexed.vertices[i];
            welder.index([v[0] as Real, v[1] as Real, v[2] as Real])
        });
        triangles.push(tri);
    }
    Ok(Mesh {
        vertices: welder.vertices,
        triangles,
    })
}

fn binary_size_matches(bytes: &[u8]) -> bool {
    bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        bytes.len() == 84 + 50 * n
    }
}

/// Checks the numbers of an ASCII STL's `facet normal` and `vertex` lines, so that garbage is
/// reported with its line (the STL reader's own message has none).
fn check_ascii_numbers(bytes: &[u8]) -> Result<(), String> {
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let text = String::from_utf8_lossy(line);
        let mut words = text.split_whitespace();
        let numbers: Vec<&str> = match words.next() {
            Some("vertex") => words.collect(),
            Some("facet") if words.next() == Some("normal") => words.collect(),
            _ => continue,
        };
        let shown: String = text.trim().chars().take(60).collect();
        if numbers.len() != 3 {
            return Err(format!(
                "ASCII STL line {}: `{shown}`: expected 3 numbers, found {}",
                i + 1,
                numbers.len()
            ));
        }
        if let Some(bad) = numbers.iter().find(|w| w.parse::<f32>().is_err()) {
            return Err(format!(
                "ASCII STL line {}: `{shown}`: `{bad}` is not a number",
                i + 1
            ));
        }
    }
    Ok(())
}

fn read_obj(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj_buf(&mut Cursor::new(bytes), &opts, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| MeshError::Format {
        path: path.to_path_buf(),
        format: "OBJ",
        message: e.to_string(),
    })?;
    // Weld across objects by position, so that a part split into groups is still one solid.
    let mut welder = Welder::default();
    let mut triangles = Vec::new();
    for m in &models {
        let p = &m.mesh.positions;
        let at = |i: u32| {
            let i = i as usize * 3;
            [p[i] as Real, p[i + 1] as Real, p[i + 2] as Real]
        };
        for t in m.mesh.indices.chunks_exact(3) {
            triangles.push([
                welder.index(at(t[0])),
                welder.index(at(t[1])),
                welder.index(at(t[2])),
            ]);
        }
    }
    Ok(Mesh {
        vertices: welder.vertices,
        triangles,
    })
}

/// Merges vertices with bit-identical coordinates (STL stores each triangle's corners separately).
#[derive(Default)]
struct Welder {
    map: HashMap<[u64; 3], u32>,
    vertices: Vec<Point3>,
}

impl Welder {
    fn index(&mut self, p: [Real; 3]) -> u32 {
        // +0.0 and -0.0 are the same point.
        let key = p.map(|c| (c + 0.0).to_bits());
        let next = self.vertices.len() as u32;
        *self.map.entry(key).or_insert_with(|| {
            self.vertices.push(Point3::new(p[0], p[1], p[2]));
            next
        })
    }
}

/// The unit that would make a part of `size` m (read in `unit`) plausible: of those whose size
/// falls in `PLAUSIBLE_SIZE`, the one nearest the range's middle on a log scale (a 30 cm part is
/// likelier than a 3 m or a 3 mm one).
fn plausible_unit(size: Real, unit: Unit) -> Option<Unit> {
    let (min, max) = PLAUSIBLE_SIZE;
    let middle = (min * max).sqrt().ln();
    Unit::ALL
        .into_iter()
        .filter(|&u| u != unit)
        .map(|u| (u, size / unit.to_metres() * u.to_metres()))
        .filter(|&(_, s)| (min..=max).contains(&s))
        .min_by(|a, b| {
            (a.1.ln() - middle)
                .abs()
                .total_cmp(&(b.1.ln() - middle).abs())
        })
        .map(|(u, _)| u)
}

impl Unit {
    fn plural(self) -> &'static str {
        match self {
            Unit::Metre => "metres",
            Unit::Millimetre => "millimetres",
            Unit::Centimetre => "centimetres",
            Unit::Inch => "inches",
        }
    }
}

fn check_size(path: &Path, mesh: &Mesh, unit: Unit) -> Result<(), MeshError> {
    let (lo, hi) = mesh.aabb();
    let size = (hi - lo).norm();
    let (min, max) = PLAUSIBLE_SIZE;
    if size >= min && size <= max {
        return Ok(());
    }
    let hint = match plausible_unit(size, unit) {
        Some(u) => format!(
            "is the file in {}? set unit = \"{}\" in the asset entry",
            u.plural(),
            u.name()
        ),
        None => "check the unit in the asset entry and the model's scale".to_string(),
    };
    Err(MeshError::Implausible {
        path: path.to_path_buf(),
        size_m: size,
        unit: unit.name(),
        min,
        max,
        hint,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests_support::{ascii_stl, binary_stl, box_mesh};
    use regrasp_query::math::Vector3;

    /// A 40 x 50 x 60 box with the given coordinate scale (1000 for millimetres).
    fn part(scale: f64) -> Mesh {
        box_mesh(0.04, 0.05, 0.06, Vector3::new(0.01, 0.0, 0.03)).scaled(scale)
    }

    fn write(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> PathBuf {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn binary_ascii_and_obj_give_the_same_solid() {
        let dir = tempfile::tempdir().unwrap();
        let bin = load_mesh(
            &write(&dir, "a.stl", &binary_stl(&part(1000.0))),
            Unit::Millimetre,
        )
        .unwrap();
        let asc = load_mesh(
            &write(&dir, "b.stl", ascii_stl(&part(1000.0)).as_bytes()),
            Unit::Millimetre,
        )
        .unwrap();
        let m = part(1.0);
        let mut obj = String::new();
        for v in &m.vertices {
            obj += &format!("v {} {} {}\n", v.x, v.y, v.z);
        }
        for t in &m.triangles {
            obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        let o = load_mesh(&write(&dir, "c.obj", obj.as_bytes()), Unit::Metre).unwrap();
        for v in [&bin, &asc, &o] {
            assert_eq!(v.mesh.vertices.len(), 8, "welded to the box's 8 corners");
            assert!((v.mass.volume - 0.04 * 0.05 * 0.06).abs() < 1e-9);
            assert!((v.mass.centre_of_mass - Point3::new(0.01, 0.0, 0.03)).norm() < 1e-6);
        }
    }

    #[test]
    fn each_broken_file_gets_its_own_clear_error() {
        let dir = tempfile::tempdir().unwrap();
        let msg = |name: &str, bytes: &[u8], unit: Unit| {
            let p = write(&dir, name, bytes);
            let e = load_mesh(&p, unit).unwrap_err().to_string();
            assert!(
                e.starts_with(&p.display().to_string()),
                "names the file: {e}"
            );
            e
        };
        let mut open = part(1000.0);
        open.triangles.pop();
        assert!(msg("open.stl", &binary_stl(&open), Unit::Millimetre).contains("not closed"));

        let mut nan = part(1000.0);
        nan.vertices[2].x = f64::NAN;
        assert!(msg("nan.stl", &binary_stl(&nan), Unit::Millimetre).contains("non-finite"));

        let full = binary_stl(&part(1000.0));
        assert!(msg("cut.stl", &full[..full.len() - 7], Unit::Millimetre).contains("truncated"));
        assert!(msg("tiny.stl", &full[..40], Unit::Millimetre).contains("truncated"));
        assert!(msg("empty.stl", b"", Unit::Millimetre).contains("empty"));

        let wrong_unit = msg("mm_as_m.stl", &full, Unit::Metre);
        assert!(
            wrong_unit.contains("millimetres"),
            "suggests the unit: {wrong_unit}"
        );
        let m_as_mm = msg("m_as_mm.stl", &binary_stl(&part(1.0)), Unit::Millimetre);
        assert!(m_as_mm.contains("metres"), "suggests the unit: {m_as_mm}");
        // Inches and centimetres: a file in inches read as metres is 39 times too large.
        let bin = load_mesh(
            &write(&dir, "mm.stl", &binary_stl(&part(1000.0))),
            Unit::Millimetre,
        )
        .unwrap();
        let bin_in = load_mesh(
            &write(&dir, "in.stl", &binary_stl(&part(1000.0 / 25.4))),
            Unit::Inch,
        )
        .unwrap();
        let bin_cm = load_mesh(
            &write(&dir, "cm.stl", &binary_stl(&part(100.0))),
            Unit::Centimetre,
        )
        .unwrap();
        for v in [&bin_in, &bin_cm] {
            assert!(
                (v.mass.volume - bin.mass.volume).abs() < 1e-6 * bin.mass.volume,
                "{} vs {} (binary STL holds f32)",
                v.mass.volume,
                bin.mass.volume
            );
        }
        let in_as_m = msg(
            "in_as_m.stl",
            &binary_stl(&part(1000.0 / 25.4)),
            Unit::Metre,
        );
        assert!(
            in_as_m.contains("set unit = \"in\""),
            "suggests inches: {in_as_m}"
        );
        let cm_as_m = msg("cm_as_m.stl", &binary_stl(&part(100.0)), Unit::Metre);
        assert!(
            cm_as_m.contains("is the file in centimetres? set unit = \"cm\""),
            "suggests centimetres: {cm_as_m}"
        );
        for u in Unit::ALL {
            assert_eq!(Unit::from_name(u.name()), Some(u));
        }

        assert!(msg("bad.obj", b"v 0 0 0\nf 1 2 3\n", Unit::Metre).contains("OBJ"));
        assert!(msg("part.ply", b"ply", Unit::Metre).contains("unknown mesh format"));
    }

    #[test]
    fn an_inside_out_file_loads_flipped() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = part(1000.0);
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
        let v = load_mesh(&write(&dir, "inv.stl", &binary_stl(&m)), Unit::Millimetre).unwrap();
        assert!(v.flipped);
        assert!(v.mass.volume > 0.0);
    }

    #[test]
    fn ascii_stl_garbage_names_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let text = ascii_stl(&part(1000.0));
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[4] = "vertex 1.0 zebra 3.0".into();
        let p = write(&dir, "bad.stl", (lines.join("\n") + "\n").as_bytes());
        let e = load_mesh(&p, Unit::Millimetre).unwrap_err().to_string();
        assert!(
            e.contains("bad.stl") && e.contains("line 5") && e.contains("`zebra`"),
            "{e}"
        );
        lines[4] = "vertex 1.0 2.0".into();
        let p = write(&dir, "short.stl", (lines.join("\n") + "\n").as_bytes());
        let e = load_mesh(&p, Unit::Millimetre).unwrap_err().to_string();
        assert!(
            e.contains("line 5") && e.contains("expected 3 numbers"),
            "{e}"
        );
    }

    #[test]
    fn a_directory_a_fifo_a_device_and_an_oversized_file_are_refused_before_reading() {
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("folder.stl");
        std::fs::create_dir(&folder).unwrap();
        let e = load_mesh(&folder, Unit::Millimetre)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("folder.stl") && e.contains("is a directory"),
            "{e}"
        );
        // A FIFO nobody writes to: reading it would block forever.
        let fifo = dir.path().join("pipe.stl");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if made {
            let e = load_mesh(&fifo, Unit::Millimetre).unwrap_err().to_string();
            assert!(
                e.contains("pipe.stl") && e.contains("not a regular file"),
                "{e}"
            );
        }
        // /dev/zero would be read until memory runs out.
        let e = load_mesh(Path::new("/dev/zero"), Unit::Millimetre)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/dev/zero") && e.contains("not a regular file"),
            "{e}"
        );
        // A sparse file one byte over the cap: refused by its size, not read.
        let big = dir.path().join("big.stl");
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_MESH_BYTES + 1)
            .unwrap();
        let e = load_mesh(&big, Unit::Millimetre).unwrap_err().to_string();
        assert!(
            e.contains("big.stl") && e.contains("limit") && e.contains("536870913 bytes"),
            "{e}"
        );
    }
}
