//! The pick checker: IK at the three poses, one branch, collisions, the configuration nearest home.

use super::collision::PartBox;
use super::{
    gripper_part_name, home_distance, Collision, Failure, Infeasible, PickError, PickParams,
    PickPose, PickSolution, Scene,
};
use crate::cell::{Cell, GripperModel, GRIPPER_PARTS};
use crate::kinematics::{
    closest_to, Arm, ChainPoint, IkFailure, IkSolutions, ALL_BRANCHES, MAX_SOLUTIONS,
};
use crate::math::Pose;
use crate::shapes::Obb;
use std::sync::Arc;

/// A link capsule with its chain points resolved.
#[derive(Clone, Debug)]
pub(super) struct Link {
    pub name: Arc<str>,
    pub from: ChainPoint,
    pub to: ChainPoint,
    pub radius: f64,
    pub extend: f64,
    /// Both ends on the J1 axis below the shoulder: the capsule never moves and stands on the
    /// table, so it is not tested against the table.
    pub on_base: bool,
    /// Both ends at the wrist centre or the flange: rigid with the gripper (and a carried part).
    pub on_flange: bool,
}

/// Checks picks in one cell. Immutable after construction, `Send + Sync`: share one between
/// threads, each with its own [`Workspace`].
#[derive(Clone, Debug)]
pub struct PickChecker {
    pub(super) arm: Arm,
    pub(super) gripper: GripperModel,
    pub(super) flange_t_tcp: Pose,
    pub(super) tcp_t_flange: Pose,
    pub(super) links: Vec<Link>,
    home: [f64; 6],
    approach_distance: f64,
    lift_height: f64,
    pub(super) params: PickParams,
    pub(super) gripper_names: [Arc<str>; 5],
    pub(super) table_name: Arc<str>,
    pub(super) part_name: Arc<str>,
}

/// The reusable buffers of [`PickChecker::check`]: IK solution sets of the three poses and the
/// candidate order. About 16 kB; keep one per thread (e.g. rayon's `map_init`).
#[derive(Clone, Debug)]
pub struct Workspace {
    ik: [IkSolutions; 3],
    order: [(f64, u8); MAX_SOLUTIONS],
}

impl Default for Workspace {
    fn default() -> Self {
        Workspace {
            ik: Default::default(),
            order: [(0.0, 0); MAX_SOLUTIONS],
        }
    }
}

const APPROACH: usize = 0;
const GRASP: usize = 1;
const LIFT: usize = 2;

impl PickChecker {
    /// The checker of a cell with the default clearances.
    pub fn new(cell: &Cell) -> Result<PickChecker, PickError> {
        PickChecker::with_params(cell, PickParams::default())
    }

