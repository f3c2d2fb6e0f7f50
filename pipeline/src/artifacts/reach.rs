//! `reach.parquet`: for every placement at the station, every sampled rotation about the station's
//! vertical axis, and every usable grasp there: can the arm do approach, grasp and lift?

use super::{
    read_artifact_columns, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance, Schema,
    Table,
};
use crate::reach::ReachRow;
use regrasp_query::ids::{GraspId, PlacementId};
use std::path::Path;

macro_rules! joints {
    ($pose:literal) => {
        [
            ColumnSpec {
                name: concat!($pose, "_q1"),
                kind: F64,
                unit: "rad",
                doc: concat!("Joint 1 at the ", $pose, " pose (NaN when infeasible)."),
            },
            ColumnSpec {
                name: concat!($pose, "_q2"),
                kind: F64,
                unit: "rad",
                doc: "Joint 2.",
            },
            ColumnSpec {
                name: concat!($pose, "_q3"),
                kind: F64,
                unit: "rad",
                doc: "Joint 3.",
            },
            ColumnSpec {
                name: concat!($pose, "_q4"),
                kind: F64,
                unit: "rad",
                doc: "Joint 4.",
            },
            ColumnSpec {
                name: concat!($pose, "_q5"),
                kind: F64,
                unit: "rad",
                doc: "Joint 5.",
            },
            ColumnSpec {
                name: concat!($pose, "_q6"),
                kind: F64,
                unit: "rad",
                doc: "Joint 6.",
            },
        ]
    };
}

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
const APPROACH: [ColumnSpec; 6] = joints!("approach");
const GRASP: [ColumnSpec; 6] = joints!("grasp");
const LIFT: [ColumnSpec; 6] = joints!("lift");

const fn concat_specs() -> [ColumnSpec; 26] {
    let mut out = [HEAD[0]; 26];
    let mut i = 0;
    while i < 7 {
        out[i] = HEAD[i];
        i += 1;
    }
    out[7] = BRANCH[0];
    let mut j = 0;
    while j < 6 {
        out[8 + j] = APPROACH[j];
        out[14 + j] = GRASP[j];
        out[20 + j] = LIFT[j];
        j += 1;
    }
    out
}

const COLUMNS: [ColumnSpec; 26] = concat_specs();

/// The schema of `reach.parquet`.
pub const REACH: Schema = Schema {
    name: "reach",
    version: 1,
    columns: &COLUMNS,
};

/// The reach table.
pub fn reach_table(object: &str, rows: &[ReachRow]) -> Table {
    let mut cols = vec![
        Column::Utf8(vec![object.to_string(); rows.len()]),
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
    for pose in 0..3 {
        for j in 0..6 {
            cols.push(Column::F64(
                rows.iter().map(|r| r.joints[pose][j]).collect(),
            ));
        }
    }
    Table::new(&REACH, cols)
}

/// Reads `reach.parquet`, checking ids against the placement and grasp counts. Without
/// `with_joints` the 18 joint columns are not read (the rows' joints are NaN): the graph stage
/// needs only the outcomes.
pub fn read_reach(
    path: &Path,
    placement_count: usize,
    grasp_count: usize,
    with_joints: bool,
) -> Result<(Vec<ReachRow>, Provenance), ArtifactError> {
    let outcome: Vec<&str> = COLUMNS[..8].iter().map(|c| c.name).collect();
    let (t, prov) = read_artifact_columns(path, &REACH, (!with_joints).then_some(&outcome[..]))?;
    let (ps, ss, ys, gs) = (
        t.u32("placement_id")?,
        t.u32("sample")?,
        t.f64("yaw")?,
        t.u32("grasp_id")?,
    );
    let (fs, rs, bs) = (t.bool("feasible")?, t.utf8("reason")?, t.u32("branch")?);
    let mut q: Vec<&[f64]> = Vec::with_capacity(18);
    if with_joints {
        for spec in &COLUMNS[8..] {
            q.push(t.f64(spec.name)?);
        }
    }
    let mut out = Vec::with_capacity(t.rows());
    for r in 0..t.rows() {
        t.id_below(r, "placement_id", ps[r], placement_count, "placements")?;
        t.id_below(r, "grasp_id", gs[r], grasp_count, "grasps")?;
        let mut joints = [[f64::NAN; 6]; 3];
        for (i, col) in q.iter().enumerate() {
            joints[i / 6][i % 6] = col[r];
        }
        if with_joints && fs[r] && joints.iter().flatten().any(|v| !v.is_finite()) {
            return Err(t.row_error(r, "grasp_q1", "a feasible row has non-finite joints"));
        }
        if fs[r] != rs[r].is_empty() {
            return Err(t.row_error(
                r,
                "reason",
                "must be empty exactly when the row is feasible",
            ));
        }
        out.push(ReachRow {
            placement: PlacementId(ps[r]),
            sample: ss[r],
            yaw: ys[r],
            grasp: GraspId(gs[r]),
            reason: if fs[r] { None } else { Some(rs[r].clone()) },
            branch: bs[r],
            joints,
        });
    }
    Ok((out, prov))
}
