//! Plans the controller can run: a found [`Plan`] and its [`Cell`] become a timed joint
//! trajectory ([`trajectory`], written as CSV by [`Trajectory::to_csv`] and as JSON by
//! [`Trajectory::to_json`]) and an ABB RAPID module ([`rapid`]).
//!
//! # The motion
//! The robot starts at the robot file's home configuration and opens the gripper to the first
//! pick's pre-grasp width; then
//! every pick is a joint-space *transit* to its approach pose, an *open* to the pre-grasp width
//! (`GripperModel::open_width`), a linear *approach* to the grasp pose, a *close* to the jaw width
//! and a linear *lift*; every place is a transit to its lift pose, a linear *lower* to the grasp
//! pose, an *open* to the pre-grasp width and a linear *retreat* to its approach pose; a last
//! transit returns home. One waypoint per segment, each labelled with the segment that ends
//! there ([`Segment`]); waypoint 0 is `home` at time 0.
//!
//! **The transits** are the plan's collision-checked transits (`Plan::transits`, found by
//! `crate::motion`): their interior waypoints become transit waypoints of pose `via`. A plan
//! without them (made by an older planner) gets unchecked joint-space straight lines, and every
//! file says so ([`TRANSIT_WARNING`]). The linear segments are straight TCP lines between poses
//! that were checked; the poses between them were not (joint interpolation leaves the line by
//! about 2 mm at most on the demo plan).
//!
//! # Timing
//! Each joint move runs rest to rest on synchronised trapezoidal profiles, every joint within
//! [`MotionSettings::speed_fraction`] of its axis speed and within its acceleration
//! ([`MotionSettings::axis_accel`]); a linear move takes at least its TCP distance over
//! [`MotionSettings::linear_speed`]; no move is shorter than [`MotionSettings::min_move_s`];
//! a gripper segment takes [`MotionSettings::gripper_s`]. Durations are rounded up to whole
//! milliseconds, so times are exact in the files and strictly increase. The figures come from
//! the motion files beside the robot and gripper files, or the datasheet defaults
//! ([`settings`]).
//!
//! ```
//! # use regrasp_query::export::MotionSettings;
//! let s = MotionSettings::defaults(0.093);
//! // Joint 1 turning 50 degrees at a quarter of its 200 deg/s, accelerating at 800 deg/s²:
//! // 1 s at full speed plus 50/800 s to speed up and slow down.
//! let t = s.joint_move_s(&[0.0; 6], &[50f64.to_radians(), 0.0, 0.0, 0.0, 0.0, 0.0]);
//! assert!((t - 1.0625).abs() < 1e-12);
//! ```

mod csv;
mod json;
pub mod rapid;
pub mod settings;
mod write;

pub use rapid::rapid;
pub use settings::MotionSettings;
pub use write::{export_text, write_atomic, write_files, Format};

use crate::cell::Cell;
use crate::kinematics::{Arm, KinematicsError};
use crate::plan::{Action, Plan, Step};
use std::path::PathBuf;

