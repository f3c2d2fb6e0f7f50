//! Refining a mesh without changing its geometry, for the triangle axis of the growth curves:
//! every triangle is split into `m * m` by dividing each of its edges into `m` equal parts. The
//! new vertices lie on the original triangles, so the solid (volume, faces, hull, facets) is the
//! same and only the triangle count grows; a point on an edge is keyed by the edge's two vertex
//! ids and its integer weights, so the two triangles beside an edge share its new vertices and
//! the refined mesh stays closed and welded.

use crate::mesh::Mesh;
use regrasp_query::math::Point3;
use std::collections::HashMap;

/// The edge division `m` whose refinement of a mesh of `base` triangles has the triangle count
/// nearest to `target` (`base * m * m`), at least 1.
pub fn division_for(base: usize, target: usize) -> u32 {
    if base == 0 {
        return 1;
    }
    let m = (target as f64 / base as f64).sqrt().max(1.0);
    let (lo, hi) = (m.floor().max(1.0) as u32, m.ceil().max(1.0) as u32);
    let err = |d: u32| (base as f64 * (d as f64).powi(2) - target as f64).abs();
    if err(hi) < err(lo) {
        hi
    } else {
        lo
    }
}

/// `mesh` with every triangle split into `m * m` triangles of the same orientation (`m` = 1:
/// the mesh itself). The new vertex at integer weights (wa, wb, wc) of a triangle's corners
/// (summing to `m`) is `(wa A + wb B + wc C) / m`, computed once per point.
pub fn subdivide(mesh: &Mesh, m: u32) -> Mesh {
    let m = m.max(1);
    let mut out = Mesh {
        vertices: Vec::with_capacity(
            mesh.vertices.len() + mesh.triangles.len() * (m * m) as usize / 2,
        ),
        triangles: Vec::with_capacity(mesh.triangles.len() * (m * m) as usize),
    };
    // Key: the point's (vertex id, weight) pairs with non-zero weight, sorted by id, padded.
    let mut ids: HashMap<[(u32, u32); 3], u32> = HashMap::new();
    for tri in &mesh.triangles {
        let mut vertex = |i: u32, j: u32| -> u32 {
            let w = [(tri[0], m - i - j), (tri[1], i), (tri[2], j)];
            let mut key = [(u32::MAX, 0u32); 3];
            let mut n = 0;
            for &(v, wt) in &w {
                if wt > 0 {
                    key[n] = (v, wt);
                    n += 1;
                }
            }
            key[..n].sort_unstable();
            *ids.entry(key).or_insert_with(|| {
                let mut p = nalgebra::Vector3::zeros();
                for &(v, wt) in &key[..n] {
                    p += mesh.vertices[v as usize].coords * wt as f64;
                }
                out.vertices.push(Point3::from(p / m as f64));
                (out.vertices.len() - 1) as u32
            })
        };
        for i in 0..m {
            for j in 0..m - i {
                let (a, b, c) = (vertex(i, j), vertex(i + 1, j), vertex(i, j + 1));
                out.triangles.push([a, b, c]);
                if i + j + 1 < m {
                    let d = vertex(i + 1, j + 1);
                    out.triangles.push([b, d, c]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests_support::box_mesh;
    use crate::mesh::{validate, MassProperties};
    use nalgebra::Vector3;

    #[test]
    fn the_division_nearest_the_target() {
        // el has 20 triangles: 1k -> m = 7 (980), 500k -> 158 (499,280).
        assert_eq!(division_for(20, 1_000), 7);
        assert_eq!(division_for(20, 5_000), 16);
        assert_eq!(division_for(20, 500_000), 158);
        assert_eq!(division_for(20, 5), 1);
        assert_eq!(division_for(0, 100), 1);
        assert_eq!(division_for(12, 12 * 9), 3);
    }

    #[test]
    fn a_refined_box_is_the_same_closed_solid() {
        let bx = box_mesh(0.03, 0.05, 0.07, Vector3::new(0.01, 0.0, -0.02));
        let before = MassProperties::of(&bx);
        for m in [1u32, 2, 5] {
            let r = subdivide(&bx, m);
            assert_eq!(r.triangles.len(), bx.triangles.len() * (m * m) as usize);
            // A closed genus-0 triangle mesh: V = 2 + F / 2 (Euler), so every edge point is
            // shared by the triangles on both sides.
            assert_eq!(r.vertices.len(), 2 + r.triangles.len() / 2, "m = {m}");
            let v = validate(r.clone()).expect("the refined box is a valid closed solid");
            assert!(!v.flipped, "orientation kept");
            let after = MassProperties::of(&r);
            assert!((after.volume - before.volume).abs() < 1e-12 * before.volume.max(1.0));
            assert!((after.centre_of_mass - before.centre_of_mass).norm() < 1e-12);
            // Same bounding box, same area.
            assert_eq!(r.aabb(), bx.aabb());
            let area = |x: &Mesh| (0..x.triangles.len()).map(|t| x.area(t)).sum::<f64>();
            assert!((area(&r) - area(&bx)).abs() < 1e-12);
        }
    }

    #[test]
    fn the_new_vertices_lie_on_the_faces() {
        let bx = box_mesh(0.02, 0.02, 0.02, Vector3::zeros());
        let r = subdivide(&bx, 4);
        for v in &r.vertices {
            let on_face = [v.x, v.y, v.z]
                .iter()
                .any(|c| (c.abs() - 0.01).abs() < 1e-15);
            assert!(on_face, "{v:?} is off the box's faces");
        }
    }
}
