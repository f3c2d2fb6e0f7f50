//! The interface of the pick feasibility check the planner runs, lazily, at the task's start
//! and goal poses and at the station steps of a found path, and its implementation for a cell
//! (`CellPickCheck`, over `crate::pick`).

use super::QueryError;
use crate::cell::Cell;
use crate::ids::GraspId;
use crate::kinematics::Branch;
use crate::math::Pose;
use crate::pick::{PickChecker, Scene, SceneError, Workspace};
use crate::shapes::Obb;
use crate::store::Motion;
use crate::support::{Support, SupportSet};
use rayon::prelude::*;
use std::sync::Mutex;

/// Where a pick happens, which decides the obstacles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PickScene {
    /// At a task pose on the table, with the cell's obstacles and the station fixtures of the
    /// support set standing (the pin; the fixed gripper, open and empty, and its mount).
    Task(SupportSet),
    /// At the station, on one support: the pin; or the fixed gripper closed on the part at
    /// `fixed_jaw_width` (m); or the plane spot (the table alone); with the cell's obstacles.
    Station {
        /// The support the part is on.
        support: Support,
        /// The fixed gripper's jaw width, for the gripper support.
        fixed_jaw_width: Option<f64>,
    },
}

/// One pick (or place, the same motion reversed) to check: the part at a world pose, taken with
/// one robot grasp.
#[derive(Clone, Copy, Debug)]
pub struct PickQuery<'a> {
    /// The part in the world.
    pub world_t_object: &'a Pose,
    /// The grasp's id (for the checker's own bookkeeping and messages).
    pub grasp: GraspId,
    /// The grasp: the TCP in the object frame.
    pub object_t_tcp: &'a Pose,
    /// Jaw width at the grasp, m.
    pub jaw_width: f64,
    /// The part's box in the object frame (the held part's collision model).
    pub part_box: &'a Obb,
    /// Where: a task pose (with the supports in play) or a station support.
    pub scene: PickScene,
}

/// A feasible pick: the TCP pose used and the joints at approach, grasp and lift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckedPick {
    /// The TCP in the world at the grasp pose.
    pub world_t_tcp: Pose,
    /// Joints at the three poses, on one IK branch.
    pub motion: Motion,
}

/// Checks one pick: IK at the approach, grasp and lift poses on one consistent branch within
/// the joint limits, and no collision of the arm, the gripper or the held part with the table,
/// the cell's obstacles and the station. The planner calls it through this trait so that tests can count or replace
/// it; `CellPickCheck` is the real one.
pub trait PickCheck {
    /// The joints of a feasible pick, or the reason there is none (short and stable, e.g.
    /// `grasp: unreachable`: the planner counts reasons).
    fn check(&self, query: &PickQuery) -> Result<CheckedPick, String>;

    /// The checks of several queries, in their order: the results of `check` one by one. The
    /// cell's check shares a batch out over rayon's threads.
    fn check_all(&self, queries: &[PickQuery]) -> Vec<Result<CheckedPick, String>> {
        queries.iter().map(|q| self.check(q)).collect()
    }
}

/// Batches of at least this many checks run on rayon's threads (a check takes ~5 µs; a smaller
/// batch does not pay for the hand-over).
pub const PARALLEL_CHECKS_MIN: usize = 16;

/// The pick check of a cell: `pick::PickChecker` against the table, the cell's obstacles and the
/// station fixtures of the support set (the pin when the set has it; the fixed gripper, open and empty, and its
/// mount when the set has it), since they stand in the cell while the arm works at the table.
pub struct CellPickCheck {
    cell: Cell,
    checker: PickChecker,
    /// Scenes by support mask (index 0..8).
    scenes: Vec<Scene>,
    /// Workspaces of the IK solutions, one per thread checking at the same time.
    ws: Mutex<Vec<Box<Workspace>>>,
}

impl CellPickCheck {
    /// The check of a cell with the default clearances.
    pub fn new(cell: &Cell) -> Result<CellPickCheck, QueryError> {
        let checker = PickChecker::new(cell)?;
        let scenes = (0u8..8)
            .map(|mask| task_scene_of_mask(cell, mask))
            .collect::<Result<_, _>>()?;
        Ok(CellPickCheck {
            cell: cell.clone(),
            checker,
            scenes,
            ws: Mutex::new(Vec::new()),
        })
    }

    /// The underlying checker.
    pub fn checker(&self) -> &PickChecker {
        &self.checker
    }

    /// The scene used at the task poses for a support set.
    pub fn scene(&self, supports: SupportSet) -> &Scene {
        &self.scenes[supports.bits() as usize]
    }

    /// The obstacles of a pick's scene: a task scene is prebuilt; a station scene is built for
    /// the call (the fixed gripper's boxes depend on its jaw width).
    fn with_scene<T>(&self, scene: PickScene, f: impl FnOnce(&Scene) -> T) -> Result<T, String> {
        match scene {
            PickScene::Task(supports) => Ok(f(self.scene(supports))),
            PickScene::Station {
                support,
                fixed_jaw_width,
            } => {
                let s = Scene::for_station(&self.cell, support, fixed_jaw_width)
                    .map_err(|e| e.to_string())?;
                Ok(f(&s))
            }
        }
    }
}

