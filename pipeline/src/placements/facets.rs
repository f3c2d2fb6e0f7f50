//! Facets of a convex hull: coplanar hull triangles merged into convex polygons, with the facet
//! across each polygon edge.

use super::hull::Hull;
use crate::geom2d::{self, P2};
use regrasp_query::math::{Point3, Real, Vector3};
use std::collections::HashMap;

/// A planar face of the convex hull: a convex polygon with its outward normal.
#[derive(Clone, Debug, PartialEq)]
pub struct Facet {
    /// Outward unit normal.
    pub normal: Vector3,
    /// Plane offset: `normal · x = offset` on the facet, m.
    pub offset: Real,
    /// The polygon's corners as indices into the hull's points, counter-clockwise seen from
    /// outside, strictly convex (points on its edges are dropped).
    pub polygon: Vec<u32>,
    /// For each polygon edge (corner `i` to `i + 1`), the facet on the other side of it.
    pub neighbours: Vec<Option<u32>>,
    /// Area, m².
    pub area: Real,
}

impl Facet {
    /// An orthonormal basis (u, v) of the facet plane with u × v = normal, so that counter-clockwise
    /// in (u, v) is counter-clockwise seen from outside.
    pub fn basis(&self) -> (Vector3, Vector3) {
        let n = self.normal;
        let helper = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u = helper.cross(&n).normalize();
        (u, n.cross(&u))
    }

    /// The polygon's corners in the plane basis.
    pub fn polygon_2d(&self, hull: &Hull) -> Vec<P2> {
        let (u, v) = self.basis();
        self.polygon
            .iter()
            .map(|&i| {
                let p = hull.points[i as usize].coords;
                P2::new(u.dot(&p), v.dot(&p))
            })
            .collect()
    }

    /// The polygon's corners as points.
    pub fn corners(&self, hull: &Hull) -> Vec<Point3> {
        self.polygon
            .iter()
            .map(|&i| hull.points[i as usize])
            .collect()
    }
}

/// Merges the hull's triangles into facets.
///
/// Seeds are taken in order of decreasing triangle area (the largest triangle of a face gives the
/// most accurate plane); a triangle joins a seed's facet when its normal points the same way and
/// its corners are within `tol` of the seed plane. The polygon is the 2D hull of every hull vertex
/// within `tol` of the plane. Deterministic for a given hull.
pub fn merge_facets(hull: &Hull, tol: Real) -> Vec<Facet> {
    let tri_normal = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| hull.points[i as usize]);
        (b - a).cross(&(c - a))
    };
    let mut order: Vec<usize> = (0..hull.triangles.len()).collect();
    let areas: Vec<Real> = hull
        .triangles
        .iter()
        .map(|t| tri_normal(t).norm())
        .collect();
    order.sort_by(|&i, &j| areas[j].total_cmp(&areas[i]).then(i.cmp(&j)));
    let mut assigned = vec![false; hull.triangles.len()];
    let mut facets = Vec::new();
    for &seed in &order {
        if assigned[seed] {
            continue;
        }
        let n = tri_normal(&hull.triangles[seed]).normalize();
        let d = n.dot(&hull.points[hull.triangles[seed][0] as usize].coords);
        let on_plane = |p: &Point3| (n.dot(&p.coords) - d).abs() <= tol;
        for (t, tri) in hull.triangles.iter().enumerate() {
            if !assigned[t]
                && tri_normal(tri).dot(&n) > 0.0
                && tri.iter().all(|&i| on_plane(&hull.points[i as usize]))
            {
                assigned[t] = true;
            }
        }
        assigned[seed] = true;
        let members: Vec<u32> = (0..hull.points.len() as u32)
            .filter(|&i| on_plane(&hull.points[i as usize]))
            .collect();
        let mut facet = Facet {
            normal: n,
            offset: d,
            polygon: Vec::new(),
            neighbours: Vec::new(),
            area: 0.0,
        };
        let (u, v) = facet.basis();
        let pts: Vec<P2> = members
            .iter()
            .map(|&i| {
                let p = hull.points[i as usize].coords;
                P2::new(u.dot(&p), v.dot(&p))
            })
            .collect();
        facet.polygon = geom2d::convex_hull_2d(&pts, tol)
            .into_iter()
            .map(|k| members[k])
            .collect();
        facet.area = 0.5 * geom2d::area2(&facet.polygon_2d(hull));
        if facet.polygon.len() >= 3 {
            facets.push(facet);
        }
    }
    link_neighbours(&mut facets);
    facets
}

/// Fills `neighbours`: the other facet whose polygon has the same edge.
fn link_neighbours(facets: &mut [Facet]) {
    let mut by_edge: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    for (f, facet) in facets.iter().enumerate() {
        let m = facet.polygon.len();
        for i in 0..m {
            let (a, b) = (facet.polygon[i], facet.polygon[(i + 1) % m]);
            by_edge
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push(f as u32);
        }
    }
    for (f, facet) in facets.iter_mut().enumerate() {
        let m = facet.polygon.len();
        facet.neighbours = (0..m)
            .map(|i| {
                let (a, b) = (facet.polygon[i], facet.polygon[(i + 1) % m]);
                let owners = &by_edge[&(a.min(b), a.max(b))];
                match owners.as_slice() {
                    [x, y] => Some(if *x == f as u32 { *y } else { *x }),
                    _ => None,
                }
            })
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::hull::convex_hull;
    use crate::placements::tests_support::{box_solid, el_outline, star_prism, stepped_cylinder};

    fn facets_of(mesh: &crate::mesh::Mesh) -> (Hull, Vec<Facet>) {
        let hull = convex_hull(&mesh.vertices).unwrap();
        let f = merge_facets(&hull, 1e-6);
        (hull, f)
    }

    #[test]
    fn box_has_six_rectangular_facets_all_linked() {
        let b = box_solid(0.04, 0.05, 0.06, Vector3::new(0.01, 0.0, -0.02));
        let (hull, facets) = facets_of(&b.mesh);
        assert_eq!(facets.len(), 6);
        let total: Real = facets.iter().map(|f| f.area).sum();
        assert!((total - 2.0 * (0.04 * 0.05 + 0.04 * 0.06 + 0.05 * 0.06)).abs() < 1e-12);
        for (i, f) in facets.iter().enumerate() {
            assert_eq!(f.polygon.len(), 4);
            for (k, nb) in f.neighbours.iter().enumerate() {
                let g = &facets[nb.expect("every box edge has a neighbour") as usize];
                assert!(
                    f.normal.dot(&g.normal).abs() < 1e-12,
                    "neighbours are perpendicular"
                );
                let back = g
                    .neighbours
                    .iter()
                    .filter(|x| **x == Some(i as u32))
                    .count();
                assert_eq!(back, 1, "facet {i} edge {k}");
            }
            for c in f.corners(&hull) {
                assert!((f.normal.dot(&c.coords) - f.offset).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn el_prism_hull_is_a_pentagonal_prism_and_cylinder_keeps_its_sides() {
        let el = star_prism(&el_outline(0.01), [0.005, 0.005], 0.01);
        let (_, facets) = facets_of(&el.mesh);
        assert_eq!(facets.len(), 7, "5 sides + 2 caps");
        assert_eq!(facets.iter().filter(|f| f.polygon.len() == 5).count(), 2);
        let cyl = stepped_cylinder(&[(0.01, 0.0, 0.05)], 32);
        let (_, facets) = facets_of(&cyl.mesh);
        assert_eq!(facets.len(), 34);
        assert!(facets
            .iter()
            .all(|f| f.neighbours.iter().all(Option::is_some)));
    }
}
