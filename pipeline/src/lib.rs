//! The offline pipeline of the regrasp planner: one module per stage, each a pure function from
//! input rows to output rows; the binaries in `src/bin/` only parse arguments, call a stage and map
//! its result to an exit code.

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
pub mod clusters;
pub mod experiment;
pub mod graph;
pub mod grasps;
pub mod mesh;
pub mod params;
pub mod placements;
pub mod reach;
pub mod render;
pub mod stage;