/// Why a plan cannot be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The plan was not found: it has no motion.
    #[error("the plan was not found ({reason}): there is nothing to export")]
    NotFound {
        /// The plan's reason.
        reason: String,
    },
    /// A found plan without steps.
    #[error("the plan has no steps")]
    NoSteps,
    /// The steps are not pick, place, pick, place, ...
    #[error("step {step}: action `{found}`, expected `{expected}` (a plan alternates pick and place, starting with a pick and ending with a place)")]
    BadSequence {
        /// The step, from 1.
        step: usize,
        /// What it is.
        found: &'static str,
        /// What it should be.
        expected: &'static str,
    },
    /// A configuration outside the robot's joint limits (or not finite).
    #[error("step {step} ({action} at {support}): {pose} joint {joint} = {value_deg:.4} deg is outside the robot's limits [{min_deg:.4}, {max_deg:.4}] deg")]
    OutOfLimits {
        /// The step, from 1 (0 for the home configuration).
        step: usize,
        /// Pick or place.
        action: &'static str,
        /// Where.
        support: String,
        /// Which configuration: `approach`, `grasp`, `lift` or `home`.
        pose: &'static str,
        /// The joint, from 1.
        joint: usize,
        /// Its value, deg.
        value_deg: f64,
        /// The lower limit, deg.
        min_deg: f64,
        /// The upper limit, deg.
        max_deg: f64,
    },
    /// A jaw width outside the gripper's stroke.
    #[error("step {step} ({action} at {support}): jaw width {width} m is outside the gripper's stroke [{min}, {max}] m")]
    BadWidth {
        /// The step, from 1.
        step: usize,
        /// Pick or place.
        action: &'static str,
        /// Where.
        support: String,
        /// The width, m.
        width: f64,
        /// Smallest width, m.
        min: f64,
        /// Largest width, m.
        max: f64,
    },
    /// The grasp joints do not put the TCP at the step's `tcp_pose` with this cell's robot and
    /// gripper: the plan was made with another cell.
    #[error("step {step} ({action} at {support}): the grasp joints put the TCP {distance_mm:.3} mm and {angle_deg:.3} deg from the step's tcp_pose with this cell's robot and gripper: the plan was made with another cell")]
    CellMismatch {
        /// The step, from 1.
        step: usize,
        /// Pick or place.
        action: &'static str,
        /// Where.
        support: String,
        /// Position error, mm.
        distance_mm: f64,
        /// Orientation error, deg.
        angle_deg: f64,
    },
    /// A module or file name that is not a valid RAPID identifier.
    #[error("name `{name}`: {reason}")]
    BadName {
        /// The name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// Plan JSON that does not parse as a plan.
    #[error("plan JSON: {0}")]
    BadPlan(String),
    /// An unknown output format.
    #[error("unknown format `{0}` (expected csv, json or rapid)")]
    BadFormat(String),
    /// A motion file that does not parse or has a value out of range.
    #[error("{path}: {message}")]
    Settings {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field.
        message: String,
    },
    /// The robot's kinematic description is invalid.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// An output file could not be written.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// What the robot does to reach a waypoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Segment {
    /// The start, at the home configuration (the controller moves there first, untimed).
    Home,
    /// A joint-space move between stations (not collision-checked, issue 19).
    Transit,
    /// The gripper opens (to the pre-grasp width, or fully at the start).
    Open,
    /// A linear move from the approach pose to the grasp pose (pick).
    Approach,
    /// The gripper closes on the part.
    Close,
    /// A linear move from the grasp pose to the lift pose (pick).
    Lift,
    /// A linear move from the lift pose to the grasp pose (place).
    Lower,
    /// A linear move from the grasp pose back to the approach pose (place).
    Retreat,
    /// A linear move of a checked transit: an exit line (back along the tool axis from an
    /// approach pose, up from a lift pose) or a via line.
    Line,
}

/// How a segment moves the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// A joint move (RAPID `MoveAbsJ`).
    Joint,
    /// A straight TCP line (RAPID `MoveL`).
    Linear,
    /// The gripper only (RAPID `GripperOpen` or `GripperClose`).
    Gripper,
}

impl Segment {
    /// Every segment.
    pub const ALL: [Segment; 9] = [
        Segment::Home,
        Segment::Transit,
        Segment::Open,
        Segment::Approach,
        Segment::Close,
        Segment::Lift,
        Segment::Lower,
        Segment::Retreat,
        Segment::Line,
    ];

    /// Its name in the files.
    pub fn name(self) -> &'static str {
        match self {
            Segment::Home => "home",
            Segment::Transit => "transit",
            Segment::Open => "open",
            Segment::Approach => "approach",
            Segment::Close => "close",
            Segment::Lift => "lift",
            Segment::Lower => "lower",
            Segment::Retreat => "retreat",
            Segment::Line => "line",
        }
    }

    /// The segment of a name.
    pub fn from_name(name: &str) -> Option<Segment> {
        Segment::ALL.into_iter().find(|s| s.name() == name)
    }

    /// How it moves.
    pub fn motion(self) -> Motion {
        match self {
            Segment::Home | Segment::Transit => Motion::Joint,
            Segment::Open | Segment::Close => Motion::Gripper,
            Segment::Approach
            | Segment::Lift
            | Segment::Lower
            | Segment::Retreat
            | Segment::Line => Motion::Linear,
        }
    }
}

impl Motion {
    /// Its name in the files.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Joint => "joint",
            Motion::Linear => "linear",
            Motion::Gripper => "gripper",
        }
    }
}

