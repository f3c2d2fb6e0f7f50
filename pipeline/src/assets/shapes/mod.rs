//! Parametric sources of the paper's eight objects (bars, stars, round parts) and of the
//! catalogue of workshop parts (fasteners, tubes, sheet metal, shafts, wedges): one file per
//! family, built from two exact primitives, an extruded simple polygon ([`polygon`]) and a stacked
//! solid of revolution ([`revolve`], capped or, for a through-bore, a closed loop).
//!
//! Dimensions are in millimetres, as in the manifest; meshes come out in metres, closed,
//! outward-oriented and with shared vertices, their frame at the centre of their bounding box.

mod bars;
mod fasteners;
pub mod polygon;
pub mod revolve;
mod round;
mod shaft;
mod sheet;
mod star;
#[cfg(test)]
mod tests;
mod tube;
mod wedge;

pub use bars::{CrossShape, ElShape, TeeShape};
pub use fasteners::{HexNutShape, WasherShape};
pub use round::{LidShape, ScrewShape};
pub use shaft::{ShaftStep, SteppedShaftShape};
pub use sheet::BracketShape;
pub use star::StarShape;
pub use tube::TubeShape;
pub use wedge::WedgeShape;

use crate::mesh::Mesh;
use polygon::PolygonError;
use regrasp_query::math::{Real, Vector3};
use serde::Deserialize;

/// Metres per millimetre: shape dimensions are in mm, meshes in m.
pub(crate) const MM: Real = 1e-3;

/// A parametric object, as the `[object.shape]` table of the manifest (`kind` selects the variant).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Shape {
    /// An L profile, extruded.
    El(ElShape),
    /// A T profile, extruded.
    Tee(TeeShape),
    /// A plus profile, extruded.
    Cross(CrossShape),
    /// A star of arms, optionally webbed between the arms, extruded.
    Star(StarShape),
    /// A pot lid: a disc with a cylinder knob on top.
    Lid(LidShape),
    /// A screw: a hexagon head on a round shank.
    Screw(ScrewShape),
    /// A hexagon nut with a round through-bore.
    HexNut(HexNutShape),
    /// A flat washer: a ring.
    Washer(WasherShape),
    /// A thin-walled round tube.
    Tube(TubeShape),
    /// A sheet-metal angle bracket: an L of thin plate, extruded.
    Bracket(BracketShape),
    /// A round shaft of several diameters.
    SteppedShaft(SteppedShaftShape),
    /// A triangular prism (a door wedge).
    Wedge(WedgeShape),
}

/// A shape parameter out of range, or an outline that cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// A dimension is out of its range.
    #[error("field `{field}` = {value}: {reason}")]
    Invalid {
        /// The field of the shape table (`bore`, or `steps[1].diameter` inside a list).
        field: String,
        /// The bad value.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// The profile outline is not a simple polygon (parameters that passed the checks should
    /// never produce this).
    #[error("profile outline: {0}")]
    Outline(#[from] PolygonError),
}

/// Checks that a dimension is finite and positive.
pub(crate) fn positive(field: &str, value: Real) -> Result<(), ShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            value,
            "must be a positive, finite length in mm",
        ))
    }
}

/// Checks the vertex count of a round part's rings.
pub(crate) fn check_segments(segments: u32) -> Result<(), ShapeError> {
    if (8..=1024).contains(&segments) {
        Ok(())
    } else {
        Err(invalid("segments", segments, "must be 8 to 1024"))
    }
}

/// An `Invalid` error.
pub(crate) fn invalid(field: &str, value: impl ToString, reason: &str) -> ShapeError {
    ShapeError::Invalid {
        field: field.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

impl Shape {
    /// The `kind` string of the manifest.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::El(_) => "el",
            Shape::Tee(_) => "tee",
            Shape::Cross(_) => "cross",
            Shape::Star(_) => "star",
            Shape::Lid(_) => "lid",
            Shape::Screw(_) => "screw",
            Shape::HexNut(_) => "hex_nut",
            Shape::Washer(_) => "washer",
            Shape::Tube(_) => "tube",
            Shape::Bracket(_) => "bracket",
            Shape::SteppedShaft(_) => "stepped_shaft",
            Shape::Wedge(_) => "wedge",
        }
    }

    /// Checks every dimension: positive, finite, and geometrically consistent (a bar narrower
    /// than its leg, a shank inside the head, ...). The first bad field is reported.
    pub fn check(&self) -> Result<(), ShapeError> {
        match self {
            Shape::El(s) => s.check(),
            Shape::Tee(s) => s.check(),
            Shape::Cross(s) => s.check(),
            Shape::Star(s) => s.check(),
            Shape::Lid(s) => s.check(),
            Shape::Screw(s) => s.check(),
            Shape::HexNut(s) => s.check(),
            Shape::Washer(s) => s.check(),
            Shape::Tube(s) => s.check(),
            Shape::Bracket(s) => s.check(),
            Shape::SteppedShaft(s) => s.check(),
            Shape::Wedge(s) => s.check(),
        }
    }

    /// Builds the mesh, in metres, with its frame at the centre of its bounding box.
    ///
    /// Deterministic: the same parameters give the same vertices and triangles in the same order.
    pub fn build(&self) -> Result<Mesh, ShapeError> {
        self.check()?;
        let mesh = match self {
            Shape::El(s) => polygon::extrude(&s.outline(), 0.0, s.thickness * MM)?,
            Shape::Tee(s) => polygon::extrude(&s.outline(), 0.0, s.thickness * MM)?,
            Shape::Cross(s) => polygon::extrude(&s.outline(), 0.0, s.thickness * MM)?,
            Shape::Star(s) => polygon::extrude(&s.outline(), 0.0, s.thickness * MM)?,
            Shape::Lid(s) => revolve::revolve(&s.profile()),
            Shape::Screw(s) => revolve::revolve(&s.profile()),
            Shape::HexNut(s) => revolve::revolve_loop(&s.profile()),
            Shape::Washer(s) => revolve::revolve_loop(&s.profile()),
            Shape::Tube(s) => revolve::revolve_loop(&s.profile()),
            Shape::Bracket(s) => polygon::extrude(&s.outline(), 0.0, s.width * MM)?,
            Shape::SteppedShaft(s) => revolve::revolve(&s.profile()),
            Shape::Wedge(s) => polygon::extrude(&s.outline(), 0.0, s.width * MM)?,
        };
        Ok(centred(mesh))
    }
}

/// The mesh moved so that its bounding-box centre is the origin.
fn centred(mut mesh: Mesh) -> Mesh {
    let (lo, hi) = mesh.aabb();
    let c: Vector3 = (lo.coords + hi.coords) * 0.5;
    for v in &mut mesh.vertices {
        *v -= c;
    }
    mesh
}
