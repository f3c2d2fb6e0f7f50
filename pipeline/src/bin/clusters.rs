//! `clusters`: k-means over each object's grasps for a list of k, plus the coverage representatives
//! that keep every plane placement's usable grasps in the grasp set of k, to
//! `<data>/<object>/clusters.parquet`.
//!
//! Reads `grasps.parquet`, `placements.parquet` and `placement_grasps.parquet` (refused when made
//! from another mesh or schema version, or from other grasps or placements than the current
//! ones). Exit codes: 0 all objects done; 1 an object failed (reported; the others are still
//! written), also for a refused configuration; 2 bad arguments (usage).

use clap::Parser;
use regrasp_pipeline::artifacts::clusters::{clusters_table, StoredClustering, CLUSTERS};
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{
    read_placement_grasps, read_placements, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::artifacts::{object_dir, write_artifact, Provenance};
use regrasp_pipeline::clusters::{
    cluster_grasps, cover_placements, Algorithm, ClusterParams, CLUSTER_PARAM_SPECS, DEFAULT_KS,
};
use regrasp_pipeline::grasps::GraspFamily;
use regrasp_pipeline::stage::{
    check_mesh, check_upstream, clean_stale_temps, exit_code, load_object, run_each, upstream,
    usage, CommonArgs,
};
use regrasp_query::support::Support;
use std::collections::BTreeMap;
use std::process::ExitCode;

/// Cluster each object's grasps with Elkan's k-means, keeping one representative per cluster and
/// the coverage representatives every plane placement needs.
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
    /// Each plane placement keeps at least min(this, its usable count) usable grasps in the grasp
    /// set of every k (coverage representatives); 0 turns coverage off.
    #[arg(long, default_value_t = ClusterParams::default().coverage_min)]
    coverage_min: usize,
}

