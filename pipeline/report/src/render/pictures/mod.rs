//! The pictures, built from plain rows (grasps, placements, graph nodes and edges, plan steps) so
//! that they depend on the stages' outputs only, not on their code.
//!
//! Each picture is a function from data to a [`Scene`](super::Scene) (for tests and exports) and
//! one to an [`Image`](super::Image) (framed, rendered and labelled).

pub mod graph;
pub mod grasps;
pub mod placements;
pub mod plan;

use super::{
    draw_text, render, text_width, Camera, Image, RenderError, RenderOptions, Rgb, Scene, View,
};
use regrasp_query::math::Point3;

/// The colour of parts.
pub const PART_COLOUR: Rgb = Rgb::hex(0xd9c7a3);
/// The colour of the table.
pub const TABLE_COLOUR: Rgb = Rgb::hex(0xb8c4b0);
/// The colour of the pin and other station hardware.
pub const STEEL_COLOUR: Rgb = Rgb::hex(0x9aa4b1);
/// Label text colour.
pub const TEXT_COLOUR: Rgb = Rgb::hex(0x202020);

/// Renders `scene` with a camera from `view` framing `points`, and writes `label` (if any) in the
/// top-left corner (at twice the font size when the picture is large enough for it).
pub fn render_framed(
    scene: &Scene,
    points: &[Point3],
    view: &View,
    width: u32,
    height: u32,
    label: Option<&str>,
) -> Result<Image, RenderError> {
    let camera = Camera::framing(points, view, width, height)?;
    let mut image = render(scene, &camera, &RenderOptions::default())?;
    if let Some(text) = label {
        let big = height >= 240 && text_width(text, 2) + 8 <= width;
        draw_text(&mut image, 4, 4, text, TEXT_COLOUR, if big { 2 } else { 1 });
    }
    Ok(image)
}

/// The points of a scene, or an error naming `what` when it is empty.
pub(crate) fn scene_points(scene: &Scene, what: &str) -> Result<Vec<Point3>, RenderError> {
    let p = scene.points();
    if p.is_empty() {
        return Err(RenderError::BadInput(format!("{what}: nothing to draw")));
    }
    Ok(p)
}
