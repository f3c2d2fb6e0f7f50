//! A plan: the steps of a regrasp sequence, or why there is none, with timing figures; and its
//! JSON form (DESIGN.md, "Plan output").

use crate::ids::NodeId;
use crate::math::{pose_to_rows, Pose};
use serde::{Deserialize, Serialize};

/// What a step does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Action {
    /// Approach with the gripper open, close at the grasp pose, lift.
    Pick,
    /// The pick reversed: lower from the lift pose, open at the grasp pose, retreat to approach.
    Place,
}

/// One pick or place.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Pick or place.
    pub action: Action,
    /// Where: "start" (a pick from the task's start pose), "goal" (a place at its goal pose), or
    /// the station support: "plane", "pin" or "gripper".
    pub support: String,
    /// The placement: at the start or goal, the task's plane placement; at the station, the
    /// station node's placement; `None` at a free goal pose (not resting on the table).
    pub placement: Option<u32>,
    /// The station node, for a step at the station.
    pub node: Option<NodeId>,
    /// The robot grasp.
    pub grasp: u32,
    /// The part in the world (world_T_object), row-major 4x4.
    pub object_pose: [[f64; 4]; 4],
    /// The TCP in the world at the grasp pose (world_T_tcp), row-major 4x4.
    pub tcp_pose: [[f64; 4]; 4],
    /// Jaw width at the grasp, m.
    pub jaw_width: f64,
    /// Joints at the grasp pose, rad.
    pub joints: [f64; 6],
    /// Joints at the approach pose (gripper open, retreated along the approach axis), rad.
    pub approach_joints: [f64; 6],
    /// Joints at the lift pose (raised in world z), rad.
    pub lift_joints: [f64; 6],
    /// The IK branch of the three configurations (bit 2 back shoulder, bit 1 elbow down, bit 0
    /// wrist flip).
    pub branch: u8,
    /// The time the step takes when the plan is run, s: the transit that leads to it, its
    /// gripper actions and straight tool moves (`crate::export` timing). `None` in plans without
    /// transits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
}

/// A collision-checked joint path between two steps of a plan (or from or to home).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transit {
    /// The step it leads to (from the previous step's last configuration, or from home for step
    /// 0); `None` for the return home after the last step.
    pub to_step: Option<u32>,
    /// How it was found: `straight`, `via` or `sampled` (`crate::motion`).
    pub kind: crate::motion::TransitKind,
    /// Whether the robot carries the part (from a pick's lift to the place's lift).
    pub carrying: bool,
    /// The supports standing at the station during the transit (`crate::motion::transit_scene`):
    /// empty when every fixture of the support set stands there (a transit between task poses).
    /// Two when the transit joins station steps on different supports: the first stands on the
    /// departure's exit line, the second on the arrival's, none in between (the station changes
    /// support while the part is away).
    #[serde(default)]
    pub station: Vec<String>,
    /// The fixed gripper's jaw width during the transit when it stands, m: its grasp's while it
    /// holds the part, else fully open.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed_jaw_width: Option<f64>,
    /// The robot gripper's jaw widths at the two ends, m (it may change width on the way; both
    /// are checked along the whole transit).
    pub widths: [f64; 2],
    /// Joint waypoints, rad, both ends included; consecutive waypoints are joined by checked
    /// straight segments.
    pub waypoints: Vec<[f64; 6]>,
    /// For each segment, whether it is a straight TCP line (the robot moves linearly, as on an
    /// approach), else a straight joint-space line.
    #[serde(default)]
    pub linear: Vec<bool>,
    /// The segments on each end's exit line (back along the tool axis from an approach pose,
    /// up from a lift pose): the first `exits[0]` and the last `exits[1]` segments.
    #[serde(default)]
    pub exits: [usize; 2],
    /// Configurations checked for collisions while finding it.
    pub checks: u32,
}

/// One point of a plan's timed trajectory (`crate::export::trajectory`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    /// Time from the start, s.
    pub t: f64,
    /// The joints, rad.
    pub joints: [f64; 6],
    /// The gripper's jaw width, m.
    pub gripper_width: f64,
    /// The segment that ends here: home, transit, open, approach, close, lift, lower, retreat.
    pub segment: String,
    /// The step (from 0) it belongs to; `None` at home.
    pub step: Option<u32>,
}

