//! The bar family: L, T and plus profiles of constant bar width, extruded along z.

use super::polygon::Point2;
use super::{invalid, positive, ShapeError, MM};
use serde::Deserialize;

/// An L profile: a long leg along x and a short leg along y, both `width` wide, meeting at a
/// square corner; extruded `thickness` along z. All lengths in mm; leg lengths are outer lengths.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElShape {
    /// Outer length of the long leg (along x), mm.
    pub long_leg: f64,
    /// Outer length of the short leg (along y), mm.
    pub short_leg: f64,
    /// Width of both legs, mm.
    pub width: f64,
    /// Extrusion, mm.
    pub thickness: f64,
}

impl ElShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("long_leg", self.long_leg)?;
        positive("short_leg", self.short_leg)?;
        positive("width", self.width)?;
        positive("thickness", self.thickness)?;
        if self.width >= self.short_leg.min(self.long_leg) {
            return Err(invalid(
                "width",
                self.width,
                "must be below both leg lengths",
            ));
        }
        Ok(())
    }

    /// The outline, counter-clockwise, m: the corner of the L at the origin.
    pub(super) fn outline(&self) -> Vec<Point2> {
        let (l, s, w) = (self.long_leg * MM, self.short_leg * MM, self.width * MM);
        vec![[0.0, 0.0], [l, 0.0], [l, w], [w, w], [w, s], [0.0, s]]
    }
}

/// A T profile: a top bar along x, and a stem below its middle along -y; extruded along z. mm.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TeeShape {
    /// Length of the top bar (along x), mm.
    pub bar_length: f64,
    /// Width of the top bar (along y), mm.
    pub bar_width: f64,
    /// Length of the stem below the bar (along y), mm.
    pub stem_length: f64,
    /// Width of the stem (along x), mm.
    pub stem_width: f64,
    /// Extrusion, mm.
    pub thickness: f64,
}

impl TeeShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("bar_length", self.bar_length)?;
        positive("bar_width", self.bar_width)?;
        positive("stem_length", self.stem_length)?;
        positive("stem_width", self.stem_width)?;
        positive("thickness", self.thickness)?;
        if self.stem_width >= self.bar_length {
            return Err(invalid(
                "stem_width",
                self.stem_width,
                "must be below bar_length",
            ));
        }
        Ok(())
    }

    /// The outline, counter-clockwise, m: the stem's foot centred on the origin.
    pub(super) fn outline(&self) -> Vec<Point2> {
        let (b, s) = (self.bar_length * MM / 2.0, self.stem_width * MM / 2.0);
        let (y1, y2) = (
            self.stem_length * MM,
            (self.stem_length + self.bar_width) * MM,
        );
        vec![
            [-s, 0.0],
            [s, 0.0],
            [s, y1],
            [b, y1],
            [b, y2],
            [-b, y2],
            [-b, y1],
            [-s, y1],
        ]
    }
}

/// A plus profile: two bars of equal `width` crossing at their middles, `span` tip to tip both
/// ways; extruded along z. mm.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossShape {
    /// Tip-to-tip length of both bars, mm.
    pub span: f64,
    /// Width of both bars, mm.
    pub width: f64,
    /// Extrusion, mm.
    pub thickness: f64,
}

impl CrossShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        positive("span", self.span)?;
        positive("width", self.width)?;
        positive("thickness", self.thickness)?;
        if self.width >= self.span {
            return Err(invalid("width", self.width, "must be below span"));
        }
        Ok(())
    }

    /// The outline, counter-clockwise, m: centred on the origin.
    #[rustfmt::skip]
    pub(super) fn outline(&self) -> Vec<Point2> {
        let (h, a) = (self.span * MM / 2.0, self.width * MM / 2.0);
        vec![
            [a, -h], [a, -a], [h, -a], [h, a], [a, a], [a, h],
            [-a, h], [-a, a], [-h, a], [-h, -a], [-a, -a], [-a, -h],
        ]
    }
}
