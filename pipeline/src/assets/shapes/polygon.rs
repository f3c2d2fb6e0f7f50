//! Extruded simple polygons: outline checks, ear-clipping triangulation of the caps, and the prism.
//!
//! The caps use only the outline's own vertices, and the side walls join the same vertices, so the
//! prism has no T-junction: every edge lies in exactly two triangles.

use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Real};

/// A point of an outline in the xy plane, m.
pub type Point2 = [Real; 2];

/// Why an outline cannot be extruded.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("the outline has {count} vertices, at least 3 are needed")]
    TooFew {
        /// The vertex count.
        count: usize,
    },
    /// The outline runs clockwise or encloses no area.
    #[error(
        "the outline must run counter-clockwise around a positive area (signed area {area:.3e} m²)"
    )]
    NotCounterClockwise {
        /// The signed area.
        area: Real,
    },
    /// Two consecutive edges are collinear or a vertex repeats its neighbour.
    #[error("outline vertex {vertex} is collinear with its neighbours or repeats one")]
    Collinear {
        /// The vertex index.
        vertex: usize,
    },
    /// Two edges cross or touch: the outline is not simple.
    #[error("outline edges {a} and {b} intersect: the outline is not a simple polygon")]
    SelfIntersecting {
        /// One edge (from vertex `a` to `a + 1`).
        a: usize,
        /// The other edge.
        b: usize,
    },
}

/// Twice the signed area of triangle (a, b, c): positive when counter-clockwise.
fn orient(a: Point2, b: Point2, c: Point2) -> Real {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The signed area of a closed outline (the shoelace formula), m².
pub fn signed_area(poly: &[Point2]) -> Real {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum::<Real>()
        * 0.5
}

/// The outline's size, used to make the collinearity tolerance relative.
fn extent(poly: &[Point2]) -> Real {
    let (mut lo, mut hi) = ([Real::INFINITY; 2], [Real::NEG_INFINITY; 2]);
    for p in poly {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1])
}

/// Checks that `poly` is a simple, counter-clockwise outline without collinear or repeated vertices.
pub fn check_outline(poly: &[Point2]) -> Result<(), PolygonError> {
    let n = poly.len();
    if n < 3 {
        return Err(PolygonError::TooFew { count: n });
    }
    let eps = 1e-9 * extent(poly).powi(2);
    for i in 0..n {
        let (p, q, r) = (poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]);
        if orient(p, q, r).abs() <= eps {
            return Err(PolygonError::Collinear { vertex: i });
        }
    }
    for a in 0..n {
        for b in a + 1..n {
            // Adjacent edges share a vertex; their only contact is that vertex (no collinearity).
            if b == a + 1 || (a == 0 && b == n - 1) {
                continue;
            }
            let (p1, p2) = (poly[a], poly[(a + 1) % n]);
            let (q1, q2) = (poly[b], poly[(b + 1) % n]);
            if segments_touch(p1, p2, q1, q2, eps) {
                return Err(PolygonError::SelfIntersecting { a, b });
            }
        }
    }
    let area = signed_area(poly);
    if area.is_nan() || area <= eps {
        return Err(PolygonError::NotCounterClockwise { area });
    }
    Ok(())
}

