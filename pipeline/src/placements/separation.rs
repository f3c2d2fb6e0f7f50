//! Certain separation of two oriented boxes by the face axes of the separating axis test: a cheap
//! filter in front of the exact tests (`obb_obb::intersects`, and the axis-aligned bounds and
//! `obb_cylinder` the usable-grasp check puts in front of them), which never changes their answer.
//!
//! Each box is axis-aligned in a frame of its own (the robot's boxes in its TCP frame, the fixed
//! gripper's in its TCP frame, the mount and an obstacle in their own, the pin's bounds in the
//! station frame), so that the six face axes of the exact test are the two frames' axes: box A's
//! bounds in B's frame against box B are B's three face tests, with the exact test's projected
//! radii, and B's bounds in A's frame are A's three. A face axis that separates the boxes by more
//! than [`SLACK`] separates them in the exact test too, whose rounding (and its 1e-12 parallel
//! guard) is many orders of magnitude below it at the cell's scale; the filter says "separated"
//! only then, and everything else goes to the exact test.

use regrasp_query::math::{Matrix3, Pose, Real, Vector3};

/// How far (m) a face axis must separate two boxes for the filter to call them separated: a
/// thousand times the exact tests' rounding and guards on boxes a few metres from the origin.
pub const SLACK: Real = 1e-9;

/// A rigid transform as a matrix, `x -> r x + t`, with the element-wise absolute value of `r`
/// (which turns half extents into the half extents of the moved box's bounds).
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    r: Matrix3,
    t: Vector3,
    abs: Matrix3,
}

impl Frame {
    /// The transform of a pose.
    pub fn of(pose: &Pose) -> Frame {
        let r = *pose.rotation.to_rotation_matrix().matrix();
        Frame::from_parts(r, pose.translation.vector)
    }

    fn from_parts(r: Matrix3, t: Vector3) -> Frame {
        Frame { r, t, abs: r.abs() }
    }

    /// `self * other`: `other` first, then `self`.
    pub fn then(&self, other: &Frame) -> Frame {
        Frame::from_parts(self.r * other.r, self.r * other.t + self.t)
    }

    /// The image of a point.
    pub fn apply(&self, p: &Vector3) -> Vector3 {
        self.r * p + self.t
    }
}

/// A box axis-aligned in some frame: its centre and half extents there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aab {
    /// The centre.
    pub centre: Vector3,
    /// Half extents along the frame's axes.
    pub half: Vector3,
}

impl Aab {
    /// The box grown by `margin` along each axis.
    pub fn grown(&self, margin: Real) -> Aab {
        Aab {
            centre: self.centre,
            half: self.half.add_scalar(margin),
        }
    }

    /// The bounds of both boxes.
    pub fn union(&self, other: &Aab) -> Aab {
        let lo = (self.centre - self.half).inf(&(other.centre - other.half));
        let hi = (self.centre + self.half).sup(&(other.centre + other.half));
        Aab {
            centre: (lo + hi) / 2.0,
            half: (hi - lo) / 2.0,
        }
    }

    /// The bounds, axis-aligned in frame Y, of this box axis-aligned in frame X (`y_t_x`).
    pub fn moved(&self, y_t_x: &Frame) -> Aab {
        Aab {
            centre: y_t_x.apply(&self.centre),
            half: y_t_x.abs * self.half,
        }
    }

    /// The bounds, axis-aligned in frame X, of this box axis-aligned in frame Y (`y_t_x`, the
    /// move of [`Aab::moved`] undone).
    pub fn moved_back(&self, y_t_x: &Frame) -> Aab {
        Aab {
            centre: y_t_x.r.tr_mul(&(self.centre - y_t_x.t)),
            half: y_t_x.abs.tr_mul(&self.half),
        }
    }

    /// Whether one of the frame's axes separates the two boxes by more than [`SLACK`].
    pub fn apart(&self, other: &Aab) -> bool {
        (0..3).any(|j| {
            (self.centre[j] - other.centre[j]).abs() > self.half[j] + other.half[j] + SLACK
        })
    }
}

