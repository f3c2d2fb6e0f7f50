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

/// What the separating axis test of two boxes certainly says, from the filter's side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// An axis separates them by more than [`SLACK`]: the exact test says "free".
    Separated,
    /// Every one of the fifteen axes overlaps them by more than [`SLACK`], or a point lies in
    /// both more than [`SLACK`] from every face: the boxes intersect, and the exact test says
    /// "intersects" (its rounding, far below the slack, cannot separate them, and its parallel
    /// guard only widens them); their bounds overlap.
    Overlapping,
    /// Neither: only the exact test can tell.
    Undecided,
}

/// The separating axis test of box `a` (axis-aligned in frame A; grown by the margin the exact
/// test grows its first box by) and box `b` (axis-aligned in frame B), `b_t_a` the pose of frame
/// A in frame B, given `a_in_b = a.moved(b_t_a)` and `b_in_a = b.moved_back(b_t_a)`: B's three
/// face axes, A's three, then the nine edge axes with `obb_obb::intersects`'s formulas on the
/// shared rotation (unnormalised axes, as there), each decided only beyond [`SLACK`]. An edge
/// axis of parallel edges (zero) overlaps by nothing, so boxes with parallel edges are judged
/// overlapping by a common point instead ([`common_point`]).
pub fn classify(a: &Aab, a_in_b: &Aab, b: &Aab, b_in_a: &Aab, b_t_a: &Frame) -> Verdict {
    let mut undecided = false;
    // Whether the axis separates; an axis overlapping by less than the slack leaves it undecided.
    let mut separates = |d: Real, radii: Real| {
        let gap = d.abs() - radii;
        undecided |= gap >= -SLACK;
        gap > SLACK
    };
    for j in 0..3 {
        if separates(a_in_b.centre[j] - b.centre[j], a_in_b.half[j] + b.half[j]) {
            return Verdict::Separated;
        }
    }
    let t = b_in_a.centre - a.centre;
    for i in 0..3 {
        if separates(t[i], a.half[i] + b_in_a.half[i]) {
            return Verdict::Separated;
        }
    }
    // Edge A_i x B_j. The exact test's rotation (B's axes in A's frame, by column) is r^T here.
    let (r, abs) = (&b_t_a.r, &b_t_a.abs);
    let (ha, hb) = (&a.half, &b.half);
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let ra = ha[i1] * abs[(j, i2)] + ha[i2] * abs[(j, i1)];
            let rb = hb[j1] * abs[(j2, i)] + hb[j2] * abs[(j1, i)];
            if separates(t[i2] * r[(j, i1)] - t[i1] * r[(j, i2)], ra + rb) {
                return Verdict::Separated;
            }
        }
    }
    if undecided && !common_point(a, a_in_b, b, b_in_a, b_t_a) {
        Verdict::Undecided
    } else {
        Verdict::Overlapping
    }
}

/// How deep `p` lies inside the box: its least distance to a face plane (negative outside).
fn depth(b: &Aab, p: &Vector3) -> Real {
    let d = b.half - (p - b.centre).abs();
    d.x.min(d.y).min(d.z)
}

/// The centre of the overlap of two boxes axis-aligned in one frame.
fn overlap_centre(a: &Aab, b: &Aab) -> Vector3 {
    let lo = (a.centre - a.half).sup(&(b.centre - b.half));
    let hi = (a.centre + a.half).inf(&(b.centre + b.half));
    (lo + hi) / 2.0
}

