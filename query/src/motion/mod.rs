//! Executable plans: collision-free transit motions between a plan's waypoints, and their timing.
//!
//! A plan's steps give, for each pick and place, the joints at the approach, grasp and lift poses,
//! each checked by the pick check. Between them the robot moves freely: from home to the first
//! approach, from a pick's lift to the place's lift (carrying the part), from a place's approach
//! to the next pick's approach (the hand empty, the part resting at the station), and from the
//! last approach home. [`TransitPlanner::plan`] finds each such *transit*:
//!
//! 1. **Exit lines.** A transit leaves an approach pose back along the tool's approach axis, and a
//!    lift pose straight up, for as long as the gripper touches the resting part's box (or the
//!    carried part's box touches the support's fixtures): the box is a loose model of the part
//!    there, and the pick check (with the grasp stage's mesh check of the open hand along its
//!    approach axis) has already vouched for these lines' first centimetres. On the exit line that
//!    one pair is not tested; everything else is. Steps of 1 cm, at most 20 cm.
//! 2. **The straight joint-space line** between the exit lines' outer ends.
//! 3. Else **vias**: both ends' TCPs moved on along their exit directions by 10, 20 or 30 cm
//!    (back along the tool axis from an approach, up from a lift or home), then raised in world z
//!    by as much (same IK branch), joined by straight lines.
//! 4. Else **RRT-Connect** in joint space within the joint limits (`rrt`), seeded from the
//!    planner's seed and the ends, then shortened by random shortcuts.
//!
//! **Checks.** Every straight segment is walked so that no point of the arm, the gripper or the
//! carried part moves more than `MotionParams::resolution` (5 mm) between two checked
//! configurations (`bound::SweepBound`, from the joint steps and the link lengths), or more than
//! the clearance measured at the configuration a step leaves where that is larger (up to 4 cm:
//! no contact can then occur within the step at all). At each sample:
//! the arm's link capsules and the gripper's boxes against the table and every obstacle of the
//! scene (the cell's, and the station's pin, fixed gripper and mount in their current state), the
//! links against the part, the gripper against the resting part's box, and the carried part's box
//! against the table and every obstacle, with the pick check's clearances (5 mm for links, 1 mm
//! above the table for the gripper and the part). Between samples a point moves at most 5 mm on a
//! smooth path, so it cannot reach the table through a 1 mm clearance unless its path bends
//! within a few millimetres; the tests re-check every trajectory at a finer step with their own
//! point sampling (`tests/transit.rs`).
//!
//! **Timing** (`timing`): every straight joint segment rest to rest, trapezoidal, within the axis
//! speeds and accelerations of the robot's motion file.

pub mod bound;
pub mod rrt;
pub mod timing;
mod transit;

pub use transit::{
    Exit, MotionParams, ToolMoves, TransitEnd, TransitFailure, TransitKind, TransitPath,
    TransitPlanner, TransitRequest,
};

use crate::cell::Cell;
use crate::math::pose_of_rows;
use crate::pick::{Scene, SceneError};
use crate::plan::{Action, Step, Transit};
use crate::shapes::Obb;
use crate::support::{Support, SupportSet};

/// The scene of a transit (the station holds one support at a time, as at the station's pick
/// checks; `docs/architecture.md`):
/// - between two task poses on the grid (or home): the table, the cell's obstacles and every
///   fixture of the support set, the fixed gripper open and empty (the task scene);
/// - with an end at the station: the cell's obstacles and the fixture of each station end's
///   support (both when the two ends use different supports): the pin; the fixed gripper closed at
///   `fixed_closed` (m) while it holds the part, else open, with its mount; the plane, nothing.
pub fn transit_scene(
    cell: &Cell,
    supports: SupportSet,
    station: &[Support],
    fixed_closed: Option<f64>,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::of_cell(cell)?;
    let stands = |s: Support| {
        if station.is_empty() {
            supports.contains(s)
        } else {
            station.contains(&s)
        }
    };
    if stands(Support::Pin) {
        scene.add_support(cell, Support::Pin, None)?;
    }
    if stands(Support::Gripper) {
        let w = fixed_closed.unwrap_or(cell.gripper.stroke_max);
        scene.add_support(cell, Support::Gripper, Some(w))?;
    }
    Ok(scene)
}

