//! Antipodal grasps on curved regions (the screw shank, a lid's rim and knob), where facet pairing
//! fails because the surface is made of many thin facets.
//!
//! Surface points are drawn on the curved triangles, area-weighted and stratified, from a seeded
//! generator. From each point a ray goes along the inward normal to the opposite surface; the
//! pair is kept when the contact line lies inside both friction cones and the width fits the
//! stroke. Hand rotations about the closing axis are then sampled as for facets, starting from
//! the sampled triangle's longest edge (along a cylinder's axis for a tessellated cylinder), so
//! that approaches along and across the axis are both among them.

use super::closure::force_closure;
use super::facets::Facet;
use super::frame::{rotation_angles, tcp_pose};
use regrasp_query::rng::SplitMix64;
use super::{Context, Grasp, GraspFamily, GraspParams, GraspStats};
use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Real, Vector3};

/// A surface sample: its index, the triangle it lies on and the point.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Index among all samples (the grasps' `source`).
    pub index: u32,
    /// The triangle.
    pub triangle: usize,
    /// The point on it.
    pub point: Point3,
}

/// Draws about `curved area / curved_spacing²` points on the triangles of curved facets.
///
/// Stratified: the i-th sample picks the triangle at cumulative area (i + r) / N of the total,
/// so the points spread evenly; its place inside the triangle is uniform.
pub fn draw_samples(mesh: &Mesh, facets: &[Facet], facet_of: &[usize], params: &GraspParams) -> Vec<Sample> {
    let curved: Vec<usize> = (0..mesh.triangles.len())
        .filter(|&t| facets[facet_of[t]].curved && mesh.area(t) > 0.0)
        .collect();
    let mut cumulative = Vec::with_capacity(curved.len());
    let mut total = 0.0;
    for &t in &curved {
        total += mesh.area(t);
        cumulative.push(total);
    }
    if total <= 0.0 {
        return Vec::new();
    }
    let n = (total / (params.curved_spacing * params.curved_spacing)).ceil() as usize;
    let mut rng = SplitMix64::new(params.seed_u64() ^ 0x6772_6173_7073_2d63);
    (0..n)
        .map(|i| {
            let target = (i as Real + rng.next_f64()) / n as Real * total;
            let k = cumulative.partition_point(|&c| c < target).min(curved.len() - 1);
            let t = curved[k];
            let [a, b, c] = mesh.corners(t);
            let (r1, r2) = (rng.next_f64().sqrt(), rng.next_f64());
            let p = a.coords * (1.0 - r1) + b.coords * (r1 * (1.0 - r2)) + c.coords * (r1 * r2);
            Sample { index: i as u32, triangle: t, point: Point3::from(p) }
        })
        .collect()
}

/// For each curved facet, the direction of its longest boundary edge (along the axis for a
/// strip of a tessellated cylinder; a triangle's own longest edge would be the strip's diagonal).
pub fn facet_references(mesh: &Mesh, facets: &[Facet]) -> Vec<Option<Vector3>> {
    facets
        .iter()
        .map(|f| {
            f.curved.then(|| {
                let mut best = Vector3::zeros();
                for [i, j] in f.boundary_edges(mesh) {
                    let e = mesh.vertices[j as usize] - mesh.vertices[i as usize];
                    if e.norm() > best.norm() * (1.0 + 1e-9) {
                        best = e;
                    }
                }
                best
            })
        })
        .collect()
}

/// The grasps of one sample; adds its counts to `stats`.
pub fn plan_sample(sample: &Sample, reference: Option<Vector3>, cx: &Context, stats: &mut GraspStats) -> Vec<Grasp> {
    let Context { mesh, collider, gripper, params, diagonal } = *cx;
    let n0 = mesh.normal(sample.triangle);
    let p = sample.point;
    let dir = -n0;
    // Start a hair inside so that the ray does not hit its own triangle.
    let lift = 1e-6;
    let Some((_, hit_t)) = collider.cast_ray(&(p + dir * lift), &dir, diagonal * 2.0) else {
        stats.samples_rejected_no_hit += 1;
        return Vec::new();
    };
    // Re-intersect in f64 with the hit triangle's plane, so the contact is on the surface exactly.
    let n1 = mesh.normal(hit_t);
    let denom = n1.dot(&dir);
    if denom.abs() < 1e-12 {
        stats.samples_rejected_cone += 1;
        return Vec::new();
    }
    let dist = n1.dot(&(mesh.corners(hit_t)[0] - p)) / denom;
    let q = p + dir * dist;
    if dist < gripper.stroke_min.max(1e-9) || dist > params.max_width(gripper) {
        stats.rejected_stroke += 1;
        return Vec::new();
    }
    let Some(quality) = force_closure(&p, &n0, &q, &n1, params.friction) else {
        stats.samples_rejected_cone += 1;
        return Vec::new();
    };
    let centre = Point3::from((p.coords + q.coords) * 0.5);
    let reference = reference.unwrap_or_else(|| mesh.corners(sample.triangle)[1] - mesh.corners(sample.triangle)[0]);
    let mut out = Vec::new();
    for angle in rotation_angles(params.rotation_step) {
        stats.candidates += 1;
        let Some(pose) = tcp_pose(&centre, &dir, &reference, angle) else { continue };
        if collider.collides(&pose, dist) {
            stats.rejected_collision += 1;
            continue;
        }
        out.push(Grasp {
            object_t_tcp: pose,
            jaw_width: dist,
            contacts: [p, q],
            normals: [n0, n1],
            quality,
            family: GraspFamily::Curved,
            source: sample.index,
        });
    }
    out
}
