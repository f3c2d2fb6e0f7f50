//! What the benches share: settings from the environment and quantiles of sorted timings.

#![allow(dead_code)]

/// The environment variable `name` parsed, or `default` when it is unset or not a `T`.
pub fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The `f` quantile (0 to 1, nearest rank) of `sorted`; NaN when it is empty.
pub fn quantile(sorted: &[f64], f: f64) -> f64 {
    sorted
        .get(((sorted.len() as f64 - 1.0) * f).round() as usize)
        .copied()
        .unwrap_or(f64::NAN)
}

/// The planner over the bench database (`REGRASP_BENCH_DB`, default `data/regrasp.sqlite`) and
/// the reference cell, with the database's path; `None`, after saying why, when the database is
/// absent or does not open (the bench `bench` is then skipped).
pub fn open_planner(bench: &str) -> Option<(regrasp_query::planner::Planner, std::path::PathBuf)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let db: std::path::PathBuf = std::env::var("REGRASP_BENCH_DB")
        .map(Into::into)
        .unwrap_or_else(|_| root.join("data/regrasp.sqlite"));
    if !db.is_file() {
        println!(
            "{bench} bench: skipped, {} is absent (run `make graph`)",
            db.display()
        );
        return None;
    }
    match regrasp_query::planner::Planner::open(&db, &root.join("assets/cells/default.toml")) {
        Ok(p) => Some((p, db)),
        Err(e) => {
            println!("{bench} bench: skipped, {e}");
            None
        }
    }
}

/// The objects to bench: `REGRASP_BENCH_OBJECTS` (comma-separated), else every object of the
/// database.
pub fn bench_objects(planner: &mut regrasp_query::planner::Planner) -> Vec<String> {
    match std::env::var("REGRASP_BENCH_OBJECTS") {
        Ok(v) => v.split(',').map(|s| s.trim().to_string()).collect(),
        Err(_) => planner
            .db()
            .object_names()
            .iter()
            .map(|s| s.to_string())
            .collect(),
    }
}
