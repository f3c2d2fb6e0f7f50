//! Plane placements: the part resting on one facet of its convex hull on the table.

use super::facets::Facet;
use super::plane2d;
use super::{Origin, Part, Placement, PlacementParams, Support};
use regrasp_query::math::{Matrix3, Pose, Quat, Real, Vector3};

/// Counts of the plane placement search.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PlaneStats {
    /// Hull facets considered.
    pub facets: u64,
    /// Facets on which the centre of mass projects outside (or on the boundary).
    pub rejected_outside: u64,
    /// Facets with the projection inside but a margin below `plane_min_margin`.
    pub rejected_margin: u64,
    /// Placements kept.
    pub kept: u64,
}

/// The stability margin of a facet: (signed distance from the projected centre of mass to the
/// facet polygon's boundary, positive inside) / (height of the centre of mass above the facet).
pub fn facet_margin(part: &Part, facet: &Facet) -> Real {
    let c = part.centre_of_mass.coords;
    let height = facet.offset - facet.normal.dot(&c);
    let (u, v) = facet.basis();
    let d =
        plane2d::signed_boundary_distance(&facet.polygon_2d(&part.hull), [u.dot(&c), v.dot(&c)]);
    d / height
}

/// The rotation taking object vectors to the station: the unit vector `down` exactly to -z, and
/// `edge` (nearly perpendicular to it: a facet edge, whose facets' planes are merged within a
/// tolerance) to +x after removing its component along `down`.
pub(crate) fn rotation_edge_down(edge: &Vector3, down: &Vector3) -> Quat {
    let edge = (edge - down * edge.dot(down)).normalize();
    let m = Matrix3::from_rows(&[
        edge.transpose(),
        edge.cross(down).transpose(),
        (-down).transpose(),
    ]);
    Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m))
}

/// The pose of the part lying on `facet`: the facet on the table (z = 0), the centre of mass
/// above the station origin, the facet's longest edge (the first one, on ties) along +x.
pub fn facet_pose(part: &Part, facet: &Facet) -> Pose {
    let corners = facet.corners(&part.hull);
    let m = corners.len();
    let mut longest = (0, 0.0);
    for i in 0..m {
        let len = (corners[(i + 1) % m] - corners[i]).norm();
        if len > longest.1 + 1e-12 * part.size {
            longest = (i, len);
        }
    }
    let edge = (corners[(longest.0 + 1) % m] - corners[longest.0]).normalize();
    let q = rotation_edge_down(&edge, &facet.normal);
    let rc = q * part.centre_of_mass.coords;
    Pose::from_parts(nalgebra::Translation3::new(-rc.x, -rc.y, facet.offset), q)
}

/// The plane placements of `part`, in facet order, with their margins.
///
/// A facet is a placement when the centre of mass projects strictly inside its polygon and the
/// margin ([`facet_margin`]) is at least `params.plane_min_margin`.
pub fn plane_placements(part: &Part, params: &PlacementParams) -> (Vec<Placement>, PlaneStats) {
    let mut stats = PlaneStats {
        facets: part.facets.len() as u64,
        ..Default::default()
    };
    let mut out = Vec::new();
    for (i, facet) in part.facets.iter().enumerate() {
        let margin = facet_margin(part, facet);
        let inside = margin > 0.0; // false for NaN too
        if !inside {
            stats.rejected_outside += 1;
        } else if margin < params.plane_min_margin {
            stats.rejected_margin += 1;
        } else {
            out.push(Placement {
                support: Support::Plane,
                station_t_object: facet_pose(part, facet),
                stability: Some(margin),
                origin: Origin::Facet { facet: i as u32 },
            });
        }
    }
    stats.kept = out.len() as u64;
    (out, stats)
}
