//! `reach`: IK and collision results at the support station, to `<data>/<object>/reach.parquet`.
//!
//! Reads `grasps.parquet`, `placements.parquet` and `placement_grasps.parquet` (refused when made
//! from another mesh, or from another grasps artifact than the current one). Exit codes: 0 all
//! objects done; 1 an object failed (reported; the others are still written), also for a refused
//! configuration or inputs made with another cell (naming both digests); 2 bad arguments (usage).
//! Prints the share of grid squares and station poses the arm reaches (IK) first.

use clap::Parser;
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{
    read_placement_grasps, read_placements, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::artifacts::reach::{reach_table, REACH};
use regrasp_pipeline::artifacts::{object_dir, write_artifact, Provenance};
use regrasp_pipeline::reach::{
    part_box, reach_rows_timed, ReachGrasp, ReachInput, ReachParams, ReachSummary, REACH_PARAMS,
};
use regrasp_pipeline::stage::timings::{times_path, StageTimes};
use regrasp_pipeline::stage::{
    check_cell, check_mesh, check_upstream, clean_stale_temps, exit_code, load_object, run_each,
    upstream, usage, CellStageArgs,
};
use regrasp_query::cell::{Cell, CellDigests};
use regrasp_query::support::Support;
use std::collections::BTreeMap;
use std::process::ExitCode;

/// Check approach, grasp and lift of every usable grasp at every placement of the support station.
#[derive(Parser)]
#[command(version, after_help = regrasp_pipeline::params::help(REACH_PARAMS))]
struct Args {
    #[command(flatten)]
    stage: CellStageArgs,
}

fn main() -> ExitCode {
    exit_code("reach", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    // Configuration first: every error before any computing starts.
    let cell = Cell::from_file(&args.stage.cell)?;
    let mut params = ReachParams::default();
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
    let digests = cell.digests()?;
    recorded.insert(CellDigests::CELL_KEY.into(), digests.cell.clone());
    regrasp_pipeline::outln!(
        "reach: {}: {}",
        args.stage.cell.display(),
        cell.reachability()?
    );
    recorded.insert(
        "approach_distance".into(),
        cell.approach_distance.to_string(),
    );
    recorded.insert("lift_height".into(), cell.lift_height.to_string());
    let report = run_each(
        "reach",
        &objects,
        |o| o.name.clone(),
        |entry| -> anyhow::Result<String> {
            let dir = object_dir(&args.stage.common.data, &entry.name);
            let path = |name: &str| dir.join(format!("{name}.parquet"));
            clean_stale_temps("reach", &[path(REACH.name), times_path(&dir, REACH.name)])?;
            let object = load_object(entry)?;
            let (grasps, gp) = upstream(read_grasps(&path(GRASPS.name)), "grasps")?;
            check_mesh(&object, &path(GRASPS.name), &gp)?;
            check_cell(
                &path(GRASPS.name),
                &gp,
                CellDigests::GRIPPER_KEY,
                &digests.gripper,
                &args.stage.cell,
            )?;
            let (placements, pp) = upstream(
                read_placements(&path(PLACEMENTS.name), grasps.len()),
                "placements",
            )?;
            check_mesh(&object, &path(PLACEMENTS.name), &pp)?;
            check_cell(
                &path(PLACEMENTS.name),
                &pp,
                CellDigests::CELL_KEY,
                &digests.cell,
                &args.stage.cell,
            )?;
            let (usable, up) = upstream(
                read_placement_grasps(&path(PLACEMENT_GRASPS.name), placements.len(), grasps.len()),
                "placements",
            )?;
            check_mesh(&object, &path(PLACEMENT_GRASPS.name), &up)?;
            // Grasp ids must mean the grasps the placements were made with.
            for (p, prov) in [(PLACEMENTS.name, &pp), (PLACEMENT_GRASPS.name, &up)] {
                if prov.upstream.contains_key(GRASPS.name) {
                    check_upstream(&path(p), prov, GRASPS.name, &gp.digest())?;
                }
            }
            let started = std::time::Instant::now();
            let reach_grasps: Vec<ReachGrasp> = grasps
                .iter()
                .map(|g| ReachGrasp {
                    object_t_tcp: g.object_t_tcp,
                    jaw_width: g.jaw_width,
                })
                .collect();
            let input = ReachInput {
                placements: &placements,
                usable: &usable,
                grasps: &reach_grasps,
                part_box: part_box(&object.solid.mesh),
            };
            let (rows, per_support) = reach_rows_timed(&cell, &input, &params)?;
            let compute = started.elapsed().as_secs_f64();
            let provenance = Provenance {
                schema: REACH.name.into(),
                schema_version: REACH.version,
                object: entry.name.clone(),
                mesh_sha256: object.mesh_sha256.clone(),
                params: recorded.clone(),
                upstream: BTreeMap::from([
                    (GRASPS.name.to_string(), gp.digest()),
                    (PLACEMENTS.name.to_string(), pp.digest()),
                    (PLACEMENT_GRASPS.name.to_string(), up.digest()),
                ]),
            };
            write_artifact(
                &path(REACH.name),
                &REACH,
                &reach_table(&entry.name, &rows),
                &provenance,
            )?;
            // What the checks cost per support, for the experiment's Table I (a measurement beside
            // the artifact, not in it: its bytes depend only on the inputs).
            let mut times = StageTimes {
                stage: "reach".into(),
                artifact_digest: provenance.digest(),
                threads: rayon::current_num_threads(),
                ..StageTimes::default()
            };
            for s in Support::ALL {
                times.supports[s as usize].main_s = per_support[s as usize];
            }
            for r in &rows {
                let t = &mut times.supports[placements[r.placement.0 as usize].support as usize];
                t.rows += 1;
                t.kept += r.reason.is_none() as u64;
            }
            times.write(&times_path(&dir, REACH.name))?;
            let summary = ReachSummary::of(&placements, &rows);
            let rate = if compute > 0.0 {
                rows.len() as f64 / compute / 1e3
            } else {
                0.0
            };
            Ok(format!(
                "{summary}; checks {compute:.2} s ({rate:.0} k rows/s)"
            ))
        },
    );
    Ok(report.exit_code() as u8)
}
