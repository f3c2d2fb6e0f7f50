//! Whether gravity can tip a part that stands on the table and leans on the pin.
//!
//! Static equilibrium over friction pyramids is necessary but not sufficient: when the pin touches
//! a face at right angles to the edge the part stands on, its normal force is parallel to that
//! edge and has no moment about it; a set of balancing forces exists (table friction along the
//! edge against a push of the pin, pin friction holding the part up), but nothing presses the part
//! against the pin, and released at rest it tips about the edge. So a stand is also asked about
//! the motion gravity drives: the rotation about the standing edge (or, on a point, about the
//! horizontal axis through it across the fall) that lowers the centre of mass. The table contacts
//! do not move in it; some pin contact must move into the pin. The figure is the cosine between
//! that contact's motion and the pin's push (the largest over the pin contacts): 1 when the pin
//! pushes straight against the tipping, 0 in the geometry above.

use regrasp_query::math::{Point3, Real, Vector3};

/// How firmly the pin blocks the tipping about the horizontal `axis` through `pivot` that lowers
/// `com`: the largest cosine, over the pin contacts (point, unit normal pushing the part), between
/// the contact's velocity in that rotation and the pin's push; -1 when no contact moves (all on
/// the axis) or the centre of mass is right above the axis (no tipping direction).
pub fn tip_block(pivot: &Point3, axis: &Vector3, com: &Point3, pin: &[(Point3, Vector3)]) -> Real {
    let descent = axis.cross(&(com - pivot)).z;
    if descent == 0.0 {
        return -1.0;
    }
    // The rotation omega = s axis moves the centre of mass at s (axis x r); down when s descent < 0.
    let omega = axis * -descent.signum();
    pin.iter()
        .filter_map(|(p, n)| {
            let v = omega.cross(&(p - pivot));
            let speed = v.norm();
            (speed > 1e-12).then(|| -v.dot(n) / speed)
        })
        .fold(-1.0, Real::max)
}

/// The horizontal axis through a point stand across the fall: perpendicular to the centre of
/// mass's horizontal offset from the stand; `None` when the centre of mass is right above it.
pub fn fall_axis(stand: &Point3, com: &Point3) -> Option<Vector3> {
    let r = Vector3::new(com.x - stand.x, com.y - stand.y, 0.0);
    (r.norm() > 1e-12).then(|| Vector3::z().cross(&r).normalize())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pin_across_the_edge_blocks_and_a_pin_along_it_does_not() {
        // Standing edge along x through the origin; centre of mass at y = 0.01, z = 0.03: the part
        // tips towards +y. A contact at (0, 0.02, 0.04) pushed by a pin on its +y side (normal -y).
        let (pivot, axis, com) = (Point3::origin(), Vector3::x(), Point3::new(0.0, 0.01, 0.03));
        let p = Point3::new(0.0, 0.02, 0.04);
        let across = tip_block(&pivot, &axis, &com, &[(p, -Vector3::y())]);
        // The contact moves along (0, 0.04, -0.02)/|.|: the cosine with -(-y) is 0.04/0.0447.
        assert!(
            (across - 0.04 / 0.02f64.hypot(0.04)).abs() < 1e-12,
            "{across}"
        );
        // The pin pushing along the edge (normal -x): the contact's motion is at right angles.
        let along = tip_block(&pivot, &axis, &com, &[(p, -Vector3::x())]);
        assert!(along.abs() < 1e-12, "{along}");
        // A pin on the far side (normal +y) is left behind: negative.
        assert!(tip_block(&pivot, &axis, &com, &[(p, Vector3::y())]) < 0.0);
        // The best of several contacts counts.
        let both = tip_block(
            &pivot,
            &axis,
            &com,
            &[(p, -Vector3::x()), (p, -Vector3::y())],
        );
        assert_eq!(both, across);
        // Falling the other way (centre of mass at -y) reverses the motion.
        let back = tip_block(
            &pivot,
            &axis,
            &Point3::new(0.0, -0.01, 0.03),
            &[(p, Vector3::y())],
        );
        assert!(back > 0.0, "{back}");
        assert_eq!(fall_axis(&pivot, &Point3::new(0.0, 0.0, 0.03)), None);
        let a = fall_axis(&pivot, &com).unwrap();
        assert!((a - (-Vector3::x())).norm() < 1e-12, "{a}");
        // The axis from fall_axis tips the centre of mass away from the stand, as tip_block wants.
        assert!(tip_block(&pivot, &a, &com, &[(p, -Vector3::y())]) > 0.5);
    }
}
