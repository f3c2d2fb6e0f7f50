//! One pick at a world object pose: can the arm approach, grasp and lift the part on one IK
//! branch, within the joint limits, without hitting the table, the support or the part?
//!
//! - [`Scene`]: the static obstacles in the world: the table (`z <= 0`), the cell's obstacles
//!   ([`Scene::of_cell`]) and the station geometry of the support in use
//!   ([`Scene::for_station`]), plus any boxes, capsules and cylinders.
//! - [`PickChecker`]: built once from the [`Cell`](crate::cell::Cell); [`PickChecker::check`]
//!   answers one pick with a [`PickSolution`] or an [`Infeasible`] reason. It allocates nothing:
//!   the IK buffers live in a [`Workspace`] that the caller keeps (one per thread).
//!
//! Poses (all TCP frames, see `GripperModel`): grasp = `world_T_object * object_T_tcp`;
//! approach = the grasp retreated by `approach_distance` along its own -z, gripper open to its
//! pre-grasp width (`GripperModel::open_width`: the jaw width plus `pregrasp_opening`, at most
//! `stroke_max`); lift = the grasp raised by `lift_height` in world +z, gripper closed at the
//! grasp's jaw width, carrying the part. Flange = `tcp * flange_T_tcp⁻¹`.
//!
//! Collisions, at each of the three poses (discrete poses, not the motions between them):
//! - arm link capsules against the table (with `link_clearance`; not the links fixed to the base,
//!   which stand on the table by construction), the scene's obstacles and the part's box;
//! - the gripper's boxes against the table (`gripper_table_clearance`) and the scene's obstacles
//!   (`gripper_obstacle_clearance`). Gripper against part is the grasp stage's job (it kept only
//!   grasps whose hand, closed and open on its approach, clears the part).
//! - The part's box: at approach and grasp it rests at `world_T_object`; at lift it moves with the
//!   gripper. The links rigid with the flange (both ends at `wrist` or `flange`) keep at lift the
//!   relative pose to the part they had at grasp, so they are tested against it only there.
//! - The part's box against the scene's obstacles that block the part (the cell's own,
//!   [`Obstacle::blocks_part`]; not the support's fixtures, which hold it by design), at rest and
//!   lifted, with no margin, before any IK: `grasp: collision part-wall`,
//!   `lift: collision part-wall`.
//!
//! Branch choice: every in-limit IK solution of the grasp pose is a candidate; its approach and
//! lift configurations are the solutions of the same branch closest to it (plain squared joint
//! distance, which picks among the ±2π copies). Among the feasible candidates, the one nearest
//! `home` by [`home_distance`] is returned. The ±2π copies of a branch have the same geometry, so
//! collisions are computed at most once per branch.
//!
//! ```
//! use regrasp_query::cell::Cell;
//! use regrasp_query::math::{Pose, Vector3};
//! use regrasp_query::pick::{PickChecker, Scene, Workspace};
//! use regrasp_query::shapes::Obb;
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml");
//! let cell = Cell::from_file(&path).unwrap();
//! let checker = PickChecker::new(&cell).unwrap();
//! let mut ws = Workspace::default();
//! // A 4 cm cube on the table, grasped from above with the jaws 4 cm apart.
//! let world_t_object = Pose::translation(0.45, 0.1, 0.02);
//! let cube = Obb::from_min_max(Vector3::repeat(-0.02), Vector3::repeat(0.02));
//! let object_t_tcp = Pose::new(Vector3::new(0.0, 0.0, 0.005), Vector3::new(std::f64::consts::PI, 0.0, 0.0));
//! let pick = checker.check(&mut ws, &Scene::table_only(&cell), &world_t_object, &cube, &object_t_tcp, 0.04).unwrap();
//! let tcp = checker.arm().fk(&pick.grasp) * cell.gripper.flange_t_tcp();
//! assert!((tcp.translation.vector - Vector3::new(0.45, 0.1, 0.025)).norm() < 1e-9);
//! let far = Pose::translation(2.0, 0.0, 0.02);
//! let no = checker.check(&mut ws, &Scene::table_only(&cell), &far, &cube, &object_t_tcp, 0.04).unwrap_err();
//! assert_eq!(no.to_string(), "grasp: unreachable");
//! ```

mod checker;
mod collision;
mod infeasible;
mod scene;

#[cfg(test)]
pub(crate) mod test_support;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_brute;

pub use crate::shapes::VerticalCylinder;
pub use checker::{PickChecker, Workspace};
pub use collision::{PartBox, TransitBodies};
pub use infeasible::{Collision, Failure, Infeasible, PickPose};
pub use scene::{Obstacle, Scene, SceneError, Shape};

use crate::kinematics::KinematicsError;

/// The weights of [`home_distance`]: the three arm joints count fully, the wrist joints half
/// (they move little mass, and J4 and J6 have long ranges whose turns should not dominate).
pub const HOME_WEIGHTS: [f64; 6] = [1.0, 1.0, 1.0, 0.5, 0.5, 0.5];

/// The weighted squared joint distance `Σ HOME_WEIGHTS[i] (a[i] - b[i])²`, rad².
pub fn home_distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (0..6)
        .map(|i| HOME_WEIGHTS[i] * (a[i] - b[i]).powi(2))
        .sum()
}

/// Clearances of the pick check, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickParams {
    /// The gripper's boxes stay this far above the table.
    pub gripper_table_clearance: f64,
    /// The gripper's boxes stay this far from the scene's obstacles.
    pub gripper_obstacle_clearance: f64,
    /// The arm's link capsules stay this far from the table, the obstacles and the part.
    pub link_clearance: f64,
}

impl Default for PickParams {
    /// 1 mm above the table for the gripper (as the placements stage), contact-free against the
    /// support, 5 mm for the arm links (their capsules are already rounded up).
    fn default() -> Self {
        PickParams {
            gripper_table_clearance: 0.001,
            gripper_obstacle_clearance: 0.0,
            link_clearance: 0.005,
        }
    }
}

/// A feasible pick: one IK branch at all three poses, joints in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickSolution {
    /// The branch index 0..8 (see `Branch::index`).
    pub branch: u32,
    /// Joints at the approach pose.
    pub approach: [f64; 6],
    /// Joints at the grasp pose.
    pub grasp: [f64; 6],
    /// Joints at the lift pose.
    pub lift: [f64; 6],
}

impl PickSolution {
    /// The joints at a pose.
    pub fn joints(&self, pose: PickPose) -> &[f64; 6] {
        match pose {
            PickPose::Approach => &self.approach,
            PickPose::Grasp => &self.grasp,
            PickPose::Lift => &self.lift,
        }
    }
}

/// A cell the pick checker cannot use.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PickError {
    /// The robot's kinematic description is invalid.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A link capsule names a chain point that does not exist.
    #[error("link `{link}`: unknown chain point `{point}`")]
    UnknownPoint {
        /// The link.
        link: String,
        /// The bad name.
        point: String,
    },
    /// A clearance is negative or not finite.
    #[error("pick parameter `{name}` = {value}: must be finite and >= 0")]
    BadParam {
        /// The parameter.
        name: &'static str,
        /// The bad value.
        value: f64,
    },
}

/// The name of a gripper part in reasons: `GRIPPER_PARTS`, with the base called `palm` so that it
/// is not confused with the arm's `base` link.
pub(crate) fn gripper_part_name(part: &str) -> &str {
    if part == "base" {
        "palm"
    } else {
        part
    }
}
