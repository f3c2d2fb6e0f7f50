//! `grasps`: force-closure grasps of the gripper on every object, to `<data>/<object>/grasps.parquet`.
//!
//! Exit codes: 0 every object got grasps; 1 an object failed (its error is printed, the others are
//! still written); 3 no object failed but at least one got zero grasps (its artifact, with no rows,
//! is written and a message says why: the part is too large for the stroke everywhere, or has no
//! antipodal pair); 1 also for a refused configuration (cell, manifest); 2 bad arguments (usage).

use clap::Parser;
use regrasp_pipeline::artifacts::grasps::{grasps_table, GRASPS};
use regrasp_pipeline::artifacts::{object_dir, write_artifact, Provenance};
use regrasp_pipeline::grasps::{plan_grasps, GraspParams, DECLARATIONS};
use regrasp_pipeline::stage::{
    clean_stale_temps, exit_code, load_object, run_each, usage, CellStageArgs,
};
use regrasp_query::cell::{Cell, CellDigests};
use std::collections::BTreeMap;
use std::process::ExitCode;

/// Compute force-closure grasps of the cell's gripper on each object of the manifest.
#[derive(Parser)]
#[command(version, after_help = regrasp_pipeline::params::help(DECLARATIONS))]
struct Args {
    #[command(flatten)]
    stage: CellStageArgs,
}

fn main() -> ExitCode {
    exit_code("grasps", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    // Configuration first: every error before any computing starts.
    let cell = Cell::from_file(&args.stage.cell)?;
    let mut params = GraspParams::default();
    for (name, v) in args.stage.overrides()? {
        params.set(name, v).map_err(usage)?;
    }
    params.validate().map_err(usage)?;
    let objects = args.stage.common.objects()?;
    args.stage.common.init_threads()?;
    let mut recorded: BTreeMap<String, String> = params
        .describe()
        .into_iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    for (k, v) in cell.gripper.describe() {
        recorded.insert(format!("gripper.{k}"), v.to_string());
    }
    // The gripper file's digest: placements, reach and graph refuse these grasps with another.
    recorded.insert(CellDigests::GRIPPER_KEY.into(), cell.digests()?.gripper);
    let mut empty = Vec::new();
    let report = run_each(
        "grasps",
        &objects,
        |o| o.name.clone(),
        |entry| -> anyhow::Result<String> {
            let path = object_dir(&args.stage.common.data, &entry.name).join(GRASPS.file_name());
            clean_stale_temps("grasps", std::slice::from_ref(&path))?;
            let object = load_object(entry)?;
            let set = plan_grasps(&object.solid.mesh, &cell.gripper, &params)?;
            let provenance = Provenance {
                schema: GRASPS.name.into(),
                schema_version: GRASPS.version,
                object: entry.name.clone(),
                mesh_sha256: object.mesh_sha256.clone(),
                params: recorded.clone(),
                upstream: BTreeMap::new(),
            };
            write_artifact(
                &path,
                &GRASPS,
                &grasps_table(&entry.name, &set.grasps),
                &provenance,
            )?;
            if set.grasps.is_empty() {
                empty.push(entry.name.clone());
            }
            Ok(format!(
                "{:>5} grasps (facet {}, curved {}), {} candidate poses",
                set.grasps.len(),
                set.stats.kept_facet,
                set.stats.kept_curved,
                set.stats.candidates
            ))
        },
    );
    for name in &empty {
        eprintln!(
            "grasps: {name}: zero grasps: no pair of contacts fits the stroke of {} m with force closure and \
             without collision (is the part too large for the gripper?)",
            cell.gripper.stroke_max
        );
    }
    Ok(match (report.failed, empty.len()) {
        (0, 0) => 0,
        (0, _) => 3,
        _ => 1,
    })
}
