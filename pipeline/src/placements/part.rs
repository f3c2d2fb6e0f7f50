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
    /// The mesh's unique edges as vertex index pairs (low, high), sorted.
    pub edges: Vec<[u32; 2]>,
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
        let mut edges: Vec<[u32; 2]> = mesh
            .triangles
            .iter()
            .flat_map(|t| (0..3).map(move |i| [t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3])]))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        Ok(Part {
            mesh: mesh.clone(),
            centre_of_mass: c,
            volume: mass.volume,
            hull,
            facets,
            size,
            edges,
        })
    }
}
