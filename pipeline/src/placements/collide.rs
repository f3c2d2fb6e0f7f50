//! Intersection tests the stage needs beyond `regrasp_query::collide`: a triangle against a box
//! (separating axes) and a box against the vertical pin cylinder (through the box's cross-section
//! with the pin's height range), plus axis-aligned bounds for culling. Both tests are exact up to
//! a rounding margin of 1e-12 m, and touching counts as intersecting.

use super::plane2d::{self, P2};
use regrasp_query::math::{Matrix3, Point3, Real, Vector3};
use regrasp_query::shapes::Obb;

const MARGIN: Real = 1e-12;

/// The box's axes (columns) and centre.
fn frame(b: &Obb) -> (Matrix3, Vector3) {
    (
        *b.pose.rotation.to_rotation_matrix().matrix(),
        b.pose.translation.vector,
    )
}

/// The radius of the box's projection on a unit or non-unit axis.
fn radius(axes: &Matrix3, half: &Vector3, axis: &Vector3) -> Real {
    (0..3)
        .map(|i| half[i] * axes.column(i).dot(axis).abs())
        .sum()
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

/// Whether a triangle intersects a box (13 separating axes).
pub fn triangle_obb(tri: &[Point3; 3], b: &Obb) -> bool {
    let (r, c) = frame(b);
    let v = tri.map(|p| p.coords - c);
    let separated = |axis: Vector3| {
        let len = axis.norm();
        if len < 1e-12 {
            return false;
        }
        let p = v.map(|x| x.dot(&axis));
        let (lo, hi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
        let rad = radius(&r, &b.half, &axis) + MARGIN * len;
        lo > rad || hi < -rad
    };
    let edges = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    if separated(edges[0].cross(&edges[1])) {
        return false;
    }
    for i in 0..3 {
        if separated(r.column(i).into()) {
            return false;
        }
        for e in &edges {
            if separated(r.column(i).cross(e)) {
                return false;
            }
        }
    }
    true
}

/// Whether a box intersects the vertical cylinder of radius `r` on the z axis from z = 0 to
/// z = `h`. Exact: the box's cross-section with the slab 0 <= z <= h is a convex polytope, whose
/// shadow on the xy plane (the hull of its projected vertices) must come within `r` of the axis.
pub fn obb_vertical_cylinder(b: &Obb, r: Real, h: Real) -> bool {
    let (lo, hi) = obb_aabb(b);
    if hi.z < 0.0 || lo.z > h || lo.x > r || hi.x < -r || lo.y > r || hi.y < -r {
        return false;
    }
    let corners = b.corners();
    let mut shadow: Vec<P2> = corners
        .iter()
        .filter(|p| p.z >= 0.0 && p.z <= h)
        .map(|p| [p.x, p.y])
        .collect();
    // Box edges join corners differing in one bit of their index (see `Obb::corners`).
    for i in 0..8 {
        for bit in [1, 2, 4] {
            let j = i | bit;
            if j == i {
                continue;
            }
            let (p, q) = (corners[i], corners[j]);
            for plane in [0.0, h] {
                if (p.z - plane) * (q.z - plane) < 0.0 {
                    let t = (plane - p.z) / (q.z - p.z);
                    shadow.push([p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)]);
                }
            }
        }
    }
    let hull: Vec<P2> = plane2d::convex_hull_2d(&shadow, 0.0)
        .into_iter()
        .map(|i| shadow[i])
        .collect();
    plane2d::convex_distance(&hull, [0.0, 0.0]) <= r + MARGIN
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests_support::Rng;
    use regrasp_query::math::Pose;

    fn random_box(rng: &mut Rng, spread: Real) -> Obb {
        let t = Vector3::new(
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
        );
        Obb {
            pose: Pose::new(t, rng.unit_vector() * rng.uniform(0.0, 3.0)),
            half: Vector3::new(
                rng.uniform(0.01, 0.3),
                rng.uniform(0.01, 0.3),
                rng.uniform(0.01, 0.3),
            ),
        }
    }

    fn inside(b: &Obb, p: &Point3) -> bool {
        let l = b.pose.inverse_transform_point(p);
        (0..3).all(|i| l[i].abs() <= b.half[i])
    }

    /// Points of `b` on a grid (faces and interior), in its parent frame.
    fn samples(b: &Obb, n: usize) -> Vec<Point3> {
        let mut out = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                for k in 0..=n {
                    let f = |m: usize, h: Real| (2.0 * m as Real / n as Real - 1.0) * h;
                    out.push(b.pose * Point3::new(f(i, b.half.x), f(j, b.half.y), f(k, b.half.z)));
                }
            }
        }
        out
    }

    #[test]
    fn triangle_box_and_cylinder_agree_with_point_sampling() {
        let mut rng = Rng::new(5);
        let (mut tri_hits, mut cyl_hits, mut cyl_misses) = (0, 0, 0);
        for _ in 0..400 {
            let b = random_box(&mut rng, 0.4);
            let tri = [0, 1, 2].map(|_| {
                Point3::new(
                    rng.uniform(-0.6, 0.6),
                    rng.uniform(-0.6, 0.6),
                    rng.uniform(-0.6, 0.6),
                )
            });
            let mut on_tri = Vec::new();
            for i in 0..=80 {
                for j in 0..=(80 - i) {
                    let (u, v) = (i as Real / 80.0, j as Real / 80.0);
                    on_tri.push(Point3::from(
                        tri[0].coords * (1.0 - u - v) + tri[1].coords * u + tri[2].coords * v,
                    ));
                }
            }
            let sampled = on_tri.iter().any(|p| inside(&b, p));
            if sampled {
                tri_hits += 1;
                assert!(triangle_obb(&tri, &b));
            } else if triangle_obb(&tri, &b) {
                let near = on_tri
                    .iter()
                    .map(|p| {
                        let l = b.pose.inverse_transform_point(p);
                        (0..3)
                            .map(|i| (l[i].abs() - b.half[i]).max(0.0))
                            .fold(0.0, Real::max)
                    })
                    .fold(Real::INFINITY, Real::min);
                assert!(near < 0.02, "reported hit is {near} away from the box");
            }
            let (r, h) = (0.1, 0.3);
            let in_cyl = |p: &Point3| p.z >= 0.0 && p.z <= h && p.x.hypot(p.y) <= r;
            let sampled = samples(&b, 30).iter().any(in_cyl);
            let exact = obb_vertical_cylinder(&b, r, h);
            if sampled {
                cyl_hits += 1;
                assert!(exact);
            } else if exact {
                assert!(samples(&b, 120)
                    .iter()
                    .any(|p| p.z >= -1e-9 && p.z <= h + 1e-9 && p.x.hypot(p.y) <= r + 0.01));
            } else {
                cyl_misses += 1;
            }
        }
        assert!(
            tri_hits > 30 && cyl_hits > 30 && cyl_misses > 30,
            "{tri_hits} {cyl_hits} {cyl_misses}"
        );
    }
}
