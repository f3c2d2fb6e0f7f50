//! Validation of a loaded mesh: finite, non-degenerate, closed, consistently and outwardly oriented.

use super::{MassProperties, Mesh};
use std::cmp::Ordering;
use std::collections::HashMap;

/// A defect that makes a mesh unusable as a solid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshDefect {
    /// No triangles at all.
    #[error("the mesh has no triangles")]
    Empty,
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate ({x}, {y}, {z})")]
    NonFinite {
        /// The vertex index.
        vertex: usize,
        /// Its coordinates.
        x: f64,
        /// y.
        y: f64,
        /// z.
        z: f64,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {vertex}, but there are only {count} vertices")]
    BadIndex {
        /// The triangle index.
        triangle: usize,
        /// The bad vertex index.
        vertex: u32,
        /// The number of vertices.
        count: usize,
    },
    /// A triangle has (almost) no area.
    #[error(
        "triangle {triangle} is degenerate (area {area:.3e} m², repeated or collinear corners)"
    )]
    Degenerate {
        /// The triangle index.
        triangle: usize,
        /// Its area.
        area: f64,
    },
    /// An edge is not shared by exactly two triangles: the surface has a hole or a fin.
    #[error("the mesh is not closed: edge between vertices {a} and {b} belongs to {count} triangle(s), not 2")]
    Open {
        /// One end of the edge.
        a: u32,
        /// The other end.
        b: u32,
        /// How many triangles use it.
        count: usize,
    },
    /// An edge is shared by more than two triangles: solids touching along an edge (two cubes
    /// sharing one), or a fin; the surface is not a 2-manifold.
    #[error("the mesh is non-manifold: edge between vertices {a} and {b} belongs to {count} triangles (a closed solid has 2 per edge; solids touching along an edge?)")]
    NonManifold {
        /// One end of the edge.
        a: u32,
        /// The other end.
        b: u32,
        /// How many triangles use it.
        count: usize,
    },
    /// Two triangles sharing an edge run it the same way: their windings disagree.
    #[error("triangles are not consistently oriented: edge {a}->{b} is used twice in the same direction")]
    Inconsistent {
        /// One end of the edge.
        a: u32,
        /// The other end.
        b: u32,
    },
    /// The enclosed volume is (almost) zero.
    #[error("the mesh encloses no volume ({volume:.3e} m³)")]
    NoVolume {
        /// The signed volume.
        volume: f64,
    },
}

/// A validated mesh, with what validation had to change.
#[derive(Clone, Debug)]
pub struct Validated {
    /// The mesh, outward-oriented.
    pub mesh: Mesh,
    /// Mass properties of the solid.
    pub mass: MassProperties,
    /// True when the mesh was inside out and has been flipped.
    pub flipped: bool,
}

/// Checks `mesh` and returns it outward-oriented, or its first defect.
///
/// An inside-out mesh (negative volume) is flipped, and `flipped` says so, so that the caller can
/// warn. Degeneracy is judged relative to the mesh size: a triangle whose area is below 1e-12 of the
/// squared bounding-box diagonal is degenerate.
pub fn validate(mut mesh: Mesh) -> Result<Validated, MeshDefect> {
    if mesh.triangles.is_empty() {
        return Err(MeshDefect::Empty);
    }
    for (i, v) in mesh.vertices.iter().enumerate() {
        if !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite()) {
            return Err(MeshDefect::NonFinite {
                vertex: i,
                x: v.x,
                y: v.y,
                z: v.z,
            });
        }
    }
    let count = mesh.vertices.len();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if let Some(&v) = tri.iter().find(|&&v| v as usize >= count) {
            return Err(MeshDefect::BadIndex {
                triangle: t,
                vertex: v,
                count,
            });
        }
    }
    let (lo, hi) = mesh.aabb();
    let min_area = 1e-12 * (hi - lo).norm_squared();
    for t in 0..mesh.triangles.len() {
        let area = mesh.area(t);
        let [a, b, c] = mesh.triangles[t];
        if a == b || b == c || a == c || area.partial_cmp(&min_area) != Some(Ordering::Greater) {
            return Err(MeshDefect::Degenerate { triangle: t, area });
        }
    }
    check_edges(&mesh)?;
    let mut mass = MassProperties::of(&mesh);
    let scale = (hi - lo).norm().powi(3);
    if mass.volume.abs() < 1e-9 * scale {
        return Err(MeshDefect::NoVolume {
            volume: mass.volume,
        });
    }
    let flipped = mass.volume < 0.0;
    if flipped {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
        mass = MassProperties::of(&mesh);
    }
    Ok(Validated {
        mesh,
        mass,
        flipped,
    })
}

