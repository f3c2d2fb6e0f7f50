//! Round tubes, as a closed loop of revolution about z.

use super::revolve::{bored, Ring};
use super::{check_segments, invalid, positive, ShapeError, MM};
use serde::Deserialize;

/// A thin-walled round tube, mm, standing on z = 0 with its axis along z, cut square at both ends.
/// Both walls are `segments`-gons whose vertices lie on the outside and inside diameters.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubeShape {
    /// Outside diameter, mm.
    pub outside_diameter: f64,
    /// Wall thickness, mm: the inside diameter is `outside_diameter - 2 wall`.
    pub wall: f64,
    /// Length along the axis, mm.
    pub length: f64,
    /// Vertices around each wall.
    pub segments: u32,
}

impl TubeShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("outside_diameter", self.outside_diameter)?;
        positive("wall", self.wall)?;
        positive("length", self.length)?;
        check_segments(self.segments)?;
        if 2.0 * self.wall >= self.outside_diameter {
            let reason = format!(
                "must be below the outside radius {} mm, or the tube has no bore",
                self.outside_diameter / 2.0
            );
            return Err(invalid("wall", self.wall, &reason));
        }
        Ok(())
    }

    /// The inside diameter, mm.
    pub fn inside_diameter(&self) -> f64 {
        self.outside_diameter - 2.0 * self.wall
    }

    /// Outer wall, top end, inner wall, bottom end, as a closed loop.
    pub(super) fn profile(&self) -> Vec<Ring> {
        let n = self.segments as usize;
        bored(
            n,
            self.outside_diameter * MM / 2.0,
            n,
            self.inside_diameter() * MM / 2.0,
            self.length * MM,
        )
    }
}
