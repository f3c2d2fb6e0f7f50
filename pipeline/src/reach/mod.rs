//! Stage 5, reach: IK and collision results at the support station (DESIGN.md stage 5).
//!
//! For every placement at the station, every sampled rotation of it about the station's vertical
//! axis (plane: `yaw_samples`, pin: `azimuth_samples`, uniform in [0, 2π) from 0; gripper: one
//! sample, yaw 0) and every grasp usable there (placement_grasps), the pick check of
//! `regrasp_query::pick` at `world_T_object = world_T_station * Rz(yaw) * station_T_object` in the
//! scene of the placement's support (the fixed gripper closed at its own grasp's jaw width). One
//! [`ReachRow`] per (placement, sample, grasp), in that order.
//!
//! The part's collision box is the mesh's axis-aligned bounding box in the object frame
//! ([`part_box`]): conservative for concave parts, whose box also covers the space between their
//! arms.
//!
//! Parallel over rows with rayon; each row is a pure function of its inputs, so the output does
//! not depend on the number of threads.

mod params;
mod summary;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_support;

pub use params::{ReachParams, REACH_PARAMS};
pub use summary::{ReachSummary, SupportTally};

use crate::grasps::Grasp;
use crate::mesh::Mesh;
use crate::placements::PlacementRow;
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::math::{pose_xyz_yaw, Pose, Real};
use regrasp_query::pick::{PickChecker, PickError, Scene, SceneError, Workspace};
use regrasp_query::shapes::Obb;
use regrasp_query::support::Support;

/// One row of reach results.
#[derive(Clone, Debug, PartialEq)]
pub struct ReachRow {
    /// The placement.
    pub placement: PlacementId,
    /// The rotation sample index.
    pub sample: u32,
    /// The rotation about the station's vertical axis, rad.
    pub yaw: f64,
    /// The robot grasp.
    pub grasp: GraspId,
    /// Why it is infeasible; `None` when feasible.
    pub reason: Option<String>,
    /// The IK branch.
    pub branch: u32,
    /// Joints at approach, grasp and lift (NaN when infeasible).
    pub joints: [[f64; 6]; 3],
}

/// A robot grasp as this stage needs it: the TCP in the object frame and the jaw width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachGrasp {
    /// `object_T_tcp`.
    pub object_t_tcp: Pose,
    /// Pad-to-pad distance on the part, m.
    pub jaw_width: Real,
}

impl ReachGrasp {
    /// The stage's view of a part's grasps, by id.
    pub fn of(grasps: &[Grasp]) -> Vec<ReachGrasp> {
        grasps
            .iter()
            .map(|g| ReachGrasp {
                object_t_tcp: g.object_t_tcp,
                jaw_width: g.jaw_width,
            })
            .collect()
    }
}

/// One object's inputs.
#[derive(Clone, Copy, Debug)]
pub struct ReachInput<'a> {
    /// The placements, indexed by `PlacementId`.
    pub placements: &'a [PlacementRow],
    /// The usable (placement, grasp) pairs, any order, no duplicates.
    pub usable: &'a [(PlacementId, GraspId)],
    /// The object's grasps, indexed by `GraspId` (robot grasps and fixed-gripper grasps alike).
    pub grasps: &'a [ReachGrasp],
    /// The part's collision box, object frame.
    pub part_box: Obb,
}

impl<'a> ReachInput<'a> {
    /// The inputs of a part whose mesh is `mesh` (its collision box is [`part_box`]).
    pub fn new(
        placements: &'a [PlacementRow],
        usable: &'a [(PlacementId, GraspId)],
        grasps: &'a [ReachGrasp],
        mesh: &Mesh,
    ) -> ReachInput<'a> {
        ReachInput {
            placements,
            usable,
            grasps,
            part_box: part_box(mesh),
        }
    }
}

