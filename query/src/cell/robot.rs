//! The arm: OPW kinematic parameters, joint limits and the link collision capsules.

use super::{read_toml, Checker, ConfigError};
use serde::Deserialize;
use std::path::Path;

/// The seven OPW parameters (Brandstötter et al.) of an ortho-parallel arm with a spherical wrist,
/// in metres, with the joint offsets and signs that map OPW angles to the robot's joint values.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OpwParameters {
    /// Shoulder offset along x.
    pub a1: f64,
    /// Elbow offset (perpendicular to the forearm).
    pub a2: f64,
    /// Lateral offset.
    pub b: f64,
    /// Shoulder height.
    pub c1: f64,
    /// Upper arm length.
    pub c2: f64,
    /// Forearm length.
    pub c3: f64,
    /// Wrist centre to flange.
    pub c4: f64,
    /// Offsets added to the OPW angles, rad (robot joint = sign * (opw + offset)).
    pub offsets: [f64; 6],
    /// Direction of each joint, +1 or -1.
    pub signs: [f64; 6],
}

/// Joint limits in radians (the file gives degrees).
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower limits, rad.
    pub min: [f64; 6],
    /// Upper limits, rad.
    pub max: [f64; 6],
}

impl JointLimits {
    /// Whether every joint is within its limits (with a tolerance of 1e-9 rad).
    pub fn contains(&self, q: &[f64; 6]) -> bool {
        (0..6).all(|i| q[i] >= self.min[i] - 1e-9 && q[i] <= self.max[i] + 1e-9)
    }
}

/// A link's collision capsule: a segment between two named points of the chain, and a radius.
///
/// Points: `base` (the robot's base origin), `shoulder` (joint 2 axis), `elbow` (joint 3 axis),
/// `wrist` (the wrist centre) and `flange` (the mounting face); `shoulder_base` is the point of the
/// J1 axis at shoulder height. Segments may be extended past their ends by `extend` metres.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinkCapsule {
    /// The link's name.
    pub name: String,
    /// The start point's name.
    pub from: String,
    /// The end point's name.
    pub to: String,
    /// Radius, m.
    pub radius: f64,
    /// Extension of the segment past both ends, m.
    #[serde(default)]
    pub extend: f64,
}

/// The names a capsule end may use.
pub const CHAIN_POINTS: [&str; 6] = ["base", "shoulder_base", "shoulder", "elbow", "wrist", "flange"];

/// The robot description (`assets/robots/*.toml`).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// The robot's name.
    pub name: String,
    /// Kinematic parameters.
    pub opw: OpwParameters,
    /// Joint limits, rad.
    pub limits: JointLimits,
    /// The home configuration, rad: among feasible IK solutions the one closest to it is chosen.
    pub home: [f64; 6],
    /// Link collision capsules.
    pub links: Vec<LinkCapsule>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    robot: RobotSection,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
    name: String,
    opw: OpwParameters,
    joint_min_deg: [f64; 6],
    joint_max_deg: [f64; 6],
    home_deg: [f64; 6],
    links: Vec<LinkCapsule>,
}

impl RobotModel {
    /// Reads and validates a robot file.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let file: RobotFile = read_toml(path)?;
        let r = file.robot;
        let mut c = Checker::new(path);
        for (name, v) in [
            ("a1", r.opw.a1),
            ("a2", r.opw.a2),
            ("b", r.opw.b),
            ("c1", r.opw.c1),
            ("c2", r.opw.c2),
            ("c3", r.opw.c3),
            ("c4", r.opw.c4),
        ] {
            c.range(&format!("robot.opw.{name}"), v, -5.0, 5.0);
        }
        for (name, v) in [("c2", r.opw.c2), ("c3", r.opw.c3)] {
            c.require(v > 0.0, &format!("robot.opw.{name}"), v, "must be positive");
        }
        for i in 0..6 {
            c.range(&format!("robot.opw.offsets[{i}]"), r.opw.offsets[i], -7.0, 7.0);
            c.require(
                r.opw.signs[i] == 1.0 || r.opw.signs[i] == -1.0,
                &format!("robot.opw.signs[{i}]"),
                r.opw.signs[i],
                "must be 1 or -1",
            );
            c.range(&format!("robot.joint_min_deg[{i}]"), r.joint_min_deg[i], -720.0, 720.0);
            c.range(&format!("robot.joint_max_deg[{i}]"), r.joint_max_deg[i], -720.0, 720.0);
            c.require(
                r.joint_min_deg[i] < r.joint_max_deg[i],
                &format!("robot.joint_max_deg[{i}]"),
                r.joint_max_deg[i],
                "must be above joint_min_deg",
            );
            c.require(
                r.home_deg[i] >= r.joint_min_deg[i] && r.home_deg[i] <= r.joint_max_deg[i],
                &format!("robot.home_deg[{i}]"),
                r.home_deg[i],
                "must be within the joint limits",
            );
        }
        for (i, link) in r.links.iter().enumerate() {
            c.range(&format!("robot.links[{i}].radius"), link.radius, 0.001, 1.0);
            c.range(&format!("robot.links[{i}].extend"), link.extend, 0.0, 1.0);
            for end in [&link.from, &link.to] {
                c.require(
                    CHAIN_POINTS.contains(&end.as_str()),
                    &format!("robot.links[{i}] ({})", link.name),
                    end,
                    "must name one of base, shoulder_base, shoulder, elbow, wrist, flange",
                );
            }
        }
        c.require(!r.links.is_empty(), "robot.links", "[]", "needs at least one capsule");
        c.finish()?;
        let rad = |d: [f64; 6]| d.map(f64::to_radians);
        Ok(RobotModel {
            name: r.name,
            opw: r.opw,
            limits: JointLimits { min: rad(r.joint_min_deg), max: rad(r.joint_max_deg) },
            home: rad(r.home_deg),
            links: r.links,
        })
    }
}
