//! Collision queries between the cell's shapes: capsules (arm links), oriented boxes (gripper,
//! supports, fixtures), vertical cylinders (the pin), triangles (a part's mesh) and half-spaces
//! (the table `z <= h`), and axis-aligned bounds for culling before them (`aabb`).
//!
//! One file per shape pair, as in parry. Each pair has `intersects(a, b, margin)`: true when the
//! shapes are within `margin` metres of each other (touching counts; a negative margin counts as
//! zero). Pairs whose distance is cheap also have `distance(a, b)`: the Euclidean distance between
//! the closest points, 0 when the shapes overlap (no penetration depth).
//!
//! Exactness: segment–segment, capsule–capsule, capsule–box and the half-space tests are exact up
//! to rounding. Box–box is exact at margin 0 (separating axis theorem, with a 1e-12 guard that only
//! errs towards "intersects"); with a margin it tests the first box grown by the margin along its
//! axes, so it may report contact up to `margin * sqrt(3)` away, never "free" within `margin`.
//!
//! ```
//! use regrasp_query::collide::{capsule_obb, halfspace::HalfSpace};
//! use regrasp_query::math::{Point3, Vector3};
//! use regrasp_query::shapes::{Capsule, Obb};
//! let cap = Capsule { a: Point3::new(0.0, 0.0, 0.3), b: Point3::new(1.0, 0.0, 0.3), radius: 0.05 };
//! let table_leg = Obb::from_min_max(Vector3::new(0.4, -0.1, 0.0), Vector3::new(0.6, 0.1, 0.2));
//! assert!((capsule_obb::distance(&cap, &table_leg) - 0.05).abs() < 1e-12);
//! assert!(!capsule_obb::intersects(&cap, &table_leg, 0.0));
//! assert!(capsule_obb::intersects(&cap, &table_leg, 0.06));
//! assert!(!HalfSpace::table(0.0).intersects_capsule(&cap, 0.0));
//! ```

pub mod aabb;
pub mod capsule_capsule;
pub mod capsule_obb;
pub mod halfspace;
pub mod obb_cylinder;
pub mod obb_obb;
pub mod point;
pub mod segment;
pub mod triangle_obb;

#[cfg(test)]
mod test_support;

/// The margin as used by every test: negative values count as zero.
#[inline]
pub(crate) fn clearance(margin: f64) -> f64 {
    margin.max(0.0)
}
