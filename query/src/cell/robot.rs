//! The arm: OPW kinematic parameters, joint limits and the link collision capsules.

use super::robot_files::{self, RobotFileError};
use super::{read_toml, Checker, ConfigError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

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
pub const CHAIN_POINTS: [&str; 6] = [
    "base",
    "shoulder_base",
    "shoulder",
    "elbow",
    "wrist",
    "flange",
];

/// The robot description (`assets/robots/*.toml`), its kinematics given in the file, by a URDF
/// or by an OPW YAML file (see [`super::robot_files`]).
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

/// `[robot]`: the kinematics in exactly one of `opw`, `urdf` and `opw_yaml`; the limits from the
/// URDF when there is one, otherwise here.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
    name: String,
    opw: Option<OpwParameters>,
    urdf: Option<PathBuf>,
    base_link: Option<String>,
    tool_link: Option<String>,
    opw_yaml: Option<PathBuf>,
    joint_min_deg: Option<[f64; 6]>,
    joint_max_deg: Option<[f64; 6]>,
    home_deg: [f64; 6],
    links: Vec<LinkCapsule>,
}

/// A file the robot file names, read by `read`: a file that cannot be read is the field's fault
/// (named with the robot file); any other error is the named file's own.
fn named_file<T>(
    robot: &Path,
    field: &str,
    file: &Path,
    read: impl FnOnce(&Path) -> Result<T, RobotFileError>,
) -> Result<T, ConfigError> {
    read(file).map_err(|e| match e {
        RobotFileError::Io { source, .. } => ConfigError::OutOfRange {
            path: robot.to_path_buf(),
            field: field.to_string(),
            value: file.display().to_string(),
            reason: format!("cannot read that file: {source}"),
        },
        other => ConfigError::RobotFile(other),
    })
}

/// The range checks of OPW parameters, each field named by `field` ("a1", "offsets[2]", ...).
fn check_opw(c: &mut Checker<'_>, opw: &OpwParameters, field: impl Fn(&str) -> String) {
    for (name, v) in [
        ("a1", opw.a1),
        ("a2", opw.a2),
        ("b", opw.b),
        ("c1", opw.c1),
        ("c2", opw.c2),
        ("c3", opw.c3),
        ("c4", opw.c4),
    ] {
        c.range(&field(name), v, -5.0, 5.0);
    }
    for (name, v) in [("c2", opw.c2), ("c3", opw.c3)] {
        c.require(v > 0.0, &field(name), v, "must be positive");
    }
    for i in 0..6 {
        c.range(&field(&format!("offsets[{i}]")), opw.offsets[i], -7.0, 7.0);
        c.require(
            opw.signs[i] == 1.0 || opw.signs[i] == -1.0,
            &field(&format!("signs[{i}]")),
            opw.signs[i],
            "must be 1 or -1",
        );
    }
}

