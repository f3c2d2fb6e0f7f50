//! Forward kinematics: joint values to the flange pose.

use super::Arm;
use crate::math::{Matrix3, Pose, Quat, Vector3};

/// `Rz(θ1) Ry(θ23)`: the orientation of the wrist base, from the sines and cosines.
#[inline]
#[rustfmt::skip]
pub(super) fn r0c(s1: f64, c1: f64, s23: f64, c23: f64) -> Matrix3 {
    Matrix3::new(
        c1 * c23, -s1, c1 * s23,
        s1 * c23,  c1, s1 * s23,
        -s23,     0.0, c23,
    )
}

/// `Rz(θ4) Ry(θ5) Rz(θ6)`: the spherical wrist.
#[inline]
fn rce(t4: f64, t5: f64, t6: f64) -> Matrix3 {
    let (s4, c4) = t4.sin_cos();
    let (s5, c5) = t5.sin_cos();
    let (s6, c6) = t6.sin_cos();
    Matrix3::new(
        c4 * c5 * c6 - s4 * s6,
        -c4 * c5 * s6 - s4 * c6,
        c4 * s5,
        s4 * c5 * c6 + c4 * s6,
        -s4 * c5 * s6 + c4 * c6,
        s4 * s5,
        -s5 * c6,
        s5 * s6,
        c5,
    )
}

impl Arm {
    /// The wrist centre in the arm plane (x1, z1) relative to the base, from OPW angles θ2, θ3.
    #[inline]
    pub(super) fn arm_plane_wrist(&self, t2: f64, t3: f64) -> (f64, f64) {
        let p = &self.opw;
        let (s2, c2) = t2.sin_cos();
        let (sk, ck) = (t2 + t3 + self.psi3).sin_cos();
        (
            p.a1 + p.c2 * s2 + self.k * sk,
            p.c1 + p.c2 * c2 + self.k * ck,
        )
    }

    /// Wrist centre (base frame) and flange orientation for OPW angles.
    pub(super) fn fk_opw(&self, t: &[f64; 6]) -> (Vector3, Matrix3) {
        let (x1, z1) = self.arm_plane_wrist(t[1], t[2]);
        let (s1, c1) = t[0].sin_cos();
        let y1 = self.opw.b;
        let wrist = Vector3::new(x1 * c1 - y1 * s1, x1 * s1 + y1 * c1, z1);
        let (s23, c23) = (t[1] + t[2]).sin_cos();
        let rot = r0c(s1, c1, s23, c23) * rce(t[3], t[4], t[5]);
        (wrist, rot)
    }

    /// Forward kinematics: `base_T_flange` for the joint values `q` (rad).
    ///
    /// The flange frame's z axis is the tool approach direction (OPW / ROS `tool0` convention).
    /// Any finite `q` is accepted, also outside the joint limits.
    ///
    /// Performance: a handful of `sin_cos` calls, a 3x3 product and a matrix-to-quaternion
    /// conversion (see `benches/kinematics.rs`).
    pub fn fk(&self, q: &[f64; 6]) -> Pose {
        let (wrist, rot) = self.fk_opw(&self.to_opw(q));
        let flange = wrist + rot.column(2) * self.opw.c4;
        let rotation = Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(rot));
        Pose::from_parts(flange.into(), rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::irb140;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: Vector3, b: Vector3) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn zero_pose_puts_the_flange_at_the_datasheet_point_facing_forward() {
        let pose = irb140().fk(&[0.0; 6]);
        assert!(
            close(pose.translation.vector, Vector3::new(0.515, 0.0, 0.712)),
            "{pose}"
        );
        // ABB tool0 at zero: approach (z) along base +x, x along base -z, y along base +y.
        assert!(close(pose * Vector3::z(), Vector3::x()));
        assert!(close(pose * Vector3::x(), -Vector3::z()));
        assert!(close(pose * Vector3::y(), Vector3::y()));
    }

    #[test]
    fn known_poses_follow_the_abb_joint_directions() {
        let arm = irb140();
        // J5 = +90°: the flange turns to face down, c4 below the wrist centre (0.45, 0, 0.712).
        let p = arm.fk(&[0.0, 0.0, 0.0, 0.0, FRAC_PI_2, 0.0]);
        assert!(
            close(p.translation.vector, Vector3::new(0.45, 0.0, 0.712 - 0.065)),
            "{p}"
        );
        assert!(close(p * Vector3::z(), -Vector3::z()));
        // J2 = +90°: upper arm leans forward to horizontal, forearm then points down.
        let p = arm.fk(&[0.0, FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]);
        let expect = Vector3::new(0.07 + 0.36, 0.0, 0.352 - 0.38 - 0.065);
        assert!(close(p.translation.vector, expect), "{p}");
        // J3 = -90°: forearm straight up, the arm fully stretched.
        let p = arm.fk(&[0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0]);
        assert!(close(
            p.translation.vector,
            Vector3::new(0.07, 0.0, 0.352 + 0.36 + 0.38 + 0.065)
        ));
        // J1 = +90°: everything turns to base +y.
        let p = arm.fk(&[FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(
            close(p.translation.vector, Vector3::new(0.0, 0.515, 0.712)),
            "{p}"
        );
        // J6 turns the flange about its own approach axis only.
        let a = arm.fk(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.0]);
        let b = arm.fk(&[0.1, 0.2, 0.3, 0.4, 0.5, 1.0]);
        assert!(close(a.translation.vector, b.translation.vector));
        assert!(close(a * Vector3::z(), b * Vector3::z()));
        let turn = a.rotation.inverse() * b.rotation;
        assert!((turn.angle() - 1.0).abs() < 1e-12);
        assert!(close(turn.axis().unwrap().into_inner(), Vector3::z()));
    }

    #[test]
    fn offsets_and_signs_map_joint_values_to_opw_angles() {
        let mut arm = irb140();
        let q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
        let reference = arm.fk(&q);
        // Mirroring a joint's sign and negating its value must give the same pose.
        arm.opw.signs[3] = -1.0;
        let mut mirrored = q;
        mirrored[3] = -q[3];
        let p = arm.fk(&mirrored);
        assert!((p.to_homogeneous() - reference.to_homogeneous()).norm() < 1e-12);
        let back = arm.from_opw(&arm.to_opw(&q));
        assert!((0..6).all(|i| (back[i] - q[i]).abs() < 1e-15), "{back:?}");
    }
}
