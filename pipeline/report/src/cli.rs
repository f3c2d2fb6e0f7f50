//! The command-line flags the study binaries (`experiment`, `ablations`) share.

use std::path::PathBuf;

/// The study's shared flags: where it writes, how many trials, which objects, threads and k.
#[derive(clap::Args, Debug, Clone)]
pub struct StudyFlags {
    /// The output folder.
    #[arg(long, default_value = "data/results")]
    pub out: PathBuf,
    /// Trials per grid square (the paper and the main study: 10).
    #[arg(long, default_value_t = 10)]
    pub trials: u32,
    /// Only these objects (comma-separated; default every object of the input: the database
    /// for `experiment`, the manifest for `ablations`).
    #[arg(long, value_delimiter = ',')]
    pub objects: Option<Vec<String>>,
    /// Worker threads (0: one per core; at most 256). The results do not depend on it, only the
    /// times.
    #[arg(long, default_value_t = 0, value_parser = regrasp_pipeline::stage::parse_threads)]
    pub threads: usize,
    /// k of the support comparison (the paper: 24).
    #[arg(long, default_value_t = regrasp_query::task::DEFAULT_K)]
    pub k: u32,
}
