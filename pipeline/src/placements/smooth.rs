//! Tessellated surfaces of revolution on the convex hull: rings of sliver facets that stand for
//! one smooth support (the lid's cone from its knob's rim to its own rim, a tube's side).
//!
//! A ring is a set of hull facets, each linked to another by an edge blunter than
//! `plane_curved_angle`, whose normals all make the same angle with one axis and whose normal
//! lines all meet that axis: the faceted image of a cone or a cylinder (a cylinder is the cone of
//! angle 90°). The smooth surface touches a tangent plane along a generator (a segment in the
//! meridian plane of the normal), not over a facet: a pose on a ring is judged on that segment
//! ([`generator_margin`]), and rolling about the axis is neutral when the centre of mass is on it.

use super::facets::Facet;
use super::Part;
use crate::geom2d::{self, P2};
use regrasp_query::math::{Matrix3, Point3, Real, Vector3};

/// A ring of facets approximating a surface of revolution.
#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    /// Its facets (indices into [`Part::facets`]), in order of angle about the axis.
    pub members: Vec<u32>,
    /// A point of the axis, object frame, m.
    pub point: Point3,
    /// The axis's unit direction.
    pub axis: Vector3,
}

/// Normals on one cone about the axis: their cosines with it agree to this.
const CONE_TOL: Real = 1e-4;
/// Normal lines meet the axis, and the centre of mass is on it, within this times the part's size.
const LINE_TOL: Real = 1e-4;

/// The rings of `part`: facets linked by hull edges blunter than `curved` (rad) whose normals lie
/// on one cone about an axis that all their normal lines meet. Rings have at least three facets;
/// facets in none are flat (or part of a curved surface that is not one of revolution).
pub fn rings(part: &Part, curved: Real) -> Vec<Ring> {
    let facets = &part.facets;
    let blunt = |f: usize, g: usize| facets[f].normal.dot(&facets[g].normal) > curved.cos();
    let links: Vec<(usize, usize)> = facets
        .iter()
        .enumerate()
        .flat_map(|(f, facet)| {
            facet
                .neighbours
                .iter()
                .flatten()
                .map(move |&g| (f, g as usize))
                .filter(|&(f, g)| f < g)
        })
        .filter(|&(f, g)| blunt(f, g))
        .collect();
    let mut out = Vec::new();
    // A connected curved region first, then its parts of one cone angle about its axis (a
    // stepped shaft's collar and the cones beside it share an axis, not an angle).
    for region in components(facets.len(), &links, |_, _| true) {
        if region.len() < 3 {
            continue;
        }
        let Some(axis) = cone_axis(facets, &region) else {
            continue;
        };
        let k: Vec<Real> = facets.iter().map(|f| f.normal.dot(&axis)).collect();
        let inside: Vec<bool> = (0..facets.len()).map(|i| region.contains(&i)).collect();
        let same_cone = |f: usize, g: usize| inside[f] && inside[g] && (k[f] - k[g]).abs() < 1e-3;
        for group in components(facets.len(), &links, same_cone) {
            if group.len() >= 3 {
                if let Some(ring) = fit_ring(part, &group) {
                    out.push(ring);
                }
            }
        }
    }
    out
}

