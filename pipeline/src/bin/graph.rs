//! `graph`: loads every object's artifacts into the regrasp graph database (`regrasp.sqlite`).
//!
//! Every input is checked first (mesh hash, schema version, and that each artifact was made from
//! the current upstream artifacts); any stale or mismatched input refuses the whole load, and the
//! old database stays as it was. Exit codes: 0 written; 1 an input was refused; 2 bad arguments.

use anyhow::Context;
use clap::Parser;
use rayon::prelude::*;
use regrasp_pipeline::artifacts::clusters::{read_clusters, CLUSTERS};
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::object_dir;
use regrasp_pipeline::artifacts::placements::{
    read_placement_grasps, read_placements, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::artifacts::reach::{read_reach, REACH};
use regrasp_pipeline::assets::ObjectEntry;
use regrasp_pipeline::graph::{write_database, ObjectGraph};
use regrasp_pipeline::stage::{
    check_cell, check_mesh, check_upstream, clean_stale_temps, load_object, CommonArgs,
};
use regrasp_query::cell::CellDigests;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Build the regrasp graph database from the Parquet artifacts of every object.
#[derive(Parser)]
#[command(version)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// The cell description the artifacts were made with (its files are recorded in `meta`).
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// The database to write (atomically).
    #[arg(long, default_value = "data/regrasp.sqlite")]
    out: PathBuf,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("graph: error: {}", regrasp_pipeline::stage::error_text(&e));
            eprintln!(
                "graph: nothing written; {} is unchanged",
                args.out.display()
            );
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> anyhow::Result<()> {
    let started = Instant::now();
    clean_stale_temps("graph", std::slice::from_ref(&args.out))?;
    let cell = regrasp_query::cell::Cell::from_file(&args.cell)?;
    let objects = args.common.objects()?;
    let mut meta = BTreeMap::new();
    meta.insert("cell_file".to_string(), args.cell.display().to_string());
    let digests = cell.digests()?;
    meta.insert(CellDigests::CELL_KEY.to_string(), digests.cell.clone());
    args.common.init_threads()?;
    // Objects in parallel; results in manifest order, so the database does not depend on the
    // thread count.
    let loaded: Vec<anyhow::Result<_>> = objects
        .par_iter()
        .map(|entry| {
            let (mut m, mut read_s, mut build_s) = (BTreeMap::new(), 0.0, 0.0);
            let g = load(
                &args.common.data,
                entry,
                (&digests, &args.cell),
                &mut m,
                &mut read_s,
                &mut build_s,
            )
            .with_context(|| format!("object `{}`", entry.name))?;
            Ok((g, m, read_s, build_s))
        })
        .collect();
    let mut graphs = Vec::new();
    let (mut read_s, mut build_s) = (0.0, 0.0);
    for r in loaded {
        let (g, m, rs, bs) = r?;
        meta.extend(m);
        read_s += rs;
        build_s += bs;
        graphs.push(g);
    }
    let written = Instant::now();
    write_database(&args.out, &graphs, &meta)?;
    let write_s = written.elapsed().as_secs_f64();
    let size = std::fs::metadata(&args.out).map(|m| m.len()).unwrap_or(0);
    for g in &graphs {
        let all = &g.graphs[0];
        regrasp_pipeline::outln!(
            "graph: {:<8} {:>5} grasps {:>4} placements {:>5} station nodes, k=0: {:>7} edges",
            g.name,
            g.grasps.len(),
            g.placements.len(),
            g.nodes.len(),
            all.edges.len()
        );
    }
    regrasp_pipeline::outln!(
        "graph: wrote {} ({:.1} MB) in {:.2} s (CPU time reading artifacts {:.2} s, building graphs {:.2} s; writing SQLite {:.2} s)",
        args.out.display(),
        size as f64 / 1e6,
        started.elapsed().as_secs_f64(),
        read_s,
        build_s,
        write_s
    );
    Ok(())
}

fn load(
    data: &Path,
    entry: &ObjectEntry,
    (digests, cell): (&CellDigests, &Path),
    meta: &mut BTreeMap<String, String>,
    read_s: &mut f64,
    build_s: &mut f64,
) -> anyhow::Result<ObjectGraph> {
    let t = Instant::now();
    let object = load_object(entry)?;
    let dir = object_dir(data, &entry.name);
    let path = |name: &str| dir.join(format!("{name}.parquet"));

    let (grasps, gp) = read_grasps(&path(GRASPS.name))?;
    check_mesh(&object, &path(GRASPS.name), &gp)?;
    check_cell(
        &path(GRASPS.name),
        &gp,
        CellDigests::GRIPPER_KEY,
        &digests.gripper,
        cell,
    )?;
    let (placements, pp) = read_placements(&path(PLACEMENTS.name), grasps.len())?;
    check_mesh(&object, &path(PLACEMENTS.name), &pp)?;
    check_cell(
        &path(PLACEMENTS.name),
        &pp,
        CellDigests::CELL_KEY,
        &digests.cell,
        cell,
    )?;
    check_upstream(&path(PLACEMENTS.name), &pp, GRASPS.name, &gp.digest())?;
    let (usable, up) =
        read_placement_grasps(&path(PLACEMENT_GRASPS.name), placements.len(), grasps.len())?;
    check_mesh(&object, &path(PLACEMENT_GRASPS.name), &up)?;
    check_upstream(
        &path(PLACEMENT_GRASPS.name),
        &up,
        PLACEMENTS.name,
        &pp.digest(),
    )?;
    // The coverage representatives were chosen from these placements' usable grasps.
    let (clusterings, cp) = read_clusters(&path(CLUSTERS.name), grasps.len())?;
    check_mesh(&object, &path(CLUSTERS.name), &cp)?;
    check_upstream(&path(CLUSTERS.name), &cp, GRASPS.name, &gp.digest())?;
    check_upstream(
        &path(CLUSTERS.name),
        &cp,
        PLACEMENT_GRASPS.name,
        &up.digest(),
    )?;
    let (reach, rp) = read_reach(&path(REACH.name), placements.len(), grasps.len(), false)?;
    check_mesh(&object, &path(REACH.name), &rp)?;
    check_cell(
        &path(REACH.name),
        &rp,
        CellDigests::CELL_KEY,
        &digests.cell,
        cell,
    )?;
    check_upstream(&path(REACH.name), &rp, PLACEMENTS.name, &pp.digest())?;

    for (name, p) in [
        (GRASPS.name, &gp),
        (CLUSTERS.name, &cp),
        (PLACEMENTS.name, &pp),
        (REACH.name, &rp),
    ] {
        meta.insert(format!("{}.{name}", entry.name), p.digest());
    }
    let mass = object.solid.mass;
    *read_s += t.elapsed().as_secs_f64();
    let t = Instant::now();
    let graph = ObjectGraph::assemble(
        entry.name.clone(),
        object.mesh_sha256.clone(),
        object.solid.mesh.aabb(),
        mass.volume,
        mass.centre_of_mass,
        grasps,
        clusterings,
        placements,
        usable,
        reach,
    );
    *build_s += t.elapsed().as_secs_f64();
    Ok(graph)
}
