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
use regrasp_pipeline::artifacts::placements::{
    read_placement_grasps, read_placements, PLACEMENTS, PLACEMENT_GRASPS,
};
use regrasp_pipeline::artifacts::reach::{read_reach, REACH};
use regrasp_pipeline::assets::ObjectEntry;
use regrasp_pipeline::graph::{write_database, ObjectGraph};
use regrasp_pipeline::stage::{clean_stale_temps, CommonArgs, Config, NoParams};
use regrasp_query::cell::CellDigests;
use std::collections::BTreeMap;
use std::path::PathBuf;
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
    let config: Config<NoParams> = Config::new("graph", &args.common, Some(&args.cell), &[])?;
    let mut meta = BTreeMap::new();
    meta.insert("cell_file".to_string(), args.cell.display().to_string());
    let digest = config.cell().digest(CellDigests::CELL_KEY).to_string();
    meta.insert(CellDigests::CELL_KEY.to_string(), digest);
    // Objects in parallel; results in manifest order, so the database does not depend on the
    // thread count.
    let loaded: Vec<anyhow::Result<_>> = config
        .objects
        .par_iter()
        .map(|entry| {
            let (mut m, mut read_s, mut build_s) = (BTreeMap::new(), 0.0, 0.0);
            let g = load(&config, entry, &mut m, &mut read_s, &mut build_s)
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

/// Reads one object's artifacts, each checked against the mesh, the cell and the artifacts it
/// was made from, and assembles its graph.
fn load(
    config: &Config<NoParams>,
    entry: &ObjectEntry,
    meta: &mut BTreeMap<String, String>,
    read_s: &mut f64,
    build_s: &mut f64,
) -> anyhow::Result<ObjectGraph> {
    let t = Instant::now();
    let run = config.object_run(entry)?;
    let grasps = run.read(&GRASPS, read_grasps)?;
    run.check_cell(&grasps, CellDigests::GRIPPER_KEY)?;
    let n = grasps.rows.len();
    let placements = run.read(&PLACEMENTS, |p| read_placements(p, n))?;
    run.check_cell(&placements, CellDigests::CELL_KEY)?;
    placements.made_from(GRASPS.name, &grasps)?;
    let np = placements.rows.len();
    let usable = run.read(&PLACEMENT_GRASPS, |p| read_placement_grasps(p, np, n))?;
    usable.made_from(PLACEMENTS.name, &placements)?;
    // The coverage representatives were chosen from these placements' usable grasps.
    let clusters = run.read(&CLUSTERS, |p| read_clusters(p, n))?;
    clusters.made_from(GRASPS.name, &grasps)?;
    clusters.made_from(PLACEMENT_GRASPS.name, &usable)?;
    let reach = run.read(&REACH, |p| read_reach(p, np, n))?;
    run.check_cell(&reach, CellDigests::CELL_KEY)?;
    reach.made_from(PLACEMENTS.name, &placements)?;
    for (name, digest) in [
        (GRASPS.name, grasps.digest()),
        (CLUSTERS.name, clusters.digest()),
        (PLACEMENTS.name, placements.digest()),
        (REACH.name, reach.digest()),
    ] {
        meta.insert(format!("{}.{name}", entry.name), digest);
    }
    *read_s += t.elapsed().as_secs_f64();
    let t = Instant::now();
    let object = &run.object;
    let mass = object.solid.mass;
    let graph = ObjectGraph::assemble(
        entry.name.clone(),
        object.mesh_sha256.clone(),
        object.solid.mesh.aabb(),
        mass.volume,
        mass.centre_of_mass,
        grasps.rows,
        clusters.rows,
        placements.rows,
        usable.rows,
        reach.rows,
    );
    *build_s += t.elapsed().as_secs_f64();
    Ok(graph)
}
