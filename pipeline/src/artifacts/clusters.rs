//! `clusters.parquet`: for each k, the cluster of every grasp, whether it is its cluster's nearest
//! representative, and whether it is a coverage representative (an extra member of the grasp set
//! of k so that no plane placement is stranded; see `clusters::cover_placements`).

use super::{
    read_artifact, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance, Schema, Strings,
    Table,
};
use crate::clusters::StoredClustering;
use std::collections::BTreeMap;
use std::path::Path;

/// The schema of `clusters.parquet`.
pub const CLUSTERS: Schema = Schema {
    name: "clusters",
    version: 2,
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
            name: "coverage",
            kind: Bool,
            unit: "",
            doc: "True for a coverage representative: not its cluster's nearest member, but added to the grasp set of k so that every plane placement keeps min(coverage_min, its usable count) usable grasps and one usable grasp of each approach sector (coverage_sectors) it has one in. Never true with `representative`. The grasp set of k is every row with either flag.",
        },
        ColumnSpec {
            name: "distance_to_centre",
            kind: F64,
            unit: "m",
            doc: "Embedding distance to the cluster centre (position in m, orientation as arc length at the object's size).",
        },
    ],
};

/// The table for `object` from its clusterings (each covering every grasp, in grasp id order).
pub fn clusters_table(object: &str, clusterings: &[StoredClustering]) -> Table {
    let mut k = Vec::new();
    let mut grasp = Vec::new();
    let mut cluster = Vec::new();
    let mut rep = Vec::new();
    let mut cov = Vec::new();
    let mut dist = Vec::new();
    for c in clusterings {
        for (g, &cl) in c.cluster.iter().enumerate() {
            k.push(c.k);
            grasp.push(g as u32);
            cluster.push(cl);
            rep.push(c.representatives[cl as usize] == g as u32);
            cov.push(c.coverage.binary_search(&(g as u32)).is_ok());
            dist.push(c.distance_to_centre[g]);
        }
    }
    Table::new(
        &CLUSTERS,
        vec![
            Column::Utf8(Strings::repeat(object, k.len())),
            Column::U32(k),
            Column::U32(grasp),
            Column::U32(cluster),
            Column::Bool(rep),
            Column::Bool(cov),
            Column::F64(dist),
        ],
    )
}

