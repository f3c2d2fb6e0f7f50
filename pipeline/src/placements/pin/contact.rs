//! Where a part sliding horizontally first touches the pin, and whether it stays clear of it.
//!
//! The pin is the vertical cylinder of radius `r` from z = 0 to z = `h`, its axis through a point
//! of the xy plane. Only the part's surface inside the slab 0 <= z <= h can touch it, so the mesh
//! is cut to the slab once per orientation: its edges clipped to the slab plus the segments where
//! triangles cross the plane z = h. A disc of radius `r` first touches a convex polygon on its
//! boundary, so the clipped triangles' edges are all that a first contact needs.

use crate::geom2d::{self, P2};
use regrasp_query::math::{Point3, Real};

/// Part vertices whose z is at most this are on the table (rounding of the pose).
const BELOW: Real = 1e-12;

/// A piece of the part's surface boundary inside the slab.
#[derive(Clone, Copy, Debug)]
pub struct Segment {
    /// One end (in the slab).
    pub a: Point3,
    /// The other end.
    pub b: Point3,
}

impl Segment {
    /// The larger horizontal distance of its ends from the origin, m: the pin's axis is within
    /// its radius `r` of the segment only at distances up to this plus `r` along any ray.
    pub fn reach(&self) -> Real {
        plane2d_norm(xy(&self.a)).max(plane2d_norm(xy(&self.b)))
    }
}

fn xy(p: &Point3) -> P2 {
    P2::new(p.x, p.y)
}

fn lerp(p: &Point3, q: &Point3, t: Real) -> Point3 {
    Point3::from(p.coords + (q.coords - p.coords) * t)
}

/// The part of segment `p`-`q` inside `lo <= z <= hi`, if any.
fn clip(p: &Point3, q: &Point3, lo: Real, hi: Real) -> Option<(Point3, Point3)> {
    let (mut t0, mut t1) = (0.0, 1.0);
    let dz = q.z - p.z;
    for (bound, sign) in [(lo, 1.0), (hi, -1.0)] {
        // Inside when sign * (z - bound) >= 0.
        let f0 = sign * (p.z - bound);
        let df = sign * dz;
        if df == 0.0 {
            if f0 < 0.0 {
                return None;
            }
        } else {
            let t = -f0 / df;
            if df > 0.0 {
                t0 = Real::max(t0, t);
            } else {
                t1 = Real::min(t1, t);
            }
        }
    }
    (t0 <= t1).then(|| (lerp(p, q, t0), lerp(p, q, t1)))
}

/// The slab segments of a posed mesh: its clipped edges in order, then the triangles' cuts.
pub fn slab_segments(
    verts: &[Point3],
    edges: &[[u32; 2]],
    triangles: &[[u32; 3]],
    h: Real,
) -> Vec<Segment> {
    let mut out = Vec::new();
    let mut push = |a: Point3, b: Point3| out.push(Segment { a, b });
    for e in edges {
        if let Some((a, b)) = clip(&verts[e[0] as usize], &verts[e[1] as usize], -BELOW, h) {
            push(a, b);
        }
    }
    // No triangle crosses the cut when the part is lower than the pin.
    let top = verts
        .iter()
        .map(|p| p.z)
        .fold(Real::NEG_INFINITY, Real::max);
    for t in triangles.iter().filter(|_| top > h) {
        let c = t.map(|i| verts[i as usize]);
        // Most triangles are wholly below or above the cut.
        if c.iter().all(|p| p.z < h) || c.iter().all(|p| p.z > h) {
            continue;
        }
        let mut cut = [Point3::origin(); 2];
        let mut n = 0;
        for i in 0..3 {
            let (p, q) = (c[i], c[(i + 1) % 3]);
            if (p.z - h) * (q.z - h) < 0.0 && n < 2 {
                cut[n] = lerp(&p, &q, (h - p.z) / (q.z - p.z));
                n += 1;
            }
        }
        if n == 2 {
            push(cut[0], cut[1]);
        }
    }
    out
}