impl Step {
    /// The row-major form of a pose, for `object_pose` and `tcp_pose`.
    pub fn rows(pose: &Pose) -> [[f64; 4]; 4] {
        pose_to_rows(pose)
    }
}

/// Timing figures of one query, microseconds, and counts of the lazy work.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// Reading the graph (0 when it came from the cache), µs.
    pub load_us: f64,
    /// Graph searches, µs.
    pub search_us: f64,
    /// Validating found paths, including the lazy pick checks, µs.
    pub validation_us: f64,
    /// The whole query, µs.
    pub total_us: f64,
    /// Whether the graph came from the cache.
    pub cached: bool,
    /// Pick checks run at the start and goal poses.
    pub lazy_checks: u32,
    /// Searches run after a found path failed validation, or used a candidate of a settled end
    /// that its check ruled out or made dearer.
    pub re_searches: u32,
    /// Station options (node, grasp) whose stored joints failed validation, or whose transit
    /// could not be found.
    pub rejected_station_options: u32,
    /// Planning the transits of validated paths, µs.
    #[serde(default)]
    pub transit_us: f64,
    /// Configurations checked for collisions by the transit planner (a transit answered from
    /// its cache counts the checks it took when it was planned).
    #[serde(default)]
    pub transit_checks: u32,
    /// Validated paths rejected because a transit could not be found.
    #[serde(default)]
    pub transit_failures: u32,
    /// Transits of the returned plan and of rejected ones that needed a via or a sampled path.
    #[serde(default)]
    pub planned_transits: u32,
    /// Transits answered from the transit planner's cache (planned by an earlier query).
    #[serde(default)]
    pub transit_cache_hits: u32,
}

/// Why no plan was found (machine-readable; `Plan::reason` says it in words).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureCode {
    /// The start placement has no usable grasp in the k set.
    NoUsableGraspAtStart,
    /// The goal placement has no usable grasp in the k set.
    NoUsableGraspAtGoal,
    /// No candidate grasp is feasible at the start pose.
    StartUnreachable,
    /// No candidate grasp is feasible at the goal pose.
    GoalUnreachable,
    /// Both ends are reachable but no sequence of placements connects them.
    Disconnected,
}

/// The answer to a planning request.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Whether a plan was found.
    pub found: bool,
    /// The object.
    pub object: String,
    /// The support set, e.g. "plane+gripper".
    pub supports: String,
    /// k (0: every grasp).
    pub k: u32,
    /// Intermediate placements used (0: one direct pick and place); `None` when not found.
    pub regrasps: Option<u32>,
    /// IK branch changes between consecutive arm configurations (the tie-breaking cost, see
    /// `planner::cost`).
    pub branch_changes: Option<u32>,
    /// Joint travel: the sum of joint-space distances between consecutive configurations
    /// (approach, grasp, lift of each pick; lift, grasp, approach of each place), rad.
    pub joint_travel: Option<f64>,
    /// The steps in order: pick, place, pick, place, ...
    pub steps: Vec<Step>,
    /// Why there is no plan (when not found).
    pub reason: Option<String>,
    /// The same, as a code.
    pub reason_code: Option<FailureCode>,
    /// Timing figures.
    pub timing: Timing,
    /// How the task's start was understood (for a task planned with `Planner::plan_task`).
    #[serde(rename = "start", default, skip_serializing_if = "Option::is_none")]
    pub start_end: Option<ResolvedEnd>,
    /// Which of the task's goals the plan reaches (for a found plan of `Planner::plan_task`).
    #[serde(rename = "goal", default, skip_serializing_if = "Option::is_none")]
    pub goal_choice: Option<GoalChoice>,
    /// The time to run the plan from home back to home, s (`None` without transits).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub execution_time_s: Option<f64>,
    /// The collision-checked transits: one before each step and the return home.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub transits: Vec<Transit>,
    /// The timed trajectory from home to home (empty without transits).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trajectory: Vec<TrajectoryPoint>,
}