/// The scene at the task poses for a support set: the table and the cell's obstacles with the
/// station fixtures the set has (the fixed gripper open and empty).
pub(crate) fn task_scene(cell: &Cell, supports: SupportSet) -> Result<Scene, SceneError> {
    task_scene_of_mask(cell, supports.bits())
}

/// The table and the cell's obstacles with the fixtures of the supports in `mask` (plane 1,
/// pin 2, gripper 4).
fn task_scene_of_mask(cell: &Cell, mask: u8) -> Result<Scene, SceneError> {
    let mut scene = Scene::of_cell(cell)?;
    let open = cell.gripper.stroke_max;
    for (support, width) in [(Support::Pin, None), (Support::Gripper, Some(open))] {
        if mask & support.bit() != 0 {
            scene.add_support(cell, support, width)?;
        }
    }
    Ok(scene)
}

impl PickCheck for CellPickCheck {
    fn check_all(&self, queries: &[PickQuery]) -> Vec<Result<CheckedPick, String>> {
        if queries.len() < PARALLEL_CHECKS_MIN {
            return queries.iter().map(|q| self.check(q)).collect();
        }
        // Each check is a pure function of its query: the results do not depend on the threads.
        queries.par_iter().map(|q| self.check(q)).collect()
    }

    fn check(&self, q: &PickQuery) -> Result<CheckedPick, String> {
        let pool = || self.ws.lock().unwrap_or_else(|e| e.into_inner());
        let mut ws = pool().pop().unwrap_or_default();
        let result = self.with_scene(q.scene, |scene| {
            self.checker.check(
                &mut ws,
                scene,
                q.world_t_object,
                q.part_box,
                q.object_t_tcp,
                q.jaw_width,
            )
        });
        pool().push(ws);
        match result? {
            Ok(s) => {
                let branch = Branch::from_index(s.branch as u8)
                    .ok_or_else(|| format!("bad branch {}", s.branch))?;
                Ok(CheckedPick {
                    world_t_tcp: q.world_t_object * q.object_t_tcp,
                    motion: Motion {
                        branch,
                        approach: s.approach,
                        grasp: s.grasp,
                        lift: s.lift,
                    },
                })
            }
            Err(e) => Err(e.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_task_and_station_scene_holds_the_cell_obstacles() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/wall.toml");
        let cell = Cell::from_file(&path).unwrap();
        let check = CellPickCheck::new(&cell).unwrap();
        let names = |s: &Scene| {
            s.obstacles()
                .iter()
                .map(|o| o.name.to_string())
                .collect::<Vec<_>>()
        };
        for set in ["plane", "plane+pin", "plane+gripper", "plane+pin+gripper"] {
            let set = SupportSet::from_name(set).unwrap();
            let n = names(check.scene(set));
            assert_eq!(&n[..2], ["wall", "feeder"], "{n:?}");
            assert_eq!(n.iter().any(|n| n == "pin"), set.contains(Support::Pin));
            assert_eq!(
                n.iter().any(|n| n == "mount"),
                set.contains(Support::Gripper)
            );
        }
        let station = check
            .with_scene(
                PickScene::Station {
                    support: Support::Gripper,
                    fixed_jaw_width: Some(0.03),
                },
                names,
            )
            .unwrap();
        assert_eq!(&station[..2], ["wall", "feeder"]);
        assert!(station.iter().any(|n| n == "mount"));
    }

    /// A batch large enough to be shared out over threads gives, in order, the results of the
    /// checks one at a time: feasible ones with the same joints, infeasible ones with the same
    /// reasons.
    #[test]
    fn a_parallel_batch_gives_the_checks_one_by_one() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml");
        let cell = Cell::from_file(&path).unwrap();
        let check = CellPickCheck::new(&cell).unwrap();
        let part_box = Obb {
            pose: Pose::translation(0.0, 0.0, 0.02),
            half: nalgebra::Vector3::new(0.02, 0.02, 0.02),
        };
        // A top-down grasp of a 4 cm cube, over a line of table positions from near the base to
        // out of reach, at a few yaws.
        let object_t_tcp = Pose::from_parts(
            nalgebra::Translation3::new(0.0, 0.0, 0.03),
            nalgebra::UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
        );
        let poses: Vec<Pose> = (0..48)
            .map(|i| {
                let x = 0.15 + 0.02 * i as f64;
                Pose::from_parts(
                    nalgebra::Translation3::new(x, 0.1, 0.0),
                    nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4 * (i % 5) as f64),
                )
            })
            .collect();
        let queries: Vec<PickQuery> = poses
            .iter()
            .enumerate()
            .map(|(i, p)| PickQuery {
                world_t_object: p,
                grasp: GraspId(i as u32),
                object_t_tcp: &object_t_tcp,
                jaw_width: 0.04,
                part_box: &part_box,
                scene: PickScene::Task(SupportSet::from_name("plane+gripper").unwrap()),
            })
            .collect();
        assert!(queries.len() >= PARALLEL_CHECKS_MIN);
        let one_by_one: Vec<_> = queries.iter().map(|q| check.check(q)).collect();
        let batch = check.check_all(&queries);
        assert_eq!(batch, one_by_one);
        let feasible = batch.iter().filter(|r| r.is_ok()).count();
        assert!(
            feasible > 0 && feasible < batch.len(),
            "{feasible} of {}",
            batch.len()
        );
    }
}
