//! Seeded synthetic grasp sets for tests and benchmarks of the clustering (not for planning):
//! parallel-jaw grasps of a box, shaped like the output of the grasps stage.

use nalgebra::Rotation3;
use regrasp_query::math::{Matrix3, Pose, Quat, Real, Vector3};
use regrasp_query::rng::SplitMix64;

/// `n` grasps `object_T_tcp` of a box centred at the origin with half extents `half` (m).
///
/// Behaviour: each grasp closes along one box axis whose width fits the 85 mm stroke (the closing
/// axis y is that axis, with a random sign, i.e. either of the two half-turn versions), approaches
/// from one of 12 directions 30° apart in the plane across it (as a planner sampling hand rotations
/// about the closing axis does), and has its TCP on the box's mid-plane at a uniform point of the
/// face overlap. A box with no axis narrower than the stroke gives no grasps.
pub fn box_grasps(half: Vector3, n: usize, seed: u64) -> Vec<Pose> {
    let axes: Vec<usize> = (0..3).filter(|&i| 2.0 * half[i] <= 0.085).collect();
    if axes.is_empty() {
        return Vec::new();
    }
    let mut rng = SplitMix64::new(seed);
    let mut uniform = |lo: Real, hi: Real| lo + (hi - lo) * rng.next_f64();
    (0..n)
        .map(|_| {
            let i = axes[(uniform(0.0, axes.len() as Real) as usize).min(axes.len() - 1)];
            let (j, l) = ((i + 1) % 3, (i + 2) % 3);
            let sign = if uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
            let step = (uniform(0.0, 12.0) as usize).min(11) as Real;
            let phi = step * std::f64::consts::PI / 6.0;
            let y = Vector3::ith(i, sign);
            let z = Vector3::ith(j, 1.0) * phi.cos() + Vector3::ith(l, 1.0) * phi.sin();
            let x = y.cross(&z);
            let frame = Matrix3::from_columns(&[x, y, z]);
            let rotation = Quat::from_rotation_matrix(&Rotation3::from_matrix_unchecked(frame));
            let mut p = Vector3::zeros();
            p[j] = uniform(-half[j], half[j]);
            p[l] = uniform(-half[l], half[l]);
            Pose::from_parts(p.into(), rotation)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grasps_close_along_a_narrow_axis_and_lie_in_the_box() {
        let half = Vector3::new(0.02, 0.05, 0.03); // y is 10 cm: wider than the stroke
        let grasps = box_grasps(half, 500, 9);
        assert_eq!(grasps.len(), 500);
        for g in &grasps {
            let r = g.rotation.to_rotation_matrix();
            let (y, z) = (r * Vector3::y(), r * Vector3::z());
            assert!(y.y.abs() < 1e-12, "never closes across the 10 cm side");
            assert!((y.x.abs() - 1.0).abs() < 1e-12 || (y.z.abs() - 1.0).abs() < 1e-12);
            assert!(y.dot(&z).abs() < 1e-12);
            let p = g.translation.vector;
            assert!((0..3).all(|i| p[i].abs() <= half[i]));
        }
        assert!(box_grasps(Vector3::new(0.05, 0.05, 0.05), 10, 1).is_empty());
    }
}
