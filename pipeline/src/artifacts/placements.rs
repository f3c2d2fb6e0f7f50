//! `placements.parquet` (one row per placement of the object on a support at the station) and
//! `placement_grasps.parquet` (the robot grasps usable at each placement).

use super::{
    pose_columns, read_artifact, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance,
    Schema, Strings, Table,
};
use crate::placements::{PlacementLimit, PlacementRow};
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::support::Support;
use std::path::Path;

/// The schema of `placements.parquet`.
pub const PLACEMENTS: Schema = Schema {
    name: "placements",
    version: 2,
    columns: &[
        ColumnSpec { name: "placement_id", kind: U32, unit: "", doc: "Placement id, dense from 0 in row order." },
        ColumnSpec { name: "object", kind: Utf8, unit: "", doc: "The object's name." },
        ColumnSpec { name: "support", kind: Utf8, unit: "", doc: "`plane`, `pin` or `gripper`." },
        ColumnSpec {
            name: "fixed_grasp_id",
            kind: I32,
            unit: "",
            doc: "For `gripper`: the grasp of the fixed gripper holding the part (row of grasps.parquet); -1 otherwise.",
        },
        ColumnSpec {
            name: "px",
            kind: F64,
            unit: "m",
            doc: "Pose of the object in the station frame (`station_t_object`; origin on the table at the station, axes as the world's; the pin's foot is its origin and the fixed gripper stands on its z axis), x. Plane and pin placements leave the yaw about the station z axis free: their yaw is canonical.",
        },
        ColumnSpec { name: "py", kind: F64, unit: "m", doc: "Position y." },
        ColumnSpec { name: "pz", kind: F64, unit: "m", doc: "Position z." },
        ColumnSpec { name: "qw", kind: F64, unit: "", doc: "Orientation, unit quaternion w (>= 0)." },
        ColumnSpec { name: "qx", kind: F64, unit: "", doc: "Quaternion x." },
        ColumnSpec { name: "qy", kind: F64, unit: "", doc: "Quaternion y." },
        ColumnSpec { name: "qz", kind: F64, unit: "", doc: "Quaternion z." },
        ColumnSpec {
            name: "stability",
            kind: F64,
            unit: "",
            doc: "Plane: stability margin (distance from the projected centre of mass to the facet boundary over its height). Pin: the largest factor by which both friction coefficients can be divided with equilibrium still possible. Gripper: the fixed grasp's force-closure quality (rad).",
        },
        ColumnSpec {
            name: "limited_by",
            kind: Utf8,
            unit: "",
            doc: "The stage's margin closest to its threshold: `plane_margin` (plane), `friction` (the friction divisor against `pin_safety_factor`) or `tipping` (how firmly the pin blocks the tipping, against `pin_min_tip_block`) for a pin placement, `hold` (the pads' hold of the part's weight against `grip_safety_factor`) for a gripper placement.",
        },
        ColumnSpec {
            name: "margin",
            kind: F64,
            unit: "",
            doc: "That margin over its threshold: at least 1 for every placement kept.",
        },
    ],
};

/// The schema of `placement_grasps.parquet`.
pub const PLACEMENT_GRASPS: Schema = Schema {
    name: "placement_grasps",
    version: 1,
    columns: &[
        ColumnSpec { name: "object", kind: Utf8, unit: "", doc: "The object's name." },
        ColumnSpec { name: "placement_id", kind: U32, unit: "", doc: "The placement." },
        ColumnSpec {
            name: "grasp_id",
            kind: U32,
            unit: "",
            doc: "A robot grasp whose gripper, open on the approach and closed at the grasp, hits neither the table nor the support at this placement.",
        },
    ],
};

/// The placements table, ids in row order, with each placement's limiting margin.
pub fn placements_table(object: &str, rows: &[PlacementRow], limits: &[PlacementLimit]) -> Table {
    assert_eq!(rows.len(), limits.len(), "one limit per placement");
    let mut columns = vec![
        Column::U32((0..rows.len() as u32).collect()),
        Column::Utf8(Strings::repeat(object, rows.len())),
        Column::Utf8(rows.iter().map(|r| r.support.name().to_string()).collect()),
        Column::I32(
            rows.iter()
                .map(|r| r.fixed_grasp.map_or(-1, |g| g.0 as i32))
                .collect(),
        ),
    ];
    columns.extend(pose_columns(rows.iter().map(|r| &r.station_t_object)));
    columns.extend([
        Column::F64(rows.iter().map(|r| r.stability).collect()),
        Column::Utf8(limits.iter().map(|l| l.by.to_string()).collect()),
        Column::F64(limits.iter().map(|l| l.ratio).collect()),
    ]);
    Table::new(&PLACEMENTS, columns)
}