/// Whether a face axis certainly separates box `a` (axis-aligned in frame A; grown by the margin
/// the exact test grows its first box by) from box `b` (axis-aligned in frame B), `b_t_a` the
/// pose of frame A in frame B: then `obb_obb::intersects(a, b, margin)` is false.
pub fn faces_separate(a: &Aab, b: &Aab, b_t_a: &Frame) -> bool {
    a.moved(b_t_a).apart(b) || a.apart(&b.moved_back(b_t_a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests_support::Rng;
    use regrasp_query::collide::obb_obb;
    use regrasp_query::math::Quat;
    use regrasp_query::shapes::Obb;

    fn rotation(rng: &mut Rng) -> Quat {
        match rng.next_u64() % 4 {
            // Axis-aligned and quarter turns: parallel faces and edges.
            0 => Quat::identity(),
            1 => Quat::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            _ => Quat::from_scaled_axis(rng.unit_vector() * rng.uniform(0.0, std::f64::consts::PI)),
        }
    }

    fn pose(rng: &mut Rng, spread: Real) -> Pose {
        let t = Vector3::new(
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
        );
        Pose::from_parts(t.into(), rotation(rng))
    }

    fn aab(rng: &mut Rng, spread: Real, max_half: Real) -> Aab {
        Aab {
            centre: Vector3::new(
                rng.uniform(-spread, spread),
                rng.uniform(-spread, spread),
                rng.uniform(-spread, spread),
            ),
            half: Vector3::new(
                rng.uniform(0.001, max_half),
                rng.uniform(0.001, max_half),
                rng.uniform(0.001, max_half),
            ),
        }
    }

    /// The box as the exact test sees it: axis-aligned in a frame posed in the world.
    fn obb(b: &Aab, world_t_frame: &Pose) -> Obb {
        Obb {
            pose: Pose::translation(b.centre.x, b.centre.y, b.centre.z),
            half: b.half,
        }
        .transformed(world_t_frame)
    }

    /// Wherever the filter says "separated", the exact test (an independent path: quaternions,
    /// all fifteen axes) says "free", at margin 0 and at a positive margin; and the filter
    /// decides most of the pairs the exact test finds free by their face axes.
    #[test]
    fn separated_boxes_are_free_in_the_exact_test() {
        let mut rng = Rng::new(14);
        let (mut separated, mut free, mut hits) = (0, 0, 0);
        for case in 0..20_000 {
            let (world_t_a, world_t_b) = (pose(&mut rng, 0.06), pose(&mut rng, 0.06));
            let (a, b) = (aab(&mut rng, 0.04, 0.06), aab(&mut rng, 0.04, 0.06));
            let margin = if case % 3 == 0 {
                rng.uniform(0.0, 0.01)
            } else {
                0.0
            };
            let b_t_a = Frame::of(&(world_t_b.inverse() * world_t_a));
            let said = faces_separate(&a.grown(margin), &b, &b_t_a);
            let exact = obb_obb::intersects(&obb(&a, &world_t_a), &obb(&b, &world_t_b), margin);
            assert!(
                !(said && exact),
                "case {case}: {a:?} {b:?} separated but intersecting"
            );
            separated += said as usize;
            free += !exact as usize;
            hits += exact as usize;
        }
        assert!(hits > 2000 && free > 2000, "{hits} hits, {free} free");
        eprintln!("{hits} hits, {free} free, {separated} separated by face axes");
        assert!(
            separated * 10 > free * 8,
            "{separated} of {free} free pairs"
        );
    }

    /// Boxes in one frame, touching or a hair apart: the filter leaves them to the exact test
    /// until they are more than the slack apart.
    #[test]
    fn touching_boxes_are_left_to_the_exact_test() {
        let id = Frame::of(&Pose::identity());
        let a = Aab {
            centre: Vector3::zeros(),
            half: Vector3::new(0.01, 0.02, 0.03),
        };
        for (gap, apart) in [(0.0, false), (SLACK / 2.0, false), (2.0 * SLACK, true)] {
            let b = Aab {
                centre: Vector3::new(0.02 + gap, 0.0, 0.0),
                half: Vector3::new(0.01, 0.01, 0.01),
            };
            assert_eq!(faces_separate(&a, &b, &id), apart, "gap {gap}");
            assert_eq!(a.apart(&b), apart);
        }
    }

    /// Moving a box and moving it back gives bounds that hold the box, and moving through two
    /// frames is moving by their product.
    #[test]
    fn moves_compose_and_bound_the_box() {
        let mut rng = Rng::new(15);
        for _ in 0..200 {
            let (p, q) = (pose(&mut rng, 1.0), pose(&mut rng, 1.0));
            let b = aab(&mut rng, 0.5, 0.2);
            let (fp, fq) = (Frame::of(&p), Frame::of(&q));
            let two = b.moved(&fq).moved(&fp);
            let one = b.moved(&fp.then(&fq));
            assert!((two.centre - one.centre).norm() < 1e-12);
            assert!((0..3).all(|j| two.half[j] >= one.half[j] - 1e-12));
            let back = b.moved(&fp).moved_back(&fp);
            assert!((back.centre - b.centre).norm() < 1e-12);
            assert!((0..3).all(|j| back.half[j] >= b.half[j] - 1e-12));
            // The corners of the box, moved, are inside its moved bounds.
            let m = b.moved(&fp);
            for k in 0..8 {
                let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                let c = b.centre + Vector3::new(s(1), s(2), s(4)).component_mul(&b.half);
                let w = fp.apply(&c) - m.centre;
                assert!((0..3).all(|j| w[j].abs() <= m.half[j] + 1e-12));
            }
            let u = b.union(&m);
            assert!(
                (0..3).all(|j| (u.centre[j] - b.centre[j]).abs() + b.half[j] <= u.half[j] + 1e-12)
            );
        }
    }
}
