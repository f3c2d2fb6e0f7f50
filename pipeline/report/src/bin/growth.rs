//! `growth`: the growth curves of issue 20 (`make growth`; docs/growth.md).
//!
//! Generates seeded inputs into a work folder (a temporary one unless `--work`), runs the stage
//! binaries of `--bin` on them as child processes and measures each (wall time, peak RSS by
//! `wait4`), and writes under `--out`: `triangles.csv`, `grasps.csv`, `parts.csv`,
//! `planner.csv` (the axes run), `run.txt` (the machine and the command), the log-log figures
//! (SVG, and PNG with the font) and `summary.md` (tables and fitted slopes). `--plot-only`
//! redraws the figures and the summary from the CSVs there.
//!
//! Exit codes: 0 every measurement finished or was cut by the limits (a cut is recorded with its
//! reason); 1 a stage failed (named with its input on standard error, the CSVs still written)
//! or the run could not be set up; 2 bad arguments.

use anyhow::{bail, Context};
use clap::Parser;
use regrasp_pipeline::mesh::Unit;
use regrasp_report::experiment::plot::{load_font, DEFAULT_FONT};
use regrasp_report::growth::csv::to_csv;
use regrasp_report::growth::planner::{planner_axis, support_set, PLANNER_COLUMNS};
use regrasp_report::growth::report::write_report;
use regrasp_report::growth::run::{
    grasps_axis, parts_axis, stage_csv, triangles_axis, Config, PartsConfig, PARTS_COLUMNS,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Measure the time and peak memory of the offline stages against the part's triangles, the
/// grasps and the catalogue's parts, and the planner's latency against the graph's size.
#[derive(Parser)]
#[command(version)]
struct Args {
    /// The axes to measure (comma separated): triangles, grasps, parts, planner.
    #[arg(
        long,
        default_value = "triangles,grasps,parts,planner",
        value_delimiter = ','
    )]
    axes: Vec<String>,
    /// The folder of the stage binaries.
    #[arg(long, default_value = "target/release")]
    bin: PathBuf,
    /// Where the CSVs, the figures and the summary go.
    #[arg(long, default_value = "docs/growth")]
    out: PathBuf,
    /// The work folder for the generated inputs and artifacts (kept); default a temporary folder,
    /// removed at the end.
    #[arg(long)]
    work: Option<PathBuf>,
    /// The cell file.
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// The part of the triangle and grasp axes (its mesh file, in mm).
    #[arg(long, default_value = "assets/objects/el.stl")]
    mesh: PathBuf,
    /// The part's name.
    #[arg(long, default_value = "el")]
    object: String,
    /// Triangle counts of the triangle axis (the mesh refined to the nearest m * m split).
    #[arg(
        long,
        default_value = "1000,5000,20000,100000,500000",
        value_delimiter = ','
    )]
    triangles: Vec<u64>,
    /// Grasp counts of the grasp axis (aimed at by the facet spacing).
    #[arg(
        long,
        default_value = "1000,3000,10000,20000,30000,50000",
        value_delimiter = ','
    )]
    grasps: Vec<u64>,
    /// Catalogue sizes of the parts axis.
    #[arg(long, default_value = "1,3,10,30", value_delimiter = ',')]
    parts: Vec<u64>,
    /// The catalogue's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The Python of the virtual environment with dask (`make python` or `make catalogue`).
    #[arg(long, default_value = ".venv/bin/python")]
    python: PathBuf,
    /// The folder of driver.py and local_cluster.py.
    #[arg(long, default_value = "pipeline/cluster")]
    cluster_scripts: PathBuf,
    /// Options of the catalogue's driver (as `make catalogue`'s CATALOGUE_ARGS), space separated.
    #[arg(long, default_value = "--quick", allow_hyphen_values = true)]
    driver_args: String,
    /// The graph database of the planner axis.
    #[arg(long, default_value = "data/regrasp.sqlite")]
    db: PathBuf,
    /// The k of the planner axis (0: every grasp).
    #[arg(long, default_value = "8,16,24,48,0", value_delimiter = ',')]
    ks: Vec<u32>,
    /// The support sets of the planner axis.
    #[arg(long, default_value = "plane,plane+pin+gripper", value_delimiter = ',')]
    supports: Vec<String>,
    /// Objects of the planner axis (default: every object of the database).
    #[arg(long, value_delimiter = ',')]
    objects: Vec<String>,
    /// Seeded random tasks per (object, support set, k).
    #[arg(long, default_value_t = 200)]
    tasks: usize,
    /// Worker threads of each stage (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// The address-space cap of a stage process, GiB: a larger input fails that stage (cut).
    #[arg(long, default_value_t = 8.0)]
    mem_cap_gib: f64,
    /// The time limit of a stage process, s (a catalogue gets this per part).
    #[arg(long, default_value_t = 900.0)]
    time_limit_s: f64,
    /// The TrueType font of the PNG figures (the SVGs need none).
    #[arg(long, default_value = DEFAULT_FONT)]
    font: PathBuf,
    /// Only redraw the figures and the summary from the CSVs in --out.
    #[arg(long)]
    plot_only: bool,
}

