//! `placements`: stable placements of each object on the plane, the pin and the fixed gripper at
//! the station, and the robot grasps usable at each, to `<data>/<object>/placements.parquet` and
//! `placement_grasps.parquet`.
//!
//! Gripper placements and usable grasps are computed for every grasp (the clusters stage, which
//! runs next, covers the plane placements' usable grasps; the graph stage keeps, for each k, its
//! grasp set). Exit codes: 0 all objects done; 1 an object failed (reported; the
//! others are still written), also for a refused configuration; 2 bad arguments (usage).
//!
//! A manifest entry's `density` (kg/m³) is that part's density, for its weight in the fixed
//! gripper; parts without one take the `density` parameter (aluminium by default). Each
//! artifact records the density it was made with.

use clap::Parser;
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{
    placement_grasps_table, placements_table, PlacementLimit, PlacementRow, PLACEMENTS,
    PLACEMENT_GRASPS,
};
use regrasp_pipeline::artifacts::{object_dir, write_artifact, Provenance};
use regrasp_pipeline::placements::{
    gripper_placements, limiting_margin, pin_placements, plane_placements, usable_grasps, GraspRef,
    Origin, Part, PlacementParams, DECLARATIONS,
};
use regrasp_pipeline::stage::{
    check_cell, check_mesh, clean_stale_temps, exit_code, load_object, run_each, upstream, usage,
    CellStageArgs,
};
use regrasp_query::cell::{Cell, CellDigests};
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::support::Support;
use std::collections::BTreeMap;
use std::process::ExitCode;

/// Find each object's placements on the station's supports and the grasps usable at each.
#[derive(Parser)]
#[command(version, after_help = regrasp_pipeline::params::help(DECLARATIONS))]
struct Args {
    #[command(flatten)]
    stage: CellStageArgs,
}

