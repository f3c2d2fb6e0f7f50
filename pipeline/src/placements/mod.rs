//! Stage 4, placements: the stable placements of a part on each support of the station, and the
//! robot grasps usable at each placement (paper III-B, IV-B; DESIGN.md stage 4).
//!
//! - **plane** ([`plane_placements`]): facets of the convex hull (coplanar hull triangles merged)
//!   on which the centre of mass projects inside with a stability margin; the sliver facets of a
//!   tessellated surface of revolution ([`smooth`]) judged on the smooth surface's line of
//!   contact, its neutral rolling sampled at a few roll angles.
//! - **pin** ([`pin_placements`]): the part stands on one hull edge on the table and leans
//!   against the vertical pin; kept when static equilibrium holds with every contact force inside
//!   its linearised friction cone, also with both friction coefficients divided by a safety factor.
//! - **gripper** ([`gripper_placements`]): every grasp of the fixed gripper (held at the pads' centre, [`GraspRef::fixed_holds`]) whose held part clears
//!   the table and the gripper's base and mount.
//! - **usable grasps** ([`usable_grasps`]): for each placement, the robot grasps whose gripper,
//!   closed on the part and open along its approach, hits neither the table nor the support.
//!
//! [`place`] runs all four for one part. Plane and pin placements do not depend on the grasps;
//! gripper placements from a subset of grasps (a k's representatives) are the matching subset of
//! those from all grasps, and so are the usable pairs, so a caller may compute once for all grasps
//! and select per k.
//!
//! Frames: every placement is `station_T_object`, the part in the station frame (origin on the
//! table at the station, axes as the world's; the pin's foot is its origin and the fixed gripper
//! stands on its z axis). Plane and pin placements leave the yaw about the station z axis free
//! (the table and the pin are symmetric about it); their yaw is fixed canonically.

mod collide;
mod facets;
mod gripper;
mod hull;
mod nnls;
mod params;
mod part;
mod pin;
mod plane;
mod separation;
pub mod smooth;
mod stage;
#[cfg(test)]
mod tests_support;
mod tree;
pub mod unpickable;
mod usable;

pub use facets::Facet;
pub use gripper::{gripper_placements, hold_ratio, GripperStats};
pub use hull::Hull;
pub use params::{PlacementParams, DECLARATIONS};
pub use part::Part;
pub use pin::{pin_placements, Lean, PinLimit, PinStats, MAX_FRICTION_DIVISOR};
pub use plane::{plane_outcomes, plane_placements, FacetOutcome, PlaneStats};
pub use stage::{
    place_on, run, usable_pairs, PlacementLimit, PlacementRow, PlacementSet, PlacementStats,
};
pub use usable::{usable_grasps, Usable, UsableStats};

use regrasp_query::ids::GraspId;
use regrasp_query::math::{Pose, Real};
pub use regrasp_query::support::Support;

/// A robot or fixed-gripper grasp as this stage needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspRef {
    /// The grasp's id.
    pub id: GraspId,
    /// The TCP pose in the object frame.
    pub object_t_tcp: Pose,
    /// Pad-to-pad distance when the pads touch the part, m.
    pub jaw_width: Real,
}

impl GraspRef {
    /// The references of a part's grasps, ids in order: the robot's grasps at every placement.
    pub fn all(grasps: &[crate::grasps::Grasp]) -> Vec<GraspRef> {
        grasps
            .iter()
            .enumerate()
            .map(|(i, g)| GraspRef {
                id: GraspId(i as u32),
                object_t_tcp: g.object_t_tcp,
                jaw_width: g.jaw_width,
            })
            .collect()
    }

    /// The grasps the fixed gripper holds the part with: those whose contacts sit at the pads'
    /// centre. Held 0.25 m above the table, the part needs no fingertip hold, which would give the
    /// same closing lines with less pad on the part and a longer lever for its weight; and since
    /// every fixed grasp is a placement paired with every robot grasp, holding at every depth would
    /// multiply the gripper support's pairs by the number of depths.
    pub fn fixed_holds(grasps: &[crate::grasps::Grasp]) -> Vec<GraspRef> {
        GraspRef::all(grasps)
            .into_iter()
            .filter(|r| grasps[r.id.0 as usize].contact_depth == 0.0)
            .collect()
    }
}

