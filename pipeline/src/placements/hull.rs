//! The convex hull of a point set in f64 (quickhull with outside sets).
//!
//! Written here rather than taken from parry3d-f64: the placements' ids follow the hull's facets
//! and their order, and parry's hull, with the same vertex set on seven of the eight objects,
//! orders vertices and triangles otherwise on all eight (measured; docs/architecture.md).
//! The facet merge that follows compares distances of a micrometre; a point within `eps` of the
//! current hull is treated as inside, so coplanar points do not create slivers that matter.

use super::PlacementError;
use regrasp_query::math::{Point3, Real, Vector3};
use std::collections::HashMap;

/// A convex hull: its vertices and outward, counter-clockwise triangles over them.
#[derive(Clone, Debug, PartialEq)]
pub struct Hull {
    /// The hull's vertices (a subset of the input points, in input order).
    pub points: Vec<Point3>,
    /// Triangles as indices into `points`, outward (counter-clockwise seen from outside).
    pub triangles: Vec<[u32; 3]>,
    /// The tolerance used: points within it of a face plane counted as on the hull, m.
    pub eps: Real,
}

struct Face {
    v: [u32; 3],
    n: Vector3,
    d: Real,
    alive: bool,
    outside: Vec<u32>,
}

impl Face {
    fn new(pts: &[Point3], v: [u32; 3]) -> Face {
        let [a, b, c] = v.map(|i| pts[i as usize]);
        let n = (b - a).cross(&(c - a)).normalize();
        Face {
            v,
            n,
            d: n.dot(&a.coords),
            alive: true,
            outside: Vec::new(),
        }
    }

    fn dist(&self, p: &Point3) -> Real {
        self.n.dot(&p.coords) - self.d
    }
}

/// Computes the convex hull of `points`.
///
/// Returns an error when the points span no volume (fewer than four, or all within `eps` of a
/// plane). `eps` is 1e-8 of the bounding-box diagonal.
pub fn convex_hull(points: &[Point3]) -> Result<Hull, PlacementError> {
    if points.len() < 4 {
        return Err(flat("fewer than four points"));
    }
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let eps = 1e-8 * (hi - lo).norm().max(1e-12);
    let (ids, below) = initial_simplex(points, eps)?;
    let mut hull = Quickhull {
        points,
        eps,
        faces: Vec::new(),
        edges: HashMap::new(),
    };
    hull.seed(ids, below);
    let mut stack: Vec<usize> = (0..hull.faces.len()).collect();
    while let Some(fi) = stack.pop() {
        if !hull.faces[fi].alive || hull.faces[fi].outside.is_empty() {
            continue;
        }
        let apex = hull.farthest_outside(fi);
        let (visible, horizon) = hull.visible_region(fi, &points[apex as usize]);
        stack.extend(hull.replace(&visible, &horizon, apex));
    }
    Ok(compact(points, &hull.faces, eps))
}

fn flat(what: &str) -> PlacementError {
    PlacementError::FlatHull {
        reason: what.to_string(),
    }
}

/// The four points of the first tetrahedron: the lowest in x, the farthest from it, the farthest
/// from their line, the farthest from their plane; and whether the fourth lies on the side the
/// first three's normal points to. Errors when the points span no volume.
fn initial_simplex(points: &[Point3], eps: Real) -> Result<([u32; 4], bool), PlacementError> {
    let farthest = |f: &dyn Fn(&Point3) -> Real| {
        let mut best = (0usize, Real::NEG_INFINITY);
        for (i, p) in points.iter().enumerate() {
            let v = f(p);
            if v > best.1 {
                best = (i, v);
            }
        }
        best
    };
    let i0 = farthest(&|p: &Point3| -p.x).0;
    let p0 = points[i0];
    let (i1, d1) = farthest(&|p: &Point3| (p - p0).norm());
    if d1 <= eps {
        return Err(flat("all points coincide"));
    }
    let axis = (points[i1] - p0) / d1;
    let (i2, d2) = farthest(&|p: &Point3| (p - p0).cross(&axis).norm());
    if d2 <= eps {
        return Err(flat("all points are collinear"));
    }
    let normal = (points[i1] - p0).cross(&(points[i2] - p0)).normalize();
    let (i3, d3) = farthest(&|p: &Point3| (p - p0).dot(&normal).abs());
    if d3 <= eps {
        return Err(flat("all points are coplanar"));
    }
    let below = (points[i3] - p0).dot(&normal) > 0.0;
    Ok(([i0, i1, i2, i3].map(|i| i as u32), below))
}

