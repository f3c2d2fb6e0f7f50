//! Collision shapes of the cell, as plain data: oriented boxes, capsules and vertical cylinders.
//!
//! The algorithms that test them live in `collide`; these types only hold geometry.

use crate::math::{Point3, Pose, Real, Vector3};

/// An oriented box: a centre pose and half extents along the pose's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obb {
    /// The box frame: origin at the centre, axes along the edges.
    pub pose: Pose,
    /// Half extents along x, y, z of the box frame, m.
    pub half: Vector3,
}

impl Obb {
    /// The axis-aligned box (in its parent frame) between two corners.
    pub fn from_min_max(min: Vector3, max: Vector3) -> Obb {
        let centre = (min + max) * 0.5;
        Obb {
            pose: Pose::translation(centre.x, centre.y, centre.z),
            half: (max - min) * 0.5,
        }
    }

    /// The same box expressed in another frame: `frame_t_parent * self`.
    pub fn transformed(&self, frame_t_parent: &Pose) -> Obb {
        Obb {
            pose: frame_t_parent * self.pose,
            half: self.half,
        }
    }

    /// The eight corners, in the parent frame.
    pub fn corners(&self) -> [Point3; 8] {
        let mut out = [Point3::origin(); 8];
        for (i, c) in out.iter_mut().enumerate() {
            let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
            let local = Point3::new(s(1) * self.half.x, s(2) * self.half.y, s(4) * self.half.z);
            *c = self.pose * local;
        }
        out
    }

    /// Lowest z of the box in its parent frame.
    pub fn min_z(&self) -> Real {
        let r = self.pose.rotation.to_rotation_matrix();
        let m = r.matrix();
        self.pose.translation.vector.z
            - (m[(2, 0)].abs() * self.half.x
                + m[(2, 1)].abs() * self.half.y
                + m[(2, 2)].abs() * self.half.z)
    }
}

/// A capsule: the points within `radius` of the segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// One end of the core segment.
    pub a: Point3,
    /// The other end.
    pub b: Point3,
    /// Radius, m.
    pub radius: Real,
}

impl Capsule {
    /// Lowest z of the capsule.
    pub fn min_z(&self) -> Real {
        self.a.z.min(self.b.z) - self.radius
    }
}

/// A vertical cylinder standing on the table (the pin): axis through world (x, y), from `bottom`
/// to `top`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerticalCylinder {
    /// World (x, y) of the axis, m.
    pub centre: [Real; 2],
    /// z of the bottom face, m.
    pub bottom: Real,
    /// z of the top face, m.
    pub top: Real,
    /// Radius, m.
    pub radius: Real,
}

impl VerticalCylinder {
    /// The capsule around the axis from `bottom` to `top`: it holds the cylinder.
    pub fn hull(&self) -> Capsule {
        let [x, y] = self.centre;
        Capsule {
            a: Point3::new(x, y, self.bottom),
            b: Point3::new(x, y, self.top),
            radius: self.radius,
        }
    }

    /// Whether the z range `[lo, hi]` meets the cylinder's slab grown by `margin`.
    pub fn slab_meets(&self, lo: Real, hi: Real, margin: Real) -> bool {
        let m = margin.max(0.0);
        lo <= self.top + m && hi >= self.bottom - m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_z_of_a_rotated_box_matches_its_lowest_corner() {
        let b = Obb {
            pose: Pose::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.3, -0.7, 0.2)),
            half: Vector3::new(0.1, 0.2, 0.3),
        };
        let lowest = b
            .corners()
            .iter()
            .map(|c| c.z)
            .fold(f64::INFINITY, f64::min);
        assert!((b.min_z() - lowest).abs() < 1e-12);
    }
}
