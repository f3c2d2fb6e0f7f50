//! The parameters of the reach stage, declared once: name, default, unit, range and a sentence of
//! doc each. The declaration gives the struct, its defaults, the CLI help, the artifact's recorded
//! inputs (`describe`), the setter by name and the range check.

use super::ReachError;
use regrasp_query::pick::PickParams;

crate::declare_params! { ReachParams, REACH_PARAMS, ReachError::UnknownParam,
    yaw_samples = 8.0, "1", [1.0, 360.0], true,
        "Rotations of each plane placement about the station's vertical axis, uniform in [0, 2 pi) from 0.";
    azimuth_samples = 8.0, "1", [1.0, 360.0], true,
        "Rotations of each pin placement about the pin axis, uniform in [0, 2 pi) from 0.";
    gripper_table_clearance = 0.001, "m", [0.0, 0.1], false,
        "The robot gripper stays this far above the table at approach, grasp and lift.";
    gripper_obstacle_clearance = 0.0, "m", [0.0, 0.1], false,
        "The robot gripper stays this far from the pin, the fixed gripper and its mount.";
    link_clearance = 0.005, "m", [0.0, 0.1], false,
        "The arm's link capsules stay this far from the table, the support and the part's bounding box.";
}

impl ReachParams {
    /// Checks every value against its declaration; the first bad one is an error naming it.
    pub fn validate(&self) -> Result<(), ReachError> {
        if let Some((name, value, reason)) =
            crate::params::first_broken(REACH_PARAMS, &self.describe())
        {
            return Err(ReachError::BadParam {
                name,
                value,
                reason,
            });
        }
        Ok(())
    }

    /// The clearances as the pick checker takes them.
    pub fn pick_params(&self) -> PickParams {
        PickParams {
            gripper_table_clearance: self.gripper_table_clearance,
            gripper_obstacle_clearance: self.gripper_obstacle_clearance,
            link_clearance: self.link_clearance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_match_the_pick_defaults_and_bad_values_are_named() {
        let p = ReachParams::default();
        p.validate().unwrap();
        assert_eq!(p.pick_params(), PickParams::default());
        assert_eq!(p.describe().len(), REACH_PARAMS.len());
        for ((name, v), d) in p.describe().iter().zip(REACH_PARAMS) {
            assert_eq!((*name, *v), (d.name, d.default));
        }
        let mut q = p;
        q.set("yaw_samples", 2.5).unwrap();
        let e = q.validate().unwrap_err().to_string();
        assert!(e.contains("yaw_samples") && e.contains("2.5"), "{e}");
        let mut r = p;
        r.set("link_clearance", -0.1).unwrap();
        assert!(r
            .validate()
            .unwrap_err()
            .to_string()
            .contains("link_clearance"));
        assert!(p
            .clone()
            .set("no_such", 1.0)
            .unwrap_err()
            .to_string()
            .contains("no_such"));
    }
}
