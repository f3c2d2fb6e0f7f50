//! `reach.parquet`: for every placement at the station, every sampled rotation about the station's
//! vertical axis, and every usable grasp there: can the arm do approach, grasp and lift, and on
//! which IK branch?
//!
//! The joint values are not stored (schema version 2; version 1 held 18 f64 columns of them,
//! 97 % of the file). They are a pure function of the row: `regrasp_query::pick::PickChecker::check`
//! at the row's pose (`reach::world_t_object`) and grasp gives them, with the same branch and the
//! same failure reason, as the planner recomputes them for the steps of a plan.

use super::{
    read_artifact_columns, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance, Schema,
    Strings, Table,
};
use crate::reach::ReachRow;
use regrasp_query::ids::{GraspId, PlacementId};
use std::path::Path;

const HEAD: [ColumnSpec; 7] = [
    ColumnSpec { name: "object", kind: Utf8, unit: "", doc: "The object's name." },
    ColumnSpec { name: "placement_id", kind: U32, unit: "", doc: "The placement (row of placements.parquet)." },
    ColumnSpec {
        name: "sample",
        kind: U32,
        unit: "",
        doc: "Index of the rotation sample about the station's vertical axis (plane: yaw on the table; pin: azimuth about the pin; gripper: always 0).",
    },
    ColumnSpec {
        name: "yaw",
        kind: F64,
        unit: "rad",
        doc: "The rotation: world_T_object = world_T_station * Rz(yaw) * station_t_object.",
    },
    ColumnSpec { name: "grasp_id", kind: U32, unit: "", doc: "The robot grasp (usable at the placement)." },
    ColumnSpec { name: "feasible", kind: Bool, unit: "", doc: "True when approach, grasp and lift are all reachable on one IK branch without collision." },
    ColumnSpec { name: "reason", kind: Utf8, unit: "", doc: "Why not, when infeasible (e.g. `grasp: unreachable`, `lift: collision forearm-table`); empty when feasible." },
];
const BRANCH: [ColumnSpec; 1] = [ColumnSpec {
    name: "branch",
    kind: U32,
    unit: "",
    doc: "The IK branch used at all three poses (shoulder, elbow, wrist bits); 0 when infeasible.",
}];
const fn concat_specs() -> [ColumnSpec; 8] {
    let mut out = [HEAD[0]; 8];
    let mut i = 0;
    while i < 7 {
        out[i] = HEAD[i];
        i += 1;
    }
    out[7] = BRANCH[0];
    out
}

const COLUMNS: [ColumnSpec; 8] = concat_specs();

/// The schema of `reach.parquet`.
pub const REACH: Schema = Schema {
    name: "reach",
    version: 2,
    columns: &COLUMNS,
};

/// The reach table.
pub fn reach_table(object: &str, rows: &[ReachRow]) -> Table {
    let cols = vec![
        Column::Utf8(Strings::repeat(object, rows.len())),
        Column::U32(rows.iter().map(|r| r.placement.0).collect()),
        Column::U32(rows.iter().map(|r| r.sample).collect()),
        Column::F64(rows.iter().map(|r| r.yaw).collect()),
        Column::U32(rows.iter().map(|r| r.grasp.0).collect()),
        Column::Bool(rows.iter().map(|r| r.reason.is_none()).collect()),
        Column::Utf8(
            rows.iter()
                .map(|r| r.reason.clone().unwrap_or_default())
                .collect(),
        ),
        Column::U32(rows.iter().map(|r| r.branch).collect()),
    ];
    Table::new(&REACH, cols)
}

/// The rows of `reach.parquet` as columns, as the graph stage holds them: no joints, and the
/// reasons dictionary-coded (a few dozen distinct texts over millions of rows).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReachColumns {
    /// The placement of each row.
    pub placement: Vec<u32>,
    /// The rotation sample.
    pub sample: Vec<u32>,
    /// The rotation about the station's vertical axis, rad.
    pub yaw: Vec<f64>,
    /// The robot grasp.
    pub grasp: Vec<u32>,
    /// Why the row is infeasible; empty exactly when it is feasible.
    pub reason: Strings,
    /// The IK branch (0 to 7; 0 when infeasible).
    pub branch: Vec<u8>,
}

