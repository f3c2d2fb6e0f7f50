//! The whole stage for one object ([`run`]): the clusterings of every k, the coverage
//! representatives of the plane placements' usable grasps, and the rows it stores
//! ([`StoredClustering`]; their Parquet conversion is `artifacts::clusters`).

use super::{
    approach_sectors, cluster_grasps, cover_lists, ClusterError, ClusterParams, Clustering,
    Coverage,
};
use crate::grasps::{Grasp, GraspFamily};
use crate::placements::PlacementRow;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::math::Pose;
use regrasp_query::support::Support;

/// One k's clustering as stored: cluster per grasp, the representatives in cluster order and the
/// coverage representatives.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredClustering {
    /// The requested k.
    pub k: u32,
    /// Cluster of each grasp, by grasp id.
    pub cluster: Vec<u32>,
    /// Representative grasp id of each cluster (its member nearest the centre), in cluster order.
    pub representatives: Vec<u32>,
    /// The coverage representatives, ascending grasp ids (none of them in `representatives`).
    pub coverage: Vec<u32>,
    /// Distance of each grasp to its centre.
    pub distance_to_centre: Vec<f64>,
}

impl StoredClustering {
    /// The grasp set of k: the representatives and the coverage representatives, ascending.
    pub fn grasp_set(&self) -> Vec<u32> {
        let mut set: Vec<u32> = self
            .representatives
            .iter()
            .chain(&self.coverage)
            .copied()
            .collect();
        set.sort_unstable();
        set.dedup();
        set
    }

    /// Whether grasp `g` is in the grasp set of k (per grasp id: a mask of the grasp count).
    pub fn member_mask(&self) -> Vec<bool> {
        let mut mask = vec![false; self.cluster.len()];
        for g in self.representatives.iter().chain(&self.coverage) {
            mask[*g as usize] = true;
        }
        mask
    }
}

/// The plane placements (their ids, ascending) and the usable grasps of each, in that order, from
/// a part's placement rows and usable (placement, grasp) pairs: what the coverage covers. Their
/// poses, in the same order, are `plane_poses`.
pub fn plane_usable(
    placements: &[PlacementRow],
    pairs: &[(PlacementId, GraspId)],
) -> (Vec<usize>, Vec<Vec<usize>>) {
    let plane: Vec<usize> = (0..placements.len())
        .filter(|&p| placements[p].support == Support::Plane)
        .collect();
    let mut usable: Vec<Vec<usize>> = vec![Vec::new(); plane.len()];
    for (p, g) in pairs {
        if let Ok(i) = plane.binary_search(&(p.0 as usize)) {
            usable[i].push(g.0 as usize);
        }
    }
    (plane, usable)
}

/// The `station_T_object` of the given placements (ids from [`plane_usable`]).
pub fn plane_poses(placements: &[PlacementRow], plane: &[usize]) -> Vec<Pose> {
    plane
        .iter()
        .map(|&p| placements[p].station_t_object)
        .collect()
}

/// One object's inputs.
#[derive(Clone, Copy, Debug)]
pub struct ClusterInput<'a> {
    /// The grasps, by id.
    pub grasps: &'a [Grasp],
    /// The usable grasps of each plane placement (see [`plane_usable`]); none: no coverage.
    pub plane_usable: &'a [Vec<usize>],
    /// The pose (`station_T_object`) of each plane placement, in the order of `plane_usable`.
    pub plane_poses: &'a [Pose],
    /// The metric's normalisation length n, m: the mesh's bounding-box diagonal.
    pub object_size: f64,
}

/// Everything the stage found for one object.
#[derive(Clone, Debug, PartialEq)]
pub struct ClusterRun {
    /// The k-means result of each k, in the order of the k list.
    pub clusterings: Vec<Clustering>,
    /// The coverage of each k's grasp set over the plane placements.
    pub coverages: Vec<Coverage>,
    /// The rows stored, one clustering per k.
    pub stored: Vec<StoredClustering>,
}

/// Runs the stage for one object: k-means for every k of `ks`, then each k's coverage
/// representatives. Errors as [`cluster_grasps`].
pub fn run(
    input: &ClusterInput<'_>,
    ks: &[usize],
    params: &ClusterParams,
) -> Result<ClusterRun, ClusterError> {
    let poses: Vec<_> = input.grasps.iter().map(|g| g.object_t_tcp).collect();
    let clusterings = cluster_grasps(&poses, input.object_size, ks, params)?;
    // `before` and `after` are reported for the placements, not their sectors.
    let (lists, need) = input.coverage_lists(params);
    let placements = input.plane_usable.len();
    let coverages: Vec<Coverage> = clusterings
        .iter()
        .map(|c| {
            let mut coverage = cover_lists(c, &lists, &need);
            coverage.before.truncate(placements);
            coverage.after.truncate(placements);
            coverage
        })
        .collect();
    let stored = clusterings
        .iter()
        .zip(&coverages)
        .map(|(c, cov)| StoredClustering {
            k: c.k as u32,
            cluster: c.assignment.clone(),
            representatives: c.representative.iter().map(|&i| i as u32).collect(),
            coverage: cov.extras.iter().map(|&i| i as u32).collect(),
            distance_to_centre: c.distance_to_centre.clone(),
        })
        .collect();
    Ok(ClusterRun {
        clusterings,
        coverages,
        stored,
    })
}