/// The hull under construction: faces (dead ones kept, so indices stay valid) and the directed
/// edge -> face map of the live ones.
struct Quickhull<'a> {
    points: &'a [Point3],
    eps: Real,
    faces: Vec<Face>,
    edges: HashMap<(u32, u32), usize>,
}

impl Quickhull<'_> {
    fn add_face(&mut self, v: [u32; 3]) {
        let id = self.faces.len();
        self.faces.push(Face::new(self.points, v));
        for e in 0..3 {
            self.edges.insert((v[e], v[(e + 1) % 3]), id);
        }
    }

    /// The outward tetrahedron over `ids`, with every other point given to the first face it
    /// lies outside of.
    fn seed(&mut self, ids: [u32; 4], below: bool) {
        let tets: [[usize; 3]; 4] = if below {
            [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]]
        } else {
            [[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]]
        };
        for t in tets {
            self.add_face(t.map(|k| ids[k]));
        }
        let eps = self.eps;
        for (i, p) in self.points.iter().enumerate() {
            if ids.contains(&(i as u32)) {
                continue;
            }
            if let Some(f) = self.faces.iter_mut().find(|f| f.dist(p) > eps) {
                f.outside.push(i as u32);
            }
        }
    }

    /// The point of face `fi`'s outside set farthest above its plane (the first of equals).
    fn farthest_outside(&self, fi: usize) -> u32 {
        let f = &self.faces[fi];
        let mut best = (f.outside[0], f.dist(&self.points[f.outside[0] as usize]));
        for &q in &f.outside[1..] {
            let d = f.dist(&self.points[q as usize]);
            if d > best.1 {
                best = (q, d);
            }
        }
        best.0
    }

    /// The connected region around face `fi` whose planes `apex` is above (marked dead), and the
    /// directed edges on its border that live faces share.
    fn visible_region(&mut self, fi: usize, apex: &Point3) -> (Vec<usize>, Vec<(u32, u32)>) {
        let mut visible = vec![fi];
        self.faces[fi].alive = false;
        let mut k = 0;
        let mut horizon: Vec<(u32, u32)> = Vec::new();
        while k < visible.len() {
            let v = self.faces[visible[k]].v;
            for e in 0..3 {
                let (a, b) = (v[e], v[(e + 1) % 3]);
                let Some(&nb) = self.edges.get(&(b, a)) else {
                    continue;
                };
                if !self.faces[nb].alive {
                    continue;
                }
                if self.faces[nb].dist(apex) > self.eps {
                    self.faces[nb].alive = false;
                    visible.push(nb);
                } else {
                    horizon.push((a, b));
                }
            }
            k += 1;
        }
        // An edge first seen as horizon may later turn out to border a visible face.
        horizon.retain(|&(a, b)| {
            self.edges
                .get(&(b, a))
                .is_some_and(|&nb| self.faces[nb].alive)
        });
        (visible, horizon)
    }

    /// Replaces the visible faces by a cone from `apex` over the horizon and hands their outside
    /// points (but the apex) to the new faces; returns the new faces' indices.
    fn replace(
        &mut self,
        visible: &[usize],
        horizon: &[(u32, u32)],
        apex: u32,
    ) -> std::ops::Range<usize> {
        let mut orphans: Vec<u32> = Vec::new();
        for &vf in visible {
            let v = self.faces[vf].v;
            for e in 0..3 {
                self.edges.remove(&(v[e], v[(e + 1) % 3]));
            }
            orphans.extend(self.faces[vf].outside.drain(..).filter(|&q| q != apex));
        }
        let first_new = self.faces.len();
        for &(a, b) in horizon {
            self.add_face([a, b, apex]);
        }
        orphans.sort_unstable();
        let eps = self.eps;
        for q in orphans {
            let p = self.points[q as usize];
            if let Some(f) = self.faces[first_new..]
                .iter_mut()
                .find(|f| f.dist(&p) > eps)
            {
                f.outside.push(q);
            }
        }
        first_new..self.faces.len()
    }
}

