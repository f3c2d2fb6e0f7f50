//! Why a plane placement keeps no usable grasp, said from the geometry for the stage summary: a
//! resting pose that the robot cannot pick is named with its reason, never hidden.
//!
//! A parallel gripper picks a part from the table by closing along a line that is nearly level
//! (a steep closing line puts the lower pad under the part, in the table). So the reason is one of
//! two: no grasp of the part closes nearly level in this pose (its grasp directions all cross the
//! face it rests on, as for a star whose only parallel sides are too short for the pads), or some
//! do, and the hand meets the table at every one of them (their contacts are too low for the
//! fingertips, or a finger would have to pass under an overhang lower than itself).

use super::Placement;
use regrasp_query::math::{Point3, Real, Vector3};
use std::fmt;

/// The steepest closing line, from level, that a pick from the table can use, rad.
pub const LEVEL_LIMIT: Real = std::f64::consts::FRAC_PI_6;

/// Why one plane placement has no usable grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct Unpickable {
    /// The placement's index.
    pub placement: u32,
    /// The part's height above the table in this pose, m.
    pub height: Real,
    /// The grasps of the part.
    pub grasps: usize,
    /// How many close within [`LEVEL_LIMIT`] of level in this pose.
    pub level: usize,
    /// The highest contact midpoint of those, m above the table.
    pub highest_level: Option<Real>,
}

impl fmt::Display for Unpickable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mm = |v: Real| v * 1e3;
        write!(
            f,
            "plane placement {} (part {:.1} mm tall) has no usable grasp of {}: ",
            self.placement,
            mm(self.height),
            self.grasps
        )?;
        match self.highest_level {
            None => write!(
                f,
                "none closes within {:.0} deg of level, so every pick would put a pad under the part, in the table",
                LEVEL_LIMIT.to_degrees()
            ),
            Some(h) => write!(
                f,
                "{} close nearly level, the highest {:.1} mm above the table, and at each the hand (closed, or open on the approach) meets the table",
                self.level,
                mm(h)
            ),
        }
    }
}

/// Each grasp's closing line in the object frame: its contacts' midpoint and the unit direction
/// from contact 0 to contact 1, as [`why_unpickable`] takes them.
pub fn closing_lines(grasps: &[crate::grasps::Grasp]) -> Vec<(Point3, Vector3)> {
    grasps
        .iter()
        .map(|g| {
            (
                Point3::from((g.contacts[0].coords + g.contacts[1].coords) * 0.5),
                (g.contacts[1] - g.contacts[0]).normalize(),
            )
        })
        .collect()
}

/// The reason of placement `index` (`p`, a plane placement of `vertices`), given each grasp's
/// contact midpoint and closing axis in the object frame.
pub fn why_unpickable(
    index: u32,
    p: &Placement,
    vertices: &[Point3],
    lines: &[(Point3, Vector3)],
) -> Unpickable {
    let pose = &p.station_t_object;
    let height = vertices
        .iter()
        .map(|v| (pose * v).z)
        .fold(Real::NEG_INFINITY, Real::max);
    let mut level = 0;
    let mut highest: Option<Real> = None;
    for (mid, axis) in lines {
        let steep = (pose.rotation * axis).z.abs().min(1.0).asin();
        if steep <= LEVEL_LIMIT {
            level += 1;
            let z = (pose * mid).z;
            highest = Some(highest.map_or(z, |h: Real| h.max(z)));
        }
    }
    Unpickable {
        placement: index,
        height,
        grasps: lines.len(),
        level,
        highest_level: highest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::{Origin, Support};
    use regrasp_query::math::Pose;

    fn resting(z: Real) -> Placement {
        Placement {
            support: Support::Plane,
            station_t_object: Pose::translation(0.0, 0.0, z),
            stability: Some(1.0),
            origin: Origin::Facet { facet: 0 },
        }
    }

    #[test]
    fn steep_closing_lines_do_not_count_and_level_ones_give_their_height() {
        // A 30 mm tall part resting with its bottom at z = 0 (object frame centred, so lifted 15 mm).
        let v = [Point3::new(0.0, 0.0, -0.015), Point3::new(0.0, 0.0, 0.015)];
        let p = resting(0.015);
        let vertical = (Point3::origin(), Vector3::z());
        let u = why_unpickable(3, &p, &v, &[vertical]);
        assert_eq!((u.level, u.highest_level), (0, None));
        assert!((u.height - 0.03).abs() < 1e-12);
        assert!(
            u.to_string().contains("none closes within 30 deg of level"),
            "{u}"
        );
        // Level lines at 2 mm and 8 mm above the table; one at 40 deg does not count.
        let tilted = Vector3::new(40f64.to_radians().cos(), 0.0, 40f64.to_radians().sin());
        let lines = [
            (Point3::new(0.0, 0.0, -0.013), Vector3::x()),
            (Point3::new(0.0, 0.0, -0.007), Vector3::y()),
            (Point3::new(0.0, 0.0, 0.01), tilted),
        ];
        let u = why_unpickable(3, &p, &v, &lines);
        assert_eq!(u.level, 2);
        assert!((u.highest_level.unwrap() - 0.008).abs() < 1e-12);
        assert!(u.to_string().starts_with("plane placement 3 (part 30.0 mm tall) has no usable grasp of 3: 2 close nearly level, the highest 8.0 mm"), "{u}");
    }
}
