//! Sheet-metal parts, as extruded profiles of thin plate: the angle bracket.

use super::polygon::Point2;
use super::{invalid, positive, ShapeError, MM};
use serde::Deserialize;

/// An angle bracket, mm: a plate `plate` thick bent at a sharp right angle into an L whose legs run
/// along x and y (outer lengths, from the outside of the bend), extruded `width` along z. No bend
/// radius and no holes.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BracketShape {
    /// Outer length of the leg along x, mm.
    pub leg_x: f64,
    /// Outer length of the leg along y, mm.
    pub leg_y: f64,
    /// Plate thickness, mm.
    pub plate: f64,
    /// Width of the bracket (the extrusion along z), mm.
    pub width: f64,
}

impl BracketShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("leg_x", self.leg_x)?;
        positive("leg_y", self.leg_y)?;
        positive("plate", self.plate)?;
        positive("width", self.width)?;
        if self.plate >= self.leg_x.min(self.leg_y) {
            return Err(invalid(
                "plate",
                self.plate,
                "must be below both leg lengths",
            ));
        }
        Ok(())
    }

    /// The outline, counter-clockwise, m: the outside of the bend at the origin.
    pub(super) fn outline(&self) -> Vec<Point2> {
        let (x, y, t) = (self.leg_x * MM, self.leg_y * MM, self.plate * MM);
        vec![[0.0, 0.0], [x, 0.0], [x, t], [t, t], [t, y], [0.0, y]]
    }
}
