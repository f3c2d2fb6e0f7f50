//! The trajectory as JSON: `format`, `version`, what it was made from, units, timing figures,
//! the transit warning and the waypoints.

use super::Trajectory;
use serde_json::json;

/// The `format` field of the JSON trajectory.
pub const JSON_FORMAT: &str = "regrasp-trajectory";
/// Its `version`.
pub const JSON_VERSION: u32 = 1;

impl Trajectory {
    /// The trajectory as indented JSON. Each waypoint: `time` (s), `joints` (rad), `gripper_width`
    /// (m), `action` (the segment ending there), `motion` (joint, linear, gripper), `pose` (home,
    /// approach, grasp, lift), `step` (from 1; null for the start and the return home).
    pub fn to_json(&self) -> String {
        let st = &self.settings;
        let waypoints: Vec<serde_json::Value> = self
            .waypoints
            .iter()
            .map(|w| {
                json!({
                    "time": w.time,
                    "joints": w.joints,
                    "gripper_width": w.gripper_width,
                    "action": w.segment.name(),
                    "motion": w.segment.motion().name(),
                    "pose": w.pose.name(),
                    "step": w.step.map(|i| i + 1),
                })
            })
            .collect();
        let v = json!({
            "format": JSON_FORMAT,
            "version": JSON_VERSION,
            "object": self.object,
            "supports": self.supports,
            "k": self.k,
            "regrasps": self.regrasps,
            "robot": self.robot,
            "gripper": self.gripper,
            "units": {"time": "s", "joints": "rad", "gripper_width": "m", "frame": "robot base (the plan's world)"},
            "timing": {
                "axis_speed_deg_s": st.axis_speed.map(f64::to_degrees),
                "axis_accel_deg_s2": st.axis_accel.map(f64::to_degrees),
                "speed_fraction": st.speed_fraction,
                "linear_speed_m_s": st.linear_speed,
                "min_move_s": st.min_move_s,
                "gripper_s": st.gripper_s,
                "sources": st.sources.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            },
            "warning": self.transit_sentence(),
            "duration": self.duration(),
            "waypoints": waypoints,
        });
        serde_json::to_string_pretty(&v).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}
