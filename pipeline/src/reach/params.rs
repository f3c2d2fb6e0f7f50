//! The parameters of the reach stage, declared once: name, default, unit, range and a sentence of
//! doc each. The declaration gives the struct, its defaults, the CLI help, the artifact's recorded
//! inputs (`describe`), the setter by name and the range check.

use super::ReachError;
use regrasp_query::pick::PickParams;

/// One declared parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachParamDecl {
    /// The name (the struct field and the `--param` key).
    pub name: &'static str,
    /// The default value, in `unit`.
    pub default: f64,
    /// The unit ("m", or "1" for a count).
    pub unit: &'static str,
    /// The smallest allowed value.
    pub min: f64,
    /// The largest allowed value.
    pub max: f64,
    /// Whether the value must be a whole number.
    pub whole: bool,
    /// What it does.
    pub doc: &'static str,
}

macro_rules! reach_params {
    ($( $name:ident = $default:expr, $unit:literal, [$min:expr, $max:expr], $whole:expr, $doc:literal; )*) => {
        /// The parameters of the reach stage; see [`REACH_PARAMS`] for units and ranges.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct ReachParams {
            $( #[doc = $doc] #[doc = concat!(" Unit: ", $unit, ".")] pub $name: f64, )*
        }

        impl Default for ReachParams {
            fn default() -> Self {
                ReachParams { $( $name: $default, )* }
            }
        }

        /// Every parameter of the reach stage, in declaration order.
        pub const REACH_PARAMS: &[ReachParamDecl] = &[
            $( ReachParamDecl {
                name: stringify!($name), default: $default, unit: $unit, min: $min, max: $max, whole: $whole, doc: $doc,
            }, )*
        ];

        impl ReachParams {
            /// The (name, value) pairs to record in the artifact, in declaration order.
            pub fn describe(&self) -> Vec<(&'static str, f64)> {
                vec![ $( (stringify!($name), self.$name), )* ]
            }

            /// Sets the parameter `name`; an unknown name is an error naming it.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), ReachError> {
                match name {
                    $( stringify!($name) => self.$name = value, )*
                    _ => return Err(ReachError::UnknownParam { name: name.to_string() }),
                }
                Ok(())
            }
        }
    };
}

reach_params! {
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
    /// Checks every value against its declared range; the first bad one is an error naming it.
    pub fn validate(&self) -> Result<(), ReachError> {
        for ((name, value), d) in self.describe().into_iter().zip(REACH_PARAMS) {
            let whole_ok = !d.whole || value.fract() == 0.0;
            if !(value.is_finite() && value >= d.min && value <= d.max && whole_ok) {
                let kind = if d.whole { "a whole number" } else { "a value" };
                return Err(ReachError::BadParam {
                    name,
                    value,
                    reason: format!("must be {kind} within [{}, {}] {}", d.min, d.max, d.unit),
                });
            }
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
        assert!(r.validate().unwrap_err().to_string().contains("link_clearance"));
        assert!(p.clone().set("no_such", 1.0).unwrap_err().to_string().contains("no_such"));
    }
}
