//! `graph`: loads every object's artifacts into the regrasp graph database (`regrasp.sqlite`).
//!
//! Every input is checked first (mesh hash, schema version, and that each artifact was made from
//! the current upstream artifacts); any stale or mismatched input refuses the whole load, and the
//! old database stays as it was. Exit codes: 0 written; 1 an input was refused; 2 bad arguments.

use anyhow::Context;
use clap::Parser;
use regrasp_pipeline::artifacts::clusters::{read_clusters, CLUSTERS};
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::placements::{read_placements, PLACEMENTS, PLACEMENT_GRASPS};
use regrasp_pipeline::artifacts::reach::{read_reach_columns, REACH};
use regrasp_pipeline::artifacts::read_provenance;
use regrasp_pipeline::assets::ObjectEntry;
use regrasp_pipeline::graph::{plane_usable_pairs, DatabaseWriter, ObjectGraph};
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
    // Objects read and assembled in parallel, each thread of the pool taking the next object of
    // the manifest as it is done with one; each is written as soon as it and every object before
    // it are ready, so object ids (and the file) follow the manifest whatever the thread count.
    // Taken in manifest order, the objects come ready about in the order they are written, so
    // the writing overlaps the reading instead of waiting for an object read late (rayon's
    // halving of the list gave the first half to one thread and the second to the other).
    let (send, ready) = std::sync::mpsc::channel();
    let failed = std::sync::atomic::AtomicBool::new(false);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (summaries, read_s, build_s, write_s) = std::thread::scope(|scope| {
        let (config, failed, next) = (&config, &failed, &next);
        scope.spawn(move || {
            use std::sync::atomic::Ordering::Relaxed;
            rayon::broadcast(|_| loop {
                // After a failure the database is not written: the rest is not read.
                let i = next.fetch_add(1, Relaxed);
                if i >= config.objects.len() || failed.load(Relaxed) {
                    break;
                }
                let entry = &config.objects[i];
                let (mut m, mut read_s, mut build_s) = (BTreeMap::new(), 0.0, 0.0);
                let g = load(config, entry, &mut m, &mut read_s, &mut build_s)
                    .with_context(|| format!("object `{}`", entry.name));
                let _ = send.send((i, g.map(|g| (g, m, read_s, build_s))));
            });
        });
        let mut write = || -> anyhow::Result<_> {
            let mut writer = DatabaseWriter::create(&args.out)?;
            let (mut pending, mut next) = (BTreeMap::new(), 0);
            let (mut summaries, mut read_s, mut build_s, mut write_s) = (Vec::new(), 0.0, 0.0, 0.0);
            for (i, r) in ready.iter() {
                pending.insert(i, r);
                while let Some(r) = pending.remove(&next) {
                    let (g, m, rs, bs) = r?;
                    let t = Instant::now();
                    writer.add(&g)?;
                    write_s += t.elapsed().as_secs_f64();
                    meta.extend(m);
                    (read_s, build_s) = (read_s + rs, build_s + bs);
                    summaries.push(Summary::of(&g));
                    next += 1;
                }
            }
            let t = Instant::now();
            writer.finish(&meta)?;
            Ok((
                summaries,
                read_s,
                build_s,
                write_s + t.elapsed().as_secs_f64(),
            ))
        };
        let r = write();
        if r.is_err() {
            failed.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        r
    })?;
    let size = std::fs::metadata(&args.out).map(|m| m.len()).unwrap_or(0);
    for g in &summaries {
        regrasp_pipeline::outln!(
            "graph: {:<8} {:>5} grasps {:>4} placements {:>5} station nodes, k=0: {:>7} edges",
            g.name,
            g.grasps,
            g.placements,
            g.nodes,
            g.edges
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

/// What the log says of an object once it is written.
struct Summary {
    name: String,
    grasps: usize,
    placements: usize,
    nodes: usize,
    edges: usize,
}

impl Summary {
    fn of(g: &ObjectGraph) -> Summary {
        Summary {
            name: g.name.clone(),
            grasps: g.grasps.len(),
            placements: g.placements.len(),
            nodes: g.nodes.len(),
            edges: g.graphs[0].edges.len(),
        }
    }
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
    // Only its provenance: the plane placements' usable pairs, which the database keeps, are
    // the plane rows of reach (`graph::plane_usable_pairs`); the rest stays in the artifact.
    let usable = run.read(&PLACEMENT_GRASPS, |p| read_provenance(p, &PLACEMENT_GRASPS))?;
    usable.made_from(PLACEMENTS.name, &placements)?;
    // The coverage representatives were chosen from these placements' usable grasps.
    let clusters = run.read(&CLUSTERS, |p| read_clusters(p, n))?;
    clusters.made_from(GRASPS.name, &grasps)?;
    clusters.made_from(PLACEMENT_GRASPS.name, &usable)?;
    let reach = run.read(&REACH, |p| read_reach_columns(p, np, n))?;
    run.check_cell(&reach, CellDigests::CELL_KEY)?;
    reach.made_from(PLACEMENTS.name, &placements)?;
    reach.made_from(PLACEMENT_GRASPS.name, &usable)?;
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
    let plane_pairs = plane_usable_pairs(&placements.rows, &reach.rows);
    let graph = ObjectGraph::assemble(
        entry.name.clone(),
        object.mesh_sha256.clone(),
        object.solid.mesh.aabb(),
        mass.volume,
        mass.centre_of_mass,
        grasps.rows,
        clusters.rows,
        placements.rows,
        plane_pairs,
        reach.rows,
    );
    *build_s += t.elapsed().as_secs_f64();
    Ok(graph)
}
