//! Growth curves (issue 20): the time and peak memory of each offline stage against the part's
//! triangles, the grasps and the parts of a catalogue, and the online planner's latency against
//! the graph's size. `make growth` runs the `growth` binary, which generates its inputs into a
//! temporary folder, runs the stage binaries on them as child processes and measures them
//! ([`measure`]), writes a CSV per axis under `docs/growth/` ([`csv`], [`run`], [`planner`]),
//! and draws the log-log figures with the project's figure code and fits the slopes
//! ([`report`], [`fit`]). `docs/growth.md` describes the measurement and its results.

pub mod csv;
pub mod fit;
pub mod measure;
pub mod planner;
pub mod refine;
pub mod report;
pub mod run;
pub mod stages;
