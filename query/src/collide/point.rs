//! Distances from a point to a segment and to a box.

use crate::math::{Point3, Real, Vector3};
use crate::shapes::Obb;

/// The parameter t in [0, 1] of the point of segment `a`–`b` closest to `p`
/// (0 for a degenerate segment).
#[inline]
pub fn closest_on_segment(p: &Point3, a: &Point3, b: &Point3) -> Real {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 <= 0.0 {
        return 0.0;
    }
    ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
}

/// Distance from `p` to the segment `a`–`b`, m.
#[inline]
pub fn point_segment_distance(p: &Point3, a: &Point3, b: &Point3) -> Real {
    let t = closest_on_segment(p, a, b);
    (p - (a + (b - a) * t)).norm()
}

/// Squared distance from `p` (in the box frame) to the axis-aligned box of half extents `half`
/// centred at the origin: the sum of the squared excesses beyond each face pair.
#[inline]
pub fn point_box_distance_squared_local(p: &Vector3, half: &Vector3) -> Real {
    let mut s = 0.0;
    for i in 0..3 {
        let excess = p[i].abs() - half[i];
        if excess > 0.0 {
            s += excess * excess;
        }
    }
    s
}

/// Distance from `p` to the box, m (0 inside).
pub fn point_obb_distance(p: &Point3, obb: &Obb) -> Real {
    let local = obb.pose.inverse_transform_point(p).coords;
    point_box_distance_squared_local(&local, &obb.half).sqrt()
}

/// Whether `p` lies in the box (boundary included).
pub fn point_in_obb(p: &Point3, obb: &Obb) -> bool {
    let local = obb.pose.inverse_transform_point(p).coords;
    (0..3).all(|i| local[i].abs() <= obb.half[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::test_support::Rng;

    #[test]
    fn point_box_distance_matches_the_nearest_sampled_surface_point() {
        let mut rng = Rng(11);
        for _ in 0..300 {
            let obb = rng.obb(0.3, 0.3);
            let p = rng.point(0.6);
            let exact = point_obb_distance(&p, &obb);
            if point_in_obb(&p, &obb) {
                assert_eq!(exact, 0.0);
                continue;
            }
            let (surface, spacing) = rng.obb_surface_grid(&obb, 40);
            let sampled = surface
                .iter()
                .map(|s| (s - p).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(exact <= sampled + 1e-12, "{exact} > {sampled}");
            assert!(exact >= sampled - spacing, "{exact} << {sampled}");
        }
    }

    #[test]
    fn point_segment_distance_of_known_points() {
        let a = Point3::new(0.0, 0.0, 0.0);
        let b = Point3::new(2.0, 0.0, 0.0);
        assert_eq!(
            point_segment_distance(&Point3::new(1.0, 3.0, 0.0), &a, &b),
            3.0
        );
        assert_eq!(
            point_segment_distance(&Point3::new(5.0, 4.0, 0.0), &a, &b),
            5.0
        );
        assert_eq!(
            point_segment_distance(&Point3::new(0.0, 0.0, -2.0), &a, &a),
            2.0
        );
    }
}