fn plane2d_norm(p: P2) -> Real {
    p[0].hypot(p[1])
}

/// The first touch of the pin coming from far away along the ray `s * dir` (`s >= 0`, unit
/// `dir`) towards the origin: the largest `s` at which its axis is within `r` of a segment, and
/// the part's points that touch it there (every segment within `tol` of that `s`; a vertical
/// segment touches along its length and gives both ends). `None` when the ray misses the part.
pub fn first_contact(segs: &[Segment], dir: P2, r: Real, tol: Real) -> Option<(Real, Vec<Point3>)> {
    let mut best: Option<Real> = None;
    let mut near: Vec<(Real, usize)> = Vec::new();
    // One pass: only the segments in the strip within r of the ray's line can touch (a narrow
    // strip of a big mesh's), and only those reaching ahead of the best contact so far can beat
    // it, so no ordering is needed to prune.
    for (i, seg) in segs.iter().enumerate() {
        // Both ends more than r to the same side of the ray's line: no contact.
        let (da, db) = (
            dir[0] * seg.a.y - dir[1] * seg.a.x,
            dir[0] * seg.b.y - dir[1] * seg.b.x,
        );
        if (da > r && db > r) || (da < -r && db < -r) {
            continue;
        }
        // The axis at s dir is within r of the segment only if s <= (its farthest end along dir) + r.
        let ahead = (dir[0] * seg.a.x + dir[1] * seg.a.y).max(dir[0] * seg.b.x + dir[1] * seg.b.y);
        if best.is_some_and(|b| ahead + r < b - tol) {
            continue;
        }
        let Some(s) = geom2d::ray_last_within(dir, xy(&seg.a), xy(&seg.b), r) else {
            continue;
        };
        if best.is_none_or(|b| s > b) {
            best = Some(s);
        }
        if s >= best.unwrap_or(s) - tol {
            near.push((s, i));
        }
    }
    let s = best?;
    // The touching segments by decreasing reach, ties in mesh order: the order of the points.
    near.retain(|&(si, _)| si >= s - tol);
    near.sort_by(|x, y| {
        segs[y.1]
            .reach()
            .total_cmp(&segs[x.1].reach())
            .then(x.1.cmp(&y.1))
    });
    let axis = P2::new(s * dir[0], s * dir[1]);
    let mut points: Vec<Point3> = Vec::new();
    let mut add = |p: Point3| {
        if !points.iter().any(|q| (q - p).norm() < 1e-7) {
            points.push(p);
        }
    };
    for &(si, i) in &near {
        if si < s - tol {
            continue;
        }
        let seg = &segs[i];
        let (a, b) = (xy(&seg.a), xy(&seg.b));
        let len = plane2d_norm(P2::new(b[0] - a[0], b[1] - a[1]));
        if len < 1e-12 {
            add(seg.a);
            add(seg.b);
        } else {
            let (_, q) = geom2d::segment_distance(axis, a, b);
            let t = plane2d_norm(P2::new(q[0] - a[0], q[1] - a[1])) / len;
            add(lerp(&seg.a, &seg.b, t));
        }
    }
    Some((s, points))
}

