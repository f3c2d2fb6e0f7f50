//! The timing and tool-load figures of an export: the arm's axis speeds and the gripper's
//! actuation time, mass and centre of gravity.
//!
//! They live in optional files beside the robot and gripper descriptions, named after them with
//! `.motion.toml` (`assets/robots/irb140.motion.toml`, `assets/grippers/robotiq_2f85.motion.toml`),
//! not in the descriptions themselves: the robot and gripper files are part of the cell digest that
//! every artifact and the graph database record, so a field added there would make every database
//! built before it refuse the cell, while these figures change no grasp, reach or graph. A missing
//! file, or a missing field, takes the default below (the IRB140's and the 2F-85's datasheets).

use super::ExportError;
use crate::cell::Cell;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The IRB140's maximum axis speeds, deg/s (ABB product specification IRB 140: axes 1 and 2
/// 200, axis 3 260, axes 4 and 5 360, axis 6 450).
pub const IRB140_AXIS_SPEED_DEG_S: [f64; 6] = [200.0, 200.0, 260.0, 360.0, 360.0, 450.0];
/// The fraction of the axis speeds a joint move is timed at. A quarter: the timing ignores
/// accelerations, and the transits are not collision-checked (issue 19), so they run slowly
/// enough to be watched and stopped.
pub const DEFAULT_SPEED_FRACTION: f64 = 0.25;
/// The axis accelerations, deg/s²: not in ABB's product specification (the controller's
/// motion planner sets them per payload), so a conservative assumption: each axis reaches its
/// full speed in 0.25 s (four times the axis speed per second).
pub const DEFAULT_AXIS_ACCEL_DEG_S2: [f64; 6] = [800.0, 800.0, 1040.0, 1440.0, 1440.0, 1800.0];
/// The TCP speed of the linear approach, lift, lower and retreat moves, m/s.
pub const DEFAULT_LINEAR_SPEED: f64 = 0.1;
/// The shortest timed move, s (a move of almost no travel still starts and stops).
pub const DEFAULT_MIN_MOVE_S: f64 = 0.2;
/// One gripper opening or closing, s: the 2F-85's full 85 mm stroke at its highest closing speed
/// of 150 mm/s takes 0.57 s (Robotiq 2F-85 datasheet: 20 to 150 mm/s), rounded up.
pub const DEFAULT_GRIPPER_S: f64 = 0.6;
/// The 2F-85's mass, kg (Robotiq datasheet: 0.925 kg).
pub const DEFAULT_GRIPPER_MASS: f64 = 0.925;

/// The figures an export is timed and tooled with.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSettings {
    /// Maximum speed of each axis, rad/s.
    pub axis_speed: [f64; 6],
    /// Maximum acceleration of each axis, rad/s² (joint moves are trapezoidal, rest to rest).
    pub axis_accel: [f64; 6],
    /// Fraction of `axis_speed` a joint move runs at, in (0, 1].
    pub speed_fraction: f64,
    /// TCP speed of the linear moves, m/s.
    pub linear_speed: f64,
    /// Shortest duration of a move, s.
    pub min_move_s: f64,
    /// Duration of one gripper opening or closing, s.
    pub gripper_s: f64,
    /// The gripper's mass, kg (the RAPID tool load).
    pub gripper_mass: f64,
    /// The gripper's centre of gravity in the flange frame, m. Default: the centre of the
    /// gripper's base box on the flange axis (`base_z / 2`), where its motor and gearbox are.
    pub gripper_cog: [f64; 3],
    /// The files read (none when every figure is a default).
    pub sources: Vec<PathBuf>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RobotMotionFile {
    #[serde(default)]
    motion: RobotMotion,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RobotMotion {
    axis_speed_deg_s: Option<[f64; 6]>,
    axis_accel_deg_s2: Option<[f64; 6]>,
    speed_fraction: Option<f64>,
    linear_speed: Option<f64>,
    min_move_s: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GripperMotionFile {
    #[serde(default)]
    motion: GripperMotion,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GripperMotion {
    actuation_s: Option<f64>,
    mass: Option<f64>,
    cog: Option<[f64; 3]>,
}

/// The optional motion file beside a description file: `dir/name.toml` -> `dir/name.motion.toml`.
pub fn motion_path(description: &Path) -> PathBuf {
    let stem = description
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    description.with_file_name(format!("{stem}.motion.toml"))
}

fn read<T: serde::de::DeserializeOwned + Default>(path: &Path) -> Result<Option<T>, ExportError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(ExportError::Settings {
                path: path.to_path_buf(),
                message: format!("cannot read: {e}"),
            })
        }
    };
    toml::from_str(&text)
        .map(Some)
        .map_err(|e| ExportError::Settings {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })
}

