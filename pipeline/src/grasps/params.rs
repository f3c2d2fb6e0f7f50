//! The parameters of the grasp stage, declared once: name, default, unit and a sentence of doc
//! each. The same declaration gives the struct, its defaults, the CLI help (`DECLARATIONS`), the
//! artifact's recorded inputs (`describe`) and the setter by name (`set`).

use super::GraspError;
use regrasp_query::cell::GripperModel;

/// One declared parameter, for help texts and recorded inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDecl {
    /// The parameter's name (the struct field and the CLI key).
    pub name: &'static str,
    /// The default value, in `unit`.
    pub default: f64,
    /// The unit ("m", "rad", "1" for a plain number).
    pub unit: &'static str,
    /// The smallest allowed value.
    pub min: f64,
    /// The largest allowed value.
    pub max: f64,
    /// What the parameter does.
    pub doc: &'static str,
}

macro_rules! grasp_params {
    ($( $name:ident = $default:expr, $unit:literal, [$min:expr, $max:expr], $doc:literal; )*) => {
        /// The parameters of [`plan_grasps`](super::plan_grasps); see [`DECLARATIONS`] for units.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct GraspParams {
            $( #[doc = $doc] #[doc = concat!(" Unit: ", $unit, ".")] pub $name: f64, )*
        }

        impl Default for GraspParams {
            fn default() -> Self {
                GraspParams { $( $name: $default, )* }
            }
        }

        /// Every parameter of the grasp stage, in declaration order.
        pub const DECLARATIONS: &[ParamDecl] = &[
            $( ParamDecl {
                name: stringify!($name), default: $default, unit: $unit, min: $min, max: $max, doc: $doc,
            }, )*
        ];

        impl GraspParams {
            /// The (name, value) pairs to record in the artifact, in declaration order.
            pub fn describe(&self) -> Vec<(&'static str, f64)> {
                vec![ $( (stringify!($name), self.$name), )* ]
            }

            /// Sets the parameter `name` to `value`; an unknown name is an error naming it.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), GraspError> {
                match name {
                    $( stringify!($name) => self.$name = value, )*
                    _ => return Err(GraspError::UnknownParam { name: name.to_string() }),
                }
                Ok(())
            }
        }
    };
}

grasp_params! {
    friction = 0.5, "1", [1e-6, 10.0],
        "Coulomb friction coefficient at the pads; the friction cone half-angle is atan(friction).";
    clearance = 0.002, "m", [0.0, 0.05],
        "Extra opening beyond the part's width so the fingers pass it: a grasp needs jaw width + clearance <= stroke.";
    facet_spacing = 0.006, "m", [1e-4, 1.0],
        "Spacing of the grid of grasp centres sampled in the overlap of two paired facets.";
    rotation_step = std::f64::consts::PI / 6.0, "rad", [1e-3, std::f64::consts::TAU],
        "Step of the hand rotations sampled about the closing axis (a full turn is covered).";
    coplanar_angle = 0.01, "rad", [0.0, 0.5],
        "Largest angle between a triangle's normal and its facet's normal for the two to merge.";
    coplanar_offset = 0.0002, "m", [0.0, 0.01],
        "Largest distance of a triangle's corners from its facet's plane for the two to merge.";
    min_coverage = 0.5, "1", [0.0, 1.0],
        "Least fraction of min(pad area, facet overlap area) that the pad rectangle must cover on both facets.";
    curved_facet_width = 0.003, "m", [0.0, 1.0],
        "Facets whose mean width (area / longest extent) is below this are strips of a curved surface: sampled antipodally, not paired.";
    curved_spacing = 0.0042, "m", [1e-4, 1.0],
        "Mean spacing of the antipodal samples on curved regions (samples = curved area / spacing^2).";
    seed = 1.0, "1", [0.0, 9.0e15],
        "Seed of the curved-region sampler (an integer; the same seed gives the same grasps).";
    contact_tolerance = 0.0005, "m", [0.0, 0.005],
        "The pad boxes are pulled back this far off their contact faces so that touching is not colliding.";
    approach_distance = 0.03, "m", [0.0, 1.0],
        "Length of the straight approach along +z with the fingers fully open that must be free of the part.";
    dedup_distance = 0.001, "m", [0.0, 0.05],
        "Two grasps whose contacts are this close (either pairing) and approaches this parallel are one.";
    dedup_angle = 0.05, "rad", [0.0, 1.0],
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
        let mut problems: Vec<String> = DECLARATIONS
            .iter()
            .zip(self.describe())
            .filter(|(d, (_, v))| !(v.is_finite() && *v >= d.min && *v <= d.max))
            .map(|(d, (name, v))| format!("{name} = {v} (allowed [{}, {}] {})", d.min, d.max, d.unit))
            .collect();
        if self.seed.fract() != 0.0 {
            problems.push(format!("seed = {} (must be an integer)", self.seed));
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(GraspError::BadParams { problems })
        }
    }
}
