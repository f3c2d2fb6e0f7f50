//! Stage 2, grasps: force-closure grasps of the parallel gripper on a part's mesh.
//!
//! Two samplers feed one collision filter (DESIGN.md stage 2, paper section III-A):
//! - facets ([`facet_pairs`]): coplanar triangles merge into facets; antiparallel facet pairs
//!   within the stroke get grasp centres on a grid in the overlap of their projections along the
//!   closing axis, and hand rotations about that axis; the pads must cover enough of both facets;
//! - curved regions ([`curved`]): thin facets (a tessellated cylinder) get seeded, area-weighted
//!   surface samples, each paired with every place where its inward normal line leaves the part
//!   within the stroke.
//!
//! Each closing line and hand rotation is tried at several contact depths on the pads (from the
//! pads' centre to near the fingertips, [`GraspParams::contact_depths`]): a real 2F-85 picks a
//! low part with the fingertip half of its pads. The grasp pose is the TCP (the pads' centre), so
//! every later check sees the hand where it really is; the depth is recorded with the grasp.
//!
//! Every candidate pose is checked against the part with the whole hand, open along the approach,
//! closing from the full stroke to the jaw width, and closed ([`collide`]); the closing sweep is
//! what makes the jaws close from outside: a pad whose contact lies behind other material (the
//! inner wall of a tube seen from outside) cannot get there. Work items run in parallel with rayon; results are
//! gathered per item and concatenated in item order, so the output does not depend on the number
//! of threads. [`check`] re-checks a grasp by an independent brute-force path.

pub mod check;
pub mod closure;
mod collide;
mod curved;
mod dedup;
mod facet_pairs;
pub mod facets;
mod frame;
mod params;
pub mod solids;
mod types;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_objects;
#[cfg(test)]
mod tests_property;

pub use params::{GraspParams, DECLARATIONS};
pub use regrasp_query::rng::SplitMix64;
pub use types::{Grasp, GraspError, GraspFamily, GraspSet, GraspStats};

use crate::mesh::Mesh;
use rayon::prelude::*;
use regrasp_query::cell::GripperModel;

/// Plans the grasps of `gripper` on `mesh` (metres, closed and outward-oriented, as after
/// `mesh::validate`).
///
/// Returns the grasps in a deterministic order (facet pairs in pair order, then curved samples in
/// sample order; within one source by grid point then rotation), with counts of what was checked
/// and why candidates were dropped. A part too large for the stroke everywhere gives an empty set,
/// not an error.
///
/// Errors: parameters out of range, a stroke that is not usable, or a mesh with non-finite
/// vertices or out-of-range indices.
///
/// Performance: facet pairs are quadratic in the number of planar facets (cheap tests first);
/// each candidate pose costs a few box-versus-TriMesh tests.
pub fn plan_grasps(
    mesh: &Mesh,
    gripper: &GripperModel,
    params: &GraspParams,
) -> Result<GraspSet, GraspError> {
    params.validate()?;
    let (smin, smax) = (gripper.stroke_min, gripper.stroke_max);
    if !(smin.is_finite() && smax.is_finite() && smin >= 0.0 && smin < smax) {
        return Err(GraspError::BadGripper {
            min: smin,
            max: smax,
        });
    }
    check_mesh(mesh)?;
    let mut stats = GraspStats::default();
    if mesh.triangles.is_empty() {
        return Ok(GraspSet {
            grasps: Vec::new(),
            stats,
        });
    }
    let (facets, facet_of) = facets::segment_facets(mesh, params);
    stats.planar_facets = facets.iter().filter(|f| !f.curved).count() as u64;
    stats.curved_facets = facets.iter().filter(|f| f.curved).count() as u64;
    let collider =
        collide::HandCollider::new(mesh, gripper, params).ok_or_else(|| GraspError::BadMesh {
            reason: "parry3d refused the triangle mesh".into(),
        })?;

    let (lo, hi) = mesh.aabb();
    let depths = params.contact_depths(gripper);
    let cx = Context {
        mesh,
        collider: &collider,
        gripper,
        params,
        diagonal: (hi - lo).norm(),
        depths: &depths,
    };
    let jobs = facet_pairs::pair_jobs(mesh, &facets, gripper, params, &mut stats);
    let per_pair: Vec<(Vec<Grasp>, GraspStats)> = jobs
        .par_iter()
        .map(|job| {
            let mut s = GraspStats::default();
            let g = facet_pairs::plan_pair(job, &facets, &cx, &mut s);
            (g, s)
        })
        .collect();

    let samples = curved::draw_samples(mesh, &facets, &facet_of, params);
    stats.curved_samples = samples.len() as u64;
    let references = curved::facet_references(mesh, &facets);
    let per_sample: Vec<(Vec<Grasp>, GraspStats)> = samples
        .par_iter()
        .map(|sample| {
            let mut s = GraspStats::default();
            let reference = references[facet_of[sample.triangle]];
            let g = curved::plan_sample(sample, reference, &cx, &mut s);
            (g, s)
        })
        .collect();

    let mut all = Vec::new();
    for (g, s) in per_pair.into_iter().chain(per_sample) {
        all.extend(g);
        stats.add(&s);
    }
    let (grasps, dropped) = dedup::dedup(all, params.dedup_distance, params.dedup_angle);
    stats.rejected_duplicate = dropped;
    stats.kept_facet = grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Facet)
        .count() as u64;
    stats.kept_curved = grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Curved)
        .count() as u64;
    Ok(GraspSet { grasps, stats })
}

/// What every work item reads: the part, its collision model, the gripper and the parameters.
#[derive(Clone, Copy)]
struct Context<'a> {
    mesh: &'a Mesh,
    collider: &'a collide::HandCollider,
    gripper: &'a GripperModel,
    params: &'a GraspParams,
    /// The diagonal of the part's bounding box, m (the longest ray worth casting).
    diagonal: f64,
    /// The contact depths sampled on the pads ([`GraspParams::contact_depths`]), m.
    depths: &'a [f64],
}

/// Refuses non-finite vertices and triangle indices out of range.
fn check_mesh(mesh: &Mesh) -> Result<(), GraspError> {
    if let Some(i) = mesh
        .vertices
        .iter()
        .position(|v| !v.coords.iter().all(|c| c.is_finite()))
    {
        return Err(GraspError::BadMesh {
            reason: format!("vertex {i} is not finite"),
        });
    }
    let n = mesh.vertices.len() as u32;
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&i| i >= n))
    {
        return Err(GraspError::BadMesh {
            reason: format!("triangle {t} indexes a vertex beyond the {n} vertices"),
        });
    }
    Ok(())
}