/// Whether a point lies inside both boxes more than [`SLACK`] from every face (arguments as
/// [`classify`]'s): the centre of `a`'s overlap with `b`'s bounds, tried in `b`, or the other way
/// round (for boxes with parallel axes, the centre of their overlap).
fn common_point(a: &Aab, a_in_b: &Aab, b: &Aab, b_in_a: &Aab, b_t_a: &Frame) -> bool {
    let in_a = overlap_centre(a, b_in_a);
    if depth(a, &in_a) > SLACK && depth(b, &b_t_a.apply(&in_a)) > SLACK {
        return true;
    }
    let in_b = overlap_centre(b, a_in_b);
    depth(b, &in_b) > SLACK && depth(a, &b_t_a.r.tr_mul(&(in_b - b_t_a.t))) > SLACK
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
    /// boxes posed in the world frame) says "free", and wherever it says "overlapping",
    /// "intersects", at margin 0 and at a positive margin; and it leaves few pairs undecided.
    #[test]
    fn verdicts_agree_with_the_exact_test() {
        let mut rng = Rng::new(14);
        let (mut hits, mut free, mut undecided) = (0, 0, 0);
        for case in 0..20_000 {
            let (world_t_a, mut world_t_b) = (pose(&mut rng, 0.06), pose(&mut rng, 0.06));
            let (mut a, mut b) = (aab(&mut rng, 0.04, 0.06), aab(&mut rng, 0.04, 0.06));
            if case % 4 == 1 {
                // On a lattice in one frame, with quarter turns: faces and edges exactly touching
                // or overlapping by whole steps, where the exact test's rounding decides.
                let snap = |v: Vector3, step: Real| v.map(|x| (x / step).round() * step);
                let turn = Quat::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
                world_t_b = world_t_a * Pose::from_parts(Vector3::zeros().into(), turn);
                a.centre = snap(a.centre, 0.01);
                b.centre = turn.inverse() * snap(turn * b.centre, 0.01);
                (a.half, b.half) = (snap(a.half, 0.005), snap(b.half, 0.005));
                a.half = a.half.map(|h| h.max(0.005));
                b.half = b.half.map(|h| h.max(0.005));
            }
            let margin = if case % 3 == 0 {
                rng.uniform(0.0, 0.01)
            } else {
                0.0
            };
            let b_t_a = Frame::of(&(world_t_b.inverse() * world_t_a));
            let grown = a.grown(margin);
            let (a_in_b, b_in_a) = (grown.moved(&b_t_a), b.moved_back(&b_t_a));
            let said = classify(&grown, &a_in_b, &b, &b_in_a, &b_t_a);
            let exact = obb_obb::intersects(&obb(&a, &world_t_a), &obb(&b, &world_t_b), margin);
            match said {
                Verdict::Separated => assert!(!exact, "case {case}: {a:?} {b:?} separated"),
                Verdict::Overlapping => assert!(exact, "case {case}: {a:?} {b:?} overlapping"),
                Verdict::Undecided => undecided += 1,
            }
            free += !exact as usize;
            hits += exact as usize;
        }
        eprintln!("{hits} hits, {free} free, {undecided} undecided");
        assert!(hits > 2000 && free > 2000, "{hits} hits, {free} free");
        // Only touching lattice boxes are left undecided.
        assert!(undecided > 100 && undecided < 2500, "{undecided} undecided");
    }

    /// Boxes in one frame, touching or a hair apart or a hair overlapping: the filter leaves
    /// them to the exact test unless they are more than the slack apart or overlapping, also
    /// along an edge axis.
    #[test]
    fn touching_boxes_are_left_to_the_exact_test() {
        let id = Frame::of(&Pose::identity());
        let a = Aab {
            centre: Vector3::zeros(),
            half: Vector3::new(0.01, 0.02, 0.03),
        };
        let b = |x: Real| Aab {
            centre: Vector3::new(x, 0.0, 0.0),
            half: Vector3::new(0.01, 0.01, 0.01),
        };
        let verdict = |b: &Aab, f: &Frame| classify(&a, &a.moved(f), b, &b.moved_back(f), f);
        for (gap, want) in [
            (-4.0 * SLACK, Verdict::Overlapping),
            (-SLACK, Verdict::Undecided),
            (0.0, Verdict::Undecided),
            (SLACK / 2.0, Verdict::Undecided),
            (2.0 * SLACK, Verdict::Separated),
        ] {
            assert_eq!(verdict(&b(0.02 + gap), &id), want, "gap {gap}");
            assert_eq!(a.apart(&b(0.02 + gap)), want == Verdict::Separated);
        }
        // Two unit cubes, one turned 45 deg about z and the other about y, their perpendicular
        // edges touching when the centres are 2 sqrt(1/2) apart along x: only the cross axis
        // separates them (as in `obb_obb`'s own test).
        let q = std::f64::consts::FRAC_PI_4;
        let cube = Aab {
            centre: Vector3::zeros(),
            half: Vector3::repeat(0.5),
        };
        let contact = 2.0 * 0.5f64.sqrt();
        for (gap, want) in [
            (1e-6, Verdict::Separated),
            (0.0, Verdict::Undecided),
            (-1e-6, Verdict::Overlapping),
        ] {
            let world_t_a = Pose::from_parts(
                Vector3::zeros().into(),
                Quat::from_euler_angles(0.0, 0.0, q),
            );
            let world_t_b = Pose::from_parts(
                Vector3::new(contact + gap, 0.0, 0.0).into(),
                Quat::from_euler_angles(0.0, q, 0.0),
            );
            let f = Frame::of(&(world_t_b.inverse() * world_t_a));
            let (a_in_b, b_in_a) = (cube.moved(&f), cube.moved_back(&f));
            assert!(
                !a_in_b.apart(&cube) && !cube.apart(&b_in_a),
                "faces overlap"
            );
            assert_eq!(
                classify(&cube, &a_in_b, &cube, &b_in_a, &f),
                want,
                "gap {gap}"
            );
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
