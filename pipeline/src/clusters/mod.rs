//! Stage 3, clusters: k-means over an object's grasps, for a list of k, with one representative
//! grasp per cluster (paper, section III-B).
//!
//! # The metric and its embedding
//!
//! The paper compares grasps g = (x, y, z, α, β, γ) by
//! `d = sqrt(s Σ P² + (1 − s) Σ Q²)`, P the position differences and Q = n · (angle differences),
//! n a normalisation by the object's size, and 1 − s > s. Euler-angle differences jump by 2π where
//! the angles wrap and are meaningless near gimbal lock, and they see two grasps that differ by the
//! parallel gripper's half turn about its approach axis as far apart although the gripper makes the
//! same contact with the part. And k-means needs a space where a centre (a mean) makes sense. So
//! each grasp `object_T_tcp` becomes a point of R^12 whose plain Euclidean distance *is* the metric:
//!
//! * position: `√s · p` (3 numbers, m);
//! * orientation: `√(1−s) · n · f(R)` with n the object size (default: the bounding-box diagonal,
//!   passed by the caller) and f the 9 unit-free features of [`orientation_features`]:
//!   `(√3/2) z` (the approach axis) and `(1/(2√2)) (y yᵀ − x xᵀ)` (6 unique entries, off-diagonals
//!   weighted √2 so that their Euclidean norm is the Frobenius norm).
//!
//! Why these features. A half turn about z maps (x, y, z) to (−x, −y, z), and `y yᵀ − x xᵀ` (a
//! product of each axis with itself) does not see the signs, so f(R) = f(R · Rz(π)) exactly:
//! the two versions of a grasp are one point. Any other rotation changes z or the closing line, so
//! f is one-to-one on grasps up to that half turn. f is smooth (polynomial in the rotation matrix),
//! so there is no wrap or jump anywhere. And the weights make it isotropic: a small rotation by θ
//! about *any* axis moves f by θ (1 + O(θ²)). (Approach axis plus `y yᵀ` alone, the first idea,
//! is injective too, but weights a small turn about x by √3 θ, about y by θ and about z by √2 θ.)
//! Hence near a grasp the orientation term is `n · θ`: an angle in radians turned into an arc
//! length at the object's size, comparable to position differences in metres, which is what the
//! paper's n is for. Far apart, f is a chordal distance (e.g. √3 for a flipped approach axis).
//! It is also invariant under rotations of the object frame.
//!
//! Default s = 0.3: orientation weighs more than position (1 − s = 0.7 > s), as the paper
//! requires; the paper gives no value.
//!
//! # k-means
//!
//! [`kmeans`]: seeded k-means++ and Elkan's exact acceleration of Lloyd. Each k is an independent
//! run with its own seed ([`ClusterParams::seed_for`]); the runs for different k go in parallel
//! (rayon) and each is sequential, so the output does not depend on the thread count. The
//! representative of a cluster is its member nearest the centre (ties: lowest grasp index).
//!
//! # Coverage representatives
//!
//! [`cover_placements`]: after k-means, extra members of the grasp set of k (the clustering is
//! not changed) so that every plane placement keeps at least `min(coverage_min, its usable
//! count)` usable grasps; greedy multi-cover, deterministic. The grasp set of k is the k nearest
//! representatives plus these extras.

mod coverage;
mod embed;
pub mod kmeans;
mod params;
pub mod rng;
mod stage;
pub mod synthetic;
#[cfg(test)]
mod tests;

pub use coverage::{approach_sectors, cover_lists, cover_placements, Coverage, TOP_COS};
pub use embed::{embed_pose, embed_poses, grasp_distance, orientation_features, EMBED_DIM};
pub use kmeans::{Algorithm, KMeansStats};
pub use params::{ClusterParams, CLUSTER_PARAMS, DEFAULT_KS};
pub use stage::{plane_poses, plane_usable, run, ClusterInput, ClusterRun, StoredClustering};

use kmeans::{distance, Points};
use rayon::prelude::*;
use regrasp_query::math::Pose;

/// A bad input of the clusters stage.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClusterError {
    /// k = 0 in the list of k.
    #[error("k = 0 at position {position} of the k list: k must be at least 1")]
    ZeroK {
        /// Its position in the list.
        position: usize,
    },
    /// The object size is not a positive finite length.
    #[error("object size {value} m: must be positive and finite")]
    ObjectSize {
        /// The bad value.
        value: f64,
    },
    /// s outside (0, 0.5).
    #[error("position_weight s = {value}: must satisfy 0 < s < 0.5 (1 - s > s)")]
    PositionWeight {
        /// The bad value.
        value: f64,
    },
    /// A parameter outside its declared range.
    #[error("clusters parameter `{name}` = {value}: {reason}")]
    BadParam {
        /// The parameter.
        name: &'static str,
        /// The bad value.
        value: f64,
        /// What is allowed.
        reason: String,
    },
    /// A `--param` name that is not a parameter.
    #[error("unknown clusters parameter `{name}`")]
    UnknownParam {
        /// The name given.
        name: String,
    },
    /// A cap of zero iterations.
    #[error("max_iterations = 0: must be at least 1")]
    MaxIterations,
    /// A grasp pose with a non-finite number.
    #[error("grasp {index}: pose has a non-finite value")]
    NonFinitePose {
        /// The grasp's index in the input.
        index: usize,
    },
}

