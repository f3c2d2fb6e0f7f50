//! Stacked solids of revolution about z: a profile of regular-polygon rings, lofted ring to ring
//! and capped at both ends ([`revolve`]), or, for a part with a through-bore, a closed loop of
//! rings lofted all the way round without caps ([`revolve_loop`]).
//!
//! Consecutive rings are joined by a zipper that walks both rings in angular order, so rings of
//! different vertex counts (a 6-sided hexagon head on a 64-sided shank) join without T-junctions:
//! every ring vertex is a vertex of the triangles on both sides of it.

use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Real};
use std::f64::consts::TAU;

/// A regular polygon of `sides` vertices on a circle of radius `circumradius` (m) at height `z`
/// (m), its first vertex at angle 0 (on +x), counter-clockwise seen from +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ring {
    /// Number of vertices (at least 3).
    pub sides: usize,
    /// Distance from the axis to each vertex, m.
    pub circumradius: Real,
    /// Height, m.
    pub z: Real,
}

impl Ring {
    /// The vertex positions.
    fn points(&self) -> impl Iterator<Item = Point3> + '_ {
        (0..self.sides).map(move |k| {
            let a = TAU * k as Real / self.sides as Real;
            Point3::new(
                self.circumradius * a.cos(),
                self.circumradius * a.sin(),
                self.z,
            )
        })
    }
}

/// The closed, outward-oriented solid swept by `profile`.
///
/// The profile lists the rings in the order met walking over the surface from the bottom cap to
/// the top cap on the outside (e.g. shank bottom, shank top, head bottom, head top), so that each
/// loft faces away from the axis or, on a flat annulus, down (radius growing) or up (radius
/// shrinking). The first and last rings are closed by fans around a centre vertex. At least two
/// rings; each loft's rings must not cross (the caller's shapes guarantee it).
pub fn revolve(profile: &[Ring]) -> Mesh {
    let (mut mesh, starts) = rings(profile);
    for w in 0..profile.len().saturating_sub(1) {
        loft(
            &mut mesh,
            starts[w],
            &profile[w],
            starts[w + 1],
            &profile[w + 1],
        );
    }
    if let (Some(first), Some(last)) = (profile.first(), profile.last()) {
        cap(&mut mesh, starts[0], first, false);
        cap(&mut mesh, starts[profile.len() - 1], last, true);
    }
    mesh
}

/// The closed, outward-oriented solid swept by a closed `profile` loop: a ring of revolution with
/// a through-bore (a washer, a tube, a nut).
///
/// The rings are listed in the order met walking once round the part's cross-section over its
/// surface, with the solid on the left seen along the rings' tangent, e.g. outside bottom, outside
/// top, bore top, bore bottom; the last ring is lofted back to the first. With the orientation
/// rules of [`revolve`] this makes the outer wall face away from the axis, the top annulus (radius
/// shrinking) face up, the bore wall (going down) face the axis and the bottom annulus (radius
/// growing) face down. No caps and no centre vertices. At least three rings; no two lofted rings
/// may cross (the caller's shapes guarantee it).
pub fn revolve_loop(profile: &[Ring]) -> Mesh {
    let (mut mesh, starts) = rings(profile);
    let n = profile.len();
    for w in 0..n {
        let v = (w + 1) % n;
        loft(&mut mesh, starts[w], &profile[w], starts[v], &profile[v]);
    }
    mesh
}

/// The closed loop of a prism of revolution `height` (m) tall standing on z = 0 with a coaxial
/// through-bore, for [`revolve_loop`]: the outer polygon of `outer_sides` vertices on radius
/// `outer_radius` and the bore of `inner_sides` on `inner_radius` (m), walked outside bottom,
/// outside top, bore top, bore bottom. The bore must lie inside the outer polygon's inscribed
/// circle.
pub fn bored(
    outer_sides: usize,
    outer_radius: Real,
    inner_sides: usize,
    inner_radius: Real,
    height: Real,
) -> Vec<Ring> {
    vec![
        Ring {
            sides: outer_sides,
            circumradius: outer_radius,
            z: 0.0,
        },
        Ring {
            sides: outer_sides,
            circumradius: outer_radius,
            z: height,
        },
        Ring {
            sides: inner_sides,
            circumradius: inner_radius,
            z: height,
        },
        Ring {
            sides: inner_sides,
            circumradius: inner_radius,
            z: 0.0,
        },
    ]
}

/// A mesh holding the vertices of every ring, and the index of each ring's first vertex.
fn rings(profile: &[Ring]) -> (Mesh, Vec<u32>) {
    let mut mesh = Mesh::default();
    let mut starts = Vec::with_capacity(profile.len());
    for ring in profile {
        starts.push(mesh.vertices.len() as u32);
        mesh.vertices.extend(ring.points());
    }
    (mesh, starts)
}

/// A fan around a new centre vertex, facing +z when `up`, else -z.
fn cap(mesh: &mut Mesh, start: u32, ring: &Ring, up: bool) {
    let centre = mesh.vertices.len() as u32;
    mesh.vertices.push(Point3::new(0.0, 0.0, ring.z));
    let n = ring.sides as u32;
    for k in 0..n {
        let (a, b) = (start + k, start + (k + 1) % n);
        mesh.triangles
            .push(if up { [centre, a, b] } else { [centre, b, a] });
    }
}

/// Joins ring `a` to ring `b` (both from angle 0): at each step the zipper advances on the ring
/// whose new diagonal is shorter, which on a hexagon-to-circle annulus hands the circle's vertices
/// to the nearest hexagon corner. Triangles (a_j, a_j+1, b_k) and (a_j, b_k+1, b_k) face outward
/// for the profile order of [`revolve`]. Equal diagonals (equal rings) advance on `a`, so the
/// result does not hinge on rounding.
fn loft(mesh: &mut Mesh, sa: u32, a: &Ring, sb: u32, b: &Ring) {
    let (na, nb) = (a.sides, b.sides);
    let va = |j: usize| sa + (j % na) as u32;
    let vb = |k: usize| sb + (k % nb) as u32;
    let p = |v: u32| mesh.vertices[v as usize];
    let scale = a.circumradius.max(b.circumradius).max((a.z - b.z).abs());
    let (mut j, mut k) = (0, 0);
    let mut tris = Vec::with_capacity(na + nb);
    while j < na || k < nb {
        let advance_a = if j == na {
            false
        } else if k == nb {
            true
        } else {
            let da = (p(va(j + 1)) - p(vb(k))).norm();
            let db = (p(va(j)) - p(vb(k + 1))).norm();
            da <= db + 1e-9 * scale
        };
        if advance_a {
            tris.push([va(j), va(j + 1), vb(k)]);
            j += 1;
        } else {
            tris.push([va(j), vb(k + 1), vb(k)]);
            k += 1;
        }
    }
    mesh.triangles.extend(tris);
}
