//! The parameters of the placement stage, declared once: name, default, unit and a sentence of doc
//! each. The same declaration gives the struct, its defaults, the CLI help (`DECLARATIONS`), the
//! artifact's recorded inputs (`describe`), the setter by name (`set`) and the range check.

use super::PlacementError;

crate::declare_params! { PlacementParams, DECLARATIONS, PlacementError::UnknownParam,
    plane_min_margin = 0.05, "1", [0.0, 10.0], false,
        "Least stability margin of a plane placement: distance from the projected centre of mass to the facet boundary over the height of the centre of mass.";
    facet_offset = 1e-6, "m", [0.0, 1e-3], false,
        "Largest distance of a hull vertex from a facet's plane for it to belong to the facet (merges coplanar hull triangles).";
    plane_curved_angle = 20.0, "deg", [0.0, 90.0], false,
        "Hull facets linked by edges blunter than this whose normals lie on one cone about an axis that their normal lines meet are a tessellated surface of revolution (a rim, a cone, a tube's side): a pose on one is judged on the smooth surface's line of contact, not on the sliver facet (0: every facet is flat).";
    plane_roll_samples = 3.0, "1", [1.0, 64.0], true,
        "Resting poses kept per surface of revolution the part can rest on, at evenly spaced roll angles about its axis (they are one pose rolled; 3 gives the pot lid the paper's five plane placements).";
    pin_tilt_min = 5.0, "deg", [0.1, 89.0], false,
        "Smallest tilt of a facet about one of its edges when leaning against the pin.";
    pin_tilt_max = 80.0, "deg", [0.1, 179.0], false,
        "Largest tilt of a facet about one of its edges when leaning against the pin.";
    pin_tilt_step = 15.0, "deg", [0.1, 90.0], false,
        "Step of the sampled tilts (15 deg keeps the pin graph to a few hundred nodes per part; finer steps add near-copies).";
    pin_min_edge_angle = 20.0, "deg", [0.0, 90.0], false,
        "A hull edge the part stands on must join facets whose normals differ by at least this; blunter edges approximate a curved surface (a tessellated shank or rim), on which the real part would roll.";
    pin_curved_rims = 1.0, "1", [0.0, 1.0], true,
        "1: a hull edge that is a chord of a tessellated curved rim (sharp hull edges go on within pin_min_edge_angle at both its ends) is stood on at one point, its middle, as the real round part would; 0: on the chord's ends, as the faceted mesh would.";
    pin_azimuth_step = 20.0, "deg", [1.0, 90.0], false,
        "Step of the sampled directions from the object to the pin, within 90 deg either side of the side the object falls to.";
    pin_cone_sides = 8.0, "1", [3.0, 64.0], true,
        "Sides of the linearised friction cones (inscribed pyramids).";
    pin_safety_factor = 1.5, "1", [1.0, 100.0], false,
        "Both friction coefficients are divided by this and equilibrium must still hold.";
    pin_min_lean = 0.025, "1", [0.0, 10.0], false,
        "Least distance of the centre of mass beyond the standing edge (or point) of a pin placement, over its height: below it, a small rocking away from the pin tips the part over the edge the other way (half of plane_min_margin; the screw standing on a hex edge of its head leans 0.020, and 4 of those 12 poses fall in simulation).";
    pin_min_tip_block = 0.2, "1", [0.0, 1.0], false,
        "Least cosine between a pin contact's motion in the tipping that gravity drives (about the standing edge, or on a curved rim about the axis across the fall) and the pin's push; 0 is a pin pushing along the standing edge, which cannot stop the part tipping.";
    pin_strict = 1.0, "1", [0.0, 1.0], true,
        "1: a pin placement must pass the lean margin (pin_min_lean), the tipping block (pin_min_tip_block) and equilibrium with the pin frictionless; 0: equilibrium with friction at both contacts only (the weaker criterion, kept for the study's ablation: some of its placements fall in simulation).";
    pin_top_margin = 0.001, "m", [0.0, 0.1], false,
        "A pin contact must be at least this far below the pin top (a contact on the rim does not count).";
    pin_duplicate_distance = 0.01, "m", [0.0, 0.1], false,
        "Pin placements whose positions differ by less than this and rotations by less than pin_duplicate_angle are one.";
    pin_duplicate_angle = 10.0, "deg", [0.0, 45.0], false,
        "Rotation part of the pin placement duplicate test.";
    density = 2700.0, "kg/m^3", [crate::assets::manifest::DENSITY_RANGE.0, crate::assets::manifest::DENSITY_RANGE.1], false,
        "The part's density (aluminium by default), for its weight in the fixed gripper; a manifest entry's `density` field sets it for that part.";
    grip_force = 100.0, "N", [20.0, 235.0], false,
        "The fixed gripper's grip force (the Robotiq 2F-85's range is 20-235 N): each pad presses the part with it.";
    pad_friction = 0.5, "1", [1e-6, 10.0], false,
        "Coulomb friction coefficient at the fixed gripper's pads (as the grasps stage's `friction`).";
    pad_torsion_radius = 0.005, "m", [0.0, 0.05], false,
        "Torsional friction of a pad: it resists a twist about the contact line up to this times the tangential friction it could give (about the mean distance of the contact patch from its centre: 11 mm for the whole 22 x 37.5 mm pad on a flat face, less on edges and curved faces).";
    grip_safety_factor = 1.5, "1", [1.0, 100.0], false,
        "A gripper placement is kept when the pads hold at least this many times the held part's weight, in force and torque together.";
    held_table_clearance = 0.002, "m", [0.0, 0.5], false,
        "A part held by the fixed gripper must stay this far above the table.";
    grasp_table_clearance = 0.001, "m", [0.0, 0.1], false,
        "The robot gripper (closed, open, and on its approach) must stay this far above the table.";
    pad_clearance = 0.003, "m", [0.0, 0.1], false,
        "The robot's pads must stay this far from the fixed gripper's pads.";
}

impl PlacementParams {
    /// Checks every value against its declared range, and the tilt range; the first bad value is
    /// an error naming the parameter.
    pub fn validate(&self) -> Result<(), PlacementError> {
        if let Some((name, value, reason)) =
            crate::params::first_broken(DECLARATIONS, &self.describe())
        {
            return Err(PlacementError::BadParam {
                name,
                value,
                reason,
            });
        }
        if self.pin_tilt_max < self.pin_tilt_min {
            return Err(PlacementError::BadParam {
                name: "pin_tilt_max",
                value: self.pin_tilt_max,
                reason: format!("must not be below pin_tilt_min = {}", self.pin_tilt_min),
            });
        }
        Ok(())
    }

    /// These parameters for a part whose manifest entry gives `density` (kg/m³; checked by the
    /// manifest against the same range), or unchanged when it gives none.
    pub fn for_object(self, density: Option<f64>) -> PlacementParams {
        PlacementParams {
            density: density.unwrap_or(self.density),
            ..self
        }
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
