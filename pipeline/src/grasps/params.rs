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
        "Spacing of the grid of grasp centres sampled in the overlap of two paired facets.";
    rotation_step = std::f64::consts::PI / 6.0, "rad", [1e-3, std::f64::consts::TAU], false,
        "Step of the hand rotations sampled about the closing axis (a full turn is covered).";
    coplanar_angle = 0.01, "rad", [0.0, 0.5], false,
        "Largest angle between a triangle's normal and its facet's normal for the two to merge.";
    coplanar_offset = 0.0002, "m", [0.0, 0.01], false,
        "Largest distance of a triangle's corners from its facet's plane for the two to merge.";
    min_coverage = 0.5, "1", [0.0, 1.0], false,
        "Least fraction of min(pad area, facet overlap area) that the pad rectangle must cover on both facets.";
    curved_facet_width = 0.003, "m", [0.0, 1.0], false,
        "Facets whose mean width (area / longest extent) is below this are strips of a curved surface: sampled antipodally, not paired.";
    curved_spacing = 0.0042, "m", [1e-4, 1.0], false,
        "Mean spacing of the antipodal samples on curved regions (samples = curved area / spacing^2).";
    seed = 1.0, "1", [0.0, 9.0e15], true,
        "Seed of the curved-region sampler (an integer; the same seed gives the same grasps).";
    contact_tolerance = 0.0005, "m", [0.0, 0.005], false,
        "The pad boxes are pulled back this far off their contact faces so that touching is not colliding.";
    approach_distance = 0.03, "m", [0.0, 1.0], false,
        "Length of the straight approach along +z with the fingers fully open that must be free of the part.";
    dedup_distance = 0.001, "m", [0.0, 0.05], false,
        "Two grasps whose contacts are this close (either pairing) and approaches this parallel are one.";
    dedup_angle = 0.05, "rad", [0.0, 1.0], false,
        "Largest angle between the approach axes of two grasps that are duplicates.";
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