/// Where a placement comes from, with what is specific to its support.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// A plane placement: the facet on the table.
    Facet {
        /// Index into [`Part::facets`].
        facet: u32,
    },
    /// A pin placement.
    Lean(Lean),
    /// A gripper placement: the fixed gripper's grasp.
    Grasp {
        /// The grasp's id.
        grasp: GraspId,
        /// Its jaw width, m (the fixed gripper's boxes are closed to it).
        jaw_width: Real,
        /// How many times the part's weight the pads hold against slipping and twisting
        /// ([`gripper::hold_ratio`]), at least `grip_safety_factor`.
        hold: Real,
    },
}

/// A placement of the part on a support.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// The support. Plane and pin placements leave the yaw about the station's z axis free.
    pub support: Support,
    /// The part's pose in the station frame.
    pub station_t_object: Pose,
    /// The stability figure: plane, the margin (distance from the projected centre of mass to the
    /// facet boundary over its height, 1); pin, the largest divisor of both friction coefficients
    /// that still admits equilibrium (1, capped at [`MAX_FRICTION_DIVISOR`]); gripper, none here
    /// (the artifact records the fixed grasp's quality, which the grasp stage knows).
    pub stability: Option<Real>,
    /// Where it comes from.
    pub origin: Origin,
}

/// The stage's margin closest to its threshold for `p`, with the ratio of the margin to that
/// threshold (at least 1 for every placement the stage keeps): `plane_margin`, `friction` or
/// `tipping` (pin, [`Lean::limit`]), `hold` (gripper).
pub fn limiting_margin(p: &Placement, params: &PlacementParams) -> (&'static str, Real) {
    match &p.origin {
        Origin::Facet { .. } => (
            "plane_margin",
            p.stability.unwrap_or(Real::NAN) / params.plane_min_margin,
        ),
        Origin::Lean(lean) => match lean.limit(p.stability.unwrap_or(Real::NAN), params) {
            (PinLimit::Friction, r) => ("friction", r),
            (PinLimit::Tipping, r) => ("tipping", r),
        },
        Origin::Grasp { hold, .. } => ("hold", hold / params.grip_safety_factor),
    }
}

/// Errors of the stage: bad inputs and parameters, never a failed candidate (those are counted).
#[derive(Debug, thiserror::Error)]
pub enum PlacementError {
    /// An unknown parameter name.
    #[error("unknown placement parameter `{name}`")]
    UnknownParam {
        /// The name given.
        name: String,
    },
    /// A parameter out of its range.
    #[error("placement parameter `{name}` = {value}: {reason}")]
    BadParam {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: Real,
        /// What is allowed.
        reason: String,
    },
    /// The part's points span no volume.
    #[error("the part's convex hull is flat: {reason}")]
    FlatHull {
        /// Why.
        reason: String,
    },
    /// The mass properties do not fit the mesh.
    #[error("the part's centre of mass ({x}, {y}, {z}) is not inside its convex hull (volume {volume:.3e} m³)")]
    BadMass {
        /// Volume given.
        volume: Real,
        /// Centre of mass given, x.
        x: Real,
        /// y.
        y: Real,
        /// z.
        z: Real,
    },
    /// A grasp that cannot be used: a jaw width outside the stroke or a non-finite pose.
    #[error("grasp {id}: {reason}")]
    BadGrasp {
        /// The grasp's id.
        id: GraspId,
        /// What is wrong.
        reason: String,
    },
}

/// Checks a grasp's jaw width against the stroke and its pose for finiteness.
pub(crate) fn check_grasp(g: &GraspRef, stroke: (Real, Real)) -> Result<(), PlacementError> {
    let finite = g
        .object_t_tcp
        .to_homogeneous()
        .iter()
        .all(|v| v.is_finite());
    if !finite {
        return Err(PlacementError::BadGrasp {
            id: g.id,
            reason: "non-finite pose".into(),
        });
    }
    if !(g.jaw_width >= stroke.0 && g.jaw_width <= stroke.1) {
        return Err(PlacementError::BadGrasp {
            id: g.id,
            reason: format!(
                "jaw width {} m outside the stroke [{}, {}] m",
                g.jaw_width, stroke.0, stroke.1
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_physics;
#[cfg(test)]
mod tests_physics_objects;
#[cfg(test)]
mod tests_physics_recall;
#[cfg(test)]
mod tests_pin;
#[cfg(test)]
mod tests_usable;
#[cfg(test)]
mod tests_usable_reference;
