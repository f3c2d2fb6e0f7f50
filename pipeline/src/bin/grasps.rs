//! `grasps`: force-closure grasps of the gripper on every object, to `<data>/<object>/grasps.parquet`.
//!
//! Exit codes: 0 every object got grasps; 1 an object failed (its error is printed, the others are
//! still written); 3 no object failed but at least one got zero grasps (its artifact, with no rows,
//! is written and a message says why: the part is too large for the stroke everywhere, or has no
//! antipodal pair); 1 also for a refused configuration (cell, manifest); 2 bad arguments (usage).

use regrasp_pipeline::artifacts::grasps::{grasps_table, GRASPS};
use regrasp_pipeline::grasps::{plan_grasps, GraspParams, DECLARATIONS};
use regrasp_pipeline::stage::{exit_code, CellStageArgs, Config};
use regrasp_query::cell::CellDigests;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = CellStageArgs::parse(
        "Compute force-closure grasps of the cell's gripper on each object of the manifest.",
        DECLARATIONS,
    );
    exit_code("grasps", run(&args))
}

fn run(args: &CellStageArgs) -> anyhow::Result<u8> {
    // Configuration first: every error before any computing starts.
    let mut config: Config<GraspParams> = args.config("grasps")?;
    let gripper = config.cell().cell.gripper.clone();
    for (k, v) in gripper.describe() {
        config.record(&format!("gripper.{k}"), v);
    }
    // The gripper file's digest: placements, reach and graph refuse these grasps with another.
    config.record_digests(&[CellDigests::GRIPPER_KEY]);
    let mut empty = Vec::new();
    let report = config.run_objects(&[GRASPS.file_name()], |run| {
        let set = plan_grasps(&run.object.solid.mesh, &gripper, &config.params)?;
        let name = &run.object.entry.name;
        let provenance = run.provenance(&GRASPS, None, &[]);
        run.write(&GRASPS, &grasps_table(name, &set.grasps), &provenance)?;
        if set.grasps.is_empty() {
            empty.push(name.clone());
        }
        Ok(format!(
            "{:>5} grasps (facet {}, curved {}), {} candidate poses",
            set.grasps.len(),
            set.stats.kept_facet,
            set.stats.kept_curved,
            set.stats.candidates
        ))
    });
    for name in &empty {
        eprintln!(
            "grasps: {name}: zero grasps: no pair of contacts fits the stroke of {} m with force closure and \
             without collision (is the part too large for the gripper?)",
            gripper.stroke_max
        );
    }
    Ok(match (report.failed, empty.len()) {
        (0, 0) => 0,
        (0, _) => 3,
        _ => 1,
    })
}
