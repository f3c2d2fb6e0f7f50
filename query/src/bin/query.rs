//! `query`: plan regrasp tasks on `regrasp.sqlite` from the command line.
//!
//! - `query plan --db D --cell C --object el --supports plane,gripper --k 24 --start P,X,Y,YAW
//!   --goal P,X,Y,YAW`: one plan as JSON on stdout (exit 0 when found, 3 when not found).
//! - `query plan --db D --cell C --task FILE`: the same for a task file (`regrasp_query::task`:
//!   a measured start pose, free goal poses, a set of goals; `-` reads standard input).
//! - `query inspect --db D --object el`: placements per support, node degrees per support set
//!   and k.
//! - `query random --db D --cell C --object el --supports plane,pin --k 24 --n 1000 --seed 1`:
//!   seeded random tasks of the paper's kind; a JSON summary (success rate, regrasps histogram,
//!   failure reasons, latency median and p99).
//! - `query export --plan PLAN.json --cell C --out DIR [--name NAME]`: a found plan (the JSON of
//!   `query plan`; `-` reads standard input) as `NAME.csv` and `NAME.json` (the timed joint
//!   trajectory) and `NAME.mod` (an ABB RAPID module), written atomically; NAME defaults to
//!   `Regrasp_<object>`. Prints the paths and the duration.
//!
//! `--db` may also be a catalogue database (`catalogue.sqlite` of `make catalogue`): the object's
//! shard is opened through it, and a part that is not listed or whose build failed is an error
//! naming the catalogue and the part.
//!
//! Exit codes: 0 done (a plan found); 1 an error (unreadable or mismatched database or cell, an
//! unknown object, k or placement); 2 a usage error (bad option, support set or task pose text);
//! 3 no plan (the JSON says why; for `export`, the plan file holds a plan that was not found). A closed stdout (`query inspect ... | head -1`) ends the command
//! quietly with the code it would have had.

use clap::{Args, Parser, Subcommand};
use regrasp_query::ids::GraspSet;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, Planner, QueryError, TablePose};
use regrasp_query::store::{resolve, GraphDb, StoreError};
use regrasp_query::support::{Support, SupportSet};
use regrasp_query::task::{Task, TaskError, DEFAULT_K};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Exit code of a usage error (clap's, and bad support set or task pose text).
const USAGE: u8 = 2;
/// Exit code of `plan` when no plan was found.
const NO_PLAN: u8 = 3;

/// Writes a line to stdout. A reader that closed the pipe ends the command quietly with `$end`
/// (no panic); another write error is reported with exit code 1.
macro_rules! outln {
    ($end:expr; $($t:tt)*) => {{
        use std::io::Write;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($t)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                return Ok($end);
            }
            eprintln!("query: cannot write to stdout: {e}");
            return Ok(ExitCode::from(1));
        }
    }};
}

#[derive(Parser)]
#[command(
    name = "query",
    about = "Plan regrasp tasks on the regrasp graph database."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct Common {
    /// The graph database, or a catalogue database (the object's shard is opened).
    #[arg(long, default_value = "data/regrasp.sqlite")]
    db: PathBuf,
    /// The cell description (robot, gripper, table, station).
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// The object's name.
    #[arg(long)]
    object: String,
    /// The supports the station offers, e.g. "plane,gripper" (names: plane, pin, gripper).
    #[arg(long, default_value = "plane")]
    supports: String,
    /// The grasp set: `all` (or 0) for every grasp, else the number of clusters.
    #[arg(long, default_value_t = GraspSet::Clustered(DEFAULT_K))]
    k: GraspSet,
}

