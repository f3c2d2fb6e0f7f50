//! Axis-aligned bounds for culling before the exact tests of `regrasp_query::collide`
//! (`triangle_obb`, `obb_cylinder`, `obb_obb`), which the stage uses with the same rounding
//! margin as these bounds.

use regrasp_query::math::{Matrix3, Point3, Real, Vector3};
use regrasp_query::shapes::Obb;

/// The rounding margin of the stage's collision tests, m: touching counts as intersecting, and
/// a contact within 1e-12 m of touching does too.
pub const MARGIN: Real = 1e-12;

/// The box's axes (columns) and centre.
fn frame(b: &Obb) -> (Matrix3, Vector3) {
    (
        *b.pose.rotation.to_rotation_matrix().matrix(),
        b.pose.translation.vector,
    )
}

/// The axis-aligned bounds (min, max) of a box.
pub fn obb_aabb(b: &Obb) -> (Point3, Point3) {
    let (r, c) = frame(b);
    let e = Vector3::from_fn(|i, _| (0..3).map(|k| (r[(i, k)] * b.half[k]).abs()).sum());
    (Point3::from(c - e), Point3::from(c + e))
}

/// Whether two axis-aligned bounds overlap.
pub fn aabb_overlap(a: &(Point3, Point3), b: &(Point3, Point3)) -> bool {
    (0..3).all(|i| a.0[i] <= b.1[i] + MARGIN && b.0[i] <= a.1[i] + MARGIN)
}
