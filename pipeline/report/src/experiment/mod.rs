//! Stage 8, experiment: the paper's study (section IV; DESIGN.md stage 8).
//!
//! For every object, the four support sets of the paper ({plane}, {plane, pin}, {plane, gripper},
//! all three) at the default k (24, the paper's), and the k sweep of {plane, gripper} over every k
//! of the database (k = 0: before clustering), on the same seeded tasks ([`trials`]): every
//! square of the task grid, 10 trials per square, start and goal at the square's centre with
//! random plane placements and yaws. Success means the planner returned a validated plan; every
//! found plan is re-checked by the independent checker, `regrasp_query::check`.
//!
//! Outputs ([`write_outputs`]): `trials.parquet` (one row per trial, schema
//! `artifacts::results::TRIALS`), `report.md` with the paper's figures beside ours
//! ([`report`]), and the figures as SVG and PNG ([`plot`]). The offline build cost per support
//! (Table I) is measured by re-running the pipeline's library functions in process ([`build`]).

pub mod ablation;
pub mod build;
pub mod complexity;
pub mod plot;
pub mod report;
pub mod run;
pub mod stats;
mod study;
pub mod trials;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_fixture;

pub use study::{
    gripper_set, measure_builds, run_study, write_outputs, Options, Progress, Study, Written,
};

use std::path::PathBuf;

/// What stops the experiment (a trial without a plan is a result, not an error).
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The planner cannot open the database or the cell, or refused a request.
    #[error(transparent)]
    Query(#[from] regrasp_query::planner::QueryError),
    /// The plan checker cannot be set up.
    #[error(transparent)]
    Check(#[from] regrasp_query::check::CheckError),
    /// The thread pool cannot be built.
    #[error("thread pool: {0}")]
    Pool(#[from] rayon::ThreadPoolBuildError),
    /// An object named on the command line is not in the database.
    #[error("object `{name}` is not in the database (it has: {known})")]
    UnknownObject {
        /// The name given.
        name: String,
        /// The names in the database.
        known: String,
    },
    /// The default k is not in the database for an object.
    #[error("object `{object}`: k = {k} is not in the database (it has k = {available})")]
    MissingK {
        /// The object.
        object: String,
        /// The k asked for.
        k: u32,
        /// The k values present.
        available: String,
    },
    /// The object manifest cannot be read (the ablations).
    #[error(transparent)]
    Manifest(#[from] crate::assets::ManifestError),
    /// A mesh cannot be loaded (the ablations; the error names the file).
    #[error(transparent)]
    Mesh(#[from] crate::mesh::MeshError),
    /// The number of trials per square is zero.
    #[error("--trials must be at least 1")]
    NoTrials,
    /// A results artifact could not be written or read.
    #[error(transparent)]
    Artifact(#[from] crate::artifacts::ArtifactError),
    /// The database's views could not be read.
    #[error("{path}: {source}")]
    Sql {
        /// The database.
        path: PathBuf,
        /// The cause.
        source: rusqlite::Error,
    },
    /// A figure could not be written.
    #[error(transparent)]
    Plot(#[from] plot::PlotError),
    /// The report could not be written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}
