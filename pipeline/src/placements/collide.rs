//! The placements stage's culling bounds, as (min, max) corner points, and the rounding margin
//! it uses with the exact tests of `regrasp_query::collide` (`triangle_obb`, `obb_cylinder`,
//! `obb_obb`, and `aabb` for the bounds themselves).

use regrasp_query::collide::aabb::Aabb;
use regrasp_query::math::{Point3, Real};
use regrasp_query::shapes::Obb;

/// The rounding margin of the stage's collision tests, m: touching counts as intersecting, and
/// a contact within 1e-12 m of touching does too.
pub const MARGIN: Real = 1e-12;

/// The axis-aligned bounds (min, max) of a box: [`Aabb::of_obb`] as the corner points.
pub fn obb_aabb(b: &Obb) -> (Point3, Point3) {
    let a = Aabb::of_obb(b);
    (Point3::from(a.min), Point3::from(a.max))
}

/// Whether two axis-aligned bounds overlap.
pub fn aabb_overlap(a: &(Point3, Point3), b: &(Point3, Point3)) -> bool {
    (0..3).all(|i| a.0[i] <= b.1[i] + MARGIN && b.0[i] <= a.1[i] + MARGIN)
}
