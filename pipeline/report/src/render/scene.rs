//! What to draw: triangle meshes with a colour and a world pose, and line segments.

use super::Rgb;
use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Pose};

/// How a mesh's triangles are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// Flat Lambert shading: ambient plus the directional light on each triangle's normal.
    Lambert,
    /// The colour as is (for 2D drawings such as graph nodes).
    Unlit,
}

/// A triangle mesh placed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneMesh {
    /// A name for exports (glTF node names); not drawn.
    pub name: String,
    /// The triangles, in the mesh's own frame.
    pub mesh: Mesh,
    /// `world_T_mesh`.
    pub pose: Pose,
    /// Its colour.
    pub colour: Rgb,
    /// How it is shaded.
    pub shading: Shading,
}

/// A line segment drawn `width` output pixels wide, after the meshes.
///
/// Where the segment is nearer than the surface in front of it (or within a small tolerance of
/// it, so that edges lying on a face show), it is drawn in its colour; where it is hidden, it is
/// blended over the surface with weight `hidden_alpha` (0: not drawn), so contact lines through a
/// part can still be seen.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// One end, world frame.
    pub a: Point3,
    /// The other end, world frame.
    pub b: Point3,
    /// Its colour.
    pub colour: Rgb,
    /// Width in output pixels (before supersampling).
    pub width: f64,
    /// Blend weight of the hidden parts, in [0, 1].
    pub hidden_alpha: f32,
}

/// The meshes and lines of one picture.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Meshes, drawn first with a depth test.
    pub meshes: Vec<SceneMesh>,
    /// Lines, drawn after the meshes, in order.
    pub lines: Vec<Line>,
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Scene {
        Scene::default()
    }

    /// Adds a Lambert-shaded mesh.
    pub fn add_mesh(&mut self, name: impl Into<String>, mesh: Mesh, pose: Pose, colour: Rgb) {
        self.meshes.push(SceneMesh {
            name: name.into(),
            mesh,
            pose,
            colour,
            shading: Shading::Lambert,
        });
    }

    /// Adds a line that is fully hidden behind surfaces.
    pub fn add_line(&mut self, a: Point3, b: Point3, colour: Rgb, width: f64) {
        self.lines.push(Line {
            a,
            b,
            colour,
            width,
            hidden_alpha: 0.0,
        });
    }

    /// Appends another scene's meshes and lines.
    pub fn extend(&mut self, other: Scene) {
        self.meshes.extend(other.meshes);
        self.lines.extend(other.lines);
    }

    /// Every mesh vertex and line end, in the world frame (what a camera frames).
    pub fn points(&self) -> Vec<Point3> {
        self.meshes
            .iter()
            .flat_map(|m| m.mesh.vertices.iter().map(move |v| m.pose * v))
            .chain(self.lines.iter().flat_map(|l| [l.a, l.b]))
            .collect()
    }

    /// The world-frame bounding box of all meshes and lines; `None` for an empty scene.
    pub fn bounds(&self) -> Option<(Point3, Point3)> {
        bounds_of(self.points())
    }
}

/// The bounding box of some points; `None` when there are none.
pub(crate) fn bounds_of(points: impl IntoIterator<Item = Point3>) -> Option<(Point3, Point3)> {
    let mut it = points.into_iter();
    let first = it.next()?;
    Some(it.fold((first, first), |(lo, hi), p| (lo.inf(&p), hi.sup(&p))))
}
