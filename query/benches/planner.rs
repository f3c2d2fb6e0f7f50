//! Plans 2,000 seeded random tasks (the paper's kind) per object and support set at k = 24 on
//! `data/regrasp.sqlite` and prints latency (median, p99, max), success rate, the lazy work, and
//! the transit planning of each found plan (`Timing::transit_us`: its transits' checks, vias and
//! sampled paths, including transits that failed and made the search go on).
//!
//! Run: `cargo bench -p regrasp-query --bench planner`. Skips with a message when the database
//! is absent (`make graph` writes it). Environment: `REGRASP_BENCH_DB` (another database),
//! `REGRASP_BENCH_TASKS` (default 2000),
//! `REGRASP_BENCH_OBJECTS` (comma-separated names; default every object), `REGRASP_BENCH_K`
//! (default 24). Targets with transits: query median < 5 ms, p99 < 50 ms with a warm cache;
//! transits of a found plan median < 1 ms.

mod common;

use common::{env_or, quantile};
use regrasp_query::ids::GraspSet;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::PlanRequest;
use regrasp_query::support::SupportSet;
use std::time::Instant;

fn main() {
    let Some((mut planner, db)) = common::open_planner("planner") else {
        return;
    };
    let n: usize = env_or("REGRASP_BENCH_TASKS", 2_000);
    let k: u32 = env_or("REGRASP_BENCH_K", 24);
    let objects = common::bench_objects(&mut planner);
    println!(
        "planner bench: {n} seeded random tasks per object and support set, k = {k}, {}",
        db.display()
    );
    println!(
        "{:<10} {:<22} {:>9} {:>9} {:>10} {:>10} {:>10} {:>12} {:>9} {:>9} {:>9} {:>10} {:>10}",
        "object",
        "supports",
        "load ms",
        "success",
        "median us",
        "p99 us",
        "max us",
        "found med us",
        "regrasps",
        "lazy/q",
        "searches",
        "trans med",
        "trans p99"
    );
    let mut pooled_transit: Vec<f64> = Vec::new();
    let mut all: Vec<(SupportSet, Vec<f64>)> =
        SupportSet::PAPER.iter().map(|s| (*s, Vec::new())).collect();
    for name in &objects {
        for (set, pooled) in all.iter_mut() {
            let t = Instant::now();
            let loaded = match planner.db().graph(name, *set, GraspSet::from_k(k)) {
                Ok(l) => l,
                Err(e) => {
                    println!("{name:<10} {:<22} skipped: {e}", set.name());
                    continue;
                }
            };
            let load_ms = t.elapsed().as_secs_f64() * 1e3;
            let tasks = random_tasks(&planner.cell().grid, &loaded.object, n, 1);
            let (mut found, mut regrasps, mut lazy, mut searches) = (0usize, 0u64, 0u64, 0u64);
            let mut lat = Vec::with_capacity(tasks.len());
            let mut found_lat = Vec::new();
            let mut transit = Vec::new();
            for task in &tasks {
                let req = PlanRequest {
                    object: name.clone(),
                    supports: *set,
                    k,
                    start: task.start,
                    goal: task.goal,
                };
                let t = Instant::now();
                let plan = planner.plan(&req).expect("random tasks are valid requests");
                lat.push(t.elapsed().as_secs_f64() * 1e6);
                lazy += plan.timing.lazy_checks as u64;
                searches += plan.timing.re_searches as u64 + 1;
                if plan.found {
                    found_lat.push(*lat.last().unwrap());
                    transit.push(plan.timing.transit_us);
                    found += 1;
                    regrasps += plan.regrasps.unwrap_or(0) as u64;
                }
            }
            pooled.extend(&lat);
            lat.sort_by(f64::total_cmp);
            found_lat.sort_by(f64::total_cmp);
            transit.sort_by(f64::total_cmp);
            pooled_transit.extend(&transit);
            let q = tasks.len().max(1) as f64;
            println!(
                "{name:<10} {:<22} {load_ms:>9.2} {:>8.1}% {:>10.1} {:>10.1} {:>10.1} {:>12.1} {:>9.2} {:>9.1} {:>9.2} {:>10.1} {:>10.1}",
                set.name(),
                100.0 * found as f64 / q,
                quantile(&lat, 0.5),
                quantile(&lat, 0.99),
                quantile(&lat, 1.0),
                quantile(&found_lat, 0.5),
                regrasps as f64 / found.max(1) as f64,
                lazy as f64 / q,
                searches as f64 / q,
                quantile(&transit, 0.5),
                quantile(&transit, 0.99)
            );
        }
    }
    println!("pooled over objects:");
    for (set, mut lat) in all {
        lat.sort_by(f64::total_cmp);
        println!(
            "  {:<22} {:>8} queries  median {:>8.1} us  p99 {:>8.1} us",
            set.name(),
            lat.len(),
            quantile(&lat, 0.5),
            quantile(&lat, 0.99)
        );
    }
    pooled_transit.sort_by(f64::total_cmp);
    println!(
        "  transits of {} found plans: median {:>8.1} us  p99 {:>8.1} us",
        pooled_transit.len(),
        quantile(&pooled_transit, 0.5),
        quantile(&pooled_transit, 0.99)
    );
}
