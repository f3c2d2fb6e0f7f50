//! Plane placements: the part resting on one facet of its convex hull on the table.

use super::facets::Facet;
use super::smooth;
use super::{Origin, Part, Placement, PlacementParams, Support};
use crate::geom2d::{self, P2};
use regrasp_query::math::{Matrix3, Pose, Quat, Real, Vector3};
use std::cmp::Ordering;

/// Counts of the plane placement search.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PlaneStats {
    /// Hull facets considered.
    pub facets: u64,
    /// Facets on which the centre of mass projects outside (or on the boundary).
    pub rejected_outside: u64,
    /// Facets with the projection inside but a margin below `plane_min_margin` (on a ring, the
    /// margin along its line of contact).
    pub rejected_margin: u64,
    /// Facets of rings whose rolling carries the part away ([`FacetOutcome::RollsAway`]).
    pub rejected_rolls_away: u64,
    /// Facets of rings that are another kept facet's pose rolled ([`FacetOutcome::RollCopy`]).
    pub roll_copies: u64,
    /// Facets judged on a ring's smooth support (kept or not).
    pub ring_facets: u64,
    /// Placements kept.
    pub kept: u64,
}

/// What became of one hull facet as a resting pose on the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FacetOutcome {
    /// A plane placement: the index among the plane placements.
    Kept(u32),
    /// The centre of mass projects outside the facet (or, on a ring, beyond its line of contact).
    Outside,
    /// Inside, with a margin below `plane_min_margin`.
    Margin,
    /// A facet of a ring with the centre of mass on its axis, where rolling is neutral, and the
    /// axis meets the table farther than the part's size from the centre of mass (a cylinder's
    /// never does): nudged, the part rolls away from the spot.
    RollsAway,
    /// The same resting pose as the kept facet `of` (a facet index), rolled about the ring's axis:
    /// not sampled (`plane_roll_samples`).
    RollCopy {
        /// The kept facet it is a rolled copy of.
        of: u32,
    },
}

/// The stability margin of a facet: (signed distance from the projected centre of mass to the
/// facet polygon's boundary, positive inside) / (height of the centre of mass above the facet).
pub fn facet_margin(part: &Part, facet: &Facet) -> Real {
    let c = part.centre_of_mass.coords;
    let height = facet.offset - facet.normal.dot(&c);
    let (u, v) = facet.basis();
    let d = geom2d::signed_boundary_distance(
        &facet.polygon_2d(&part.hull),
        P2::new(u.dot(&c), v.dot(&c)),
    );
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
/// A flat facet is a placement when the centre of mass projects strictly inside its polygon and
/// the margin ([`facet_margin`]) is at least `params.plane_min_margin`. A facet of a ring (a
/// tessellated surface of revolution, [`smooth::rings`]) is judged on the smooth surface: when the
/// centre of mass is on the ring's axis, rolling is neutral and the pose is kept only where the
/// part rolls in place (the axis meets the table within the part's size), with the margin along
/// its line of contact ([`smooth::generator_margin`]) at least `plane_min_margin`; of a ring's
/// kept facets, `plane_roll_samples` evenly spaced about the axis are placements and the others
/// are their rolled copies. A ring whose axis misses the centre of mass is judged facet by facet.
pub fn plane_placements(part: &Part, params: &PlacementParams) -> (Vec<Placement>, PlaneStats) {
    let (placements, _, stats) = plane_outcomes(part, params);
    (placements, stats)
}

/// [`plane_placements`] with the outcome of every facet (indexed as [`Part::facets`]).
pub fn plane_outcomes(
    part: &Part,
    params: &PlacementParams,
) -> (Vec<Placement>, Vec<FacetOutcome>, PlaneStats) {
    let mut stats = PlaneStats {
        facets: part.facets.len() as u64,
        ..Default::default()
    };
    // Each facet's margin, and for a ring's facets the ring.
    let mut margin: Vec<Real> = part.facets.iter().map(|f| facet_margin(part, f)).collect();
    let mut outcome: Vec<Option<FacetOutcome>> = vec![None; part.facets.len()];
    let curved = params.plane_curved_angle.to_radians();
    let rings = if curved > 0.0 {
        smooth::rings(part, curved)
    } else {
        Vec::new()
    };
    let mut sampled_of: Vec<Option<u32>> = vec![None; part.facets.len()];
    for ring in &rings {
        if ring.distance(&part.centre_of_mass) > 1e-4 * part.size {
            continue; // not neutral: its facets are judged as flat ones
        }
        let mut resting = Vec::new();
        for &f in &ring.members {
            let facet = &part.facets[f as usize];
            stats.ring_facets += 1;
            margin[f as usize] = smooth::generator_margin(part, ring, facet);
            if ring.roll_radius(part, facet) > part.size {
                outcome[f as usize] = Some(FacetOutcome::RollsAway);
            } else if margin[f as usize] >= params.plane_min_margin {
                resting.push(f);
            }
        }
        // Evenly spaced about the axis: the members are in order of angle.
        let n = resting.len();
        let samples = (params.plane_roll_samples as usize).clamp(1, n.max(1));
        let picked: Vec<usize> = (0..samples).map(|i| i * n / samples).collect();
        for (j, &f) in resting.iter().enumerate() {
            // The nearest sample below it (the first wraps from the last).
            let s = picked
                .iter()
                .rev()
                .find(|&&p| p <= j)
                .copied()
                .unwrap_or(picked[0]);
            if s != j {
                sampled_of[f as usize] = Some(resting[s]);
            }
        }
    }
    let mut out = Vec::new();
    for (i, facet) in part.facets.iter().enumerate() {
        let m = margin[i];
        let o = match (outcome[i], sampled_of[i]) {
            (Some(o), _) => o,
            (None, Some(of)) => FacetOutcome::RollCopy { of },
            // Not above 0, NaN included.
            (None, None) if m.partial_cmp(&0.0) != Some(Ordering::Greater) => FacetOutcome::Outside,
            (None, None) if m < params.plane_min_margin => FacetOutcome::Margin,
            (None, None) => {
                out.push(Placement {
                    support: Support::Plane,
                    station_t_object: facet_pose(part, facet),
                    stability: Some(m),
                    origin: Origin::Facet { facet: i as u32 },
                });
                FacetOutcome::Kept(out.len() as u32 - 1)
            }
        };
        match o {
            FacetOutcome::Outside => stats.rejected_outside += 1,
            FacetOutcome::Margin => stats.rejected_margin += 1,
            FacetOutcome::RollsAway => stats.rejected_rolls_away += 1,
            FacetOutcome::RollCopy { .. } => stats.roll_copies += 1,
            FacetOutcome::Kept(_) => {}
        }
        outcome[i] = Some(o);
    }
    stats.kept = out.len() as u64;
    (
        out,
        outcome
            .into_iter()
            .map(|o| o.expect("every facet judged"))
            .collect(),
        stats,
    )
}