/// Every undirected edge in exactly two triangles, run once in each direction.
fn check_edges(mesh: &Mesh) -> Result<(), MeshDefect> {
    // (low, high) -> (uses low->high, uses high->low)
    let mut edges: HashMap<(u32, u32), (usize, usize)> =
        HashMap::with_capacity(mesh.triangles.len() * 2);
    for tri in &mesh.triangles {
        for i in 0..3 {
            let (a, b) = (tri[i], tri[(i + 1) % 3]);
            let e = edges.entry((a.min(b), a.max(b))).or_insert((0, 0));
            if a < b {
                e.0 += 1;
            } else {
                e.1 += 1;
            }
        }
    }
    // Report the lowest offending edge so the message is the same on every run.
    let mut bad: Vec<_> = edges
        .iter()
        .filter(|(_, &(f, r))| f + r != 2 || f != 1)
        .collect();
    bad.sort_unstable_by_key(|(k, _)| **k);
    if let Some((&(a, b), &(f, r))) = bad.first() {
        if f + r > 2 {
            return Err(MeshDefect::NonManifold { a, b, count: f + r });
        }
        if f + r != 2 {
            return Err(MeshDefect::Open { a, b, count: f + r });
        }
        return Err(MeshDefect::Inconsistent { a, b });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests_support::box_mesh;
    use regrasp_query::math::Vector3;

    fn cube() -> Mesh {
        box_mesh(0.03, 0.04, 0.05, Vector3::zeros())
    }

    #[test]
    fn a_box_is_valid_and_not_flipped() {
        let v = validate(cube()).unwrap();
        assert!(!v.flipped);
        assert!((v.mass.volume - 0.03 * 0.04 * 0.05).abs() < 1e-12);
    }

    #[test]
    fn two_cubes_sharing_an_edge_are_non_manifold_not_open() {
        let a = cube();
        let b = box_mesh(0.03, 0.04, 0.05, Vector3::new(0.03, 0.04, 0.0));
        // Weld the second cube's corners onto the first's where they coincide.
        let mut m = a.clone();
        let mut map = Vec::new();
        for v in &b.vertices {
            match m.vertices.iter().position(|w| (w - v).norm() < 1e-12) {
                Some(i) => map.push(i as u32),
                None => {
                    m.vertices.push(*v);
                    map.push(m.vertices.len() as u32 - 1);
                }
            }
        }
        assert_eq!(
            m.vertices.len(),
            14,
            "the cubes share exactly one edge (two corners)"
        );
        m.triangles
            .extend(b.triangles.iter().map(|t| t.map(|i| map[i as usize])));
        let e = validate(m).unwrap_err();
        assert!(matches!(e, MeshDefect::NonManifold { count: 4, .. }), "{e}");
        assert!(
            e.to_string().contains("non-manifold") && !e.to_string().contains("not closed"),
            "{e}"
        );
    }

    #[test]
    fn an_inside_out_box_is_flipped() {
        let mut m = cube();
        for t in &mut m.triangles {
            t.swap(0, 1);
        }
        let v = validate(m).unwrap();
        assert!(v.flipped);
        assert!(v.mass.volume > 0.0);
    }

    #[test]
    fn each_defect_is_reported() {
        let mut open = cube();
        open.triangles.pop();
        assert!(matches!(
            validate(open),
            Err(MeshDefect::Open { count: 1, .. })
        ));

        let mut nan = cube();
        nan.vertices[3].y = f64::NAN;
        assert!(matches!(
            validate(nan),
            Err(MeshDefect::NonFinite { vertex: 3, .. })
        ));

        let mut flipped_one = cube();
        flipped_one.triangles[0].swap(1, 2);
        assert!(matches!(
            validate(flipped_one),
            Err(MeshDefect::Inconsistent { .. })
        ));

        let mut degenerate = cube();
        degenerate.triangles[0] = [0, 0, 1];
        assert!(matches!(
            validate(degenerate),
            Err(MeshDefect::Degenerate { triangle: 0, .. })
        ));

        let mut bad_index = cube();
        bad_index.triangles[5][2] = 99;
        assert!(matches!(
            validate(bad_index),
            Err(MeshDefect::BadIndex { vertex: 99, .. })
        ));

        assert_eq!(validate(Mesh::default()).unwrap_err(), MeshDefect::Empty);
    }
}
