//! Tasks as a cell states them: the part's start as a table placement or a measured pose, the goal
//! as a table placement, a pose anywhere the arm can put the part (a fixture, a conveyor, a chuck),
//! or a set of acceptable goals; and their one JSON form, read the same way by the CLI
//! (`query plan --task FILE`), the Rust API ([`Task::from_json`], `Planner::plan_task`) and the
//! C ABI (`regrasp_plan_task`).
//!
//! ```json
//! {
//!   "object": "el",
//!   "supports": "plane+gripper",
//!   "k": 24,
//!   "start": {"pose": [[1, 0, 0, 0.45], [0, 1, 0, 0.10], [0, 0, 1, 0.0], [0, 0, 0, 1]]},
//!   "goal": [
//!     {"placement": 2, "x": 0.5, "y": -0.1, "yaw_range": [0.0, 1.57], "yaw_step": 0.26},
//!     {"pose": [[1, 0, 0, 0.55], [0, 0, -1, 0.30], [0, 1, 0, 0.25], [0, 0, 0, 1]]}
//!   ],
//!   "tolerance": {"angle": 0.087, "height": 0.005}
//! }
//! ```
//!
//! Units: metres and radians throughout (the plan's). `supports` defaults to "plane", `k` to
//! [`DEFAULT_K`], `tolerance` to [`Tolerance::default`] (5 deg, 5 mm).
//!
//! How each end is understood:
//! - `{"placement", "x", "y", "yaw"}`: the plane placement turned by yaw about world z and carried
//!   to (x, y) (`TablePose`), as the flags `--start` and `--goal` give it.
//! - `{"pose"}` at the start: a measured `world_T_object` (row-major 4x4), snapped to the resting
//!   pose it is in ([`snap`]); a pose that is not one within the tolerance is refused, naming the
//!   nearest placement and how far it is.
//! - `{"pose"}` at the goal: a resting pose within the tolerance is that table pose (the part will
//!   come to rest there when released); any other pose is a free goal, where the cell's own fixture
//!   takes the part: the place step there must be feasible (IK, collisions of the arm and the
//!   gripper), and the part's box must clear the table, the station and the cell's obstacles.
//! - `{"placement", "x", "y", "yaw_range": [from, to], "yaw_step"}` at the goal: the placement at
//!   the spot at any yaw of the range, sampled every `yaw_step` (default 15 deg) with both ends.
//! - A list of goals: the plan with the fewest regrasps, then branch changes, then joint travel,
//!   over all of them (the first in the list on a tie); the plan says which it chose.

mod format;
pub mod snap;

pub use format::TaskError;
pub use snap::{pose_from_rows, snap, Nearest, Snapped, Tolerance};

use crate::math::{Pose, Real};
use crate::planner::TablePose;
use crate::support::SupportSet;

/// The k of a task that names none: the cluster count the pipeline's study defaults to.
pub const DEFAULT_K: u32 = 24;

/// The default step of a goal's yaw range, rad (15 deg).
pub const DEFAULT_YAW_STEP: Real = std::f64::consts::PI / 12.0;

/// Where the part is at the start of a task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StartPose {
    /// Resting in a known plane placement.
    Table(TablePose),
    /// Measured (`world_T_object`): snapped to the resting pose it is in.
    Measured(Pose),
}

/// One acceptable end of a task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GoalPose {
    /// Resting in a plane placement at a table pose.
    Table(TablePose),
    /// A pose (`world_T_object`): a resting pose when it snaps to one, else a free goal.
    Pose(Pose),
    /// A plane placement at (x, y) at any yaw in `[from, to]`, sampled every `step`.
    YawRange {
        /// The placement.
        placement: crate::ids::PlacementId,
        /// World x, m.
        x: Real,
        /// World y, m.
        y: Real,
        /// First yaw, rad.
        from: Real,
        /// Last yaw, rad (>= from).
        to: Real,
        /// Largest step between samples, rad (> 0).
        step: Real,
    },
}

impl GoalPose {
    /// The goal as single poses: a yaw range becomes its samples (both ends included, evenly
    /// spaced, no step longer than `step`); any other goal is itself.
    pub fn expand(&self) -> Vec<GoalPose> {
        match *self {
            GoalPose::YawRange {
                placement,
                x,
                y,
                from,
                to,
                step,
            } => {
                let n = ((to - from) / step - 1e-9).ceil().max(0.0) as usize;
                (0..=n)
                    .map(|i| {
                        let yaw = if n == 0 {
                            from
                        } else {
                            from + (to - from) * i as Real / n as Real
                        };
                        GoalPose::Table(TablePose {
                            placement,
                            x,
                            y,
                            yaw,
                        })
                    })
                    .collect()
            }
            other => vec![other],
        }
    }
}

/// A task: move `object` from `start` to one of `goals`, regrasping on the station's `supports`
/// with the grasp set of `k` (0: every grasp).
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The object's name.
    pub object: String,
    /// The supports the station offers.
    pub supports: SupportSet,
    /// The grasp set: 0 for every grasp, else the k cluster representatives.
    pub k: u32,
    /// Where the part is.
    pub start: StartPose,
    /// Where it may end (at least one).
    pub goals: Vec<GoalPose>,
    /// How far a pose may be from a resting pose and still snap to it.
    pub tolerance: Tolerance,
}

impl Task {
    /// The task of a table-pose request (`PlanRequest`'s form).
    pub fn of_request(r: &crate::planner::PlanRequest) -> Task {
        Task {
            object: r.object.clone(),
            supports: r.supports,
            k: r.k,
            start: StartPose::Table(r.start),
            goals: vec![GoalPose::Table(r.goal)],
            tolerance: Tolerance::default(),
        }
    }

    /// Reads a task from its JSON text (see the module documentation). Errors name the field
    /// (`goal[1].yaw_range`) and what is wrong with it.
    pub fn from_json(text: &str) -> Result<Task, TaskError> {
        format::parse(text)
    }

    /// Reads a task file; errors name the file.
    pub fn from_file(path: &std::path::Path) -> Result<Task, TaskError> {
        let text = std::fs::read_to_string(path).map_err(|e| TaskError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        format::parse(&text).map_err(|e| e.in_file(path))
    }
}
