//! Simple closed, outward-oriented solids for tests and benches: boxes, extruded polygons
//! (convex or not: an L, a T), cylinders and a screw-like hexagon head with a round shank.

use crate::mesh::Mesh;
use nalgebra::Vector2;
use regrasp_query::math::{Point3, Real};

/// A box of sides (a, b, c) along x, y, z, centred at the origin.
pub fn cuboid(a: Real, b: Real, c: Real) -> Mesh {
    let poly = [
        (-a / 2.0, -b / 2.0),
        (a / 2.0, -b / 2.0),
        (a / 2.0, b / 2.0),
        (-a / 2.0, b / 2.0),
    ];
    prism(&poly, -c / 2.0, c / 2.0).expect("a rectangle is a simple polygon")
}

/// The polygon `outline` (x, y; counter-clockwise, simple, convex or not) extruded from z0 to z1.
///
/// The caps are triangulated by ear clipping; `None` when the outline is not a simple
/// counter-clockwise polygon of at least three corners.
pub fn prism(outline: &[(Real, Real)], z0: Real, z1: Real) -> Option<Mesh> {
    let n = outline.len();
    let pts: Vec<Vector2<Real>> = outline.iter().map(|&(x, y)| Vector2::new(x, y)).collect();
    let cap = ear_clip(&pts)?;
    let mut vertices: Vec<Point3> = outline
        .iter()
        .map(|&(x, y)| Point3::new(x, y, z0))
        .collect();
    vertices.extend(outline.iter().map(|&(x, y)| Point3::new(x, y, z1)));
    let mut triangles = Vec::new();
    for [a, b, c] in &cap {
        triangles.push([*a, *c, *b]); // bottom, facing -z
        triangles.push([a + n as u32, b + n as u32, c + n as u32]);
    }
    for i in 0..n as u32 {
        let j = (i + 1) % n as u32;
        triangles.push([i, j, j + n as u32]);
        triangles.push([i, j + n as u32, i + n as u32]);
    }
    Some(Mesh {
        vertices,
        triangles,
    })
}

/// An L of outer sides `a` (x) by `b` (y), arm width `t`, thickness `h` (z), corner at the origin.
pub fn el(a: Real, b: Real, t: Real, h: Real) -> Mesh {
    let poly = [(0.0, 0.0), (a, 0.0), (a, t), (t, t), (t, b), (0.0, b)];
    prism(&poly, 0.0, h).expect("an L is a simple polygon")
}

/// A T: a bar `a` (x) by `t` on top of a stem of width `t` and total height `b` (y), thickness `h`.
pub fn tee(a: Real, b: Real, t: Real, h: Real) -> Mesh {
    let (s, e) = (-t / 2.0, t / 2.0);
    let poly = [
        (s, 0.0),
        (e, 0.0),
        (e, b - t),
        (a / 2.0, b - t),
        (a / 2.0, b),
        (-a / 2.0, b),
        (-a / 2.0, b - t),
        (s, b - t),
    ];
    prism(&poly, 0.0, h).expect("a T is a simple polygon")
}

/// The regular `segments`-gon of circumradius `r` (counter-clockwise from angle `phase`).
pub fn regular_polygon(r: Real, segments: usize, phase: Real) -> Vec<(Real, Real)> {
    (0..segments)
        .map(|k| {
            let a = phase + std::f64::consts::TAU * k as Real / segments as Real;
            (r * a.cos(), r * a.sin())
        })
        .collect()
}

/// A cylinder of radius `r` along z from 0 to `length`, as a `segments`-sided prism.
pub fn cylinder(r: Real, length: Real, segments: usize) -> Mesh {
    prism(&regular_polygon(r, segments, 0.0), 0.0, length).expect("a regular polygon is simple")
}

