//! `render`: pictures of the pipeline's artifacts, headless, to `<out>/<object>/`.
//!
//! - `render grasps`: `grasps.png` (every grasp's contact line and approach axis, coloured by
//!   family), `representatives_k<k>.png` (the grasp set of k: representatives and coverage
//!   representatives, together) and
//!   `representatives_k<k>_sheet.png` (one panel each), when `clusters.parquet` holds that k.
//! - `render placements`: `placements_<support>.png`, a sheet of panels per support.
//! - `render plan --plan FILE --object NAME`: `plan_keyframes.png` and `plan.glb` from a plan in
//!   its JSON form.
//! - `render graph --object NAME --supports plane,gripper --k 24`: `graph_<set>_k<k>.svg` and
//!   `.png` from `regrasp.sqlite`.
//! - `render all`: grasps, and placements where `placements.parquet` exists.
//!
//! Exit codes: 0 every picture was written; 1 an object failed (its error is printed, the others
//! are still drawn), also for a refused configuration; 2 bad arguments (usage).

use anyhow::Context;
use clap::{Parser, Subcommand};
use regrasp_pipeline::artifacts::clusters::{read_clusters, CLUSTERS};
use regrasp_pipeline::artifacts::grasps::{read_grasps, GRASPS};
use regrasp_pipeline::artifacts::object_dir;
use regrasp_pipeline::artifacts::placements::{read_placements, PLACEMENTS};
use regrasp_pipeline::grasps::Grasp;
use regrasp_pipeline::stage::{check_mesh, load_object, run_each, CommonArgs, LoadedObject};
use regrasp_query::cell::Cell;
use regrasp_query::support::{Support, SupportSet};
use regrasp_report::render::graph_db::read_graph;
use regrasp_report::render::pictures::graph::{graph_png, graph_svg, heaviest_edges};
use regrasp_report::render::pictures::grasps::{
    grasps_picture, representatives_picture, representatives_sheet,
};
use regrasp_report::render::pictures::placements::{placements_sheet, PlacementView, StationView};
use regrasp_report::render::pictures::plan::{
    frames_from_plan_json, keyframes_sheet, motion_glb, plan_glb, PlanCell,
};
use regrasp_report::render::{write_atomic, write_png};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Draw pictures of grasps, placements and plans (PNG, and glTF for plans).
#[derive(Parser)]
#[command(version)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Every grasp as a contact line, and the grasp set of k (representatives and coverage) as grippers.
    Grasps(Options),
    /// The placements on each support, a sheet of panels per support.
    Placements(Options),
    /// Grasps for every object, and placements where they exist.
    All(Options),
    /// Key frames and a glTF file of a plan (JSON, as the query CLI writes it).
    Plan(PlanOptions),
    /// The regrasp graph of an object for a support set and k, as SVG and PNG.
    Graph(GraphOptions),
}

#[derive(clap::Args)]
struct GraphOptions {
    /// The graph database.
    #[arg(long, default_value = "data/regrasp.sqlite")]
    db: PathBuf,
    /// The object.
    #[arg(long, value_name = "NAME")]
    object: String,
    /// The support set, e.g. plane,gripper (the plane is always in it).
    #[arg(long, default_value = "plane,pin,gripper")]
    supports: String,
    /// The clustering (0: every grasp).
    #[arg(long, default_value_t = regrasp_query::task::DEFAULT_K)]
    k: u32,
    /// Where the files go: <out>/<object>/.
    #[arg(long, default_value = "data/render")]
    out: PathBuf,
    /// Picture size, px.
    #[arg(long, default_value_t = 600)]
    size: u32,
    /// Draw at most this many edges, the heaviest (a dense graph is otherwise a solid disc and
    /// a huge SVG).
    #[arg(long, default_value_t = 3000)]
    max_edges: usize,
}

#[derive(clap::Args)]
struct Options {
    #[command(flatten)]
    common: CommonArgs,
    /// Draw only this object (the same as --only).
    #[arg(long, value_name = "NAME")]
    object: Option<String>,
    /// The cell description (gripper, station).
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// Where the pictures go: <out>/<object>/.
    #[arg(long, default_value = "data/render")]
    out: PathBuf,
    /// The clustering whose representatives are drawn.
    #[arg(long, default_value_t = regrasp_query::task::DEFAULT_K)]
    k: u32,
    /// Width of the grasp pictures, px.
    #[arg(long, default_value_t = 400)]
    width: u32,
    /// Height of the grasp pictures, px.
    #[arg(long, default_value_t = 300)]
    height: u32,
    /// At most this many placement panels per support.
    #[arg(long, default_value_t = 24)]
    max_panels: usize,
}

