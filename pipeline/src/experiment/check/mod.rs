//! An independent plan checker: every found plan of the experiment is re-checked by this code,
//! which shares with the planner only the cell model, forward kinematics and the collision
//! primitives. It reads the database with its own SQL, rebuilds every pose from the tables, the
//! task and the cell, and checks:
//!
//! - the plan is the request's (object, support set, k) and its steps alternate pick, place, with
//!   the same grasp for a pick and the place after it; `regrasps` is the number of intermediate
//!   placements; the first pick is at the start, the last place at the goal, the others at station
//!   nodes of the graph of k whose support is in the set; a part placed at a node is picked there
//!   again from the same pose;
//! - each step's grasp is in the k set, its jaw width is the grasp's, its `object_pose` is the
//!   task pose (start, goal) or the node's pose at the station, and its `tcp_pose` is
//!   `object_pose * grasp` (or that grasp's half turn, the same grasp of a symmetric gripper);
//! - forward kinematics of the three joint vectors gives the approach, grasp and lift TCP poses,
//!   the joints are within the limits on one IK branch, and the arm's links and the gripper clear
//!   the table, the cell's obstacles (at every step) and the station fixtures in play (at the
//!   start and goal every fixture of the set, the fixed gripper open; at a node, that node's own
//!   support, the fixed gripper closed on the part at its placement's jaw width). The part itself
//!   is not checked: the database holds no part geometry.
//!
//! At a station node only that node's support stands at the station, as in the reach stage: the
//! station is one spot shared by the three support types, used one at a time.

mod db;
mod geometry;

pub use geometry::{agree, pose_of, Fixture, Geometry, TOLERANCE};

use db::CheckObject;
use regrasp_query::cell::Cell;
use regrasp_query::math::{pose_xyz_yaw, Pose, Vector3};
use regrasp_query::plan::{Action, Plan, Step};
use regrasp_query::planner::PlanRequest;
use regrasp_query::support::{Support, SupportSet};
use rusqlite::{Connection, OpenFlags};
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
    Kinematics(#[from] regrasp_query::kinematics::KinematicsError),
}

/// The checker of one database and cell (one per thread: it holds a SQLite connection).
pub struct PlanChecker {
    db: Connection,
    geometry: Geometry,
    objects: HashMap<String, CheckObject>,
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
            objects: HashMap::new(),
        })
    }

    /// Checks a found plan against its request; `Err` says the first defect, naming the step.
    pub fn check(&mut self, req: &PlanRequest, plan: &Plan) -> Result<(), String> {
        if !plan.found {
            return Err("the plan says it was not found".into());
        }
        if plan.object != req.object || plan.supports != req.supports.name() || plan.k != req.k {
            return Err(format!(
                "plan for {} / {} / k = {}, request for {} / {} / k = {}",
                plan.object,
                plan.supports,
                plan.k,
                req.object,
                req.supports.name(),
                req.k
            ));
        }
        let sql = |e: rusqlite::Error| format!("database: {e}");
        if !self.objects.contains_key(&req.object) {
            let o = CheckObject::load(&self.db, &req.object).map_err(sql)?;
            self.objects.insert(req.object.clone(), o);
        }
        let object = self.objects.get_mut(&req.object).expect("inserted above");
        object.k_sets(&self.db, req.k).map_err(sql)?;
        let object = &self.objects[&req.object];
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
                .and_then(|_| self.step(object, req, steps, i))
                .map_err(|e| format!("step {i} ({:?} at {}): {e}", s.action, s.support))?;
        }
        Ok(())
    }

    /// The checks of step `i`.
    fn step(
        &self,
        object: &CheckObject,
        req: &PlanRequest,
        steps: &[Step],
        i: usize,
    ) -> Result<(), String> {
        let s = &steps[i];
        let (k_grasps, k_nodes) = &object.ks[&req.k];
        let &(object_t_tcp, jaw) = object
            .grasps
            .get(s.grasp as usize)
            .ok_or_else(|| format!("grasp {} does not exist", s.grasp))?;
        if !k_grasps.contains(&s.grasp) {
            return Err(format!(
                "grasp {} is not in the grasp set of k = {}",
                s.grasp, req.k
            ));
        }
        if (s.jaw_width - jaw).abs() > 1e-12 {
            return Err(format!(
                "jaw width {} m, grasp {} has {jaw} m",
                s.jaw_width, s.grasp
            ));
        }
        let last = i + 1 == steps.len();
        let (world_t_object, fixtures) = if i == 0 || last {
            let (name, pose) = if i == 0 {
                ("start", &req.start)
            } else {
                ("goal", &req.goal)
            };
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
            (
                pose_xyz_yaw(pose.x, pose.y, 0.0, pose.yaw) * p.support_t_object,
                task_fixtures(req.supports, self.geometry.cell()),
            )
        } else {
            let n = s.node.ok_or("a station step without a node")?.0;
            let node = object
                .nodes
                .get(&n)
                .ok_or_else(|| format!("node {n} does not exist"))?;
            if !k_nodes.contains(&n) {
                return Err(format!("node {n} is not in the graph of k = {}", req.k));
            }
            let p = object
                .placements
                .get(node.placement as usize)
                .ok_or("the node's placement does not exist")?;
            if !req.supports.contains(node.support)
                || p.support != node.support
                || s.support != node.support.name()
                || s.placement != Some(node.placement)
            {
                return Err(format!(
                    "node {n} is {} placement {} (set {}), the step says {} placement {:?}",
                    node.support,
                    node.placement,
                    req.supports.name(),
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
            (
                station * pose_xyz_yaw(0.0, 0.0, 0.0, node.yaw) * p.support_t_object,
                fixtures,
            )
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