impl ClusterInput<'_> {
    /// The lists the coverage of every k must keep (see [`super::coverage`]) and the need of
    /// each: the plane placements' usable grasps (`min(coverage_min, usable)`) then, with coverage
    /// on, their approach sectors (one each). They do not depend on k.
    ///
    /// Panics when `plane_poses` and `plane_usable` differ in length (a caller's bug).
    fn coverage_lists(&self, params: &ClusterParams) -> (Vec<Vec<usize>>, Vec<usize>) {
        let min = params.coverage_min();
        let sectors = if min == 0 {
            0
        } else {
            params.coverage_sectors()
        };
        let poses: Vec<Pose> = self.grasps.iter().map(|g| g.object_t_tcp).collect();
        let mut lists = self.plane_usable.to_vec();
        let mut need = vec![min; lists.len()];
        let by_sector = approach_sectors(&poses, self.plane_poses, self.plane_usable, sectors);
        need.extend(by_sector.iter().map(|_| 1));
        lists.extend(by_sector);
        (lists, need)
    }
}

impl ClusterRun {
    /// The stage's summary line for one object: the grasp set's size per k, the plane placements
    /// no grasp serves, what the nearest representatives alone leave short at k = 24, Elkan's
    /// skipped distances and the facet pairs the k = 24 set keeps. `plane` are the plane
    /// placements' ids, in the order of the input's `plane_usable`.
    pub fn summary(
        &self,
        input: &ClusterInput<'_>,
        plane: &[usize],
        coverage_min: usize,
    ) -> String {
        let grasps = input.grasps;
        let usable = input.plane_usable;
        let skipped: u64 = self
            .clusterings
            .iter()
            .map(|c| c.stats.point_centre_skipped)
            .sum();
        let computed: u64 = self
            .clusterings
            .iter()
            .map(|c| c.stats.point_centre_computed)
            .sum();
        let share = if skipped + computed > 0 {
            skipped as f64 / (skipped + computed) as f64
        } else {
            0.0
        };
        // Per k: representatives + coverage extras.
        let per_k: Vec<String> = self
            .stored
            .iter()
            .map(|c| format!("{}: {}+{}", c.k, c.representatives.len(), c.coverage.len()))
            .collect();
        format!(
            "{:>5} grasps; representatives+coverage per k [{}] (coverage_min {}); {}{}; Elkan skipped {:.0} % of distances{}",
            grasps.len(),
            per_k.join(", "),
            coverage_min,
            stranded_line(plane, usable),
            self.short_line(plane, usable, coverage_min),
            share * 100.0,
            self.facets_line(grasps)
        )
    }

    /// What the nearest representatives alone would leave short at k = 24.
    fn short_line(&self, plane: &[usize], usable: &[Vec<usize>], need: usize) -> String {
        self.clusterings
            .iter()
            .zip(&self.coverages)
            .find(|(c, _)| c.k == 24)
            .map_or(String::new(), |(_, cov)| {
                let short: Vec<String> = (0..plane.len())
                    .filter(|&i| cov.before[i] < need.min(usable[i].len()))
                    .map(|i| {
                        format!(
                            "{} ({} of {} usable)",
                            plane[i],
                            cov.before[i],
                            usable[i].len()
                        )
                    })
                    .collect();
                if short.is_empty() {
                    "; at k = 24 the representatives alone leave no plane placement short"
                        .to_string()
                } else {
                    format!(
                        "; at k = 24 the representatives alone leave plane placement {} short",
                        short.join(", ")
                    )
                }
            })
    }

    /// The paper wants every face covered: how many facet pairs the grasp set keeps at k = 24.
    fn facets_line(&self, grasps: &[Grasp]) -> String {
        self.stored
            .iter()
            .find(|c| c.k == 24)
            .map_or(String::new(), |c| {
                let set = c.grasp_set();
                let facet_sources = |ids: &mut dyn Iterator<Item = usize>| {
                    ids.filter(|&i| grasps[i].family == GraspFamily::Facet)
                        .map(|i| grasps[i].source)
                        .collect::<std::collections::BTreeSet<_>>()
                        .len()
                };
                let curved = set
                    .iter()
                    .filter(|&&i| grasps[i as usize].family == GraspFamily::Curved)
                    .count();
                format!(
                    "; k = 24 covers {} of {} facet pairs (+{curved} curved)",
                    facet_sources(&mut set.iter().map(|&i| i as usize)),
                    facet_sources(&mut (0..grasps.len()))
                )
            })
    }
}

/// Plane placements no grasp can serve, never hidden.
fn stranded_line(plane: &[usize], usable: &[Vec<usize>]) -> String {
    let stranded: Vec<String> = plane
        .iter()
        .zip(usable)
        .filter(|(_, u)| u.is_empty())
        .map(|(p, _)| p.to_string())
        .collect();
    if stranded.is_empty() {
        "every plane placement has a usable grasp".to_string()
    } else {
        format!(
            "{} of {} plane placements have no usable grasp even with every grasp (placement {})",
            stranded.len(),
            plane.len(),
            stranded.join(", ")
        )
    }
}
