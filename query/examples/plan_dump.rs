//! Plans seeded random tasks and writes each plan as one JSON line (timing left out), so two
//! builds of the planner can be compared plan by plan; with `--timing`, each line is the task's
//! latency and `Timing` instead.
//!
//! Run: `cargo run --release -p regrasp-query --example plan_dump -- DB OBJECTS SUPPORTS K N SEED
//! [--timing] [--no-transits]`, e.g. `... data/regrasp.sqlite el,bar plane+gripper,plane+pin 0 100 1`.

use regrasp_query::ids::GraspSet;
use regrasp_query::plan::Timing;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::support::SupportSet;
use std::path::Path;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    assert!(
        a.len() >= 6,
        "usage: DB OBJECTS SUPPORTS K N SEED [--timing]"
    );
    let flag = |f: &str| a[6..].iter().any(|s| s == f);
    let timing = flag("--timing");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cell = root.join("assets/cells/default.toml");
    let mut planner = Planner::open(Path::new(&a[0]), &cell).expect("planner");
    if flag("--no-transits") {
        planner = planner.without_transits();
    }
    let k: u32 = a[3].parse().expect("k");
    let n: usize = a[4].parse().expect("n");
    let seed: u64 = a[5].parse().expect("seed");
    for object in a[1].split(',') {
        for set in a[2].split(',') {
            let supports = SupportSet::from_name(set).expect("support set");
            let t = Instant::now();
            let loaded = planner
                .db()
                .graph(object, supports, GraspSet::from_k(k))
                .expect("graph");
            let load_ms = t.elapsed().as_secs_f64() * 1e3;
            if timing {
                println!(
                    "{{\"object\":\"{object}\",\"supports\":\"{set}\",\"load_ms\":{load_ms}}}"
                );
            }
            let tasks = random_tasks(&planner.cell().grid, &loaded.object, n, seed);
            for (i, task) in tasks.iter().enumerate() {
                let req = PlanRequest {
                    object: object.to_string(),
                    supports,
                    k,
                    start: task.start,
                    goal: task.goal,
                };
                let t = Instant::now();
                let mut plan = planner.plan(&req).expect("plan");
                let us = t.elapsed().as_secs_f64() * 1e6;
                if timing {
                    let tm = serde_json::to_string(&plan.timing).unwrap();
                    println!("{{\"object\":\"{object}\",\"supports\":\"{set}\",\"task\":{i},\"us\":{us},\"found\":{},\"regrasps\":{},\"timing\":{tm}}}",
                        plan.found, plan.regrasps.unwrap_or(0));
                } else {
                    plan.timing = Timing::default();
                    println!("{}", serde_json::to_string(&plan).unwrap());
                }
            }
        }
    }
}
