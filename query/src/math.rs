//! Scalar, point and pose aliases used everywhere, and the pose conversions of the file formats.
//!
//! A pose `a_t_b` is the rigid transform of frame B expressed in frame A (DESIGN.md: `A_T_B`).

/// The scalar of all geometry and kinematics.
pub type Real = f64;
/// A point in 3D.
pub type Point3 = nalgebra::Point3<Real>;
/// A vector in 3D.
pub type Vector3 = nalgebra::Vector3<Real>;
/// A rigid transform (rotation then translation).
pub type Pose = nalgebra::Isometry3<Real>;
/// A unit quaternion.
pub type Quat = nalgebra::UnitQuaternion<Real>;
/// A 3x3 matrix.
pub type Matrix3 = nalgebra::Matrix3<Real>;

/// Builds a pose from a position and a unit quaternion given as (w, x, y, z).
///
/// The quaternion is renormalised; `None` when it is not finite or has a norm far from one
/// (more than 1e-6 off), which in a file means a corrupt row.
pub fn pose_from_parts(p: [Real; 3], q_wxyz: [Real; 4]) -> Option<Pose> {
    if !p.iter().chain(q_wxyz.iter()).all(|v| v.is_finite()) {
        return None;
    }
    let q = nalgebra::Quaternion::new(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
    if (q.norm() - 1.0).abs() > 1e-6 {
        return None;
    }
    Some(Pose::from_parts(
        nalgebra::Translation3::new(p[0], p[1], p[2]),
        Quat::from_quaternion(q),
    ))
}

/// Splits a pose into a position and a unit quaternion (w, x, y, z) with w >= 0.
pub fn pose_to_parts(pose: &Pose) -> ([Real; 3], [Real; 4]) {
    let t = pose.translation.vector;
    let mut q = *pose.rotation.quaternion();
    if q.w < 0.0 {
        q = -q;
    }
    ([t.x, t.y, t.z], [q.w, q.i, q.j, q.k])
}

/// The pose as a row-major 4x4 homogeneous matrix (the JSON form of DESIGN.md).
pub fn pose_to_rows(pose: &Pose) -> [[Real; 4]; 4] {
    let m = pose.to_homogeneous();
    let mut rows = [[0.0; 4]; 4];
    for (r, row) in rows.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = m[(r, c)];
        }
    }
    rows
}

/// The pose of a row-major 4x4 rigid transform that is known to be one (the planner's own
/// output, e.g. `Step::object_pose`): the rotation block is re-orthonormalised, not checked. Use
/// `task::pose_from_rows` for a matrix from outside, which checks it.
pub fn pose_of_rows(rows: &[[Real; 4]; 4]) -> Pose {
    let m = Matrix3::from_fn(|r, c| rows[r][c]);
    let rotation =
        nalgebra::Rotation3::from_matrix_eps(&m, 1e-12, 100, nalgebra::Rotation3::identity());
    Pose::from_parts(
        nalgebra::Translation3::new(rows[0][3], rows[1][3], rows[2][3]),
        rotation.into(),
    )
}

/// A rotation about world z by `yaw` and a translation (x, y, z).
pub fn pose_xyz_yaw(x: Real, y: Real, z: Real, yaw: Real) -> Pose {
    Pose::from_parts(
        nalgebra::Translation3::new(x, y, z),
        Quat::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_round_trip_and_reject_bad_quaternions() {
        let pose = Pose::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.4, 1.2, -2.0));
        let (p, q) = pose_to_parts(&pose);
        assert!(q[0] >= 0.0);
        let back = pose_from_parts(p, q).unwrap();
        assert!((back.to_homogeneous() - pose.to_homogeneous()).norm() < 1e-12);
        assert!(pose_from_parts(p, [2.0, 0.0, 0.0, 0.0]).is_none());
        assert!(pose_from_parts([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn rows_are_row_major() {
        let pose = pose_xyz_yaw(1.0, 2.0, 3.0, std::f64::consts::FRAC_PI_2);
        let r = pose_to_rows(&pose);
        assert_eq!(r[0][3], 1.0);
        assert_eq!(r[1][3], 2.0);
        assert_eq!(r[2][3], 3.0);
        assert!(
            (r[1][0] - 1.0).abs() < 1e-12,
            "x axis maps to world y after a quarter turn"
        );
        assert_eq!(r[3], [0.0, 0.0, 0.0, 1.0]);
    }
}
