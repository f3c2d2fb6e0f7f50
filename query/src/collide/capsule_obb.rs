//! Capsule against oriented box, through the exact distance from a segment to a box.

use super::clearance;
use super::point::point_box_distance_squared_local;
use crate::math::{Real, Vector3};
use crate::shapes::{Capsule, Obb};

/// Squared distance from the segment `a`–`b` to the box of half extents `half` centred at the
/// origin, all in the box frame.
///
/// Behaviour: exact. The squared distance from `a + t (b - a)` to the box is the sum over the
/// axes of the squared excess beyond the face pair, a convex piecewise-quadratic function of t
/// whose pieces change where the segment crosses a face plane (at most six breakpoints). Each
/// piece is minimised in closed form and the smallest minimum kept.
///
/// Performance: at most seven pieces of three axes each; no iteration to converge.
pub fn segment_box_distance_squared_local(a: &Vector3, b: &Vector3, half: &Vector3) -> Real {
    let d = b - a;
    // Breakpoints: parameters where a coordinate crosses ±half, inside (0, 1).
    let mut ts = [0.0; 8];
    let mut n = 1;
    for i in 0..3 {
        if d[i] != 0.0 {
            for face in [-half[i], half[i]] {
                let t = (face - a[i]) / d[i];
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    ts[n] = 1.0;
    n += 1;
    ts[..n].sort_unstable_by(|x, y| x.total_cmp(y));
    let at = |t: Real| point_box_distance_squared_local(&(a + d * t), half);
    let mut best = at(0.0).min(at(1.0));
    for w in ts[..n].windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        // On this piece each axis is either inside its slab (no term) or beyond one face (a
        // quadratic term); the active faces are those of the midpoint.
        let tm = 0.5 * (t0 + t1);
        let (mut qa, mut qb) = (0.0, 0.0);
        for i in 0..3 {
            let p = a[i] + d[i] * tm;
            let u = if p > half[i] {
                a[i] - half[i]
            } else if p < -half[i] {
                a[i] + half[i]
            } else {
                continue;
            };
            qa += d[i] * d[i];
            qb += u * d[i];
        }
        let t = if qa > 0.0 {
            (-qb / qa).clamp(t0, t1)
        } else {
            t0
        };
        best = best.min(at(t));
        if best == 0.0 {
            break;
        }
    }
    best
}

/// Distance from the capsule to the box, m; 0 when they overlap.
///
/// Exact (see `segment_box_distance_squared_local`): the segment is moved into the box frame once.
pub fn distance(capsule: &Capsule, obb: &Obb) -> Real {
    (core_distance(capsule, obb) - capsule.radius).max(0.0)
}

/// Whether the capsule and the box are within `margin` (m) of each other (touching counts).
pub fn intersects(capsule: &Capsule, obb: &Obb, margin: Real) -> bool {
    let reach = capsule.radius + clearance(margin);
    let a = obb.pose.inverse_transform_point(&capsule.a).coords;
    let b = obb.pose.inverse_transform_point(&capsule.b).coords;
    // Cheap rejection: the segment's bounding box against the box grown by the reach.
    for i in 0..3 {
        if a[i].min(b[i]) > obb.half[i] + reach || a[i].max(b[i]) < -obb.half[i] - reach {
            return false;
        }
    }
    segment_box_distance_squared_local(&a, &b, &obb.half) <= reach * reach
}

fn core_distance(capsule: &Capsule, obb: &Obb) -> Real {
    let a = obb.pose.inverse_transform_point(&capsule.a).coords;
    let b = obb.pose.inverse_transform_point(&capsule.b).coords;
    segment_box_distance_squared_local(&a, &b, &obb.half).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::point::{point_in_obb, point_obb_distance};
    use crate::collide::test_support::{segment_samples, Rng};
    use crate::math::Point3;

    #[test]
    fn capsule_box_distance_matches_sampling_and_sampled_overlap_is_never_free() {
        let mut rng = Rng(41);
        let (mut hits, mut misses, mut near) = (0, 0, 0);
        for case in 0..4_000 {
            let obb = rng.obb(0.25, 0.1);
            let cap = rng.capsule(0.6, 0.08, 0.3);
            // Brute force: exact point-box distances at dense points of the core segment.
            let n = 2_001;
            let step = (cap.b - cap.a).norm() / (n - 1) as f64;
            let sampled = segment_samples(&cap.a, &cap.b, n)
                .map(|p| point_obb_distance(&p, &obb))
                .fold(f64::INFINITY, f64::min);
            let brute = (sampled - cap.radius).max(0.0);
            let d = distance(&cap, &obb);
            assert!(d <= brute + 1e-12, "case {case}: {d} > sampled {brute}");
            assert!(
                d >= brute - step / 2.0 - 1e-12,
                "case {case}: {d} << sampled {brute}"
            );
            let overlap = (0..300).any(|_| point_in_obb(&rng.point_in_capsule(&cap), &obb));
            if overlap {
                assert!(
                    intersects(&cap, &obb, 0.0),
                    "case {case}: sampled overlap but free"
                );
            }
            let margin = rng.uniform(-0.01, 0.05);
            let m = margin.max(0.0);
            if brute <= m {
                assert!(
                    intersects(&cap, &obb, margin),
                    "case {case}: sampled within margin but free"
                );
            }
            if intersects(&cap, &obb, margin) {
                assert!(
                    brute <= m + step / 2.0 + 1e-12,
                    "case {case}: {brute} beyond margin {m}"
                );
            }
            near += (brute > 0.0 && brute < 0.01) as usize;
            if intersects(&cap, &obb, 0.0) {
                hits += 1;
            } else {
                misses += 1;
            }
        }
        eprintln!("{hits} hits, {misses} misses, {near} near");
        assert!(
            hits > 400 && misses > 400 && near > 50,
            "{hits} hits, {misses} misses, {near} near"
        );
    }

    #[test]
    fn known_segment_box_distances() {
        let half = Vector3::new(1.0, 1.0, 1.0);
        let v = Vector3::new;
        // Parallel to a face, 1 above it.
        let d2 = segment_box_distance_squared_local(&v(-3.0, 0.0, 2.0), &v(3.0, 0.5, 2.0), &half);
        assert!((d2 - 1.0).abs() < 1e-15);
        // Running along z at (1.5, 1.5), beside the edge x = y = 1: distance sqrt(0.5).
        let d2 = segment_box_distance_squared_local(&v(1.5, 1.5, -5.0), &v(1.5, 1.5, 5.0), &half);
        assert!((d2 - 0.5).abs() < 1e-15);
        // Skew past a corner: segment through (2, 2, 2) in direction (1, -1, 0).
        let d2 = segment_box_distance_squared_local(&v(1.0, 3.0, 2.0), &v(3.0, 1.0, 2.0), &half);
        assert!((d2 - 3.0).abs() < 1e-12, "{d2}");
        // Through the box.
        assert_eq!(
            segment_box_distance_squared_local(&v(-5.0, 0.3, 0.2), &v(5.0, -0.1, 0.0), &half),
            0.0
        );
        // A point (degenerate segment).
        assert!(
            (segment_box_distance_squared_local(&v(0.0, 0.0, 3.0), &v(0.0, 0.0, 3.0), &half) - 4.0)
                .abs()
                < 1e-15
        );
        let cap = Capsule {
            a: Point3::new(-3.0, 0.0, 2.0),
            b: Point3::new(3.0, 0.0, 2.0),
            radius: 0.5,
        };
        let obb = Obb::from_min_max(-half, half);
        assert!((distance(&cap, &obb) - 0.5).abs() < 1e-15);
        assert!(!intersects(&cap, &obb, 0.49));
        assert!(intersects(&cap, &obb, 0.5));
    }
}
