//! The whole stage for one part: the placements on the three supports and the usable grasps
//! ([`run`]), and the rows it stores ([`PlacementRow`], [`PlacementLimit`]; their Parquet
//! conversion is `artifacts::placements`).

use super::{
    gripper_placements, limiting_margin, pin_placements, plane_placements, usable_grasps, GraspRef,
    GripperStats, Origin, Part, PinStats, Placement, PlacementError, PlacementParams, PlaneStats,
    Usable, UsableStats,
};
use crate::grasps::Grasp;
use regrasp_query::cell::Cell;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::math::Pose;
use regrasp_query::support::Support;

/// One placement as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacementRow {
    /// The support.
    pub support: Support,
    /// The fixed gripper's grasp, for the gripper support.
    pub fixed_grasp: Option<GraspId>,
    /// `station_t_object` (see the schema).
    pub station_t_object: Pose,
    /// The stability figure (see the schema).
    pub stability: f64,
}

/// The margin that limits a placement (see the schema's `limited_by` and `margin`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacementLimit {
    /// The margin's name.
    pub by: &'static str,
    /// The margin over its threshold.
    pub ratio: f64,
}

impl Placement {
    /// The stored row of this placement: a gripper placement's stability is its fixed grasp's
    /// force-closure quality (`grasps` are the part's grasps by id).
    pub fn row(&self, grasps: &[Grasp]) -> PlacementRow {
        let fixed_grasp = match self.origin {
            Origin::Grasp { grasp, .. } => Some(grasp),
            _ => None,
        };
        let stability = match (self.stability, fixed_grasp) {
            (Some(s), _) => s,
            (None, Some(g)) => grasps[g.0 as usize].quality,
            (None, None) => f64::NAN,
        };
        PlacementRow {
            support: self.support,
            fixed_grasp,
            station_t_object: self.station_t_object,
            stability,
        }
    }
}

/// The placements of the part on one support at the cell's station (gripper: one per kept grasp
/// of `fixed`), without their usable grasps: [`run`] for one support, as the experiment times it.
pub fn place_on(
    part: &Part,
    cell: &Cell,
    support: Support,
    fixed: &[GraspRef],
    params: &PlacementParams,
) -> Result<Vec<Placement>, PlacementError> {
    Ok(match support {
        Support::Plane => plane_placements(part, params).0,
        Support::Pin => pin_placements(part, &cell.station, params).0,
        Support::Gripper => gripper_placements(part, cell, fixed, params)?.0,
    })
}

/// The usable (placement, grasp) pairs as the stage stores them.
pub fn usable_pairs(usable: &[Usable]) -> Vec<(PlacementId, GraspId)> {
    usable
        .iter()
        .map(|u| (PlacementId(u.placement), GraspId(u.grasp)))
        .collect()
}

/// Everything the stage found for one part.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacementSet {
    /// Plane placements, then pin placements, then gripper placements; a placement's id is its
    /// index here.
    pub placements: Vec<Placement>,
    /// Usable (placement, robot grasp) pairs, sorted, as indices into `placements` and the robot
    /// grasps given.
    pub usable: Vec<Usable>,
    /// Counts for reports.
    pub stats: PlacementStats,
}

/// The counts of every part of the stage.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PlacementStats {
    /// Plane placement search.
    pub plane: PlaneStats,
    /// Pin placement search.
    pub pin: PinStats,
    /// Gripper placements.
    pub gripper: GripperStats,
    /// Usable-grasp checks.
    pub usable: UsableStats,
}

impl PlacementStats {
    /// The counts as (name, value) pairs, prefixed by support, for reports and recorded outputs.
    pub fn describe(&self) -> Vec<(&'static str, u64)> {
        let (a, p, g, u) = (&self.plane, &self.pin, &self.gripper, &self.usable);
        vec![
            ("plane.facets", a.facets),
            ("plane.rejected_outside", a.rejected_outside),
            ("plane.rejected_margin", a.rejected_margin),
            ("plane.rejected_rolls_away", a.rejected_rolls_away),
            ("plane.roll_copies", a.roll_copies),
            ("plane.ring_facets", a.ring_facets),
            ("plane.kept", a.kept),
            ("pin.edges", p.edges),
            ("pin.blunt_edges", p.blunt_edges),
            ("pin.orientation_copies", p.orientation_copies),
            ("pin.orientations", p.orientations),
            ("pin.balanced", p.balanced),
            ("pin.barely_leaning", p.barely_leaning),
            ("pin.candidates", p.candidates),
            ("pin.no_contact", p.no_contact),
            ("pin.rim_contact", p.rim_contact),
            ("pin.unstable", p.unstable),
            ("pin.tipping", p.tipping),
            ("pin.needs_pin_friction", p.needs_pin_friction),
            ("pin.penetrating", p.penetrating),
            ("pin.duplicates", p.duplicates),
            ("pin.kept", p.kept),
            ("gripper.grasps", g.grasps),
            ("gripper.rejected_table", g.rejected_table),
            ("gripper.rejected_mount", g.rejected_mount),
            ("gripper.rejected_obstacle", g.rejected_obstacle),
            ("gripper.rejected_slip", g.rejected_slip),
            ("gripper.kept", g.kept),
            ("usable.pairs", u.pairs),
            ("usable.rejected_table", u.rejected_table),
            ("usable.rejected_support", u.rejected_support),
            ("usable.rejected_pads", u.rejected_pads),
            ("usable.rejected_obstacle", u.rejected_obstacle),
            ("usable.usable", u.usable),
        ]
    }
}

impl PlacementSet {
    /// The stored rows, by placement id (`grasps`: the part's grasps by id, see
    /// [`Placement::row`]).
    pub fn rows(&self, grasps: &[Grasp]) -> Vec<PlacementRow> {
        self.placements.iter().map(|p| p.row(grasps)).collect()
    }

    /// The limiting margin of each placement, by placement id.
    pub fn limits(&self, params: &PlacementParams) -> Vec<PlacementLimit> {
        self.placements
            .iter()
            .map(|p| {
                let (by, ratio) = limiting_margin(p, params);
                PlacementLimit { by, ratio }
            })
            .collect()
    }

    /// The usable (placement, grasp) pairs as stored.
    pub fn pairs(&self) -> Vec<(PlacementId, GraspId)> {
        usable_pairs(&self.usable)
    }
}

/// Runs the stage for one part: plane and pin placements at the cell's station, one gripper
/// placement per kept grasp of `fixed` (the fixed gripper's grasps, e.g. the k representatives),
/// and the `robot` grasps usable at each placement.
///
/// Errors on bad parameters or a grasp with a jaw width outside the stroke or a non-finite pose.
pub fn run(
    part: &Part,
    cell: &Cell,
    fixed: &[GraspRef],
    robot: &[GraspRef],
    params: &PlacementParams,
) -> Result<PlacementSet, PlacementError> {
    params.validate()?;
    let (mut placements, plane) = plane_placements(part, params);
    let (pins, pin) = pin_placements(part, &cell.station, params);
    let (grips, gripper) = gripper_placements(part, cell, fixed, params)?;
    placements.extend(pins);
    placements.extend(grips);
    let (usable, usable_stats) = usable_grasps(cell, &placements, robot, params)?;
    Ok(PlacementSet {
        placements,
        usable,
        stats: PlacementStats {
            plane,
            pin,
            gripper,
            usable: usable_stats,
        },
    })
}