/// A bad input or configuration of the reach stage.
#[derive(Debug, thiserror::Error)]
pub enum ReachError {
    /// A parameter is outside its range.
    #[error("reach parameter `{name}` = {value}: {reason}")]
    BadParam {
        /// The parameter.
        name: &'static str,
        /// The bad value.
        value: f64,
        /// What is allowed.
        reason: String,
    },
    /// A `--param` name that is not a parameter.
    #[error("unknown reach parameter `{name}`")]
    UnknownParam {
        /// The name given.
        name: String,
    },
    /// A usable pair names a placement or grasp that does not exist, or appears twice.
    #[error("usable pair (placement {placement}, grasp {grasp}): {problem}")]
    BadPair {
        /// The placement id.
        placement: u32,
        /// The grasp id.
        grasp: u32,
        /// What is wrong.
        problem: &'static str,
    },
    /// A gripper placement without a valid fixed grasp.
    #[error("placement {placement}: {problem}")]
    BadPlacement {
        /// The placement id.
        placement: u32,
        /// What is wrong.
        problem: String,
    },
    /// The cell cannot be used by the pick checker.
    #[error(transparent)]
    Pick(#[from] PickError),
}

/// The part's collision box: the mesh's axis-aligned bounding box in the object frame.
pub fn part_box(mesh: &Mesh) -> Obb {
    let (lo, hi) = mesh.aabb();
    Obb::from_min_max(lo.coords, hi.coords)
}

/// The rotations sampled for a placement on `support`, rad.
pub fn sample_yaws(support: Support, params: &ReachParams) -> Vec<f64> {
    let n = match support {
        Support::Plane => params.yaw_samples as usize,
        Support::Pin => params.azimuth_samples as usize,
        Support::Gripper => 1,
    };
    (0..n)
        .map(|i| std::f64::consts::TAU * i as f64 / n as f64)
        .collect()
}

/// The world pose of a placement rotated by `yaw` about the station's vertical axis.
pub fn world_t_object(cell: &Cell, placement: &PlacementRow, yaw: f64) -> Pose {
    cell.station.world_t_station() * pose_xyz_yaw(0.0, 0.0, 0.0, yaw) * placement.station_t_object
}

/// The reach rows of one object, in (placement, sample, grasp) order.
///
/// Errors (before any computing) on bad parameters, a usable pair naming a missing placement or
/// grasp or repeated, or a gripper placement whose fixed grasp is missing or has a jaw width
/// outside the stroke. Infeasible picks are rows with a reason, not errors.
pub fn reach_rows(
    cell: &Cell,
    input: &ReachInput<'_>,
    params: &ReachParams,
) -> Result<Vec<ReachRow>, ReachError> {
    Ok(run(cell, input, params)?.0)
}

/// Runs the stage for one object: [`reach_rows`], with the wall time of the checks per support
/// (`Support::ALL` order), s: the rows of each run of placements of one support are checked in
/// parallel and timed together (the stage's placements come plane, pin, gripper; the rows are
/// the same either way).
pub fn run(
    cell: &Cell,
    input: &ReachInput<'_>,
    params: &ReachParams,
) -> Result<(Vec<ReachRow>, [f64; 3]), ReachError> {
    params.validate()?;
    let checker = PickChecker::with_params(cell, params.pick_params())?;
    let per_placement = usable_by_placement(input)?;
    let scenes = input
        .placements
        .iter()
        .enumerate()
        .map(|(i, p)| placement_scene(cell, i, p, input.grasps))
        .collect::<Result<Vec<Scene>, ReachError>>()?;
    let tasks = row_tasks(input.placements, &per_placement, params);
    let check = |ws: &mut Workspace, &(p, s, yaw, g): &(u32, u32, f64, u32)| {
        let placement = &input.placements[p as usize];
        let grasp = &input.grasps[g as usize];
        let pose = world_t_object(cell, placement, yaw);
        let result = checker.check(
            ws,
            &scenes[p as usize],
            &pose,
            &input.part_box,
            &grasp.object_t_tcp,
            grasp.jaw_width,
        );
        let (reason, branch, joints) = match result {
            Ok(sol) => (None, sol.branch, [sol.approach, sol.grasp, sol.lift]),
            Err(e) => (Some(e.to_string()), 0, [[f64::NAN; 6]; 3]),
        };
        ReachRow {
            placement: PlacementId(p),
            sample: s,
            yaw,
            grasp: GraspId(g),
            reason,
            branch,
            joints,
        }
    };
    let support_of = |t: &(u32, u32, f64, u32)| input.placements[t.0 as usize].support;
    let mut rows = Vec::with_capacity(tasks.len());
    let mut seconds = [0.0; 3];
    let mut start = 0;
    while start < tasks.len() {
        let support = support_of(&tasks[start]);
        let end = start
            + tasks[start..]
                .iter()
                .take_while(|t| support_of(t) == support)
                .count();
        let t = std::time::Instant::now();
        rows.par_extend(
            tasks[start..end]
                .par_iter()
                .map_init(Workspace::default, check),
        );
        seconds[support as usize] += t.elapsed().as_secs_f64();
        start = end;
    }
    Ok((rows, seconds))
}

/// The usable grasps of each placement, ascending; a pair naming a missing placement or grasp,
/// or listed twice, is an error.
fn usable_by_placement(input: &ReachInput<'_>) -> Result<Vec<Vec<u32>>, ReachError> {
    let np = input.placements.len();
    let mut per_placement: Vec<Vec<u32>> = vec![Vec::new(); np];
    for &(p, g) in input.usable {
        let bad = |problem| ReachError::BadPair {
            placement: p.0,
            grasp: g.0,
            problem,
        };
        if p.0 as usize >= np {
            return Err(bad("no such placement"));
        }
        if g.0 as usize >= input.grasps.len() {
            return Err(bad("no such grasp"));
        }
        per_placement[p.0 as usize].push(g.0);
    }
    for (p, list) in per_placement.iter_mut().enumerate() {
        list.sort_unstable();
        if let Some(w) = list.windows(2).find(|w| w[0] == w[1]) {
            return Err(ReachError::BadPair {
                placement: p as u32,
                grasp: w[0],
                problem: "listed twice",
            });
        }
    }
    Ok(per_placement)
}

/// One task per output row, in output order: (placement, sample, yaw, grasp).
fn row_tasks(
    placements: &[PlacementRow],
    per_placement: &[Vec<u32>],
    params: &ReachParams,
) -> Vec<(u32, u32, f64, u32)> {
    let mut tasks = Vec::new();
    for (p, placement) in placements.iter().enumerate() {
        if per_placement[p].is_empty() {
            continue;
        }
        for (s, yaw) in sample_yaws(placement.support, params)
            .into_iter()
            .enumerate()
        {
            tasks.extend(
                per_placement[p]
                    .iter()
                    .map(|&g| (p as u32, s as u32, yaw, g)),
            );
        }
    }
    tasks
}

/// The scene of a placement's support (the fixed gripper at its grasp's jaw width).
fn placement_scene(
    cell: &Cell,
    index: usize,
    p: &PlacementRow,
    grasps: &[ReachGrasp],
) -> Result<Scene, ReachError> {
    let bad = |problem: String| ReachError::BadPlacement {
        placement: index as u32,
        problem,
    };
    let jaw = match (p.support, p.fixed_grasp) {
        (Support::Gripper, Some(g)) => match grasps.get(g.0 as usize) {
            Some(fixed) => Some(fixed.jaw_width),
            None => {
                return Err(bad(format!(
                    "fixed grasp {} does not exist ({} grasps)",
                    g.0,
                    grasps.len()
                )))
            }
        },
        (Support::Gripper, None) => {
            return Err(bad("a gripper placement without a fixed grasp".into()))
        }
        _ => None,
    };
    Scene::for_station(cell, p.support, jaw).map_err(|e: SceneError| bad(e.to_string()))
}
