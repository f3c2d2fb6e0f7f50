//! Triangle against oriented box: the separating axis theorem over 13 axes (the triangle's
//! normal, the box's 3 face normals and the 9 cross products of their edges).

use super::clearance;
use crate::math::{Matrix3, Point3, Real, Vector3};
use crate::shapes::Obb;

/// Added to each projected box radius (times the axis length) so that rounding cannot produce a
/// false separating axis: it only ever makes the test answer "intersects".
const ROUNDING_GUARD: Real = 1e-12;

/// Whether the triangle `tri` is within `margin` (m) of the box `b` (touching counts).
///
/// Behaviour: at margin 0 exact up to the `1e-12` m guard, which errs towards "intersects"; a
/// degenerate axis (a cross product shorter than 1e-12) never separates. A positive margin grows
/// the box by `margin` along each of its axes, as `obb_obb::intersects` does: never "free" within
/// `margin`, "intersects" up to `margin * sqrt(3)` away.
///
/// Performance: at most 13 axis tests, with early exit; no allocation.
pub fn intersects(tri: &[Point3; 3], b: &Obb, margin: Real) -> bool {
    let axes: Matrix3 = *b.pose.rotation.to_rotation_matrix().matrix();
    let half = b.half.add_scalar(clearance(margin));
    let c = b.pose.translation.vector;
    let v = tri.map(|p| p.coords - c);
    let separated = |axis: Vector3| {
        let len = axis.norm();
        if len < 1e-12 {
            return false;
        }
        let p = v.map(|x| x.dot(&axis));
        let (lo, hi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
        let rad: Real = (0..3)
            .map(|i| half[i] * axes.column(i).dot(&axis).abs())
            .sum::<Real>()
            + ROUNDING_GUARD * len;
        lo > rad || hi < -rad
    };
    let edges = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    if separated(edges[0].cross(&edges[1])) {
        return false;
    }
    for i in 0..3 {
        if separated(axes.column(i).into()) {
            return false;
        }
        for e in &edges {
            if separated(axes.column(i).cross(e)) {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::test_support::Rng;
    use crate::math::Pose;

    fn random_box(rng: &mut Rng, spread: Real) -> Obb {
        let t = Vector3::new(
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
        );
        Obb {
            pose: Pose::new(t, rng.unit_vector() * rng.uniform(0.0, 3.0)),
            half: Vector3::new(
                rng.uniform(0.01, 0.3),
                rng.uniform(0.01, 0.3),
                rng.uniform(0.01, 0.3),
            ),
        }
    }

    /// How far `p` lies outside the box along its worst axis (0 inside).
    fn outside(b: &Obb, p: &Point3) -> Real {
        let l = b.pose.inverse_transform_point(p);
        (0..3)
            .map(|i| (l[i].abs() - b.half[i]).max(0.0))
            .fold(0.0, Real::max)
    }

    #[test]
    fn agrees_with_point_sampling_of_the_triangle() {
        let mut rng = Rng(5);
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..400 {
            let b = random_box(&mut rng, 0.4);
            let tri = [0, 1, 2].map(|_| {
                Point3::new(
                    rng.uniform(-0.6, 0.6),
                    rng.uniform(-0.6, 0.6),
                    rng.uniform(-0.6, 0.6),
                )
            });
            let mut on_tri = Vec::new();
            for i in 0..=80 {
                for j in 0..=(80 - i) {
                    let (u, v) = (i as Real / 80.0, j as Real / 80.0);
                    on_tri.push(Point3::from(
                        tri[0].coords * (1.0 - u - v) + tri[1].coords * u + tri[2].coords * v,
                    ));
                }
            }
            let said = intersects(&tri, &b, 0.0);
            if on_tri.iter().any(|p| outside(&b, p) == 0.0) {
                hits += 1;
                assert!(
                    said,
                    "a sample of the triangle is inside, the test says free"
                );
            } else if said {
                let near = on_tri
                    .iter()
                    .map(|p| outside(&b, p))
                    .fold(Real::INFINITY, Real::min);
                assert!(near < 0.02, "reported hit is {near} away from the box");
            } else {
                misses += 1;
            }
            // A margin never answers "free" for a triangle within it.
            let near = on_tri
                .iter()
                .map(|p| outside(&b, p))
                .fold(Real::INFINITY, Real::min);
            if near <= 0.05 {
                assert!(
                    intersects(&tri, &b, 0.05),
                    "{near} m away, free at margin 0.05"
                );
            }
        }
        assert!(hits > 30 && misses > 30, "{hits} hits, {misses} misses");
    }
}
