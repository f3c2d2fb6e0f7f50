//! The output rows of the grasp stage and its error type.

use regrasp_query::math::{Point3, Pose, Real, Vector3};

/// How a grasp was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum GraspFamily {
    /// Pads on a pair of antiparallel planar facets.
    Facet,
    /// An antipodal pair from the curved-region sampler (a ray through the part).
    Curved,
}

impl GraspFamily {
    /// A short lowercase name for files and figures.
    pub fn name(self) -> &'static str {
        match self {
            GraspFamily::Facet => "facet",
            GraspFamily::Curved => "curved",
        }
    }
}

/// One force-closure grasp of the parallel gripper, in the object frame.
///
/// The TCP frame has y along the closing axis pointing from `contacts[0]` to `contacts[1]`, so the
/// pad at y = -w/2 ("pad-") touches `contacts[0]` and the pad at y = +w/2 ("pad+") touches
/// `contacts[1]`; z is the approach (palm towards the part). The TCP is the pads' centre; the
/// contacts are at (0, ∓w/2, `contact_depth`) in the TCP frame, nearer the fingertips for a
/// positive depth.
#[derive(Clone, Debug, PartialEq)]
pub struct Grasp {
    /// The TCP pose in the object frame.
    pub object_t_tcp: Pose,
    /// Pad-to-pad distance when the pads touch the part, m.
    pub jaw_width: Real,
    /// How far the contacts sit from the pads' centre towards the fingertips, along the approach
    /// axis, m (0 = the pads' centre).
    pub contact_depth: Real,
    /// The two contact points on the surface, object frame, m.
    pub contacts: [Point3; 2],
    /// The outward unit surface normals at the contacts.
    pub normals: [Vector3; 2],
    /// Force-closure margin: the cone half-angle less the larger angle between the contact line
    /// and an inward normal, rad (>= 0).
    pub quality: Real,
    /// Which sampler found it.
    pub family: GraspFamily,
    /// The facet pair index (family `Facet`) or the curved sample index (family `Curved`) it came
    /// from, for coverage figures.
    pub source: u32,
}

/// Why candidates were dropped, and how many were kept: counts for reports and tests.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GraspStats {
    /// Planar facets found (after merging coplanar triangles).
    pub planar_facets: u64,
    /// Facets classified as strips of curved surface.
    pub curved_facets: u64,
    /// Facet pairs considered (each unordered pair once).
    pub facet_pairs: u64,
    /// Facet pairs whose normals are not antiparallel within the friction cone, or which face away.
    pub pairs_rejected_cone: u64,
    /// Facet pairs whose separation is outside the stroke (less the clearance) everywhere.
    pub pairs_rejected_stroke: u64,
    /// Facet pairs whose projections along the closing axis do not overlap.
    pub pairs_rejected_no_overlap: u64,
    /// Curved-region surface samples drawn.
    pub curved_samples: u64,
    /// Samples whose inward line found no opposite surface facing out within the stroke.
    pub samples_rejected_no_hit: u64,
    /// Samples whose contact line leaves a friction cone.
    pub samples_rejected_cone: u64,
    /// Samples (or facet grid points) whose width is outside the stroke less the clearance.
    pub rejected_stroke: u64,
    /// Candidate gripper poses checked (centre and rotation), both families.
    pub candidates: u64,
    /// Facet candidates whose pads do not cover enough of both facets.
    pub rejected_coverage: u64,
    /// Candidates whose gripper (open on the approach, closing, or closed at the jaw width) hits
    /// the part.
    pub rejected_collision: u64,
    /// Valid grasps dropped as near-duplicates of an earlier grasp.
    pub rejected_duplicate: u64,
    /// Grasps kept, family `Facet`.
    pub kept_facet: u64,
    /// Grasps kept, family `Curved`.
    pub kept_curved: u64,
}

impl GraspStats {
    /// Adds the counts of `o` into `self`.
    pub fn add(&mut self, o: &GraspStats) {
        self.planar_facets += o.planar_facets;
        self.curved_facets += o.curved_facets;
        self.facet_pairs += o.facet_pairs;
        self.pairs_rejected_cone += o.pairs_rejected_cone;
        self.pairs_rejected_stroke += o.pairs_rejected_stroke;
        self.pairs_rejected_no_overlap += o.pairs_rejected_no_overlap;
        self.curved_samples += o.curved_samples;
        self.samples_rejected_no_hit += o.samples_rejected_no_hit;
        self.samples_rejected_cone += o.samples_rejected_cone;
        self.rejected_stroke += o.rejected_stroke;
        self.candidates += o.candidates;
        self.rejected_coverage += o.rejected_coverage;
        self.rejected_collision += o.rejected_collision;
        self.rejected_duplicate += o.rejected_duplicate;
        self.kept_facet += o.kept_facet;
        self.kept_curved += o.kept_curved;
    }

    /// The counts as (name, value) pairs, for reports.
    pub fn describe(&self) -> Vec<(&'static str, u64)> {
        vec![
            ("planar_facets", self.planar_facets),
            ("curved_facets", self.curved_facets),
            ("facet_pairs", self.facet_pairs),
            ("pairs_rejected_cone", self.pairs_rejected_cone),
            ("pairs_rejected_stroke", self.pairs_rejected_stroke),
            ("pairs_rejected_no_overlap", self.pairs_rejected_no_overlap),
            ("curved_samples", self.curved_samples),
            ("samples_rejected_no_hit", self.samples_rejected_no_hit),
            ("samples_rejected_cone", self.samples_rejected_cone),
            ("rejected_stroke", self.rejected_stroke),
            ("candidates", self.candidates),
            ("rejected_coverage", self.rejected_coverage),
            ("rejected_collision", self.rejected_collision),
            ("rejected_duplicate", self.rejected_duplicate),
            ("kept_facet", self.kept_facet),
            ("kept_curved", self.kept_curved),
        ]
    }
}

/// The grasps of one part, in a deterministic order (facet pairs in pair order, then curved
/// samples in sample order; within one source, by grid point then rotation).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GraspSet {
    /// The grasps.
    pub grasps: Vec<Grasp>,
    /// What was checked and why candidates were dropped.
    pub stats: GraspStats,
}

/// A configuration error of the grasp stage: the stage refuses to start.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GraspError {
    /// One or more parameters are out of range.
    #[error("bad grasp parameters: {}", problems.join("; "))]
    BadParams {
        /// Each violation, naming the parameter, its value and the allowed range.
        problems: Vec<String>,
    },
    /// `GraspParams::set` was given a name that is not a parameter.
    #[error(
        "unknown grasp parameter `{name}`{}",
        super::params::renamed_hint(name)
    )]
    UnknownParam {
        /// The name given.
        name: String,
    },
    /// The mesh has a vertex or triangle the planner cannot use.
    #[error("mesh not usable for grasp planning: {reason}")]
    BadMesh {
        /// What is wrong, naming the triangle or vertex.
        reason: String,
    },
    /// The gripper's stroke is not usable.
    #[error("gripper stroke [{min}, {max}] m is not usable")]
    BadGripper {
        /// stroke_min, m.
        min: f64,
        /// stroke_max, m.
        max: f64,
    },
}
