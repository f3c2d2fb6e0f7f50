//! Forward and analytic inverse kinematics of an OPW arm (ortho-parallel basis, spherical wrist).
//!
//! The parameterisation and the angle conventions are those of Brandstötter, Angerer and Hofbaur
//! (2014), "An analytical solution of the inverse kinematics problem of industrial serial
//! manipulators with an ortho-parallel basis and a spherical wrist", as implemented by ROS-Industrial
//! `opw_kinematics`:
//!
//! - OPW angles θ relate to the robot's joint values q by `q = sign * (θ + offset)`.
//! - The wrist centre in the arm plane (the base frame turned by θ1 about z) is
//!   `(a1 + c2 sin θ2 + k sin(θ2 + θ3 + ψ3), b, c1 + c2 cos θ2 + k cos(θ2 + θ3 + ψ3))` with
//!   `k = hypot(a2, c3)` and `ψ3 = atan2(a2, c3)`.
//! - The flange orientation is `Rz(θ1) Ry(θ2 + θ3) Rz(θ4) Ry(θ5) Rz(θ6)`; the flange sits `c4` along
//!   its own z axis (the tool approach direction) from the wrist centre.
//!
//! For the ABB IRB140 (`assets/robots/irb140.toml`) all joints at zero put the flange at
//! (0.515, 0, 0.712) with its z axis along base +x and its x axis along base -z (ABB's `tool0`).
//!
//! ```
//! use regrasp_query::cell::RobotModel;
//! use regrasp_query::kinematics::Arm;
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/irb140.toml");
//! let arm = Arm::from_model(&RobotModel::from_file(&path).unwrap()).unwrap();
//! let q = [0.3, 0.2, -0.4, 0.5, 0.6, -0.7];
//! let target = arm.fk(&q);
//! let solutions = arm.ik(&target);
//! let best = solutions.closest_to(&q).unwrap();
//! assert!(best.joints.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
//! ```

mod chain;
mod fk;
mod ik;
mod solutions;

#[cfg(test)]
mod ik_tests;

pub use chain::{ChainPoint, ChainPoints};
pub use ik::ALL_BRANCHES;
pub use solutions::{
    closest_to, Branch, Elbow, IkFailure, IkSolution, IkSolutions, Shoulder, Wrist, MAX_SOLUTIONS,
};

use crate::cell::{JointLimits, OpwParameters, RobotModel};

/// An invalid kinematic description (a value that would make the kinematics meaningless).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// A parameter is not finite or outside its domain.
    #[error("kinematic parameter `{name}` = {value}: {reason}")]
    BadParameter {
        /// The parameter, e.g. `opw.c2` or `limits.min[3]`.
        name: String,
        /// The bad value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
}

/// An OPW arm: kinematic parameters and joint limits, ready for FK and IK.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    opw: OpwParameters,
    limits: JointLimits,
    /// `hypot(a2, c3)`: distance from the elbow axis to the wrist centre.
    k: f64,
    /// `atan2(a2, c3)`: the forearm's angular offset.
    psi3: f64,
}

