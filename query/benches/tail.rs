//! The planner's tail with every grasp (k = 0, the densest graphs: ~2,000 nodes with thousands
//! of grasps each): seeded random tasks per object and support set, search and validation with
//! the lazy pick checks, without transits (the transits are the planner bench's; they do not
//! depend on k). Prints median, p99 and max per object and support set, pooled over the objects,
//! and the pick checks per query. Target (issue 20): p99 < 10 ms and max < 30 ms.
//!
//! Run: `cargo bench -p regrasp-query --bench tail` (part of `make bench`). Skips with a message
//! when `data/regrasp.sqlite` is absent. Environment: `REGRASP_BENCH_DB`, `REGRASP_BENCH_TASKS`
//! (default 300 per object and support set), `REGRASP_BENCH_OBJECTS` (comma-separated),
//! `RAYON_NUM_THREADS` (the threads a settling batch of pick checks is shared over; default
//! every core).

mod common;

use common::{env_or, quantile};
use regrasp_query::ids::GraspSet;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::PlanRequest;
use regrasp_query::support::SupportSet;
use std::time::Instant;

fn main() {
    let Some((planner, db)) = common::open_planner("tail") else {
        return;
    };
    let mut planner = planner.without_transits();
    let n: usize = env_or("REGRASP_BENCH_TASKS", 300);
    let objects = common::bench_objects(&mut planner);
    println!(
        "tail bench: {n} seeded random tasks per object and support set, k = 0, no transits, {} threads, {}",
        rayon::current_num_threads(),
        db.display()
    );
    println!(
        "{:<10} {:<22} {:>10} {:>10} {:>10} {:>10}",
        "object", "supports", "median us", "p99 us", "max us", "checks/q"
    );
    let mut pooled: Vec<f64> = Vec::new();
    for name in &objects {
        for set in SupportSet::PAPER {
            let object = match planner.db().graph(name, set, GraspSet::All) {
                Ok(loaded) => loaded.object,
                Err(e) => {
                    println!("{name:<10} {:<22} skipped: {e}", set.name());
                    continue;
                }
            };
            let tasks = random_tasks(&planner.cell().grid, &object, n, 1);
            let (mut lat, mut checks) = (Vec::with_capacity(tasks.len()), 0u64);
            for task in &tasks {
                let req = PlanRequest {
                    object: name.clone(),
                    supports: set,
                    k: 0,
                    start: task.start,
                    goal: task.goal,
                };
                let t = Instant::now();
                let plan = planner.plan(&req).expect("random tasks are valid requests");
                lat.push(t.elapsed().as_secs_f64() * 1e6);
                checks += u64::from(plan.timing.lazy_checks);
            }
            pooled.extend(&lat);
            lat.sort_by(f64::total_cmp);
            println!(
                "{name:<10} {:<22} {:>10.1} {:>10.1} {:>10.1} {:>10.1}",
                set.name(),
                quantile(&lat, 0.5),
                quantile(&lat, 0.99),
                quantile(&lat, 1.0),
                checks as f64 / tasks.len().max(1) as f64
            );
        }
    }
    pooled.sort_by(f64::total_cmp);
    println!(
        "pooled: {} queries  median {:.1} us  p99 {:.1} us  max {:.1} us",
        pooled.len(),
        quantile(&pooled, 0.5),
        quantile(&pooled, 0.99),
        quantile(&pooled, 1.0)
    );
}
