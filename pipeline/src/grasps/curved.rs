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
use super::frame::{at_depth, rotation_angles, tcp_pose};
use super::{Context, Grasp, GraspFamily, GraspParams, GraspStats};
use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Real, Vector3};
use regrasp_query::rng::SplitMix64;
use std::cmp::Ordering;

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
pub fn draw_samples(
    mesh: &Mesh,
    facets: &[Facet],
    facet_of: &[usize],
    params: &GraspParams,
) -> Vec<Sample> {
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
            let k = cumulative
                .partition_point(|&c| c < target)
                .min(curved.len() - 1);
            let t = curved[k];
            let [a, b, c] = mesh.corners(t);
            let (r1, r2) = (rng.next_f64().sqrt(), rng.next_f64());
            let p = a.coords * (1.0 - r1) + b.coords * (r1 * (1.0 - r2)) + c.coords * (r1 * r2);
            Sample {
                index: i as u32,
                triangle: t,
                point: Point3::from(p),
            }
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
///
/// The closing line runs from the sample along its inward normal. Every place where that line
/// leaves the part within the stroke (a surface facing the other way, towards the far jaw) is a
/// candidate opposite contact: the far side of a solid, or the inner wall of a tube. Which of them
/// a real gripper can reach is decided by the collision test of the closing jaws, so a jaw never
/// passes through the part to its contact.
pub fn plan_sample(
    sample: &Sample,
    reference: Option<Vector3>,
    cx: &Context,
    stats: &mut GraspStats,
) -> Vec<Grasp> {
    let Context {
        mesh,
        gripper,
        params,
        ..
    } = *cx;
    let n0 = mesh.normal(sample.triangle);
    let p = sample.point;
    let dir = -n0;
    let exits = exits_along(cx, &p, &dir);
    if exits.is_empty() {
        stats.samples_rejected_no_hit += 1;
        return Vec::new();
    }
    let reference = reference
        .unwrap_or_else(|| mesh.corners(sample.triangle)[1] - mesh.corners(sample.triangle)[0]);
    let mut out = Vec::new();
    for (dist, hit_t) in exits {
        let n1 = mesh.normal(hit_t);
        let q = p + dir * dist;
        if dist < gripper.stroke_min.max(1e-9) {
            stats.rejected_stroke += 1;
            continue;
        }
        let Some(quality) = force_closure(&p, &n0, &q, &n1, params.friction) else {
            stats.samples_rejected_cone += 1;
            continue;
        };
        out.extend(grasps_on_line(
            cx,
            sample,
            &reference,
            [p, q],
            [n0, n1],
            quality,
            stats,
        ));
    }
    out
}

/// The exits of the part along the line from `p` (on the surface) in direction `dir` (into the
/// part), within the widest grasp: (distance, triangle), nearest first. Each distance is
/// re-intersected in f64 with the hit triangle's plane, so the contact is on the surface exactly.
fn exits_along(cx: &Context, p: &Point3, dir: &Vector3) -> Vec<(Real, usize)> {
    let Context {
        mesh,
        collider,
        gripper,
        params,
        diagonal,
        ..
    } = *cx;
    let max = params.max_width(gripper);
    // Each cast starts a hair past the last hit, so that it does not find the same triangle.
    let lift = 1e-6;
    let mut from = 0.0;
    let mut out = Vec::new();
    while from <= max {
        let origin = p + dir * (from + lift);
        let Some((_, t)) = collider.cast_ray(&origin, dir, diagonal * 2.0) else {
            break;
        };
        let n = mesh.normal(t);
        let denom = n.dot(dir);
        if denom.abs() < 1e-12 {
            // Grazing a triangle edge-on: step past it.
            from += lift * 10.0;
            continue;
        }
        let dist = n.dot(&(mesh.corners(t)[0] - p)) / denom;
        if dist.partial_cmp(&from) != Some(Ordering::Greater) {
            from += lift * 10.0;
            continue;
        }
        if dist > max {
            break;
        }
        if denom > 0.0 {
            out.push((dist, t));
        }
        from = dist;
    }
    out
}

/// The grasps on one closing line with contacts `c` and outward normals `n`: hand rotations about
/// the line and contact depths on the pads, each checked for collision.
fn grasps_on_line(
    cx: &Context,
    sample: &Sample,
    reference: &Vector3,
    c: [Point3; 2],
    n: [Vector3; 2],
    quality: Real,
    stats: &mut GraspStats,
) -> Vec<Grasp> {
    let Context {
        collider,
        params,
        depths,
        ..
    } = *cx;
    let d = c[1] - c[0];
    let width = d.norm();
    let axis = d / width;
    let centre = Point3::from((c[0].coords + c[1].coords) * 0.5);
    let mut out = Vec::new();
    for angle in rotation_angles(params.rotation_step) {
        let Some(pose) = tcp_pose(&centre, &axis, reference, angle) else {
            continue;
        };
        for &depth in depths {
            stats.candidates += 1;
            let pose = at_depth(&pose, depth);
            if collider.collides(&pose, width) {
                stats.rejected_collision += 1;
                continue;
            }
            out.push(Grasp {
                object_t_tcp: pose,
                jaw_width: width,
                contact_depth: depth,
                contacts: c,
                normals: n,
                quality,
                family: GraspFamily::Curved,
                source: sample.index,
            });
        }
    }
    out
}
