//! Capsule against capsule.

use super::{clearance, segment};
use crate::math::Real;
use crate::shapes::Capsule;

/// Distance between two capsules, m; 0 when they overlap.
///
/// Exact: the distance between the core segments minus both radii.
pub fn distance(a: &Capsule, b: &Capsule) -> Real {
    (segment::distance(&a.a, &a.b, &b.a, &b.b) - a.radius - b.radius).max(0.0)
}

/// Whether two capsules are within `margin` (m) of each other (touching counts).
pub fn intersects(a: &Capsule, b: &Capsule, margin: Real) -> bool {
    segment::distance(&a.a, &a.b, &b.a, &b.b) <= a.radius + b.radius + clearance(margin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::point::point_segment_distance;
    use crate::collide::test_support::{segment_samples, Rng};
    use crate::math::Point3;

    #[test]
    fn capsule_distance_matches_sampling_and_sampled_overlap_is_never_free() {
        let mut rng = Rng(31);
        let (mut hits, mut misses) = (0, 0);
        for case in 0..3_000 {
            let a = rng.capsule(0.5, 0.1, 0.12);
            let b = rng.capsule(0.5, 0.1, 0.12);
            let n = 1_001;
            let step = (a.b - a.a).norm() / (n - 1) as f64;
            let sampled = segment_samples(&a.a, &a.b, n)
                .map(|p| point_segment_distance(&p, &b.a, &b.b))
                .fold(f64::INFINITY, f64::min);
            let brute = (sampled - a.radius - b.radius).max(0.0);
            let d = distance(&a, &b);
            assert!(
                d <= brute + 1e-12 && d >= brute - step / 2.0 - 1e-12,
                "case {case}: {d} vs {brute}"
            );
            // Volume samples of `a` inside `b` prove contact.
            let overlap = (0..200).any(|_| {
                let p = rng.point_in_capsule(&a);
                point_segment_distance(&p, &b.a, &b.b) <= b.radius
            });
            if overlap {
                assert!(
                    intersects(&a, &b, 0.0),
                    "case {case}: sampled overlap but free"
                );
            }
            let margin = rng.uniform(-0.01, 0.05);
            let m = margin.max(0.0);
            if brute <= m {
                assert!(
                    intersects(&a, &b, margin),
                    "case {case}: sampled within margin but free"
                );
            }
            if intersects(&a, &b, margin) {
                assert!(
                    brute <= m + step / 2.0 + 1e-12,
                    "case {case}: {brute} beyond margin {m}"
                );
            }
            if intersects(&a, &b, 0.0) {
                hits += 1;
            } else {
                misses += 1;
            }
        }
        eprintln!("{hits} hits, {misses} misses");
        assert!(hits > 300 && misses > 300, "{hits} hits, {misses} misses");
    }

    #[test]
    fn touching_capsules_intersect_and_a_hair_apart_do_not() {
        let a = Capsule {
            a: Point3::new(0.0, 0.0, 0.0),
            b: Point3::new(1.0, 0.0, 0.0),
            radius: 0.25,
        };
        let b = Capsule {
            a: Point3::new(0.5, 0.5, -1.0),
            b: Point3::new(0.5, 0.5, 1.0),
            radius: 0.25,
        };
        assert!(intersects(&a, &b, 0.0));
        assert_eq!(distance(&a, &b), 0.0);
        let c = Capsule {
            radius: 0.2499,
            ..b
        };
        assert!(!intersects(&a, &c, 0.0));
        assert!((distance(&a, &c) - 1e-4).abs() < 1e-12);
        assert!(intersects(&a, &c, 1e-4 + 1e-12));
    }
}
