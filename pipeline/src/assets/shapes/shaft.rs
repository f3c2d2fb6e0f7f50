//! Shafts, as stacked solids of revolution about z: the stepped shaft.

use super::revolve::Ring;
use super::{check_segments, invalid, positive, ShapeError, MM};
use serde::Deserialize;

/// One section of a stepped shaft, mm.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftStep {
    /// Diameter of the section, mm.
    pub diameter: f64,
    /// Length of the section along the axis, mm.
    pub length: f64,
}

/// A stepped shaft, mm: round sections stacked along z from z = 0, in the order listed, with a
/// flat shoulder wherever the diameter changes. Every section is a `segments`-gon whose vertices
/// lie on its diameter.
///
/// ```toml
/// kind = "stepped_shaft"
/// steps = [{ diameter = 20.0, length = 40.0 }, { diameter = 30.0, length = 20.0 }]
/// segments = 64
/// ```
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteppedShaftShape {
    /// The sections, bottom first: 2 to 8.
    pub steps: Vec<ShaftStep>,
    /// Vertices around each section.
    pub segments: u32,
}

impl SteppedShaftShape {
    pub(super) fn check(&self) -> Result<(), ShapeError> {
        let count = self.steps.len();
        if !(2..=8).contains(&count) {
            return Err(invalid(
                "steps",
                format!("a list of {count}"),
                "must list 2 to 8 sections",
            ));
        }
        for (i, step) in self.steps.iter().enumerate() {
            positive(&format!("steps[{i}].diameter"), step.diameter)?;
            positive(&format!("steps[{i}].length"), step.length)?;
            // Equal neighbours would make a shoulder of zero width: one section, written twice.
            if i > 0 && step.diameter == self.steps[i - 1].diameter {
                let reason = format!(
                    "must differ from steps[{}].diameter (merge the two sections)",
                    i - 1
                );
                return Err(invalid(
                    &format!("steps[{i}].diameter"),
                    step.diameter,
                    &reason,
                ));
            }
        }
        check_segments(self.segments)
    }

    /// The total length, mm.
    pub fn length(&self) -> f64 {
        self.steps.iter().map(|s| s.length).sum()
    }

    /// Each section's side, bottom up; consecutive sections meet in a flat shoulder annulus.
    pub(super) fn profile(&self) -> Vec<Ring> {
        let n = self.segments as usize;
        let mut rings = Vec::with_capacity(2 * self.steps.len());
        let mut z = 0.0;
        for step in &self.steps {
            let r = step.diameter * MM / 2.0;
            rings.push(Ring {
                sides: n,
                circumradius: r,
                z: z * MM,
            });
            z += step.length;
            rings.push(Ring {
                sides: n,
                circumradius: r,
                z: z * MM,
            });
        }
        rings
    }
}