/// Reads `clusters.parquet` for an object of `grasp_count` grasps: the clusterings by k, checked
/// (every grasp exactly once per k, exactly one representative per cluster, no grasp both a
/// representative and a coverage representative).
pub fn read_clusters(
    path: &Path,
    grasp_count: usize,
) -> Result<(Vec<StoredClustering>, Provenance), ArtifactError> {
    let (t, prov) = read_artifact(path, &CLUSTERS)?;
    let (ks, gs, cs) = (t.u32("k")?, t.u32("grasp_id")?, t.u32("cluster")?);
    let (reps, covs, ds) = (
        t.bool("representative")?,
        t.bool("coverage")?,
        t.f64("distance_to_centre")?,
    );
    let mut by_k: BTreeMap<u32, StoredClustering> = BTreeMap::new();
    let mut seen: BTreeMap<u32, Vec<bool>> = BTreeMap::new();
    let mut rep_of: BTreeMap<u32, BTreeMap<u32, u32>> = BTreeMap::new();
    for r in 0..t.rows() {
        let g = gs[r] as usize;
        if g >= grasp_count {
            return Err(t.row_error(
                r,
                "grasp_id",
                format!("{g} but the object has {grasp_count} grasps"),
            ));
        }
        let entry = by_k.entry(ks[r]).or_insert_with(|| StoredClustering {
            k: ks[r],
            cluster: vec![u32::MAX; grasp_count],
            representatives: Vec::new(),
            coverage: Vec::new(),
            distance_to_centre: vec![0.0; grasp_count],
        });
        let flags = seen
            .entry(ks[r])
            .or_insert_with(|| vec![false; grasp_count]);
        if std::mem::replace(&mut flags[g], true) {
            return Err(t.row_error(
                r,
                "grasp_id",
                format!("grasp {g} appears twice for k = {}", ks[r]),
            ));
        }
        entry.cluster[g] = cs[r];
        entry.distance_to_centre[g] = ds[r];
        if reps[r] && covs[r] {
            return Err(t.row_error(
                r,
                "coverage",
                format!(
                    "grasp {g} of k = {} is also its cluster's representative",
                    ks[r]
                ),
            ));
        }
        if covs[r] {
            entry.coverage.push(g as u32);
        }
        if reps[r]
            && rep_of
                .entry(ks[r])
                .or_default()
                .insert(cs[r], g as u32)
                .is_some()
        {
            return Err(t.row_error(
                r,
                "representative",
                format!("cluster {} of k = {} has two", cs[r], ks[r]),
            ));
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
        c.coverage.sort_unstable();
        out.push(c);
    }
    Ok((out, prov))
}

#[cfg(test)]
mod tests {
    use super::super::write_artifact;
    use super::*;

    fn prov() -> Provenance {
        Provenance {
            schema: CLUSTERS.name.into(),
            schema_version: CLUSTERS.version,
            object: "el".into(),
            mesh_sha256: "abc".into(),
            params: BTreeMap::new(),
            upstream: BTreeMap::new(),
        }
    }

    fn clustering() -> StoredClustering {
        StoredClustering {
            k: 2,
            cluster: vec![0, 1, 0, 1, 1],
            representatives: vec![2, 1],
            coverage: vec![0, 4],
            distance_to_centre: vec![0.3, 0.0, 0.1, 0.2, 0.5],
        }
    }

    /// The table of one clustering with the flag columns as given.
    fn table(rep: Vec<bool>, cov: Vec<bool>) -> Table {
        let c = clustering();
        let n = c.cluster.len();
        Table::new(
            &CLUSTERS,
            vec![
                Column::Utf8(Strings::repeat("el", n)),
                Column::U32(vec![2; n]),
                Column::U32((0..n as u32).collect()),
                Column::U32(c.cluster.clone()),
                Column::Bool(rep),
                Column::Bool(cov),
                Column::F64(c.distance_to_centre.clone()),
            ],
        )
    }

    #[test]
    fn clusterings_with_coverage_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("clusters.parquet");
        let plain = StoredClustering {
            k: 4,
            coverage: Vec::new(),
            ..clustering()
        };
        let stored = vec![clustering(), plain];
        write_artifact(&path, &CLUSTERS, &clusters_table("el", &stored), &prov()).unwrap();
        let (back, p) = read_clusters(&path, 5).unwrap();
        assert_eq!(back, stored);
        assert_eq!(p, prov());
        assert_eq!(back[0].grasp_set(), vec![0, 1, 2, 4]);
        assert_eq!(back[0].member_mask(), vec![true, true, true, false, true]);
        assert_eq!(back[1].grasp_set(), vec![1, 2]);
    }

    #[test]
    fn inconsistent_flags_are_refused_naming_the_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("clusters.parquet");
        let (t, f) = (true, false);
        let cases = [
            // Grasp 2 both representative and coverage.
            (
                vec![f, t, t, f, f],
                vec![t, f, t, f, t],
                "`coverage`",
                "also its cluster's representative",
            ),
            // Cluster 1 with two representatives (1 and 3).
            (
                vec![f, t, t, t, f],
                vec![t, f, f, f, t],
                "`representative`",
                "has two",
            ),
            // Cluster 0 with none (grasp 2 only flagged as coverage).
            (
                vec![f, t, f, f, f],
                vec![t, f, t, f, t],
                "representative",
                "cluster 0 of k = 2 has no representative",
            ),
        ];
        for (rep, cov, column, problem) in cases {
            write_artifact(&path, &CLUSTERS, &table(rep, cov), &prov()).unwrap();
            let err = read_clusters(&path, 5).unwrap_err().to_string();
            assert!(
                err.contains("clusters.parquet") && err.contains(column) && err.contains(problem),
                "{err}"
            );
        }
        // The consistent version reads.
        write_artifact(
            &path,
            &CLUSTERS,
            &table(vec![f, t, t, f, f], vec![t, f, f, f, t]),
            &prov(),
        )
        .unwrap();
        assert_eq!(read_clusters(&path, 5).unwrap().0, vec![clustering()]);
    }
}
