//! Triangle meshes of the parts: the type, loading (STL, OBJ), validation and mass properties.

mod load;
mod mass;
/// Small hand-built meshes (a box, its STL bytes) for the tests of this crate and of the
/// presentation crate's study fixtures; public so that `regrasp-report`'s tests can build them.
pub mod tests_support;
mod validate;

pub use load::{
    load_mesh, read_mesh_bytes, MeshError, MeshFormat, Unit, MAX_MESH_BYTES, PLAUSIBLE_SIZE,
};
pub use mass::MassProperties;
pub use validate::{validate, MeshDefect, Validated};

use regrasp_query::math::{Point3, Real, Vector3};

/// An indexed triangle mesh in metres, in the object frame.
///
/// After [`validate`], a mesh is closed (every edge shared by exactly two triangles), free of
/// degenerate and non-finite triangles, and oriented outward (counter-clockwise seen from outside,
/// so `normal` points out of the solid).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, m.
    pub vertices: Vec<Point3>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Point3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// The unnormalised normal of triangle `t` (its length is twice the area).
    pub fn cross(&self, t: usize) -> Vector3 {
        let [a, b, c] = self.corners(t);
        (b - a).cross(&(c - a))
    }

    /// The unit outward normal of triangle `t`.
    pub fn normal(&self, t: usize) -> Vector3 {
        self.cross(t).normalize()
    }

    /// The area of triangle `t`.
    pub fn area(&self, t: usize) -> Real {
        self.cross(t).norm() * 0.5
    }

    /// The axis-aligned bounding box (min, max); the origin twice for an empty mesh.
    pub fn aabb(&self) -> (Point3, Point3) {
        let mut lo = Point3::new(Real::INFINITY, Real::INFINITY, Real::INFINITY);
        let mut hi = -lo;
        for v in &self.vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        if self.vertices.is_empty() {
            (Point3::origin(), Point3::origin())
        } else {
            (lo, hi)
        }
    }

    /// The mesh scaled by `s` (for a unit conversion).
    pub fn scaled(mut self, s: Real) -> Mesh {
        for v in &mut self.vertices {
            *v = Point3::from(v.coords * s);
        }
        self
    }
}
