//! Wedges, as an extruded right triangle.

use super::polygon::Point2;
use super::{positive, ShapeError, MM};
use serde::Deserialize;

/// A wedge (a door wedge), mm: a right-triangle profile `length` along x and `height` along y,
/// its right angle at the origin, extruded `width` along z. The sloped face rises from the thin
/// edge at x = `length` to the back face at x = 0.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WedgeShape {
    /// Length of the base, mm.
    pub length: f64,
    /// Height of the back face, mm.
    pub height: f64,
    /// Width (the extrusion along z), mm.
    pub width: f64,
}

impl WedgeShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("length", self.length)?;
        positive("height", self.height)?;
        positive("width", self.width)
    }

    /// The outline, counter-clockwise, m.
    pub(super) fn outline(&self) -> Vec<Point2> {
        vec![[0.0, 0.0], [self.length * MM, 0.0], [0.0, self.height * MM]]
    }
}
