//! The two-contact force-closure test of a parallel-jaw grasp.

use regrasp_query::math::{Point3, Real, Vector3};

/// Force closure of two frictional point contacts squeezed along the line through them.
///
/// `c0`, `c1` are the contacts and `n0`, `n1` their outward unit normals; the pad at `c0` pushes
/// towards `c1` and the other way round. The grasp is in force closure when the contact line lies
/// inside both friction cones (half-angle `atan(friction)`) about the inward normals.
///
/// Returns the quality, the cone half-angle less the larger of the two angles between the line
/// and an inward normal (rad, >= 0), or `None` when a cone is left or the contacts coincide.
pub fn force_closure(
    c0: &Point3,
    n0: &Vector3,
    c1: &Point3,
    n1: &Vector3,
    friction: Real,
) -> Option<Real> {
    let d = c1 - c0;
    let len = d.norm();
    if len == 0.0 || !len.is_finite() {
        return None;
    }
    let d = d / len;
    let half = friction.atan();
    // The pad at c0 pushes along +d against the inward normal -n0; the pad at c1 along -d
    // against -n1, i.e. the angle between d and n1.
    let a0 = angle(&d, &-n0);
    let a1 = angle(&d, n1);
    let worst = a0.max(a1);
    (worst <= half).then_some(half - worst)
}

/// The angle between two unit vectors, robust near 0 and pi.
pub fn angle(a: &Vector3, b: &Vector3) -> Real {
    a.cross(b).norm().atan2(a.dot(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_faces_close_and_tilted_ones_lose_margin_until_outside_the_cone() {
        let c0 = Point3::new(0.0, -0.02, 0.0);
        let c1 = Point3::new(0.0, 0.02, 0.0);
        let q = force_closure(&c0, &-Vector3::y(), &c1, &Vector3::y(), 0.5).unwrap();
        assert!((q - 0.5f64.atan()).abs() < 1e-12);
        // Tilt the second normal by 0.3 rad: margin atan(0.5) - 0.3.
        let n1 = Vector3::new(0.3f64.sin(), 0.3f64.cos(), 0.0);
        let q = force_closure(&c0, &-Vector3::y(), &c1, &n1, 0.5).unwrap();
        assert!((q - (0.5f64.atan() - 0.3)).abs() < 1e-12);
        let n1 = Vector3::new(0.5f64.sin(), 0.5f64.cos(), 0.0);
        assert!(force_closure(&c0, &-Vector3::y(), &c1, &n1, 0.5).is_none());
        // Normals pointing inwards (a slot seen from inside): no closure.
        assert!(force_closure(&c0, &Vector3::y(), &c1, &-Vector3::y(), 0.5).is_none());
        assert!(force_closure(&c0, &-Vector3::y(), &c0, &Vector3::y(), 0.5).is_none());
    }
}
