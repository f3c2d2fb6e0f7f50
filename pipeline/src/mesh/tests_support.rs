//! Small hand-built meshes for the tests of this crate.

use super::Mesh;
use regrasp_query::math::{Point3, Real, Vector3};

/// A closed, outward box of sides (a, b, c) centred at `centre`: 8 vertices, 12 triangles.
pub fn box_mesh(a: Real, b: Real, c: Real, centre: Vector3) -> Mesh {
    let mut vertices = Vec::new();
    for i in 0..8 {
        let s = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
        vertices.push(Point3::from(
            Vector3::new(s(1) * a, s(2) * b, s(4) * c) + centre,
        ));
    }
    // Faces as quads (outward, counter-clockwise seen from outside), split into two triangles.
    let quads = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    let mut triangles = Vec::new();
    for q in quads {
        triangles.push([q[0], q[1], q[2]]);
        triangles.push([q[0], q[2], q[3]]);
    }
    Mesh {
        vertices,
        triangles,
    }
}

/// The mesh as binary STL bytes (in the mesh's own unit), for loader tests.
pub fn binary_stl(mesh: &Mesh) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out.extend((mesh.triangles.len() as u32).to_le_bytes());
    for t in 0..mesh.triangles.len() {
        let n = mesh.normal(t);
        let mut put = |v: [Real; 3]| {
            for c in v {
                out.extend((c as f32).to_le_bytes());
            }
        };
        put([n.x, n.y, n.z]);
        for p in mesh.corners(t) {
            put([p.x, p.y, p.z]);
        }
        out.extend([0u8, 0u8]);
    }
    out
}

/// The mesh as ASCII STL text.
pub fn ascii_stl(mesh: &Mesh) -> String {
    let mut s = String::from("solid test\n");
    for t in 0..mesh.triangles.len() {
        let n = mesh.normal(t);
        s += &format!("facet normal {} {} {}\nouter loop\n", n.x, n.y, n.z);
        for p in mesh.corners(t) {
            s += &format!("vertex {} {} {}\n", p.x, p.y, p.z);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid test\n"
}
