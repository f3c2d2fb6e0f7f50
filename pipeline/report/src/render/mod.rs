//! Pictures for people: a small z-buffered, flat-shaded software rasteriser (headless, CPU only),
//! the drawing helpers of the cell's shapes, the pictures engineers check grasps, placements,
//! regrasp graphs and plans with, and a binary glTF export of a plan.
//!
//! - [`Scene`]: triangle meshes (colour, world pose) and line segments; [`Camera`]: pinhole or
//!   orthographic, look-at; [`render`]: Lambert shading with one directional light and ambient,
//!   optional supersampling, into an RGB8 [`Image`]; [`write_png`]: atomic PNG output.
//! - [`meshes`]: boxes ([`Obb`](regrasp_query::shapes::Obb)), capsules, cylinders, discs, the
//!   gripper at a jaw width, wireframe edges of boxes.
//! - [`pictures`]: plain-data picture builders (grasps, placements, graph, plan key frames), so
//!   they do not depend on the stages' code, only on their rows.
//! - [`glb`]: a plan as binary glTF 2.0, written by hand (JSON chunk + BIN chunk).
//!
//! Output is deterministic: the same scene gives the same bytes (single-threaded rasterisation in
//! a fixed order, fixed PNG encoder settings).

mod camera;
mod font;
pub mod glb;
pub mod graph_db;
mod image;
pub mod meshes;
pub mod pictures;
mod png_out;
mod raster;
mod scene;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_glb;
#[cfg(test)]
mod tests_lines;
#[cfg(test)]
mod tests_pictures;

pub use camera::{Camera, Projection, View};
pub use font::{draw_text, text_width, GLYPH_HEIGHT};
pub use image::{compose_grid, Image, Rgb};
pub use png_out::{encode_png, write_atomic, write_png};
pub use raster::{render, Light, RenderOptions};
pub use scene::{Line, Scene, SceneMesh, Shading};

use std::path::PathBuf;

/// What can go wrong while drawing or writing a picture.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A camera or picture parameter is out of its range.
    #[error("{what} = {value}: {reason}")]
    BadParameter {
        /// The parameter.
        what: &'static str,
        /// The bad value, as text.
        value: String,
        /// What is allowed.
        reason: &'static str,
    },
    /// The input data is inconsistent (an edge naming a missing node, a pose that is not rigid...).
    #[error("{0}")]
    BadInput(String),
    /// A file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("PNG encoding: {0}")]
    Png(String),
}

pub(crate) fn bad(
    what: &'static str,
    value: impl std::fmt::Display,
    reason: &'static str,
) -> RenderError {
    RenderError::BadParameter {
        what,
        value: value.to_string(),
        reason,
    }
}
