//! The independent plan checker (feature `check`): the one re-check of found plans that the
//! experiment runs on every plan and that the query, C ABI, CLI and end-to-end tests run on theirs.
//! It shares with the planner only the cell model, forward kinematics and the collision
//! primitives: it reads the database with its own SQL (`db.rs`), rebuilds every pose from the
//! tables, the task and the cell, builds the fixtures' and obstacles' boxes with its own code
//! (`geometry.rs`), and calls neither the planner's pick checks nor its pose composition. It checks:
//!
//! - the plan says it was found and is the task's (object, support set, k); its steps alternate
//!   pick, place, with the same grasp for a pick and the place after it; `regrasps` is the number
//!   of intermediate placements; the first pick is at the start, the last place at the goal, the
//!   others at station nodes of the graph of k whose support is in the set; a part placed at a
//!   node is picked there again from the same pose;
//! - each step's grasp exists and is in the k set, its jaw width is the grasp's, its `object_pose`
//!   is the task pose (start, table goal: a plane placement at its table pose), the free goal pose
//!   or the node's pose at the station, and its `tcp_pose` is `object_pose * grasp` (or that
//!   grasp's half turn, the same grasp of a symmetric gripper);
//! - at a free goal (a pose off the table): the place step names no placement and no node, and
//!   the part's box (the `objects` row's) at the goal reaches at most
//!   [`FREE_GOAL_TABLE_SLACK`](crate::planner::FREE_GOAL_TABLE_SLACK) below the table top and
//!   clears the cell's obstacles and the station fixtures of the set (the capsule covering the
//!   pin, the fixed gripper open and its mount);
//! - forward kinematics of the three joint vectors gives the approach, grasp and lift TCP poses,
//!   the joints are within the limits on one IK branch, and the arm's links and the gripper clear
//!   the table, the cell's obstacles (at every step) and the station fixtures in play (at the
//!   start and goal every fixture of the set, the fixed gripper open; at a node, that node's own
//!   support, the fixed gripper closed on the part at its placement's jaw width). The part itself
//!   is checked only at a free goal, by its box: elsewhere it rests where the pipeline placed it.
//!
//! At a station node only that node's support stands at the station, as in the reach stage: the
//! station is one spot shared by the three support types, used one at a time. The transits
//! between steps are not checked here (`tests/transit.rs` re-checks them at a finer step).
//!
//! ```no_run
//! use regrasp_query::check::PlanChecker;
//! use regrasp_query::planner::{PlanRequest, Planner};
//! # fn run(req: &PlanRequest) -> Result<(), Box<dyn std::error::Error>> {
//! let db = std::path::Path::new("data/regrasp.sqlite");
//! let mut planner = Planner::open(db, "assets/cells/default.toml".as_ref())?;
//! let checker = PlanChecker::open(db, planner.cell())?;
//! let plan = planner.plan(req)?;
//! if plan.found {
//!     checker.check(req, &plan)?;
//! }
//! # Ok(())
//! # }
//! ```

mod db;
mod geometry;
#[cfg(test)]
mod tests;

pub use geometry::TOLERANCE;

use crate::cell::Cell;
use crate::math::{pose_xyz_yaw, Pose, Vector3};
use crate::plan::{Action, Plan, Step};
use crate::planner::{PlanRequest, TablePose};
use crate::support::{Support, SupportSet};
use db::CheckObject;
use geometry::{agree, pose_of, Fixture, Geometry};
use rusqlite::{Connection, OpenFlags};
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The checker could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The database cannot be opened.
    #[error("{path}: {message}")]
    Open {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// The robot cannot be modelled.
    #[error(transparent)]
    Kinematics(#[from] crate::kinematics::KinematicsError),
}

/// Where a checked plan must end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal {
    /// Resting at a table pose.
    Table(TablePose),
    /// At a free pose off the table (`world_T_object`), where the part's box must keep clear of
    /// the table, the obstacles and the station fixtures of the set.
    Free(Pose),
}

/// The task a plan must answer, as the checker takes it: a [`PlanRequest`], or a task whose goal
/// may be a free pose (`Planner::plan_task`; its start as the plan was asked for, or as the
/// caller knows a measured start snapped).
#[derive(Clone, Debug, PartialEq)]
pub struct CheckTask {
    /// The object's name.
    pub object: String,
    /// The supports the station offers.
    pub supports: SupportSet,
    /// The grasp set: 0 for every grasp, else the k cluster representatives.
    pub k: u32,
    /// Where the part rests at the start.
    pub start: TablePose,
    /// Where it must be in the end.
    pub goal: Goal,
}

impl From<&PlanRequest> for CheckTask {
    fn from(r: &PlanRequest) -> CheckTask {
        CheckTask {
            object: r.object.clone(),
            supports: r.supports,
            k: r.k,
            start: r.start,
            goal: Goal::Table(r.goal),
        }
    }
}

/// The checker of one database and cell (one per thread: it holds a SQLite connection). It reads
/// each object's rows once, and each k's sets once, on first use.
pub struct PlanChecker {
    db: Connection,
    geometry: Geometry,
    objects: RefCell<HashMap<String, CheckObject>>,
}