    /// The checker of a cell with the given clearances (each finite and >= 0).
    pub fn with_params(cell: &Cell, params: PickParams) -> Result<PickChecker, PickError> {
        for (name, value) in [
            ("gripper_table_clearance", params.gripper_table_clearance),
            (
                "gripper_obstacle_clearance",
                params.gripper_obstacle_clearance,
            ),
            ("link_clearance", params.link_clearance),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PickError::BadParam { name, value });
            }
        }
        let arm = Arm::from_model(&cell.robot)?;
        let point = |link: &str, name: &str| {
            ChainPoint::from_name(name).ok_or_else(|| PickError::UnknownPoint {
                link: link.into(),
                point: name.into(),
            })
        };
        let mut links = Vec::with_capacity(cell.robot.links.len());
        for l in &cell.robot.links {
            let (from, to) = (point(&l.name, &l.from)?, point(&l.name, &l.to)?);
            let is = |set: &[ChainPoint]| set.contains(&from) && set.contains(&to);
            links.push(Link {
                name: Arc::from(l.name.as_str()),
                from,
                to,
                radius: l.radius,
                extend: l.extend,
                on_base: is(&[ChainPoint::Base, ChainPoint::ShoulderBase]),
                on_flange: is(&[ChainPoint::Wrist, ChainPoint::Flange]),
            });
        }
        let flange_t_tcp = cell.gripper.flange_t_tcp();
        Ok(PickChecker {
            arm,
            gripper: cell.gripper.clone(),
            flange_t_tcp,
            tcp_t_flange: flange_t_tcp.inverse(),
            links,
            home: cell.robot.home,
            approach_distance: cell.approach_distance,
            lift_height: cell.lift_height,
            params,
            gripper_names: GRIPPER_PARTS.map(|p| Arc::from(gripper_part_name(p))),
            table_name: Arc::from("table"),
            part_name: Arc::from("part"),
        })
    }

    /// The arm (FK, IK, limits).
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// The clearances in use.
    pub fn params(&self) -> &PickParams {
        &self.params
    }

    /// The home configuration, rad.
    pub fn home(&self) -> &[f64; 6] {
        &self.home
    }

    /// The TCP poses (approach, grasp, lift) of a pick, world frame.
    pub fn tcp_poses(&self, world_t_object: &Pose, object_t_tcp: &Pose) -> [Pose; 3] {
        let grasp = world_t_object * object_t_tcp;
        let approach = grasp * Pose::translation(0.0, 0.0, -self.approach_distance);
        let lift = Pose::translation(0.0, 0.0, self.lift_height) * grasp;
        [approach, grasp, lift]
    }

    /// Whether the arm can pick the part at `world_t_object` with the grasp `object_t_tcp` (jaw
    /// width `jaw_width`, m) in `scene`; `part_box` is the part's collision box in the object
    /// frame.
    ///
    /// Behaviour: IK at grasp, approach and lift (cheap rejection first: the first pose without
    /// any in-limit solution fails the pick), then for the grasp solutions in order of
    /// [`home_distance`] to home: the same-branch approach and lift solutions nearest it, and the
    /// collision tests of the module documentation at approach, grasp and lift (in that order).
    /// The first feasible candidate is the answer. When none is, the failure of the candidate
    /// nearest home is returned.
    ///
    /// Performance: no heap allocation; three IK solves and collision tests for at most one
    /// candidate per branch (see `benches/` for figures).
    pub fn check(
        &self,
        ws: &mut Workspace,
        scene: &Scene,
        world_t_object: &Pose,
        part_box: &Obb,
        object_t_tcp: &Pose,
        jaw_width: f64,
    ) -> Result<PickSolution, Infeasible> {
        let fail = |pose, failure| Infeasible { pose, failure };
        let g = &self.gripper;
        if !(jaw_width.is_finite() && jaw_width >= g.stroke_min && jaw_width <= g.stroke_max) {
            return Err(fail(PickPose::Grasp, Failure::JawWidth));
        }
        let box_finite = part_box
            .half
            .iter()
            .chain(part_box.pose.translation.vector.iter())
            .all(|v| v.is_finite())
            && part_box.pose.rotation.coords.iter().all(|v| v.is_finite());
        if !box_finite {
            return Err(fail(PickPose::Grasp, Failure::NonFinitePose));
        }
        // The part against the cell's obstacles, at rest (approach, grasp) and carried (lift):
        // independent of the arm, so tested once, before IK.
        let part_rest = part_box.transformed(world_t_object);
        let part_lift =
            part_box.transformed(&(Pose::translation(0.0, 0.0, self.lift_height) * world_t_object));
        for (pose, b) in [(PickPose::Grasp, &part_rest), (PickPose::Lift, &part_lift)] {
            if let Some(o) = scene
                .obstacles
                .iter()
                .find(|o| o.blocks_part && o.shape.hits_obb(b, 0.0))
            {
                return Err(fail(
                    pose,
                    Failure::Collision(Collision {
                        part: self.part_name.clone(),
                        obstacle: o.name.clone(),
                    }),
                ));
            }
        }
        let tcp = self.tcp_poses(world_t_object, object_t_tcp);
        // Approach and lift are solved in the grasp pose's branches only: a candidate needs all
        // three in one branch. When that leaves nothing, the pose is solved again in every branch
        // so that the failure names the pose and its reason as a full solve does.
        let mut branches = ALL_BRANCHES;
        for (i, pose) in [
            (GRASP, PickPose::Grasp),
            (APPROACH, PickPose::Approach),
            (LIFT, PickPose::Lift),
        ] {
            let flange = tcp[i] * self.tcp_t_flange;
            self.arm.ik_into_branches(&flange, branches, &mut ws.ik[i]);
            if ws.ik[i].is_empty() && branches != ALL_BRANCHES {
                self.arm.ik_into(&flange, &mut ws.ik[i]);
            }
            if i == GRASP {
                branches = ws.ik[GRASP]
                    .iter()
                    .fold(0, |m, s| m | 1 << s.branch.index());
            }
            if ws.ik[i].is_empty() {
                let failure = match ws.ik[i].failure() {
                    Some(IkFailure::NonFinitePose) => Failure::NonFinitePose,
                    Some(IkFailure::JointLimits { .. }) => Failure::JointLimits,
                    Some(IkFailure::OutOfReach { .. }) | None => Failure::Unreachable,
                };
                return Err(fail(pose, failure));
            }
        }
        let n = ws.ik[GRASP].len();
        for (k, s) in ws.ik[GRASP].iter().enumerate() {
            ws.order[k] = (home_distance(&s.joints, &self.home), k as u8);
        }
        ws.order[..n].sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let open = g.boxes(g.open_width(jaw_width));
        let closed = g.boxes(jaw_width);
        let mut failed = [false; 8];
        let mut first: Option<Infeasible> = None;
        for &(_, k) in &ws.order[..n] {
            let s = &ws.ik[GRASP].as_slice()[k as usize];
            let b = s.branch.index() as usize;
            if failed[b] {
                continue;
            }
            let approach = closest_to(ws.ik[APPROACH].in_branch(s.branch), &s.joints);
            let lift = closest_to(ws.ik[LIFT].in_branch(s.branch), &s.joints);
            let verdict = match (approach, lift) {
                (None, _) => Err(fail(PickPose::Approach, Failure::NoCommonBranch)),
                (_, None) => Err(fail(PickPose::Lift, Failure::NoCommonBranch)),
                (Some(a), Some(l)) => {
                    let poses = [
                        (
                            PickPose::Approach,
                            &a.joints,
                            &tcp[APPROACH],
                            &open,
                            PartBox::Resting(&part_rest),
                        ),
                        (
                            PickPose::Grasp,
                            &s.joints,
                            &tcp[GRASP],
                            &closed,
                            PartBox::Resting(&part_rest),
                        ),
                        (
                            PickPose::Lift,
                            &l.joints,
                            &tcp[LIFT],
                            &closed,
                            PartBox::Carried(&part_lift),
                        ),
                    ];
                    let hit = poses.into_iter().find_map(|(pose, q, t, boxes, part)| {
                        self.collision_at_tcp(scene, q, t, boxes, part)
                            .map(|c| fail(pose, Failure::Collision(c)))
                    });
                    match hit {
                        Some(e) => Err(e),
                        None => Ok(PickSolution {
                            branch: b as u32,
                            approach: a.joints,
                            grasp: s.joints,
                            lift: l.joints,
                        }),
                    }
                }
            };
            match verdict {
                Ok(solution) => return Ok(solution),
                Err(e) => {
                    // Every copy of a branch has the same geometry and the same branch sets.
                    failed[b] = true;
                    first.get_or_insert(e);
                }
            }
        }
        Err(first.unwrap_or(fail(PickPose::Grasp, Failure::Unreachable)))
    }
}