impl Arm {
    /// Builds an arm from OPW parameters and joint limits (radians).
    ///
    /// Fails naming the parameter when a value is not finite, when `c2` or `hypot(a2, c3)` is not
    /// positive, when a sign is not ±1, or when a lower limit is not below its upper limit or
    /// the range spans more than four turns.
    pub fn new(opw: OpwParameters, limits: JointLimits) -> Result<Arm, KinematicsError> {
        let bad = |name: &str, value: f64, reason: &'static str| {
            Err(KinematicsError::BadParameter {
                name: name.to_string(),
                value,
                reason,
            })
        };
        let lengths = [
            ("opw.a1", opw.a1),
            ("opw.a2", opw.a2),
            ("opw.b", opw.b),
            ("opw.c1", opw.c1),
            ("opw.c2", opw.c2),
            ("opw.c3", opw.c3),
            ("opw.c4", opw.c4),
        ];
        for (name, v) in lengths {
            if !v.is_finite() {
                return bad(name, v, "must be finite");
            }
        }
        if opw.c2 <= 0.0 {
            return bad("opw.c2", opw.c2, "must be positive");
        }
        let k = opw.a2.hypot(opw.c3);
        if k <= 0.0 {
            return bad("opw.c3", opw.c3, "hypot(a2, c3) must be positive");
        }
        for i in 0..6 {
            if !opw.offsets[i].is_finite() {
                return bad(
                    &format!("opw.offsets[{i}]"),
                    opw.offsets[i],
                    "must be finite",
                );
            }
            if opw.signs[i] != 1.0 && opw.signs[i] != -1.0 {
                return bad(&format!("opw.signs[{i}]"), opw.signs[i], "must be 1 or -1");
            }
            if !limits.min[i].is_finite() {
                return bad(&format!("limits.min[{i}]"), limits.min[i], "must be finite");
            }
            if !(limits.max[i].is_finite() && limits.max[i] > limits.min[i]) {
                return bad(
                    &format!("limits.max[{i}]"),
                    limits.max[i],
                    "must be finite and above min",
                );
            }
            // IK keeps at most five ±2π copies of a joint: a range of four turns.
            if limits.max[i] - limits.min[i] > 4.0 * std::f64::consts::TAU {
                return bad(
                    &format!("limits.max[{i}]"),
                    limits.max[i],
                    "range must not exceed 4 turns",
                );
            }
        }
        let psi3 = opw.a2.atan2(opw.c3);
        Ok(Arm {
            opw,
            limits,
            k,
            psi3,
        })
    }

    /// Builds the arm of a robot description.
    pub fn from_model(model: &RobotModel) -> Result<Arm, KinematicsError> {
        Arm::new(model.opw.clone(), model.limits.clone())
    }

    /// The OPW parameters.
    pub fn opw(&self) -> &OpwParameters {
        &self.opw
    }

    /// The joint limits, rad.
    pub fn limits(&self) -> &JointLimits {
        &self.limits
    }

    /// Robot joint values to OPW angles: `θ = sign * q - offset`.
    pub fn to_opw(&self, q: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| q[i] * self.opw.signs[i] - self.opw.offsets[i])
    }

    /// OPW angles to robot joint values: `q = sign * (θ + offset)` (not wrapped).
    pub fn from_opw(&self, theta: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| self.joint_from_opw(i, theta[i]))
    }

    /// [`Arm::from_opw`] of joint `i` alone.
    pub(super) fn joint_from_opw(&self, i: usize, theta: f64) -> f64 {
        self.opw.signs[i] * (theta + self.opw.offsets[i])
    }

    /// The OPW branch a joint vector lies in, read from the joint values alone.
    ///
    /// Shoulder: `Front` when the wrist centre is on the +x side of the arm plane (the turned J1
    /// frame). Elbow: `Up` when `sin(θ3 + ψ3) >= 0`. Wrist: `NoFlip` when `sin θ5 >= 0`. These are the
    /// tags `ik` gives its solutions (at a singularity both tags describe the same pose).
    pub fn branch_of(&self, q: &[f64; 6]) -> Branch {
        let t = self.to_opw(q);
        let phi = t[2] + self.psi3;
        let cx1 = self.opw.a1 + self.opw.c2 * t[1].sin() + self.k * (t[1] + phi).sin();
        Branch {
            shoulder: if cx1 >= 0.0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            elbow: if phi.sin() >= 0.0 {
                Elbow::Up
            } else {
                Elbow::Down
            },
            wrist: if t[4].sin() >= 0.0 {
                Wrist::NoFlip
            } else {
                Wrist::Flip
            },
        }
    }
}

/// The reference arm of the tests (`assets/robots/irb140.toml`).
#[cfg(test)]
pub(crate) fn irb140() -> Arm {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/irb140.toml");
    Arm::from_model(&RobotModel::from_file(&path).unwrap()).unwrap()
}