fn params_help() -> String {
    let mut s = String::from("Parameters:\n");
    for p in CLUSTER_PARAM_SPECS {
        s += &format!(
            "  {:<16} default {} {}: {}\n",
            p.name, p.default, p.unit, p.doc
        );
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
        algorithm: if args.lloyd {
            Algorithm::Lloyd
        } else {
            Algorithm::Elkan
        },
        coverage_min: args.coverage_min,
        ..ClusterParams::default()
    };
    params.validate().map_err(usage)?;
    if let Some(i) = args.ks.iter().position(|&k| k == 0) {
        return Err(usage(format!(
            "--ks: k = 0 at position {i}: every k must be at least 1"
        )));
    }
    let objects = args.common.objects()?;
    args.common.init_threads()?;
    let mut recorded: BTreeMap<String, String> = params
        .describe()
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    recorded.insert(
        "ks".into(),
        args.ks
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(","),
    );
    let report = run_each(
        "clusters",
        &objects,
        |o| o.name.clone(),
        |entry| -> anyhow::Result<String> {
            let dir = object_dir(&args.common.data, &entry.name);
            let path = |name: &str| dir.join(format!("{name}.parquet"));
            clean_stale_temps("clusters", &[path(CLUSTERS.name)])?;
            let object = load_object(entry)?;
            let (grasps, gp) = upstream(read_grasps(&path(GRASPS.name)), "grasps")?;
            check_mesh(&object, &path(GRASPS.name), &gp)?;
            let (placements, pp) = upstream(
                read_placements(&path(PLACEMENTS.name), grasps.len()),
                "placements",
            )?;
            check_mesh(&object, &path(PLACEMENTS.name), &pp)?;
            check_upstream(&path(PLACEMENTS.name), &pp, GRASPS.name, &gp.digest())?;
            let (pairs, up) = upstream(
                read_placement_grasps(&path(PLACEMENT_GRASPS.name), placements.len(), grasps.len()),
                "placements",
            )?;
            check_mesh(&object, &path(PLACEMENT_GRASPS.name), &up)?;
            check_upstream(
                &path(PLACEMENT_GRASPS.name),
                &up,
                PLACEMENTS.name,
                &pp.digest(),
            )?;
            // The usable grasps of each plane placement, in placement id order.
            let plane: Vec<usize> = (0..placements.len())
                .filter(|&p| placements[p].support == Support::Plane)
                .collect();
            let mut usable: Vec<Vec<usize>> = vec![Vec::new(); plane.len()];
            for (p, g) in &pairs {
                if let Ok(i) = plane.binary_search(&(p.0 as usize)) {
                    usable[i].push(g.0 as usize);
                }
            }
            let (lo, hi) = object.solid.mesh.aabb();
            let size = (hi - lo).norm();
            let poses: Vec<_> = grasps.iter().map(|g| g.object_t_tcp).collect();
            let clusterings = cluster_grasps(&poses, size, &args.ks, &params)?;
            let coverages: Vec<_> = clusterings
                .iter()
                .map(|c| cover_placements(c, &usable, params.coverage_min))
                .collect();
            let stored: Vec<StoredClustering> = clusterings
                .iter()
                .zip(&coverages)
                .map(|(c, cov)| StoredClustering {
                    k: c.k as u32,
                    cluster: c.assignment.clone(),
                    representatives: c.representative.iter().map(|&i| i as u32).collect(),
                    coverage: cov.extras.iter().map(|&i| i as u32).collect(),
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
                upstream: BTreeMap::from([
                    (GRASPS.name.to_string(), gp.digest()),
                    (PLACEMENTS.name.to_string(), pp.digest()),
                    (PLACEMENT_GRASPS.name.to_string(), up.digest()),
                ]),
            };
            write_artifact(
                &path(CLUSTERS.name),
                &CLUSTERS,
                &clusters_table(&entry.name, &stored),
                &provenance,
            )?;
            let skipped: u64 = clusterings
                .iter()
                .map(|c| c.stats.point_centre_skipped)
                .sum();
            let computed: u64 = clusterings
                .iter()
                .map(|c| c.stats.point_centre_computed)
                .sum();
            let share = if skipped + computed > 0 {
                skipped as f64 / (skipped + computed) as f64
            } else {
                0.0
            };
            // Per k: representatives + coverage extras.
            let per_k: Vec<String> = stored
                .iter()
                .map(|c| format!("{}: {}+{}", c.k, c.representatives.len(), c.coverage.len()))
                .collect();
            // Plane placements no grasp can serve, never hidden.
            let stranded: Vec<String> = plane
                .iter()
                .zip(&usable)
                .filter(|(_, u)| u.is_empty())
                .map(|(p, _)| p.to_string())
                .collect();
            let stranded = if stranded.is_empty() {
                "every plane placement has a usable grasp".to_string()
            } else {
                format!(
                "{} of {} plane placements have no usable grasp even with every grasp (placement {})",
                stranded.len(),
                plane.len(),
                stranded.join(", ")
            )
            };
            // What the nearest representatives alone would leave short at k = 24.
            let short24 = clusterings
                .iter()
                .zip(&coverages)
                .find(|(c, _)| c.k == 24)
                .map_or(String::new(), |(_, cov)| {
                    let need = params.coverage_min;
                    let short: Vec<String> = (0..plane.len())
                        .filter(|&i| cov.before[i] < need.min(usable[i].len()))
                        .map(|i| {
                            format!(
                                "{} ({} of {} usable)",
                                plane[i],
                                cov.before[i],
                                usable[i].len()
                            )
                        })
                        .collect();
                    if short.is_empty() {
                        "; at k = 24 the representatives alone leave no plane placement short"
                            .to_string()
                    } else {
                        format!(
                            "; at k = 24 the representatives alone leave plane placement {} short",
                            short.join(", ")
                        )
                    }
                });
            // The paper wants every face covered: how many facet pairs the grasp set keeps at k = 24.
            let facets = stored
                .iter()
                .find(|c| c.k == 24)
                .map_or(String::new(), |c| {
                    let set = c.grasp_set();
                    let facet_sources = |ids: &mut dyn Iterator<Item = usize>| {
                        ids.filter(|&i| grasps[i].family == GraspFamily::Facet)
                            .map(|i| grasps[i].source)
                            .collect::<std::collections::BTreeSet<_>>()
                            .len()
                    };
                    let curved = set
                        .iter()
                        .filter(|&&i| grasps[i as usize].family == GraspFamily::Curved)
                        .count();
                    format!(
                        "; k = 24 covers {} of {} facet pairs (+{curved} curved)",
                        facet_sources(&mut set.iter().map(|&i| i as usize)),
                        facet_sources(&mut (0..grasps.len()))
                    )
                });
            Ok(format!(
            "{:>5} grasps; representatives+coverage per k [{}] (coverage_min {}); {stranded}{short24}; Elkan skipped {:.0} % of distances{facets}",
            grasps.len(),
            per_k.join(", "),
            params.coverage_min,
            share * 100.0
        ))
        },
    );
    Ok(report.exit_code() as u8)
}
