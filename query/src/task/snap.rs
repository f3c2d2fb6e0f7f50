//! Snapping a measured pose of the part to the stable table placement it rests in.
//!
//! A camera gives `world_T_object` with a few millimetres and degrees of error. A part lying on
//! the table rests in one of its plane placements, turned about world z and carried in x and y;
//! its pose is therefore known once the placement and (x, y, yaw) are. The placement is the one
//! whose down direction (world -z in the object frame) is nearest the measured one; yaw is the
//! rotation about z nearest the measured rotation with that placement's tilt; x and y keep the
//! centre of the part's box where it was measured. The measured height of that centre must agree
//! with the placement's (a part held above the table is not resting on it).
//!
//! A pose beyond the tolerance is refused with the nearest placement and how far it is: snapping
//! a part that is not at rest (leaning on something, on its way down, misdetected) would plan a
//! pick from a pose the part is not in.

use crate::ids::PlacementId;
use crate::math::{pose_xyz_yaw, Point3, Pose, Real, Vector3};
use crate::planner::TablePose;
use crate::store::ObjectData;
use crate::support::Support;
use serde::{Deserialize, Serialize};

/// How far a measured pose may be from a resting pose and still snap to it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Largest angle between the measured and the placement's down directions, rad.
    #[serde(default = "default_angle")]
    pub angle: Real,
    /// Largest difference between the measured and the resting height of the part box's centre,
    /// m.
    #[serde(default = "default_height")]
    pub height: Real,
}

fn default_angle() -> Real {
    5f64.to_radians()
}

fn default_height() -> Real {
    0.005
}

impl Default for Tolerance {
    /// 5 degrees and 5 mm: above a camera's usual error (2 mm, 2 degrees) with room for the tilt
    /// a measurement error gives the box centre's height; below the smallest angle between two
    /// resting poses of the parts we plan (about 20 degrees).
    fn default() -> Self {
        Tolerance {
            angle: default_angle(),
            height: default_height(),
        }
    }
}

impl Tolerance {
    /// `Some(reason)` when a value is not a finite non-negative number.
    pub fn invalid(&self) -> Option<String> {
        for (name, v) in [("angle", self.angle), ("height", self.height)] {
            if !(v.is_finite() && v >= 0.0) {
                return Some(format!(
                    "tolerance {name} = {v} must be a finite number >= 0"
                ));
            }
        }
        None
    }
}

/// A measured pose snapped to a plane placement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapped {
    /// The table pose it rests in.
    pub pose: TablePose,
    /// Angle between the measured and the placement's down directions, rad.
    pub angle: Real,
    /// Measured minus resting height of the part box's centre, m.
    pub height: Real,
}

/// The plane placement nearest a pose that did not snap, and how far it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// The placement.
    pub placement: PlacementId,
    /// Angle between the down directions, rad.
    pub angle: Real,
    /// Measured minus resting height of the part box's centre, m.
    pub height: Real,
}

impl std::fmt::Display for Nearest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "plane placement {}, {:.1} deg and {:.1} mm away",
            self.placement.0,
            self.angle.to_degrees(),
            self.height * 1e3
        )
    }
}