/// The smallest horizontal distance from the vertical line through `axis` to the part's surface
/// inside the slab 0 <= z <= h: each triangle is clipped to the slab (a convex polygon) and its
/// shadow on the xy plane measured. Less than the pin radius means the part penetrates the pin.
pub fn clearance_to_axis(verts: &[Point3], triangles: &[[u32; 3]], axis: P2, h: Real) -> Real {
    let mut best = Real::INFINITY;
    for t in triangles {
        let c = t.map(|i| verts[i as usize]);
        if c.iter().all(|p| p.z > h) {
            continue;
        }
        // The shadow's bounding box is at least as far from the axis as the shadow: skip the
        // triangles that cannot beat the best distance so far.
        let gap = |k: usize| {
            let lo = c[0][k].min(c[1][k]).min(c[2][k]);
            let hi = c[0][k].max(c[1][k]).max(c[2][k]);
            (lo - axis[k]).max(axis[k] - hi).max(0.0)
        };
        if gap(0).hypot(gap(1)) >= best {
            continue;
        }
        let mut poly: Vec<Point3> = c.to_vec();
        for (bound, sign) in [(-BELOW, 1.0), (h, -1.0)] {
            poly = clip_polygon(&poly, bound, sign);
        }
        if poly.is_empty() {
            continue;
        }
        let shadow: Vec<P2> = poly.iter().map(xy).collect();
        let hull: Vec<P2> = geom2d::convex_hull_2d(&shadow, 0.0)
            .into_iter()
            .map(|i| shadow[i])
            .collect();
        best = best.min(geom2d::convex_distance(&hull, axis));
    }
    best
}

/// Sutherland–Hodgman against the half-space sign * (z - bound) >= 0.
fn clip_polygon(poly: &[Point3], bound: Real, sign: Real) -> Vec<Point3> {
    let inside = |p: &Point3| sign * (p.z - bound) >= 0.0;
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        if inside(&p) {
            out.push(p);
        }
        if inside(&p) != inside(&q) {
            out.push(lerp(&p, &q, (bound - p.z) / (q.z - p.z)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests_support::box_solid;
    use regrasp_query::math::Vector3;

    #[test]
    fn box_slides_onto_the_pin_face_first() {
        // A 4 x 2 x 1 cm box on the table, centred at the origin; the pin comes from +x.
        let b = box_solid(0.04, 0.02, 0.01, Vector3::new(0.0, 0.0, 0.005));
        let mut edges: Vec<[u32; 2]> = b
            .mesh
            .triangles
            .iter()
            .flat_map(|t| (0..3).map(move |i| [t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3])]))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let segs = slab_segments(&b.mesh.vertices, &edges, &b.mesh.triangles, 0.08);
        let (s, pts) = first_contact(&segs, P2::new(1.0, 0.0), 0.008, 1e-9).unwrap();
        assert!(
            (s - 0.028).abs() < 1e-12,
            "face at x = 0.02 plus the radius: {s}"
        );
        assert!(
            pts.iter()
                .all(|p| (p.x - 0.02).abs() < 1e-12 && p.y.abs() < 1e-12),
            "{pts:?}"
        );
        assert!(pts.len() >= 2, "the vertical face touches along a line");
        let clear = clearance_to_axis(&b.mesh.vertices, &b.mesh.triangles, P2::new(s, 0.0), 0.08);
        assert!((clear - 0.008).abs() < 1e-12);
        // Along a diagonal, the pin meets the vertical edge at the box corner.
        let d = P2::new(0.6, 0.8);
        let (s, pts) = first_contact(&segs, d, 0.008, 1e-9).unwrap();
        let corner = P2::new(0.02, 0.01);
        let dist = ((s * d[0] - corner[0]).powi(2) + (s * d[1] - corner[1]).powi(2)).sqrt();
        assert!(dist >= 0.008 - 1e-12);
        assert!(
            clearance_to_axis(
                &b.mesh.vertices,
                &b.mesh.triangles,
                P2::new(s * d[0], s * d[1]),
                0.08
            ) >= 0.008 - 1e-12
        );
        assert!(!pts.is_empty());
        // A pin lower than the box still meets it; one that passes beside it does not.
        assert!(first_contact(&segs, P2::new(0.0, -1.0), 0.008, 1e-9).is_some());
        let far = Segment {
            a: Point3::new(1.0, 1.0, 0.0),
            b: Point3::new(1.0, 2.0, 0.0),
        };
        assert_eq!(far.reach(), 5f64.sqrt());
        assert!(first_contact(&[far], P2::new(1.0, 0.0), 0.008, 1e-9).is_none());
    }
}
