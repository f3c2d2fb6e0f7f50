//! `clusters`: k-means over each object's grasps for a list of k, plus the coverage representatives
//! that keep every plane placement's usable grasps in the grasp set of k, to
//! `<data>/<object>/clusters.parquet`.
//!
//! Reads `grasps.parquet`, `placements.parquet` and `placement_grasps.parquet` (refused when made
//! from another mesh or schema version, or from other grasps or placements than the current
//! ones). Exit codes: 0 all objects done; 1 an object failed (reported; the others are still
//! written), also for a refused configuration; 2 bad arguments (usage).

use clap::Parser;
use regrasp_pipeline::artifacts::clusters::{clusters_table, CLUSTERS};
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{
    read_placement_grasps, read_placements, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::clusters::{
    plane_poses, plane_usable, ClusterInput, ClusterParams, CLUSTER_PARAMS, DEFAULT_KS,
};
use regrasp_pipeline::stage::{exit_code, parse_param, usage, CommonArgs, Config};
use std::process::ExitCode;

/// Cluster each object's grasps with Elkan's k-means, keeping one representative per cluster and
/// the coverage representatives every plane placement needs.
#[derive(Parser)]
#[command(version, after_help = regrasp_pipeline::params::help(CLUSTER_PARAMS))]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// The list of k (comma separated).
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_KS.to_vec())]
    ks: Vec<usize>,
    /// The paper's s: weight of position (orientation gets 1 - s); sets `position_weight`.
    #[arg(long)]
    position_weight: Option<f64>,
    /// Seed of the k-means++ initialisation; sets `seed`.
    #[arg(long)]
    seed: Option<u64>,
    /// Use plain Lloyd iterations instead of Elkan's (same result, slower); sets `lloyd` = 1.
    #[arg(long)]
    lloyd: bool,
    /// Each plane placement keeps at least min(this, its usable count) usable grasps in the grasp
    /// set of every k (coverage representatives); 0 turns coverage off. Sets `coverage_min`.
    #[arg(long)]
    coverage_min: Option<usize>,
    /// Override a parameter: --param name=value (repeatable; see the list below).
    #[arg(long = "param", value_parser = parse_param)]
    params: Vec<(String, String)>,
}

impl Args {
    /// The flags and `--param`s as overrides of the declared parameters, flags first.
    fn overrides(&self) -> Vec<(String, String)> {
        let flags = [
            (
                "position_weight",
                self.position_weight.map(|v| v.to_string()),
            ),
            ("seed", self.seed.map(|v| v.to_string())),
            ("lloyd", self.lloyd.then(|| "1".to_string())),
            ("coverage_min", self.coverage_min.map(|v| v.to_string())),
        ];
        flags
            .into_iter()
            .filter_map(|(name, v)| v.map(|v| (name.to_string(), v)))
            .chain(self.params.iter().cloned())
            .collect()
    }
}

fn main() -> ExitCode {
    exit_code("clusters", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    if let Some(i) = args.ks.iter().position(|&k| k == 0) {
        return Err(usage(format!(
            "--ks: k = 0 at position {i}: every k must be at least 1"
        )));
    }
    let mut config: Config<ClusterParams> =
        Config::new("clusters", &args.common, None, &args.overrides())?;
    let ks: Vec<String> = args.ks.iter().map(|k| k.to_string()).collect();
    config.record("ks", ks.join(","));
    let report = config.run_objects(&[CLUSTERS.file_name()], |run| {
        let grasps = run.read(&GRASPS, read_grasps)?;
        let placements = run.read(&PLACEMENTS, |p| read_placements(p, grasps.rows.len()))?;
        placements.made_from(GRASPS.name, &grasps)?;
        let pairs = run.read(&PLACEMENT_GRASPS, |p| {
            read_placement_grasps(p, placements.rows.len(), grasps.rows.len())
        })?;
        pairs.made_from(PLACEMENTS.name, &placements)?;
        let (plane, usable) = plane_usable(&placements.rows, &pairs.rows);
        let poses = plane_poses(&placements.rows, &plane);
        let (lo, hi) = run.object.solid.mesh.aabb();
        let input = ClusterInput {
            grasps: &grasps.rows,
            plane_usable: &usable,
            plane_poses: &poses,
            object_size: (hi - lo).norm(),
        };
        let out = regrasp_pipeline::clusters::run(&input, &args.ks, &config.params)?;
        let mut recorded = config.recorded.clone();
        recorded.insert("object_size".into(), input.object_size.to_string());
        let upstream = [
            (GRASPS.name, grasps.digest()),
            (PLACEMENTS.name, placements.digest()),
            (PLACEMENT_GRASPS.name, pairs.digest()),
        ];
        let provenance = run.provenance(&CLUSTERS, Some(recorded), &upstream);
        let table = clusters_table(&run.object.entry.name, &out.stored);
        run.write(&CLUSTERS, &table, &provenance)?;
        Ok(out.summary(&input, &plane, config.params.coverage_min()))
    });
    Ok(report.exit_code() as u8)
}
