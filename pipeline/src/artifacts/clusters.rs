//! `clusters.parquet`: for each k, the cluster of every grasp and whether it represents its cluster.

use super::{read_artifact, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance, Schema, Table};
use std::collections::BTreeMap;
use std::path::Path;

/// The schema of `clusters.parquet`.
pub const CLUSTERS: Schema = Schema {
    name: "clusters",
    version: 1,
    columns: &[
        ColumnSpec { name: "object", kind: Utf8, unit: "", doc: "The object's name." },
        ColumnSpec { name: "k", kind: U32, unit: "", doc: "The requested number of clusters." },
        ColumnSpec { name: "grasp_id", kind: U32, unit: "", doc: "The grasp (row of grasps.parquet)." },
        ColumnSpec { name: "cluster", kind: U32, unit: "", doc: "Its cluster, dense from 0 for this k." },
        ColumnSpec {
            name: "representative",
            kind: Bool,
            unit: "",
            doc: "True for the one member of each cluster nearest its centre.",
        },
        ColumnSpec {
            name: "distance_to_centre",
            kind: F64,
            unit: "m",
            doc: "Embedding distance to the cluster centre (position in m, orientation as arc length at the object's size).",
        },
    ],
};

/// One k's clustering as stored: cluster per grasp and the representatives in cluster order.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredClustering {
    /// The requested k.
    pub k: u32,
    /// Cluster of each grasp, by grasp id.
    pub cluster: Vec<u32>,
    /// Representative grasp id of each cluster, in cluster order.
    pub representatives: Vec<u32>,
    /// Distance of each grasp to its centre.
    pub distance_to_centre: Vec<f64>,
}

/// The table for `object` from its clusterings (each covering every grasp, in grasp id order).
pub fn clusters_table(object: &str, clusterings: &[StoredClustering]) -> Table {
    let mut k = Vec::new();
    let mut grasp = Vec::new();
    let mut cluster = Vec::new();
    let mut rep = Vec::new();
    let mut dist = Vec::new();
    for c in clusterings {
        for (g, &cl) in c.cluster.iter().enumerate() {
            k.push(c.k);
            grasp.push(g as u32);
            cluster.push(cl);
            rep.push(c.representatives[cl as usize] == g as u32);
            dist.push(c.distance_to_centre[g]);
        }
    }
    Table::new(
        &CLUSTERS,
        vec![
            Column::Utf8(vec![object.to_string(); k.len()]),
            Column::U32(k),
            Column::U32(grasp),
            Column::U32(cluster),
            Column::Bool(rep),
            Column::F64(dist),
        ],
    )
}

/// Reads `clusters.parquet` for an object of `grasp_count` grasps: the clusterings by k, checked
/// (every grasp exactly once per k, exactly one representative per cluster).
pub fn read_clusters(path: &Path, grasp_count: usize) -> Result<(Vec<StoredClustering>, Provenance), ArtifactError> {
    let (t, prov) = read_artifact(path, &CLUSTERS)?;
    let (ks, gs, cs) = (t.u32("k")?, t.u32("grasp_id")?, t.u32("cluster")?);
    let (reps, ds) = (t.bool("representative")?, t.f64("distance_to_centre")?);
    let mut by_k: BTreeMap<u32, StoredClustering> = BTreeMap::new();
    let mut seen: BTreeMap<u32, Vec<bool>> = BTreeMap::new();
    let mut rep_of: BTreeMap<u32, BTreeMap<u32, u32>> = BTreeMap::new();
    for r in 0..t.rows() {
        let g = gs[r] as usize;
        if g >= grasp_count {
            return Err(t.row_error(r, "grasp_id", format!("{g} but the object has {grasp_count} grasps")));
        }
        let entry = by_k.entry(ks[r]).or_insert_with(|| StoredClustering {
            k: ks[r],
            cluster: vec![u32::MAX; grasp_count],
            representatives: Vec::new(),
            distance_to_centre: vec![0.0; grasp_count],
        });
        let flags = seen.entry(ks[r]).or_insert_with(|| vec![false; grasp_count]);
        if std::mem::replace(&mut flags[g], true) {
            return Err(t.row_error(r, "grasp_id", format!("grasp {g} appears twice for k = {}", ks[r])));
        }
        entry.cluster[g] = cs[r];
        entry.distance_to_centre[g] = ds[r];
        if reps[r] && rep_of.entry(ks[r]).or_default().insert(cs[r], g as u32).is_some() {
            return Err(t.row_error(r, "representative", format!("cluster {} of k = {} has two", cs[r], ks[r])));
        }
    }
    let mut out = Vec::new();
    for (k, mut c) in by_k {
        if let Some(g) = seen[&k].iter().position(|s| !s) {
            return Err(ArtifactError::Column {
                path: t.path.clone(),
                column: "grasp_id".into(),
                problem: format!("grasp {g} has no cluster for k = {k}"),
            });
        }
        let reps = rep_of.remove(&k).unwrap_or_default();
        let clusters = c.cluster.iter().max().map_or(0, |m| m + 1);
        for cl in 0..clusters {
            match reps.get(&cl) {
                Some(&g) => c.representatives.push(g),
                None => {
                    return Err(ArtifactError::Column {
                        path: t.path.clone(),
                        column: "representative".into(),
                        problem: format!("cluster {cl} of k = {k} has no representative"),
                    })
                }
            }
        }
        out.push(c);
    }
    Ok((out, prov))
}