/// True when the closed segments p1-p2 and q1-q2 share a point (within `eps` of orientation).
fn segments_touch(p1: Point2, p2: Point2, q1: Point2, q2: Point2, eps: Real) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    let straddle = |a: Real, b: Real| (a > eps && b < -eps) || (a < -eps && b > eps);
    if straddle(d1, d2) && straddle(d3, d4) {
        return true;
    }
    let on = |a: Point2, b: Point2, p: Point2, d: Real| {
        d.abs() <= eps
            && p[0] >= a[0].min(b[0]) - 1e-12
            && p[0] <= a[0].max(b[0]) + 1e-12
            && p[1] >= a[1].min(b[1]) - 1e-12
            && p[1] <= a[1].max(b[1]) + 1e-12
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

/// True when `p` lies inside or on triangle (a, b, c), which runs counter-clockwise.
fn in_triangle(p: Point2, a: Point2, b: Point2, c: Point2, eps: Real) -> bool {
    orient(a, b, p) >= -eps && orient(b, c, p) >= -eps && orient(c, a, p) >= -eps
}

/// The smallest interior angle of triangle (a, b, c), rad.
fn min_angle(a: Point2, b: Point2, c: Point2) -> Real {
    let angle = |p: Point2, q: Point2, r: Point2| {
        let (u, v) = ([q[0] - p[0], q[1] - p[1]], [r[0] - p[0], r[1] - p[1]]);
        (u[0] * v[1] - u[1] * v[0])
            .abs()
            .atan2(u[0] * v[0] + u[1] * v[1])
    };
    angle(a, b, c).min(angle(b, c, a)).min(angle(c, a, b))
}

/// Triangulates a checked outline by ear clipping: n - 2 counter-clockwise triangles of outline
/// vertex indices.
///
/// Of all ears, the one with the largest smallest angle is clipped first (ties: lowest position),
/// which avoids needless slivers and makes the result deterministic. O(n³), for outlines of tens
/// of vertices.
pub fn triangulate(poly: &[Point2]) -> Result<Vec<[usize; 3]>, PolygonError> {
    check_outline(poly)?;
    let eps = 1e-12 * extent(poly).powi(2);
    let mut left: Vec<usize> = (0..poly.len()).collect();
    let mut out = Vec::with_capacity(poly.len() - 2);
    while left.len() > 3 {
        let m = left.len();
        let mut best: Option<(usize, Real)> = None;
        for i in 0..m {
            let (ia, ib, ic) = (left[(i + m - 1) % m], left[i], left[(i + 1) % m]);
            let (a, b, c) = (poly[ia], poly[ib], poly[ic]);
            if orient(a, b, c) <= eps {
                continue; // reflex: not an ear
            }
            let blocked = left
                .iter()
                .filter(|&&j| j != ia && j != ib && j != ic)
                .any(|&j| in_triangle(poly[j], a, b, c, eps));
            if blocked {
                continue;
            }
            let q = min_angle(a, b, c);
            if best.is_none_or(|(_, bq)| q > bq + 1e-12) {
                best = Some((i, q));
            }
        }
        // A simple polygon always has an ear (two, in fact); none means the check missed something.
        let (i, _) = best.ok_or(PolygonError::SelfIntersecting { a: 0, b: 0 })?;
        out.push([left[(i + m - 1) % m], left[i], left[(i + 1) % m]]);
        left.remove(i);
    }
    out.push([left[0], left[1], left[2]]);
    Ok(out)
}

/// The prism of outline `poly` between heights `z0 < z1`, outward-oriented.
///
/// Vertices: the outline at `z0` (indices 0..n), then at `z1` (n..2n). Triangles: the top cap,
/// the bottom cap (reversed), then two per side wall.
pub fn extrude(poly: &[Point2], z0: Real, z1: Real) -> Result<Mesh, PolygonError> {
    let caps = triangulate(poly)?;
    let n = poly.len();
    let mut vertices = Vec::with_capacity(2 * n);
    for z in [z0, z1] {
        vertices.extend(poly.iter().map(|p| Point3::new(p[0], p[1], z)));
    }
    let idx = |i: usize| i as u32;
    let mut triangles = Vec::with_capacity(2 * caps.len() + 2 * n);
    for [a, b, c] in &caps {
        triangles.push([idx(n + a), idx(n + b), idx(n + c)]);
    }
    for [a, b, c] in &caps {
        triangles.push([idx(*c), idx(*b), idx(*a)]);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        // The outline runs counter-clockwise, so (edge direction) x up points out of the solid.
        triangles.push([idx(i), idx(j), idx(n + j)]);
        triangles.push([idx(i), idx(n + j), idx(n + i)]);
    }
    Ok(Mesh {
        vertices,
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Sum of triangle areas (each must be counter-clockwise).
    fn tiled_area(poly: &[Point2], tris: &[[usize; 3]]) -> Real {
        tris.iter()
            .map(|&[a, b, c]| {
                let o = orient(poly[a], poly[b], poly[c]);
                assert!(o > 0.0, "triangle {a} {b} {c} is not counter-clockwise");
                o / 2.0
            })
            .sum()
    }

    #[test]
    fn non_convex_outlines_are_tiled_exactly() {
        // A comb (deep notches, many reflex vertices) and a 7-pointed star.
        let comb: Vec<Point2> = vec![
            [0.0, 0.0],
            [5.0, 0.0],
            [5.0, 3.0],
            [4.0, 3.0],
            [4.0, 1.0],
            [3.0, 1.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ];
        let star: Vec<Point2> = (0..14)
            .map(|k| {
                let (a, r) = (TAU * k as Real / 14.0, if k % 2 == 0 { 1.0 } else { 0.3 });
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        for poly in [comb, star] {
            let tris = triangulate(&poly).unwrap();
            assert_eq!(tris.len(), poly.len() - 2);
            let a = signed_area(&poly);
            assert!((tiled_area(&poly, &tris) - a).abs() < 1e-12 * a);
        }
    }

    #[test]
    fn bad_outlines_are_refused() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let mut cw = square;
        cw.reverse();
        assert!(matches!(
            triangulate(&cw),
            Err(PolygonError::NotCounterClockwise { .. })
        ));
        let bow_tie = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(matches!(
            triangulate(&bow_tie),
            Err(PolygonError::SelfIntersecting { .. })
        ));
        let collinear = [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(
            triangulate(&collinear),
            Err(PolygonError::Collinear { vertex: 1 })
        );
        // A vertex touching a non-adjacent edge.
        let touching = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 0.0], [0.0, 2.0]];
        assert!(matches!(
            triangulate(&touching),
            Err(PolygonError::SelfIntersecting { .. })
        ));
        assert_eq!(
            triangulate(&square[..2]),
            Err(PolygonError::TooFew { count: 2 })
        );
    }
}
