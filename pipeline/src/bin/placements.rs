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

use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{
    placement_grasps_table, placements_table, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::placements::{
    GraspRef, Part, PlacementParams, PlacementSet, PlacementStats, DECLARATIONS,
};
use regrasp_pipeline::stage::{exit_code, CellStageArgs, Config};
use regrasp_query::cell::CellDigests;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::support::Support;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = CellStageArgs::parse(
        "Find each object's placements on the station's supports and the grasps usable at each.",
        DECLARATIONS,
    );
    exit_code("placements", run(&args))
}

fn run(args: &CellStageArgs) -> anyhow::Result<u8> {
    let mut config: Config<PlacementParams> = args.config("placements")?;
    // The description files' digests: reach and graph refuse these placements with another cell.
    config.record_digests(&[
        CellDigests::CELL_KEY,
        CellDigests::ROBOT_KEY,
        CellDigests::GRIPPER_KEY,
    ]);
    let cell = &config.cell().cell;
    let outputs = [PLACEMENTS.file_name(), PLACEMENT_GRASPS.file_name()];
    let report = config.run_objects(&outputs, |run| {
        let grasps = run.read(&GRASPS, read_grasps)?;
        run.check_cell(&grasps, CellDigests::GRIPPER_KEY)?;
        let grasps_digest = grasps.digest();
        let grasps = grasps.rows;
        let entry = &run.object.entry;
        // The manifest's density for this part, else the run's; recorded with the other inputs.
        let params = config.params.for_object(entry.density);
        let mut recorded = config.recorded.clone();
        recorded.insert("density".into(), params.density.to_string());
        let solid = &run.object.solid;
        let part = Part::new(&solid.mesh, &solid.mass, &params)?;
        let fixed = GraspRef::fixed_holds(&grasps);
        let set = regrasp_pipeline::placements::run(
            &part,
            cell,
            &fixed,
            &GraspRef::all(&grasps),
            &params,
        )?;
        let rows = set.rows(&grasps);
        let pairs = set.pairs();
        let provenance =
            run.provenance(&PLACEMENTS, Some(recorded), &[(GRASPS.name, grasps_digest)]);
        let table = placements_table(&entry.name, &rows, &set.limits(&params));
        run.write(&PLACEMENTS, &table, &provenance)?;
        let pg_provenance = run.provenance(
            &PLACEMENT_GRASPS,
            Some(provenance.params.clone()),
            &[(PLACEMENTS.name, provenance.digest())],
        );
        let table = placement_grasps_table(&entry.name, &pairs);
        run.write(&PLACEMENT_GRASPS, &table, &pg_provenance)?;
        let unpickable = unpickable_lines(&set, &pairs, &solid.mesh.vertices, &grasps);
        Ok(summary(&set, &pairs) + &unpickable)
    });
    Ok(report.exit_code() as u8)
}

/// The counts of one part's placements: per support, the usable pairs per support, and why
/// candidates were dropped.
fn summary(set: &PlacementSet, pairs: &[(PlacementId, GraspId)]) -> String {
    let count = |s: Support| set.placements.iter().filter(|p| p.support == s).count();
    let usable_at = |s: Support| {
        pairs
            .iter()
            .filter(|(p, _)| set.placements[p.0 as usize].support == s)
            .count()
    };
    let PlacementStats {
        plane: a,
        pin: p,
        gripper: g,
        ..
    } = &set.stats;
    format!(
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
        a.facets,
        a.rejected_outside,
        a.rejected_margin,
        a.rejected_rolls_away,
        a.roll_copies,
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
    )
}

/// One line per plane placement without a usable grasp, saying why from the geometry (empty when
/// every resting pose can be picked).
fn unpickable_lines(
    set: &PlacementSet,
    pairs: &[(PlacementId, GraspId)],
    vertices: &[regrasp_query::math::Point3],
    grasps: &[regrasp_pipeline::grasps::Grasp],
) -> String {
    use regrasp_pipeline::placements::unpickable::{closing_lines, why_unpickable};
    let lines = closing_lines(grasps);
    let mut out = String::new();
    for (i, p) in set
        .placements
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
