//! The discussion: the paper's claims tested against the measured numbers (`claims`), then
//! hand-written explanations into which the binary puts the measured figures.

use super::super::study::{gripper_set, Study};
use super::claims::{claims, placements};
use super::{mean_over, pct, Tallies, SECTIONS};
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

/// The discussion section.
pub fn discussion(study: &Study, t: &Tallies) -> String {
    let mut s = format!(
        "{}\n\n### The paper's claims against these numbers (computed)\n\n",
        SECTIONS[10]
    );
    s += &claims(study, t);
    s.push('\n');
    s += &hand_written(study, t);
    s
}

/// Shares of (no usable grasp at an end, an end unreachable, disconnected) among the trials of a
/// support set at k, over every object.
fn failure_shares(study: &Study, t: &Tallies, set: SupportSet, k: u32) -> (f64, f64, f64) {
    let mine: Vec<_> = study
        .objects
        .iter()
        .filter_map(|o| t.get(&(o.clone(), set.name(), k)))
        .collect();
    let n: u32 = mine.iter().map(|x| x.trials).sum();
    let count = |names: &[&str]| {
        mine.iter()
            .map(|x| {
                names
                    .iter()
                    .map(|r| x.reasons.get(*r).copied().unwrap_or(0))
                    .sum::<u32>()
            })
            .sum::<u32>() as f64
            / n.max(1) as f64
    };
    (
        count(&["no_usable_grasp_at_start", "no_usable_grasp_at_goal"]),
        count(&["start_unreachable", "goal_unreachable"]),
        count(&["disconnected"]),
    )
}

/// The hand-written part, with the measured figures filled in.
fn hand_written(study: &Study, t: &Tallies) -> String {
    let k = study.options.k;
    let objs = &study.objects;
    let grip = gripper_set();
    let plane = SupportSet::of(&[Support::Plane]);
    // Success among the graspable trials of every object together, with its Wilson interval.
    let graspable = |x: SupportSet| {
        let (f, n) = objs
            .iter()
            .filter_map(|o| t.get(&(o.to_string(), x.name(), k)))
            .fold((0u64, 0u64), |(f, n), y| {
                (f + y.found as u64, n + super::graspable(y) as u64)
            });
        super::comparison::rate_ci(f, n)
    };
    let (gp, gg) = (graspable(plane), graspable(grip));
    let gripper_placements = mean_over(objs, |o| placements(study, o, "gripper") as f64);
    let plane_placements = mean_over(objs, |o| placements(study, o, "plane") as f64);
    let pin_placements = mean_over(objs, |o| placements(study, o, "pin") as f64);
    let (no_grasp, unreachable, disconnected) = failure_shares(study, t, grip, k);
    let blocked: Vec<String> = objs
        .iter()
        .filter_map(|o| {
            let mine: Vec<_> = study.plane_usable.iter().filter(|p| &p.0 == o).collect();
            let (at_k, at_all) = (
                mine.iter().filter(|p| p.3 == 0).count(),
                mine.iter().filter(|p| p.2 == 0).count(),
            );
            (at_k > 0).then(|| format!("{o} {at_k} of {} ({at_all} with every grasp)", mine.len()))
        })
        .collect();
    let mut s = String::from("### Why (hand-written; the figures are this run's)\n\n");
    let _ = writeln!(s, "**What limits success here.** At k = {k}, {} of the plane+gripper trials fail because the start or the goal placement has no usable grasp in the grasp set at all, {} because no candidate grasp is feasible at the task pose, and {} because the graph does not connect the two ends; only the last kind is what a support can change. The planner takes the start and goal candidates from the usable grasps of the k set: the k nearest representatives of k-means plus the coverage representatives the clusters stage adds so that every plane placement keeps min(coverage_min, its usable count) usable grasps and one usable grasp of every approach sector it has one in (as the paper keeps every face covered, its Fig. 1). Plane placements without a usable grasp of the k set: {}. A task that starts or ends on one of them fails with every support; such a placement has no usable grasp even with every grasp, or coverage was turned off (`coverage_min = 0`).\n",
        pct(no_grasp), pct(unreachable), pct(disconnected), if blocked.is_empty() { "none".to_string() } else { blocked.join("; ") });
    let _ = writeln!(s, "**Where the supports differ.** A regrasp needs an intermediate placement whose grasps connect the start's and the goal's. The plane offers only the part's stable resting poses (here {plane_placements:.1} per object on average) at one spot, each rotated to a few sampled yaws; the pin adds leaning poses ({pin_placements:.1} per object); the fixed gripper turns every grasp into a placement ({gripper_placements:.1} per object before clustering, at most one per grasp of the k set after). Among the trials whose ends can be grasped (every object's together), success is {} with the plane alone and {} with the gripper. Where an object rests in few ways and most of its grasps are blocked by the table in some of them, only a support that holds it off the table in new orientations connects the graph: that is the gripper's advantage in the paper. Where the plane alone already connects almost every graspable task (our station samples each resting pose at several yaws, so the plane regrasp is richer than in the paper), the gripper has little left to add.\n",
        gp, gg);
    let _ = writeln!(s, "**Where ours differs from the paper, and why.** The paper's meshes are not public; ours are parametric stand-ins of the eight objects (`make assets`), so an object's placements and grasps differ, and with them its success. Our plane and pin placements are sampled at several rotations about the station's axis (reach stage) where the paper used each placement once, which gives the passive supports more nodes than in the paper. Our pin placements require static equilibrium with friction cones shrunk by a safety factor, and our station is shared by the three supports at one spot. The grasp sets are ours (facet pairs and antipodal sampling on curved parts) and clustered with our k-means metric. The reachable workspace of our cell (grid 0.2–0.8 m in front of the robot, station beside it) need not be the paper's, so absolute rates are not comparable one for one. Search times are of a compiled planner with lazy checks, far below the paper's Python figures, and build times depend on how many reach checks each support needs (rows in the per-object table of Table I) and on the machine.\n");
    s
}