/// The resting pose of a measured `world_t_object`, or the nearest placement when none is within
/// `tolerance` (`None` when the object has no plane placement).
///
/// Behaviour: see the module documentation. Among the placements within the angle tolerance the
/// nearest in angle whose height also agrees wins; the result's x and y put the part box's centre
/// where it was measured, and its yaw is exact when the measured pose has no tilt error.
///
/// Performance: O(plane placements), a few hundred nanoseconds for the paper's parts.
pub fn snap(
    object: &ObjectData,
    world_t_object: &Pose,
    tolerance: &Tolerance,
) -> Result<Snapped, Option<Nearest>> {
    let centre = object.part_box.pose.translation.vector;
    let down = world_t_object.rotation.inverse() * -Vector3::z();
    let measured_centre = world_t_object * Point3::from(centre);
    let mut nearest: Option<Nearest> = None;
    let mut best: Option<Snapped> = None;
    for (i, p) in object.placements.iter().enumerate() {
        if p.support != Support::Plane {
            continue;
        }
        let s = &p.station_t_object;
        let own_down = s.rotation.inverse() * -Vector3::z();
        // atan2 of the cross and dot products: exact near 0, where acos loses half the digits.
        let angle = down.cross(&own_down).norm().atan2(down.dot(&own_down));
        let resting_centre = s * Point3::from(centre);
        let height = measured_centre.z - resting_centre.z;
        let candidate = Nearest {
            placement: PlacementId(i as u32),
            angle,
            height,
        };
        if nearest.is_none_or(|n| (angle, height.abs()) < (n.angle, n.height.abs())) {
            nearest = Some(candidate);
        }
        if angle > tolerance.angle
            || height.abs() > tolerance.height
            || best.is_some_and(|b| b.angle <= angle)
        {
            continue;
        }
        // The rotation about z nearest `measured * s⁻¹` (least squares over the x-y block).
        let a = (world_t_object.rotation * s.rotation.inverse()).to_rotation_matrix();
        let m = a.matrix();
        let yaw = (m[(1, 0)] - m[(0, 1)]).atan2(m[(0, 0)] + m[(1, 1)]);
        let turned = pose_xyz_yaw(0.0, 0.0, 0.0, yaw) * resting_centre;
        let pose = TablePose {
            placement: candidate.placement,
            x: measured_centre.x - turned.x,
            y: measured_centre.y - turned.y,
            yaw,
        };
        best = Some(Snapped {
            pose,
            angle,
            height,
        });
    }
    best.ok_or(nearest)
}

