//! Validating a found path step by step, and turning it into plan steps.
//!
//! At the start and goal the chosen grasp gets its pick check (lazily, once per query). At a
//! station node the pick check runs again against that support's scene (the database keeps
//! which grasps are feasible there and on which IK branch, not the joints): it must succeed on
//! the stored branch, and its joints must put the TCP at the grasp, approach and lift poses of
//! this cell by forward kinematics, or the option is ruled out (a database built for another
//! cell fails here rather than giving a wrong plan).

use super::checker::{PickCheck, PickQuery, PickScene};
use super::ends::{End, Status};
use super::search::{Path, Removed, Vertex};
use crate::cell::Cell;
use crate::ids::GraspId;
use crate::kinematics::Arm;
use crate::math::Pose;
use crate::plan::{Action, Step, Timing};
use crate::store::{Graph, Motion, ObjectData};
use crate::support::SupportSet;

/// Position tolerance of the FK re-derivation, m, and its rotation tolerance, rad.
const FK_TOLERANCE: f64 = 1e-6;

/// What validation needs, borrowed from the planner for one query.
pub struct Ctx<'a, C: PickCheck> {
    pub cell: &'a Cell,
    pub arm: &'a Arm,
    pub checker: &'a C,
    pub object: &'a ObjectData,
    pub graph: &'a Graph,
    pub supports: SupportSet,
    pub world_t_station: Pose,
    /// Check every candidate of both ends at once where the ends are otherwise settled (the
    /// planner before settled ends; `Planner::eager_end_checks`).
    pub eager_ends: bool,
}

