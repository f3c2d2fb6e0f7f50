//! The offline pipeline of the regrasp planner: one module per stage, each a pure function from
//! input rows to output rows; the binaries in `src/bin/` only parse arguments, call a stage and map
//! its result to an exit code.

pub mod artifacts;
pub mod assets;
pub mod clusters;
pub mod experiment;
pub mod graph;
pub mod grasps;
pub mod mesh;
pub mod params;
pub mod render;
pub mod placements;
pub mod reach;
pub mod stage;