#[derive(Subcommand)]
enum Command {
    /// Plan one task, given by flags or as a task file; prints the plan as JSON.
    Plan {
        /// The graph database, or a catalogue database (the object's shard is opened).
        #[arg(long, default_value = "data/regrasp.sqlite")]
        db: PathBuf,
        /// The cell description (robot, gripper, table, station).
        #[arg(long, default_value = "assets/cells/default.toml")]
        cell: PathBuf,
        /// A task file (JSON: object, supports, k, start, goal, tolerance; see the README), or `-`
        /// for standard input. Replaces the task flags below.
        #[arg(long, conflicts_with_all = ["object", "supports", "k", "start", "goal"])]
        task: Option<PathBuf>,
        /// The object's name.
        #[arg(long, required_unless_present = "task")]
        object: Option<String>,
        /// The supports the station offers, e.g. "plane,gripper" (names: plane, pin, gripper).
        #[arg(long)]
        supports: Option<String>,
        /// The grasp set: `all` (or 0) for every grasp, else the number of clusters [default: 24].
        #[arg(long)]
        k: Option<GraspSet>,
        /// Start pose: PLACEMENT,X,Y,YAW (a plane placement id, metres, radians).
        #[arg(long, allow_hyphen_values = true, required_unless_present = "task")]
        start: Option<String>,
        /// Goal pose: PLACEMENT,X,Y,YAW.
        #[arg(long, allow_hyphen_values = true, required_unless_present = "task")]
        goal: Option<String>,
        /// Indent the JSON.
        #[arg(long)]
        pretty: bool,
    },
    /// Placements per support and node degrees per support set and k.
    Inspect {
        /// The graph database, or a catalogue database (the object's shard is opened).
        #[arg(long, default_value = "data/regrasp.sqlite")]
        db: PathBuf,
        /// The object's name.
        #[arg(long)]
        object: String,
    },
    /// Export a found plan for the controller: a timed joint trajectory (CSV and JSON) and an ABB
    /// RAPID module. The transits are the plan's collision-checked ones (a plan from an older
    /// planner, without them, gets unchecked straight joint moves, and the files say so).
    Export {
        /// The plan, as `query plan` prints it, or `-` for standard input.
        #[arg(long)]
        plan: PathBuf,
        /// The cell description the plan was made in.
        #[arg(long, default_value = "assets/cells/default.toml")]
        cell: PathBuf,
        /// The folder to write NAME.csv, NAME.json and NAME.mod into (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// The files' and the RAPID module's name (a RAPID identifier) [default: Regrasp_<object>].
        #[arg(long)]
        name: Option<String>,
    },
    /// Run SQL on the database, with the lower layer's pairs expanded: a temporary table `reach
    /// (object_id, node_id, grasp_id, branch)` and the views `edges` and `edge_grasps` over it
    /// (the file packs the pairs, which plain SQL cannot read). Prints the rows tab-separated,
    /// with a header line.
    Sql {
        /// The graph database.
        #[arg(long, default_value = "data/regrasp.sqlite")]
        db: PathBuf,
        /// Expand the pairs of these objects only (comma-separated names). Without it, every
        /// object's pairs are expanded when the statement names `reach`, `edges` or
        /// `edge_grasps` (a few seconds per object), and none otherwise.
        #[arg(long)]
        objects: Option<String>,
        /// The SQL statement.
        sql: String,
    },
    /// Plan seeded random tasks and summarise.
    Random {
        #[command(flatten)]
        common: Common,
        /// Number of tasks.
        #[arg(long, default_value_t = 1000)]
        n: usize,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

fn supports(text: &str) -> Result<SupportSet, QueryError> {
    SupportSet::from_name(text).ok_or_else(|| QueryError::BadSupports(text.to_string()))
}

fn main() -> ExitCode {
    let command = Cli::parse().command;
    if let Command::Export {
        plan,
        cell,
        out,
        name,
    } = &command
    {
        return export(plan, cell, out, name.as_deref());
    }
    match run(command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("query: {e}");
            let usage = matches!(
                e,
                QueryError::BadSupports(_)
                    | QueryError::BadTablePose { .. }
                    | QueryError::EmptySupports
                    | QueryError::BadTask(TaskError::Bad { .. })
            );
            ExitCode::from(if usage { USAGE } else { 1 })
        }
    }
}

fn run(command: Command) -> Result<ExitCode, QueryError> {
    match command {
        Command::Plan {
            db,
            cell,
            task,
            object,
            supports: set,
            k,
            start,
            goal,
            pretty,
        } => {
            let mut planner;
            let plan = match task {
                Some(path) => {
                    let task = read_task(&path)?;
                    planner = Planner::open(&resolve(&db, &task.object)?, &cell)?;
                    planner.plan_task(&task)?
                }
                None => {
                    let request = PlanRequest {
                        object: object.unwrap_or_default(),
                        supports: supports(set.as_deref().unwrap_or("plane"))?,
                        k: k.map_or(DEFAULT_K, GraspSet::k),
                        start: TablePose::parse(&start.unwrap_or_default())?,
                        goal: TablePose::parse(&goal.unwrap_or_default())?,
                    };
                    planner = Planner::open(&resolve(&db, &request.object)?, &cell)?;
                    planner.plan(&request)?
                }
            };
            let code = if plan.found {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(NO_PLAN)
            };
            outln!(code; "{}", if pretty { plan.to_json_pretty() } else { plan.to_json() });
            Ok(code)
        }
        Command::Inspect { db, object } => inspect(&db, &object),
        Command::Sql { db, objects, sql } => run_sql(&db, objects.as_deref(), &sql),
        Command::Random { common, n, seed } => random(&common, n, seed),
        Command::Export { .. } => unreachable!("handled in main"),
    }
}

/// `query export`: exit 0 written, 1 an error (unreadable plan or cell, a step outside the joint
/// limits, a plan of another cell, a write failure), 2 a bad name, 3 a plan that was not found.
fn export(
    plan: &std::path::Path,
    cell: &std::path::Path,
    out: &std::path::Path,
    name: Option<&str>,
) -> ExitCode {
    use regrasp_query::export::{self, ExportError};
    let result = (|| -> Result<(Vec<PathBuf>, f64, &'static str), Box<dyn std::error::Error>> {
        let text = if plan.as_os_str() == "-" {
            let mut t = String::new();
            std::io::Read::read_to_string(&mut std::io::stdin(), &mut t)
                .map_err(|e| format!("-: cannot read standard input: {e}"))?;
            t
        } else {
            std::fs::read_to_string(plan)
                .map_err(|e| format!("{}: cannot read: {e}", plan.display()))?
        };
        let parsed =
            export::plan_from_json(&text).map_err(|e| format!("{}: {e}", plan.display()))?;
        let cell = regrasp_query::cell::Cell::from_file(cell)?;
        let name = name.map_or_else(
            || export::rapid::default_name(&parsed.object),
            str::to_string,
        );
        let paths = export::write_files(&parsed, &cell, out, &name)?;
        let t = export::trajectory(&parsed, &cell)?;
        Ok((paths, t.duration(), t.transit_sentence()))
    })();
    match result {
        Ok((paths, duration, transits)) => {
            for p in &paths {
                // A closed stdout is not an error: the files are written.
                let _ = std::io::Write::write_fmt(
                    &mut std::io::stdout().lock(),
                    format_args!("{}\n", p.display()),
                );
            }
            eprintln!(
                "query: exported {} files, {duration:.3} s of motion; {transits}",
                paths.len()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("query: {e}");
            let code = match e.downcast_ref::<ExportError>() {
                Some(ExportError::NotFound { .. }) => NO_PLAN,
                Some(ExportError::BadName { .. }) => USAGE,
                _ => 1,
            };
            ExitCode::from(code)
        }
    }
}

/// A task file, or standard input for `-`.
fn read_task(path: &std::path::Path) -> Result<Task, QueryError> {
    if path.as_os_str() != "-" {
        return Ok(Task::from_file(path)?);
    }
    let mut text = String::new();
    std::io::Read::read_to_string(&mut std::io::stdin(), &mut text).map_err(|e| {
        TaskError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        }
    })?;
    Ok(Task::from_json(&text)?)
}

fn run_sql(
    path: &std::path::Path,
    objects: Option<&str>,
    text: &str,
) -> Result<ExitCode, QueryError> {
    let db = GraphDb::open(path)?;
    let conn = db.connection();
    let lower = text.to_ascii_lowercase();
    let pairs = lower
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|w| matches!(w, "reach" | "edges" | "edge_grasps"));
    match objects {
        Some(o) => {
            let names: Vec<&str> = o.split(',').map(str::trim).collect();
            regrasp_query::store::sql::expand_reach(conn, path, &names)?;
        }
        None if pairs => {
            regrasp_query::store::sql::expand_reach(conn, path, &[])?;
        }
        None => {}
    }
    let sql_err = |source| StoreError::Sql {
        path: path.to_path_buf(),
        source,
    };
    let mut st = conn.prepare(text).map_err(sql_err)?;
    let header = st.column_names().collect::<Vec<_>>().join("\t");
    outln!(ExitCode::SUCCESS; "{header}");
    let columns = st.column_count();
    let mut rows = st.query([]).map_err(sql_err)?;
    while let Some(r) = rows.next().map_err(sql_err)? {
        let mut line = Vec::with_capacity(columns);
        for i in 0..columns {
            use rusqlite::types::ValueRef;
            line.push(match r.get_ref(i).map_err(sql_err)? {
                ValueRef::Null => "NULL".to_string(),
                ValueRef::Integer(v) => v.to_string(),
                ValueRef::Real(v) => v.to_string(),
                ValueRef::Text(t) => String::from_utf8_lossy(t).into_owned(),
                ValueRef::Blob(b) => format!("<{} bytes>", b.len()),
            });
        }
        outln!(ExitCode::SUCCESS; "{}", line.join("\t"));
    }
    Ok(ExitCode::SUCCESS)
}

