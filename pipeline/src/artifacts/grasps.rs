//! `grasps.parquet`: one row per force-closure grasp of an object.

use super::{
    pose_columns, read_artifact, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance,
    Schema, Strings, Table,
};
use crate::grasps::{Grasp, GraspFamily};
use regrasp_query::math::{Point3, Vector3};
use std::path::Path;

const fn col(
    name: &'static str,
    kind: super::ColumnKind,
    unit: &'static str,
    doc: &'static str,
) -> ColumnSpec {
    ColumnSpec {
        name,
        kind,
        unit,
        doc,
    }
}

/// The schema of `grasps.parquet`.
pub const GRASPS: Schema = Schema {
    name: "grasps",
    version: 2,
    columns: &[
        col("grasp_id", U32, "", "Grasp id, dense from 0 in row order."),
        col("object", Utf8, "", "The object's name."),
        col("px", F64, "m", "TCP position in the object frame, x."),
        col("py", F64, "m", "TCP position in the object frame, y."),
        col("pz", F64, "m", "TCP position in the object frame, z."),
        col("qw", F64, "", "TCP orientation in the object frame, unit quaternion w (>= 0)."),
        col("qx", F64, "", "Quaternion x."),
        col("qy", F64, "", "Quaternion y."),
        col("qz", F64, "", "Quaternion z."),
        col("jaw_width", F64, "m", "Pad-to-pad distance with the pads on the part."),
        col("contact_depth", F64, "m", "Offset of the contacts from the TCP (the pads' centre) towards the fingertips, along the approach: the contacts are at (0, -w/2, d) and (0, +w/2, d) in the TCP frame."),
        col("c0x", F64, "m", "Contact of the pad at y = -w/2, object frame, x."),
        col("c0y", F64, "m", "Contact 0, y."),
        col("c0z", F64, "m", "Contact 0, z."),
        col("c1x", F64, "m", "Contact of the pad at y = +w/2, object frame, x."),
        col("c1y", F64, "m", "Contact 1, y."),
        col("c1z", F64, "m", "Contact 1, z."),
        col("n0x", F64, "", "Outward unit surface normal at contact 0, x."),
        col("n0y", F64, "", "Normal 0, y."),
        col("n0z", F64, "", "Normal 0, z."),
        col("n1x", F64, "", "Outward unit surface normal at contact 1, x."),
        col("n1y", F64, "", "Normal 1, y."),
        col("n1z", F64, "", "Normal 1, z."),
        col("quality", F64, "rad", "Force-closure margin: cone half-angle minus the contact line's angle to the inward normals."),
        col("family", Utf8, "", "`facet` (paired planar facets) or `curved` (antipodal sampler)."),
        col("source", U32, "", "Facet pair or curved sample the grasp came from (for coverage figures)."),
    ],
};

/// The table of `grasps` for `object`, ids in order.
pub fn grasps_table(object: &str, grasps: &[Grasp]) -> Table {
    let f = |g: fn(&Grasp) -> f64| Column::F64(grasps.iter().map(g).collect());
    let mut columns = vec![
        Column::U32((0..grasps.len() as u32).collect()),
        Column::Utf8(Strings::repeat(object, grasps.len())),
    ];
    columns.extend(pose_columns(grasps.iter().map(|g| &g.object_t_tcp)));
    columns.extend([
        f(|g| g.jaw_width),
        f(|g| g.contact_depth),
        f(|g| g.contacts[0].x),
        f(|g| g.contacts[0].y),
        f(|g| g.contacts[0].z),
        f(|g| g.contacts[1].x),
        f(|g| g.contacts[1].y),
        f(|g| g.contacts[1].z),
        f(|g| g.normals[0].x),
        f(|g| g.normals[0].y),
        f(|g| g.normals[0].z),
        f(|g| g.normals[1].x),
        f(|g| g.normals[1].y),
        f(|g| g.normals[1].z),
        f(|g| g.quality),
        Column::Utf8(grasps.iter().map(|g| g.family.name().to_string()).collect()),
        Column::U32(grasps.iter().map(|g| g.source).collect()),
    ]);
    Table::new(&GRASPS, columns)
}

/// Reads `grasps.parquet`: the grasps in id order (ids checked dense from 0) and the provenance.
pub fn read_grasps(path: &Path) -> Result<(Vec<Grasp>, Provenance), ArtifactError> {
    let (t, prov) = read_artifact(path, &GRASPS)?;
    let ids = t.u32("grasp_id")?;
    let c = |n: &str| t.f64(n);
    let poses = t.poses()?;
    let jaw = c("jaw_width")?;
    let depth = c("contact_depth")?;
    let cs = [
        [c("c0x")?, c("c0y")?, c("c0z")?],
        [c("c1x")?, c("c1y")?, c("c1z")?],
    ];
    let ns = [
        [c("n0x")?, c("n0y")?, c("n0z")?],
        [c("n1x")?, c("n1y")?, c("n1z")?],
    ];
    let quality = c("quality")?;
    let family = t.utf8("family")?;
    let source = t.u32("source")?;
    let mut out = Vec::with_capacity(t.rows());
    for r in 0..t.rows() {
        if ids[r] != r as u32 {
            return Err(t.row_error(
                r,
                "grasp_id",
                format!("{} where {} was expected (ids are dense from 0)", ids[r], r),
            ));
        }
        let pose = poses.pose(r)?;
        if !(jaw[r].is_finite() && jaw[r] >= 0.0) {
            return Err(t.row_error(r, "jaw_width", format!("{} is not a width", jaw[r])));
        }
        if !depth[r].is_finite() {
            return Err(t.row_error(r, "contact_depth", format!("{} is not a depth", depth[r])));
        }
        let family = match &family[r] {
            "facet" => GraspFamily::Facet,
            "curved" => GraspFamily::Curved,
            other => {
                return Err(t.row_error(
                    r,
                    "family",
                    format!("`{other}` is neither `facet` nor `curved`"),
                ))
            }
        };
        let pt = |k: usize| Point3::new(cs[k][0][r], cs[k][1][r], cs[k][2][r]);
        let nv = |k: usize| Vector3::new(ns[k][0][r], ns[k][1][r], ns[k][2][r]);
        out.push(Grasp {
            object_t_tcp: pose,
            jaw_width: jaw[r],
            contact_depth: depth[r],
            contacts: [pt(0), pt(1)],
            normals: [nv(0), nv(1)],
            quality: quality[r],
            family,
            source: source[r],
        });
    }
    Ok((out, prov))
}