impl PlanChecker {
    /// Opens the database read-only.
    pub fn open(db_path: &Path, cell: &Cell) -> Result<PlanChecker, CheckError> {
        let open = |e: rusqlite::Error| CheckError::Open {
            path: db_path.to_path_buf(),
            message: e.to_string(),
        };
        if !db_path.is_file() {
            return Err(CheckError::Open {
                path: db_path.to_path_buf(),
                message: "no such file".into(),
            });
        }
        let db = Connection::open_with_flags(
            db_path,
            OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )
        .map_err(open)?;
        Ok(PlanChecker {
            db,
            geometry: Geometry::new(cell)?,
            objects: RefCell::new(HashMap::new()),
        })
    }

    /// Checks a found plan against its request; `Err` says the first defect, naming the step.
    pub fn check(&self, req: &PlanRequest, plan: &Plan) -> Result<(), String> {
        self.check_task(&CheckTask::from(req), plan)
    }

    /// Checks a plan in its JSON form (the CLI's output, the C ABI's): it must read as a plan,
    /// then as [`check_task`](Self::check_task).
    pub fn check_json(&self, task: &CheckTask, json: &serde_json::Value) -> Result<(), String> {
        let plan: Plan =
            serde_json::from_value(json.clone()).map_err(|e| format!("plan JSON: {e}"))?;
        self.check_task(task, &plan)
    }

    /// Checks a found plan against the task it answers; `Err` says the first defect, naming the
    /// step.
    pub fn check_task(&self, task: &CheckTask, plan: &Plan) -> Result<(), String> {
        if !plan.found {
            return Err("the plan says it was not found".into());
        }
        if plan.object != task.object || plan.supports != task.supports.name() || plan.k != task.k {
            return Err(format!(
                "plan for {} / {} / k = {}, request for {} / {} / k = {}",
                plan.object,
                plan.supports,
                plan.k,
                task.object,
                task.supports.name(),
                task.k
            ));
        }
        let sql = |e: rusqlite::Error| format!("database: {e}");
        let mut objects = self.objects.borrow_mut();
        if !objects.contains_key(&task.object) {
            let o = CheckObject::load(&self.db, &task.object).map_err(sql)?;
            objects.insert(task.object.clone(), o);
        }
        let object = objects.get_mut(&task.object).expect("inserted above");
        object.k_sets(&self.db, task.k).map_err(sql)?;
        let object = &*object;
        let steps = &plan.steps;
        if steps.is_empty() || !steps.len().is_multiple_of(2) {
            return Err(format!(
                "{} steps: a plan is pairs of pick and place",
                steps.len()
            ));
        }
        if plan.regrasps != Some(steps.len() as u32 / 2 - 1) {
            return Err(format!(
                "regrasps {:?} with {} steps",
                plan.regrasps,
                steps.len()
            ));
        }
        for (i, s) in steps.iter().enumerate() {
            structure(steps, i)
                .and_then(|_| self.step(object, task, steps, i))
                .map_err(|e| format!("step {i} ({:?} at {}): {e}", s.action, s.support))?;
        }
        Ok(())
    }

    /// The checks of step `i`.
    fn step(
        &self,
        object: &CheckObject,
        task: &CheckTask,
        steps: &[Step],
        i: usize,
    ) -> Result<(), String> {
        let s = &steps[i];
        let (k_grasps, _) = &object.ks[&task.k];
        let &(object_t_tcp, jaw) = object
            .grasps
            .get(s.grasp as usize)
            .ok_or_else(|| format!("grasp {} does not exist", s.grasp))?;
        if !k_grasps.contains(&s.grasp) {
            return Err(format!(
                "grasp {} is not in the grasp set of k = {}",
                s.grasp, task.k
            ));
        }
        if (s.jaw_width - jaw).abs() > 1e-12 {
            return Err(format!(
                "jaw width {} m, grasp {} has {jaw} m",
                s.jaw_width, s.grasp
            ));
        }
        let last = i + 1 == steps.len();
        let (world_t_object, fixtures) = match (i, last, &task.goal) {
            (0, _, _) => self.table_end(object, task.supports, s, "start", &task.start)?,
            (_, true, Goal::Table(goal)) => {
                self.table_end(object, task.supports, s, "goal", goal)?
            }
            (_, true, Goal::Free(goal)) => self.free_goal(object, task.supports, s, goal)?,
            _ => self.station(object, task, s)?,
        };
        let object_pose = pose_of(&s.object_pose)?;
        agree(
            &object_pose,
            &world_t_object,
            "object_pose vs the pose rebuilt from the task and the tables",
        )?;
        let tcp = pose_of(&s.tcp_pose)?;
        let direct = world_t_object * object_t_tcp;
        let half_turn = Pose::rotation(Vector3::z() * std::f64::consts::PI);
        if agree(&tcp, &direct, "").is_err() {
            agree(
                &tcp,
                &(direct * half_turn),
                "tcp_pose vs object_pose * grasp",
            )?;
        }
        self.geometry.kinematics(s, &tcp)?;
        self.geometry.collisions(s, &tcp, &fixtures)
    }

