//! Closest points and distance between two segments.

use crate::math::{Point3, Real};

/// The closest points of two segments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentClosest {
    /// Parameter on the first segment, in [0, 1].
    pub s: Real,
    /// Parameter on the second segment, in [0, 1].
    pub t: Real,
    /// The closest point on the first segment.
    pub p: Point3,
    /// The closest point on the second segment.
    pub q: Point3,
}

impl SegmentClosest {
    /// The distance between the segments, m.
    pub fn distance(&self) -> Real {
        (self.p - self.q).norm()
    }
}

/// Squared lengths below this (m²) count as a point: a segment shorter than 1e-9 m.
const DEGENERATE: Real = 1e-18;

/// Closest points of segments `p1`–`q1` and `p2`–`q2` (Ericson, Real-Time Collision Detection,
/// 5.1.9).
///
/// Behaviour: exact up to rounding; degenerate segments (points) and parallel segments are
/// handled (for parallel ones, one of the closest pairs is returned).
pub fn closest_points(p1: &Point3, q1: &Point3, p2: &Point3, q2: &Point3) -> SegmentClosest {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let (s, t) = if a <= DEGENERATE && e <= DEGENERATE {
        (0.0, 0.0)
    } else if a <= DEGENERATE {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= DEGENERATE {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            // Parallel (or nearly): any s works once t is clamped and s recomputed from it.
            let s = if denom > 1e-12 * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = (b * s + f) / e;
            if t < 0.0 {
                ((-c / a).clamp(0.0, 1.0), 0.0)
            } else if t > 1.0 {
                (((b - c) / a).clamp(0.0, 1.0), 1.0)
            } else {
                (s, t)
            }
        }
    };
    SegmentClosest {
        s,
        t,
        p: p1 + d1 * s,
        q: p2 + d2 * t,
    }
}

/// Distance between segments `p1`–`q1` and `p2`–`q2`, m.
pub fn distance(p1: &Point3, q1: &Point3, p2: &Point3, q2: &Point3) -> Real {
    closest_points(p1, q1, p2, q2).distance()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::point::point_segment_distance;
    use crate::collide::test_support::{segment_samples, Rng};

    #[test]
    fn segment_distance_matches_dense_sampling() {
        let mut rng = Rng(21);
        for case in 0..3_000 {
            let c1 = rng.capsule(0.5, 0.0, 0.3);
            let mut c2 = rng.capsule(0.5, 0.0, 0.3);
            if case % 5 == 0 {
                // Parallel (often overlapping in projection) segments.
                let shift = rng.point(0.1).coords;
                let scale = rng.uniform(-2.0, 2.0);
                c2.a = c1.a + shift;
                c2.b = c1.a + shift + (c1.b - c1.a) * scale;
            }
            let exact = closest_points(&c1.a, &c1.b, &c2.a, &c2.b);
            assert!((0.0..=1.0).contains(&exact.s) && (0.0..=1.0).contains(&exact.t));
            assert!((exact.p - (c1.a + (c1.b - c1.a) * exact.s)).norm() < 1e-12);
            // One side sampled, the other exact: the sample minimum is an upper bound within
            // half a step of the truth.
            let n = 2_001;
            let step = (c1.b - c1.a).norm() / (n - 1) as f64;
            let sampled = segment_samples(&c1.a, &c1.b, n)
                .map(|p| point_segment_distance(&p, &c2.a, &c2.b))
                .fold(f64::INFINITY, f64::min);
            let d = exact.distance();
            assert!(d <= sampled + 1e-12, "case {case}: {d} > sampled {sampled}");
            assert!(
                d >= sampled - step / 2.0 - 1e-12,
                "case {case}: {d} << sampled {sampled}"
            );
        }
    }

    #[test]
    fn known_configurations() {
        let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        // Crossing at right angles, 1 apart.
        assert_eq!(
            distance(
                &p(-1.0, 0.0, 0.0),
                &p(1.0, 0.0, 0.0),
                &p(0.0, -1.0, 1.0),
                &p(0.0, 1.0, 1.0)
            ),
            1.0
        );
        // Collinear, disjoint: end to end.
        assert_eq!(
            distance(
                &p(0.0, 0.0, 0.0),
                &p(1.0, 0.0, 0.0),
                &p(3.0, 0.0, 0.0),
                &p(2.0, 0.0, 0.0)
            ),
            1.0
        );
        // Parallel, overlapping in projection.
        assert_eq!(
            distance(
                &p(0.0, 0.0, 0.0),
                &p(2.0, 0.0, 0.0),
                &p(1.0, 0.5, 0.0),
                &p(3.0, 0.5, 0.0)
            ),
            0.5
        );
        // Both degenerate.
        assert_eq!(
            distance(
                &p(0.0, 0.0, 0.0),
                &p(0.0, 0.0, 0.0),
                &p(0.0, 3.0, 4.0),
                &p(0.0, 3.0, 4.0)
            ),
            5.0
        );
        // Intersecting.
        assert_eq!(
            distance(
                &p(-1.0, 0.0, 0.0),
                &p(1.0, 0.0, 0.0),
                &p(0.0, -1.0, 0.0),
                &p(0.0, 1.0, 0.0)
            ),
            0.0
        );
    }
}