/// The clustering of one object's grasps for one k.
#[derive(Clone, Debug, PartialEq)]
pub struct Clustering {
    /// The requested k.
    pub k: usize,
    /// The cluster of each grasp, in `0..representative.len()`.
    pub assignment: Vec<u32>,
    /// The representative grasp (index into the input) of each cluster: the member nearest the
    /// centre, lowest index on ties. There are k clusters, except for fewer grasps than k (one per
    /// grasp) or fewer distinct grasps than k (then some clusters would be empty and are dropped).
    pub representative: Vec<usize>,
    /// The embedding distance of each grasp to its cluster's centre (m-equivalent, see the module
    /// doc).
    pub distance_to_centre: Vec<f64>,
    /// The k-means counters (all zero when no k-means was needed).
    pub stats: KMeansStats,
}

/// Clusters the grasps `poses` (`object_T_tcp`) for every k in `ks`, in the order of `ks`.
///
/// Arguments: `object_size` is the normalisation length n of the metric (m), by default the
/// object's bounding-box diagonal; `params` as declared in [`CLUSTER_PARAMS`].
///
/// Behaviour: a k at least the number of grasps keeps every grasp as its own cluster (its own
/// representative, distance 0); no grasps give one empty clustering per k. The result does not
/// depend on the number of rayon threads.
///
/// Errors: k = 0, a non-positive or non-finite size, out-of-range parameters, a non-finite pose.
///
/// ```
/// use regrasp_pipeline::clusters::{cluster_grasps, ClusterParams};
/// use regrasp_query::math::{Pose, Vector3};
/// // Two tight groups of grasps, 10 cm apart, same orientation.
/// let poses: Vec<Pose> = [0.0, 0.001, 0.002, 0.1, 0.101]
///     .iter()
///     .map(|&x| Pose::translation(x, 0.0, 0.0))
///     .collect();
/// let out = cluster_grasps(&poses, 0.1, &[2, 5], &ClusterParams::default()).unwrap();
/// let (a, rep) = (&out[0].assignment, &out[0].representative);
/// assert!(a[0] == a[1] && a[1] == a[2] && a[3] == a[4] && a[0] != a[3]);
/// // The member nearest its mean: grasp 1 for the first group; 3 and 4 are equally near up
/// // to rounding in the second.
/// assert_eq!(rep[a[0] as usize], 1);
/// assert!(rep[a[3] as usize] >= 3);
/// assert_eq!(out[1].representative, vec![0, 1, 2, 3, 4]); // k = n keeps every grasp
/// ```
pub fn cluster_grasps(
    poses: &[Pose],
    object_size: f64,
    ks: &[usize],
    params: &ClusterParams,
) -> Result<Vec<Clustering>, ClusterError> {
    params.validate()?;
    if let Some(position) = ks.iter().position(|&k| k == 0) {
        return Err(ClusterError::ZeroK { position });
    }
    if !(object_size.is_finite() && object_size > 0.0) {
        return Err(ClusterError::ObjectSize { value: object_size });
    }
    if let Some(index) = poses.iter().position(|p| !pose_is_finite(p)) {
        return Err(ClusterError::NonFinitePose { index });
    }
    let points = embed_poses(poses, object_size, params.position_weight);
    Ok(ks
        .par_iter()
        .map(|&k| cluster_points(&points, k, params))
        .collect())
}

fn pose_is_finite(pose: &Pose) -> bool {
    let q = pose.rotation.quaternion();
    pose.translation
        .vector
        .iter()
        .chain(q.coords.iter())
        .all(|v| v.is_finite())
}

/// Clusters embedded points for one k (k ≥ 1, checked by the caller): k-means++ then k-means,
/// then drops empty clusters and picks representatives.
fn cluster_points(points: &Points, k: usize, params: &ClusterParams) -> Clustering {
    let n = points.len();
    if k >= n {
        return Clustering {
            k,
            assignment: (0..n as u32).collect(),
            representative: (0..n).collect(),
            distance_to_centre: vec![0.0; n],
            stats: KMeansStats::default(),
        };
    }
    let initial = kmeans::kmeans_pp(points, k, params.seed_for(k));
    let result = kmeans::run(
        points,
        &initial,
        params.algorithm(),
        params.max_iterations(),
    );
    let distance_to_centre: Vec<f64> = (0..n)
        .map(|i| {
            distance(
                points.row(i),
                result.centres.row(result.assignment[i] as usize),
            )
        })
        .collect();
    // Representatives per centre; empty clusters (only possible with duplicate points) dropped,
    // the rest renumbered in centre order.
    let mut best: Vec<Option<usize>> = vec![None; result.centres.len()];
    for (i, &a) in result.assignment.iter().enumerate() {
        let slot = &mut best[a as usize];
        if slot.is_none_or(|b| distance_to_centre[i] < distance_to_centre[b]) {
            *slot = Some(i);
        }
    }
    let mut renumber = vec![u32::MAX; best.len()];
    let mut representative = Vec::new();
    for (c, b) in best.iter().enumerate() {
        if let Some(i) = b {
            renumber[c] = representative.len() as u32;
            representative.push(*i);
        }
    }
    let assignment = result
        .assignment
        .iter()
        .map(|&a| renumber[a as usize])
        .collect();
    Clustering {
        k,
        assignment,
        representative,
        distance_to_centre,
        stats: result.stats,
    }
}
