//! `reach`: IK and collision results at the support station, to `<data>/<object>/reach.parquet`.
//!
//! Reads `grasps.parquet`, `placements.parquet` and `placement_grasps.parquet` (refused when made
//! from another mesh, or from another grasps artifact than the current one). Exit codes: 0 all
//! objects done; 1 an object failed (reported; the others are still written), also for a refused
//! configuration or inputs made with another cell (naming both digests); 2 bad arguments (usage).
//! Prints the share of grid squares and station poses the arm reaches (IK) first.

use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{
    read_placement_grasps, read_placements, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::artifacts::reach::{reach_table, REACH};
use regrasp_pipeline::reach::{ReachGrasp, ReachInput, ReachParams, ReachSummary, REACH_PARAMS};
use regrasp_pipeline::stage::timings::{times_path, StageTimes};
use regrasp_pipeline::stage::{exit_code, CellStageArgs, Config};
use regrasp_query::cell::CellDigests;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = CellStageArgs::parse(
        "Check approach, grasp and lift of every usable grasp at every placement of the support station.",
        REACH_PARAMS,
    );
    exit_code("reach", run(&args))
}

fn run(args: &CellStageArgs) -> anyhow::Result<u8> {
    // Configuration first: every error before any computing starts.
    let mut config: Config<ReachParams> = args.config("reach")?;
    config.record_digests(&[CellDigests::CELL_KEY]);
    let (approach, lift) = (
        config.cell().cell.approach_distance,
        config.cell().cell.lift_height,
    );
    config.record("approach_distance", approach);
    config.record("lift_height", lift);
    let cell = &config.cell().cell;
    regrasp_pipeline::outln!("reach: {}: {}", args.cell.display(), cell.reachability()?);
    let outputs = [REACH.file_name(), format!("{}.times.json", REACH.name)];
    let report = config.run_objects(&outputs, |run| {
        let grasps = run.read(&GRASPS, read_grasps)?;
        run.check_cell(&grasps, CellDigests::GRIPPER_KEY)?;
        let placements = run.read(&PLACEMENTS, |p| read_placements(p, grasps.rows.len()))?;
        run.check_cell(&placements, CellDigests::CELL_KEY)?;
        let usable = run.read(&PLACEMENT_GRASPS, |p| {
            read_placement_grasps(p, placements.rows.len(), grasps.rows.len())
        })?;
        // Grasp ids must mean the grasps the placements were made with.
        if placements.provenance.upstream.contains_key(GRASPS.name) {
            placements.made_from(GRASPS.name, &grasps)?;
        }
        if usable.provenance.upstream.contains_key(GRASPS.name) {
            usable.made_from(GRASPS.name, &grasps)?;
        }
        let started = std::time::Instant::now();
        let reach_grasps = ReachGrasp::of(&grasps.rows);
        let input = ReachInput::new(
            &placements.rows,
            &usable.rows,
            &reach_grasps,
            &run.object.solid.mesh,
        );
        let (rows, per_support) = regrasp_pipeline::reach::run(cell, &input, &config.params)?;
        let compute = started.elapsed().as_secs_f64();
        let upstream = [
            (GRASPS.name, grasps.digest()),
            (PLACEMENTS.name, placements.digest()),
            (PLACEMENT_GRASPS.name, usable.digest()),
        ];
        let provenance = run.provenance(&REACH, None, &upstream);
        run.write(
            &REACH,
            &reach_table(&run.object.entry.name, &rows),
            &provenance,
        )?;
        // What the checks cost per support, for the experiment's Table I (a measurement beside
        // the artifact, not in it: its bytes depend only on the inputs).
        let times = StageTimes::of_reach(provenance.digest(), &placements.rows, &rows, per_support);
        times.write(&times_path(&run.dir, REACH.name))?;
        let summary = ReachSummary::of(&placements.rows, &rows);
        let rate = if compute > 0.0 {
            rows.len() as f64 / compute / 1e3
        } else {
            0.0
        };
        Ok(format!(
            "{summary}; checks {compute:.2} s ({rate:.0} k rows/s)"
        ))
    });
    Ok(report.exit_code() as u8)
}
