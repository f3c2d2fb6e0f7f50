//! Small hand-built meshes for the tests of this crate.

use super::Mesh;
use regrasp_query::math::{Point3, Real, Vector3};

/// A closed, outward box of sides (a, b, c) centred at `centre`: 8 vertices, 12 triangles.
pub fn box_mesh(a: Real, b: Real, c: Real, centre: Vector3) -> Mesh {
    let mut vertices = Vec::new();
    for i in 0..8 {
        let s = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
        vertices.push(Point3::from(Vector3::new(s(1) * a, s(2) * b, s(4) * c) + centre));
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
    Mesh { vertices, triangles }
}
