//! Why a pick fails: data, with short stable strings for files (`grasp: unreachable`).

use std::fmt;
use std::sync::Arc;

/// The three poses of a pick, in the order the robot goes through them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PickPose {
    /// The grasp pose retreated along the gripper's approach axis, gripper open.
    Approach,
    /// The grasp pose, gripper closed on the part.
    Grasp,
    /// The grasp pose raised in world z, holding the part.
    Lift,
}

impl PickPose {
    /// All three, in motion order.
    pub const ALL: [PickPose; 3] = [PickPose::Approach, PickPose::Grasp, PickPose::Lift];

    /// `approach`, `grasp` or `lift`.
    pub fn name(self) -> &'static str {
        match self {
            PickPose::Approach => "approach",
            PickPose::Grasp => "grasp",
            PickPose::Lift => "lift",
        }
    }
}

/// A contact between a moving part of the robot and an obstacle.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Collision {
    /// The arm link (its name in the robot file) or gripper part (`palm`, `finger+`, `finger-`,
    /// `pad+`, `pad-`) in contact, or `part`: the object being picked against a cell obstacle,
    /// resting (reported at the grasp) or carried (at the lift).
    pub part: Arc<str>,
    /// The obstacle: `table`, `part` (the object being picked) or a scene obstacle's name.
    pub obstacle: Arc<str>,
}

/// What went wrong at one pose.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Failure {
    /// The object pose or the grasp has a non-finite component.
    NonFinitePose,
    /// The grasp's jaw width is outside the gripper's stroke.
    JawWidth,
    /// No IK solution: the wrist centre is out of the arm's reach.
    Unreachable,
    /// The arm reaches the pose, but only outside the joint limits.
    JointLimits,
    /// The pose has IK solutions, but none on the branch of the grasp configuration.
    NoCommonBranch,
    /// The arm or the gripper is in contact with an obstacle.
    Collision(Collision),
}

/// Why a pick is infeasible: the pose and the failure there. For several IK branches, the
/// failure of the configuration nearest home is reported.
///
/// `Display` gives the short stable text stored in `reach.parquet`: `grasp: unreachable`,
/// `approach: joint limits`, `lift: no common branch`, `grasp: collision forearm-table`,
/// `approach: collision finger+-pin`, `grasp: jaw width`, `grasp: non-finite pose`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Infeasible {
    /// Where it failed.
    pub pose: PickPose,
    /// What failed.
    pub failure: Failure,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::NonFinitePose => f.write_str("non-finite pose"),
            Failure::JawWidth => f.write_str("jaw width"),
            Failure::Unreachable => f.write_str("unreachable"),
            Failure::JointLimits => f.write_str("joint limits"),
            Failure::NoCommonBranch => f.write_str("no common branch"),
            Failure::Collision(c) => write!(f, "collision {}-{}", c.part, c.obstacle),
        }
    }
}

impl fmt::Display for Infeasible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.pose.name(), self.failure)
    }
}

impl std::error::Error for Infeasible {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_read_as_documented() {
        let c = |part: &str, obstacle: &str| {
            Failure::Collision(Collision {
                part: part.into(),
                obstacle: obstacle.into(),
            })
        };
        let cases = [
            (PickPose::Grasp, Failure::Unreachable, "grasp: unreachable"),
            (
                PickPose::Approach,
                Failure::JointLimits,
                "approach: joint limits",
            ),
            (
                PickPose::Lift,
                Failure::NoCommonBranch,
                "lift: no common branch",
            ),
            (
                PickPose::Lift,
                c("forearm", "table"),
                "lift: collision forearm-table",
            ),
            (
                PickPose::Approach,
                c("finger+", "pin"),
                "approach: collision finger+-pin",
            ),
        ];
        for (pose, failure, text) in cases {
            assert_eq!(Infeasible { pose, failure }.to_string(), text);
        }
    }
}