/// Connected components (of at least two facets) of the links that `keep` accepts, each sorted,
/// in order of their first facet.
fn components(
    n: usize,
    links: &[(usize, usize)],
    keep: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for &(f, g) in links.iter().filter(|&&(f, g)| keep(f, g)) {
        let (a, b) = (root(&mut parent, f), root(&mut parent, g));
        parent[a.max(b)] = a.min(b);
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..n {
        let r = root(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    groups.into_values().filter(|g| g.len() >= 2).collect()
}

/// The axis about which the members' normals spread least: the eigenvector of the least
/// eigenvalue of their covariance (normals on a cone about `a` differ only across `a`). None when
/// the normals do not spread in two directions (they must go round some of the axis).
fn cone_axis(facets: &[Facet], members: &[usize]) -> Option<Vector3> {
    let n = members.len() as Real;
    let mean: Vector3 = members.iter().map(|&i| facets[i].normal).sum::<Vector3>() / n;
    let mut cov = Matrix3::zeros();
    for &i in members {
        let d = facets[i].normal - mean;
        cov += d * d.transpose();
    }
    let eig = nalgebra::SymmetricEigen::new(cov / n);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    if eig.eigenvalues[order[1]] < 1e-6 {
        return None;
    }
    let a: Vector3 = eig.eigenvectors.column(order[0]).into();
    // A canonical sign, so that the ring does not depend on the eigen solver's.
    let sign = if a.z.abs() > 1e-9 {
        a.z.signum()
    } else if a.y.abs() > 1e-9 {
        a.y.signum()
    } else {
        a.x.signum()
    };
    Some(a * sign)
}

/// A ring from `group` when its normals lie on one cone about its axis and their normal lines
/// (through the facets' centroids) meet that axis.
fn fit_ring(part: &Part, group: &[usize]) -> Option<Ring> {
    let facets = &part.facets;
    let axis = cone_axis(facets, group)?;
    let k: Vec<Real> = group.iter().map(|&i| facets[i].normal.dot(&axis)).collect();
    let mean_k = k.iter().sum::<Real>() / k.len() as Real;
    if k.iter().any(|v| (v - mean_k).abs() > CONE_TOL) {
        return None;
    }
    // In the plane across the axis each normal line is a line through the projected centroid
    // along the projected normal; the axis is their common point (least squares).
    let (u, v) = basis_across(&axis);
    let mut a = nalgebra::Matrix2::<Real>::zeros();
    let mut b = nalgebra::Vector2::<Real>::zeros();
    let lines: Vec<([Real; 2], [Real; 2])> = group
        .iter()
        .map(|&i| {
            let c = centroid(part, &facets[i]).coords;
            let n = facets[i].normal;
            let d = nalgebra::Vector2::new(n.dot(&u), n.dot(&v)).normalize();
            ([c.dot(&u), c.dot(&v)], [d.x, d.y])
        })
        .collect();
    for (p, d) in &lines {
        // Distance² to the line: |(I - d dᵀ)(q - p)|².
        let d = nalgebra::Vector2::new(d[0], d[1]);
        let m = nalgebra::Matrix2::identity() - d * d.transpose();
        a += m;
        b += m * nalgebra::Vector2::new(p[0], p[1]);
    }
    let q = a.try_inverse()? * b;
    let off_line =
        |(p, d): &([Real; 2], [Real; 2])| ((q.x - p[0]) * d[1] - (q.y - p[1]) * d[0]).abs();
    if lines.iter().map(off_line).fold(0.0, Real::max) > LINE_TOL * part.size {
        return None;
    }
    let point = Point3::from(u * q.x + v * q.y);
    let angle = |i: &u32| {
        let n = facets[*i as usize].normal;
        n.dot(&v).atan2(n.dot(&u))
    };
    let mut members: Vec<u32> = group.iter().map(|&i| i as u32).collect();
    members.sort_by(|i, j| angle(i).total_cmp(&angle(j)).then(i.cmp(j)));
    Some(Ring {
        members,
        point,
        axis,
    })
}

/// An orthonormal pair across `a`.
fn basis_across(a: &Vector3) -> (Vector3, Vector3) {
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = helper.cross(a).normalize();
    (u, a.cross(&u))
}

/// The mean of a facet's corners.
fn centroid(part: &Part, facet: &Facet) -> Point3 {
    let corners = facet.corners(&part.hull);
    Point3::from(corners.iter().map(|p| p.coords).sum::<Vector3>() / corners.len() as Real)
}

impl Ring {
    /// Distance of `p` from the axis, m.
    pub fn distance(&self, p: &Point3) -> Real {
        let d = p - self.point;
        (d - self.axis * d.dot(&self.axis)).norm()
    }

    /// Where rolling on the ring turns the part: the horizontal distance, with the part resting
    /// on `facet`, from the centre of mass to the point where the axis meets the table
    /// (infinite for a cylinder, whose axis is level). Rolling about a cone's axis turns the
    /// part about the vertical through that point.
    pub fn roll_radius(&self, part: &Part, facet: &Facet) -> Real {
        let n = facet.normal;
        let along = n.dot(&self.axis);
        if along.abs() < 1e-9 {
            return Real::INFINITY;
        }
        let t = (facet.offset - n.dot(&self.point.coords)) / along;
        let apex = self.point + self.axis * t;
        let d = apex - part.centre_of_mass;
        (d - n * d.dot(&n)).norm()
    }
}

/// The stability margin of the smooth support a ring facet stands for: the smooth surface
/// touches the facet's plane along the generator through the projected centre of mass (the
/// meridian direction, the axis projected onto the plane); the margin is the distance from the
/// projection to the nearer end of that segment within the facet's polygon, over the height of
/// the centre of mass. Negative when the projection is outside the polygon. Across the
/// generator the smooth surface has no margin: rolling is neutral ([`Ring`]).
pub fn generator_margin(part: &Part, ring: &Ring, facet: &Facet) -> Real {
    let c = part.centre_of_mass.coords;
    let height = facet.offset - facet.normal.dot(&c);
    let (u, v) = facet.basis();
    let g = ring.axis - facet.normal * ring.axis.dot(&facet.normal);
    let g = if g.norm() > 1e-9 { g.normalize() } else { u };
    let poly = facet.polygon_2d(&part.hull);
    let reach = geom2d::chord_reach(
        &poly,
        P2::new(u.dot(&c), v.dot(&c)),
        P2::new(u.dot(&g), v.dot(&g)),
    );
    reach / height
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests::part_of;
    use crate::placements::tests_support::stepped_cylinder;
    use crate::placements::{plane_outcomes, FacetOutcome, Origin, PlacementParams};

    /// A pot lid of 64-gons: a disc 120 mm across and 10 mm thick under a knob 24 mm across, 25
    /// mm tall. Its hull has two rings: the disc's rim (a cylinder: standing on it the lid rolls
    /// away) and the cone from the knob's top rim to the disc's top rim, tilted atan(25 / 48) =
    /// 27.5 deg, on which the lid rests and rolls in place about its knob.
    #[test]
    fn a_lid_rests_tilted_on_its_knob_and_rim_at_sampled_rolls_and_rolls_away_on_its_rim() {
        let lid = part_of(&stepped_cylinder(
            &[(0.06, 0.0, 0.01), (0.012, 0.01, 0.035)],
            64,
        ));
        let found = rings(&lid, 20f64.to_radians());
        assert_eq!(found.len(), 2);
        for r in &found {
            assert_eq!(r.members.len(), 64);
            assert!(r.axis.cross(&Vector3::z()).norm() < 1e-9, "{:?}", r.axis);
            assert!(r.distance(&lid.centre_of_mass) < 1e-12);
        }
        for samples in [3usize, 5] {
            let params = PlacementParams {
                plane_roll_samples: samples as f64,
                ..Default::default()
            };
            let (placed, outcomes, stats) = plane_outcomes(&lid, &params);
            assert_eq!(
                placed.len(),
                2 + samples,
                "the base, the knob's top and the tilted rolls"
            );
            assert_eq!(stats.rejected_rolls_away, 64);
            assert_eq!(stats.roll_copies as usize, 64 - samples);
            let tilted: Vec<&Facet> = placed
                .iter()
                .filter_map(|p| match p.origin {
                    Origin::Facet { facet } => Some(&lid.facets[facet as usize]),
                    _ => None,
                })
                .filter(|f| f.normal.z.abs() < 0.99)
                .collect();
            assert_eq!(tilted.len(), samples);
            for f in &tilted {
                let tilt = f.normal.z.acos().to_degrees();
                assert!(
                    (tilt - (25.0f64 / 48.0).atan().to_degrees()).abs() < 0.1,
                    "{tilt}"
                );
            }
            // Evenly spaced about the axis: each next sample 360 / samples deg on, up to a facet.
            let mut angles: Vec<Real> = tilted
                .iter()
                .map(|f| f.normal.y.atan2(f.normal.x).to_degrees())
                .collect();
            angles.sort_by(Real::total_cmp);
            for i in 0..samples {
                let turn = (angles[(i + 1) % samples] - angles[i]).rem_euclid(360.0);
                assert!(
                    (turn - 360.0 / samples as f64).abs() < 360.0 / 64.0 + 1e-6,
                    "{angles:?}"
                );
            }
            // Every rolled copy names a kept facet of the same ring.
            for o in &outcomes {
                if let FacetOutcome::RollCopy { of } = o {
                    assert!(matches!(outcomes[*of as usize], FacetOutcome::Kept(_)));
                }
            }
        }
        // Judged as flat facets the tilted slivers fail the margin (0.023 on the lid of the
        // paper's objects): only the base and the knob's top.
        let flat = PlacementParams {
            plane_curved_angle: 0.0,
            ..Default::default()
        };
        assert_eq!(plane_outcomes(&lid, &flat).0.len(), 2);
    }

    /// A shank alone (a 24-gon cylinder): lying on its side it rolls away, whatever the margin of
    /// the facet; standing on its ends it stays. The smooth margin along the side is half its
    /// length over its radius.
    #[test]
    fn a_cylinder_rolls_away_on_its_side() {
        let c = part_of(&stepped_cylinder(&[(0.004, 0.0, 0.06)], 24));
        let found = rings(&c, 20f64.to_radians());
        assert_eq!(found.len(), 1);
        let f = &c.facets[found[0].members[0] as usize];
        assert_eq!(found[0].roll_radius(&c, f), Real::INFINITY);
        let m = generator_margin(&c, &found[0], f);
        assert!((m - 0.03 / (0.004 * (PI_24).cos())).abs() < 1e-6, "{m}");
        let (placed, _, stats) = plane_outcomes(&c, &PlacementParams::default());
        assert_eq!((placed.len(), stats.rejected_rolls_away), (2, 24));
    }

    const PI_24: Real = std::f64::consts::PI / 24.0;
}
