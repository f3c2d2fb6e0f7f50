//! Fasteners with a through-bore, as closed loops of revolution about z: the hexagon nut and the
//! flat washer.

use super::revolve::{bored, Ring};
use super::{check_segments, invalid, positive, ShapeError, MM};
use serde::Deserialize;
use std::f64::consts::PI;

/// A hexagon nut, mm: a hexagon prism standing on z = 0 with a round through-bore along z. The
/// hexagon has a corner on +x (flats facing ±y), like the screw's head; the bore is a
/// `segments`-gon whose vertices lie on its diameter. No chamfers, no thread.
///
/// A DIN 934 M16 nut is 24 mm across flats and 13 mm thick; the bore stands for the thread, at its
/// nominal diameter.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HexNutShape {
    /// Width of the hexagon across flats, mm.
    pub across_flats: f64,
    /// Height of the nut along its axis, mm.
    pub thickness: f64,
    /// Diameter of the through-bore, mm.
    pub bore: f64,
    /// Vertices around the bore.
    pub segments: u32,
}

impl HexNutShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("across_flats", self.across_flats)?;
        positive("thickness", self.thickness)?;
        positive("bore", self.bore)?;
        check_segments(self.segments)?;
        // Inside the hexagon's inscribed circle the bore leaves a wall all round, and every bore
        // vertex sees its nearest corner, which the zipper of the top and bottom annuli needs.
        if self.bore >= self.across_flats {
            return Err(invalid(
                "bore",
                self.bore,
                "must be below across_flats, or the bore cuts through the flats",
            ));
        }
        Ok(())
    }

    /// Hexagon side, top annulus, bore, bottom annulus, as a closed loop.
    pub(super) fn profile(&self) -> Vec<Ring> {
        let corner = self.across_flats * MM / 2.0 / (PI / 6.0).cos();
        bored(
            6,
            corner,
            self.segments as usize,
            self.bore * MM / 2.0,
            self.thickness * MM,
        )
    }
}

/// A flat washer, mm: a ring lying on z = 0. Both circles are `segments`-gons whose vertices lie
/// on the given diameters. An ISO 7089 washer for M16 is 30 mm outside, 17 mm inside, 3 mm thick.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WasherShape {
    /// Outside diameter, mm.
    pub outside_diameter: f64,
    /// Inside (hole) diameter, mm.
    pub inside_diameter: f64,
    /// Thickness along the axis, mm.
    pub thickness: f64,
    /// Vertices around each circle.
    pub segments: u32,
}

impl WasherShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("outside_diameter", self.outside_diameter)?;
        positive("inside_diameter", self.inside_diameter)?;
        positive("thickness", self.thickness)?;
        check_segments(self.segments)?;
        if self.inside_diameter >= self.outside_diameter {
            return Err(invalid(
                "inside_diameter",
                self.inside_diameter,
                "must be below outside_diameter",
            ));
        }
        Ok(())
    }

    /// Outer side, top annulus, hole, bottom annulus, as a closed loop.
    pub(super) fn profile(&self) -> Vec<Ring> {
        let n = self.segments as usize;
        bored(
            n,
            self.outside_diameter * MM / 2.0,
            n,
            self.inside_diameter * MM / 2.0,
            self.thickness * MM,
        )
    }
}