    /// A step at the task's start or table goal: the part at the plane placement's table pose,
    /// every fixture of the set standing.
    fn table_end(
        &self,
        object: &CheckObject,
        supports: SupportSet,
        s: &Step,
        name: &str,
        pose: &TablePose,
    ) -> Result<(Pose, Vec<Fixture>), String> {
        if s.support != name || s.placement != Some(pose.placement.0) || s.node.is_some() {
            return Err(format!(
                "expected at the {name} placement {}, got {} placement {:?} node {:?}",
                pose.placement.0, s.support, s.placement, s.node
            ));
        }
        let p = object
            .placements
            .get(pose.placement.0 as usize)
            .ok_or("no such placement")?;
        if p.support != Support::Plane {
            return Err(format!("the {name} placement is a {} placement", p.support));
        }
        Ok((
            pose_xyz_yaw(pose.x, pose.y, 0.0, pose.yaw) * p.support_t_object,
            task_fixtures(supports, self.geometry.cell()),
        ))
    }

    /// The place at a free goal: no placement, no node, the part's box clear; every fixture of
    /// the set standing.
    fn free_goal(
        &self,
        object: &CheckObject,
        supports: SupportSet,
        s: &Step,
        goal: &Pose,
    ) -> Result<(Pose, Vec<Fixture>), String> {
        if s.support != "goal" || s.placement.is_some() || s.node.is_some() {
            return Err(format!(
                "expected at the free goal, got {} placement {:?} node {:?}",
                s.support, s.placement, s.node
            ));
        }
        let fixtures = task_fixtures(supports, self.geometry.cell());
        self.geometry
            .part_clearance(&object.part_box.transformed(goal), &fixtures)
            .map_err(|e| format!("free goal: {e}"))?;
        Ok((*goal, fixtures))
    }

    /// A step at a station node of the graph of k: the node's pose at the station, that node's
    /// support standing.
    fn station(
        &self,
        object: &CheckObject,
        task: &CheckTask,
        s: &Step,
    ) -> Result<(Pose, Vec<Fixture>), String> {
        let (_, k_nodes) = &object.ks[&task.k];
        let n = s.node.ok_or("a station step without a node")?.0;
        let node = object
            .nodes
            .get(&n)
            .ok_or_else(|| format!("node {n} does not exist"))?;
        if !k_nodes.contains(&n) {
            return Err(format!("node {n} is not in the graph of k = {}", task.k));
        }
        let p = object
            .placements
            .get(node.placement as usize)
            .ok_or("the node's placement does not exist")?;
        if !task.supports.contains(node.support)
            || p.support != node.support
            || s.support != node.support.name()
            || s.placement != Some(node.placement)
        {
            return Err(format!(
                "node {n} is {} placement {} (set {}), the step says {} placement {:?}",
                node.support,
                node.placement,
                task.supports.name(),
                s.support,
                s.placement
            ));
        }
        let station = self.geometry.cell().station.world_t_station();
        let fixtures = match node.support {
            Support::Plane => vec![],
            Support::Pin => vec![Fixture::Pin],
            Support::Gripper => vec![Fixture::FixedGripper(
                p.fixed_jaw
                    .ok_or("a gripper placement without a fixed grasp")?,
            )],
        };
        Ok((
            station * pose_xyz_yaw(0.0, 0.0, 0.0, node.yaw) * p.support_t_object,
            fixtures,
        ))
    }
}

/// The fixtures standing in the cell while the arm works at the task position: every station
/// fixture of the set, the fixed gripper open.
fn task_fixtures(supports: SupportSet, cell: &Cell) -> Vec<Fixture> {
    let mut v = Vec::new();
    if supports.contains(Support::Pin) {
        v.push(Fixture::Pin);
    }
    if supports.contains(Support::Gripper) {
        v.push(Fixture::FixedGripper(cell.gripper.stroke_max));
    }
    v
}

/// Alternation, grasp continuity and node continuity of step `i`.
fn structure(steps: &[Step], i: usize) -> Result<(), String> {
    let s = &steps[i];
    let want = if i.is_multiple_of(2) {
        Action::Pick
    } else {
        Action::Place
    };
    if s.action != want {
        return Err(format!("{:?} where a {want:?} belongs", s.action));
    }
    if i % 2 == 1 && s.grasp != steps[i - 1].grasp {
        return Err(format!(
            "placed with grasp {}, picked with grasp {}",
            s.grasp,
            steps[i - 1].grasp
        ));
    }
    if i.is_multiple_of(2) && i > 0 {
        let before = &steps[i - 1];
        if s.node.is_none() || s.node != before.node {
            return Err(format!(
                "picked at node {:?} after placing at node {:?}",
                s.node, before.node
            ));
        }
        agree(
            &pose_of(&s.object_pose)?,
            &pose_of(&before.object_pose)?,
            "the part moved between the place and this pick",
        )?;
    }
    Ok(())
}