impl MotionSettings {
    /// The defaults, for a gripper whose base box is `base_z` deep.
    pub fn defaults(base_z: f64) -> MotionSettings {
        MotionSettings {
            axis_speed: IRB140_AXIS_SPEED_DEG_S.map(f64::to_radians),
            axis_accel: DEFAULT_AXIS_ACCEL_DEG_S2.map(f64::to_radians),
            speed_fraction: DEFAULT_SPEED_FRACTION,
            linear_speed: DEFAULT_LINEAR_SPEED,
            min_move_s: DEFAULT_MIN_MOVE_S,
            gripper_s: DEFAULT_GRIPPER_S,
            gripper_mass: DEFAULT_GRIPPER_MASS,
            gripper_cog: [0.0, 0.0, base_z / 2.0],
            sources: Vec::new(),
        }
    }

    /// The settings of a cell: the motion files beside its robot and gripper files where they
    /// exist, the defaults for what they do not give. A value out of range is an error naming the
    /// file, the field and the value.
    pub fn for_cell(cell: &Cell) -> Result<MotionSettings, ExportError> {
        let mut s = MotionSettings::defaults(cell.gripper.base_z);
        let robot_file = motion_path(&cell.robot_path);
        if let Some(RobotMotionFile { motion: m }) = read::<RobotMotionFile>(&robot_file)? {
            let bad = |field: &str, value: String, reason: &str| ExportError::Settings {
                path: robot_file.clone(),
                message: format!("field `motion.{field}` = {value}: {reason}"),
            };
            if let Some(v) = m.axis_speed_deg_s {
                if let Some(i) =
                    (0..6).find(|&i| !(v[i].is_finite() && v[i] > 0.0 && v[i] <= 3600.0))
                {
                    return Err(bad(
                        &format!("axis_speed_deg_s[{i}]"),
                        v[i].to_string(),
                        "must be within (0, 3600] deg/s",
                    ));
                }
                s.axis_speed = v.map(f64::to_radians);
            }
            if let Some(v) = m.axis_accel_deg_s2 {
                if let Some(i) =
                    (0..6).find(|&i| !(v[i].is_finite() && v[i] > 0.0 && v[i] <= 100_000.0))
                {
                    return Err(bad(
                        &format!("axis_accel_deg_s2[{i}]"),
                        v[i].to_string(),
                        "must be within (0, 100000] deg/s²",
                    ));
                }
                s.axis_accel = v.map(f64::to_radians);
            }
            if let Some(v) = m.speed_fraction {
                if !(v > 0.0 && v <= 1.0) {
                    return Err(bad(
                        "speed_fraction",
                        v.to_string(),
                        "must be within (0, 1]",
                    ));
                }
                s.speed_fraction = v;
            }
            if let Some(v) = m.linear_speed {
                if !(v > 0.0 && v <= 5.0) {
                    return Err(bad(
                        "linear_speed",
                        v.to_string(),
                        "must be within (0, 5] m/s",
                    ));
                }
                s.linear_speed = v;
            }
            if let Some(v) = m.min_move_s {
                if !(0.001..=60.0).contains(&v) {
                    return Err(bad(
                        "min_move_s",
                        v.to_string(),
                        "must be within [0.001, 60] s",
                    ));
                }
                s.min_move_s = v;
            }
            s.sources.push(robot_file.clone());
        }
        let gripper_file = motion_path(&cell.gripper_path);
        if let Some(GripperMotionFile { motion: m }) = read::<GripperMotionFile>(&gripper_file)? {
            let bad = |field: &str, value: String, reason: &str| ExportError::Settings {
                path: gripper_file.clone(),
                message: format!("field `motion.{field}` = {value}: {reason}"),
            };
            if let Some(v) = m.actuation_s {
                if !(0.001..=60.0).contains(&v) {
                    return Err(bad(
                        "actuation_s",
                        v.to_string(),
                        "must be within [0.001, 60] s",
                    ));
                }
                s.gripper_s = v;
            }
            if let Some(v) = m.mass {
                // RAPID refuses a tool load of zero mass for a tool the robot holds.
                if !(v > 0.0 && v <= 100.0) {
                    return Err(bad("mass", v.to_string(), "must be within (0, 100] kg"));
                }
                s.gripper_mass = v;
            }
            if let Some(v) = m.cog {
                if let Some(i) = (0..3).find(|&i| !(v[i].is_finite() && v[i].abs() <= 1.0)) {
                    return Err(bad(
                        &format!("cog[{i}]"),
                        v[i].to_string(),
                        "must be within [-1, 1] m",
                    ));
                }
                s.gripper_cog = v;
            }
            s.sources.push(gripper_file);
        }
        Ok(s)
    }

    /// The duration of a joint move from `a` to `b`, s: rest to rest, each joint on a
    /// trapezoidal profile at `speed_fraction` of its axis speed and its full acceleration, all
    /// synchronised to the slowest (`crate::motion::timing`); at least `min_move_s`.
    pub fn joint_move_s(&self, a: &[f64; 6], b: &[f64; 6]) -> f64 {
        let speed = self.axis_speed.map(|v| v * self.speed_fraction);
        crate::motion::timing::segment_s(a, b, &speed, &self.axis_accel).max(self.min_move_s)
    }
}