/// The usable-grasps table from (placement, grasp) pairs.
pub fn placement_grasps_table(object: &str, pairs: &[(PlacementId, GraspId)]) -> Table {
    Table::new(
        &PLACEMENT_GRASPS,
        vec![
            Column::Utf8(Strings::repeat(object, pairs.len())),
            Column::U32(pairs.iter().map(|p| p.0 .0).collect()),
            Column::U32(pairs.iter().map(|p| p.1 .0).collect()),
        ],
    )
}

/// Reads `placements.parquet` (ids checked dense; fixed grasps checked below `grasp_count`).
pub fn read_placements(
    path: &Path,
    grasp_count: usize,
) -> Result<(Vec<PlacementRow>, Provenance), ArtifactError> {
    let (t, prov) = read_artifact(path, &PLACEMENTS)?;
    let ids = t.u32("placement_id")?;
    let support = t.utf8("support")?;
    let fixed = t.i32("fixed_grasp_id")?;
    let poses = t.poses()?;
    let stability = t.f64("stability")?;
    let mut out = Vec::with_capacity(t.rows());
    for r in 0..t.rows() {
        if ids[r] != r as u32 {
            return Err(t.row_error(
                r,
                "placement_id",
                format!("{} where {r} was expected", ids[r]),
            ));
        }
        let s = Support::from_name(&support[r]).ok_or_else(|| {
            t.row_error(
                r,
                "support",
                format!("`{}` is not plane, pin or gripper", &support[r]),
            )
        })?;
        let fixed_grasp = match (s, fixed[r]) {
            (Support::Gripper, g) if g >= 0 && (g as usize) < grasp_count => {
                Some(GraspId(g as u32))
            }
            (Support::Gripper, g) => {
                return Err(t.row_error(
                    r,
                    "fixed_grasp_id",
                    format!("{g} is not a grasp id (the object has {grasp_count})"),
                ))
            }
            (_, -1) => None,
            (_, g) => {
                return Err(t.row_error(
                    r,
                    "fixed_grasp_id",
                    format!("{g} on a {s} placement (expected -1)"),
                ))
            }
        };
        let pose = poses.pose(r)?;
        out.push(PlacementRow {
            support: s,
            fixed_grasp,
            station_t_object: pose,
            stability: stability[r],
        });
    }
    Ok((out, prov))
}

/// Reads `placement_grasps.parquet`, checking ids against the placement and grasp counts.
pub fn read_placement_grasps(
    path: &Path,
    placement_count: usize,
    grasp_count: usize,
) -> Result<(Vec<(PlacementId, GraspId)>, Provenance), ArtifactError> {
    let (t, prov) = read_artifact(path, &PLACEMENT_GRASPS)?;
    let (ps, gs) = (t.u32("placement_id")?, t.u32("grasp_id")?);
    let mut out = Vec::with_capacity(t.rows());
    for r in 0..t.rows() {
        t.id_below(r, "placement_id", ps[r], placement_count, "placements")?;
        t.id_below(r, "grasp_id", gs[r], grasp_count, "grasps")?;
        out.push((PlacementId(ps[r]), GraspId(gs[r])));
    }
    Ok((out, prov))
}

#[cfg(test)]
mod tests {
    use super::super::write_artifact;
    use super::*;
    use regrasp_query::math::Pose;
    use std::collections::BTreeMap;

    #[test]
    fn placements_round_trip_with_their_limiting_margins() {
        let rows = vec![
            PlacementRow {
                support: Support::Plane,
                fixed_grasp: None,
                station_t_object: Pose::identity(),
                stability: 0.3,
            },
            PlacementRow {
                support: Support::Pin,
                fixed_grasp: None,
                station_t_object: Pose::translation(0.01, 0.0, 0.0),
                stability: 2.0,
            },
            PlacementRow {
                support: Support::Gripper,
                fixed_grasp: Some(GraspId(4)),
                station_t_object: Pose::identity(),
                stability: 0.1,
            },
        ];
        let limits = [
            PlacementLimit {
                by: "plane_margin",
                ratio: 6.0,
            },
            PlacementLimit {
                by: "tipping",
                ratio: 1.25,
            },
            PlacementLimit {
                by: "hold",
                ratio: 9.5,
            },
        ];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("placements.parquet");
        let provenance = Provenance {
            schema: PLACEMENTS.name.into(),
            schema_version: PLACEMENTS.version,
            object: "box".into(),
            mesh_sha256: "0".repeat(64),
            params: BTreeMap::new(),
            upstream: BTreeMap::new(),
        };
        write_artifact(
            &path,
            &PLACEMENTS,
            &placements_table("box", &rows, &limits),
            &provenance,
        )
        .unwrap();
        let (back, _) = read_placements(&path, 5).unwrap();
        assert_eq!(back, rows);
        let (t, _) = read_artifact(&path, &PLACEMENTS).unwrap();
        assert_eq!(
            t.utf8("limited_by").unwrap().iter().collect::<Vec<_>>(),
            ["plane_margin", "tipping", "hold"]
        );
        assert_eq!(t.f64("margin").unwrap(), [6.0, 1.25, 9.5]);
    }
}
