//! Round parts, as stacked solids of revolution about z: the pot lid and the screw.

use super::revolve::Ring;
use super::{check_segments, invalid, positive, ShapeError, MM};
use serde::Deserialize;
use std::f64::consts::PI;

/// A pot lid, mm: a disc lying on z = 0 with a cylinder knob standing on the middle of its top.
/// Both round parts are `segments`-gons whose vertices lie on the given diameters.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LidShape {
    /// Diameter of the disc, mm.
    pub disc_diameter: f64,
    /// Thickness of the disc, mm.
    pub disc_thickness: f64,
    /// Diameter of the knob, mm.
    pub knob_diameter: f64,
    /// Height of the knob above the disc, mm.
    pub knob_height: f64,
    /// Vertices around each round part.
    pub segments: u32,
}

impl LidShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("disc_diameter", self.disc_diameter)?;
        positive("disc_thickness", self.disc_thickness)?;
        positive("knob_diameter", self.knob_diameter)?;
        positive("knob_height", self.knob_height)?;
        check_segments(self.segments)?;
        if self.knob_diameter >= self.disc_diameter {
            return Err(invalid(
                "knob_diameter",
                self.knob_diameter,
                "must be below disc_diameter",
            ));
        }
        Ok(())
    }

    /// Disc side, disc top (an annulus round the knob), knob side, in surface order.
    pub(super) fn profile(&self) -> Vec<Ring> {
        let n = self.segments as usize;
        let (rd, rk) = (self.disc_diameter * MM / 2.0, self.knob_diameter * MM / 2.0);
        let (z1, z2) = (
            self.disc_thickness * MM,
            (self.disc_thickness + self.knob_height) * MM,
        );
        vec![
            Ring {
                sides: n,
                circumradius: rd,
                z: 0.0,
            },
            Ring {
                sides: n,
                circumradius: rd,
                z: z1,
            },
            Ring {
                sides: n,
                circumradius: rk,
                z: z1,
            },
            Ring {
                sides: n,
                circumradius: rk,
                z: z2,
            },
        ]
    }
}

/// A screw, mm: a round shank standing on z = 0 under a hexagon head. The hexagon has a corner on
/// +x (flats facing ±y); the shank is a `segments`-gon whose vertices lie on its diameter.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScrewShape {
    /// Width of the hexagon head across flats, mm.
    pub head_across_flats: f64,
    /// Height of the head, mm.
    pub head_height: f64,
    /// Diameter of the shank, mm.
    pub shank_diameter: f64,
    /// Length of the shank below the head, mm.
    pub shank_length: f64,
    /// Vertices around the shank.
    pub segments: u32,
}

impl ScrewShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("head_across_flats", self.head_across_flats)?;
        positive("head_height", self.head_height)?;
        positive("shank_diameter", self.shank_diameter)?;
        positive("shank_length", self.shank_length)?;
        check_segments(self.segments)?;
        // Inside the hexagon's inscribed circle, every shank vertex sees its nearest corner, which
        // the annulus under the head needs.
        if self.shank_diameter >= self.head_across_flats {
            return Err(invalid(
                "shank_diameter",
                self.shank_diameter,
                "must be below head_across_flats",
            ));
        }
        Ok(())
    }

    /// Shank side, the annulus under the head, head side, in surface order.
    pub(super) fn profile(&self) -> Vec<Ring> {
        let n = self.segments as usize;
        let rs = self.shank_diameter * MM / 2.0;
        let rh = self.head_across_flats * MM / 2.0 / (PI / 6.0).cos();
        let (z1, z2) = (
            self.shank_length * MM,
            (self.shank_length + self.head_height) * MM,
        );
        vec![
            Ring {
                sides: n,
                circumradius: rs,
                z: 0.0,
            },
            Ring {
                sides: n,
                circumradius: rs,
                z: z1,
            },
            Ring {
                sides: 6,
                circumradius: rh,
                z: z1,
            },
            Ring {
                sides: 6,
                circumradius: rh,
                z: z2,
            },
        ]
    }
}
