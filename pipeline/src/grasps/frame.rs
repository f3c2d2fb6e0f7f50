//! The TCP pose of a candidate: centre, closing axis and a rotation about it.

use regrasp_query::math::{Point3, Pose, Quat, Real, Vector3};

/// The angles of the hand rotations about the closing axis: 0, step, 2 step, ... below a full
/// turn.
pub fn rotation_angles(step: Real) -> Vec<Real> {
    let tau = std::f64::consts::TAU;
    let n = ((tau / step) - 1e-9).ceil().max(1.0) as usize;
    (0..n).map(|k| k as Real * step).collect()
}

/// The TCP pose with origin `centre`, y = `axis` (unit) and z = cos(angle) u + sin(angle) v,
/// where u is `reference` made orthogonal to the axis and v = axis × u.
///
/// Returns `None` when `reference` is (nearly) parallel to the axis.
pub fn tcp_pose(centre: &Point3, axis: &Vector3, reference: &Vector3, angle: Real) -> Option<Pose> {
    let u = reference - axis * axis.dot(reference);
    let norm = u.norm();
    if norm < 1e-9 * reference.norm().max(1e-300) || norm == 0.0 {
        return None;
    }
    let u = u / norm;
    let v = axis.cross(&u);
    let z = u * angle.cos() + v * angle.sin();
    let x = axis.cross(&z);
    let r = nalgebra::Rotation3::from_basis_unchecked(&[x, *axis, z]);
    Some(Pose::from_parts(
        nalgebra::Translation3::from(centre.coords),
        Quat::from_rotation_matrix(&r),
    ))
}

/// The TCP pose `pose` (whose origin is the contacts' midpoint) moved back along its approach
/// axis by `depth`, so that the contacts sit `depth` from the pads' centre towards the fingertips.
pub fn at_depth(pose: &Pose, depth: Real) -> Pose {
    let mut out = *pose;
    out.translation.vector -= pose.rotation * Vector3::new(0.0, 0.0, depth);
    out
}

/// A unit vector orthogonal to `axis`, for when no geometric reference is at hand.
pub fn any_orthogonal(axis: &Vector3) -> Vector3 {
    let pick = if axis.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (pick - axis * axis.dot(&pick)).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pose_axes_are_the_requested_ones() {
        let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
        let reference = Vector3::new(0.0, 0.3, 1.0);
        let c = Point3::new(0.01, 0.02, 0.03);
        let a = 0.7;
        let pose = tcp_pose(&c, &axis, &reference, a).unwrap();
        let y = pose.rotation * Vector3::y();
        let z = pose.rotation * Vector3::z();
        assert!((y - axis).norm() < 1e-12);
        let u = (reference - axis * axis.dot(&reference)).normalize();
        assert!((z.dot(&u) - a.cos()).abs() < 1e-12);
        assert!((z.dot(&axis.cross(&u)) - a.sin()).abs() < 1e-12);
        assert!((pose.translation.vector - c.coords).norm() < 1e-15);
        assert!(tcp_pose(&c, &axis, &(axis * 2.0), a).is_none());
        assert_eq!(rotation_angles(std::f64::consts::PI / 6.0).len(), 12);
        // At depth d the contacts' midpoint is at (0, 0, d) in the TCP frame.
        let deep = at_depth(&pose, 0.012);
        let local = deep.inverse() * c;
        assert!((local.coords - Vector3::new(0.0, 0.0, 0.012)).norm() < 1e-15);
        assert!((deep.rotation.angle_to(&pose.rotation)).abs() < 1e-15);
        assert_eq!(rotation_angles(1.0).len(), 7);
    }
}
