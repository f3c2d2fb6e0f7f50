//! The star family: `arms` straight arms of equal width radiating from a centre at equal angles,
//! optionally joined by a straight web across each gap; extruded along z.
//!
//! This is how the manifest models the paper's morphing series `3t`, `3ts`, `3t2s`: the same
//! three arms with a web that fills more of each gap, so the volume grows while the arms' parallel
//! sides (the grasp directions) shrink.

use super::polygon::Point2;
use super::{invalid, positive, ShapeError, MM};
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A star of arms, mm. The first arm points along +y; the others follow counter-clockwise.
///
/// Each arm is a bar `arm_width` wide whose square tip lies `arm_length` from the centre. Without
/// `stub`, neighbouring arms meet at inner corners. With `stub`, a straight web joins neighbouring
/// arms' sides at `arm_length - stub` from the centre, so each arm keeps only `stub` of its
/// parallel sides beyond the web.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StarShape {
    /// Number of arms, 3 to 12.
    pub arms: u32,
    /// Width of each arm, mm.
    pub arm_width: f64,
    /// Distance from the centre to each arm's tip, mm.
    pub arm_length: f64,
    /// Length of each arm's parallel sides left beyond the web, mm; no web when absent.
    #[serde(default)]
    pub stub: Option<f64>,
    /// Extrusion, mm.
    pub thickness: f64,
}

impl StarShape {
    /// Distance along an arm from the centre to the inner corner where its side meets the
    /// neighbouring arm's side, mm.
    pub fn inner_corner(&self) -> f64 {
        self.arm_width / 2.0 / (PI / self.arms as f64).tan()
    }

    pub(super) fn check(&self) -> Result<(), ShapeError> {
        if !(3..=12).contains(&self.arms) {
            return Err(invalid("arms", self.arms, "must be 3 to 12"));
        }
        positive("arm_width", self.arm_width)?;
        positive("arm_length", self.arm_length)?;
        positive("thickness", self.thickness)?;
        let corner = self.inner_corner();
        if self.arm_length <= corner + 1e-3 {
            return Err(invalid(
                "arm_length",
                self.arm_length,
                &format!("must exceed {corner:.3} mm, where the arms' sides meet"),
            ));
        }
        if let Some(stub) = self.stub {
            positive("stub", stub)?;
            let free = self.arm_length - corner;
            if stub >= free - 1e-3 {
                return Err(invalid(
                    "stub",
                    stub,
                    &format!("must be below the arms' free side length {free:.3} mm"),
                ));
            }
        }
        Ok(())
    }

    /// The outline, counter-clockwise, m, centred on the star's centre.
    ///
    /// Per arm, going round: (web end on the right side,) right tip corner, left tip corner, then
    /// either the web end on the left side or the inner corner with the next arm.
    pub(super) fn outline(&self) -> Vec<Point2> {
        let n = self.arms as usize;
        let (h, l) = (self.arm_width * MM / 2.0, self.arm_length * MM);
        let half_gap = PI / n as f64;
        let mut out = Vec::with_capacity(4 * n);
        for k in 0..n {
            let theta = FRAC_PI_2 + TAU * k as f64 / n as f64;
            let (d, nrm) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
            // A point `t` along the arm's axis and `u` to its left.
            let at = |t: f64, u: f64| [t * d[0] + u * nrm[0], t * d[1] + u * nrm[1]];
            match self.stub {
                Some(stub) => {
                    let web = l - stub * MM;
                    out.extend([at(web, -h), at(l, -h), at(l, h), at(web, h)]);
                }
                None => {
                    let r = h / half_gap.sin();
                    let b = theta + half_gap;
                    out.extend([at(l, -h), at(l, h), [r * b.cos(), r * b.sin()]]);
                }
            }
        }
        out
    }
}
