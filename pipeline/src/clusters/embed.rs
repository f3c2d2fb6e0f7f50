//! The grasp embedding: a TCP pose `object_T_tcp` as a point of R^12 whose Euclidean distances are
//! the clustering metric (see the module doc of `clusters` for the reasoning).

use super::kmeans::Points;
use regrasp_query::math::{Pose, Quat, Real, Vector3};

/// The dimension of the embedding: 3 for the position, 9 for the orientation.
pub const EMBED_DIM: usize = 12;

/// Weight of the approach axis z in [`orientation_features`]: √3 / 2.
const Z_WEIGHT: Real = 0.866_025_403_784_438_6;
/// Weight of the diagonal entries of `y yᵀ − x xᵀ`: 1 / (2√2).
const DIAG_WEIGHT: Real = 0.353_553_390_593_273_8;
/// Weight of the off-diagonal entries (each stands for two equal entries, hence √2 more): 1 / 2.
const OFF_WEIGHT: Real = 0.5;

/// The unit-free orientation features of a TCP rotation: `(√3/2) z` and the six unique entries of
/// `(1/(2√2)) (y yᵀ − x xᵀ)`, off-diagonals weighted √2 so that the Euclidean norm of the six is the
/// Frobenius norm of the matrix.
///
/// Behaviour: the same for `R` and `R · Rz(π)` (the gripper's half turn about its approach axis
/// maps x to −x and y to −y and leaves z), different for any other pair of rotations. For a small
/// rotation by θ about any axis, the feature distance is θ (1 + O(θ²)), so it measures angles in
/// radians near zero, whatever the axis.
pub fn orientation_features(rotation: &Quat) -> [Real; 9] {
    let x = rotation * Vector3::x();
    let y = rotation * Vector3::y();
    let z = rotation * Vector3::z();
    let m = |i: usize, j: usize| y[i] * y[j] - x[i] * x[j];
    [
        Z_WEIGHT * z.x,
        Z_WEIGHT * z.y,
        Z_WEIGHT * z.z,
        DIAG_WEIGHT * m(0, 0),
        DIAG_WEIGHT * m(1, 1),
        DIAG_WEIGHT * m(2, 2),
        OFF_WEIGHT * m(0, 1),
        OFF_WEIGHT * m(0, 2),
        OFF_WEIGHT * m(1, 2),
    ]
}

/// The embedding of one grasp: `√s · position` (m) then `√(1−s) · object_size · features` (m).
///
/// Arguments: `pose` is `object_T_tcp`; `object_size` the normalisation length n (m, the
/// bounding-box diagonal by default); `position_weight` the paper's s.
pub fn embed_pose(pose: &Pose, object_size: Real, position_weight: Real) -> [Real; EMBED_DIM] {
    let p = pose.translation.vector * position_weight.sqrt();
    let q = orientation_features(&pose.rotation);
    let w = (1.0 - position_weight).sqrt() * object_size;
    let mut e = [0.0; EMBED_DIM];
    e[..3].copy_from_slice(p.as_slice());
    for (dst, f) in e[3..].iter_mut().zip(q) {
        *dst = w * f;
    }
    e
}

/// The embeddings of all poses, one row each, in order.
pub fn embed_poses(poses: &[Pose], object_size: Real, position_weight: Real) -> Points {
    let mut flat = Vec::with_capacity(poses.len() * EMBED_DIM);
    for pose in poses {
        flat.extend_from_slice(&embed_pose(pose, object_size, position_weight));
    }
    Points::from_flat(EMBED_DIM, flat)
}