/// A motion of a plan that failed: the index of the transit (0: from home), or the step whose
/// straight tool moves failed, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanTransitFailure {
    /// Which transit: 0 leads to step 0; `i` leads to step `i`; `steps.len()` returns home.
    pub index: usize,
    /// The step whose approach or lift line failed (then `index` is that step's too).
    pub step: Option<usize>,
    /// Why.
    pub failure: TransitFailure,
}

/// Everything about the part a plan's transits need besides the steps.
#[derive(Clone, Copy, Debug)]
pub struct PartModel<'a> {
    /// The part's box in the object frame.
    pub part_box: &'a Obb,
    /// For each step at the fixed gripper, its jaw width (a place leaves the part there until the
    /// next pick, which takes it from there).
    pub fixed_widths: &'a [Option<f64>],
}

impl TransitPlanner {
    /// The transits of a plan (steps alternating pick and place): `steps.len() + 1` of them, the
    /// one before step `i` at index `i`, the return home last. Stops at the first that fails.
    pub fn plan_steps(
        &self,
        cell: &Cell,
        supports: SupportSet,
        part: &PartModel<'_>,
        steps: &[Step],
    ) -> Result<Vec<Transit>, PlanTransitFailure> {
        let fail = |index, reason: String| PlanTransitFailure {
            index,
            step: None,
            failure: TransitFailure { reason, checks: 0 },
        };
        let open = |s: &Step| cell.gripper.open_width(s.jaw_width);
        let obj = |s: &Step| pose_of_rows(&s.object_pose);
        let home = cell.robot.home;
        let station_of = |s: Option<&Step>| s.and_then(|s| Support::from_name(&s.support));
        let mut out = Vec::with_capacity(steps.len() + 1);
        for i in 0..=steps.len() {
            let (prev, next) = (i.checked_sub(1).map(|j| &steps[j]), steps.get(i));
            let mut station: Vec<Support> = Vec::new();
            for s in [station_of(prev), station_of(next)].into_iter().flatten() {
                if !station.contains(&s) {
                    station.push(s);
                }
            }
            let resting_box;
            let held_box;
            let (mut held, mut resting, mut fixed_closed) = (None, None, None);
            let (from, to, widths) = match (prev, next) {
                (None, Some(n)) => {
                    resting_box = part.part_box.transformed(&obj(n));
                    resting = Some(&resting_box);
                    (
                        TransitEnd {
                            q: home,
                            exit: Exit::None,
                        },
                        TransitEnd {
                            q: n.approach_joints,
                            exit: Exit::Tool,
                        },
                        [open(n), open(n)],
                    )
                }
                (Some(p), Some(n)) if p.action == Action::Pick => {
                    let tcp_t_object = pose_of_rows(&p.tcp_pose).inverse() * obj(p);
                    held_box = part.part_box.transformed(&tcp_t_object);
                    held = Some(&held_box);
                    (
                        TransitEnd {
                            q: p.lift_joints,
                            exit: Exit::Up,
                        },
                        TransitEnd {
                            q: n.lift_joints,
                            exit: Exit::Up,
                        },
                        [p.jaw_width, p.jaw_width],
                    )
                }
                (Some(p), next) => {
                    resting_box = part.part_box.transformed(&obj(p));
                    resting = Some(&resting_box);
                    fixed_closed = part.fixed_widths.get(i - 1).copied().flatten();
                    let to = match next {
                        Some(n) => TransitEnd {
                            q: n.approach_joints,
                            exit: Exit::Tool,
                        },
                        None => TransitEnd {
                            q: home,
                            exit: Exit::None,
                        },
                    };
                    let w1 = next.map_or(open(p), open);
                    (
                        TransitEnd {
                            q: p.approach_joints,
                            exit: Exit::Tool,
                        },
                        to,
                        [open(p), w1],
                    )
                }
                (None, None) => break,
            };
            let scene_of = |standing: &[Support]| {
                transit_scene(cell, supports, standing, fixed_closed)
                    .map_err(|e| fail(i, e.to_string()))
            };
            // Between two station steps on different supports the station changes support
            // while the part is away: each exit line with its own end's fixture, the middle with
            // neither.
            let swap = station.len() == 2;
            let scene = scene_of(if swap { &station[..1] } else { &station })?;
            let (scene_to, scene_middle) = if swap {
                (
                    Some(scene_of(&station[1..])?),
                    Some(scene_of(&[Support::Plane])?),
                )
            } else {
                (None, None)
            };
            let scene = &scene;
            let scene_to = scene_to.as_ref().unwrap_or(scene);
            let scene_middle = scene_middle.as_ref().unwrap_or(scene);
            let req = TransitRequest {
                from,
                to,
                scene,
                scene_to,
                scene_middle,
                widths,
                held,
                resting,
            };
            // The scenes are decided by the support set, what stands at the station, and the
            // fixed gripper's width.
            let mut scene_key = vec![supports.bits() as u64, station.len() as u64];
            scene_key.extend(station.iter().map(|s| *s as u64));
            scene_key.push(fixed_closed.map_or(u64::MAX, f64::to_bits));
            match self.plan_cached(&req, &scene_key) {
                Ok(path) => out.push(Transit {
                    to_step: next.map(|_| i as u32),
                    kind: path.kind,
                    carrying: held.is_some(),
                    station: station.iter().map(|s| s.name().to_string()).collect(),
                    fixed_jaw_width: (station.contains(&Support::Gripper)
                        || (station.is_empty() && supports.contains(Support::Gripper)))
                    .then(|| fixed_closed.unwrap_or(cell.gripper.stroke_max)),
                    widths,
                    exits: path.exits,
                    waypoints: path.waypoints,
                    linear: path.linear,
                    checks: path.checks,
                }),
                Err(failure) => {
                    return Err(PlanTransitFailure {
                        index: i,
                        step: None,
                        failure,
                    })
                }
            }
            // The straight tool moves of the step the transit led to, in its pick check's scene.
            if let Some(n) = next {
                let support = Support::from_name(&n.support);
                let own: Vec<Support> = support.into_iter().collect();
                let fixed = part.fixed_widths.get(i).copied().flatten();
                let scene = transit_scene(cell, supports, &own, fixed)
                    .map_err(|e| fail(i, e.to_string()))?;
                let obj = obj(n);
                let tcp_t_object = pose_of_rows(&n.tcp_pose).inverse() * obj;
                let moves = ToolMoves {
                    scene: &scene,
                    grasp: n.joints,
                    approach: n.approach_joints,
                    lift: n.lift_joints,
                    open_width: open(n),
                    jaw_width: n.jaw_width,
                    resting: &part.part_box.transformed(&obj),
                    held: &part.part_box.transformed(&tcp_t_object),
                };
                if let Err(failure) = self.check_tool_moves(&moves) {
                    return Err(PlanTransitFailure {
                        index: i,
                        step: Some(i),
                        failure,
                    });
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pick::test_support::cell;

    /// A free move is the straight joint line; the cache answers a repeated request with the
    /// same path, and a changed request is planned again.
    #[test]
    fn a_free_move_is_straight_and_the_cache_gives_the_same_answer() {
        let cell = cell();
        let planner = TransitPlanner::new(&cell).unwrap();
        let scene = Scene::of_cell(&cell).unwrap();
        let home = cell.robot.home;
        let mut turned = home;
        turned[0] += 0.4;
        let w = cell.gripper.stroke_max;
        let req = TransitRequest::free(home, turned, &scene, w);
        let direct = planner.plan(&req).unwrap();
        assert_eq!(direct.kind, TransitKind::Straight);
        assert_eq!(direct.waypoints, vec![home, turned]);
        assert_eq!(direct.linear, vec![false]);
        // The walk checked more than the two ends, and fewer than the fixed 5 mm sampling would.
        let bound = bound::SweepBound::new(&cell, None);
        let fixed = bound.steps(&home, &turned, 0.005) as u32 + 1;
        assert!(
            direct.checks > 2 && direct.checks < fixed,
            "{} of {fixed}",
            direct.checks
        );
        assert_eq!(planner.cache_hits(), 0);
        assert_eq!(planner.plan_cached(&req, &[1]).unwrap(), direct);
        assert_eq!(planner.plan_cached(&req, &[1]).unwrap(), direct);
        assert_eq!(planner.cache_hits(), 1);
        // Another scene key is another request.
        planner.plan_cached(&req, &[2]).unwrap();
        assert_eq!(planner.cache_hits(), 1);
    }
}