#[derive(clap::Args)]
struct PlanOptions {
    #[command(flatten)]
    common: CommonArgs,
    /// The plan file (JSON).
    #[arg(long)]
    plan: PathBuf,
    /// The object the plan moves.
    #[arg(long, value_name = "NAME")]
    object: String,
    /// Supports to draw at the station, e.g. plane,gripper (default: those the plan's steps name).
    #[arg(long)]
    supports: Option<String>,
    /// The cell description.
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// Where the files go: <out>/<object>/.
    #[arg(long, default_value = "data/render")]
    out: PathBuf,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match &args.command {
        Command::Grasps(o) => run_objects(o, true, false, true),
        Command::Placements(o) => run_objects(o, false, true, true),
        Command::All(o) => run_objects(o, true, true, false),
        Command::Plan(o) => run_plan(o),
        Command::Graph(o) => run_graph(o),
    };
    regrasp_pipeline::stage::exit_code("render", result)
}

/// Draws the selected pictures for every selected object; `required` makes a missing placements
/// artifact an error rather than a skip.
fn run_objects(o: &Options, grasps: bool, placements: bool, required: bool) -> anyhow::Result<u8> {
    let cell = Cell::from_file(&o.cell)?;
    let mut common = o.common.clone();
    if o.object.is_some() {
        common.only = o.object.clone();
    }
    let objects = common.objects()?;
    let report = run_each(
        "render",
        &objects,
        |e| e.name.clone(),
        |entry| -> anyhow::Result<String> {
            let object = load_object(entry)?;
            let dir = o.out.join(&entry.name);
            let data = object_dir(&o.common.data, &entry.name);
            let all = read_checked_grasps(&object, &data)?;
            let mut written = Vec::new();
            if grasps {
                let mesh = &object.solid.mesh;
                write_png(
                    &dir.join("grasps.png"),
                    &grasps_picture(&entry.name, mesh, &all, o.width, o.height)?,
                )?;
                written.push("grasps.png".to_string());
                match representatives(&data, &all, o.k)? {
                Some(reps) => {
                    let name = format!("representatives_k{}.png", o.k);
                    let img = representatives_picture(&entry.name, mesh, &reps, &cell.gripper, o.width, o.height)?;
                    write_png(&dir.join(&name), &img)?;
                    written.push(name);
                    let name = format!("representatives_k{}_sheet.png", o.k);
                    let sheet = representatives_sheet(mesh, &reps, &cell.gripper, (200, 150), 6)?;
                    write_png(&dir.join(&name), &sheet)?;
                    written.push(name);
                }
                None => eprintln!("render: {}: no clusters for k = {} (run `make clusters`); representatives skipped", entry.name, o.k),
            }
            }
            if placements {
                let path = data.join(PLACEMENTS.file_name());
                if path.exists() {
                    written.extend(placement_sheets(o, &cell, &object, &path, &all, &dir)?);
                } else if required {
                    anyhow::bail!("{}: not found (run `make placements`)", path.display());
                }
            }
            Ok(format!("{} -> {}", written.join(", "), dir.display()))
        },
    );
    Ok(if report.failed == 0 { 0 } else { 1 })
}

fn read_checked_grasps(object: &LoadedObject, data: &Path) -> anyhow::Result<Vec<Grasp>> {
    let path = data.join(GRASPS.file_name());
    let (grasps, prov) =
        read_grasps(&path).with_context(|| "run `make grasps` first".to_string())?;
    check_mesh(object, &path, &prov)?;
    Ok(grasps)
}

/// The grasp set of clustering `k` (representatives and coverage representatives), or `None`
/// when there is no clusters artifact or no such k.
fn representatives(data: &Path, grasps: &[Grasp], k: u32) -> anyhow::Result<Option<Vec<Grasp>>> {
    let path = data.join(CLUSTERS.file_name());
    if !path.exists() {
        return Ok(None);
    }
    let (clusterings, _) = read_clusters(&path, grasps.len())?;
    Ok(clusterings.iter().find(|c| c.k == k).map(|c| {
        c.grasp_set()
            .iter()
            .map(|&g| grasps[g as usize].clone())
            .collect()
    }))
}

