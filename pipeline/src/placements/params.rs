//! The parameters of the placement stage, declared once: name, default, unit and a sentence of doc
//! each. The same declaration gives the struct, its defaults, the CLI help (`DECLARATIONS`), the
//! artifact's recorded inputs (`describe`), the setter by name (`set`) and the range check.

use super::PlacementError;

/// One declared parameter, for help texts and recorded inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDecl {
    /// The parameter's name (the struct field and the CLI key).
    pub name: &'static str,
    /// The default value, in `unit`.
    pub default: f64,
    /// The unit ("m", "deg", "1" for a plain number).
    pub unit: &'static str,
    /// The smallest allowed value.
    pub min: f64,
    /// The largest allowed value.
    pub max: f64,
    /// What the parameter does.
    pub doc: &'static str,
}

macro_rules! placement_params {
    ($( $name:ident = $default:expr, $unit:literal, [$min:expr, $max:expr], $doc:literal; )*) => {
        /// The parameters of the placement stage; see [`DECLARATIONS`] for units and ranges.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct PlacementParams {
            $( #[doc = $doc] #[doc = concat!(" Unit: ", $unit, ".")] pub $name: f64, )*
        }

        impl Default for PlacementParams {
            fn default() -> Self {
                PlacementParams { $( $name: $default, )* }
            }
        }

        /// Every parameter of the placement stage, in declaration order.
        pub const DECLARATIONS: &[ParamDecl] = &[
            $( ParamDecl {
                name: stringify!($name), default: $default, unit: $unit, min: $min, max: $max, doc: $doc,
            }, )*
        ];

        impl PlacementParams {
            /// The (name, value) pairs to record in the artifact, in declaration order.
            pub fn describe(&self) -> Vec<(&'static str, f64)> {
                vec![ $( (stringify!($name), self.$name), )* ]
            }

            /// Sets the parameter `name` to `value`; an unknown name is an error naming it.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), PlacementError> {
                match name {
                    $( stringify!($name) => self.$name = value, )*
                    _ => return Err(PlacementError::UnknownParam { name: name.to_string() }),
                }
                Ok(())
            }
        }
    };
}

placement_params! {
    plane_min_margin = 0.05, "1", [0.0, 10.0],
        "Least stability margin of a plane placement: distance from the projected centre of mass to the facet boundary over the height of the centre of mass.";
    facet_offset = 1e-6, "m", [0.0, 1e-3],
        "Largest distance of a hull vertex from a facet's plane for it to belong to the facet (merges coplanar hull triangles).";
    pin_tilt_min = 5.0, "deg", [0.1, 89.0],
        "Smallest tilt of a facet about one of its edges when leaning against the pin.";
    pin_tilt_max = 80.0, "deg", [0.1, 179.0],
        "Largest tilt of a facet about one of its edges when leaning against the pin.";
    pin_tilt_step = 15.0, "deg", [0.1, 90.0],
        "Step of the sampled tilts (15 deg keeps the pin graph to a few hundred nodes per part; finer steps add near-copies).";
    pin_min_edge_angle = 20.0, "deg", [0.0, 90.0],
        "A hull edge the part stands on must join facets whose normals differ by at least this; blunter edges approximate a curved surface (a tessellated shank or rim), on which the real part would roll.";
    pin_azimuth_step = 20.0, "deg", [1.0, 90.0],
        "Step of the sampled directions from the object to the pin, within 90 deg either side of the side the object falls to.";
    pin_cone_sides = 8.0, "1", [3.0, 64.0],
        "Sides of the linearised friction cones (inscribed pyramids).";
    pin_safety_factor = 1.5, "1", [1.0, 100.0],
        "Both friction coefficients are divided by this and equilibrium must still hold.";
    pin_top_margin = 0.001, "m", [0.0, 0.1],
        "A pin contact must be at least this far below the pin top (a contact on the rim does not count).";
    pin_duplicate_distance = 0.01, "m", [0.0, 0.1],
        "Pin placements whose positions differ by less than this and rotations by less than pin_duplicate_angle are one.";
    pin_duplicate_angle = 10.0, "deg", [0.0, 45.0],
        "Rotation part of the pin placement duplicate test.";
    held_table_clearance = 0.002, "m", [0.0, 0.5],
        "A part held by the fixed gripper must stay this far above the table.";
    grasp_table_clearance = 0.001, "m", [0.0, 0.1],
        "The robot gripper (closed, open, and on its approach) must stay this far above the table.";
    pad_clearance = 0.003, "m", [0.0, 0.1],
        "The robot's pads must stay this far from the fixed gripper's pads.";
}

impl PlacementParams {
    /// Checks every value against its declared range, and the tilt range; the first bad value is
    /// an error naming the parameter.
    pub fn validate(&self) -> Result<(), PlacementError> {
        for ((name, value), decl) in self.describe().into_iter().zip(DECLARATIONS) {
            if !(value.is_finite() && value >= decl.min && value <= decl.max) {
                return Err(PlacementError::BadParam {
                    name,
                    value,
                    reason: format!("must be within [{}, {}] {}", decl.min, decl.max, decl.unit),
                });
            }
        }
        if self.pin_tilt_max < self.pin_tilt_min {
            return Err(PlacementError::BadParam {
                name: "pin_tilt_max",
                value: self.pin_tilt_max,
                reason: format!("must not be below pin_tilt_min = {}", self.pin_tilt_min),
            });
        }
        if self.pin_cone_sides.fract() != 0.0 {
            return Err(PlacementError::BadParam {
                name: "pin_cone_sides",
                value: self.pin_cone_sides,
                reason: "must be a whole number".into(),
            });
        }
        Ok(())
    }

    /// The sampled tilts, rad, from `pin_tilt_min` to `pin_tilt_max` (inclusive, up to rounding).
    pub(crate) fn tilts(&self) -> Vec<f64> {
        let n =
            ((self.pin_tilt_max - self.pin_tilt_min) / self.pin_tilt_step + 1e-9).floor() as usize;
        (0..=n)
            .map(|i| (self.pin_tilt_min + i as f64 * self.pin_tilt_step).to_radians())
            .collect()
    }

    /// The sampled azimuths, rad, symmetric about 0 and strictly inside (-90, 90) deg.
    pub(crate) fn azimuths(&self) -> Vec<f64> {
        let n = ((90.0 - 1e-9) / self.pin_azimuth_step).floor() as i64;
        (-n..=n)
            .map(|i| (i as f64 * self.pin_azimuth_step).to_radians())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        let p = PlacementParams::default();
        p.validate().unwrap();
        assert_eq!(p.describe().len(), DECLARATIONS.len());
        assert_eq!(p.tilts().len(), 6, "5..80 deg step 15");
        assert_eq!(p.azimuths().len(), 9, "-80..80 deg step 20");
        let mut q = p;
        q.set("pin_safety_factor", 0.5).unwrap();
        let e = q.validate().unwrap_err().to_string();
        assert!(e.contains("pin_safety_factor") && e.contains("0.5"), "{e}");
        assert!(q
            .set("no_such", 1.0)
            .unwrap_err()
            .to_string()
            .contains("no_such"));
        let mut r = p;
        r.pin_tilt_max = 2.0;
        assert!(r
            .validate()
            .unwrap_err()
            .to_string()
            .contains("pin_tilt_max"));
    }
}
