//! Axis (d): the online planner's latency against the graph's size. For each object of a graph
//! database, support set and k, the graph is loaded once (its load time recorded apart), then
//! seeded random tasks (the paper's kind, `random_tasks`, seed 1) are planned with the cell's
//! pick checks and transits, as `query random` and the planner bench do; latency is the wall
//! time of `Planner::plan` with the graph cached. Nodes and edges are the database's own count
//! (`graph_complexity`).

use super::csv::num;
use anyhow::Context;
use regrasp_query::ids::GraspSet;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::support::SupportSet;
use std::path::Path;
use std::time::Instant;

/// The columns of `planner.csv`: one row per (object, support set, k).
pub const PLANNER_COLUMNS: [&str; 12] = [
    "object",
    "supports",
    "k",
    "nodes",
    "edges",
    "tasks",
    "found",
    "load_ms",
    "median_us",
    "p99_us",
    "max_us",
    "mean_us",
];

/// The `q` quantile of sorted values (nearest rank; NaN when empty).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The support set of a name such as `plane+pin+gripper`.
pub fn support_set(name: &str) -> Option<SupportSet> {
    SupportSet::PAPER.into_iter().find(|s| s.name() == name)
}

/// Plans `tasks` tasks for every object of `db` (or `objects`), support set and k; the rows of
/// `planner.csv`.
pub fn planner_axis(
    db: &Path,
    cell: &Path,
    objects: &[String],
    sets: &[SupportSet],
    ks: &[u32],
    tasks: usize,
) -> anyhow::Result<Vec<Vec<String>>> {
    let mut planner = Planner::open(db, cell)
        .with_context(|| format!("{}: cannot open for the planner axis", db.display()))?;
    let sql = rusqlite::Connection::open_with_flags(db, rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY)
        .with_context(|| format!("{}: cannot open", db.display()))?;
    let names: Vec<String> = if objects.is_empty() {
        planner
            .db()
            .object_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        objects.to_vec()
    };
    let mut rows = Vec::new();
    for name in &names {
        for set in sets {
            for &k in ks {
                let (nodes, edges): (i64, i64) = sql
                    .query_row(
                        "SELECT nodes, edges FROM graph_complexity WHERE object = ?1 AND support_set = ?2 AND k = ?3",
                        rusqlite::params![name, set.name(), k],
                        |r| Ok((r.get(0)?, r.get(1)?)),
                    )
                    .with_context(|| {
                        format!("{}: no graph_complexity row of {name}, {}, k = {k}", db.display(), set.name())
                    })?;
                let t = Instant::now();
                let loaded = planner
                    .db()
                    .graph(name, *set, GraspSet::from_k(k))
                    .with_context(|| {
                        format!("loading the graph of {name}, {}, k = {k}", set.name())
                    })?;
                let load_ms = t.elapsed().as_secs_f64() * 1e3;
                let list = random_tasks(&planner.cell().grid, &loaded.object, tasks, 1);
                let mut lat = Vec::with_capacity(list.len());
                let mut found = 0usize;
                for task in &list {
                    let req = PlanRequest {
                        object: name.clone(),
                        supports: *set,
                        k,
                        start: task.start,
                        goal: task.goal,
                    };
                    let t = Instant::now();
                    let plan = planner.plan(&req).with_context(|| {
                        format!("planning a random task of {name}, {}, k = {k}", set.name())
                    })?;
                    lat.push(t.elapsed().as_secs_f64() * 1e6);
                    found += plan.found as usize;
                }
                let mean = lat.iter().sum::<f64>() / lat.len().max(1) as f64;
                lat.sort_by(f64::total_cmp);
                eprintln!(
                    "growth: planner {name} {} k = {k}: {nodes} nodes {edges} edges, median {:.0} us, p99 {:.0} us, max {:.0} us",
                    set.name(),
                    quantile(&lat, 0.5),
                    quantile(&lat, 0.99),
                    quantile(&lat, 1.0)
                );
                rows.push(vec![
                    name.clone(),
                    set.name(),
                    k.to_string(),
                    nodes.to_string(),
                    edges.to_string(),
                    lat.len().to_string(),
                    found.to_string(),
                    num(load_ms, 2),
                    num(quantile(&lat, 0.5), 1),
                    num(quantile(&lat, 0.99), 1),
                    num(quantile(&lat, 1.0), 1),
                    num(mean, 1),
                ]);
            }
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 50.0);
        assert_eq!(quantile(&v, 0.99), 99.0);
        assert_eq!(quantile(&v, 1.0), 100.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&[7.0], 0.99), 7.0);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn support_sets_by_name() {
        assert_eq!(
            support_set("plane+pin+gripper").unwrap().name(),
            "plane+pin+gripper"
        );
        assert_eq!(support_set("plane").unwrap().name(), "plane");
        assert!(support_set("pin").is_none());
    }
}