fn placement_sheets(
    o: &Options,
    cell: &Cell,
    object: &LoadedObject,
    path: &Path,
    grasps: &[Grasp],
    dir: &Path,
) -> anyhow::Result<Vec<String>> {
    let (rows, prov) = read_placements(path, grasps.len())?;
    check_mesh(object, path, &prov)?;
    let station = StationView::from_cell(cell);
    let mut written = Vec::new();
    for support in Support::ALL {
        let views: Vec<PlacementView> = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.support == support)
            .map(|(i, r)| PlacementView {
                id: i as u32,
                support,
                station_t_object: r.station_t_object,
                fixed_jaw: r.fixed_grasp.map(|g| grasps[g.0 as usize].jaw_width),
            })
            .collect();
        if views.is_empty() {
            continue;
        }
        let sheet = placements_sheet(
            &object.solid.mesh,
            &views,
            &station,
            (200, 150),
            4,
            o.max_panels,
        )?;
        let name = format!("placements_{}.png", support.name());
        write_png(&dir.join(&name), &sheet)?;
        written.push(format!(
            "{name} ({} of {})",
            views.len().min(o.max_panels),
            views.len()
        ));
    }
    Ok(written)
}

fn run_plan(o: &PlanOptions) -> anyhow::Result<u8> {
    let cell = Cell::from_file(&o.cell)?;
    let text = std::fs::read_to_string(&o.plan)
        .with_context(|| format!("{}: cannot read", o.plan.display()))?;
    let frames = frames_from_plan_json(&text).with_context(|| o.plan.display().to_string())?;
    let supports: Vec<Support> = match &o.supports {
        Some(s) => {
            let set = SupportSet::from_name(s).ok_or_else(|| {
                anyhow::anyhow!("--supports {s}: not a list of plane, pin, gripper")
            })?;
            Support::ALL
                .into_iter()
                .filter(|x| set.contains(*x))
                .collect()
        }
        None => Support::ALL
            .into_iter()
            .filter(|x| frames.iter().any(|f| f.support == Some(*x)))
            .collect(),
    };
    let mut common = o.common.clone();
    common.only = Some(o.object.clone());
    let entry = common.objects()?.remove(0);
    let object = load_object(&entry)?;
    let pc = PlanCell::from_cell(&cell, &supports)?;
    let dir = o.out.join(&entry.name);
    let sheet = keyframes_sheet(&pc, &object.solid.mesh, &frames, (320, 240), 3)?;
    write_png(&dir.join("plan_keyframes.png"), &sheet)?;
    write_atomic(
        &dir.join("plan.glb"),
        &plan_glb(&pc, &object.solid.mesh, &frames)?,
    )?;
    // The motion itself, when the plan carries its timed trajectory (a plan of a planner with
    // transits): sampled every 0.1 s.
    let plan = regrasp_query::export::plan_from_json(&text)
        .with_context(|| o.plan.display().to_string())?;
    let motion = if plan.trajectory.is_empty() {
        String::new()
    } else {
        write_atomic(
            &dir.join("plan_motion.glb"),
            &motion_glb(&pc, &object.solid.mesh, &plan, 0.1)?,
        )?;
        format!(
            ", plan_motion.glb ({:.1} s of motion)",
            plan.execution_time_s.unwrap_or(0.0)
        )
    };
    regrasp_pipeline::outln!(
        "render: {} steps -> {}/plan_keyframes.png, plan.glb{motion}",
        frames.len(),
        dir.display()
    );
    Ok(0)
}

fn run_graph(o: &GraphOptions) -> anyhow::Result<u8> {
    let mut set = SupportSet::from_name(&o.supports).ok_or_else(|| {
        anyhow::anyhow!(
            "--supports {}: not a list of plane, pin, gripper",
            o.supports
        )
    })?;
    // Tasks start and end on the table: the plane is in every set.
    set = SupportSet::of(
        &Support::ALL
            .into_iter()
            .filter(|s| *s == Support::Plane || set.contains(*s))
            .collect::<Vec<_>>(),
    );
    let (nodes, all) = read_graph(&o.db, &o.object, set, o.k)?;
    let edges = heaviest_edges(&all, o.max_edges);
    let shown = if edges.len() < all.len() {
        format!(" (heaviest {} drawn)", edges.len())
    } else {
        String::new()
    };
    let title = format!(
        "{} {} k={}: {} nodes, {} edges{shown}",
        o.object,
        set.name(),
        o.k,
        nodes.len(),
        all.len()
    );
    let dir = o.out.join(&o.object);
    let stem = format!("graph_{}_k{}", set.name(), o.k);
    write_atomic(
        &dir.join(format!("{stem}.svg")),
        graph_svg(&nodes, &edges, &title, o.size, o.size)?.as_bytes(),
    )?;
    write_png(
        &dir.join(format!("{stem}.png")),
        &graph_png(&nodes, &edges, &title, o.size, o.size)?,
    )?;
    regrasp_pipeline::outln!("render: {title} -> {}/{stem}.svg, .png", dir.display());
    Ok(0)
}