impl<C: PickCheck> Ctx<'_, C> {
    /// Runs the pick check of a start or goal candidate if it has not run yet; whether it is
    /// feasible.
    pub fn ensure_checked(&self, end: &mut End, slot: usize, timing: &mut Timing) -> bool {
        self.check_slots(end, &[slot], timing);
        end.alive(slot)
    }

    /// Runs the pick checks of the candidates in `slots` that have not run yet, as one batch
    /// (`PickCheck::check_all`: the cell's check shares a large batch out over threads).
    pub fn check_slots(&self, end: &mut End, slots: &[usize], timing: &mut Timing) {
        let todo: Vec<usize> = slots
            .iter()
            .copied()
            .filter(|&s| matches!(end.status[s], Status::Unchecked))
            .collect();
        if todo.is_empty() {
            return;
        }
        let queries: Vec<PickQuery> = todo
            .iter()
            .map(|&slot| {
                let g = end.candidates[slot];
                let grasp = &self.object.grasps[g.0 as usize];
                PickQuery {
                    world_t_object: &end.world_t_object,
                    grasp: g,
                    object_t_tcp: &grasp.object_t_tcp,
                    jaw_width: grasp.jaw_width,
                    part_box: &self.object.part_box,
                    scene: PickScene::Task(self.supports),
                }
            })
            .collect();
        let results = self.checker.check_all(&queries);
        drop(queries);
        timing.lazy_checks += todo.len() as u32;
        for (slot, r) in todo.into_iter().zip(results) {
            end.status[slot] = match r {
                Ok(s) => Status::Feasible(s),
                Err(reason) => Status::Infeasible(reason),
            };
        }
    }

    /// The world pose of a station node's part.
    pub fn station_object(&self, node: u32) -> Pose {
        self.world_t_station * self.graph.nodes[node as usize].station_t_object
    }

    /// The station option of a grasp at a node with its TCP pose: the pick check redone at the
    /// node's support, on the branch the reach stage stored, and its joints re-derived by FK.
    pub fn station_option(&self, node: u32, g: GraspId) -> Option<(Pose, Motion)> {
        let n = &self.graph.nodes[node as usize];
        let opt = n.options.binary_search_by_key(&g, |o| o.grasp).ok()?;
        let stored_branch = n.options[opt].branch;
        let grasp = &self.object.grasps[g.0 as usize];
        let placement = &self.object.placements[n.placement.0 as usize];
        let fixed_jaw_width = placement
            .fixed_grasp
            .map(|f| self.object.grasps[f.0 as usize].jaw_width);
        let w_obj = self.station_object(node);
        let query = PickQuery {
            world_t_object: &w_obj,
            grasp: g,
            object_t_tcp: &grasp.object_t_tcp,
            jaw_width: grasp.jaw_width,
            part_box: &self.object.part_box,
            scene: PickScene::Station {
                support: n.support,
                fixed_jaw_width,
            },
        };
        let m = self.checker.check(&query).ok()?.motion;
        if m.branch != stored_branch {
            return None;
        }
        let flange_t_tcp = self.cell.gripper.flange_t_tcp();
        let fk = |q: &[f64; 6]| self.arm.fk(q) * flange_t_tcp;
        let limits = self.arm.limits();
        if ![m.approach, m.grasp, m.lift]
            .iter()
            .all(|q| limits.contains(q))
        {
            return None;
        }
        let tcp = w_obj * grasp.object_t_tcp;
        let approach = tcp * Pose::translation(0.0, 0.0, -self.cell.approach_distance);
        let lift = Pose::translation(0.0, 0.0, self.cell.lift_height) * tcp;
        (close(&tcp, &fk(&m.grasp))
            && close(&approach, &fk(&m.approach))
            && close(&lift, &fk(&m.lift)))
        .then_some((tcp, m))
    }

    /// Validates every hop of a path. On success returns the plan steps; on failure rules out
    /// every failing option (a start or goal candidate, or a station option) and returns `None`.
    pub fn validate(
        &self,
        path: &Path,
        start: &mut End,
        goal: &mut End,
        removed: &mut Removed,
        timing: &mut Timing,
    ) -> Option<Vec<Step>> {
        let mut steps = Vec::with_capacity(path.hops.len() * 2);
        let mut ok = true;
        for hop in &path.hops {
            for (vertex, action) in [(hop.from, Action::Pick), (hop.to, Action::Place)] {
                match self.step(vertex, action, hop.grasp, start, goal, timing) {
                    Some(s) => steps.push(s),
                    None => {
                        ok = false;
                        if let Vertex::Station(n) = vertex {
                            if removed.insert((n, hop.grasp)) {
                                timing.rejected_station_options += 1;
                            }
                        }
                    }
                }
            }
        }
        ok.then_some(steps)
    }

    /// One step at a vertex with a grasp, or `None` when the grasp is infeasible there.
    fn step(
        &self,
        vertex: Vertex,
        action: Action,
        g: GraspId,
        start: &mut End,
        goal: &mut End,
        timing: &mut Timing,
    ) -> Option<Step> {
        let (support, placement, node, object_pose, tcp, motion) = match vertex {
            Vertex::Start | Vertex::Goal => {
                let (end, name) = if vertex == Vertex::Start {
                    (start, "start")
                } else {
                    (goal, "goal")
                };
                let slot = end.slot(g)?;
                if !self.ensure_checked(end, slot, timing) {
                    return None;
                }
                let Status::Feasible(s) = &end.status[slot] else {
                    return None;
                };
                (
                    name.to_string(),
                    end.placement.map(|p| p.0),
                    None,
                    end.world_t_object,
                    s.world_t_tcp,
                    s.motion,
                )
            }
            Vertex::Station(n) => {
                let (tcp, motion) = self.station_option(n, g)?;
                let node = &self.graph.nodes[n as usize];
                (
                    node.support.name().to_string(),
                    Some(node.placement.0),
                    Some(node.id),
                    self.station_object(n),
                    tcp,
                    motion,
                )
            }
        };
        Some(Step {
            action,
            support,
            placement,
            node,
            grasp: g.0,
            object_pose: Step::rows(&object_pose),
            tcp_pose: Step::rows(&tcp),
            jaw_width: self.object.grasps[g.0 as usize].jaw_width,
            joints: motion.grasp,
            approach_joints: motion.approach,
            lift_joints: motion.lift,
            branch: motion.branch.index(),
            duration_s: None,
        })
    }
}

/// Whether two poses agree within `FK_TOLERANCE` in position and rotation.
fn close(a: &Pose, b: &Pose) -> bool {
    (a.translation.vector - b.translation.vector).norm() <= FK_TOLERANCE
        && a.rotation.angle_to(&b.rotation) <= FK_TOLERANCE
}