impl RobotModel {
    /// Reads and validates a robot file, and the URDF or OPW YAML file it names (relative to its
    /// folder) when it takes its kinematics from one (see [`super::robot_files`]).
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let file: RobotFile = read_toml(path)?;
        let r = file.robot;
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut c = Checker::new(path);
        let given: Vec<&str> = [
            ("robot.opw", r.opw.is_some()),
            ("robot.urdf", r.urdf.is_some()),
            ("robot.opw_yaml", r.opw_yaml.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, there)| there.then_some(name))
        .collect();
        c.require(
            given.len() == 1,
            "robot",
            if given.is_empty() { "none given".to_string() } else { given.join(" and ") },
            "needs its kinematics from exactly one of `robot.opw`, `robot.urdf` and `robot.opw_yaml`",
        );
        for (field, there) in [
            ("robot.base_link", r.base_link.is_some()),
            ("robot.tool_link", r.tool_link.is_some()),
        ] {
            c.require(
                !there || r.urdf.is_some(),
                field,
                "given",
                "names a URDF link: only with `robot.urdf`",
            );
        }
        for (field, there) in [
            ("robot.joint_min_deg", r.joint_min_deg.is_some()),
            ("robot.joint_max_deg", r.joint_max_deg.is_some()),
        ] {
            match r.urdf {
                Some(_) => c.require(
                    !there,
                    field,
                    "given",
                    "not with `robot.urdf`: the joint limits come from the URDF's <limit>s",
                ),
                None => c.require(
                    there,
                    field,
                    "missing",
                    "required unless `robot.urdf` gives the joint limits",
                ),
            }
        }
        c.finish()?;
        let mut c = Checker::new(path);
        let (opw, limits) = if let Some(opw) = r.opw {
            check_opw(&mut c, &opw, |f| format!("robot.opw.{f}"));
            (opw, None)
        } else if let Some(file) = &r.opw_yaml {
            let yaml = dir.join(file);
            let opw = named_file(path, "robot.opw_yaml", &yaml, robot_files::read_opw_yaml)?;
            let mut y = Checker::new(&yaml);
            check_opw(&mut y, &opw, |f| match f.split_once('[') {
                Some(("offsets", i)) => format!("opw_kinematics_joint_offsets[{i}"),
                Some((_, i)) => format!("opw_kinematics_joint_sign_corrections[{i}"),
                None => format!("opw_kinematics_geometric_parameters.{f}"),
            });
            y.finish()?;
            (opw, None)
        } else {
            let urdf = dir.join(r.urdf.as_ref().expect("one source is given"));
            let arm = named_file(path, "robot.urdf", &urdf, |u| {
                robot_files::read_urdf(u, r.base_link.as_deref(), r.tool_link.as_deref())
            })?;
            let mut u = Checker::new(&urdf);
            check_opw(&mut u, &arm.opw, |f| {
                format!("OPW {f} (derived from the joint chain)")
            });
            for j in &arm.chain.joints {
                let bound = 720f64.to_radians();
                u.range(
                    &format!("joint `{}` <limit lower>", j.name),
                    j.lower,
                    -bound,
                    bound,
                );
                u.range(
                    &format!("joint `{}` <limit upper>", j.name),
                    j.upper,
                    -bound,
                    bound,
                );
            }
            u.finish()?;
            (arm.opw, Some(arm.limits))
        };
        let rad = |d: [f64; 6]| d.map(f64::to_radians);
        let limits = match limits {
            Some(l) => l,
            None => {
                let (min, max) = (
                    r.joint_min_deg.expect("checked above"),
                    r.joint_max_deg.expect("checked above"),
                );
                for i in 0..6 {
                    c.range(&format!("robot.joint_min_deg[{i}]"), min[i], -720.0, 720.0);
                    c.range(&format!("robot.joint_max_deg[{i}]"), max[i], -720.0, 720.0);
                    c.require(
                        min[i] < max[i],
                        &format!("robot.joint_max_deg[{i}]"),
                        max[i],
                        "must be above joint_min_deg",
                    );
                }
                JointLimits {
                    min: rad(min),
                    max: rad(max),
                }
            }
        };
        let home = rad(r.home_deg);
        // Joint i of four parallel arrays, and its index in the message: clearer than a zip.
        #[allow(clippy::needless_range_loop)]
        for i in 0..6 {
            c.require(
                home[i] >= limits.min[i] && home[i] <= limits.max[i],
                &format!("robot.home_deg[{i}]"),
                r.home_deg[i],
                &format!(
                    "must be within the joint limits ({} to {} deg)",
                    limits.min[i].to_degrees(),
                    limits.max[i].to_degrees()
                ),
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
        c.require(
            !r.links.is_empty(),
            "robot.links",
            "[]",
            "needs at least one capsule",
        );
        c.finish()?;
        Ok(RobotModel {
            name: r.name,
            opw,
            limits,
            home,
            links: r.links,
        })
    }
}
