//! Oriented box against oriented box: the separating axis theorem.

use super::clearance;
use crate::math::{Matrix3, Real, Vector3};
use crate::shapes::Obb;

/// Added to the absolute rotation terms so that near-parallel edges, whose cross product is
/// almost zero, cannot produce a false separating axis (Ericson, RTCD 4.4.1). It only ever
/// makes the test answer "intersects".
const PARALLEL_GUARD: Real = 1e-12;

/// Whether two boxes are within `margin` (m) of each other (touching counts).
///
/// Behaviour: separating axis theorem over the 15 candidate axes (3 face normals of each box and
/// the 9 edge cross products). At margin 0 this is exact up to the `1e-12` guard, which errs
/// towards "intersects". A positive margin grows the first box by `margin` along each of its
/// axes: the answer is never "free" when the boxes are within `margin`, and may be "intersects"
/// up to `margin * sqrt(3)` apart (at the grown box's corners).
///
/// Performance: one 3x3 rotation product and at most 15 axis tests, with early exit.
pub fn intersects(a: &Obb, b: &Obb, margin: Real) -> bool {
    let ha = a.half.add_scalar(clearance(margin));
    let hb = b.half;
    let ra: Matrix3 = *a.pose.rotation.to_rotation_matrix().matrix();
    let rb: Matrix3 = *b.pose.rotation.to_rotation_matrix().matrix();
    // B's axes and the centre offset, in A's frame.
    let r = ra.transpose() * rb;
    let t: Vector3 = ra.transpose() * (b.pose.translation.vector - a.pose.translation.vector);
    let abs_r = r.map(|v| v.abs() + PARALLEL_GUARD);

    // A's face normals.
    for i in 0..3 {
        let rb_i = hb[0] * abs_r[(i, 0)] + hb[1] * abs_r[(i, 1)] + hb[2] * abs_r[(i, 2)];
        if t[i].abs() > ha[i] + rb_i {
            return false;
        }
    }
    // B's face normals.
    for j in 0..3 {
        let ra_j = ha[0] * abs_r[(0, j)] + ha[1] * abs_r[(1, j)] + ha[2] * abs_r[(2, j)];
        let tj = t[0] * r[(0, j)] + t[1] * r[(1, j)] + t[2] * r[(2, j)];
        if tj.abs() > ra_j + hb[j] {
            return false;
        }
    }
    // Edge cross products A_i × B_j.
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let ra_ij = ha[i1] * abs_r[(i2, j)] + ha[i2] * abs_r[(i1, j)];
            let rb_ij = hb[j1] * abs_r[(i, j2)] + hb[j2] * abs_r[(i, j1)];
            let tij = t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)];
            if tij.abs() > ra_ij + rb_ij {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::point::point_obb_distance;
    use crate::collide::test_support::{obb_volume_grid, Rng};
    use crate::math::{Pose, Quat};

    /// An upper bound on the distance between the boxes (the nearest of `a`'s grid points) and
    /// how much the true distance may lie below it.
    fn sampled_distance(a: &Obb, b: &Obb) -> (f64, f64) {
        let (grid, spacing) = obb_volume_grid(a, 12);
        let d = grid
            .iter()
            .map(|p| point_obb_distance(p, b))
            .fold(f64::INFINITY, f64::min);
        (d, spacing)
    }

    #[test]
    fn sat_agrees_with_dense_sampling_and_sampled_overlap_is_never_free() {
        let mut rng = Rng(51);
        let (mut hits, mut misses, mut near) = (0, 0, 0);
        for case in 0..3_000 {
            let a = rng.obb(0.2, 0.25);
            let b = rng.obb(0.2, 0.25);
            let (d_ab, s_ab) = sampled_distance(&a, &b);
            let (d_ba, s_ba) = sampled_distance(&b, &a);
            // Lower bound on the true distance from both sides.
            let lower = (d_ab - s_ab).max(d_ba - s_ba).max(0.0);
            let upper = d_ab.min(d_ba);
            let hit = intersects(&a, &b, 0.0);
            assert_eq!(hit, intersects(&b, &a, 0.0), "case {case}: not symmetric");
            if upper == 0.0 {
                assert!(
                    hit,
                    "case {case}: a sampled point of one box lies in the other, SAT says free"
                );
            }
            if hit {
                assert!(
                    lower <= 1e-12,
                    "case {case}: SAT says intersect, sampled distance >= {lower}"
                );
            }
            let margin = rng.uniform(-0.01, 0.05);
            let m = margin.max(0.0);
            if upper <= m {
                assert!(
                    intersects(&a, &b, margin),
                    "case {case}: within margin {m} but free"
                );
            }
            if intersects(&a, &b, margin) {
                assert!(
                    lower <= m * 3f64.sqrt() + 1e-12,
                    "case {case}: {lower} beyond grown margin"
                );
            }
            near += (upper > 0.0 && lower < 0.005) as usize;
            if hit {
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
    fn edge_edge_contact_needs_the_cross_axes() {
        // A: unit cube turned 45° about z, its vertical edge at x = sqrt(0.5). B: unit cube turned
        // 45° about y, its edge along y at x = centre - sqrt(0.5). The edges are perpendicular and
        // touch when the centres are 2 sqrt(0.5) apart. All six face normals overlap there, so
        // only the cross axis z_A × y_B (world x) separates the boxes.
        let half = Vector3::new(0.5, 0.5, 0.5);
        let quarter = std::f64::consts::FRAC_PI_4;
        let a = Obb {
            pose: Pose::from_parts(
                Vector3::zeros().into(),
                Quat::from_euler_angles(0.0, 0.0, quarter),
            ),
            half,
        };
        let contact = 2.0 * 0.5f64.sqrt();
        for (gap, expect) in [(0.01, false), (1e-9, false), (0.0, true), (-0.01, true)] {
            let centre = Vector3::new(contact + gap, 0.0, 0.0);
            let b = Obb {
                pose: Pose::from_parts(centre.into(), Quat::from_euler_angles(0.0, quarter, 0.0)),
                half,
            };
            assert_eq!(intersects(&a, &b, 0.0), expect, "gap {gap}");
            assert_eq!(intersects(&b, &a, 0.0), expect, "gap {gap}, swapped");
            if gap > 0.0 {
                assert!(intersects(&a, &b, gap), "gap {gap} within its own margin");
            }
        }
    }
}
