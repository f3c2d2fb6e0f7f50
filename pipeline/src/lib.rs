//! The offline pipeline of the regrasp planner: one module per stage, each a pure function from
//! input rows to output rows; the binaries in `src/bin/` only parse arguments, call a stage and map
//! its result to an exit code.

// The stages' errors name everything a user needs to fix the input (the file, the entry, the
// field, its value and what is allowed: `ManifestError::Field` is 128 bytes, and
// `ExperimentError` wraps it), and each is returned at most once per run, on the way to an exit
// code. Boxing them would make every error site and `matches!` longer for no measurable gain.
#![allow(clippy::result_large_err)]

/// `println!` for the stage binaries' reports: a closed stdout (`graph | head -c5`) is not an
/// error (the output is a report; the artifacts are the product), so a failed write is ignored
/// instead of panicking.
#[macro_export]
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($t)*);
    }};
}

/// `print!` with the same rule as [`outln!`].
#[macro_export]
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout().lock(), $($t)*);
    }};
}

pub mod artifacts;
pub mod assets;
pub mod catalogue;
pub mod clusters;
pub mod geom2d;
pub mod graph;
pub mod grasps;
pub mod mesh;
pub mod params;
pub mod placements;
pub mod reach;
pub mod stage;
