//! One variant's graph of one object, built in memory from the mesh by the pipeline's library
//! functions (grasps, plane placements and their usable grasps, the clustering of one k with its
//! coverage representatives, then placements, usable grasps and reach for that k's grasp set only)
//! and written with the graph stage's SQLite writer.
//!
//! Reach is the costly part of the offline build (tens of millions of rows with every grasp); the
//! graph of one k needs only the rows of its grasp set, a few hundred times fewer. With the
//! defaults the result at that k is the database's (`tests::the_baseline_variant_plans_as_the_database`).

use super::Variant;
use crate::clusters::ClusterInput;
use crate::experiment::build::{build_object_with, BuildError, Params};
use crate::graph::ObjectGraph;
use crate::grasps::{plan_grasps, GraspError};
use crate::mesh::Validated;
use crate::placements::{plane_placements, usable_grasps, GraspRef, Part, PlacementError};

/// Why a variant's object could not be built.
#[derive(Debug, thiserror::Error)]
pub enum VariantBuildError {
    /// The grasps stage refused the part.
    #[error(transparent)]
    Grasps(#[from] GraspError),
    /// The placements stage refused it.
    #[error(transparent)]
    Placements(#[from] PlacementError),
    /// Clustering failed.
    #[error(transparent)]
    Clusters(#[from] crate::clusters::ClusterError),
    /// Placements or reach failed.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The part has no grasp at all in this variant.
    #[error("no grasp")]
    NoGrasp,
}

/// What the build of one object leaves besides its graph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BuildCounts {
    /// Grasps with every grasp.
    pub grasps: usize,
    /// The grasp set of the variant's k (representatives and coverage).
    pub set: usize,
    /// Plane placements, and those with no usable grasp of the set.
    pub planes: usize,
    /// Plane placements without a usable grasp of the set.
    pub stranded: usize,
    /// Placements per support (`Support::ALL` order: plane, pin, gripper; gripper placements
    /// held by a grasp of the set only).
    pub placements: [usize; 3],
}

/// Builds `name`'s graph for `variant` (see the module doc). `density` is the manifest entry's
/// (kg/m³), as the placements stage takes it; `None`: the variant's placement parameter.
pub fn build_variant_object(
    variant: &Variant,
    name: &str,
    mesh_sha256: &str,
    solid: &Validated,
    density: Option<f64>,
) -> Result<(ObjectGraph, BuildCounts), VariantBuildError> {
    let cell = &variant.cell;
    let placements = variant.placements.for_object(density);
    let grasps = plan_grasps(&solid.mesh, &cell.gripper, &variant.grasps)?.grasps;
    if grasps.is_empty() {
        return Err(VariantBuildError::NoGrasp);
    }
    // The plane placements' usable grasps with every grasp: what the clusters stage covers.
    let part = Part::new(&solid.mesh, &solid.mass, &placements)?;
    let planes = plane_placements(&part, &placements).0;
    let (pairs, _) = usable_grasps(cell, &planes, &GraspRef::all(&grasps), &placements)?;
    let mut usable: Vec<Vec<usize>> = vec![Vec::new(); planes.len()];
    for u in &pairs {
        usable[u.placement as usize].push(u.grasp as usize);
    }
    let poses: Vec<_> = planes.iter().map(|p| p.station_t_object).collect();
    let (lo, hi) = solid.mesh.aabb();
    let input = ClusterInput {
        grasps: &grasps,
        plane_usable: &usable,
        plane_poses: &poses,
        object_size: (hi - lo).norm(),
    };
    let stored = crate::clusters::run(&input, &[variant.k as usize], &variant.clusters)?
        .stored
        .remove(0);
    let member = stored.member_mask();
    let counts = BuildCounts {
        grasps: grasps.len(),
        set: member.iter().filter(|&&m| m).count(),
        planes: planes.len(),
        stranded: usable
            .iter()
            .filter(|u| !u.iter().any(|&g| member[g]))
            .count(),
        placements: [0; 3],
    };
    let params = Params {
        placements,
        reach: variant.reach,
    };
    let build = build_object_with(
        cell,
        &params,
        name,
        mesh_sha256,
        solid,
        &grasps,
        std::slice::from_ref(&stored),
        Some(&member),
    )?;
    let mut counts = counts;
    for p in &build.graph.placements {
        counts.placements[p.support as usize] += 1;
    }
    Ok((build.graph, counts))
}