/// Which configuration of a step a waypoint is at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmPose {
    /// The home configuration.
    Home,
    /// A step's approach configuration.
    Approach,
    /// A step's grasp configuration.
    Grasp,
    /// A step's lift configuration.
    Lift,
    /// A waypoint of a checked transit between two of them.
    Via,
}

impl ArmPose {
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            ArmPose::Home => "home",
            ArmPose::Approach => "approach",
            ArmPose::Grasp => "grasp",
            ArmPose::Lift => "lift",
            ArmPose::Via => "via",
        }
    }
}

/// One waypoint: where the robot and the gripper are when a segment ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    /// Time from the start, s (whole milliseconds).
    pub time: f64,
    /// The six joints, rad.
    pub joints: [f64; 6],
    /// The gripper's jaw width, m.
    pub gripper_width: f64,
    /// The segment that ends here.
    pub segment: Segment,
    /// The configuration the arm is at.
    pub pose: ArmPose,
    /// The plan step (from 0) the segment belongs to; `None` for the start and the return home.
    pub step: Option<usize>,
}

/// A timed trajectory of a plan: its waypoints and what it was made from.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The object.
    pub object: String,
    /// The support set.
    pub supports: String,
    /// The plan's k.
    pub k: u32,
    /// Intermediate placements of the plan.
    pub regrasps: u32,
    /// The robot's name.
    pub robot: String,
    /// The gripper's name.
    pub gripper: String,
    /// The figures it was timed with.
    pub settings: MotionSettings,
    /// The waypoints in order; the first is `home` at time 0.
    pub waypoints: Vec<Waypoint>,
    /// Whether the transits came from the plan's collision-checked transits (else they are
    /// unchecked straight joint lines: a plan made without them).
    pub transits_checked: bool,
}

impl Trajectory {
    /// The sentence about the transits for the files: [`TRANSIT_NOTE`] or [`TRANSIT_WARNING`].
    pub fn transit_sentence(&self) -> &'static str {
        if self.transits_checked {
            TRANSIT_NOTE
        } else {
            TRANSIT_WARNING
        }
    }
}

/// The sentence a file carries about the transits of a plan made without them (an older plan):
/// joint-space straight lines that were not checked.
pub const TRANSIT_WARNING: &str = "transit moves (joint-space straight lines between stations) are NOT collision-checked: \
     only each step's approach, grasp and lift poses are; plan again with a current planner, or run it first at low speed";

/// The sentence a file carries about the transits of a plan made with them.
pub const TRANSIT_NOTE: &str = "transit moves were collision-checked by the planner (regrasp_query::motion) against the cell's models \
     (link capsules, gripper boxes, the part's box) at 5 mm resolution; the cell itself was not: run it first at low speed";

/// The largest distance between a step's `tcp_pose` and the TCP its grasp joints give, m, and
/// angle, rad, before the plan counts as made with another cell.
pub const CELL_MISMATCH_TOLERANCE: (f64, f64) = (1e-4, 1e-4);

fn action_name(a: Action) -> &'static str {
    match a {
        Action::Pick => "pick",
        Action::Place => "place",
    }
}