fn main() -> ExitCode {
    exit_code("placements", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    let cell = Cell::from_file(&args.stage.cell)?;
    let mut params = PlacementParams::default();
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
    // The description files' digests: reach and graph refuse these placements with another cell.
    let digests = cell.digests()?;
    recorded.insert(CellDigests::CELL_KEY.into(), digests.cell.clone());
    recorded.insert(CellDigests::ROBOT_KEY.into(), digests.robot.clone());
    recorded.insert(CellDigests::GRIPPER_KEY.into(), digests.gripper.clone());
    let report = run_each(
        "placements",
        &objects,
        |o| o.name.clone(),
        |entry| -> anyhow::Result<String> {
            let dir = object_dir(&args.stage.common.data, &entry.name);
            clean_stale_temps(
                "placements",
                &[
                    dir.join(PLACEMENTS.file_name()),
                    dir.join(PLACEMENT_GRASPS.file_name()),
                ],
            )?;
            let object = load_object(entry)?;
            let grasps_path = dir.join(GRASPS.file_name());
            let (grasps, upstream) = upstream(read_grasps(&grasps_path), "grasps")?;
            check_mesh(&object, &grasps_path, &upstream)?;
            check_cell(
                &grasps_path,
                &upstream,
                CellDigests::GRIPPER_KEY,
                &digests.gripper,
                &args.stage.cell,
            )?;
            let refs = GraspRef::all(&grasps);
            let fixed = GraspRef::fixed_holds(&grasps);
            // The manifest's density for this part, else the run's; recorded with the other inputs.
            let params = params.for_object(entry.density);
            let mut recorded = recorded.clone();
            recorded.insert("density".into(), params.density.to_string());
            let part = Part::new(&object.solid.mesh, &object.solid.mass, &params)?;
            let (mut all, plane_stats) = plane_placements(&part, &params);
            let (pin, pin_stats) = pin_placements(&part, &cell.station, &params);
            let (gripper, gripper_stats) = gripper_placements(&part, &cell, &fixed, &params)?;
            all.extend(pin);
            all.extend(gripper);
            let (usable, _) = usable_grasps(&cell, &all, &refs, &params)?;
            let rows: Vec<PlacementRow> = all
                .iter()
                .map(|p| {
                    let fixed_grasp = match p.origin {
                        Origin::Grasp { grasp, .. } => Some(grasp),
                        _ => None,
                    };
                    let stability = match (p.stability, fixed_grasp) {
                        (Some(s), _) => s,
                        (None, Some(g)) => grasps[g.0 as usize].quality,
                        (None, None) => f64::NAN,
                    };
                    PlacementRow {
                        support: p.support,
                        fixed_grasp,
                        station_t_object: p.station_t_object,
                        stability,
                    }
                })
                .collect();
            let limits: Vec<PlacementLimit> = all
                .iter()
                .map(|p| {
                    let (by, ratio) = limiting_margin(p, &params);
                    PlacementLimit { by, ratio }
                })
                .collect();
            let pairs: Vec<(PlacementId, GraspId)> = usable
                .iter()
                .map(|u| (PlacementId(u.placement), GraspId(u.grasp)))
                .collect();
            let provenance = Provenance {
                schema: PLACEMENTS.name.into(),
                schema_version: PLACEMENTS.version,
                object: entry.name.clone(),
                mesh_sha256: object.mesh_sha256.clone(),
                params: recorded,
                upstream: BTreeMap::from([(GRASPS.name.to_string(), upstream.digest())]),
            };
            write_artifact(
                &dir.join(PLACEMENTS.file_name()),
                &PLACEMENTS,
                &placements_table(&entry.name, &rows, &limits),
                &provenance,
            )?;
            let pg_provenance = Provenance {
                schema: PLACEMENT_GRASPS.name.into(),
                schema_version: PLACEMENT_GRASPS.version,
                upstream: BTreeMap::from([(PLACEMENTS.name.to_string(), provenance.digest())]),
                ..provenance.clone()
            };
            write_artifact(
                &dir.join(PLACEMENT_GRASPS.file_name()),
                &PLACEMENT_GRASPS,
                &placement_grasps_table(&entry.name, &pairs),
                &pg_provenance,
            )?;
            let unpickable = unpickable_lines(&all, &pairs, &object.solid.mesh.vertices, &grasps);
            let count = |s: Support| rows.iter().filter(|r| r.support == s).count();
            let usable_at = |s: Support| {
                pairs
                    .iter()
                    .filter(|(p, _)| rows[p.0 as usize].support == s)
                    .count()
            };
            let (p, g) = (&pin_stats, &gripper_stats);
            Ok(format!(
            "placements plane {:>2}, pin {:>3}, gripper {:>4}; usable (placement, grasp) pairs plane {}, pin {}, gripper {}; \
             plane facets {} dropped: outside {}, margin {}, rolls away {}, rolled copies {}; \
             pin orientations {} leaning too little {}; pin candidates {} dropped: no contact {}, rim contact {}, no equilibrium {}, tipping {}, held only by pin friction {}, penetrating {}, duplicates {}; \
             gripper dropped: table {}, mount {}, obstacle {}, slip {}",
            count(Support::Plane),
            count(Support::Pin),
            count(Support::Gripper),
            usable_at(Support::Plane),
            usable_at(Support::Pin),
            usable_at(Support::Gripper),
            plane_stats.facets,
            plane_stats.rejected_outside,
            plane_stats.rejected_margin,
            plane_stats.rejected_rolls_away,
            plane_stats.roll_copies,
            p.orientations,
            p.barely_leaning,
            p.candidates,
            p.no_contact,
            p.rim_contact,
            p.unstable,
            p.tipping,
            p.needs_pin_friction,
            p.penetrating,
            p.duplicates,
            g.rejected_table,
            g.rejected_mount,
            g.rejected_obstacle,
            g.rejected_slip
        ) + &unpickable)
        },
    );
    Ok(report.exit_code() as u8)
}

/// One line per plane placement without a usable grasp, saying why from the geometry (empty when
/// every resting pose can be picked).
fn unpickable_lines(
    all: &[regrasp_pipeline::placements::Placement],
    pairs: &[(PlacementId, GraspId)],
    vertices: &[regrasp_query::math::Point3],
    grasps: &[regrasp_pipeline::grasps::Grasp],
) -> String {
    use regrasp_pipeline::placements::unpickable::{closing_lines, why_unpickable};
    let lines = closing_lines(grasps);
    let mut out = String::new();
    for (i, p) in all
        .iter()
        .enumerate()
        .filter(|(_, p)| p.support == Support::Plane)
    {
        if !pairs.iter().any(|(q, _)| q.0 as usize == i) {
            out += &format!(
                "\n    unpickable: {}",
                why_unpickable(i as u32, p, vertices, &lines)
            );
        }
    }
    out
}
