//! The part as the stage sees it: its mesh, centre of mass, convex hull and hull facets, computed
//! once and shared by the three supports.

use super::facets::{merge_facets, Facet};
use super::hull::{convex_hull, Hull};
use super::{PlacementError, PlacementParams};
use crate::mesh::{MassProperties, Mesh};
use regrasp_query::math::{Point3, Real};

/// A part prepared for placement.
#[derive(Clone, Debug)]
pub struct Part {
    /// The mesh, object frame, m (closed and outward, as after `mesh::validate`).
    pub mesh: Mesh,
    /// The solid's centre of mass, object frame, m.
    pub centre_of_mass: Point3,
    /// The solid's volume, m³ (its mass is this times `PlacementParams::density`).
    pub volume: Real,
    /// The convex hull of the mesh's vertices.
    pub hull: Hull,
    /// The hull's facets (coplanar hull triangles merged).
    pub facets: Vec<Facet>,
    /// The bounding-box diagonal, m: the length scale of tolerances and torques.
    pub size: Real,
    /// The mesh's feature edges as vertex index pairs (low, high), sorted: its unique edges but
    /// those between two coplanar triangles, which lie inside a flat face (a subdivided or
    /// fan-triangulated face has many), where the pin's first contact never needs them: a
    /// vertical cylinder first touches a flat face on the face's boundary (or all along it,
    /// where the boundary's contacts bound the interior's), and the face's cut by the pin's top
    /// comes from its triangles.
    pub feature_edges: Vec<[u32; 2]>,
}

impl Part {
    /// Prepares `mesh` with its mass properties.
    ///
    /// Errors when the mesh spans no volume, or the centre of mass is not strictly inside the
    /// hull (mass properties of another mesh, or an inside-out mesh).
    pub fn new(
        mesh: &Mesh,
        mass: &MassProperties,
        params: &PlacementParams,
    ) -> Result<Part, PlacementError> {
        params.validate()?;
        let hull = convex_hull(&mesh.vertices)?;
        let facets = merge_facets(&hull, params.facet_offset);
        let c = mass.centre_of_mass;
        let (lo, hi) = mesh.aabb();
        let size = (hi - lo).norm();
        let inside = facets
            .iter()
            .all(|f| f.offset - f.normal.dot(&c.coords) > 1e-9 * size);
        let positive = mass.volume > 0.0; // false for NaN too
        if !positive || !inside {
            return Err(PlacementError::BadMass {
                volume: mass.volume,
                x: c.x,
                y: c.y,
                z: c.z,
            });
        }
        let feature_edges = feature_edges(mesh);
        Ok(Part {
            mesh: mesh.clone(),
            centre_of_mass: c,
            volume: mass.volume,
            hull,
            facets,
            size,
            feature_edges,
        })
    }
}

/// The unique edges of `mesh` that are not between exactly two coplanar triangles, sorted.
fn feature_edges(mesh: &Mesh) -> Vec<[u32; 2]> {
    let normal = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        (b - a).cross(&(c - a)).normalize()
    };
    let mut sides: Vec<([u32; 2], u32)> = mesh
        .triangles
        .iter()
        .enumerate()
        .flat_map(|(k, t)| {
            (0..3).map(move |i| {
                (
                    [t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3])],
                    k as u32,
                )
            })
        })
        .collect();
    sides.sort_unstable();
    let mut out = Vec::new();
    for run in sides.chunk_by(|a, b| a.0 == b.0) {
        let flat = match run {
            [(_, s), (_, t)] => {
                normal(&mesh.triangles[*s as usize]).dot(&normal(&mesh.triangles[*t as usize]))
                    > 1.0 - 1e-12
            }
            _ => false,
        };
        if !flat {
            out.push(run[0].0);
        }
    }
    out
}
