//! What every stage binary shares: the driver ([`Config`]: configuration -> checked inputs ->
//! the stage's `run` -> artifacts with provenance), loading the manifest's objects with their
//! validated meshes, running a stage over them so that one object's failure is reported while the
//! others go on, and the per-object summary line.

mod cli;
mod driver;
mod objects;
pub mod timings;

pub use cli::{
    error_text, exit_code, parse_param, parse_threads, study_exit_code, upstream, usage,
    CellStageArgs, CommonArgs, UsageError, MAX_THREADS,
};

pub use driver::{CellInput, Config, Input, NoParams, ObjectRun};

pub use objects::{
    check_cell, check_mesh, check_upstream, load_object, mesh_sha256, stage_of, LoadedObject,
};

use std::path::PathBuf;
use std::time::Instant;

/// Removes the temporary files that interrupted writes of `outputs` left in their folders (see
/// [`crate::artifacts::remove_stale_temps`]), saying so on stderr. Every stage calls it for its
/// own outputs before writing them.
pub fn clean_stale_temps(
    stage: &str,
    outputs: &[PathBuf],
) -> Result<(), crate::artifacts::ArtifactError> {
    for f in crate::artifacts::remove_stale_temps(outputs)? {
        eprintln!(
            "{stage}: removed {}, left by an interrupted write",
            f.display()
        );
    }
    Ok(())
}

/// The outcome of a stage over several objects: how many succeeded and failed.
#[derive(Debug, Default)]
pub struct RunReport {
    /// Objects done.
    pub ok: usize,
    /// Objects that failed (their error was printed).
    pub failed: usize,
}

impl RunReport {
    /// The process exit code: 0 when every object succeeded, 1 when any failed.
    pub fn exit_code(&self) -> i32 {
        if self.failed == 0 {
            0
        } else {
            1
        }
    }
}

/// Runs `work` on each item in order, printing `stage: name: error` for a failure and going on.
/// `work` returns the summary line printed after the object's name and its time.
pub fn run_each<T, E: std::fmt::Display>(
    stage: &str,
    items: &[T],
    name: impl Fn(&T) -> String,
    mut work: impl FnMut(&T) -> Result<String, E>,
) -> RunReport {
    let mut report = RunReport::default();
    for item in items {
        let started = Instant::now();
        match work(item) {
            Ok(summary) => {
                report.ok += 1;
                crate::outln!(
                    "{stage}: {:<8} {summary} ({:.2} s)",
                    name(item),
                    started.elapsed().as_secs_f64()
                );
            }
            Err(e) => {
                report.failed += 1;
                eprintln!("{stage}: {}: error: {e:#}", name(item));
            }
        }
    }
    report
}
