//! Oriented box against a vertical cylinder, exactly: the box clipped to the cylinder's z slab is a
//! convex polytope, which meets the cylinder when its shadow on the xy plane comes within the
//! radius of the axis.

use crate::shapes::{Obb, VerticalCylinder};

/// At most 8 corners and 12 edges × 2 planes.
const MAX_POINTS: usize = 32;

/// Whether the box comes within `margin` (m) of the cylinder.
///
/// Behaviour: the cylinder grown by `margin` (radius + margin, slab widened by margin both ways)
/// is tested exactly, which is never "free" within `margin` and may report contact up to
/// `margin * (sqrt(2) - 1)` farther at the rims. No allocation.
pub fn obb_cylinder(b: &Obb, cyl: &VerticalCylinder, margin: f64) -> bool {
    let m = margin.max(0.0);
    let (lo, hi) = (cyl.bottom - m, cyl.top + m);
    let corners = b.corners();
    let mut pts = [[0.0f64; 2]; MAX_POINTS];
    let mut n = 0;
    for c in &corners {
        if c.z >= lo && c.z <= hi {
            pts[n] = [c.x, c.y];
            n += 1;
        }
    }
    // Edges join corners whose indices differ in one bit (see `Obb::corners`).
    for i in 0..8 {
        for bit in [1, 2, 4] {
            if i & bit != 0 {
                continue;
            }
            let (p, q) = (corners[i], corners[i | bit]);
            for plane in [lo, hi] {
                if (p.z - plane) * (q.z - plane) < 0.0 {
                    let t = (plane - p.z) / (q.z - p.z);
                    pts[n] = [p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)];
                    n += 1;
                }
            }
        }
    }
    if n == 0 {
        return false;
    }
    let [cx, cy] = cyl.centre;
    shadow_distance(&mut pts[..n], [cx, cy]) <= cyl.radius + m
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

/// Distance from `p` to the convex hull of `pts` (0 inside), by Andrew's monotone chain.
fn shadow_distance(pts: &mut [[f64; 2]], p: [f64; 2]) -> f64 {
    pts.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut hull = [[0.0f64; 2]; 2 * MAX_POINTS];
    let mut k = 0;
    for pass in 0..2 {
        let start = k;
        let iter: &mut dyn Iterator<Item = &[f64; 2]> = if pass == 0 {
            &mut pts.iter()
        } else {
            &mut pts.iter().rev()
        };
        for &q in iter {
            while k >= start + 2 && cross(hull[k - 2], hull[k - 1], q) <= 0.0 {
                k -= 1;
            }
            hull[k] = q;
            k += 1;
        }
        k -= 1; // the last point of each chain starts the other one
    }
    let hull = &hull[..k.max(1)];
    if hull.len() == 1 {
        return (p[0] - hull[0][0]).hypot(p[1] - hull[0][1]);
    }
    let inside = hull.len() >= 3
        && (0..hull.len()).all(|i| cross(hull[i], hull[(i + 1) % hull.len()], p) >= 0.0);
    if inside {
        return 0.0;
    }
    (0..hull.len())
        .map(|i| point_segment(p, hull[i], hull[(i + 1) % hull.len()]))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::test_support::Rng;
    use crate::math::{Point3, Pose, Vector3};

    #[test]
    fn exact_against_dense_sampling() {
        let cyl = VerticalCylinder {
            centre: [0.1, -0.2],
            bottom: 0.0,
            top: 0.08,
            radius: 0.01,
        };
        let mut rng = Rng(31);
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..1500 {
            let half = Vector3::new(
                rng.uniform(0.002, 0.04),
                rng.uniform(0.002, 0.04),
                rng.uniform(0.002, 0.04),
            );
            let centre = Vector3::new(
                rng.uniform(0.03, 0.17),
                rng.uniform(-0.27, -0.13),
                rng.uniform(-0.04, 0.12),
            );
            let b = Obb {
                pose: Pose::from_parts(centre.into(), rng.rotation()),
                half,
            };
            let said = obb_cylinder(&b, &cyl, 0.0);
            // Grid points of the box: inside the cylinder means contact; the closest one bounds
            // how far the box can be when the test says contact.
            let n = 24;
            let step = 2.0 * half.max() / n as f64;
            let mut inside = false;
            let mut closest = f64::INFINITY;
            for i in 0..=n {
                for j in 0..=n {
                    for k in 0..=n {
                        let f = |v: usize, h: f64| (2.0 * v as f64 / n as f64 - 1.0) * h;
                        let p = b.pose * Point3::new(f(i, half.x), f(j, half.y), f(k, half.z));
                        let radial = (p.x - 0.1).hypot(p.y + 0.2);
                        let out_z = (-p.z).max(p.z - 0.08).max(0.0);
                        inside |= radial <= 0.01 && out_z == 0.0;
                        closest = closest.min((radial - 0.01).max(0.0).hypot(out_z));
                    }
                }
            }
            if inside {
                assert!(said, "{b:?}: a grid point is inside, the test says free");
            }
            if said {
                assert!(
                    closest <= 2.0 * step,
                    "{b:?}: contact reported {closest} m away"
                );
                hits += 1;
            } else {
                misses += 1;
            }
        }
        assert!(hits > 200 && misses > 200, "{hits} hits, {misses} misses");
    }
}
