//! Placements on the supports (the paper's Fig. 4–6): one small panel per placement, the part in
//! its pose on the table, against the pin, or held by the fixed gripper on its mount.
//!
//! Everything is drawn in the station frame (origin on the table at the station, z up), the frame
//! of `station_t_object` in `placements.parquet`.

use super::{render_framed, PART_COLOUR, STEEL_COLOUR, TABLE_COLOUR};
use crate::mesh::Mesh;
use crate::render::meshes::{add_gripper, add_obb, cylinder_mesh, gripper_boxes, ROUND_SEGMENTS};
use crate::render::scene::bounds_of;
use crate::render::{compose_grid, Image, RenderError, Rgb, Scene, View};
use regrasp_query::cell::{Cell, GripperModel};
use regrasp_query::math::{Point3, Pose, Vector3};
use regrasp_query::shapes::Obb;
use regrasp_query::support::Support;

/// The station's hardware, in the station frame.
#[derive(Clone, Debug, PartialEq)]
pub struct StationView {
    /// Pin radius, m.
    pub pin_radius: f64,
    /// Pin height above the table, m.
    pub pin_height: f64,
    /// The fixed gripper's TCP (`Station::station_t_fixed_tcp`: jaws up, or tilted).
    pub fixed_t_tcp: Pose,
    /// The fixed gripper's mount, from the table to its flange (`Station::mount_box`).
    pub mount: Obb,
    /// The gripper model (the fixed gripper is one of the robot's kind).
    pub gripper: GripperModel,
}

impl StationView {
    /// The station of a cell, as the placement stage models it.
    pub fn from_cell(cell: &Cell) -> StationView {
        StationView {
            pin_radius: cell.station.pin.radius,
            pin_height: cell.station.pin.height,
            fixed_t_tcp: cell.station.station_t_fixed_tcp(),
            mount: cell.station.mount_box(cell.gripper.tcp_offset),
            gripper: cell.gripper.clone(),
        }
    }
}

/// One placement as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacementView {
    /// Its id (row of placements.parquet).
    pub id: u32,
    /// The support.
    pub support: Support,
    /// The part in the station frame.
    pub station_t_object: Pose,
    /// For the gripper support: the fixed gripper's jaw width (its grasp's), m.
    pub fixed_jaw: Option<f64>,
}

/// Adds the support's hardware (not the table) in the station frame.
pub fn add_support(
    scene: &mut Scene,
    support: Support,
    station: &StationView,
    fixed_jaw: f64,
    world_t_station: &Pose,
) {
    match support {
        Support::Plane => {}
        Support::Pin => {
            let pin = cylinder_mesh(station.pin_radius, 0.0, station.pin_height, ROUND_SEGMENTS);
            scene.add_mesh("pin", pin, *world_t_station, STEEL_COLOUR);
        }
        Support::Gripper => {
            add_obb(
                scene,
                "mount",
                &station.mount.transformed(world_t_station),
                STEEL_COLOUR,
            );
            let tcp = world_t_station * station.fixed_t_tcp;
            add_gripper(scene, "fixed_gripper", &station.gripper, &tcp, fixed_jaw);
        }
    }
}

/// A table top patch: a flat box whose top is the z = 0 plane, `half` metres each way about
/// (x, y).
pub fn table_box(x: f64, y: f64, half: f64) -> Obb {
    Obb::from_min_max(
        Vector3::new(x - half, y - half, -0.01),
        Vector3::new(x + half, y + half, 0.0),
    )
}

/// The scene of one placement, with the points to frame (the part and the support's parts near it).
pub fn placement_scene(
    mesh: &Mesh,
    p: &PlacementView,
    station: &StationView,
) -> Result<(Scene, Vec<Point3>), RenderError> {
    let part: Vec<_> = mesh
        .vertices
        .iter()
        .map(|v| p.station_t_object * v)
        .collect();
    let (lo, hi) = bounds_of(part.iter().copied()).ok_or_else(|| {
        RenderError::BadInput(format!("placement {}: the mesh has no vertices", p.id))
    })?;
    let size = (hi - lo).norm();
    let jaw = match (p.support, p.fixed_jaw) {
        (Support::Gripper, Some(w)) if w.is_finite() && w >= 0.0 => w,
        (Support::Gripper, other) => {
            return Err(RenderError::BadInput(format!(
                "placement {}: gripper placement without a jaw width ({other:?})",
                p.id
            )))
        }
        _ => 0.0,
    };
    let mut scene = Scene::new();
    let c = nalgebra::center(&lo, &hi);
    add_obb(
        &mut scene,
        "table",
        &table_box(c.x, c.y, 6.0 * size.max(0.05)),
        TABLE_COLOUR,
    );
    add_support(&mut scene, p.support, station, jaw, &Pose::identity());
    scene.add_mesh("part", mesh.clone(), p.station_t_object, PART_COLOUR);
    // Frame the part and what holds it: the pin's top, the fixed gripper's pads; never the whole
    // table or mount, which would shrink the part to a dot.
    let mut frame: Vec<_> = part;
    if p.support != Support::Gripper {
        // The table under the part, so a part resting on it is seen on it.
        frame.push(Point3::new(c.x, c.y, 0.0));
    }
    match p.support {
        Support::Pin => {
            frame.push(Point3::new(0.0, 0.0, station.pin_height));
            frame.push(Point3::origin());
        }
        Support::Gripper => {
            let boxes = gripper_boxes(&station.gripper, &station.fixed_t_tcp, jaw);
            frame.extend(boxes[3].corners().into_iter().chain(boxes[4].corners()));
        }
        Support::Plane => {}
    }
    Ok((scene, frame))
}

/// One panel, labelled `<support> <id>`.
pub fn placement_panel(
    mesh: &Mesh,
    p: &PlacementView,
    station: &StationView,
    width: u32,
    height: u32,
) -> Result<Image, RenderError> {
    let (scene, frame) = placement_scene(mesh, p, station)?;
    let label = format!("{} {}", p.support.name(), p.id);
    render_framed(
        &scene,
        &frame,
        &View::three_quarter(),
        width,
        height,
        Some(&label),
    )
}

/// A sheet of panels for the given placements in a grid of `columns`: all of them, or when there
/// are more than `max_panels`, that many spread evenly over the list (the first always among them).
pub fn placements_sheet(
    mesh: &Mesh,
    placements: &[PlacementView],
    station: &StationView,
    panel: (u32, u32),
    columns: u32,
    max_panels: usize,
) -> Result<Image, RenderError> {
    let panels = spread(placements.len(), max_panels)
        .into_iter()
        .map(|i| placement_panel(mesh, &placements[i], station, panel.0, panel.1))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(compose_grid(&panels, columns, 4, Rgb::hex(0xe8e8e8)))
}

/// `m` indices spread evenly over 0..n (all of them when n <= m), increasing.
pub fn spread(n: usize, m: usize) -> Vec<usize> {
    if n <= m {
        return (0..n).collect();
    }
    (0..m).map(|j| j * n / m).collect()
}
