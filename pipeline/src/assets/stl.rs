//! A deterministic binary STL writer: the same mesh gives the same bytes on every run.
//!
//! Layout: an 80-byte header of fixed text (the project, the object, the unit; no timestamp),
//! the triangle count (u32 little-endian), then per triangle the unit normal and three corners as
//! f32 little-endian in the file's unit, and a zero attribute word.

use crate::mesh::{Mesh, Unit};
use std::io::{self, Write};
use std::path::Path;

/// Bytes before the triangle count.
const HEADER_LEN: usize = 80;

/// The 80-byte header: "regrasp asset <name> (binary STL, <unit>)", space-padded.
///
/// It never starts with `solid`, which readers take for an ASCII STL.
pub fn header(name: &str, unit: Unit) -> [u8; HEADER_LEN] {
    let text = format!("regrasp asset {name} (binary STL, {})", unit.name());
    let mut out = [b' '; HEADER_LEN];
    for (o, c) in out.iter_mut().zip(text.bytes()) {
        *o = if c.is_ascii_graphic() || c == b' ' {
            c
        } else {
            b'?'
        };
    }
    out
}

/// The binary STL bytes of `mesh` (in metres), with coordinates written in `unit`.
///
/// Facet normals are computed from each triangle (in f64, then rounded); a degenerate triangle
/// gets a zero normal. Fails only when the mesh has more than `u32::MAX` triangles.
pub fn encode_stl(mesh: &Mesh, unit: Unit, name: &str) -> io::Result<Vec<u8>> {
    let count = u32::try_from(mesh.triangles.len())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "more than u32::MAX triangles"))?;
    let scale = 1.0 / unit.to_metres();
    let mut out = Vec::with_capacity(HEADER_LEN + 4 + 50 * mesh.triangles.len());
    out.extend_from_slice(&header(name, unit));
    out.extend_from_slice(&count.to_le_bytes());
    for t in 0..mesh.triangles.len() {
        let corners = mesh.corners(t).map(|p| p.coords * scale);
        let n = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
        let len = n.norm();
        let n = if len > 0.0 { n / len } else { n * 0.0 };
        put([n.x, n.y, n.z], &mut out);
        for p in corners {
            put([p.x, p.y, p.z], &mut out);
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    Ok(out)
}

/// Appends three f32 little-endian values.
fn put(v: [f64; 3], out: &mut Vec<u8>) {
    for c in v {
        out.extend_from_slice(&(c as f32).to_le_bytes());
    }
}

/// Writes `mesh` as binary STL to `path`, through a temporary file in the same folder renamed
/// over the target, so that a reader never sees a half-written file. A file that already holds
/// exactly these bytes is left alone (not even restamped, so `make` sees no change and does not
/// rerun every stage); returns whether it wrote.
pub fn write_stl(path: &Path, mesh: &Mesh, unit: Unit, name: &str) -> io::Result<bool> {
    let bytes = encode_stl(mesh, unit, name)?;
    let same = std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.len() == bytes.len() as u64)
        && std::fs::read(path).is_ok_and(|old| old == bytes);
    if same {
        return Ok(false);
    }
    let file_name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "the mesh path has no file name",
        )
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(&bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map(|_| true)
}