/// How one end of a task was understood: a plane placement at a table pose (given, or snapped from
/// a measured pose), or a free goal pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResolvedEnd {
    /// The plane placement the part rests in; `None` for a free goal.
    pub placement: Option<u32>,
    /// Its table pose `[x, y, yaw]` (m, rad); `None` for a free goal.
    pub table_pose: Option<[f64; 3]>,
    /// The part in the world (world_T_object), row-major 4x4.
    pub object_pose: [[f64; 4]; 4],
    /// For a pose snapped to a placement: the angle between the given and the placement's down
    /// directions, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snap_angle: Option<f64>,
    /// For a pose snapped to a placement: the given minus the resting height of the part box's
    /// centre, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snap_height: Option<f64>,
}

/// The goal a plan reaches, among the task's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoalChoice {
    /// Its index in the task's list of goals.
    pub index: u32,
    /// The goal poses planned for (a yaw range counts its samples).
    pub candidates: u32,
    /// The goal reached.
    #[serde(flatten)]
    pub end: ResolvedEnd,
}

impl Plan {
    /// The plan as compact JSON.
    pub fn to_json(&self) -> String {
        // Serialising plain data with finite numbers cannot fail; NaN would become `null`.
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// The plan as indented JSON.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}

#[cfg(test)]
impl Plan {
    /// A found plan of `steps` without regrasps or branch changes, and nothing else: no object,
    /// reason, timing, transits or trajectory (the tests' hand-made plans).
    pub(crate) fn found_for_test(steps: Vec<Step>) -> Plan {
        Plan {
            found: true,
            object: String::new(),
            supports: String::new(),
            k: 0,
            regrasps: Some(0),
            branch_changes: Some(0),
            joint_travel: None,
            steps,
            reason: None,
            reason_code: None,
            timing: Timing::default(),
            start_end: None,
            goal_choice: None,
            execution_time_s: None,
            transits: Vec::new(),
            trajectory: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pose_xyz_yaw;

    #[test]
    fn json_has_the_documented_fields_and_round_trips() {
        let pose = pose_xyz_yaw(0.5, -0.1, 0.02, 0.3);
        let step = Step {
            action: Action::Place,
            support: "goal".into(),
            placement: Some(2),
            node: None,
            grasp: 7,
            object_pose: Step::rows(&pose),
            tcp_pose: Step::rows(&pose),
            jaw_width: 0.04,
            joints: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            approach_joints: [0.0; 6],
            lift_joints: [1.0; 6],
            branch: 3,
            duration_s: None,
        };
        let plan = Plan {
            object: "el".into(),
            supports: "plane+gripper".into(),
            k: 24,
            branch_changes: Some(1),
            joint_travel: Some(1.5),
            ..Plan::found_for_test(vec![step])
        };
        let v: serde_json::Value = serde_json::from_str(&plan.to_json()).unwrap();
        assert_eq!(v["found"], true);
        assert_eq!(v["regrasps"], 0);
        let s = &v["steps"][0];
        assert_eq!(s["action"], "place");
        assert_eq!(s["support"], "goal");
        assert_eq!(s["object_pose"][0][3], 0.5);
        assert_eq!(s["object_pose"][3][3], 1.0);
        assert_eq!(s["joints"].as_array().unwrap().len(), 6);
        assert!(v["timing"]["total_us"].is_number());
        // serde_json may round the last bit of a float: compare poses within 1e-15.
        let mut back: Plan = serde_json::from_str(&plan.to_json_pretty()).unwrap();
        let (a, b) = (&mut back.steps[0], &plan.steps[0]);
        for (x, y) in a
            .object_pose
            .iter()
            .flatten()
            .zip(b.object_pose.iter().flatten())
        {
            assert!((x - y).abs() < 1e-15);
        }
        (a.object_pose, a.tcp_pose) = (b.object_pose, b.tcp_pose);
        assert_eq!(back, plan);
        let failed = Plan {
            found: false,
            reason_code: Some(FailureCode::StartUnreachable),
            ..plan
        };
        let v: serde_json::Value = serde_json::from_str(&failed.to_json()).unwrap();
        assert_eq!(v["reason_code"], "start_unreachable");
    }
}