/// A screw: a hexagonal head (across flats `flats`, height `head`) from z = 0 to `head`, and a
/// round shank (radius `r`, `segments` sides) from `head` to `head + length`.
pub fn screw(flats: Real, head: Real, r: Real, length: Real, segments: usize) -> Mesh {
    let hex = regular_polygon(flats / 3f64.sqrt(), 6, 0.0);
    let ring = regular_polygon(r, segments, 0.0);
    let mut vertices: Vec<Point3> = Vec::new();
    let add = |poly: &[(Real, Real)], z: Real, v: &mut Vec<Point3>| {
        let first = v.len() as u32;
        v.extend(poly.iter().map(|&(x, y)| Point3::new(x, y, z)));
        first
    };
    let h0 = add(&hex, 0.0, &mut vertices);
    let h1 = add(&hex, head, &mut vertices);
    let r0 = add(&ring, head, &mut vertices);
    let r1 = add(&ring, head + length, &mut vertices);
    let mut tri = Vec::new();
    let (nh, nr) = (6u32, segments as u32);
    for k in 1..nh - 1 {
        tri.push([h0, h0 + k + 1, h0 + k]); // head bottom, facing -z
    }
    for k in 1..nr - 1 {
        tri.push([r1, r1 + k, r1 + k + 1]); // shank tip, facing +z
    }
    let side = |a0: u32, a1: u32, n: u32, tri: &mut Vec<[u32; 3]>| {
        for i in 0..n {
            let j = (i + 1) % n;
            tri.push([a0 + i, a0 + j, a1 + j]);
            tri.push([a0 + i, a1 + j, a1 + i]);
        }
    };
    side(h0, h1, nh, &mut tri);
    side(r0, r1, nr, &mut tri);
    // The head's top annulus, between the hexagon and the shank circle: both are star-shaped
    // about the axis, so zipping them by angle gives non-overlapping triangles.
    let ang = |k: u32, n: u32| std::f64::consts::TAU * k as Real / n as Real;
    let (mut i, mut j) = (0u32, 0u32);
    while i < nh || j < nr {
        let advance_hex = j == nr || (i < nh && ang(i + 1, nh) <= ang(j + 1, nr));
        if advance_hex {
            tri.push([h1 + i, h1 + (i + 1) % nh, r0 + j % nr]);
            i += 1;
        } else {
            tri.push([r0 + (j + 1) % nr, r0 + j, h1 + i % nh]);
            j += 1;
        }
    }
    Mesh {
        vertices,
        triangles: tri,
    }
}

/// A tube along z from 0 to `length`: outer radius `r`, bore radius `bore`, `segments` sides.
pub fn tube(r: Real, bore: Real, length: Real, segments: usize) -> Mesh {
    let outer = regular_polygon(r, segments, 0.0);
    let inner = regular_polygon(bore, segments, 0.0);
    let mut vertices = Vec::new();
    for (ring, z) in [
        (&outer, 0.0),
        (&outer, length),
        (&inner, 0.0),
        (&inner, length),
    ] {
        vertices.extend(ring.iter().map(|&(x, y)| Point3::new(x, y, z)));
    }
    let n = segments as u32;
    let (o0, o1, i0, i1) = (0, n, 2 * n, 3 * n);
    let mut tri = Vec::new();
    for a in 0..n {
        let b = (a + 1) % n;
        tri.push([o0 + a, o0 + b, o1 + b]); // outer wall, facing out
        tri.push([o0 + a, o1 + b, o1 + a]);
        tri.push([i0 + a, i1 + b, i0 + b]); // bore wall, facing the axis
        tri.push([i0 + a, i1 + a, i1 + b]);
        tri.push([o1 + a, o1 + b, i1 + b]); // top annulus, facing +z
        tri.push([o1 + a, i1 + b, i1 + a]);
        tri.push([o0 + a, i0 + b, o0 + b]); // bottom annulus, facing -z
        tri.push([o0 + a, i0 + a, i0 + b]);
    }
    Mesh {
        vertices,
        triangles: tri,
    }
}

/// Triangulates a simple counter-clockwise polygon by ear clipping; `None` if it is not one.
fn ear_clip(pts: &[Vector2<Real>]) -> Option<Vec<[u32; 3]>> {
    let n = pts.len();
    let signed: Real = (0..n).map(|i| pts[i].perp(&pts[(i + 1) % n])).sum();
    if n < 3 || signed <= 0.0 {
        return None;
    }
    let cross = |a: usize, b: usize, c: usize| (pts[b] - pts[a]).perp(&(pts[c] - pts[a]));
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::new();
    while idx.len() > 3 {
        let m = idx.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            cross(a, b, c) > 0.0
                && idx.iter().all(|&p| {
                    p == a
                        || p == b
                        || p == c
                        || !(cross(a, b, p) >= 0.0
                            && cross(b, c, p) >= 0.0
                            && cross(c, a, p) >= 0.0)
                })
        })?;
        let (a, b, c) = (idx[(ear + m - 1) % m], idx[ear], idx[(ear + 1) % m]);
        out.push([a as u32, b as u32, c as u32]);
        idx.remove(ear);
    }
    out.push([idx[0] as u32, idx[1] as u32, idx[2] as u32]);
    Some(out)
}