fn first_line(path: &str) -> String {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|s| s.lines().next().map(str::to_string))
        .unwrap_or_default()
}

/// The machine: cores, memory, load average now.
fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .map(|l| l.split_whitespace().nth(1).unwrap_or("0").to_string())
        })
        .and_then(|kib| kib.parse::<f64>().ok())
        .map_or("?".into(), |kib| format!("{:.1} GiB", kib / 1048576.0));
    format!(
        "{cores} cores, {mem} memory, load average {}",
        first_line("/proc/loadavg")
    )
}

fn utc_now() -> String {
    std::process::Command::new("date")
        .args(["-u", "+%Y-%m-%d %H:%M:%S UTC"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    regrasp_report::render::write_atomic(path, text.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))
}

fn run(args: &Args) -> anyhow::Result<bool> {
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create", args.out.display()))?;
    let png = load_font(&args.font).is_ok();
    if !png {
        eprintln!(
            "growth: no font at {}: SVG figures only",
            args.font.display()
        );
    }
    if args.plot_only {
        for f in write_report(&args.out, png)? {
            println!("growth: wrote {}", f.display());
        }
        return Ok(true);
    }
    for a in &args.axes {
        if !["triangles", "grasps", "parts", "planner"].contains(&a.as_str()) {
            bail!("--axes: unknown axis `{a}` (triangles, grasps, parts, planner)");
        }
    }
    let sets = args
        .supports
        .iter()
        .map(|s| support_set(s).with_context(|| format!("--supports: unknown support set `{s}`")))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let tmp;
    let work = match &args.work {
        Some(w) => {
            std::fs::create_dir_all(w)
                .with_context(|| format!("{}: cannot create", w.display()))?;
            w.clone()
        }
        None => {
            tmp = tempfile::Builder::new()
                .prefix("growth-")
                .tempdir()
                .context("cannot create a temporary work folder")?;
            tmp.path().to_path_buf()
        }
    };
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let cfg = Config {
        bin: abs(&args.bin),
        work: work.clone(),
        cell: abs(&args.cell),
        mesh: abs(&args.mesh),
        unit: Unit::Millimetre,
        object: args.object.clone(),
        threads: args.threads,
        cap_gib: args.mem_cap_gib,
        limit_s: args.time_limit_s,
    };
    let mut all_ok = true;
    let command: Vec<String> = std::env::args().collect();
    let mut info = String::new();
    for axis in &args.axes {
        let start = format!("{} — {}", utc_now(), machine());
        match axis.as_str() {
            "triangles" | "grasps" => {
                let (rows, failed) = if axis == "triangles" {
                    triangles_axis(&cfg, &args.triangles)?
                } else {
                    grasps_axis(&cfg, &args.grasps)?
                };
                all_ok &= !failed;
                write(&args.out.join(format!("{axis}.csv")), &stage_csv(&rows))?;
            }
            "parts" => {
                let pc = PartsConfig {
                    python: abs(&args.python),
                    scripts: abs(&args.cluster_scripts),
                    seed: args.seed,
                    workers: 2,
                    driver_args: args
                        .driver_args
                        .split_whitespace()
                        .map(String::from)
                        .collect(),
                };
                let (rows, failed) = parts_axis(&cfg, &pc, &args.parts)?;
                all_ok &= !failed;
                write(&args.out.join("parts.csv"), &to_csv(&PARTS_COLUMNS, &rows))?;
            }
            _ => {
                let rows = planner_axis(
                    &args.db,
                    &args.cell,
                    &args.objects,
                    &sets,
                    &args.ks,
                    args.tasks,
                )?;
                write(
                    &args.out.join("planner.csv"),
                    &to_csv(&PLANNER_COLUMNS, &rows),
                )?;
            }
        }
        info.push_str(&format!(
            "{axis}: started {start}\n{axis}: ended   {} — {}\n",
            utc_now(),
            machine()
        ));
    }
    // run.txt keeps the lines of axes measured before (a run of one axis replaces its lines).
    let run_txt = args.out.join("run.txt");
    let old = std::fs::read_to_string(&run_txt).unwrap_or_default();
    let mut kept: Vec<String> = old
        .lines()
        .filter(|l| {
            !args.axes.iter().any(|a| l.starts_with(&format!("{a}: "))) && !l.starts_with("command")
        })
        .map(String::from)
        .collect();
    kept.extend(info.lines().map(String::from));
    kept.push(format!("command (last run): {}", command.join(" ")));
    write(&run_txt, &(kept.join("\n") + "\n"))?;
    for f in write_report(&args.out, png)? {
        println!("growth: wrote {}", f.display());
    }
    Ok(all_ok)
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("growth: a stage failed (see above); the CSVs record it");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("growth: error: {e:#}");
            ExitCode::from(1)
        }
    }
}
