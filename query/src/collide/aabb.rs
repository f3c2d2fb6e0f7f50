//! Axis-aligned bounding boxes, for rejecting far obstacles before the exact tests.

use crate::math::{Real, Vector3};
use crate::shapes::{Capsule, Obb};

/// An axis-aligned box (in the frame of the shapes it bounds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The lower corner.
    pub min: Vector3,
    /// The upper corner.
    pub max: Vector3,
}

impl Aabb {
    /// The tight bounds of an oriented box: its support along each world axis.
    pub fn of_obb(b: &Obb) -> Aabb {
        let r = b.pose.rotation.to_rotation_matrix();
        let m = r.matrix();
        let c = b.pose.translation.vector;
        let reach = Vector3::from_fn(|i, _| (0..3).map(|j| m[(i, j)].abs() * b.half[j]).sum());
        Aabb {
            min: c - reach,
            max: c + reach,
        }
    }

    /// The tight bounds of a capsule.
    pub fn of_capsule(c: &Capsule) -> Aabb {
        let r = Vector3::repeat(c.radius);
        Aabb {
            min: c.a.coords.inf(&c.b.coords) - r,
            max: c.a.coords.sup(&c.b.coords) + r,
        }
    }

    /// Whether the two boxes come within `margin` of each other along every axis (a necessary
    /// condition for their contents to be within `margin`).
    pub fn overlaps(&self, other: &Aabb, margin: Real) -> bool {
        let m = margin.max(0.0);
        (0..3).all(|i| self.min[i] <= other.max[i] + m && other.min[i] <= self.max[i] + m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Point3, Pose};

    #[test]
    fn obb_bounds_hold_the_corners_and_touch_them() {
        let b = Obb {
            pose: Pose::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.5, -0.4, 1.1)),
            half: Vector3::new(0.1, 0.02, 0.3),
        };
        let a = Aabb::of_obb(&b);
        let corners = b.corners();
        for i in 0..3 {
            let lo = corners.iter().map(|c| c[i]).fold(f64::INFINITY, f64::min);
            let hi = corners
                .iter()
                .map(|c| c[i])
                .fold(f64::NEG_INFINITY, f64::max);
            assert!((a.min[i] - lo).abs() < 1e-12 && (a.max[i] - hi).abs() < 1e-12);
        }
        let c = Capsule {
            a: Point3::new(0.0, 0.0, 0.0),
            b: Point3::new(1.0, -1.0, 0.5),
            radius: 0.1,
        };
        let ca = Aabb::of_capsule(&c);
        assert_eq!(ca.min, Vector3::new(-0.1, -1.1, -0.1));
        assert_eq!(ca.max, Vector3::new(1.1, 0.1, 0.6));
        let far = Aabb {
            min: Vector3::new(1.2, 0.0, 0.0),
            max: Vector3::new(2.0, 1.0, 1.0),
        };
        assert!(!ca.overlaps(&far, 0.05) && ca.overlaps(&far, 0.11));
    }
}