/// The clustering distance between two grasps (m):
/// `sqrt(s |Δp|² + (1−s) n² |Δfeatures|²)`, i.e. the Euclidean distance of their embeddings.
///
/// ```
/// use regrasp_pipeline::clusters::grasp_distance;
/// use regrasp_query::math::{Pose, Quat, Vector3};
/// let a = Pose::translation(0.0, 0.0, 0.0);
/// let b = Pose::translation(0.0, 0.02, 0.0);
/// assert!((grasp_distance(&a, &b, 0.1, 0.3) - 0.3f64.sqrt() * 0.02).abs() < 1e-15);
/// // The gripper's half turn about its approach axis is the same grasp.
/// let flip = Pose::from_parts(a.translation, Quat::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI));
/// assert!(grasp_distance(&a, &flip, 0.1, 0.3) < 1e-15);
/// ```
pub fn grasp_distance(a: &Pose, b: &Pose, object_size: Real, position_weight: Real) -> Real {
    let (ea, eb) = (
        embed_pose(a, object_size, position_weight),
        embed_pose(b, object_size, position_weight),
    );
    super::kmeans::distance(&ea, &eb)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clusters::rng::SplitMix64;
    use regrasp_query::math::Matrix3;
    use std::f64::consts::PI;

    fn random_unit(rng: &mut SplitMix64) -> Vector3 {
        loop {
            let v = Vector3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 2.0
                - Vector3::repeat(1.0);
            if v.norm() > 0.1 && v.norm() < 1.0 {
                return v.normalize();
            }
        }
    }

    fn random_rotation(rng: &mut SplitMix64) -> Quat {
        let axis = nalgebra::Unit::new_normalize(random_unit(rng));
        Quat::from_axis_angle(&axis, rng.next_f64() * 2.0 * PI)
    }

    fn feature_distance(a: &Quat, b: &Quat) -> Real {
        crate::clusters::kmeans::distance(&orientation_features(a), &orientation_features(b))
    }

    /// Independent path: the same metric from the relative rotation R = Aᵀ B, by matrices:
    /// ¾ |e_z − R e_z|² + ⅛ ‖D − R D Rᵀ‖²_F with D = diag(−1, 1, 0).
    fn relative_formula(a: &Quat, b: &Quat) -> Real {
        let r = (a.inverse() * b).to_rotation_matrix().into_inner();
        let ez = Vector3::z();
        let d = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 0.0));
        (0.75 * (ez - r * ez).norm_squared() + 0.125 * (d - r * d * r.transpose()).norm_squared())
            .sqrt()
    }

    #[test]
    fn features_match_the_relative_rotation_formula() {
        let mut rng = SplitMix64::new(11);
        for _ in 0..200 {
            let (a, b) = (random_rotation(&mut rng), random_rotation(&mut rng));
            let (d, f) = (feature_distance(&a, &b), relative_formula(&a, &b));
            assert!((d - f).abs() < 1e-12, "{d} vs {f}");
            // A rotation of the object frame changes nothing.
            let q = random_rotation(&mut rng);
            assert!((feature_distance(&(q * a), &(q * b)) - d).abs() < 1e-12);
        }
    }

    #[test]
    fn small_rotations_give_their_angle_about_any_axis() {
        let mut rng = SplitMix64::new(5);
        let theta = 1e-4;
        let mut axes: Vec<Vector3> = vec![Vector3::x(), Vector3::y(), Vector3::z()];
        axes.extend((0..50).map(|_| random_unit(&mut rng)));
        for local in axes {
            let r = random_rotation(&mut rng);
            let turned = r * Quat::from_axis_angle(&nalgebra::Unit::new_normalize(local), theta);
            let ratio = feature_distance(&r, &turned) / theta;
            assert!((ratio - 1.0).abs() < 1e-6, "axis {local:?}: ratio {ratio}");
        }
    }

    #[test]
    fn half_turn_about_approach_is_the_same_grasp_and_others_are_not() {
        let mut rng = SplitMix64::new(3);
        for _ in 0..100 {
            let r = random_rotation(&mut rng);
            let about =
                |axis: Vector3| r * Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), PI);
            assert!(feature_distance(&r, &about(Vector3::z())) < 1e-12);
            // A half turn about x or y flips the approach: ¾ · |2 e_z|² = 3.
            assert!((feature_distance(&r, &about(Vector3::x())) - 3f64.sqrt()).abs() < 1e-9);
            assert!((feature_distance(&r, &about(Vector3::y())) - 3f64.sqrt()).abs() < 1e-9);
            // A quarter turn about z turns the closing line: ⅛ ‖2D‖² = 1.
            let quarter = r * Quat::from_axis_angle(&Vector3::z_axis(), PI / 2.0);
            assert!((feature_distance(&r, &quarter) - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn euler_wrap_is_continuous() {
        // Yaw ±(π − δ) are 2δ apart; Euler-angle differences would say 2π − 2δ.
        let delta = 1e-5;
        for (roll, pitch) in [(0.0, 0.0), (0.3, -0.7), (2.5, 1.2), (PI, 0.0)] {
            let a = Quat::from_euler_angles(roll, pitch, PI - delta);
            let b = Quat::from_euler_angles(roll, pitch, -PI + delta);
            let d = feature_distance(&a, &b);
            assert!(
                d < 2.0 * delta * (1.0 + 1e-6),
                "roll {roll} pitch {pitch}: {d}"
            );
            assert!(d > 0.5 * delta, "a real change is seen: {d}");
        }
        // Pitch through ±π/2 (the Euler singularity) is smooth too.
        let a = Quat::from_euler_angles(0.4, PI / 2.0 - delta, 0.1);
        let b = Quat::from_euler_angles(0.4, PI / 2.0 + delta, 0.1);
        assert!(feature_distance(&a, &b) < 2.0 * delta * (1.0 + 1e-6));
    }

    #[test]
    fn grasp_distance_weights_position_and_orientation() {
        let (s, n) = (0.3, 0.1);
        let r = Quat::from_euler_angles(0.2, 0.4, -1.0);
        let a = Pose::from_parts(Vector3::new(0.01, 0.02, 0.03).into(), r);
        let shifted = Pose::from_parts(Vector3::new(0.01, 0.02, 0.05).into(), r);
        assert!((grasp_distance(&a, &shifted, n, s) - s.sqrt() * 0.02).abs() < 1e-15);
        let theta = 1e-4;
        let turned = Pose::from_parts(
            a.translation,
            r * Quat::from_axis_angle(&Vector3::x_axis(), theta),
        );
        let expected = (1.0 - s).sqrt() * n * theta;
        assert!((grasp_distance(&a, &turned, n, s) / expected - 1.0).abs() < 1e-6);
        let flipped = Pose::from_parts(
            a.translation,
            r * Quat::from_axis_angle(&Vector3::z_axis(), PI),
        );
        assert!(grasp_distance(&a, &flipped, n, s) < 1e-15);
    }
}