fn inspect(path: &std::path::Path, name: &str) -> Result<ExitCode, QueryError> {
    let mut db = GraphDb::open_part(path, name)?;
    let object = db.object(name)?;
    outln!(ExitCode::SUCCESS; "object {name}: {} grasps, {} placements, k in {:?}", object.grasps.len(), object.placements.len(), object.ks);
    for s in Support::ALL {
        let ids: Vec<usize> = (0..object.placements.len())
            .filter(|&i| object.placements[i].support == s)
            .collect();
        outln!(ExitCode::SUCCESS; "  {:<8} {:>4} placements {}", s.name(), ids.len(), ranges(&ids));
    }
    outln!(ExitCode::SUCCESS; "{:<22} {:>4} {:>6} {:>7} {:>9} {:>6} {:>6} {:>8}", "support set", "k", "nodes", "edges", "isolated", "min", "median", "max deg");
    for set in SupportSet::PAPER {
        for &k in &object.ks {
            let (nodes, edges): (i64, i64) = db
                .connection()
                .query_row(
                    "SELECT nodes, edges FROM graph_counts WHERE object_id = ?1 AND support_set = ?2 AND k = ?3",
                    rusqlite::params![object.id, set.name(), k],
                    |r| Ok((r.get(0)?, r.get(1)?)),
                )
                .map_err(|source| StoreError::Sql { path: path.to_path_buf(), source })?;
            let grasps = GraspSet::from_k(k);
            if grasps.is_all() {
                // Before clustering the graph is large: counts only.
                outln!(ExitCode::SUCCESS; "{:<22} {:>4} {:>6} {:>7} {:>9} {:>6} {:>6} {:>8}", set.name(), k, nodes, edges, "-", "-", "-", "-");
                continue;
            }
            let graph = db.graph(name, set, grasps)?.graph;
            let mut d: Vec<usize> = (0..graph.nodes.len() as u32)
                .map(|n| graph.neighbours(n).len())
                .collect();
            d.sort_unstable();
            let at = |f: f64| {
                d.get(((d.len() as f64 - 1.0) * f).round() as usize)
                    .copied()
                    .unwrap_or(0)
            };
            let isolated = d.iter().filter(|&&x| x == 0).count();
            outln!(ExitCode::SUCCESS; "{:<22} {:>4} {:>6} {:>7} {:>9} {:>6} {:>6} {:>8}", set.name(), k, nodes, edges, isolated, at(0.0), at(0.5), at(1.0));
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Ascending ids as runs: "[0, 1, 2, 5]" becomes "[0-2, 5]".
fn ranges(ids: &[usize]) -> String {
    let mut runs: Vec<String> = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let mut j = i;
        while j + 1 < ids.len() && ids[j + 1] == ids[j] + 1 {
            j += 1;
        }
        runs.push(if j > i {
            format!("{}-{}", ids[i], ids[j])
        } else {
            ids[i].to_string()
        });
        i = j + 1;
    }
    format!("[{}]", runs.join(", "))
}

fn random(c: &Common, n: usize, seed: u64) -> Result<ExitCode, QueryError> {
    let set = supports(&c.supports)?;
    let mut planner = Planner::open(&resolve(&c.db, &c.object)?, &c.cell)?;
    let t = Instant::now();
    let object = planner.db().graph(&c.object, set, c.k)?.object;
    let load_us = t.elapsed().as_secs_f64() * 1e6;
    let tasks = random_tasks(&planner.cell().grid, &object, n, seed);
    let mut found = 0usize;
    let mut regrasps: BTreeMap<u32, usize> = BTreeMap::new();
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut latency = Vec::with_capacity(tasks.len());
    let mut lazy = 0u64;
    let mut transit_us = Vec::with_capacity(tasks.len());
    let (mut transit_failures, mut planned_transits, mut exec) = (0u64, 0u64, Vec::new());
    for task in &tasks {
        let request = PlanRequest {
            object: c.object.clone(),
            supports: set,
            k: c.k.k(),
            start: task.start,
            goal: task.goal,
        };
        let t = Instant::now();
        let plan = planner.plan(&request)?;
        latency.push(t.elapsed().as_secs_f64() * 1e6);
        lazy += plan.timing.lazy_checks as u64;
        transit_us.push(plan.timing.transit_us);
        transit_failures += plan.timing.transit_failures as u64;
        planned_transits += plan.timing.planned_transits as u64;
        exec.extend(plan.execution_time_s);
        match plan.regrasps {
            Some(r) if plan.found => {
                found += 1;
                *regrasps.entry(r).or_insert(0) += 1;
            }
            _ => {
                let code = serde_json::to_value(plan.reason_code).unwrap_or_default();
                *reasons
                    .entry(code.as_str().unwrap_or("unknown").to_string())
                    .or_insert(0) += 1;
            }
        }
    }
    let quantiles = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let q = |f: f64| {
            v.get(((v.len() as f64 - 1.0) * f).round() as usize)
                .copied()
                .unwrap_or(0.0)
        };
        serde_json::json!({ "median": q(0.5), "p99": q(0.99), "max": q(1.0) })
    };
    let summary = serde_json::json!({
        "object": c.object,
        "supports": set.name(),
        "k": c.k.k(),
        "tasks": tasks.len(),
        "seed": seed,
        "found": found,
        "success_rate": if tasks.is_empty() { 0.0 } else { found as f64 / tasks.len() as f64 },
        "regrasps": regrasps.iter().map(|(k, v)| (k.to_string(), *v)).collect::<BTreeMap<_, _>>(),
        "failures": reasons,
        "load_us": load_us,
        "latency_us": quantiles(&mut latency),
        "mean_lazy_checks": if tasks.is_empty() { 0.0 } else { lazy as f64 / tasks.len() as f64 },
        "transit_us": quantiles(&mut transit_us),
        "transit_failures": transit_failures,
        "planned_transits": planned_transits,
        "execution_time_s": quantiles(&mut exec),
    });
    outln!(ExitCode::SUCCESS; "{}", serde_json::to_string_pretty(&summary).unwrap_or_default());
    Ok(ExitCode::SUCCESS)
}
