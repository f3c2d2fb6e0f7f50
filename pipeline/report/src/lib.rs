//! The presentation of the regrasp planner's offline results, apart from the stages: the paper's
//! study and its ablations (`experiment`: trials, statistics, the report and its figures) and the
//! headless pictures (`render`). It reads what the stages of `regrasp-pipeline` write and rebuilds
//! their composition in memory for the ablations; the stages never depend on it, so they build no
//! PNG encoder and no plotting library.

// The errors name everything a user needs to fix the input (`ExperimentError` wraps the
// manifest's 128-byte `ManifestError`); each is returned at most once per run, on the way to an
// exit code, so boxing them would lengthen every error site for no measurable gain.
#![allow(clippy::result_large_err)]

// The pipeline's modules under their own names, so that this crate's code says
// `crate::artifacts::results` for the trials' schema as the stages do.
use regrasp_pipeline::{
    artifacts, assets, clusters, graph, grasps, mesh, placements, reach, stage,
};

pub mod cli;
pub mod experiment;
pub mod growth;
pub mod render;
