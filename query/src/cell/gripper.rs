//! The parallel gripper (Robotiq 2F-85): stroke, pads, and the collision boxes at a jaw width.
//!
//! Frames (DESIGN.md): the TCP sits midway between the two finger pads; z is the approach axis
//! (from the palm towards the object), y the closing axis, x = y × z. The flange (mounting face) is
//! at z = -`tcp_offset` in the TCP frame, and the whole gripper lies at z <= pad_length / 2.

use super::{read_toml, Checker, ConfigError};
use crate::math::{Pose, Vector3};
pub use crate::shapes::Obb;
use serde::Deserialize;
use std::path::Path;

/// The gripper description (`assets/grippers/*.toml`), with its collision model.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GripperModel {
    /// The gripper's name.
    pub name: String,
    /// Smallest jaw width (pad to pad), m.
    pub stroke_min: f64,
    /// Largest jaw width, m.
    pub stroke_max: f64,
    /// Distance from the flange to the TCP along the approach axis, m.
    pub tcp_offset: f64,
    /// Pad size across the closing plane (along x), m.
    pub pad_width: f64,
    /// Pad size along the approach axis (z), m.
    pub pad_length: f64,
    /// Pad thickness along the closing axis (y), m.
    pub pad_thickness: f64,
    /// Finger thickness behind the pad along y, m.
    pub finger_thickness: f64,
    /// Finger size along x, m.
    pub finger_width: f64,
    /// Base (palm) size along x, m.
    pub base_x: f64,
    /// Base size along y (the closing axis), m.
    pub base_y: f64,
    /// Base size along z, from the flange towards the fingers, m.
    pub base_z: f64,
    /// How much wider than a grasp's jaw width the gripper opens before the approach, m (each
    /// pad then clears the part by half of it); the opening is capped at `stroke_max`. A robot
    /// program commands this pre-grasp width rather than the full stroke, so that the open
    /// fingers fit beside a part lying low on the table or in a fixture.
    #[serde(default = "default_pregrasp_opening")]
    pub pregrasp_opening: f64,
}

/// The pre-grasp opening when a gripper file gives none, m.
pub const DEFAULT_PREGRASP_OPENING: f64 = 0.02;

fn default_pregrasp_opening() -> f64 {
    DEFAULT_PREGRASP_OPENING
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GripperFile {
    gripper: GripperModel,
}

/// The parts of the gripper, in the order of `GripperModel::boxes`.
pub const GRIPPER_PARTS: [&str; 5] = ["base", "finger+", "finger-", "pad+", "pad-"];

impl GripperModel {
    /// Reads and validates a gripper file.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let file: GripperFile = read_toml(path)?;
        let g = file.gripper;
        let mut c = Checker::new(path);
        c.range("gripper.stroke_min", g.stroke_min, 0.0, 0.5);
        c.range("gripper.stroke_max", g.stroke_max, 0.001, 0.5);
        c.require(
            g.stroke_min < g.stroke_max,
            "gripper.stroke_max",
            g.stroke_max,
            "must be above stroke_min",
        );
        for (name, v) in [
            ("pad_width", g.pad_width),
            ("pad_length", g.pad_length),
            ("pad_thickness", g.pad_thickness),
            ("finger_thickness", g.finger_thickness),
            ("finger_width", g.finger_width),
            ("base_x", g.base_x),
            ("base_y", g.base_y),
            ("base_z", g.base_z),
        ] {
            c.range(&format!("gripper.{name}"), v, 0.0005, 0.5);
        }
        c.range("gripper.tcp_offset", g.tcp_offset, 0.01, 1.0);
        c.range("gripper.pregrasp_opening", g.pregrasp_opening, 0.0, 0.5);
        c.require(
            g.tcp_offset > g.base_z + g.pad_length / 2.0,
            "gripper.tcp_offset",
            g.tcp_offset,
            "must exceed base_z + pad_length / 2 (the fingers need room between palm and pads)",
        );
        c.finish()?;
        Ok(g)
    }

    /// Every dimension as (name, value) pairs, for the recorded inputs of artifacts that depend on
    /// the gripper.
    pub fn describe(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("stroke_min", self.stroke_min),
            ("stroke_max", self.stroke_max),
            ("tcp_offset", self.tcp_offset),
            ("pad_width", self.pad_width),
            ("pad_length", self.pad_length),
            ("pad_thickness", self.pad_thickness),
            ("finger_thickness", self.finger_thickness),
            ("finger_width", self.finger_width),
            ("base_x", self.base_x),
            ("base_y", self.base_y),
            ("base_z", self.base_z),
            ("pregrasp_opening", self.pregrasp_opening),
        ]
    }

    /// The jaw width the gripper opens to before closing on a part of jaw width `w`: `w` plus
    /// the pre-grasp opening, capped at the stroke, m. The approach is made at this width.
    ///
    /// ```
    /// # let g: regrasp_query::cell::GripperModel = regrasp_query::cell::GripperModel::from_file(
    /// #     &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/grippers/robotiq_2f85.toml")).unwrap();
    /// assert!((g.open_width(0.03) - 0.05).abs() < 1e-12);
    /// assert_eq!(g.open_width(0.08), 0.085); // capped at the 85 mm stroke
    /// ```
    pub fn open_width(&self, w: f64) -> f64 {
        (w + self.pregrasp_opening).min(self.stroke_max)
    }

    /// The flange-to-TCP transform (`flange_T_tcp`): a shift along the approach axis.
    pub fn flange_t_tcp(&self) -> Pose {
        Pose::translation(0.0, 0.0, self.tcp_offset)
    }

    /// z of the palm face (the base's face towards the fingers) in the TCP frame.
    pub fn palm_z(&self) -> f64 {
        -self.tcp_offset + self.base_z
    }

    /// The collision boxes in the TCP frame at jaw width `w` (pad to pad), in the order of
    /// [`GRIPPER_PARTS`]: base, the two fingers (from the palm to the pad tips, behind the pads)
    /// and the two pads (their inner faces at y = ±w/2).
    pub fn boxes(&self, w: f64) -> [Obb; 5] {
        let h = self.pad_length / 2.0;
        let base = Obb::from_min_max(
            Vector3::new(-self.base_x / 2.0, -self.base_y / 2.0, -self.tcp_offset),
            Vector3::new(self.base_x / 2.0, self.base_y / 2.0, self.palm_z()),
        );
        let finger = |s: f64| {
            let y0 = w / 2.0 + self.pad_thickness;
            let y1 = y0 + self.finger_thickness;
            let (lo, hi) = if s > 0.0 { (y0, y1) } else { (-y1, -y0) };
            Obb::from_min_max(
                Vector3::new(-self.finger_width / 2.0, lo, self.palm_z()),
                Vector3::new(self.finger_width / 2.0, hi, h),
            )
        };
        let pad = |s: f64| {
            let (lo, hi) = if s > 0.0 {
                (w / 2.0, w / 2.0 + self.pad_thickness)
            } else {
                (-w / 2.0 - self.pad_thickness, -w / 2.0)
            };
            Obb::from_min_max(
                Vector3::new(-self.pad_width / 2.0, lo, -h),
                Vector3::new(self.pad_width / 2.0, hi, h),
            )
        };
        [base, finger(1.0), finger(-1.0), pad(1.0), pad(-1.0)]
    }
}
