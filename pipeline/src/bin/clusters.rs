//! `clusters`: k-means over each object's grasps for a list of k, to `<data>/<object>/clusters.parquet`.
//!
//! Reads `grasps.parquet` (refused when made from another mesh or schema version). Exit codes: 0 all
//! objects done; 1 an object failed (reported; the others are still written); 2 bad arguments.

use anyhow::Context;
use clap::Parser;
use regrasp_pipeline::artifacts::clusters::{clusters_table, StoredClustering, CLUSTERS};
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::{object_dir, write_artifact, Provenance};
use regrasp_pipeline::grasps::GraspFamily;
use regrasp_pipeline::clusters::{cluster_grasps, Algorithm, ClusterParams, CLUSTER_PARAM_SPECS, DEFAULT_KS};
use regrasp_pipeline::stage::{check_mesh, exit_code, load_object, run_each, CommonArgs};
use std::collections::BTreeMap;
use std::process::ExitCode;

/// Cluster each object's grasps with Elkan's k-means, keeping one representative per cluster.
#[derive(Parser)]
#[command(version, after_help = params_help())]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// The list of k (comma separated).
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_KS.to_vec())]
    ks: Vec<usize>,
    /// The paper's s: weight of position (orientation gets 1 - s).
    #[arg(long, default_value_t = ClusterParams::default().position_weight)]
    position_weight: f64,
    /// Seed of the k-means++ initialisation.
    #[arg(long, default_value_t = ClusterParams::default().seed)]
    seed: u64,
    /// Use plain Lloyd iterations instead of Elkan's (same result, slower).
    #[arg(long)]
    lloyd: bool,
}

fn params_help() -> String {
    let mut s = String::from("Parameters:\n");
    for p in CLUSTER_PARAM_SPECS {
        s += &format!("  {:<16} default {} {}: {}\n", p.name, p.default, p.unit, p.doc);
    }
    s
}

fn main() -> ExitCode {
    exit_code("clusters", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    let params = ClusterParams {
        position_weight: args.position_weight,
        seed: args.seed,
        algorithm: if args.lloyd { Algorithm::Lloyd } else { Algorithm::Elkan },
        ..ClusterParams::default()
    };
    params.validate()?;
    if let Some(i) = args.ks.iter().position(|&k| k == 0) {
        anyhow::bail!("--ks: k = 0 at position {i}: every k must be at least 1");
    }
    let objects = args.common.objects()?;
    args.common.init_threads()?;
    let mut recorded: BTreeMap<String, String> =
        params.describe().into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    recorded.insert("ks".into(), args.ks.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(","));
    let report = run_each("clusters", &objects, |o| o.name.clone(), |entry| -> anyhow::Result<String> {
        let object = load_object(entry)?;
        let dir = object_dir(&args.common.data, &entry.name);
        let grasps_path = dir.join(GRASPS.file_name());
        let (grasps, upstream) = read_grasps(&grasps_path).context("run `make grasps` first")?;
        check_mesh(&object, &grasps_path, &upstream)?;
        let (lo, hi) = object.solid.mesh.aabb();
        let size = (hi - lo).norm();
        let poses: Vec<_> = grasps.iter().map(|g| g.object_t_tcp).collect();
        let clusterings = cluster_grasps(&poses, size, &args.ks, &params)?;
        let stored: Vec<StoredClustering> = clusterings
            .iter()
            .map(|c| StoredClustering {
                k: c.k as u32,
                cluster: c.assignment.clone(),
                representatives: c.representative.iter().map(|&i| i as u32).collect(),
                distance_to_centre: c.distance_to_centre.clone(),
            })
            .collect();
        let mut prov_params = recorded.clone();
        prov_params.insert("object_size".into(), size.to_string());
        let provenance = Provenance {
            schema: CLUSTERS.name.into(),
            schema_version: CLUSTERS.version,
            object: entry.name.clone(),
            mesh_sha256: object.mesh_sha256.clone(),
            params: prov_params,
            upstream: BTreeMap::from([(GRASPS.name.to_string(), upstream.digest())]),
        };
        write_artifact(&dir.join(CLUSTERS.file_name()), &CLUSTERS, &clusters_table(&entry.name, &stored), &provenance)?;
        let skipped: u64 = clusterings.iter().map(|c| c.stats.point_centre_skipped).sum();
        let computed: u64 = clusterings.iter().map(|c| c.stats.point_centre_computed).sum();
        let share = if skipped + computed > 0 { skipped as f64 / (skipped + computed) as f64 } else { 0.0 };
        // The paper wants every face covered: how many facet pairs keep a representative at k = 24.
        let coverage = clusterings.iter().find(|c| c.k == 24).map_or(String::new(), |c| {
            let facet_sources = |ids: &mut dyn Iterator<Item = usize>| {
                ids.filter(|&i| grasps[i].family == GraspFamily::Facet)
                    .map(|i| grasps[i].source)
                    .collect::<std::collections::BTreeSet<_>>()
                    .len()
            };
            let curved = c.representative.iter().filter(|&&i| grasps[i].family == GraspFamily::Curved).count();
            format!(
                "; k = 24 covers {} of {} facet pairs (+{curved} curved)",
                facet_sources(&mut c.representative.iter().copied()),
                facet_sources(&mut (0..grasps.len()))
            )
        });
        Ok(format!(
            "{:>5} grasps, clusters per k {:?}, Elkan skipped {:.0} % of distances{coverage}",
            grasps.len(),
            clusterings.iter().map(|c| c.representative.len()).collect::<Vec<_>>(),
            share * 100.0
        ))
    });
    Ok(report.exit_code() as u8)
}