impl ReachColumns {
    /// The columns of `rows`.
    pub fn from_rows(rows: &[ReachRow]) -> ReachColumns {
        debug_assert!(rows.iter().all(|r| r.reason.as_deref() != Some("")));
        ReachColumns {
            placement: rows.iter().map(|r| r.placement.0).collect(),
            sample: rows.iter().map(|r| r.sample).collect(),
            yaw: rows.iter().map(|r| r.yaw).collect(),
            grasp: rows.iter().map(|r| r.grasp.0).collect(),
            reason: rows
                .iter()
                .map(|r| r.reason.as_deref().unwrap_or(""))
                .collect(),
            branch: rows.iter().map(|r| r.branch as u8).collect(),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.grasp.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.grasp.is_empty()
    }

    /// Whether row `r` is feasible.
    pub fn feasible(&self, r: usize) -> bool {
        self.reason[r].is_empty()
    }

    /// The rows, with NaN joints (the artifact holds none).
    pub fn rows(&self) -> Vec<ReachRow> {
        (0..self.len())
            .map(|r| ReachRow {
                placement: PlacementId(self.placement[r]),
                sample: self.sample[r],
                yaw: self.yaw[r],
                grasp: GraspId(self.grasp[r]),
                reason: (!self.feasible(r)).then(|| self.reason[r].to_string()),
                branch: u32::from(self.branch[r]),
                joints: [[f64::NAN; 6]; 3],
            })
            .collect()
    }
}

/// Reads `reach.parquet` into rows, checking ids against the placement and grasp counts (see
/// [`read_reach_columns`]). The artifact holds no joint values (see the module's documentation):
/// the rows' joints are NaN.
pub fn read_reach(
    path: &Path,
    placement_count: usize,
    grasp_count: usize,
) -> Result<(Vec<ReachRow>, Provenance), ArtifactError> {
    let (columns, prov) = read_reach_columns(path, placement_count, grasp_count)?;
    Ok((columns.rows(), prov))
}

/// Reads `reach.parquet` into columns, checking every row: ids below the placement and grasp
/// counts, a branch of 0 to 7, and a reason exactly when the row is infeasible.
pub fn read_reach_columns(
    path: &Path,
    placement_count: usize,
    grasp_count: usize,
) -> Result<(ReachColumns, Provenance), ArtifactError> {
    let (mut t, prov) = read_artifact_columns(path, &REACH, None)?;
    // Every column's type is checked here, before any is moved out.
    let (ps, gs) = (t.u32("placement_id")?, t.u32("grasp_id")?);
    let _ = (t.u32("sample")?, t.f64("yaw")?);
    let (fs, rs, bs) = (t.bool("feasible")?, t.utf8("reason")?, t.u32("branch")?);
    // Whether each distinct reason is empty, looked up by the rows' keys.
    let empty: Vec<bool> = rs.values().iter().map(|v| v.is_empty()).collect();
    let keys = rs.keys();
    for r in 0..t.rows() {
        t.id_below(r, "placement_id", ps[r], placement_count, "placements")?;
        t.id_below(r, "grasp_id", gs[r], grasp_count, "grasps")?;
        if bs[r] >= 8 {
            return Err(t.row_error(
                r,
                "branch",
                format!("{} is not an IK branch (0 to 7)", bs[r]),
            ));
        }
        if fs[r] != empty[keys[r] as usize] {
            return Err(t.row_error(
                r,
                "reason",
                "must be empty exactly when the row is feasible",
            ));
        }
    }
    let branch = bs.iter().map(|&b| b as u8).collect();
    // The checked columns move out of the table: the screw's reach is 4.5 M rows.
    let mut take = |name: &str| t.take(name);
    let (Column::U32(placement), Column::U32(sample), Column::F64(yaw), Column::U32(grasp)) = (
        take("placement_id")?,
        take("sample")?,
        take("yaw")?,
        take("grasp_id")?,
    ) else {
        unreachable!("the column types were checked above");
    };
    let Column::Utf8(reason) = take("reason")? else {
        unreachable!("the column type was checked above");
    };
    let columns = ReachColumns {
        placement,
        sample,
        yaw,
        grasp,
        reason,
        branch,
    };
    Ok((columns, prov))
}
