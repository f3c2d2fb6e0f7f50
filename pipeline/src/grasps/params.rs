//! The parameters of the grasp stage, declared once: name, default, unit and a sentence of doc
//! each. The same declaration gives the struct, its defaults, the CLI help (`DECLARATIONS`), the
//! artifact's recorded inputs (`describe`) and the setter by name (`set`).

use super::GraspError;
use regrasp_query::cell::GripperModel;

crate::declare_params! { GraspParams, DECLARATIONS, GraspError::UnknownParam,
    friction = 0.5, "1", [1e-6, 10.0], false,
        "Coulomb friction coefficient at the pads; the friction cone half-angle is atan(friction).";
    clearance = 0.002, "m", [0.0, 0.05], false,
        "Extra opening beyond the part's width so the fingers pass it: a grasp needs jaw width + clearance <= stroke.";
    facet_spacing = 0.006, "m", [1e-4, 1.0], false,
        "Spacing of the grid of grasp centres sampled in the overlap of two paired facets (finer on a small overlap, see facet_min_points).";
    facet_min_points = 16.0, "1", [1.0, 10000.0], true,
        "An overlap smaller than this many grid squares gets a finer grid: spacing = min(facet_spacing, sqrt(overlap area / facet_min_points)).";
    rotation_step = std::f64::consts::PI / 6.0, "rad", [1e-3, std::f64::consts::TAU], false,
        "Step of the hand rotations sampled about the closing axis (a full turn is covered).";
    coplanar_angle = 0.01, "rad", [0.0, 0.5], false,
        "Largest angle between a triangle's normal and its facet's normal for the two to merge.";
    coplanar_offset = 0.0002, "m", [0.0, 0.01], false,
        "Largest distance of a triangle's corners from its facet's plane for the two to merge.";
    min_coverage = 0.4, "1", [0.0, 1.0], false,
        "Least fraction of the most a pad can cover of the facets' overlap (its area, or a pad laid along a strip narrower than the pad) that the pad rectangle must cover on both facets.";
    curved_facet_width = 0.003, "m", [0.0, 1.0], false,
        "Facets whose mean width (area / longest extent) is below this are strips of a curved surface: sampled antipodally, not paired.";
    curved_spacing = 0.0042, "m", [1e-4, 1.0], false,
        "Mean spacing of the antipodal samples on curved regions (samples = curved area / spacing^2).";
    seed = 1.0, "1", [0.0, 9.0e15], true,
        "Seed of the curved-region sampler (an integer; the same seed gives the same grasps).";
    contact_tolerance = 0.0005, "m", [0.0, 0.005], false,
        "The pad boxes are pulled back this far off their contact faces so that touching is not colliding.";
    open_approach_length = 0.03, "m", [0.0, 1.0], false,
        "Length of the straight approach along +z with the fingers fully open that must be free of the part (was `approach_distance`, which now names only the cell's pre-grasp distance).";
    dedup_distance = 0.001, "m", [0.0, 0.05], false,
        "Two grasps whose contacts are this close (either pairing) and approaches this parallel are one.";
    dedup_angle = 0.05, "rad", [0.0, 1.0], false,
        "Largest angle between the approach axes of two grasps that are duplicates.";
    depth_samples = 3.0, "1", [1.0, 16.0], true,
        "Contact depths sampled on the pads, evenly from the pads' centre to tip_margin behind the fingertips (1: the centre only).";
    tip_margin = 0.003, "m", [0.0, 0.05], false,
        "Least distance of a contact behind the fingertip edge of the pads, along the approach.";
}

/// The grasp parameters renamed, as (old name, new name): `--param` with an old name is refused
/// naming the new one.
pub const RENAMED: &[(&str, &str)] = &[("approach_distance", "open_approach_length")];

/// What an unknown grasp parameter `name` was renamed to, as a hint for its error message.
pub(super) fn renamed_hint(name: &str) -> String {
    RENAMED
        .iter()
        .find(|(old, _)| *old == name)
        .map_or(String::new(), |(_, new)| {
            format!(
                " (renamed `{new}`: `approach_distance` is the cell's pre-grasp distance, in its TOML file)"
            )
        })
}

impl GraspParams {
    /// The friction cone half-angle, rad.
    pub fn cone_half_angle(&self) -> f64 {
        self.friction.atan()
    }

    /// The widest part the gripper can grasp: the stroke less the clearance, m.
    pub fn max_width(&self, gripper: &GripperModel) -> f64 {
        gripper.stroke_max - self.clearance
    }

    /// The contact depths sampled: the contacts' offset from the TCP (the pads' centre) towards
    /// the fingertips along the approach axis, m, from 0 to `pad_length / 2 - tip_margin` in
    /// `depth_samples` even steps, shallowest first. A margin that leaves no room beyond the centre
    /// gives the centre alone.
    ///
    /// ```
    /// use regrasp_pipeline::grasps::GraspParams;
    /// # let gripper: regrasp_query::cell::GripperModel = regrasp_query::cell::GripperModel::from_file(
    /// #     &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/grippers/robotiq_2f85.toml")).unwrap();
    /// // The 2F-85's pads are 37.5 mm long: depths 0, 7.875 and 15.75 mm.
    /// let d = GraspParams::default().contact_depths(&gripper);
    /// assert_eq!(d.len(), 3);
    /// assert!((d[2] - 0.01575).abs() < 1e-12 && (d[1] - 0.007875).abs() < 1e-12);
    /// ```
    pub fn contact_depths(&self, gripper: &GripperModel) -> Vec<f64> {
        let deepest = gripper.pad_length / 2.0 - self.tip_margin;
        let n = self.depth_samples as usize;
        if n <= 1 || deepest <= 0.0 {
            return vec![0.0];
        }
        (0..n)
            .map(|i| deepest * i as f64 / (n - 1) as f64)
            .collect()
    }

    /// The seed as an integer (the declared value is truncated).
    pub fn seed_u64(&self) -> u64 {
        self.seed as u64
    }

    /// Checks every parameter against its declared range; returns all the violations at once.
    pub fn validate(&self) -> Result<(), GraspError> {
        let problems = self.problems();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(GraspError::BadParams { problems })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_renamed_parameter_is_refused_naming_its_new_name() {
        let e = GraspParams::default()
            .set("approach_distance", 0.03)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`approach_distance`") && e.contains("renamed `open_approach_length`"),
            "{e}"
        );
        let other = GraspParams::default().set("nothing", 1.0).unwrap_err();
        assert!(!other.to_string().contains("renamed"), "{other}");
    }
}
