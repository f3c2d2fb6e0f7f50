//! Shapes against a half-space, such as the table `z <= h`.

use super::clearance;
use crate::math::{Point3, Real, Vector3};
use crate::shapes::{Capsule, Obb};

/// The solid half-space `{x : normal · x <= offset}` (the normal points out of the solid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSpace {
    /// Outward unit normal.
    pub normal: nalgebra::Unit<Vector3>,
    /// Offset along the normal, m.
    pub offset: Real,
}

impl HalfSpace {
    /// The table: everything at or below height `h` (m), `z <= h`.
    pub fn table(h: Real) -> HalfSpace {
        HalfSpace {
            normal: Vector3::z_axis(),
            offset: h,
        }
    }

    /// Signed distance of a point from the boundary plane, m: negative inside the solid.
    pub fn signed_distance(&self, p: &Point3) -> Real {
        self.normal.dot(&p.coords) - self.offset
    }

    /// Signed distance of the capsule's deepest point from the plane, m: negative when the
    /// capsule dips into the solid (by that depth).
    pub fn capsule_signed_distance(&self, c: &Capsule) -> Real {
        self.signed_distance(&c.a).min(self.signed_distance(&c.b)) - c.radius
    }

    /// Signed distance of the box's deepest corner from the plane, m (negative inside).
    ///
    /// Exact: the box's support along the normal, `n · centre - Σ half_i |n · axis_i|`.
    pub fn obb_signed_distance(&self, b: &Obb) -> Real {
        let r = b.pose.rotation.to_rotation_matrix();
        let m = r.matrix();
        let n = self.normal.into_inner();
        let mut reach = 0.0;
        for i in 0..3 {
            reach += b.half[i] * n.dot(&m.column(i)).abs();
        }
        self.signed_distance(&b.pose.translation.vector.into()) - reach
    }

    /// Distance from the capsule to the solid, m; 0 when they touch or overlap.
    pub fn capsule_distance(&self, c: &Capsule) -> Real {
        self.capsule_signed_distance(c).max(0.0)
    }

    /// Distance from the box to the solid, m; 0 when they touch or overlap.
    pub fn obb_distance(&self, b: &Obb) -> Real {
        self.obb_signed_distance(b).max(0.0)
    }

    /// Whether the capsule comes within `margin` (m) of the solid.
    pub fn intersects_capsule(&self, c: &Capsule, margin: Real) -> bool {
        self.capsule_signed_distance(c) <= clearance(margin)
    }

    /// Whether the box comes within `margin` (m) of the solid.
    pub fn intersects_obb(&self, b: &Obb, margin: Real) -> bool {
        self.obb_signed_distance(b) <= clearance(margin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::test_support::Rng;

    fn random_plane(rng: &mut Rng) -> HalfSpace {
        let n = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let n = if n.norm() < 1e-3 { Vector3::z() } else { n };
        HalfSpace {
            normal: nalgebra::Unit::new_normalize(n),
            offset: rng.uniform(-0.3, 0.3),
        }
    }

    #[test]
    fn box_depth_is_its_lowest_corner() {
        let mut rng = Rng(61);
        for _ in 0..5_000 {
            let plane = random_plane(&mut rng);
            let b = rng.obb(0.3, 0.4);
            let lowest = b
                .corners()
                .iter()
                .map(|c| plane.signed_distance(c))
                .fold(f64::INFINITY, f64::min);
            assert!((plane.obb_signed_distance(&b) - lowest).abs() < 1e-12);
            let margin = rng.uniform(0.0, 0.05);
            if (lowest - margin).abs() > 1e-12 {
                assert_eq!(plane.intersects_obb(&b, margin), lowest <= margin);
            }
        }
        let table = HalfSpace::table(0.0);
        let b = Obb::from_min_max(Vector3::new(-1.0, -1.0, 0.02), Vector3::new(1.0, 1.0, 0.5));
        assert!((table.obb_distance(&b) - 0.02).abs() < 1e-15);
        assert!(!table.intersects_obb(&b, 0.019) && table.intersects_obb(&b, 0.021));
    }

    #[test]
    fn capsule_depth_matches_sampled_surface_points() {
        let mut rng = Rng(62);
        for _ in 0..3_000 {
            let plane = random_plane(&mut rng);
            let c = rng.capsule(0.5, 0.1, 0.4);
            let exact = plane.capsule_signed_distance(&c);
            // Volume samples never go deeper than the exact depth.
            let inside = (0..1_000)
                .map(|_| plane.signed_distance(&rng.point_in_capsule(&c)))
                .fold(f64::INFINITY, f64::min);
            assert!(inside >= exact - 1e-12, "{inside} below {exact}");
            if inside <= 0.0 {
                assert!(
                    plane.intersects_capsule(&c, 0.0),
                    "a sampled point is inside, test says free"
                );
            }
            // The deepest of many points on the end spheres comes within a fifth of the radius.
            let surface = (0..2_000)
                .map(|i| {
                    let end = if i % 2 == 0 { c.a } else { c.b };
                    plane.signed_distance(&(end + rng.unit_vector() * c.radius))
                })
                .fold(f64::INFINITY, f64::min);
            assert!(surface >= exact - 1e-12, "{surface} below {exact}");
            assert!(
                surface <= exact + 0.2 * c.radius + 1e-12,
                "{surface} far above {exact}"
            );
        }
        let table = HalfSpace::table(0.1);
        let c = Capsule {
            a: Point3::new(0.0, 0.0, 0.3),
            b: Point3::new(1.0, 0.0, 0.2),
            radius: 0.05,
        };
        assert!((table.capsule_distance(&c) - 0.05).abs() < 1e-15);
        assert!(!table.intersects_capsule(&c, 0.04) && table.intersects_capsule(&c, 0.06));
    }
}
