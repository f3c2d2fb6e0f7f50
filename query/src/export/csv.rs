//! The trajectory as CSV: `#` comment lines (what it is, units, the transit warning), a header
//! row, one waypoint a row. Numbers are written in Rust's shortest round-trip form, so reading
//! them back gives the same `f64`s. Read it with `pandas.read_csv(path, comment="#")`.

use super::Trajectory;
use std::fmt::Write;

/// The header row.
pub const CSV_HEADER: &str =
    "time_s,j1_rad,j2_rad,j3_rad,j4_rad,j5_rad,j6_rad,gripper_width_m,action,motion,pose,step";

impl Trajectory {
    /// The trajectory as CSV text (see the module documentation of `export`). `step` counts from
    /// 1 and is empty for the start and the return home.
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        for line in self.header_lines() {
            let _ = writeln!(s, "# {line}");
        }
        let _ = writeln!(s, "{CSV_HEADER}");
        for w in &self.waypoints {
            let _ = write!(s, "{}", w.time);
            for q in &w.joints {
                let _ = write!(s, ",{q}");
            }
            let step = w.step.map(|i| (i + 1).to_string()).unwrap_or_default();
            let _ = writeln!(
                s,
                ",{},{},{},{},{}",
                w.gripper_width,
                w.segment.name(),
                w.segment.motion().name(),
                w.pose.name(),
                step
            );
        }
        s
    }

    /// The lines that open every file: what the trajectory is, its units and timing, the
    /// transit warning.
    pub fn header_lines(&self) -> Vec<String> {
        let st = &self.settings;
        let speeds: Vec<String> = st
            .axis_speed
            .iter()
            .map(|v| format!("{:.0}", v.to_degrees()))
            .collect();
        vec![
            format!(
                "regrasp trajectory: object {}, supports {}, k {}, regrasps {}; robot {}, gripper {}",
                self.object, self.supports, self.k, self.regrasps, self.robot, self.gripper
            ),
            "units: time s, joints rad, gripper width m (pad to pad); world frame = robot base frame".to_string(),
            format!(
                "timing: joint moves rest to rest at {} x the axis speeds [{}] deg/s and the accelerations [{}] deg/s^2, linear moves at most {} m/s, at least {} s a move, {} s a gripper action",
                st.speed_fraction,
                speeds.join(", "),
                st.axis_accel
                    .iter()
                    .map(|v| format!("{:.0}", v.to_degrees()))
                    .collect::<Vec<_>>()
                    .join(", "),
                st.linear_speed,
                st.min_move_s,
                st.gripper_s
            ),
            format!("transits: {}", self.transit_sentence()),
        ]
    }
}