fn compact(points: &[Point3], faces: &[Face], eps: Real) -> Hull {
    let mut used: Vec<u32> = faces.iter().filter(|f| f.alive).flat_map(|f| f.v).collect();
    used.sort_unstable();
    used.dedup();
    let mut remap = vec![u32::MAX; points.len()];
    for (new, &old) in used.iter().enumerate() {
        remap[old as usize] = new as u32;
    }
    Hull {
        points: used.iter().map(|&i| points[i as usize]).collect(),
        triangles: faces
            .iter()
            .filter(|f| f.alive)
            .map(|f| f.v.map(|i| remap[i as usize]))
            .collect(),
        eps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests_support::Rng;

    /// Every input point is inside (or within eps of) every hull plane, the hull is closed, and
    /// Euler's formula holds: an independent check of convexity and topology.
    fn check_hull(points: &[Point3], hull: &Hull) {
        let mut count: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &hull.triangles {
            for e in 0..3 {
                *count.entry((t[e], t[(e + 1) % 3])).or_default() += 1;
            }
            let [a, b, c] = t.map(|i| hull.points[i as usize]);
            let n = (b - a).cross(&(c - a)).normalize();
            for p in points {
                assert!(
                    n.dot(&(p - a)) <= 4.0 * hull.eps,
                    "point outside a hull face by {}",
                    n.dot(&(p - a))
                );
            }
        }
        for (&(a, b), &c) in &count {
            assert_eq!(c, 1);
            assert_eq!(count.get(&(b, a)), Some(&1), "edge {a}-{b} has no twin");
        }
        let (v, e, f) = (
            hull.points.len() as i64,
            count.len() as i64 / 2,
            hull.triangles.len() as i64,
        );
        assert_eq!(v - e + f, 2);
    }

    #[test]
    fn random_clouds_give_closed_convex_hulls() {
        let mut rng = Rng::new(7);
        for n in [4, 10, 100, 1000] {
            let pts: Vec<Point3> = (0..n)
                .map(|_| {
                    Point3::new(
                        rng.uniform(-1.0, 1.0),
                        rng.uniform(-1.0, 1.0),
                        rng.uniform(-0.2, 0.2),
                    )
                })
                .collect();
            check_hull(&pts, &convex_hull(&pts).unwrap());
        }
    }

    #[test]
    fn points_on_a_sphere_are_all_hull_vertices() {
        let mut rng = Rng::new(3);
        let pts: Vec<Point3> = (0..300)
            .map(|_| Point3::from(rng.unit_vector() * 0.05))
            .collect();
        let hull = convex_hull(&pts).unwrap();
        check_hull(&pts, &hull);
        assert_eq!(hull.points.len(), 300);
    }

    #[test]
    fn grid_box_keeps_only_corners_and_flat_input_is_refused() {
        let mut pts = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                for k in 0..5 {
                    pts.push(Point3::new(
                        i as f64 * 0.01,
                        j as f64 * 0.02,
                        k as f64 * 0.005,
                    ));
                }
            }
        }
        let hull = convex_hull(&pts).unwrap();
        check_hull(&pts, &hull);
        // Points on edges may stay as hull vertices (ties in quickhull), face interiors may not.
        for p in &hull.points {
            let on = |v: f64, hi: f64| (v.abs() < 1e-12) as u32 + ((v - hi).abs() < 1e-12) as u32;
            assert!(
                on(p.x, 0.04) + on(p.y, 0.08) + on(p.z, 0.02) >= 2,
                "{p:?} is not on a box edge"
            );
        }
        for corner in [
            [0.0, 0.0, 0.0],
            [0.04, 0.08, 0.02],
            [0.04, 0.0, 0.02],
            [0.0, 0.08, 0.0],
        ] {
            assert!(hull
                .points
                .iter()
                .any(|p| (p.coords - Vector3::from(corner)).norm() < 1e-12));
        }
        let flat: Vec<Point3> = pts.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect();
        assert!(matches!(
            convex_hull(&flat),
            Err(PlacementError::FlatHull { .. })
        ));
    }
}