/// Checks a plan against the cell: found, pick/place alternating, every configuration within the
/// joint limits, every jaw width within the stroke, and the grasp joints at the step's TCP pose.
pub fn check_plan(plan: &Plan, cell: &Cell, arm: &Arm) -> Result<(), ExportError> {
    if !plan.found {
        return Err(ExportError::NotFound {
            reason: plan
                .reason
                .clone()
                .unwrap_or_else(|| "no reason given".into()),
        });
    }
    if plan.steps.is_empty() {
        return Err(ExportError::NoSteps);
    }
    let limits = &cell.robot.limits;
    let out_of_limits =
        |step: usize, s: Option<&Step>, pose: ArmPose, q: &[f64; 6]| -> Result<(), ExportError> {
            match (0..6).find(|&i| !(q[i] >= limits.min[i] - 1e-9 && q[i] <= limits.max[i] + 1e-9))
            {
                None => Ok(()),
                Some(i) => Err(ExportError::OutOfLimits {
                    step,
                    action: s.map_or("start", |s| action_name(s.action)),
                    support: s.map_or_else(|| "home".to_string(), |s| s.support.clone()),
                    pose: pose.name(),
                    joint: i + 1,
                    value_deg: q[i].to_degrees(),
                    min_deg: limits.min[i].to_degrees(),
                    max_deg: limits.max[i].to_degrees(),
                }),
            }
        };
    out_of_limits(0, None, ArmPose::Home, &cell.robot.home)?;
    let flange_t_tcp = cell.gripper.flange_t_tcp();
    let n = plan.steps.len();
    if n % 2 == 1 {
        return Err(ExportError::BadSequence {
            step: n + 1,
            found: "the end of the plan",
            expected: "place",
        });
    }
    for (i, s) in plan.steps.iter().enumerate() {
        let expected = if i % 2 == 0 {
            Action::Pick
        } else {
            Action::Place
        };
        if s.action != expected {
            return Err(ExportError::BadSequence {
                step: i + 1,
                found: action_name(s.action),
                expected: action_name(expected),
            });
        }
        for (pose, q) in [
            (ArmPose::Approach, &s.approach_joints),
            (ArmPose::Grasp, &s.joints),
            (ArmPose::Lift, &s.lift_joints),
        ] {
            out_of_limits(i + 1, Some(s), pose, q)?;
        }
        let g = &cell.gripper;
        if !(s.jaw_width >= g.stroke_min && s.jaw_width <= g.stroke_max) {
            return Err(ExportError::BadWidth {
                step: i + 1,
                action: action_name(s.action),
                support: s.support.clone(),
                width: s.jaw_width,
                min: g.stroke_min,
                max: g.stroke_max,
            });
        }
        let tcp = arm.fk(&s.joints) * flange_t_tcp;
        let r = &s.tcp_pose;
        let planned = nalgebra::Matrix4::from_fn(|a, b| r[a][b]);
        let dp = (tcp.translation.vector - planned.fixed_view::<3, 1>(0, 3)).norm();
        let rot = tcp.rotation.to_rotation_matrix();
        let dr = rot.matrix().transpose() * planned.fixed_view::<3, 3>(0, 0);
        let angle = ((dr.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
        if !(dp <= CELL_MISMATCH_TOLERANCE.0 && angle <= CELL_MISMATCH_TOLERANCE.1) {
            return Err(ExportError::CellMismatch {
                step: i + 1,
                action: action_name(s.action),
                support: s.support.clone(),
                distance_mm: dp * 1e3,
                angle_deg: angle.to_degrees(),
            });
        }
    }
    Ok(())
}

/// Rounds a duration up to whole milliseconds.
fn millis(t: f64) -> u64 {
    (t * 1000.0 - 1e-9).ceil().max(1.0) as u64
}

/// The timed trajectory of a found plan in a cell (see the module documentation for the motion
/// and the timing). Fails when the plan was not found, its steps do not alternate pick and
/// place, a configuration is outside the joint limits, a jaw width outside the stroke, a grasp
/// configuration does not give the step's TCP pose with this cell (a plan of another cell), or
/// a motion file is bad.
pub fn trajectory(plan: &Plan, cell: &Cell) -> Result<Trajectory, ExportError> {
    trajectory_with(plan, cell, MotionSettings::for_cell(cell)?)
}

/// [`trajectory`] with the given settings instead of the cell's motion files.
pub fn trajectory_with(
    plan: &Plan,
    cell: &Cell,
    settings: MotionSettings,
) -> Result<Trajectory, ExportError> {
    let arm = Arm::from_model(&cell.robot)?;
    check_plan(plan, cell, &arm)?;
    let flange_t_tcp = cell.gripper.flange_t_tcp();
    let tcp_at = |q: &[f64; 6]| (arm.fk(q) * flange_t_tcp).translation.vector;
    let mut ms: u64 = 0;
    let mut out: Vec<Waypoint> = Vec::new();
    let push = |out: &mut Vec<Waypoint>,
                ms: &mut u64,
                segment: Segment,
                pose: ArmPose,
                q: [f64; 6],
                width: f64,
                step: Option<usize>| {
        let duration = match (segment, out.last()) {
            (Segment::Home, _) | (_, None) => 0,
            (_, Some(prev)) => match segment.motion() {
                Motion::Gripper => millis(settings.gripper_s),
                Motion::Joint => millis(settings.joint_move_s(&prev.joints, &q)),
                Motion::Linear => {
                    let line = (tcp_at(&q) - tcp_at(&prev.joints)).norm() / settings.linear_speed;
                    millis(settings.joint_move_s(&prev.joints, &q).max(line))
                }
            },
        };
        *ms += duration;
        out.push(Waypoint {
            time: *ms as f64 / 1000.0,
            joints: q,
            gripper_width: width,
            segment,
            pose,
            step,
        });
    };
    let g = &cell.gripper;
    let home = cell.robot.home;
    // The gripper opens at home to the first pick's pre-grasp width: the width its transit was
    // checked with.
    let first_open = g.open_width(plan.steps[0].jaw_width);
    push(
        &mut out,
        &mut ms,
        Segment::Home,
        ArmPose::Home,
        home,
        first_open,
        None,
    );
    push(
        &mut out,
        &mut ms,
        Segment::Open,
        ArmPose::Home,
        home,
        first_open,
        None,
    );
    let mut width = first_open;
    // The interior waypoints of the plan's checked transit leading to step `i` (`None`: home),
    // with the segment that ends at each (a joint transit or a linear line), and the segment of
    // its last move.
    let checked = plan.transits.len() == plan.steps.len() + 1;
    let segment_of = |linear: bool| {
        if linear {
            Segment::Line
        } else {
            Segment::Transit
        }
    };
    let vias = |to: Option<usize>| -> (Vec<([f64; 6], Segment)>, Segment) {
        if !checked {
            return (Vec::new(), Segment::Transit);
        }
        let t = &plan.transits[to.unwrap_or(plan.steps.len())];
        let n = t.waypoints.len();
        let linear = |k: usize| t.linear.get(k).copied().unwrap_or(false);
        let inner = (1..n.saturating_sub(1))
            .map(|k| (t.waypoints[k], segment_of(linear(k - 1))))
            .collect();
        (inner, segment_of(n >= 2 && linear(n - 2)))
    };
    for (i, s) in plan.steps.iter().enumerate() {
        let open = g.open_width(s.jaw_width);
        let step = Some(i);
        let (inner, last) = vias(step);
        let mut at = |segment, pose, q, jaw| push(&mut out, &mut ms, segment, pose, q, jaw, step);
        for (q, seg) in inner {
            at(seg, ArmPose::Via, q, width);
        }
        match s.action {
            Action::Pick => {
                at(last, ArmPose::Approach, s.approach_joints, width);
                if open != width {
                    at(Segment::Open, ArmPose::Approach, s.approach_joints, open);
                }
                at(Segment::Approach, ArmPose::Grasp, s.joints, open);
                at(Segment::Close, ArmPose::Grasp, s.joints, s.jaw_width);
                at(Segment::Lift, ArmPose::Lift, s.lift_joints, s.jaw_width);
                width = s.jaw_width;
            }
            Action::Place => {
                at(last, ArmPose::Lift, s.lift_joints, width);
                at(Segment::Lower, ArmPose::Grasp, s.joints, width);
                at(Segment::Open, ArmPose::Grasp, s.joints, open);
                at(Segment::Retreat, ArmPose::Approach, s.approach_joints, open);
                width = open;
            }
        }
    }
    let (inner, last) = vias(None);
    for (q, seg) in inner {
        push(&mut out, &mut ms, seg, ArmPose::Via, q, width, None);
    }
    push(&mut out, &mut ms, last, ArmPose::Home, home, width, None);
    Ok(Trajectory {
        object: plan.object.clone(),
        supports: plan.supports.clone(),
        k: plan.k,
        regrasps: plan.regrasps.unwrap_or(0),
        robot: cell.robot.name.clone(),
        gripper: cell.gripper.name.clone(),
        settings,
        waypoints: out,
        transits_checked: checked,
    })
}

impl Trajectory {
    /// The total duration, s.
    pub fn duration(&self) -> f64 {
        self.waypoints.last().map_or(0.0, |w| w.time)
    }
}

/// Parses plan JSON (the planner's output) into a plan.
pub fn plan_from_json(text: &str) -> Result<Plan, ExportError> {
    serde_json::from_str(text).map_err(|e| ExportError::BadPlan(e.to_string()))
}

#[cfg(test)]
mod tests;