/// Reads a pose from a row-major 4x4 homogeneous matrix (the plan's and the task's form).
///
/// Behaviour: the bottom row must be (0, 0, 0, 1) and the upper-left 3x3 block a rotation to
/// within 1e-3 (orthonormal columns, determinant +1): a measured rotation printed with six
/// digits passes. The block is then replaced by the rotation nearest it.
pub fn pose_from_rows(rows: &[[Real; 4]; 4]) -> Result<Pose, String> {
    if let Some((r, c)) = (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .find(|&(r, c)| !rows[r][c].is_finite())
    {
        return Err(format!("element [{r}][{c}] = {} is not finite", rows[r][c]));
    }
    if rows[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!("the bottom row is {:?}, not [0, 0, 0, 1]", rows[3]));
    }
    let m = crate::math::Matrix3::from_fn(|r, c| rows[r][c]);
    let off = (m.transpose() * m - crate::math::Matrix3::identity())
        .abs()
        .max();
    if off > 1e-3 || m.determinant() <= 0.0 {
        return Err(format!(
            "the 3x3 block is not a rotation (|RᵀR - I| = {off:.2e}, det = {:.4}); give world_T_object as a rigid transform",
            m.determinant()
        ));
    }
    let rotation =
        nalgebra::Rotation3::from_matrix_eps(&m, 1e-12, 100, nalgebra::Rotation3::identity());
    Ok(Pose::from_parts(
        nalgebra::Translation3::new(rows[0][3], rows[1][3], rows[2][3]),
        rotation.into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{pose_to_rows, Quat};
    use crate::shapes::Obb;
    use crate::store::PlacementData;

    /// A 2 x 4 x 6 cm box resting on each of its six faces (the box centre at the origin).
    fn brick() -> ObjectData {
        let half = Vector3::new(0.01, 0.02, 0.03);
        let faces = [
            Vector3::x(),
            -Vector3::x(),
            Vector3::y(),
            -Vector3::y(),
            Vector3::z(),
            -Vector3::z(),
        ];
        let placements = faces
            .iter()
            .map(|n| {
                // Turn the face normal to world -z, then lift the box onto the table.
                let r = Quat::rotation_between(n, &-Vector3::z()).unwrap_or_else(|| {
                    Quat::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                });
                let h = n.abs().dot(&half);
                PlacementData {
                    support: Support::Plane,
                    station_t_object: Pose::from_parts(Vector3::new(0.0, 0.0, h).into(), r),
                    fixed_grasp: None,
                }
            })
            .collect();
        ObjectData {
            id: 0,
            name: "brick".into(),
            part_box: Obb::from_min_max(-half, half),
            grasps: Vec::new(),
            placements,
            usable: Vec::new(),
            ks: vec![0],
        }
    }

    #[test]
    fn every_resting_pose_snaps_back_to_itself_and_its_table_pose() {
        let o = brick();
        for (i, p) in o.placements.iter().enumerate() {
            let truth = TablePose {
                placement: PlacementId(i as u32),
                x: 0.4,
                y: -0.2,
                yaw: 2.5,
            };
            let s = snap(
                &o,
                &truth.world_t_object(&p.station_t_object),
                &Tolerance::default(),
            )
            .unwrap();
            assert_eq!(s.pose.placement, truth.placement);
            assert!(
                (s.pose.x - 0.4).abs() < 1e-12
                    && (s.pose.y + 0.2).abs() < 1e-12
                    && (s.pose.yaw - 2.5).abs() < 1e-12,
                "{s:?}"
            );
            assert!(s.angle < 1e-12 && s.height.abs() < 1e-12, "{s:?}");
        }
    }

    #[test]
    fn a_tilt_beyond_the_tolerance_or_a_raised_part_is_refused_with_the_nearest_placement() {
        let o = brick();
        let rest = TablePose {
            placement: PlacementId(4),
            x: 0.5,
            y: 0.0,
            yaw: 0.3,
        }
        .world_t_object(&o.placements[4].station_t_object);
        let tilt = |deg: f64| Pose::rotation(Vector3::x() * deg.to_radians()) * rest;
        assert_eq!(
            snap(&o, &tilt(4.0), &Tolerance::default())
                .unwrap()
                .pose
                .placement,
            PlacementId(4)
        );
        let n = snap(&o, &tilt(10.0), &Tolerance::default())
            .unwrap_err()
            .unwrap();
        assert_eq!(n.placement, PlacementId(4));
        assert!((n.angle.to_degrees() - 10.0).abs() < 1e-9, "{n}");
        let raised = Pose::translation(0.0, 0.0, 0.2) * rest;
        let n = snap(&o, &raised, &Tolerance::default())
            .unwrap_err()
            .unwrap();
        assert!((n.height - 0.2).abs() < 1e-12 && n.angle < 1e-9, "{n}");
        assert!(
            n.to_string()
                .contains("plane placement 4, 0.0 deg and 200.0 mm away"),
            "{n}"
        );
        // A wider tolerance accepts the tilt.
        let wide = Tolerance {
            angle: 12f64.to_radians(),
            height: 0.01,
        };
        assert_eq!(
            snap(&o, &tilt(10.0), &wide).unwrap().pose.placement,
            PlacementId(4)
        );
    }

    #[test]
    fn matrices_must_be_rigid_transforms() {
        let p = pose_xyz_yaw(0.1, 0.2, 0.3, 0.7);
        let rows = pose_to_rows(&p);
        let back = pose_from_rows(&rows).unwrap();
        assert!(
            (back.translation.vector - p.translation.vector).norm() < 1e-15
                && back.rotation.angle_to(&p.rotation) < 1e-12
        );
        // Six printed digits still pass and come back orthonormal.
        let rounded = rows.map(|r| r.map(|v| (v * 1e6).round() / 1e6));
        let r = pose_from_rows(&rounded)
            .unwrap()
            .rotation
            .to_rotation_matrix();
        assert!(
            (r.matrix().transpose() * r.matrix() - crate::math::Matrix3::identity())
                .abs()
                .max()
                < 1e-12
        );
        let mut scaled = rows;
        scaled[0][0] *= 1.1;
        assert!(pose_from_rows(&scaled)
            .unwrap_err()
            .contains("not a rotation"));
        let mut mirrored = rows;
        for row in mirrored.iter_mut().take(3) {
            row[2] = -row[2];
        }
        assert!(pose_from_rows(&mirrored).unwrap_err().contains("det = -1"));
        let mut bottom = rows;
        bottom[3][2] = 1.0;
        assert!(pose_from_rows(&bottom).unwrap_err().contains("bottom row"));
        let mut nan = rows;
        nan[1][3] = f64::NAN;
        assert!(pose_from_rows(&nan).unwrap_err().contains("[1][3] = NaN"));
    }
}
