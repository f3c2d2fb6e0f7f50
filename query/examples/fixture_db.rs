//! Writes the query crate's test fixture database (one bar, 16 grasps, six plane placements and
//! one fixed-gripper placement, reach computed with the real pick checker; see
//! `tests/support/fixture.rs`) to the path given, for tests outside Rust (the Python package's).
//!
//! Run: `cargo run --release -p regrasp-query --example fixture_db -- OUT.sqlite`.

#[path = "../tests/support/fixture.rs"]
mod fixture;

fn main() -> std::process::ExitCode {
    let Some(out) = std::env::args_os().nth(1).map(std::path::PathBuf::from) else {
        eprintln!("usage: fixture_db OUT.sqlite");
        return std::process::ExitCode::from(2);
    };
    if out.exists() {
        if let Err(e) = std::fs::remove_file(&out) {
            eprintln!("fixture_db: cannot replace {}: {e}", out.display());
            return std::process::ExitCode::from(1);
        }
    }
    let f = fixture::build(&out, regrasp_query::store::schema::SCHEMA_VERSION);
    println!(
        "wrote {} ({} station nodes, {} reach rows)",
        f.path.display(),
        f.nodes,
        f.reach_rows
    );
    std::process::ExitCode::SUCCESS
}
