//! Planar facets: edge-connected triangles sharing one plane, merged so that a face of the part
//! made of several triangles (a box side, an L-shaped cap) is paired as one.

use super::GraspParams;
use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Real, Vector3};
use std::collections::HashMap;

/// A set of edge-connected, coplanar triangles.
#[derive(Clone, Debug)]
pub struct Facet {
    /// Triangle indices into the mesh, in discovery order.
    pub triangles: Vec<usize>,
    /// Area-weighted unit outward normal (zero for a facet of degenerate triangles).
    pub normal: Vector3,
    /// Area-weighted centroid, a point on the facet's plane.
    pub centroid: Point3,
    /// Total area, m².
    pub area: Real,
    /// True when the facet is a thin strip of a curved surface (mean width below
    /// `curved_facet_width`): such facets are left to the antipodal sampler.
    pub curved: bool,
}

impl Facet {
    /// The edges of the facet's boundary (edges used by one of its triangles only), as vertex
    /// index pairs, in triangle order.
    pub fn boundary_edges(&self, mesh: &Mesh) -> Vec<[u32; 2]> {
        let mut count: HashMap<(u32, u32), u32> = HashMap::new();
        let edges = |t: usize| {
            let [a, b, c] = mesh.triangles[t];
            [[a, b], [b, c], [c, a]]
        };
        for &t in &self.triangles {
            for [a, b] in edges(t) {
                *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let mut out = Vec::new();
        for &t in &self.triangles {
            for [a, b] in edges(t) {
                if count[&(a.min(b), a.max(b))] == 1 {
                    out.push([a, b]);
                }
            }
        }
        out
    }
}

/// Groups the triangles of `mesh` into facets and classifies each as planar or curved.
///
/// Each facet grows from its lowest-index triangle across shared edges; a neighbour joins when
/// its normal is within `coplanar_angle` of the seed's and its corners are within
/// `coplanar_offset` of the seed's plane. Comparing with the seed (not the last triangle added)
/// keeps a finely tessellated cylinder from merging into one "plane" by small steps.
///
/// Returns the facets and, for each triangle, the index of its facet.
pub fn segment_facets(mesh: &Mesh, params: &GraspParams) -> (Vec<Facet>, Vec<usize>) {
    let n = mesh.triangles.len();
    let mut by_edge: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    let cos_tol = params.coplanar_angle.cos();
    let mut facet_of = vec![usize::MAX; n];
    let mut facets = Vec::new();
    for seed in 0..n {
        if facet_of[seed] != usize::MAX {
            continue;
        }
        let id = facets.len();
        facet_of[seed] = id;
        let seed_cross = mesh.cross(seed);
        let mut members = vec![seed];
        // A degenerate seed has no plane: it stays alone.
        if seed_cross.norm() > 0.0 {
            let sn = seed_cross.normalize();
            let sp = mesh.corners(seed)[0];
            let mut k = 0;
            while k < members.len() {
                let t = members[k];
                k += 1;
                let tri = mesh.triangles[t];
                for e in 0..3 {
                    let (a, b) = (tri[e], tri[(e + 1) % 3]);
                    for &o in &by_edge[&(a.min(b), a.max(b))] {
                        if facet_of[o] != usize::MAX {
                            continue;
                        }
                        let c = mesh.cross(o);
                        let norm = c.norm();
                        if norm == 0.0 || c.dot(&sn) < cos_tol * norm {
                            continue;
                        }
                        let on_plane = mesh
                            .corners(o)
                            .iter()
                            .all(|p| (p - sp).dot(&sn).abs() <= params.coplanar_offset);
                        if on_plane {
                            facet_of[o] = id;
                            members.push(o);
                        }
                    }
                }
            }
        }
        facets.push(summarise(mesh, members, params));
    }
    (facets, facet_of)
}

/// Normal, centroid, area and planar/curved class of a facet.
fn summarise(mesh: &Mesh, triangles: Vec<usize>, params: &GraspParams) -> Facet {
    let mut cross = Vector3::zeros();
    let mut weighted = Vector3::zeros();
    let mut area = 0.0;
    let mut lo = Vector3::repeat(Real::INFINITY);
    let mut hi = -lo;
    for &t in &triangles {
        let c = mesh.cross(t);
        let a = c.norm() * 0.5;
        let [p, q, r] = mesh.corners(t);
        cross += c;
        area += a;
        weighted += (p.coords + q.coords + r.coords) / 3.0 * a;
        for v in [p, q, r] {
            lo = lo.inf(&v.coords);
            hi = hi.sup(&v.coords);
        }
    }
    let normal = if cross.norm() > 0.0 {
        cross.normalize()
    } else {
        Vector3::zeros()
    };
    let centroid = if area > 0.0 {
        Point3::from(weighted / area)
    } else {
        Point3::from((lo + hi) * 0.5)
    };
    // The box diagonal overestimates the facet's diameter by at most sqrt(3): good enough to
    // tell a 1 mm wide strip of a cylinder from a face a pad can rest on.
    let extent = (hi - lo).norm();
    let curved = area > 0.0 && area / extent < params.curved_facet_width;
    Facet {
        triangles,
        normal,
        centroid,
        area,
        curved,
    }
}
